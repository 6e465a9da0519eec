// The reference rows of `imgtool pipeline` (apps/pipeline/references.hpp), built here in the bench
// module because the libraries are linked here:
//   turbojpeg:qQ[:SUB]  libjpeg-turbo's TurboJPEG API (apps/bench/reference_jpeg.hpp): baseline
//                       JPEG (ITU-T T.81), the standard (Annex K) Huffman tables, quality scaling
//                       of the Annex K quantization tables as libjpeg's jpeg_quality_scaling, the
//                       accurate integer DCT (TJFLAG_ACCURATEDCT); decoded by TurboJPEG too. The
//                       image is prepared as the own JPEG row prepares it (apps/jpeg_options.hpp:
//                       8-bit RGB, alpha refused), so the two rows code the same samples.
//   liq:N[:sS][:fs]     libimagequant: liq_set_max_colors(N), liq_set_speed(S), dithering level 1
//                       (fs) or 0, remapped with liq_write_remapped_image; the palette and the
//                       indices are written as the paletted PNG of the quantize rows
//                       (quantize/paletted_png.hpp), decoded by libpng.
#include <cstdint>
#include <vector>

#include "apps/bench/reference_jpeg.hpp"
#include "apps/jpeg_options.hpp"
#include "apps/pipeline/references.hpp"
#include "quantize/paletted_png.hpp"

#if __has_include(<libimagequant.h>)
#include <libimagequant.h>
#define IMGTOOL_PIPELINE_HAVE_LIQ 1
#else
#define IMGTOOL_PIPELINE_HAVE_LIQ 0
#endif

namespace imgtool::pipeline {

namespace {

using Bytes = std::vector<std::uint8_t>;

Error missing(const std::string& library) {
    return make_error(ErrorKind::unsupported_format,
                      library + " is not linked into imgtool_bench.so (install it and rebuild)");
}

int subsampling_number(codec::JpegSubsampling s) {
    return s == codec::JpegSubsampling::s444 ? 444 : s == codec::JpegSubsampling::s422 ? 422 : 420;
}

Result<Bytes> turbojpeg_encode_row(ConstImageView in, int quality, int subsampling) {
    if (!bench::turbojpeg_available()) return missing("libjpeg-turbo (TurboJPEG)");
    auto img = cli::jpeg_input(in, "");  // 8-bit grey or RGB; alpha refused
    if (!img) return img.error();
    auto out = bench::turbojpeg_encode(img->view(), quality, subsampling);
    if (!out)
        return make_error(ErrorKind::invalid_argument, "TurboJPEG could not encode the image");
    return std::move(*out);
}

Result<Image> turbojpeg_decode_row(std::span<const std::uint8_t> bytes,
                                   const codec::ImageShape& shape) {
    if (!bench::turbojpeg_available()) return missing("libjpeg-turbo (TurboJPEG)");
    const int channels = shape.channels == 1 ? 1 : 3;
    std::vector<std::uint8_t> pixels;
    if (!bench::turbojpeg_decode(Bytes(bytes.begin(), bytes.end()), channels, pixels))
        return make_error(ErrorKind::corrupt_data, "TurboJPEG could not decode the file");
    if (pixels.size() != std::size_t(shape.width) * std::size_t(shape.height) * channels)
        return make_error(ErrorKind::corrupt_data, "TurboJPEG decoded another size");
    auto img =
        Image::create(shape.width, shape.height, channels, SampleType::uint8, ColorSpace::srgb);
    if (!img) return img.error();
    const std::size_t row = std::size_t(shape.width) * channels;
    for (int y = 0; y < shape.height; ++y)
        std::copy_n(pixels.data() + std::size_t(y) * row, row, img->row_as<std::uint8_t>(y));
    return img;
}

#if IMGTOOL_PIPELINE_HAVE_LIQ
// The palette and indices of libimagequant for an 8-bit RGB(A) image.
Result<Bytes> liq_encode_row(ConstImageView in, int colors, int speed, bool dither) {
    if (in.type() != SampleType::uint8 || in.channels() < 3)
        return make_error(ErrorKind::invalid_argument, "libimagequant needs 8-bit RGB or RGBA");
    std::vector<std::uint8_t> rgba(in.pixel_count() * 4);
    std::uint8_t* o = rgba.data();
    for (int y = 0; y < in.height(); ++y) {
        const auto* p = in.row_as<std::uint8_t>(y);
        for (int x = 0; x < in.width(); ++x, p += in.channels(), o += 4) {
            o[0] = p[0];
            o[1] = p[1];
            o[2] = p[2];
            o[3] = in.channels() == 4 ? p[3] : 255;
        }
    }
    liq_attr* attr = liq_attr_create();
    if (!attr) return make_error(ErrorKind::invalid_argument, "liq_attr_create failed");
    liq_set_max_colors(attr, colors);
    liq_set_speed(attr, speed);
    liq_image* image = liq_image_create_rgba(attr, rgba.data(), in.width(), in.height(), 0);
    liq_result* res = nullptr;
    quantize::IndexedImage indexed;
    indexed.width = in.width();
    indexed.height = in.height();
    indexed.palette.has_alpha = in.channels() == 4;
    liq_error status = image ? liq_image_quantize(image, attr, &res) : LIQ_OUT_OF_MEMORY;
    if (status == LIQ_OK) {
        liq_set_dithering_level(res, dither ? 1.0f : 0.0f);
        indexed.indices.resize(in.pixel_count());
        status =
            liq_write_remapped_image(res, image, indexed.indices.data(), indexed.indices.size());
        if (status == LIQ_OK) {
            const liq_palette* pal = liq_get_palette(res);
            for (unsigned i = 0; i < pal->count; ++i)
                indexed.palette.entries.push_back(
                    {pal->entries[i].r, pal->entries[i].g, pal->entries[i].b,
                     in.channels() == 4 ? pal->entries[i].a : std::uint8_t(255)});
        }
        liq_result_destroy(res);
    }
    if (image) liq_image_destroy(image);
    liq_attr_destroy(attr);
    if (status != LIQ_OK)
        return make_error(ErrorKind::invalid_argument,
                          "libimagequant failed (liq_error " + std::to_string(int(status)) + ")");
    return quantize::encode_paletted_png(indexed);
}
#else
Result<Bytes> liq_encode_row(ConstImageView, int, int, bool) { return missing("libimagequant"); }
#endif

CodecRunner make_reference_runner(const CodecSpec& spec) {
    CodecRunner r;
    r.name = spec.text;
    r.extension = spec.extension();
    r.description = spec.description();
    if (spec.kind == CodecKind::turbojpeg) {
        const int q = spec.jpeg.quality, sub = subsampling_number(spec.jpeg.subsampling);
        r.encode = [q, sub](ConstImageView in) { return turbojpeg_encode_row(in, q, sub); };
        r.decode = turbojpeg_decode_row;
    } else if (spec.kind == CodecKind::liq) {
        const int n = spec.liq_colors, speed = spec.liq_speed;
        const bool dither = spec.liq_dither;
        r.encode = [n, speed, dither](ConstImageView in) {
            return liq_encode_row(in, n, speed, dither);
        };
        r.decode = decode_png_rgb;
    } else {
        return make_runner(spec, 0);  // not a reference: the pipeline's own runner
    }
    return r;
}

}  // namespace

}  // namespace imgtool::pipeline

extern "C" __attribute__((visibility("default"))) imgtool::pipeline::ReferenceRunnerFactory
imgtool_pipeline_references_v1() {
    return &imgtool::pipeline::make_reference_runner;
}
