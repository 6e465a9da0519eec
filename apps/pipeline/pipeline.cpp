// Running one codec of the pipeline (see pipeline.hpp).
#include "apps/pipeline/pipeline.hpp"

#include <chrono>
#include <exception>

#include "apps/jpeg_options.hpp"
#include "apps/pipeline/references.hpp"
#include "codec/jpeg/jpeg_decoder.hpp"
#include "codec/lossless/container.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"
#include "color/image_difference.hpp"
#include "quantize/depth.hpp"
#include "quantize/paletted_png.hpp"
#include "quantize/quantizer.hpp"

namespace imgtool::pipeline {

namespace {

using Bytes = std::vector<std::uint8_t>;

// The decoded image must stand for the input: same width and height (channels are compared
// by the metrics).
Status check_shape(const Image& img, const codec::ImageShape& shape, const std::string& what) {
    if (img.width() != shape.width || img.height() != shape.height)
        return make_error(ErrorKind::corrupt_data,
                          what + " decoded to " + std::to_string(img.width()) + "x" +
                              std::to_string(img.height()) + ", not " +
                              std::to_string(shape.width) + "x" + std::to_string(shape.height));
    return Status::success();
}

// ---- depth reduction as packed words ----

// Field widths of a packed pixel, R first (the high bits).
struct PackedLayout {
    int bits[4] = {8, 8, 8, 0};
    int fields = 3;
    int bytes = 3;  // per pixel
};

PackedLayout packed_layout(const quantize::DepthFormat& f, int channels) {
    PackedLayout l;
    l.bits[0] = f.r;
    l.bits[1] = f.g;
    l.bits[2] = f.b;
    l.fields = channels == 4 ? 4 : 3;
    l.bits[3] = channels == 4 ? f.a : 0;
    const int total = l.bits[0] + l.bits[1] + l.bits[2] + l.bits[3];
    l.bytes = (total + 7) / 8;
    return l;
}

Result<Bytes> encode_depth(ConstImageView input, const quantize::DepthFormat& f,
                           quantize::Dither dither, int threads) {
    auto reduced = quantize::reduce_depth(input, f, dither, threads);
    if (!reduced) return reduced.error();
    const int ch = reduced->channels();
    const PackedLayout l = packed_layout(f, ch);
    Bytes out(std::size_t(reduced->width()) * std::size_t(reduced->height()) *
              std::size_t(l.bytes));
    std::uint8_t* o = out.data();
    for (int y = 0; y < reduced->height(); ++y) {
        const auto* p = reduced->row_as<std::uint8_t>(y);
        for (int x = 0; x < reduced->width(); ++x, p += ch) {
            std::uint32_t word = 0;
            for (int c = 0; c < l.fields; ++c)
                word = word << l.bits[c] | quantize::reduce_bits(p[c], l.bits[c]);
            for (int b = 0; b < l.bytes; ++b) *o++ = std::uint8_t(word >> (8 * b));
        }
    }
    return out;
}

Result<Image> decode_depth(std::span<const std::uint8_t> bytes, const codec::ImageShape& shape,
                           const quantize::DepthFormat& f) {
    const int ch = shape.channels == 4 ? 4 : 3;
    const PackedLayout l = packed_layout(f, ch);
    const std::size_t pixels = std::size_t(shape.width) * std::size_t(shape.height);
    if (bytes.size() != pixels * std::size_t(l.bytes))
        return make_error(ErrorKind::corrupt_data, "packed " + quantize::depth_name(f) + ": " +
                                                       std::to_string(bytes.size()) +
                                                       " bytes for " + std::to_string(pixels) +
                                                       " pixels of " + std::to_string(l.bytes) +
                                                       " bytes");
    auto img = Image::create(shape.width, shape.height, ch, SampleType::uint8, ColorSpace::srgb);
    if (!img) return img.error();
    const std::uint8_t* in = bytes.data();
    for (int y = 0; y < shape.height; ++y) {
        auto* p = img->row_as<std::uint8_t>(y);
        for (int x = 0; x < shape.width; ++x, p += ch) {
            std::uint32_t word = 0;
            for (int b = 0; b < l.bytes; ++b) word |= std::uint32_t(*in++) << (8 * b);
            int shift = 0;
            for (int c = l.fields - 1; c >= 0; --c) {
                const std::uint32_t q = word >> shift & ((1u << l.bits[c]) - 1);
                p[c] = quantize::expand_bits(std::uint8_t(q), l.bits[c]);
                shift += l.bits[c];
            }
        }
    }
    return img;
}

// ---- the other codecs ----

// A chain, or (no chain) the preset of that name.
Result<Bytes> encode_itc(ConstImageView input, const std::optional<codec::Chain>& chain, const std::string& preset) {
    auto enc = chain ? codec::encode_chain(input, *chain) : codec::encode_named(input, preset);
    if (!enc) return enc.error();
    const codec::ImageShape shape{input.width(), input.height(), input.channels(), input.type()};
    return codec::write_container(shape, input.color_space(), *enc);
}

Result<Bytes> encode_quantized(ConstImageView input, quantize::QuantizeOptions o, int threads) {
    o.threads = threads;
    auto indexed = quantize::quantize_image(input, o);
    if (!indexed) return indexed.error();
    return quantize::encode_paletted_png(*indexed);
}

}  // namespace

// PNG (plain or paletted) back to pixels with libpng; the palette is expanded to RGB(A). A
// palette of an RGBA image whose entries are all opaque has no tRNS chunk and reads as RGB:
// the alpha it stands for (opaque) is added back.
Result<Image> decode_png_rgb(std::span<const std::uint8_t> bytes, const codec::ImageShape& shape) {
    auto img = decode_image(bytes, "png");
    if (!img) return img.error();
    if (img->channels() == 3 && shape.channels == 4) {
        auto rgba = convert_channels(img->view(), 4);
        if (!rgba) return rgba.error();
        img = std::move(*rgba);
    }
    img->set_color_space(ColorSpace::srgb);
    return img;
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

CodecRunner make_runner(const CodecSpec& spec, int threads, int channels) {
    CodecRunner r;
    r.name = spec.text;
    r.extension = spec.extension(channels);
    r.description = spec.description();
    switch (spec.kind) {
        case CodecKind::jpeg: {
            const codec::JpegEncodeOptions o = spec.jpeg;
            r.encode = [o](ConstImageView in) -> Result<Bytes> {
                // The CLI's preparation: 8-bit grey or RGB; alpha is refused (JPEG has none).
                auto img = cli::jpeg_input(in, "");
                if (!img) return img.error();
                return codec::encode_jpeg(img->view(), o);
            };
            r.decode = [](std::span<const std::uint8_t> b, const codec::ImageShape&) {
                return codec::decode_jpeg(b);
            };
            break;
        }
        case CodecKind::chain: {
            const std::optional<codec::Chain> chain = spec.chain;
            r.encode = [chain, preset = spec.text](ConstImageView in) { return encode_itc(in, chain, preset); };
            r.decode = [](std::span<const std::uint8_t> b, const codec::ImageShape&) {
                return codec::decode_container(b);
            };
            break;
        }
        case CodecKind::png: {
            WriteOptions o;
            o.compression = std::to_string(spec.png_level);
            r.encode = [o](ConstImageView in) { return encode_image(in, "png", o); };
            r.decode = [](std::span<const std::uint8_t> b, const codec::ImageShape& s) {
                return decode_png_rgb(b, s);
            };
            break;
        }
        case CodecKind::quantize: {
            const quantize::QuantizeOptions o = spec.quantize;
            r.encode = [o, threads](ConstImageView in) { return encode_quantized(in, o, threads); };
            r.decode = [](std::span<const std::uint8_t> b, const codec::ImageShape& s) {
                return decode_png_rgb(b, s);
            };
            break;
        }
        case CodecKind::depth: {
            const quantize::DepthFormat f = spec.depth;
            const quantize::Dither d = spec.dither;
            r.encode = [f, d, threads](ConstImageView in) {
                return encode_depth(in, f, d, threads);
            };
            r.decode = [f](std::span<const std::uint8_t> b, const codec::ImageShape& s) {
                return decode_depth(b, s, f);
            };
            break;
        }
        case CodecKind::turbojpeg:
        case CodecKind::liq:
            return reference_runner(spec, channels);
        case CodecKind::sequence: {
            const std::string why =
                "codec '" + spec.text + "' codes a frame sequence (--frames A:B), not one image";
            r.encode = [why](ConstImageView) -> Result<Bytes> {
                return make_error(ErrorKind::invalid_argument, why);
            };
            r.decode = [why](std::span<const std::uint8_t>,
                             const codec::ImageShape&) -> Result<Image> {
                return make_error(ErrorKind::invalid_argument, why);
            };
            break;
        }
    }
    return r;
}

CodecRecord run_codec(ConstImageView input, const CodecRunner& runner, bool want_map) {
    CodecRecord rec;
    rec.codec = runner.name;
    rec.extension = runner.extension;
    rec.description = runner.description;
    auto fail = [&](const char* stage, Error e) {
        rec.failed_stage = stage;
        rec.error = std::move(e);
        return std::move(rec);
    };
    const char* stage = "encode";
    try {
        auto t0 = std::chrono::steady_clock::now();
        auto coded = runner.encode(input);
        rec.encode_s = seconds_since(t0);
        if (!coded) return fail(stage, coded.error());
        rec.coded = std::move(*coded);
        rec.bits_per_pixel = 8.0 * double(rec.coded.size()) / double(input.pixel_count());

        stage = "decode";
        const codec::ImageShape shape{input.width(), input.height(), input.channels(),
                                      input.type()};
        t0 = std::chrono::steady_clock::now();
        auto decoded = runner.decode(rec.coded, shape);
        rec.decode_s = seconds_since(t0);
        if (!decoded) return fail(stage, decoded.error());
        if (Status st = check_shape(*decoded, shape, runner.name); !st)
            return fail(stage, st.error());
        rec.decoded = std::move(*decoded);

        stage = "compare";
        const ConstImageView out = rec.decoded.view();
        if (out.channels() != input.channels() || out.type() != input.type())
            return fail(stage,
                        make_error(ErrorKind::size_mismatch,
                                   "decoded to " + std::to_string(out.channels()) +
                                       " channel(s) of " + std::string(to_string(out.type())) +
                                       ", the input has " + std::to_string(input.channels()) +
                                       " of " + std::string(to_string(input.type()))));
        rec.exact = same_pixels(input, out);
        auto err = error_stats(input, out);
        if (!err) return fail(stage, err.error());
        rec.psnr_db = err->psnr_db;
        auto s = ssim(input, out);
        if (!s) return fail(stage, s.error());
        rec.ssim = *s;
        auto de = color::delta_e2000_compare(input, out, "srgb", "srgb", want_map);
        if (!de) return fail(stage, de.error());
        rec.delta_e_mean = de->stats.mean;
        rec.delta_e_p95 = de->stats.p95;
        rec.delta_e_max = de->stats.max;
        rec.delta_e_map = std::move(de->map);
    } catch (const std::exception& e) {
        return fail(stage,
                    make_error(ErrorKind::invalid_argument, std::string("exception: ") + e.what()));
    }
    return rec;
}

}  // namespace imgtool::pipeline
