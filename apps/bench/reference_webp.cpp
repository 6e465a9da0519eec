// Lossless WebP (VP8L) by libwebp as a reference of `imgtool bench codec --lossless`:
// WebPConfig with lossless = 1, method = 4 and quality = 75 (libwebp's defaults: in lossless
// mode quality is the effort of the entropy search), exact = 1 (RGB under alpha = 0 is kept, so
// the decode is exact in every sample), no multi-threading (thread_level 0). See
// reference_lossless.hpp.
#include "apps/bench/reference_lossless.hpp"

#if IMGTOOL_HAVE_WEBP
#include <webp/decode.h>
#include <webp/encode.h>
#endif

namespace imgtool::bench {

#if IMGTOOL_HAVE_WEBP

bool webp_available() { return true; }

CoderPair webp_coder(ConstImageView image) {
    auto encode = [](ConstImageView in) -> Result<Bytes> {
        if (in.type() != SampleType::uint8 || (in.channels() != 3 && in.channels() != 4))
            return make_error(ErrorKind::invalid_argument, "WebP reference: 8-bit RGB or RGBA only");
        WebPConfig config;
        if (!WebPConfigInit(&config)) return make_error(ErrorKind::invalid_argument, "libwebp: version mismatch");
        config.lossless = 1;
        config.method = 4;
        config.quality = 75;
        config.exact = 1;
        config.thread_level = 0;
        if (!WebPValidateConfig(&config)) return make_error(ErrorKind::invalid_argument, "libwebp: invalid config");
        WebPPicture picture;
        if (!WebPPictureInit(&picture)) return make_error(ErrorKind::invalid_argument, "libwebp: version mismatch");
        picture.use_argb = 1;  // the lossless coder works on ARGB
        picture.width = in.width();
        picture.height = in.height();
        const auto* rgb = reinterpret_cast<const std::uint8_t*>(in.row(0));
        const int stride = int(in.stride_bytes());
        const int imported = in.channels() == 4 ? WebPPictureImportRGBA(&picture, rgb, stride)
                                                : WebPPictureImportRGB(&picture, rgb, stride);
        if (!imported) {
            WebPPictureFree(&picture);
            return make_error(ErrorKind::invalid_argument, "libwebp could not import the pixels");
        }
        WebPMemoryWriter writer;
        WebPMemoryWriterInit(&writer);
        picture.writer = WebPMemoryWrite;
        picture.custom_ptr = &writer;
        const int ok = WebPEncode(&config, &picture);
        const int error = picture.error_code;
        WebPPictureFree(&picture);
        Bytes out(writer.mem, writer.mem + writer.size);
        WebPMemoryWriterClear(&writer);
        if (!ok)
            return make_error(ErrorKind::invalid_argument, "libwebp could not encode (error " + std::to_string(error) + ")");
        return out;
    };
    const int channels = image.channels();
    const std::size_t row_bytes = image.row_bytes(), size = row_bytes * std::size_t(image.height());
    auto decode = [channels, row_bytes, size](const Bytes& bytes, Bytes& pixels) {
        pixels.resize(size);
        const std::uint8_t* p =
            channels == 4 ? WebPDecodeRGBAInto(bytes.data(), bytes.size(), pixels.data(), size, int(row_bytes))
                          : WebPDecodeRGBInto(bytes.data(), bytes.size(), pixels.data(), size, int(row_bytes));
        return p != nullptr;
    };
    return byte_coder(encode, into_buffer(decode, image, "libwebp could not decode its WebP file"));
}

#else

bool webp_available() { return false; }

CoderPair webp_coder(ConstImageView image) {
    return byte_coder(
        [](ConstImageView) -> Result<Bytes> {
            return make_error(ErrorKind::invalid_argument, "built without libwebp (libwebp-dev)");
        },
        into_buffer([](const Bytes&, Bytes&) { return false; }, image, "built without libwebp"));
}

#endif

}  // namespace imgtool::bench
