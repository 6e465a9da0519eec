// The lossy (JPEG) codec bench; see bench_jpeg.hpp. Every timed run does the operation alone,
// in memory, on one thread: encode = RGB pixels to JPEG bytes, decode = JPEG bytes to RGB
// pixels (fancy upsampling, accurate integer IDCT on both sides, so the outputs are the same).
#include "apps/bench/bench_jpeg.hpp"

#include <cmath>
#include <filesystem>
#include <map>

#include "apps/bench/inputs.hpp"
#include "apps/bench/rd_curves.hpp"
#include "apps/bench/reference_jpeg.hpp"
#include "apps/cli.hpp"
#include "codec/jpeg/jpeg_decoder.hpp"
#include "codec/jpeg/jpeg_encoder.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"

namespace imgtool::bench {

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

struct Quality {
    double bpp = 0, psnr_rgb = 0, psnr_y = 0, ssim = 0;
};

// PSNR of BT.601 luma (0.299 R + 0.587 G + 0.114 B, unrounded) of two 8-bit images.
double psnr_luma(ConstImageView a, ConstImageView b) {
    if (a.channels() == 1) return error_stats(a, b)->psnr_db;
    double se = 0;
    for (int y = 0; y < a.height(); ++y) {
        const auto* p = a.row_as<std::uint8_t>(y);
        const auto* q = b.row_as<std::uint8_t>(y);
        for (int x = 0; x < a.width(); ++x) {
            const double d = 0.299 * (p[3 * x] - q[3 * x]) + 0.587 * (p[3 * x + 1] - q[3 * x + 1]) +
                             0.114 * (p[3 * x + 2] - q[3 * x + 2]);
            se += d * d;
        }
    }
    return psnr_from_mse(se / double(a.pixel_count()), 255.0);
}

Result<Quality> measure(ConstImageView original, ConstImageView decoded, std::size_t bytes) {
    auto stats = error_stats(original, decoded);
    if (!stats) return stats.error();
    auto s = ssim(original, decoded);
    if (!s) return s.error();
    return Quality{8.0 * double(bytes) / double(original.pixel_count()), stats->psnr_db,
                   psnr_luma(original, decoded), *s};
}

nlohmann::json quality_json(const Quality& q, const std::string& prefix) {
    return {{prefix + "bits_per_pixel", q.bpp},
            {prefix + "psnr_rgb", q.psnr_rgb},
            {prefix + "psnr_y", q.psnr_y},
            {prefix + "ssim", q.ssim}};
}

void merge(nlohmann::json& into, const nlohmann::json& from) {
    for (auto it = from.begin(); it != from.end(); ++it) into[it.key()] = it.value();
}

Measurement mps(const std::string& name, double mp, const Timing& t) {
    return {name, "MP/s", mp / t.median_s, t};
}

codec::JpegSubsampling parse_sub(const std::string& s) {
    return s == "444" ? codec::JpegSubsampling::s444
                      : s == "422" ? codec::JpegSubsampling::s422 : codec::JpegSubsampling::s420;
}

// Per (subsampling, quality, codec): sums over the images for the mean rows and the plot.
struct Sum {
    double bpp = 0, psnr_rgb = 0, psnr_y = 0, ssim = 0, mp = 0, enc_s = 0, dec_s = 0;
    int n = 0;
    void add(const Quality& q, double megapixels, double enc, double dec) {
        bpp += q.bpp, psnr_rgb += q.psnr_rgb, psnr_y += q.psnr_y, ssim += q.ssim;
        mp += megapixels, enc_s += enc, dec_s += dec, ++n;
    }
    Quality mean() const { return {bpp / n, psnr_rgb / n, psnr_y / n, ssim / n}; }
};

struct Curves {
    std::map<std::string, std::vector<RdPoint>> by_codec;  // per image
};

}  // namespace

Result<Report> run_lossy_codec_bench(const LossyBenchOptions& options) {
    auto files = expand_inputs(options.inputs);
    if (!files) return files.error();
    const bool ref = turbojpeg_available();
    Report report;
    // key: sub + " q" + quality -> codec -> sums
    std::vector<std::string> order;
    std::map<std::string, std::map<std::string, Sum>> sums;
    std::map<std::string, std::map<std::string, std::vector<double>>> bd;  // sub -> pair -> per image
    cli::Progress progress("bench codec --lossy",
                           files->size() * options.subsamplings.size() * options.qualities.size());
    for (const std::string& file : *files) {
        auto loaded = read_image(file);
        if (!loaded) return loaded.error();
        if (has_alpha(loaded->channels())) {
            return Error{ErrorKind::invalid_argument, "JPEG bench: image has alpha", file, {}};
        }
        auto img8 = convert_type(loaded->view(), SampleType::uint8);
        if (!img8) return img8.error();
        const ConstImageView v = img8->view();
        const int ch = v.channels();
        const double mp = double(v.pixel_count()) / 1e6;
        const std::string stem = fs::path(file).filename().string();
        for (const std::string& sub : options.subsamplings) {
            std::map<std::string, std::vector<RdPoint>> curves;
            for (int q : options.qualities) {
                progress.step(stem + " " + sub + " q" + std::to_string(q));
                const std::string key = sub + " q" + std::to_string(q);
                if (!sums.count(key)) order.push_back(key);
                const std::string variant = "q" + std::to_string(q) + " " + sub;
                codec::JpegEncodeOptions o;
                o.quality = q;
                o.subsampling = parse_sub(sub);

                // Ours, standard tables.
                auto encode = [&] { return codec::encode_jpeg(v, o); };
                auto bytes = encode();
                if (!bytes) return Error{bytes.error().kind, bytes.error().message, file, {}};
                auto decoded = codec::decode_jpeg(*bytes);
                if (!decoded) return Error{decoded.error().kind, decoded.error().message, file, {}};
                auto ours = measure(v, decoded->view(), bytes->size());
                if (!ours) return ours.error();
                const Timing enc = time_operation([&] { (void)encode(); }, options.timing);
                const Timing dec = time_operation([&] { (void)codec::decode_jpeg(*bytes); }, options.timing);
                sums[key]["imgtool"].add(*ours, mp, enc.median_s, dec.median_s);
                curves["imgtool"].push_back({ours->bpp, ours->psnr_rgb});

                // libjpeg-turbo, standard tables (TurboJPEG).
                std::optional<Measurement> ref_enc, ref_dec;
                nlohmann::json ref_extra = nlohmann::json::object();
                if (ref) {
                    auto theirs = turbojpeg_encode(v, q, std::stoi(sub));
                    Bytes pixels;
                    if (!theirs || !turbojpeg_decode(*theirs, ch, pixels)) {
                        return Error{ErrorKind::invalid_argument, "TurboJPEG failed", file, {}};
                    }
                    const ConstImageView tv(reinterpret_cast<const std::byte*>(pixels.data()), v.width(),
                                            v.height(), ch, SampleType::uint8,
                                            std::ptrdiff_t(v.width()) * ch, v.color_space());
                    auto tq = measure(v, tv, theirs->size());
                    if (!tq) return tq.error();
                    const Timing te = time_operation([&] { (void)turbojpeg_encode(v, q, std::stoi(sub)); },
                                                     options.timing);
                    const Timing td = time_operation([&] { (void)turbojpeg_decode(*theirs, ch, pixels); },
                                                     options.timing);
                    ref_enc = mps("turbojpeg", mp, te);
                    ref_dec = mps("turbojpeg", mp, td);
                    ref_extra = quality_json(*tq, "reference_");
                    sums[key]["turbojpeg"].add(*tq, mp, te.median_s, td.median_s);
                    curves["turbojpeg"].push_back({tq->bpp, tq->psnr_rgb});
                }
                for (const char* op : {"encode", "decode"}) {
                    Record r;
                    r.area = "codec-lossy";
                    r.input = file;
                    r.operation = op;
                    r.variant = variant;
                    const bool is_enc = std::string(op) == "encode";
                    r.measured = mps("imgtool", mp, is_enc ? enc : dec);
                    r.reference = is_enc ? ref_enc : ref_dec;
                    r.extra = quality_json(*ours, "");
                    merge(r.extra, ref_extra);
                    report.add(std::move(r));
                }

                // Optimized Huffman tables: ours (exact length-limited codes) vs libjpeg's.
                o.optimize = true;
                auto obytes = codec::encode_jpeg(v, o);
                if (!obytes) return obytes.error();
                auto odec = codec::decode_jpeg(*obytes);
                if (!odec) return odec.error();
                auto oq = measure(v, odec->view(), obytes->size());
                if (!oq) return oq.error();
                const Timing oenc = time_operation([&] { (void)codec::encode_jpeg(v, o); }, options.timing);
                sums[key]["imgtool --optimize"].add(*oq, mp, oenc.median_s, 0);
                curves["imgtool --optimize"].push_back({oq->bpp, oq->psnr_rgb});
                Record r;
                r.area = "codec-lossy";
                r.input = file;
                r.operation = "encode";
                r.variant = variant + " optimize";
                r.measured = mps("imgtool", mp, oenc);
                r.extra = quality_json(*oq, "");
                if (ref) {
                    auto lj = libjpeg_encode_optimized(v, q, std::stoi(sub));
                    Bytes pixels;
                    if (!lj || !turbojpeg_decode(*lj, ch, pixels)) {
                        return Error{ErrorKind::invalid_argument, "libjpeg failed", file, {}};
                    }
                    const ConstImageView lv(reinterpret_cast<const std::byte*>(pixels.data()), v.width(),
                                            v.height(), ch, SampleType::uint8,
                                            std::ptrdiff_t(v.width()) * ch, v.color_space());
                    auto lq = measure(v, lv, lj->size());
                    if (!lq) return lq.error();
                    const Timing le = time_operation(
                        [&] { (void)libjpeg_encode_optimized(v, q, std::stoi(sub)); }, options.timing);
                    r.reference = mps("libjpeg-opt", mp, le);
                    merge(r.extra, quality_json(*lq, "reference_"));
                    sums[key]["libjpeg -optimize"].add(*lq, mp, le.median_s, 0);
                    curves["libjpeg -optimize"].push_back({lq->bpp, lq->psnr_rgb});
                }
                report.add(std::move(r));

                // Rate-distortion optimized quantization (trellis), against libjpeg -optimize.
                o.rdo = true;
                auto rbytes = codec::encode_jpeg(v, o);
                if (!rbytes) return rbytes.error();
                auto rdec = codec::decode_jpeg(*rbytes);
                if (!rdec) return rdec.error();
                auto rq = measure(v, rdec->view(), rbytes->size());
                if (!rq) return rq.error();
                const Timing renc = time_operation([&] { (void)codec::encode_jpeg(v, o); }, options.timing);
                sums[key]["imgtool --rdo"].add(*rq, mp, renc.median_s, 0);
                curves["imgtool --rdo"].push_back({rq->bpp, rq->psnr_rgb});
                Record rr;
                rr.area = "codec-lossy";
                rr.input = file;
                rr.operation = "encode";
                rr.variant = variant + " rdo";
                rr.measured = mps("imgtool", mp, renc);
                rr.extra = quality_json(*rq, "");
                report.add(std::move(rr));
            }
            // Bjøntegaard delta rate of our curves against libjpeg-turbo -optimize.
            if (curves.count("libjpeg -optimize")) {
                for (const char* test : {"imgtool --rdo", "imgtool --optimize", "imgtool"}) {
                    if (auto d = bd_rate_percent(curves["libjpeg -optimize"], curves[test])) {
                        bd[sub][test].push_back(*d);
                        Record r;
                        r.area = "codec-lossy";
                        r.input = file;
                        r.operation = "bd-rate";
                        r.variant = sub + " " + (std::string(test) == "imgtool" ? "std" : std::string(test).substr(10));
                        r.measured = {test, "%", *d, {}};
                        r.extra = {{"against", "libjpeg -optimize"}};
                        report.add(std::move(r));
                    }
                }
            }
        }
    }
    progress.done();

    // Mean over the images per subsampling and quality.
    for (const std::string& key : order) {
        const std::string sub = key.substr(0, key.find(' '));
        const std::string variant = key.substr(key.find(' ') + 1) + " " + sub;
        auto& per = sums[key];
        const Sum& s = per["imgtool"];
        for (const char* op : {"encode", "decode"}) {
            Record r;
            r.area = "codec-lossy";
            r.input = "mean";
            r.operation = op;
            r.variant = variant;
            const bool is_enc = std::string(op) == "encode";
            Timing t;
            t.median_s = is_enc ? s.enc_s : s.dec_s;
            t.runs = options.timing.runs;
            r.measured = mps("imgtool", s.mp, t);
            r.extra = quality_json(s.mean(), "");
            if (per.count("turbojpeg")) {
                const Sum& ts = per["turbojpeg"];
                Timing tt;
                tt.median_s = is_enc ? ts.enc_s : ts.dec_s;
                tt.runs = options.timing.runs;
                r.reference = mps("turbojpeg", ts.mp, tt);
                merge(r.extra, quality_json(ts.mean(), "reference_"));
            }
            r.extra["images"] = s.n;
            report.add(std::move(r));
        }
    }
    for (auto& [sub, pairs] : bd) {
        for (auto& [test, values] : pairs) {
            double m = 0;
            for (double d : values) m += d;
            Record r;
            r.area = "codec-lossy";
            r.input = "mean";
            r.operation = "bd-rate";
            r.variant = sub + " " + (test == "imgtool" ? "std" : test.substr(10));
            r.measured = {test, "%", m / double(values.size()), {}};
            r.extra = {{"against", "libjpeg -optimize"}, {"images", values.size()}};
            report.add(std::move(r));
        }
    }

    if (!options.plot.empty() && !options.subsamplings.empty()) {
        const std::string sub = options.subsamplings.front();
        std::vector<RdCurve> plot;
        for (const char* codec :
             {"turbojpeg", "libjpeg -optimize", "imgtool", "imgtool --optimize", "imgtool --rdo"}) {
            RdCurve c;
            c.name = codec;
            for (const std::string& key : order) {
                if (key.rfind(sub + " ", 0) != 0 || !sums[key].count(codec)) continue;
                const Quality m = sums[key][codec].mean();
                c.points.push_back({m.bpp, m.psnr_rgb});
            }
            if (!c.points.empty()) plot.push_back(std::move(c));
        }
        const std::string svg =
            rd_plot_svg(plot, "JPEG rate-distortion, mean of " + std::to_string(files->size()) +
                                  " images, " + sub);
        if (Status st = write_file_atomic(options.plot, std::span(reinterpret_cast<const std::uint8_t*>(svg.data()), svg.size()));
            !st) {
            return st.error();
        }
    }
    return report;
}

}  // namespace imgtool::bench
