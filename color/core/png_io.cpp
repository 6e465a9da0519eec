// PNG through libpng (rules: detail/png_io.hpp). libpng reports errors by longjmp: every
// setjmp frame below holds only trivially destructible locals, and C++ objects live in the
// callers, so no destructor is skipped.
#include "color/core/detail/png_io.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>

namespace imgtool::detail {

namespace {

constexpr const char* kTagKey = "imgtool:ColorSpace";

struct IoState {
    const std::uint8_t* data = nullptr;
    std::size_t size = 0, pos = 0;
    std::vector<std::uint8_t>* out = nullptr;
    char message[256] = {};
};

void on_error(png_structp png, png_const_charp msg) {
    auto* s = static_cast<IoState*>(png_get_error_ptr(png));
    std::snprintf(s->message, sizeof s->message, "%s", msg ? msg : "libpng error");
    png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

void on_read(png_structp png, png_bytep out, png_size_t n) {
    auto* s = static_cast<IoState*>(png_get_io_ptr(png));
    if (n > s->size - s->pos) png_error(png, "data ends inside a chunk (truncated file)");
    std::memcpy(out, s->data + s->pos, n);
    s->pos += n;
}
void on_write(png_structp png, png_bytep data, png_size_t n) {
    auto* s = static_cast<IoState*>(png_get_io_ptr(png));
    s->out->insert(s->out->end(), data, data + n);
}
void on_flush(png_structp) {}

struct ReadHandles {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~ReadHandles() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

// What the header says, after the read transforms.
struct PngHeader {
    png_uint_32 width = 0, height = 0;
    int channels = 0;      // after expansion
    int bit_depth = 0;     // 8 or 16 after expansion
    int file_bits = 0;     // as stored
    ColorSpace tag = ColorSpace::srgb;
};

ColorSpace tag_of(png_structp png, png_infop info) {
    png_textp text = nullptr;
    int n = 0;
    png_get_text(png, info, &text, &n);
    for (int i = 0; i < n; ++i) {
        if (std::strcmp(text[i].key, kTagKey) == 0 && text[i].text) {
            if (auto cs = parse_color_space(text[i].text)) return *cs;
        }
    }
    if (png_get_valid(png, info, PNG_INFO_sRGB)) return ColorSpace::srgb;
    double gamma = 0;
    if (png_get_gAMA(png, info, &gamma)) {
        // gAMA stores the encoding exponent: 1.0 linear, 1/2.2 ≈ 0.45455 a display gamma.
        return std::fabs(gamma - 1.0) < 1e-3 ? ColorSpace::linear_srgb : ColorSpace::unknown;
    }
    return ColorSpace::srgb;
}

// png_read_info and the transforms; false (message in the state) on a libpng error.
bool read_header(png_structp png, png_infop info, PngHeader* h) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_read_info(png, info);
    int color_type = 0, interlace = 0;
    png_get_IHDR(png, info, &h->width, &h->height, &h->file_bits, &color_type, &interlace,
                 nullptr, nullptr);
    if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (color_type == PNG_COLOR_TYPE_GRAY && h->file_bits < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    if (h->file_bits == 16) png_set_swap(png);  // host order (little-endian x86-64)
    if (interlace != PNG_INTERLACE_NONE) png_set_interlace_handling(png);
    png_read_update_info(png, info);
    h->channels = png_get_channels(png, info);
    h->bit_depth = png_get_bit_depth(png, info);
    h->tag = tag_of(png, info);
    return true;
}

bool read_rows(png_structp png, png_infop info, png_bytep* rows) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_read_image(png, rows);
    png_read_end(png, info);
    return true;
}

Error png_error_of(const IoState& s, const std::string& name, const char* stage) {
    Error e = make_error(ErrorKind::corrupt_data,
                         std::string("PNG: ") + stage + ": " + s.message, name);
    e.offset = s.pos;
    return e;
}

// Every chunk's declared length (PNG §5.3: 4-byte length, 4-byte type, data, 4-byte CRC) must fit
// in the file: libpng allocates a text chunk's buffer from its length before reading it (found by
// fuzz_pnm_png: 1.9 GB for a 300-byte file, tests/fuzz/regressions/pnm_png/). Walks to IEND.
Status check_chunk_lengths(std::span<const std::uint8_t> b, const std::string& name) {
    std::size_t pos = 8;
    while (pos + 8 <= b.size()) {
        const std::uint64_t len = std::uint64_t(b[pos]) << 24 | std::uint64_t(b[pos + 1]) << 16 |
                                  std::uint64_t(b[pos + 2]) << 8 | b[pos + 3];
        const bool iend = std::memcmp(&b[pos + 4], "IEND", 4) == 0;
        if (len > b.size() - pos - 8 || b.size() - pos - 8 - len < 4) {
            std::string type(reinterpret_cast<const char*>(&b[pos + 4]), 4);
            for (char c : type) {
                if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'))) type = "?";
            }
            Error e = make_error(ErrorKind::corrupt_data,
                                 "PNG: chunk " + type + " at byte " + std::to_string(pos) + " declares " +
                                     std::to_string(len) + " bytes of data, the file holds " +
                                     std::to_string(b.size() - pos - 8) +
                                     " after its header (truncated or corrupt)",
                                 name);
            e.offset = pos;
            return e;
        }
        pos += 12 + std::size_t(len);
        if (iend) return {};
    }
    return {};  // no IEND: libpng reports the truncation where it finds it
}

Result<PngHeader> open(std::span<const std::uint8_t> bytes, const std::string& name,
                       const ImageLimits& limits, ReadHandles& hs, IoState& state) {
    if (!looks_like_png(bytes)) {
        return make_error(ErrorKind::corrupt_data, "PNG: no PNG signature", name);
    }
    if (Status st = check_chunk_lengths(bytes, name); !st) return st.error();
    state.data = bytes.data();
    state.size = bytes.size();
    hs.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, on_error, on_warning);
    if (!hs.png) return make_error(ErrorKind::limit_exceeded, "PNG: out of memory", name);
    hs.info = png_create_info_struct(hs.png);
    if (!hs.info) return make_error(ErrorKind::limit_exceeded, "PNG: out of memory", name);
    png_set_read_fn(hs.png, &state, on_read);
    png_set_user_limits(hs.png, 0x7fffffff, 0x7fffffff);
    // Decompressed text (zTXt, iTXt) gets at most 1 MB more than the file; at most 1000
    // ancillary chunks.
    png_set_chunk_malloc_max(hs.png, std::min<std::size_t>(bytes.size() + (1u << 20), 64u << 20));
    png_set_chunk_cache_max(hs.png, 1000);
    PngHeader h;
    if (!read_header(hs.png, hs.info, &h)) return png_error_of(state, name, "bad header");
    if ((h.channels < 1 || h.channels > 4) || (h.bit_depth != 8 && h.bit_depth != 16)) {
        return make_error(ErrorKind::unsupported_format,
                          "PNG: unexpected layout after expansion (" +
                              std::to_string(h.channels) + " channels, " +
                              std::to_string(h.bit_depth) + " bits)",
                          name);
    }
    const SampleType type = h.bit_depth == 16 ? SampleType::uint16 : SampleType::uint8;
    if (auto size = checked_image_bytes(h.width, h.height, h.channels, type, limits); !size) {
        Error e = size.error();
        e.message = "PNG header declares " + std::to_string(h.width) + "x" +
                    std::to_string(h.height) + " pixels in a " + std::to_string(bytes.size()) +
                    "-byte file: " + e.message;
        e.path = name;
        return e;
    }
    return h;
}

}  // namespace

bool looks_like_png(std::span<const std::uint8_t> b) {
    return b.size() >= 8 && png_sig_cmp(b.data(), 0, 8) == 0;
}

Result<ImageInfo> png_probe(std::span<const std::uint8_t> bytes, const std::string& name,
                            const ImageLimits& limits) {
    ReadHandles hs;
    IoState state;
    auto h = open(bytes, name, limits, hs, state);
    if (!h) return h.error();
    ImageInfo info;
    info.width = int(h->width);
    info.height = int(h->height);
    info.file_channels = info.channels = h->channels;
    for (int c = 0; c < h->channels; ++c) info.channel_names.emplace_back(channel_name(h->channels, c));
    info.type = h->bit_depth == 16 ? SampleType::uint16 : SampleType::uint8;
    info.file_sample_type = std::string(to_string(info.type));
    info.bits_per_sample = h->file_bits;
    info.color_space = h->tag;
    info.format = "png";
    info.file_bytes = bytes.size();
    return info;
}

Result<Image> png_decode(std::span<const std::uint8_t> bytes, const std::string& name,
                         const ImageLimits& limits) {
    ReadHandles hs;
    IoState state;
    auto h = open(bytes, name, limits, hs, state);
    if (!h) return h.error();
    const SampleType type = h->bit_depth == 16 ? SampleType::uint16 : SampleType::uint8;
    auto img = Image::create(int(h->width), int(h->height), h->channels, type, h->tag, limits);
    if (!img) {
        Error e = img.error();
        e.path = name;
        return e;
    }
    std::vector<png_bytep> rows(h->height);
    for (png_uint_32 y = 0; y < h->height; ++y) rows[y] = reinterpret_cast<png_bytep>(img->row(int(y)));
    if (!read_rows(hs.png, hs.info, rows.data())) return png_error_of(state, name, "cannot decode");
    return img;
}

namespace {

struct WriteHandles {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~WriteHandles() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

struct WriteJob {
    png_uint_32 width, height;
    int bit_depth, color_type, level;
    ColorSpace tag;
    png_text* text;
    int text_count;
    png_bytep* rows;
};

bool write_all(png_structp png, png_infop info, const WriteJob* j) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_IHDR(png, info, j->width, j->height, j->bit_depth, j->color_type, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, j->level);
    if (j->tag == ColorSpace::srgb) png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    if (j->tag == ColorSpace::linear_srgb) png_set_gAMA(png, info, 1.0);
    png_set_text(png, info, j->text, j->text_count);
    png_write_info(png, info);
    if (j->bit_depth == 16) png_set_swap(png);
    png_write_image(png, j->rows);
    png_write_end(png, info);
    return true;
}

int level_of(const std::string& compression) {
    std::string s = compression;
    if (s.rfind("zip:", 0) == 0) s = s.substr(4);
    if (s.size() == 1 && s[0] >= '0' && s[0] <= '9') return s[0] - '0';
    return 6;
}

}  // namespace

Result<std::vector<std::uint8_t>> png_encode(ConstImageView image, const std::string& name,
                                             const WriteOptions& options) {
    if (image.empty() || image.type() == SampleType::float32 || image.channels() < 1 ||
        image.channels() > 4) {
        return make_error(ErrorKind::invalid_argument,
                          "PNG stores 1 to 4 channels of uint8 or uint16", name);
    }
    static constexpr int kColorTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                          PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
    std::vector<std::uint8_t> out;
    out.reserve(image.row_bytes() * image.height() / 2 + 1024);
    IoState state;
    state.out = &out;
    WriteHandles hs;
    hs.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, on_error, on_warning);
    if (!hs.png) return make_error(ErrorKind::write_failed, "PNG: out of memory", name);
    hs.info = png_create_info_struct(hs.png);
    if (!hs.info) return make_error(ErrorKind::write_failed, "PNG: out of memory", name);
    png_set_write_fn(hs.png, &state, on_write, on_flush);

    std::string tag(to_string(image.color_space()));
    char key_tag[] = "imgtool:ColorSpace", key_sw[] = "Software", sw[] = "imgtool";
    png_text text[2] = {};
    text[0].compression = PNG_TEXT_COMPRESSION_NONE;
    text[0].key = key_tag;
    text[0].text = tag.data();
    text[1].compression = PNG_TEXT_COMPRESSION_NONE;
    text[1].key = key_sw;
    text[1].text = sw;
    std::vector<png_bytep> rows(image.height());
    for (int y = 0; y < image.height(); ++y) {
        rows[y] = const_cast<png_bytep>(reinterpret_cast<const png_byte*>(image.row(y)));
    }
    const WriteJob job{png_uint_32(image.width()), png_uint_32(image.height()),
                       image.type() == SampleType::uint16 ? 16 : 8,
                       kColorTypes[image.channels() - 1], level_of(options.compression),
                       image.color_space(), text, 2, rows.data()};
    if (!write_all(hs.png, hs.info, &job)) {
        return make_error(ErrorKind::write_failed, std::string("PNG: cannot encode: ") + state.message,
                          name);
    }
    return out;
}

}  // namespace imgtool::detail
