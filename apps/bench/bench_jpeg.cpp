// The lossy (JPEG) codec bench; see bench_jpeg.hpp. Every timed run does the operation alone,
// in memory, on one thread: encode = RGB pixels to JPEG bytes, decode = JPEG bytes to RGB
// pixels (fancy upsampling, accurate integer IDCT on both sides, so the outputs are the same).
#include "apps/bench/bench_jpeg.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <utility>

#include "apps/bench/inputs.hpp"
#include "apps/bench/rd_curves.hpp"
#include "apps/bench/reference_jpeg.hpp"
#include "apps/cli.hpp"
#include "codec/jpeg/jpeg_decoder.hpp"
#include "codec/jpeg/jpeg_encoder.hpp"
#include "codec/jpeg/jpeg_tables.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"

namespace imgtool::bench {

namespace {

namespace fs = std::filesystem;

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

// One coder through measure_codec (harness.hpp): bits per pixel, PSNR of RGB and of luma, SSIM,
// the encode time and, when asked for, the decode time.
struct Measured {
    Quality quality;
    Timing encode;
    std::optional<Timing> decode;
};

Result<Measured> measure(ConstImageView original, const CoderPair& coder, const TimingOptions& timing,
                         bool time_decode, const std::string& file) {
    double psnr_y = 0;
    CodecMeasureOptions o{timing, time_decode, true, {}};
    o.inspect = [&](std::size_t, ConstImageView in, ConstImageView out) {
        psnr_y = psnr_luma(in, out);
        return Status{};
    };
    auto m = measure_codec(original, coder, o);
    if (!m) return Error{m.error().kind, m.error().message, file, {}};
    return Measured{{m->bits_per_pixel, m->psnr_db, psnr_y, *m->ssim}, m->encode, m->decode};
}

// Ours and a reference coder of the same image, their encodes (and decodes) timed in
// alternation (measure_codec_pair), so that the printed ratio is steady between invocations.
Result<std::pair<Measured, Measured>> measure_pair(ConstImageView original, const CoderPair& ours,
                                                   const CoderPair& reference, const TimingOptions& timing,
                                                   bool time_decode, const std::string& file) {
    double psnr_a = 0, psnr_b = 0;
    CodecMeasureOptions a{timing, time_decode, true, {}}, b = a;
    a.inspect = [&](std::size_t, ConstImageView in, ConstImageView out) {
        psnr_a = psnr_luma(in, out);
        return Status{};
    };
    b.inspect = [&](std::size_t, ConstImageView in, ConstImageView out) {
        psnr_b = psnr_luma(in, out);
        return Status{};
    };
    auto m = measure_codec_pair(original, ours, a, reference, b);
    if (!m) return Error{m.error().kind, m.error().message, file, {}};
    const auto& [ma, mb] = *m;
    return std::pair{Measured{{ma.bits_per_pixel, ma.psnr_db, psnr_a, *ma.ssim}, ma.encode, ma.decode},
                     Measured{{mb.bits_per_pixel, mb.psnr_db, psnr_b, *mb.ssim}, mb.encode, mb.decode}};
}

// The project's encoder with these options, and its decoder: one JpegDecoder and one output
// image kept across the timed runs, as TurboJPEG is called with one handle and one pixel buffer
// (a fresh decoder and image per run measure the allocator and first-touch page faults instead:
// see the README's note on the bench's former slow mode).
CoderPair jpeg_coder(const codec::JpegEncodeOptions& o, int decode_threads = 1) {
    struct Kept {
        codec::JpegDecoder decoder;
        Image image;
    };
    auto kept = std::make_shared<Kept>();
    DecodeFn decode = [kept, decode_threads](const Bytes& bytes) -> Result<ConstImageView> {
        codec::JpegDecodeOptions d;
        d.threads = decode_threads;
        if (Status st = kept->decoder.decode(bytes, kept->image, d); !st) return st.error();
        return std::as_const(kept->image).view();
    };
    return byte_coder([o](ConstImageView in) { return codec::encode_jpeg(in, o); }, decode);
}

// Per-stage wall times of our encoder and decoder (JpegEncodeStageTimes, JpegDecodeStageTimes)
// on this image, in ms: the run with the smallest total of 7 (after the timed runs, so warm).
nlohmann::json stage_breakdown(ConstImageView v, const codec::JpegEncodeOptions& options) {
    codec::JpegEncodeOptions o = options;
    codec::JpegEncodeStageTimes et, best_e;
    o.stage_times = &et;
    std::vector<std::uint8_t> bytes;
    double best = 1e300;
    for (int i = 0; i < 7; ++i) {
        auto b = codec::encode_jpeg(v, o);
        if (!b) return {{"encode", nlohmann::json::object()}, {"decode", nlohmann::json::object()}};
        const double total = et.color_s + et.downsample_s + et.dct_s + et.entropy_s;
        if (total < best) best = total, best_e = et, bytes = std::move(*b);
    }
    codec::JpegDecoder decoder;
    Image out;
    codec::JpegDecodeStageTimes dt, best_d;
    codec::JpegDecodeOptions d;
    d.stage_times = &dt;
    best = 1e300;
    for (int i = 0; i < 7; ++i) {
        if (!decoder.decode(bytes, out, d)) break;
        const double total = dt.entropy_s + dt.idct_s + dt.output_s;
        if (total < best) best = total, best_d = dt;
    }
    return {{"encode",
             {{"stage_color_ms", best_e.color_s * 1e3}, {"stage_downsample_ms", best_e.downsample_s * 1e3},
              {"stage_dct_quant_ms", best_e.dct_s * 1e3}, {"stage_entropy_ms", best_e.entropy_s * 1e3}}},
            {"decode",
             {{"stage_entropy_ms", best_d.entropy_s * 1e3}, {"stage_idct_ms", best_d.idct_s * 1e3},
              {"stage_upsample_color_ms", best_d.output_s * 1e3}}}};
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

codec::JpegSubsampling parse_sub(const std::string& s) {
    return s == "444" ? codec::JpegSubsampling::s444
                      : s == "422" ? codec::JpegSubsampling::s422 : codec::JpegSubsampling::s420;
}

// Per (subsampling, quality, codec): sums over the images for the mean rows and the plot.
struct Sum {
    double bpp = 0, psnr_rgb = 0, psnr_y = 0, ssim = 0, mp = 0, enc_s = 0, dec_s = 0, enc_min = 0, dec_min = 0;
    int n = 0;
    void add(const Quality& q, double megapixels, double enc, double dec, double emin = 0, double dmin = 0) {
        bpp += q.bpp, psnr_rgb += q.psnr_rgb, psnr_y += q.psnr_y, ssim += q.ssim;
        mp += megapixels, enc_s += enc, dec_s += dec, enc_min += emin, dec_min += dmin, ++n;
    }
    Quality mean() const { return {bpp / n, psnr_rgb / n, psnr_y / n, ssim / n}; }
};

// The three quality axes of the BD-rate rows: PSNR of RGB, PSNR of luma, and SSIM of luma as
// −10·log10(1 − SSIM) dB (a scale on which the cubic fit of bd_rate_percent is well conditioned).
const char* const kMetrics[] = {"psnr-rgb", "psnr-y", "ssim-y"};

double metric_value(const Quality& q, int metric) {
    return metric == 0 ? q.psnr_rgb : metric == 1 ? q.psnr_y : -10 * std::log10(1 - q.ssim);
}

// Per codec, per image: the points of each metric.
struct MetricCurves {
    std::vector<RdPoint> by_metric[3];
    void add(const Quality& q) {
        for (int m = 0; m < 3; ++m) by_metric[m].push_back({q.bpp, metric_value(q, m)});
    }
};

// "imgtool --rdo --tune psnr" → "rdo --tune psnr"; "imgtool" → "std".
std::string short_name(const std::string& codec) {
    return codec == "imgtool" ? "std" : codec.substr(10);
}

// The variants beyond std / --optimize / --rdo: the tunes and the named table sets, each
// measured at every quality (their BD-rate rows show what each choice gives alone).
struct Variant {
    std::string name;
    codec::JpegEncodeOptions options;
};

std::vector<Variant> extra_variants(const codec::JpegEncodeOptions& base) {
    std::vector<Variant> v;
    auto add = [&](std::string name, bool rdo, std::optional<codec::JpegTune> tune, const char* tables) {
        codec::JpegEncodeOptions o = base;
        o.optimize = true;
        o.rdo = rdo;
        if (tune) o.tune = *tune;
        if (tables) o.base_tables = codec::jpeg::find_quant_tables(tables);
        v.push_back({std::move(name), o});
    };
    // --rdo's defaults are ms-ssim tables and tune ssim: each choice undone alone, and both
    // (the former --rdo), then the tables without the trellis.
    add("imgtool --rdo --tune psnr", true, codec::JpegTune::psnr, nullptr);
    add("imgtool --rdo --quant-table annex-k", true, std::nullopt, "annex-k");
    add("imgtool --rdo --quant-table annex-k --tune psnr", true, codec::JpegTune::psnr, "annex-k");
    add("imgtool --rdo --quant-table robidoux", true, std::nullopt, "robidoux");
    add("imgtool --optimize --quant-table ms-ssim", false, std::nullopt, "ms-ssim");
    add("imgtool --optimize --quant-table robidoux", false, std::nullopt, "robidoux");
    return v;
}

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
        const double mp = double(img8->view().pixel_count()) / 1e6;
        const std::string stem = fs::path(file).filename().string();
        for (const std::string& sub : options.subsamplings) {
            // "gray": the image's BT.601 luma, coded as a one-component file by both sides.
            const bool gray = sub == "gray";
            Image luma;
            if (gray && img8->channels() == 3) {
                auto g = convert_channels(img8->view(), 1);
                if (!g) return g.error();
                luma = std::move(*g);
            }
            const ConstImageView v = luma.empty() ? img8->view() : luma.view();
            const int sub_int = gray ? 0 : std::stoi(sub);
            std::map<std::string, std::vector<RdPoint>> curves;
            std::map<std::string, MetricCurves> metric_curves;
            for (int q : options.qualities) {
                progress.step(stem + " " + sub + " q" + std::to_string(q));
                const std::string key = sub + " q" + std::to_string(q);
                if (!sums.count(key)) order.push_back(key);
                const std::string variant = "q" + std::to_string(q) + " " + sub;
                codec::JpegEncodeOptions o;
                o.quality = q;
                o.subsampling = parse_sub(sub);

                // Ours, standard tables, timed in alternation with TurboJPEG's when it is there.
                std::optional<Measured> ours, tq;
                if (ref) {
                    auto both = measure_pair(v, jpeg_coder(o), turbojpeg_coder(v, q, sub_int), options.timing,
                                             true, file);
                    if (!both) return both.error();
                    ours = std::move(both->first);
                    tq = std::move(both->second);
                } else {
                    auto m = measure(v, jpeg_coder(o), options.timing, true, file);
                    if (!m) return m.error();
                    ours = std::move(*m);
                }
                sums[key]["imgtool"].add(ours->quality, mp, ours->encode.median_s, ours->decode->median_s,
                                         ours->encode.min_s, ours->decode->min_s);
                curves["imgtool"].push_back({ours->quality.bpp, ours->quality.psnr_rgb});
                metric_curves["imgtool"].add(ours->quality);

                // libjpeg-turbo, standard tables (TurboJPEG).
                std::optional<Measurement> ref_enc, ref_dec;
                nlohmann::json ref_extra = nlohmann::json::object();
                if (tq) {
                    ref_enc = megapixels_per_second("turbojpeg", mp, tq->encode);
                    ref_dec = megapixels_per_second("turbojpeg", mp, *tq->decode);
                    ref_extra = quality_json(tq->quality, "reference_");
                    sums[key]["turbojpeg"].add(tq->quality, mp, tq->encode.median_s, tq->decode->median_s,
                                               tq->encode.min_s, tq->decode->min_s);
                    curves["turbojpeg"].push_back({tq->quality.bpp, tq->quality.psnr_rgb});
                }
                const nlohmann::json stages = stage_breakdown(v, o);
                for (const char* op : {"encode", "decode"}) {
                    Record r;
                    r.area = "codec-lossy";
                    r.input = file;
                    r.operation = op;
                    r.variant = variant;
                    const bool is_enc = std::string(op) == "encode";
                    r.measured = megapixels_per_second("imgtool", mp, is_enc ? ours->encode : *ours->decode);
                    r.reference = is_enc ? ref_enc : ref_dec;
                    r.extra = quality_json(ours->quality, "");
                    merge(r.extra, ref_extra);
                    merge(r.extra, stages[op]);
                    report.add(std::move(r));
                }

                // Restart interval of one MCU row, 2 threads (restart-parallel coding): same
                // bytes and pixels as 1 thread, against TurboJPEG (1 thread) as above.
                if (options.threads_row) {
                    codec::JpegEncodeOptions t = o;
                    const int mcu = gray || o.subsampling == codec::JpegSubsampling::s444 ? 8 : 16;
                    t.restart_interval = (v.width() + mcu - 1) / mcu;
                    t.threads = 2;
                    auto tm = measure(v, jpeg_coder(t, 2), options.timing, true, file);
                    if (!tm) return tm.error();
                    for (const char* op : {"encode", "decode"}) {
                        Record r;
                        r.area = "codec-lossy";
                        r.input = file;
                        r.operation = op;
                        r.variant = variant + " rst-row t2";
                        const bool is_enc = std::string(op) == "encode";
                        r.measured = megapixels_per_second("imgtool", mp, is_enc ? tm->encode : *tm->decode);
                        r.reference = is_enc ? ref_enc : ref_dec;
                        r.extra = quality_json(tm->quality, "");
                        report.add(std::move(r));
                    }
                }

                // Optimized Huffman tables: ours (exact length-limited codes) vs libjpeg's.
                o.optimize = true;
                std::optional<Measured> oq, lq;
                if (ref) {
                    auto both = measure_pair(v, jpeg_coder(o), libjpeg_optimized_coder(v, q, sub_int),
                                             options.timing, false, file);
                    if (!both) return both.error();
                    oq = std::move(both->first);
                    lq = std::move(both->second);
                } else {
                    auto m = measure(v, jpeg_coder(o), options.timing, false, file);
                    if (!m) return m.error();
                    oq = std::move(*m);
                }
                sums[key]["imgtool --optimize"].add(oq->quality, mp, oq->encode.median_s, 0);
                curves["imgtool --optimize"].push_back({oq->quality.bpp, oq->quality.psnr_rgb});
                metric_curves["imgtool --optimize"].add(oq->quality);
                std::optional<Timing> ref_opt_encode;
                Record r;
                r.area = "codec-lossy";
                r.input = file;
                r.operation = "encode";
                r.variant = variant + " optimize";
                r.measured = megapixels_per_second("imgtool", mp, oq->encode);
                r.extra = quality_json(oq->quality, "");
                if (lq) {
                    r.reference = megapixels_per_second("libjpeg-opt", mp, lq->encode);
                    merge(r.extra, quality_json(lq->quality, "reference_"));
                    sums[key]["libjpeg -optimize"].add(lq->quality, mp, lq->encode.median_s, 0);
                    curves["libjpeg -optimize"].push_back({lq->quality.bpp, lq->quality.psnr_rgb});
                    metric_curves["libjpeg -optimize"].add(lq->quality);
                    ref_opt_encode = lq->encode;
                }
                report.add(std::move(r));

                // Rate-distortion optimized quantization (trellis), against libjpeg -optimize.
                o.rdo = true;
                auto rq = measure(v, jpeg_coder(o), options.timing, false, file);
                if (!rq) return rq.error();
                sums[key]["imgtool --rdo"].add(rq->quality, mp, rq->encode.median_s, 0);
                curves["imgtool --rdo"].push_back({rq->quality.bpp, rq->quality.psnr_rgb});
                metric_curves["imgtool --rdo"].add(rq->quality);
                Record rr;
                rr.area = "codec-lossy";
                rr.input = file;
                rr.operation = "encode";
                rr.variant = variant + " rdo";
                rr.measured = megapixels_per_second("imgtool", mp, rq->encode);
                rr.extra = quality_json(rq->quality, "");
                if (ref_opt_encode) rr.reference = megapixels_per_second("libjpeg-opt", mp, *ref_opt_encode);
                report.add(std::move(rr));

                // The tunes and table sets (BD-rate rows below; encode rows against libjpeg -optimize).
                for (const Variant& x : extra_variants(o)) {
                    auto xq = measure(v, jpeg_coder(x.options), options.timing, false, file);
                    if (!xq) return xq.error();
                    sums[key][x.name].add(xq->quality, mp, xq->encode.median_s, 0);
                    metric_curves[x.name].add(xq->quality);
                    Record xr;
                    xr.area = "codec-lossy";
                    xr.input = file;
                    xr.operation = "encode";
                    xr.variant = variant + " " + short_name(x.name);
                    xr.measured = megapixels_per_second("imgtool", mp, xq->encode);
                    xr.extra = quality_json(xq->quality, "");
                    if (ref_opt_encode) xr.reference = megapixels_per_second("libjpeg-opt", mp, *ref_opt_encode);
                    report.add(std::move(xr));
                }
                // Progressive (libjpeg's script, tables per scan): ours against TurboJPEG's
                // TJFLAG_PROGRESSIVE, encode and decode (each decoder on its own file).
                codec::JpegEncodeOptions po;
                po.quality = q;
                po.subsampling = o.subsampling;
                po.progressive = true;
                std::optional<Measured> pq, tp;
                if (ref) {
                    auto both = measure_pair(v, jpeg_coder(po), turbojpeg_progressive_coder(v, q, sub_int),
                                             options.timing, true, file);
                    if (!both) return both.error();
                    pq = std::move(both->first);
                    tp = std::move(both->second);
                } else {
                    auto m = measure(v, jpeg_coder(po), options.timing, true, file);
                    if (!m) return m.error();
                    pq = std::move(*m);
                }
                // A row of ours (timing t) against TurboJPEG's progressive file (timing ref_t).
                auto progressive_row = [&](const char* op, const std::string& what, const Measured& m,
                                           const Timing& t, const Timing* ref_t) {
                    Record pr;
                    pr.area = "codec-lossy";
                    pr.input = file;
                    pr.operation = op;
                    pr.variant = variant + what;
                    pr.measured = megapixels_per_second("imgtool", mp, t);
                    pr.extra = quality_json(m.quality, "");
                    if (tp) {
                        pr.reference = megapixels_per_second("turbojpeg", mp, *ref_t);
                        merge(pr.extra, quality_json(tp->quality, "reference_"));
                    }
                    report.add(std::move(pr));
                };
                progressive_row("encode", " progressive", *pq, pq->encode, tp ? &tp->encode : nullptr);
                progressive_row("decode", " progressive", *pq, *pq->decode, tp ? &*tp->decode : nullptr);
                // The same with the scan script chosen by measured size (--optimize-scans): its
                // size and encode time against TurboJPEG's progressive encoder.
                po.optimize_scans = true;
                auto sq = measure(v, jpeg_coder(po), options.timing, false, file);
                if (!sq) return sq.error();
                progressive_row("encode", " progressive optimize-scans", *sq, sq->encode,
                                tp ? &tp->encode : nullptr);
            }
            // Bjøntegaard delta rate of our curves against libjpeg-turbo -optimize: PSNR-RGB rows
            // named by the codec alone, PSNR-Y and SSIM-Y rows with the metric appended.
            if (metric_curves.count("libjpeg -optimize")) {
                std::vector<std::string> tests = {"imgtool", "imgtool --optimize", "imgtool --rdo"};
                for (const Variant& x : extra_variants({})) tests.push_back(x.name);
                for (const std::string& test : tests) {
                    for (int m = 0; m < 3; ++m) {
                        const bool old_row = m == 0 && (test == "imgtool" || test == "imgtool --optimize" ||
                                                        test == "imgtool --rdo");
                        if (old_row) continue;  // the PSNR-RGB rows of std/optimize/rdo: below
                        auto d = bd_rate_percent(metric_curves["libjpeg -optimize"].by_metric[m],
                                                 metric_curves[test].by_metric[m]);
                        if (!d) continue;
                        const std::string label = short_name(test) + " " + kMetrics[m];
                        bd[sub][label].push_back(*d);
                        Record r;
                        r.area = "codec-lossy";
                        r.input = file;
                        r.operation = "bd-rate";
                        r.variant = sub + " " + label;
                        r.measured = {test, "%", *d, {}};
                        r.extra = {{"against", "libjpeg -optimize"}, {"metric", kMetrics[m]}};
                        report.add(std::move(r));
                    }
                }
            }
            if (curves.count("libjpeg -optimize")) {
                for (const char* test : {"imgtool --rdo", "imgtool --optimize", "imgtool"}) {
                    if (auto d = bd_rate_percent(curves["libjpeg -optimize"], curves[test])) {
                        bd[sub][short_name(test)].push_back(*d);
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
            t.min_s = is_enc ? s.enc_min : s.dec_min;
            t.runs = options.timing.runs;
            r.measured = megapixels_per_second("imgtool", s.mp, t);
            r.extra = quality_json(s.mean(), "");
            if (per.count("turbojpeg")) {
                const Sum& ts = per["turbojpeg"];
                Timing tt;
                tt.median_s = is_enc ? ts.enc_s : ts.dec_s;
                tt.min_s = is_enc ? ts.enc_min : ts.dec_min;
                tt.runs = options.timing.runs;
                r.reference = megapixels_per_second("turbojpeg", ts.mp, tt);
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
            r.variant = sub + " " + test;
            r.measured = {test, "%", m / double(values.size()), {}};
            r.extra = {{"against", "libjpeg -optimize"}, {"images", values.size()}};
            report.add(std::move(r));
        }
    }
    // Encode time of each of ours against libjpeg -optimize, summed over images and qualities
    // (the same run, so the machine's load affects both alike): > 1 = slower.
    for (const std::string& sub : options.subsamplings) {
        std::map<std::string, double> seconds;
        for (const std::string& key : order) {
            if (key.rfind(sub + " ", 0) != 0) continue;
            for (const auto& [codec, sum] : sums[key]) seconds[codec] += sum.enc_s;
        }
        if (!(seconds["libjpeg -optimize"] > 0)) continue;
        for (const auto& [codec, t] : seconds) {
            if (codec.rfind("imgtool", 0) != 0) continue;
            Record r;
            r.area = "codec-lossy";
            r.input = "mean";
            r.operation = "time-ratio";
            r.variant = sub + " " + short_name(codec);
            r.measured = {codec, "x", t / seconds["libjpeg -optimize"], {}};
            r.extra = {{"against", "libjpeg -optimize"}};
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
