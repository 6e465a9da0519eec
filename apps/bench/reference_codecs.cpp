// libpng and QOI as in-process references for `imgtool bench codec`.
#include "apps/bench/reference_codecs.hpp"

#include <png.h>

#include <cstdlib>
#include <cstring>

#include "codec/lossless/deflate.hpp"

#if __has_include(<qoi.h>)
#define QOI_IMPLEMENTATION
#define QOI_NO_STDIO
#include <qoi.h>
#define IMGTOOL_HAVE_QOI 1
#else
#define IMGTOOL_HAVE_QOI 0
#endif

namespace imgtool::bench {

namespace {
void append_to_vector(png_structp png, png_bytep data, png_size_t length) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
    out->insert(out->end(), data, data + length);
}
void no_flush(png_structp) {}
}  // namespace

std::optional<std::vector<std::uint8_t>> png_encode(ConstImageView image, int zlib_level) {
    if (image.type() != SampleType::uint8) return std::nullopt;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    if (!png) return std::nullopt;
    png_infop info = png_create_info_struct(png);
    std::vector<std::uint8_t> out;
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, info ? &info : nullptr);
        return std::nullopt;
    }
    png_set_write_fn(png, &out, append_to_vector, no_flush);
    png_set_compression_level(png, zlib_level);
    const int color_type = image.channels() == 1   ? PNG_COLOR_TYPE_GRAY
                           : image.channels() == 2 ? PNG_COLOR_TYPE_GRAY_ALPHA
                           : image.channels() == 3 ? PNG_COLOR_TYPE_RGB
                                                   : PNG_COLOR_TYPE_RGB_ALPHA;
    png_set_IHDR(png, info, png_uint_32(image.width()), png_uint_32(image.height()), 8,
                 color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height(); ++y) {
        png_write_row(png, reinterpret_cast<png_const_bytep>(image.row(y)));
    }
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return out;
}

bool png_decode(const std::vector<std::uint8_t>& data, int channels,
                std::vector<std::uint8_t>& out) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&image, data.data(), data.size())) return false;
    image.format = channels == 4   ? PNG_FORMAT_RGBA
                   : channels == 3 ? PNG_FORMAT_RGB
                   : channels == 2 ? PNG_FORMAT_GA
                                   : PNG_FORMAT_GRAY;
    out.resize(PNG_IMAGE_SIZE(image));
    bool ok = png_image_finish_read(&image, nullptr, out.data(), 0, nullptr) != 0;
    png_image_free(&image);
    return ok;
}

bool qoi_available() { return IMGTOOL_HAVE_QOI != 0; }

#if IMGTOOL_HAVE_QOI
std::optional<std::vector<std::uint8_t>> qoi_encode_image(ConstImageView image) {
    if (image.type() != SampleType::uint8 || image.channels() < 3) return std::nullopt;
    if (image.stride_bytes() != std::ptrdiff_t(image.row_bytes())) return std::nullopt;
    qoi_desc desc{unsigned(image.width()), unsigned(image.height()),
                  static_cast<unsigned char>(image.channels()), QOI_SRGB};
    int len = 0;
    void* p = qoi_encode(image.row(0), &desc, &len);
    if (!p) return std::nullopt;
    std::vector<std::uint8_t> out(static_cast<std::uint8_t*>(p), static_cast<std::uint8_t*>(p) + len);
    std::free(p);
    return out;
}

bool qoi_decode_image(const std::vector<std::uint8_t>& data, int channels,
                      std::vector<std::uint8_t>& out) {
    qoi_desc desc{};
    void* p = qoi_decode(data.data(), int(data.size()), &desc, channels);
    if (!p) return false;
    const std::size_t n = std::size_t(desc.width) * desc.height * std::size_t(channels);
    out.assign(static_cast<std::uint8_t*>(p), static_cast<std::uint8_t*>(p) + n);
    std::free(p);
    return true;
}
#else
std::optional<std::vector<std::uint8_t>> qoi_encode_image(ConstImageView) { return std::nullopt; }
bool qoi_decode_image(const std::vector<std::uint8_t>&, int, std::vector<std::uint8_t>&) {
    return false;
}
#endif

namespace {
template <class T>
Result<Bytes> or_error(std::optional<T> bytes, const char* what) {
    if (!bytes) return make_error(ErrorKind::invalid_argument, std::string(what) + " cannot code this image");
    return std::move(*bytes);
}
}  // namespace

CoderPair png_coder(ConstImageView image, int zlib_level) {
    const int ch = image.channels();
    return byte_coder([zlib_level](ConstImageView in) { return or_error(png_encode(in, zlib_level), "libpng"); },
                      into_buffer([ch](const Bytes& e, Bytes& d) { return png_decode(e, ch, d); }, image,
                                  "libpng could not decode its PNG"));
}

CoderPair qoi_coder(ConstImageView image) {
    const int ch = image.channels();
    return byte_coder([](ConstImageView in) { return or_error(qoi_encode_image(in), "QOI"); },
                      into_buffer([ch](const Bytes& e, Bytes& d) { return qoi_decode_image(e, ch, d); }, image,
                                  "QOI could not decode its file"));
}

CoderPair zlib_coder(ConstImageView image, int level) {
    const std::size_t raw = image.row_bytes() * std::size_t(image.height());
    return byte_coder(
        [level](ConstImageView in) -> Result<Bytes> {
            if (in.stride_bytes() != std::ptrdiff_t(in.row_bytes()))
                return make_error(ErrorKind::invalid_argument, "zlib reference: rows must be packed");
            return codec::deflate_encode(
                {reinterpret_cast<const std::uint8_t*>(in.row(0)), in.row_bytes() * std::size_t(in.height())}, level);
        },
        into_buffer(
            [raw](const Bytes& e, Bytes& d) {
                auto r = codec::deflate_decode(e, raw);
                if (!r) return false;
                d = std::move(*r);
                return true;
            },
            image, "zlib could not inflate its stream"));
}

}  // namespace imgtool::bench
