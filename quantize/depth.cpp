#include "quantize/depth.hpp"

#include "quantize/dither.hpp"

namespace imgtool::quantize {

Result<DepthFormat> parse_depth(std::string_view text) {
    auto bad = [&] {
        return make_error(ErrorKind::invalid_argument,
                          "bad depth '" + std::string(text) +
                              "': use 565, 555, 444, 332, 4444, 5551 or one digit 1-8");
    };
    if (text.empty() || text.size() == 2 || text.size() > 4) return bad();
    int bits[4] = {0, 0, 0, 8};
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] < '1' || text[i] > '8') return bad();
        bits[i] = text[i] - '0';
    }
    if (text.size() == 1) bits[1] = bits[2] = bits[0];
    return DepthFormat{bits[0], bits[1], bits[2], bits[3]};
}

std::string depth_name(const DepthFormat& f) {
    std::string s = std::to_string(f.r) + std::to_string(f.g) + std::to_string(f.b);
    if (f.a != 8) s += std::to_string(f.a);
    return s;
}

Rgba8 reduce_color(Rgba8 c, const DepthFormat& f) {
    return {expand_bits(reduce_bits(c.r, f.r), f.r), expand_bits(reduce_bits(c.g, f.g), f.g),
            expand_bits(reduce_bits(c.b, f.b), f.b), expand_bits(reduce_bits(c.a, f.a), f.a)};
}

namespace {

struct DepthPicker {
    DepthFormat f;
    std::uint32_t pick(Rgba8 c) const { return pack_key(reduce_color(c, f)); }
    Rgba8 colour(std::uint32_t code) const { return unpack_key(code); }
};

struct RgbaSink {
    std::uint8_t* out;
    int channels;
    void put(std::size_t i, std::uint32_t code) {
        const Rgba8 c = unpack_key(code);
        std::uint8_t* p = out + i * std::size_t(channels);
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
        if (channels == 4) p[3] = c.a;
    }
};

float step(int bits) { return 255.0f / float((1 << bits) - 1); }

}  // namespace

Result<Image> reduce_depth(ConstImageView src, const DepthFormat& format, Dither dither,
                           int threads) {
    for (int b : {format.r, format.g, format.b, format.a}) {
        if (b < 1 || b > 8)
            return make_error(ErrorKind::invalid_argument, "bits per channel must be 1..8");
    }
    auto rgb = to_rgb8(src);
    if (!rgb) return rgb.error();
    auto out = Image::create(rgb->width(), rgb->height(), rgb->channels(), SampleType::uint8,
                             src.color_space());
    if (!out) return out.error();
    RgbaSink sink{reinterpret_cast<std::uint8_t*>(out->data()), rgb->channels()};
    dither_image(rgb->view(), dither, {step(format.r), step(format.g), step(format.b)},
                 DepthPicker{format}, sink, threads);
    return std::move(*out);
}

}  // namespace imgtool::quantize
