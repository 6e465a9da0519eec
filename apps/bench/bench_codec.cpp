// The lossless codec bench. Every timed run does the operation alone, in memory: encode = chain
// encoding plus container serialisation; decode = container parsing, CRC check and chain
// decoding. Each imgtool result is verified bit-exact before it is reported. The reference for
// the ratio is libpng at zlib level 6 (its default), the target the issue sets. Every coder,
// ours and the references (reference_codecs.hpp), runs through measure_codec (harness.hpp).
#include "apps/bench/bench_codec.hpp"

#include <filesystem>
#include <map>

#include "apps/bench/inputs.hpp"
#include "apps/bench/reference_codecs.hpp"
#include "apps/cli.hpp"
#include "codec/lossless/container.hpp"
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

}  // namespace

Result<Report> run_lossless_codec_bench(const CodecBenchOptions& options) {
    auto files = expand_inputs(options.inputs);
    if (!files) return files.error();
    Report report;
    MeanAccumulator means;
    cli::Progress progress("bench codec", files->size() * (options.chains.size() + 4));
    for (const std::string& file : *files) {
        auto img = read_image(file);
        if (!img) return img.error();
        const double mp = double(img->width()) * img->height() / 1e6;
        const codec::ImageShape shape{img->width(), img->height(), img->channels(), img->type()};
        const std::string stem = fs::path(file).filename().string();

        // References first: the ratio of every chain row is taken against libpng level 6. A
        // reference that cannot code the image (libpng and QOI: 8-bit only) is left out.
        const ConstImageView v = img->view();
        const CodecMeasureOptions measure_options{options.timing, true, false, {}};
        std::optional<Figures> png6;
        auto reference = [&](const std::string& variant, const std::string& name,
                             const CoderPair& coder) -> std::optional<Figures> {
            progress.step(stem + " " + variant);
            auto m = measure_codec(v, coder, measure_options);
            if (!m) return std::nullopt;
            const Figures f{m->bits_per_pixel, m->encode, *m->decode};
            add_rows(report, file, variant, name, mp, f, nullptr, "", {{"bytes", m->bytes}});
            means.add(variant, name, mp, f, nullptr, "");
            return f;
        };
        for (int level : {6, 9}) {
            auto f = reference("png-" + std::to_string(level), "libpng", png_coder(v, level));
            if (level == 6) png6 = f;
        }
        if (qoi_available()) reference("qoi", "qoi", qoi_coder(v));
        reference("zlib-9", "zlib", zlib_coder(v, 9));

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
                     {{"bytes", m->bytes}, {"chain", info->chain.to_string()}});
            means.add(text, "imgtool", mp, f, png6 ? &*png6 : nullptr, "libpng-6");
        }
    }
    progress.done();
    // Mean over the set: mean bpp; throughput = all megapixels / all median seconds.
    for (const std::string& variant : means.order) {
        const auto& s = means.sums[variant];
        Figures f, ref;
        f.bpp = s.bpp / s.n;
        f.encode.median_s = s.enc_s;
        f.decode.median_s = s.dec_s;
        f.encode.runs = f.decode.runs = options.timing.runs;
        ref.bpp = s.ref_bpp / s.n;
        ref.encode.median_s = s.ref_enc_s;
        ref.decode.median_s = s.ref_dec_s;
        ref.encode.runs = ref.decode.runs = options.timing.runs;
        add_rows(report, "mean", variant, s.name, s.mp, f, s.has_ref ? &ref : nullptr, s.ref_name,
                 {{"images", s.n}});
    }
    return report;
}

}  // namespace imgtool::bench
