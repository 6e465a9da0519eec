// The quantization bench. Every timed run does the whole job alone: palette generation and the
// mapping of every pixel (imgtool: quantize_image; libimagequant: attr + image + quantize +
// remap). PSNR is over the RGB(A) samples (color/core/metrics.hpp), ΔE00 the CIEDE2000 mean
// (color/delta_e.hpp); both are computed outside the timed runs, by measure_codec (harness.hpp)
// with each quantizer as a coder.
#include "apps/bench/bench_quantize.hpp"

#include <filesystem>
#include <map>
#include <memory>

#include "apps/bench/inputs.hpp"
#include "apps/bench/libimagequant_ref.hpp"
#include "apps/cli.hpp"
#include "color/delta_e.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"
#include "quantize/quantizer.hpp"

namespace imgtool::bench {

namespace {

struct Figures {
    double psnr = 0, delta_e = 0;
    int palette = 0;
    Timing timing;
};

struct Sum {
    double psnr = 0, delta_e = 0, seconds = 0;
    int n = 0;
    std::string name;
};

// A quantizer through measure_codec (harness.hpp): PSNR from its comparison, the mean ΔE00 from
// the decoded pixels, the time of the whole job (encode() = palette + mapping; decode() is the
// palette lookup, run once and not timed).
Result<Figures> score(ConstImageView src, const CoderPair& quantizer, const TimingOptions& timing) {
    double delta_e = 0;
    CodecMeasureOptions o{timing, false, false, {}};
    o.inspect = [&](std::size_t, ConstImageView in, ConstImageView out) -> Status {
        auto d = color::delta_e2000_stats(in, out);
        if (!d) return d.error();
        delta_e = d->mean;
        return {};
    };
    auto m = measure_codec(src, quantizer, o);
    if (!m) return m.error();
    Figures f;
    f.psnr = m->psnr_db;
    f.delta_e = delta_e;
    f.timing = m->encode;
    return f;
}

// The project's quantizer: encode() keeps the indexed image, decode() expands it to RGB(A).
CoderPair quantizer_coder(const quantize::QuantizeOptions& o, std::size_t* palette_size) {
    auto indexed = std::make_shared<quantize::IndexedImage>();
    auto expanded = std::make_shared<Image>();
    CoderPair c;
    c.encode = [o, indexed, palette_size](std::span<const ConstImageView> frames) -> Result<std::size_t> {
        auto ix = quantize::quantize_image(frames[0], o);
        if (!ix) return ix.error();
        *indexed = std::move(*ix);
        *palette_size = indexed->palette.size();
        return std::size_t{0};
    };
    c.decode = [indexed, expanded]() -> Result<std::vector<ConstImageView>> {
        auto out = quantize::expand(*indexed);
        if (!out) return out.error();
        *expanded = std::move(*out);
        return std::vector<ConstImageView>{expanded->view()};
    };
    return c;
}

Measurement psnr_measurement(const std::string& name, const Figures& f) {
    return {name, "dB", f.psnr, f.timing};
}

}  // namespace

Result<Report> run_quantize_bench(const QuantizeBenchOptions& options) {
    namespace q = quantize;
    auto files = expand_inputs(options.inputs);
    if (!files) return files.error();
    std::vector<q::Method> methods;
    for (const auto& m : options.methods) {
        auto r = q::parse_method(m);
        if (!r) return r.error();
        methods.push_back(*r);
    }
    std::vector<q::Dither> dithers;
    for (const auto& d : options.dithers) {
        auto r = q::parse_dither(d);
        if (!r) return r.error();
        dithers.push_back(*r);
    }
    for (int c : options.colors) {
        if (c < 2 || c > 256)
            return make_error(ErrorKind::invalid_argument,
                              "bench colours must be 2..256, not " + std::to_string(c));
    }
    const bool liq = libimagequant_available();
    Report report;
    // Means per (colours/dither, variant), in first-seen order.
    std::vector<std::pair<std::string, std::string>> order;
    std::map<std::pair<std::string, std::string>, Sum> sums;
    auto accumulate = [&](const std::string& op, const std::string& variant,
                          const std::string& name, const Figures& f) {
        const auto key = std::make_pair(op, variant);
        if (!sums.count(key)) order.push_back(key);
        Sum& s = sums[key];
        s.name = name;
        s.psnr += f.psnr;
        s.delta_e += f.delta_e;
        s.seconds += f.timing.median_s;
        s.n += 1;
    };
    const std::size_t per_image =
        options.colors.size() * dithers.size() * (methods.size() + options.liq_speeds.size());
    cli::Progress progress("bench quantize", files->size() * per_image);
    for (const std::string& file : *files) {
        auto img = read_image(file);
        if (!img) return img.error();
        auto rgb = q::to_rgb8(img->view());
        if (!rgb) return Error{rgb.error().kind, rgb.error().message, file, {}};
        rgb->set_color_space(ColorSpace::srgb);
        const ConstImageView src = rgb->view();
        const LiqInput liq_in = make_liq_input(src);
        const std::string stem = std::filesystem::path(file).filename().string();
        for (int colors : options.colors) {
            for (q::Dither dither : dithers) {
                const std::string op = std::to_string(colors) + "/" + std::string(q::to_string(dither));
                // libimagequant has Floyd–Steinberg only: ordered-dither rows get no reference.
                const bool liq_here = liq && (dither == q::Dither::none || dither == q::Dither::floyd_steinberg);
                std::optional<Figures> liq4;
                if (liq_here) {
                    for (int speed : options.liq_speeds) {
                        progress.step(stem + " " + op + " liq-s" + std::to_string(speed));
                        const bool fs = dither == q::Dither::floyd_steinberg;
                        int size = 0;
                        auto f = score(src, liq_coder(liq_in, src, colors, speed, fs, &size), options.timing);
                        if (!f) return Error{f.error().kind, f.error().message, file, {}};
                        f->palette = size;
                        Record r;
                        r.area = "quantize";
                        r.input = file;
                        r.operation = op;
                        r.variant = "liq-s" + std::to_string(speed);
                        r.measured = psnr_measurement("libimagequant", *f);
                        r.extra = {{"delta_e00", f->delta_e}, {"palette", f->palette}};
                        report.add(std::move(r));
                        accumulate(op, "liq-s" + std::to_string(speed), "libimagequant", *f);
                        if (speed == 4) liq4 = *f;
                    }
                }
                for (q::Method m : methods) {
                    progress.step(stem + " " + op + " " + std::string(q::to_string(m)));
                    q::QuantizeOptions o;
                    o.colors = colors;
                    o.method = m;
                    o.dither = dither;
                    o.threads = options.threads;
                    std::size_t palette = 0;
                    auto f = score(src, quantizer_coder(o, &palette), options.timing);
                    if (!f) return Error{f.error().kind, f.error().message, file, {}};
                    f->palette = int(palette);
                    Record r;
                    r.area = "quantize";
                    r.input = file;
                    r.operation = op;
                    r.variant = std::string(q::to_string(m));
                    r.measured = psnr_measurement("imgtool", *f);
                    r.extra = {{"delta_e00", f->delta_e}, {"palette", f->palette}};
                    if (liq4) {
                        r.reference = psnr_measurement("liq-s4", *liq4);
                        r.extra["time_ratio"] = f->timing.median_s / liq4->timing.median_s;
                        r.extra["psnr_gain_db"] = f->psnr - liq4->psnr;
                    }
                    report.add(std::move(r));
                    accumulate(op, std::string(q::to_string(m)), "imgtool", *f);
                }
            }
        }
    }
    progress.done();
    // Means over the images, and the target check per colour count (dither none).
    auto mean_figures = [&](const Sum& s) {
        Figures f;
        f.psnr = s.psnr / s.n;
        f.delta_e = s.delta_e / s.n;
        f.timing.median_s = f.timing.min_s = f.timing.max_s = s.seconds;
        f.timing.runs = options.timing.runs;
        return f;
    };
    for (const auto& key : order) {
        const Sum& s = sums[key];
        const Figures f = mean_figures(s);
        Record r;
        r.area = "quantize";
        r.input = "mean";
        r.operation = key.first;
        r.variant = key.second;
        r.measured = psnr_measurement(s.name, f);
        r.extra = {{"delta_e00", f.delta_e}, {"images", s.n}, {"total_s", s.seconds}};
        const auto ref = sums.find({key.first, "liq-s4"});
        if (s.name == "imgtool" && ref != sums.end()) {
            const Figures rf = mean_figures(ref->second);
            r.reference = psnr_measurement("liq-s4", rf);
            r.extra["time_ratio"] = f.timing.median_s / rf.timing.median_s;
            r.extra["psnr_gain_db"] = f.psnr - rf.psnr;
        }
        report.add(std::move(r));
    }
    for (int colors : options.colors) {
        const std::string op = std::to_string(colors) + "/none";
        const auto ref = sums.find({op, "liq-s4"});
        if (ref == sums.end()) continue;
        const Figures rf = mean_figures(ref->second);
        // The best project method: highest mean PSNR among those no slower than the reference;
        // if none is that fast, the fastest one (so the row shows how far off it is).
        std::string best;
        Figures bf;
        bool best_fast = false;
        for (const auto& m : options.methods) {
            const auto it = sums.find({op, m});
            if (it == sums.end()) continue;
            const Figures f = mean_figures(it->second);
            const bool fast = f.timing.median_s <= rf.timing.median_s;
            const bool better = best.empty() || (fast && !best_fast) ||
                                (fast == best_fast && (fast ? f.psnr > bf.psnr
                                                            : f.timing.median_s < bf.timing.median_s));
            if (better) {
                best = m;
                bf = f;
                best_fast = fast;
            }
        }
        if (best.empty()) continue;
        Record r;
        r.area = "quantize";
        r.input = "target";
        r.operation = op;
        r.variant = best;
        r.measured = psnr_measurement("imgtool", bf);
        r.reference = psnr_measurement("liq-s4", rf);
        const bool met = bf.psnr >= rf.psnr && best_fast;
        r.extra = {{"met", met},
                   {"psnr_gain_db", bf.psnr - rf.psnr},
                   {"time_ratio", bf.timing.median_s / rf.timing.median_s}};
        report.add(std::move(r));
    }
    return report;
}

}  // namespace imgtool::bench
