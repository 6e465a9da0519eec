// Netpbm P1–P6 reader and P5/P6 writer (format and rules: detail/pnm_io.hpp).
#include "color/core/detail/pnm_io.hpp"

#include <algorithm>
#include <cstring>

namespace imgtool::detail {

namespace {

bool is_space(std::uint8_t c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

struct Header {
    int kind = 0;  // 1..6
    std::uint64_t width = 0, height = 0;
    std::uint32_t maxval = 1;
    std::size_t raster = 0;  // offset of the first raster byte (binary) or character (ASCII)
    int channels() const { return kind == 3 || kind == 6 ? 3 : 1; }
    bool ascii() const { return kind <= 3; }
    bool bitmap() const { return kind == 1 || kind == 4; }
    SampleType type() const { return maxval > 255 ? SampleType::uint16 : SampleType::uint8; }
};

Error corrupt(const std::string& name, std::string what, std::size_t offset) {
    Error e = make_error(ErrorKind::corrupt_data, "PNM: " + std::move(what), name);
    e.offset = offset;
    return e;
}

// Skips whitespace and comments from `pos`; returns false at the end of the data.
bool skip_space(std::span<const std::uint8_t> b, std::size_t& pos) {
    while (pos < b.size()) {
        if (b[pos] == '#') {
            while (pos < b.size() && b[pos] != '\n' && b[pos] != '\r') ++pos;
        } else if (is_space(b[pos])) {
            ++pos;
        } else {
            return true;
        }
    }
    return false;
}

// A decimal field of at most 10 digits (values up to 2^32 - 1 after the range check).
Result<std::uint64_t> read_field(std::span<const std::uint8_t> b, std::size_t& pos,
                                 const char* what, const std::string& name) {
    if (!skip_space(b, pos)) return corrupt(name, std::string("header ends before the ") + what, pos);
    const std::size_t start = pos;
    std::uint64_t v = 0;
    while (pos < b.size() && b[pos] >= '0' && b[pos] <= '9') {
        if (pos - start >= 10) return corrupt(name, std::string(what) + " has too many digits", start);
        v = v * 10 + (b[pos] - '0');
        ++pos;
    }
    if (pos == start) return corrupt(name, std::string(what) + " is not a decimal number", start);
    return v;
}

Result<Header> parse_header(std::span<const std::uint8_t> b, const std::string& name,
                            const ImageLimits& limits) {
    if (!looks_like_pnm(b)) return corrupt(name, "no P1..P6 signature", 0);
    Header h;
    h.kind = b[1] - '0';
    std::size_t pos = 2;
    auto w = read_field(b, pos, "width", name);
    if (!w) return w.error();
    auto hh = read_field(b, pos, "height", name);
    if (!hh) return hh.error();
    h.width = *w;
    h.height = *hh;
    if (!h.bitmap()) {
        auto m = read_field(b, pos, "maxval", name);
        if (!m) return m.error();
        if (*m < 1 || *m > 65535) {
            return corrupt(name, "maxval " + std::to_string(*m) + " is outside 1..65535", pos);
        }
        h.maxval = std::uint32_t(*m);
    }
    if (h.width == 0 || h.height == 0) {
        return corrupt(name, "header declares an empty image " + std::to_string(h.width) + "x" +
                                 std::to_string(h.height), pos);
    }
    // Exactly one whitespace byte ends the header of the binary forms.
    if (pos >= b.size() || !is_space(b[pos])) {
        return corrupt(name, "header is not followed by whitespace and the raster", pos);
    }
    h.raster = pos + 1;
    auto size = checked_image_bytes(h.width, h.height, h.channels(), h.type(), limits);
    if (!size) {
        Error e = size.error();
        e.message = "PNM header declares " + std::to_string(h.width) + "x" +
                    std::to_string(h.height) + " pixels: " + e.message;
        e.path = name;
        return e;
    }
    // The raster the header declares must fit in the file (ASCII: at least one character per
    // sample for P1, two — a digit and a separator — for P2/P3, the last separator optional).
    const std::uint64_t samples = h.width * h.height * std::uint64_t(h.channels());
    std::uint64_t need;
    if (h.kind == 4) need = (h.width + 7) / 8 * h.height;
    else if (h.kind == 1) need = samples;
    else if (h.ascii()) need = 2 * samples - 1;
    else need = samples * sample_bytes(h.type());
    const std::uint64_t have = b.size() - h.raster;
    if (need > have) {
        return corrupt(name,
                       "header declares " + std::to_string(h.width) + "x" +
                           std::to_string(h.height) + " pixels, at least " +
                           std::to_string(need) + " bytes of raster, but the file holds " +
                           std::to_string(have) + " after the header (truncated?)",
                       h.raster);
    }
    return h;
}

template <class T>
T rescale(std::uint32_t v, std::uint32_t maxval) {
    constexpr std::uint32_t full = sizeof(T) == 1 ? 255 : 65535;
    if (maxval == full) return T(v);
    return T((std::uint64_t(v) * full + maxval / 2) / maxval);
}

template <class T>
Status decode_raster(std::span<const std::uint8_t> b, const Header& h, Image& img,
                     const std::string& name) {
    const std::size_t n = std::size_t(h.width) * h.height * h.channels();
    T* out = reinterpret_cast<T*>(img.data());
    std::size_t pos = h.raster;
    if (h.kind == 4) {
        const std::size_t row_bytes = (h.width + 7) / 8;
        for (std::uint64_t y = 0; y < h.height; ++y) {
            const std::uint8_t* row = b.data() + pos + y * row_bytes;
            for (std::uint64_t x = 0; x < h.width; ++x) {
                const bool black = (row[x >> 3] >> (7 - (x & 7))) & 1;
                *out++ = black ? 0 : 255;
            }
        }
        return {};
    }
    if (!h.ascii()) {
        const std::uint8_t* p = b.data() + pos;
        for (std::size_t i = 0; i < n; ++i) {
            std::uint32_t v = sizeof(T) == 1 ? p[i] : std::uint32_t(p[2 * i]) << 8 | p[2 * i + 1];
            if (v > h.maxval) {
                return corrupt(name, "sample " + std::to_string(v) + " exceeds maxval " +
                                         std::to_string(h.maxval), pos + i * sizeof(T));
            }
            out[i] = h.maxval == (sizeof(T) == 1 ? 255u : 65535u) ? T(v) : rescale<T>(v, h.maxval);
        }
        return {};
    }
    for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t v;
        if (h.kind == 1) {  // P1: one character per pixel, separators optional
            if (!skip_space(b, pos)) return corrupt(name, "raster ends early", pos);
            if (b[pos] != '0' && b[pos] != '1') return corrupt(name, "P1 sample is not 0 or 1", pos);
            out[i] = b[pos++] == '1' ? 0 : 255;
            continue;
        }
        auto f = read_field(b, pos, "sample", name);
        if (!f) return f.error();
        v = std::uint32_t(std::min<std::uint64_t>(*f, 0xFFFFFFFFu));
        if (v > h.maxval) {
            return corrupt(name, "sample " + std::to_string(*f) + " exceeds maxval " +
                                     std::to_string(h.maxval), pos);
        }
        out[i] = rescale<T>(v, h.maxval);
    }
    return {};
}

}  // namespace

bool looks_like_pnm(std::span<const std::uint8_t> b) {
    return b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && is_space(b[2]);
}

Result<ImageInfo> pnm_probe(std::span<const std::uint8_t> bytes, const std::string& name,
                            const ImageLimits& limits) {
    auto h = parse_header(bytes, name, limits);
    if (!h) return h.error();
    ImageInfo info;
    info.width = int(h->width);
    info.height = int(h->height);
    info.file_channels = info.channels = h->channels();
    for (int c = 0; c < info.channels; ++c) info.channel_names.emplace_back(channel_name(info.channels, c));
    info.type = h->type();
    info.file_sample_type = std::string(to_string(info.type));
    int bits = 1;
    while ((1u << bits) - 1 < h->maxval) ++bits;
    info.bits_per_sample = h->bitmap() ? 1 : bits;
    info.color_space = ColorSpace::unknown;
    info.format = "pnm";
    info.file_bytes = bytes.size();
    return info;
}

Result<Image> pnm_decode(std::span<const std::uint8_t> bytes, const std::string& name,
                         const ImageLimits& limits) {
    auto h = parse_header(bytes, name, limits);
    if (!h) return h.error();
    auto img = Image::create(int(h->width), int(h->height), h->channels(), h->type(),
                             ColorSpace::unknown, limits);
    if (!img) {
        Error e = img.error();
        e.path = name;
        return e;
    }
    Status st = h->type() == SampleType::uint8 ? decode_raster<std::uint8_t>(bytes, *h, *img, name)
                                               : decode_raster<std::uint16_t>(bytes, *h, *img, name);
    if (!st) return st.error();
    return img;
}

namespace {

Status check_writable(ConstImageView image, const std::string& name) {
    const int ch = image.channels();
    if ((ch != 1 && ch != 3) || image.type() == SampleType::float32 || image.empty()) {
        return make_error(ErrorKind::invalid_argument,
                          "PNM stores uint8 or uint16 grey or RGB, not " +
                              std::string(layout_name(ch)) + " " +
                              std::string(to_string(image.type())),
                          name);
    }
    return {};
}

std::string header_of(ConstImageView image) {
    const bool wide = image.type() == SampleType::uint16;
    return std::string(image.channels() == 1 ? "P5\n" : "P6\n") + std::to_string(image.width()) +
           " " + std::to_string(image.height()) + "\n" + (wide ? "65535" : "255") + "\n";
}

// Row y as big-endian 16-bit samples.
void swap_row(ConstImageView image, int y, std::uint8_t* dst) {
    const std::uint16_t* s = image.row_as<std::uint16_t>(y);
    const std::size_t n = image.row_bytes() / 2;
    for (std::size_t i = 0; i < n; ++i) {
        dst[2 * i] = std::uint8_t(s[i] >> 8);
        dst[2 * i + 1] = std::uint8_t(s[i]);
    }
}

}  // namespace

Result<std::vector<std::uint8_t>> pnm_encode(ConstImageView image, const std::string& name) {
    if (Status st = check_writable(image, name); !st) return st.error();
    const std::string header = header_of(image);
    const std::size_t row = image.row_bytes();
    std::vector<std::uint8_t> out(header.size() + row * image.height());
    std::memcpy(out.data(), header.data(), header.size());
    std::uint8_t* dst = out.data() + header.size();
    for (int y = 0; y < image.height(); ++y, dst += row) {
        if (image.type() == SampleType::uint8) std::memcpy(dst, image.row(y), row);
        else swap_row(image, y, dst);
    }
    return out;
}

Status pnm_write(ConstImageView image, const std::string& name, TempFile& out) {
    if (Status st = check_writable(image, name); !st) return st;
    const std::string header = header_of(image);
    if (Status st = out.write({reinterpret_cast<const std::uint8_t*>(header.data()), header.size()}); !st) {
        return st;
    }
    const std::size_t row = image.row_bytes();
    if (image.type() == SampleType::uint8 && std::size_t(image.stride_bytes()) == row) {
        return out.write({reinterpret_cast<const std::uint8_t*>(image.row(0)), row * image.height()});
    }
    std::vector<std::uint8_t> buf;
    const int rows_per_write = int(std::max<std::size_t>(1, (256u << 10) / row));
    buf.resize(row * std::size_t(rows_per_write));
    for (int y0 = 0; y0 < image.height(); y0 += rows_per_write) {
        const int n = std::min(rows_per_write, image.height() - y0);
        for (int y = 0; y < n; ++y) {
            std::uint8_t* dst = buf.data() + std::size_t(y) * row;
            if (image.type() == SampleType::uint8) std::memcpy(dst, image.row(y0 + y), row);
            else swap_row(image, y0 + y, dst);
        }
        if (Status st = out.write({buf.data(), row * std::size_t(n)}); !st) return st;
    }
    return {};
}

}  // namespace imgtool::detail
