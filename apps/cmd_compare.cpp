// imgtool compare A B [--metric ...] [--space NAME] [--delta-e-map FILE] [--json]
//                     [--fail-below-psnr DB]:
// MSE, PSNR (overall and per channel), maximum absolute error, SSIM, and CIEDE2000 colour
// difference (mean, 95th percentile, maximum) between two images of equal size and channels.
//
// Colour spaces (the tags the images carry, color/core/color_space.hpp):
//  - PSNR, MSE, max error and SSIM are computed in one space: A's tag, with B converted into it
//    (float32, encoded or linear as A's space is; color/image_difference.hpp), or the space named
//    by --space (both converted; "srgb8" gives 8-bit sRGB, clamped and rounded). Images whose
//    source spaces agree are compared as stored (in float when their sample types differ).
//  - ΔE00 reads each image as L*a*b* (D65) from its own tag; --space does not change it.
//  - An untagged image is read as being in the other image's space; two untagged images as sRGB
//    (the assumption of earlier versions: stored values compared as they are, ΔE00 as sRGB).
//  - Float images have peak 1.0 (the reference white); samples above 1 or below 0 are compared
//    as they are, never clamped.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "apps/cli.hpp"
#include "apps/compare_space.hpp"
#include "apps/image_formats.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"
#include "color/image_color.hpp"
#include "color/image_difference.hpp"

namespace imgtool::cli {

Result<ComparisonSpace> bring_to_one_space(Image& a, Image& b, const std::string& a_read_as,
                                           const std::string& b_read_as,
                                           const std::string& option) {
    const bool a_tagged = a.color_space() != ColorSpace::unknown;
    const bool b_tagged = b.color_space() != ColorSpace::unknown;
    ComparisonSpace cs;
    if (option.empty() && a_read_as == b_read_as) {
        // Same space: as stored; two sample types in float (peak 1), as always.
        cs.name = a_tagged || b_tagged ? a_read_as : "unknown";
        cs.from = a_tagged && b_tagged ? "tags" : a_tagged || b_tagged ? (a_tagged ? "a" : "b")
                                                                        : "untagged";
        if (a.type() != b.type()) {
            auto fa = convert_type(a.view(), SampleType::float32);
            if (!fa) return fa.error();
            auto fb = convert_type(b.view(), SampleType::float32);
            if (!fb) return fb.error();
            a = std::move(*fa);
            b = std::move(*fb);
        }
        return cs;
    }
    cs.name = option.empty() ? a_read_as : option;
    cs.from = option.empty() ? "a" : "option";
    // "Converted" means another colour space; "srgb" and "srgb8" are one space (only the
    // sample type differs).
    const ColorSpace target = color::color_space_tag(cs.name);
    cs.converted_a = color::color_space_tag(a_read_as) != target;
    cs.converted_b = color::color_space_tag(b_read_as) != target;
    auto ca = color::image_in_space(a.view(), cs.name, a_read_as);
    if (!ca) return ca.error();
    auto cb = color::image_in_space(b.view(), cs.name, b_read_as);
    if (!cb) return cb.error();
    a = std::move(*ca);
    b = std::move(*cb);
    return cs;
}

namespace {

struct CompareArgs {
    std::string a, b;
    std::string metric = "all";
    std::string space;        // --space: compare in this space instead of A's
    std::string delta_e_map;  // --delta-e-map: write ΔE00 per pixel here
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

std::string tag_name(ColorSpace cs) { return std::string(to_string(cs)); }

// The one place compare reads its inputs.
Result<Image> read_input(const std::string& path) { return load_image(path); }

int run_compare(const CompareArgs& args) {
    auto a = read_input(args.a);
    if (!a) return report(a.error());
    auto b = read_input(args.b);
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
    if (!args.delta_e_map.empty()) {
        auto caps = format_capabilities(args.delta_e_map);
        if (!caps) return report(caps.error());
        if (!caps->float32 || caps->rgb_only)
            return report(make_error(ErrorKind::invalid_argument,
                                     "the ΔE00 map is a one-channel float image; " +
                                         caps->name + " cannot store it (use .exr or .tif)",
                                     args.delta_e_map));
    }

    // How each image is read: its own tag; an untagged one as the other's space; both untagged
    // as sRGB.
    const ColorSpace ta = a->color_space(), tb = b->color_space();
    const std::string na(color::space_name_of(ta)), nb(color::space_name_of(tb));
    const std::string a_read_as = !na.empty() ? na : !nb.empty() ? nb : "srgb";
    const std::string b_read_as = !nb.empty() ? nb : !na.empty() ? na : "srgb";
    if (na.empty() != nb.empty()) {
        const std::string& untagged = na.empty() ? args.a : args.b;
        const std::string& other = na.empty() ? args.b : args.a;
        warn("compare: " + untagged + " has no colour-space tag; read as " +
             (na.empty() ? a_read_as : b_read_as) + ", the space of " + other);
    }

    const bool all = args.metric == "all";
    const bool want_err = all || (args.metric != "ssim" && args.metric != "de2000");
    const bool want_ssim = all || args.metric == "ssim";
    const bool want_de = args.metric == "de2000" || (all && a->channels() >= 3) ||
                         !args.delta_e_map.empty();

    // ΔE00 first: it reads both images in their own spaces, before they are converted below.
    std::optional<color::DeltaEComparison> de;
    if (want_de) {
        auto d = color::delta_e2000_compare(a->view(), b->view(), a_read_as, b_read_as,
                                            !args.delta_e_map.empty());
        if (!d) return report(d.error());
        de = std::move(*d);
        if (!args.delta_e_map.empty()) {
            if (Status s = write_image(args.delta_e_map, de->map.view()); !s)
                return report(s.error());
        }
    }

    nlohmann::json j{{"a", args.a},
                     {"b", args.b},
                     {"width", a->width()},
                     {"height", a->height()},
                     {"channels", a->channels()},
                     {"a_color_space", tag_name(ta)},
                     {"b_color_space", tag_name(tb)}};
    ComparisonSpace space;
    if (want_err || want_ssim) {
        auto s = bring_to_one_space(*a, *b, a_read_as, b_read_as, args.space);
        if (!s) return report(s.error());
        space = *s;
        nlohmann::json converted = nlohmann::json::array();
        if (space.converted_a) converted.push_back("a");
        if (space.converted_b) converted.push_back("b");
        j["space"] = space.name;
        j["space_from"] = space.from;
        j["converted"] = converted;
        j["sample_type"] = std::string(to_string(a->type()));
        if (!args.json && (space.converted_a || space.converted_b)) {
            std::cout << "space   " << space.name << " (";
            if (space.converted_a) std::cout << "A converted from " << a_read_as;
            if (space.converted_a && space.converted_b) std::cout << ", ";
            if (space.converted_b) std::cout << "B converted from " << b_read_as;
            std::cout << ")\n";
        }
    }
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
                std::cout << "; peak " << st->peak;
                if (space.name != "unknown") std::cout << ", in " << space.name;
                std::cout << ")\n";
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
    if (de) {
        j["de2000"] = {{"mean", de->stats.mean},
                       {"p95", de->stats.p95},
                       {"max", de->stats.max},
                       {"a_read_as", a_read_as},
                       {"b_read_as", b_read_as}};
        if (!args.delta_e_map.empty()) j["de2000"]["map"] = args.delta_e_map;
        if (!args.json)
            std::cout << "ΔE00    mean " << std::fixed << std::setprecision(4) << de->stats.mean
                      << ", p95 " << de->stats.p95 << ", max " << de->stats.max << "\n";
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

std::vector<std::string> comparison_space_names() {
    std::vector<std::string> names;
    for (const std::string& n : color::image_color_space_names())
        if (n != "lab") names.push_back(n);
    return names;
}

constexpr const char* kSpaceHelp =
    "\nColour spaces: PSNR, MSE, max error and SSIM are computed in A's colour space (its tag):\n"
    "B is converted into it as float (encoded or linear as A's space is), unless --space names\n"
    "another space for both (srgb8: 8-bit sRGB, clamped). Images in the same space are compared\n"
    "as stored. Float samples have peak 1.0; values above 1 are compared as they are (not\n"
    "clamped). ΔE00 reads each image as L*a*b* (D65) from its own tag. An untagged image is\n"
    "read as being in the other image's space (with a warning); two untagged images are compared\n"
    "as stored, and read as sRGB for ΔE00.\n";

}  // namespace

Subcommand compare_command() {
    return {"compare", "Compare two images: MSE, PSNR, maximum error, SSIM, CIEDE2000",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<CompareArgs>();
                sub.add_option("A", args->a, "Reference image: " + read_formats_help())->required();
                sub.add_option("B", args->b, "Test image")->required();
                sub.add_option("--metric", args->metric, "Which metric to report")
                    ->check(CLI::IsMember({"psnr", "ssim", "mse", "maxerr", "de2000", "all"}))
                    ->capture_default_str();
                sub.add_option("--space", args->space,
                               "Compute PSNR/MSE/max error/SSIM in this colour space (default: "
                               "A's tag)")
                    ->check(CLI::IsMember(comparison_space_names()));
                sub.add_option("--delta-e-map", args->delta_e_map,
                               "Write ΔE00 of every pixel as a one-channel float image (.exr, "
                               ".tif)");
                sub.add_flag("--json", args->json, "Print one JSON object");
                sub.add_option("--fail-below-psnr", args->fail_below_psnr,
                               "Exit 1 when PSNR is below this many dB");
                set_examples(sub,
                             {"imgtool compare original.png decoded.png",
                              "imgtool compare a.png b.png --metric ssim --json",
                              "imgtool compare a.png b.png --metric de2000",
                              "imgtool compare render.exr render.png      # PNG into linear-srgb",
                              "imgtool compare render.exr render.png --space srgb8",
                              "imgtool compare ref.exr out.exr --delta-e-map de.exr",
                              "imgtool compare ref.png out.png --fail-below-psnr 40"});
                sub.footer(kSpaceHelp + sub.get_footer());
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
