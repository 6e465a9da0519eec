// imgtool compare A B [--metric ...] [--json] [--fail-below-psnr DB]: MSE, PSNR (overall and
// per channel), maximum absolute error, SSIM, and CIEDE2000 colour difference (mean, 95th
// percentile, maximum) between two images of equal size and channels.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/cli.hpp"
#include "color/delta_e.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"

namespace imgtool::cli {

namespace {

struct CompareArgs {
    std::string a, b;
    std::string metric = "all";
    bool json = false;
    double fail_below_psnr = NAN;
};

// Finite numbers as they are; +inf (identical images) as the string "inf", which JSON lacks.
nlohmann::json number(double v) {
    if (std::isfinite(v)) return v;
    if (std::isnan(v)) return nullptr;
    return v > 0 ? "inf" : "-inf";
}

std::string db(double v) {
    if (std::isinf(v)) return "inf";
    std::ostringstream s;
    s << std::fixed << std::setprecision(3) << v;
    return s.str();
}

int run_compare(const CompareArgs& args) {
    auto a = read_image(args.a);
    if (!a) return report(a.error());
    auto b = read_image(args.b);
    if (!b) return report(b.error());
    if (a->width() != b->width() || a->height() != b->height() ||
        a->channels() != b->channels()) {
        return report(make_error(ErrorKind::size_mismatch,
                                 "cannot compare " + std::to_string(a->width()) + "x" +
                                     std::to_string(a->height()) + "x" +
                                     std::to_string(a->channels()) + " (" + args.a + ") with " +
                                     std::to_string(b->width()) + "x" +
                                     std::to_string(b->height()) + "x" +
                                     std::to_string(b->channels()) + " (" + args.b + ")"));
    }
    // Different sample types are compared in float, with peak 1.
    if (a->type() != b->type()) {
        auto fa = convert_type(a->view(), SampleType::float32);
        auto fb = convert_type(b->view(), SampleType::float32);
        if (!fa) return report(fa.error());
        if (!fb) return report(fb.error());
        *a = std::move(*fa);
        *b = std::move(*fb);
    }
    const bool all = args.metric == "all";
    const bool want_err = all || (args.metric != "ssim" && args.metric != "de2000");
    const bool want_ssim = all || args.metric == "ssim";
    const bool want_de = args.metric == "de2000" || (all && a->channels() >= 3);

    nlohmann::json j{{"a", args.a},
                     {"b", args.b},
                     {"width", a->width()},
                     {"height", a->height()},
                     {"channels", a->channels()},
                     {"sample_type", std::string(to_string(a->type()))}};
    double psnr = NAN;
    if (want_err) {
        auto st = error_stats(a->view(), b->view());
        if (!st) return report(st.error());
        psnr = st->psnr_db;
        nlohmann::json per = nlohmann::json::object();
        for (int c = 0; c < a->channels(); ++c) {
            per[std::string(channel_name(a->channels(), c))] = {
                {"mse", st->channel_mse[c]}, {"psnr_db", number(st->channel_psnr_db[c])}};
        }
        if (all || args.metric == "mse") j["mse"] = st->mse;
        if (all || args.metric == "psnr") j["psnr_db"] = number(st->psnr_db);
        if (all || args.metric == "maxerr") j["max_abs_error"] = st->max_abs_error;
        if (all || args.metric == "psnr" || args.metric == "mse") j["channels_detail"] = per;
        j["peak"] = st->peak;
        if (!args.json) {
            if (all || args.metric == "psnr") {
                std::cout << "PSNR    " << db(st->psnr_db) << " dB  (";
                for (int c = 0; c < a->channels(); ++c) {
                    std::cout << (c ? ", " : "") << channel_name(a->channels(), c) << " "
                              << db(st->channel_psnr_db[c]);
                }
                std::cout << "; peak " << st->peak << ")\n";
            }
            if (all || args.metric == "mse") std::cout << "MSE     " << st->mse << "\n";
            if (all || args.metric == "maxerr")
                std::cout << "maxerr  " << st->max_abs_error << "\n";
        }
    }
    if (want_ssim) {
        auto s = ssim(a->view(), b->view());
        if (!s) return report(s.error());
        j["ssim"] = *s;
        if (!args.json) std::cout << "SSIM    " << std::fixed << std::setprecision(6) << *s << "\n";
    }
    if (want_de) {
        if (a->color_space() != ColorSpace::srgb && a->color_space() != ColorSpace::unknown)
            warn("compare: ΔE00 assumes sRGB-encoded samples; " + args.a + " is tagged " +
                 std::string(to_string(a->color_space())));
        auto de = color::delta_e2000_stats(a->view(), b->view());
        if (!de) return report(de.error());
        j["de2000"] = {{"mean", de->mean}, {"p95", de->p95}, {"max", de->max}};
        if (!args.json)
            std::cout << "ΔE00    mean " << std::fixed << std::setprecision(4) << de->mean
                      << ", p95 " << de->p95 << ", max " << de->max << "\n";
    }
    bool failed = !std::isnan(args.fail_below_psnr) && !(psnr >= args.fail_below_psnr);
    if (!std::isnan(args.fail_below_psnr)) {
        j["threshold_psnr_db"] = args.fail_below_psnr;
        j["pass"] = !failed;
    }
    if (args.json) print_json(j);
    if (failed) {
        std::cerr << "imgtool: compare: PSNR " << db(psnr) << " dB is below the threshold "
                  << args.fail_below_psnr << " dB\n";
        return kExitFailure;
    }
    return kExitOk;
}

}  // namespace

Subcommand compare_command() {
    return {"compare", "Compare two images: MSE, PSNR, maximum error, SSIM, CIEDE2000",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<CompareArgs>();
                sub.add_option("A", args->a, "Reference image")->required();
                sub.add_option("B", args->b, "Test image")->required();
                sub.add_option("--metric", args->metric, "Which metric to report")
                    ->check(CLI::IsMember({"psnr", "ssim", "mse", "maxerr", "de2000", "all"}))
                    ->capture_default_str();
                sub.add_flag("--json", args->json, "Print one JSON object");
                sub.add_option("--fail-below-psnr", args->fail_below_psnr,
                               "Exit 1 when PSNR is below this many dB");
                set_examples(sub,
                             {"imgtool compare original.png decoded.png",
                              "imgtool compare a.png b.png --metric ssim --json",
                              "imgtool compare a.png b.png --metric de2000",
                              "imgtool compare ref.png out.png --fail-below-psnr 40"});
                return [args] {
                    if (!std::isnan(args->fail_below_psnr) &&
                        (args->metric == "ssim" || args->metric == "de2000")) {
                        // PSNR is needed for the threshold.
                        CompareArgs copy = *args;
                        copy.metric = "all";
                        return run_compare(copy);
                    }
                    return run_compare(*args);
                };
            }};
}

}  // namespace imgtool::cli
