// The lossless codec bench. Every timed run does the operation alone, in memory: encode = chain
// encoding plus container serialisation; decode = container parsing, CRC check and chain
// decoding. Each imgtool result is verified bit-exact before it is reported. The reference for
// the ratio is libpng at zlib level 6 (its default), the target the issue sets. Every coder,
// ours and the references (reference_codecs.hpp, reference_lossless.hpp), runs through
// measure_codec (harness.hpp), and every one must decode to the input exactly: a reference that
// does not is an error of the bench, not a row. Mean rows: "mean photo" and "mean synthetic" per
// kind of input (inputs.hpp input_kind), then "mean" over all images.
#include "apps/bench/bench_codec.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

#include "apps/bench/bench_plots.hpp"
#include "apps/bench/inputs.hpp"
#include "apps/bench/reference_codecs.hpp"
#include "apps/bench/reference_lossless.hpp"
#include "apps/cli.hpp"
#include "codec/lossless/container.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::bench {

namespace {

namespace fs = std::filesystem;

struct Figures {
    double bpp = 0;
    Timing encode, decode;
};

// Accumulates per-variant totals for the "mean" rows: mean bpp, throughput = total MP / total s.
struct MeanAccumulator {
    struct Sum {
        double bpp = 0, mp = 0, enc_s = 0, dec_s = 0, ref_bpp = 0, ref_enc_s = 0, ref_dec_s = 0;
        int n = 0;
        std::string name, ref_name;
        bool has_ref = false;
    };
    std::vector<std::string> order;
    std::map<std::string, Sum> sums;

    void add(const std::string& variant, const std::string& name, double mp, const Figures& f,
             const Figures* ref, const std::string& ref_name) {
        if (!sums.count(variant)) order.push_back(variant);
        Sum& s = sums[variant];
        s.name = name;
        s.bpp += f.bpp;
        s.mp += mp;
        s.enc_s += f.encode.median_s;
        s.dec_s += f.decode.median_s;
        s.n += 1;
        if (ref) {
            s.has_ref = true;
            s.ref_name = ref_name;
            s.ref_bpp += ref->bpp;
            s.ref_enc_s += ref->encode.median_s;
            s.ref_dec_s += ref->decode.median_s;
        }
    }
};

void add_rows(Report& report, const std::string& input, const std::string& variant,
              const std::string& name, double mp, const Figures& f, const Figures* ref,
              const std::string& ref_name, nlohmann::json extra) {
    for (const char* op : {"encode", "decode"}) {
        Record r;
        r.area = "codec";
        r.input = input;
        r.operation = op;
        r.variant = variant;
        const bool enc = std::string(op) == "encode";
        r.measured = megapixels_per_second(name, mp, enc ? f.encode : f.decode);
        if (ref) r.reference = megapixels_per_second(ref_name, mp, enc ? ref->encode : ref->decode);
        r.extra = extra;
        r.extra["bits_per_pixel"] = f.bpp;
        if (ref) r.extra["reference_bits_per_pixel"] = ref->bpp;
        report.add(std::move(r));
    }
}

// The reference coders of `image` among `names` (the bench's row order), those compiled in and
// able to code it: libpng, QOI and zlib here, CharLS, libwebp and libjxl from
// reference_lossless.hpp.
std::vector<ReferenceCoder> references_for(ConstImageView image, const std::vector<std::string>& names) {
    auto wanted = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
    std::vector<ReferenceCoder> all;
    const bool png_ok = image.type() == SampleType::uint8;
    for (int level : {6, 9})
        if (png_ok) all.push_back({"png-" + std::to_string(level), "libpng", png_coder(image, level)});
    if (qoi_available() && image.type() == SampleType::uint8 && image.channels() >= 3 &&
        image.stride_bytes() == std::ptrdiff_t(image.row_bytes()))
        all.push_back({"qoi", "qoi", qoi_coder(image)});
    all.push_back({"zlib-9", "zlib", zlib_coder(image, 9)});
    for (ReferenceCoder& r : lossless_references(image)) all.push_back(std::move(r));
    if (charls_available() && image.type() == SampleType::uint8 && image.channels() == 3)
        all.push_back({"jpeg-ls-sample", "charls", charls_coder(image, CharlsInterleave::sample)});
    std::vector<ReferenceCoder> out;
    for (ReferenceCoder& r : all)
        if (wanted(r.variant)) out.push_back(std::move(r));
    return out;
}

}  // namespace

std::vector<std::string> lossless_reference_names() {
    return {"png-6", "png-9", "qoi", "zlib-9", "jpeg-ls", "jpeg-ls-sample", "webp", "jxl-e3", "jxl-e7"};
}

Result<Report> run_lossless_codec_bench(const CodecBenchOptions& options) {
    auto files = expand_inputs(options.inputs);
    if (!files) return files.error();
    Report report;
    // The mean rows: per kind ("mean photo", "mean synthetic", in first-seen order), then all.
    std::vector<std::string> mean_names;
    std::map<std::string, MeanAccumulator> means;
    auto add_to_means = [&](const std::string& file, const std::string& variant, const std::string& name, double mp,
                            const Figures& f, const Figures* ref, const std::string& ref_name) {
        for (const std::string& group : {"mean " + input_kind(file), std::string("mean")}) {
            if (!means.count(group)) mean_names.push_back(group);
            means[group].add(variant, name, mp, f, ref, ref_name);
        }
    };
    cli::Progress progress("bench codec", files->size() * (options.chains.size() + options.references.size()));
    for (const std::string& file : *files) {
        auto img = read_image(file);
        if (!img) return img.error();
        const double mp = double(img->width()) * img->height() / 1e6;
        const codec::ImageShape shape{img->width(), img->height(), img->channels(), img->type()};
        const std::string stem = fs::path(file).filename().string();
        const std::string kind = input_kind(file);

        // References first: the ratio of every chain row is taken against libpng level 6. A
        // reference that cannot code the image (libpng, QOI, CharLS, WebP, JPEG XL: 8-bit only)
        // is left out; one that fails on an image it takes, or does not decode it exactly, is an
        // error.
        const ConstImageView v = img->view();
        const CodecMeasureOptions measure_options{options.timing, true, false, {}};
        std::optional<Figures> png6;
        for (const ReferenceCoder& ref : references_for(v, options.references)) {
            progress.step(stem + " " + ref.variant);
            auto m = measure_codec(v, ref.coder, measure_options);
            if (!m) return make_error(m.error().kind, "reference " + ref.variant + ": " + m.error().message, file);
            if (!m->exact)
                return make_error(ErrorKind::corrupt_data, "reference " + ref.variant + " did not decode exactly", file);
            const Figures f{m->bits_per_pixel, m->encode, *m->decode};
            add_rows(report, file, ref.variant, ref.library, mp, f, nullptr, "", {{"bytes", m->bytes}, {"kind", kind}});
            add_to_means(file, ref.variant, ref.library, mp, f, nullptr, "");
            if (ref.variant == "png-6") png6 = f;
        }

        for (const std::string& text : options.chains) {
            progress.step(stem + " " + text);
            if (!codec::is_lossless_preset(text)) {
                auto c = codec::parse_chain(text);
                if (!c) return c.error();
                if (!codec::check_chain(*c, img->type())) continue;  // e.g. diff on float
            } else if (text != "lossless" && img->type() == SampleType::float32) {
                continue;  // the context presets code integer samples only
            }
            // encode = chain encoding + container; decode = parsing, CRC check, chain decoding.
            const CoderPair coder = byte_coder(
                [&](ConstImageView in) -> Result<Bytes> {
                    auto enc = codec::encode_named(in, text);
                    if (!enc) return enc.error();
                    return codec::write_container(shape, img->color_space(), *enc);
                },
                keep_image([](const Bytes& bytes) { return codec::decode_container(bytes); }));
            auto m = measure_codec(v, coder, measure_options);
            if (!m) return m.error();
            if (!m->exact) {
                return make_error(ErrorKind::corrupt_data,
                                  "codec " + text + " did not round-trip bit-exactly", file);
            }
            auto info = codec::read_container_info(m->coded);
            if (!info) return info.error();
            const Figures f{m->bits_per_pixel, m->encode, *m->decode};
            add_rows(report, file, text, "imgtool", mp, f, png6 ? &*png6 : nullptr, "libpng-6",
                     {{"bytes", m->bytes}, {"chain", info->chain.to_string()}, {"kind", kind}});
            add_to_means(file, text, "imgtool", mp, f, png6 ? &*png6 : nullptr, "libpng-6");
        }
    }
    progress.done();
    // "mean" (all images) after the per-kind groups.
    std::stable_partition(mean_names.begin(), mean_names.end(), [](const std::string& g) { return g != "mean"; });
    // Mean over each group: mean bpp; throughput = all megapixels / all median seconds.
    for (const std::string& group : mean_names) {
        MeanAccumulator& acc = means[group];
        for (const std::string& variant : acc.order) {
            const auto& s = acc.sums[variant];
            Figures f, ref;
            f.bpp = s.bpp / s.n;
            f.encode.median_s = s.enc_s;
            f.decode.median_s = s.dec_s;
            f.encode.runs = f.decode.runs = options.timing.runs;
            ref.bpp = s.ref_bpp / s.n;
            ref.encode.median_s = s.ref_enc_s;
            ref.decode.median_s = s.ref_dec_s;
            ref.encode.runs = ref.decode.runs = options.timing.runs;
            nlohmann::json extra{{"images", s.n}};
            if (group != "mean") extra["kind"] = group.substr(5);
            add_rows(report, group, variant, s.name, s.mp, f, s.has_ref ? &ref : nullptr, s.ref_name, extra);
        }
    }
    if (!options.plot.empty()) {
        const std::string svg = lossless_plot_svg(report);
        if (Status st = write_file_atomic(options.plot, std::span(reinterpret_cast<const std::uint8_t*>(svg.data()), svg.size()));
            !st)
            return st.error();
    }
    return report;
}

}  // namespace imgtool::bench
