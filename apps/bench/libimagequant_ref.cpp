#include "apps/bench/libimagequant_ref.hpp"

#include <memory>

#if __has_include(<libimagequant.h>)
#include <libimagequant.h>
#define IMGTOOL_HAVE_LIQ 1
#else
#define IMGTOOL_HAVE_LIQ 0
#endif

namespace imgtool::bench {

bool libimagequant_available() { return IMGTOOL_HAVE_LIQ != 0; }

LiqInput make_liq_input(ConstImageView v) {
    LiqInput in;
    in.width = v.width();
    in.height = v.height();
    in.rgba.resize(v.pixel_count() * 4);
    std::uint8_t* out = in.rgba.data();
    for (int y = 0; y < v.height(); ++y) {
        const auto* p = v.row_as<std::uint8_t>(y);
        for (int x = 0; x < v.width(); ++x, p += v.channels(), out += 4) {
            out[0] = p[0];
            out[1] = p[1];
            out[2] = p[2];
            out[3] = v.channels() == 4 ? p[3] : 255;
        }
    }
    return in;
}

#if IMGTOOL_HAVE_LIQ
std::optional<std::vector<std::uint8_t>> liq_quantize(const LiqInput& in, int colors, int speed,
                                                      bool dither, int channels,
                                                      int* palette_size) {
    liq_attr* attr = liq_attr_create();
    if (!attr) return std::nullopt;
    std::optional<std::vector<std::uint8_t>> result;
    liq_set_max_colors(attr, colors);
    liq_set_speed(attr, speed);
    liq_image* image = liq_image_create_rgba(attr, in.rgba.data(), in.width, in.height, 0);
    liq_result* res = nullptr;
    if (image && liq_image_quantize(image, attr, &res) == LIQ_OK) {
        liq_set_dithering_level(res, dither ? 1.0f : 0.0f);
        std::vector<std::uint8_t> indices(std::size_t(in.width) * std::size_t(in.height));
        if (liq_write_remapped_image(res, image, indices.data(), indices.size()) == LIQ_OK) {
            const liq_palette* pal = liq_get_palette(res);
            if (palette_size) *palette_size = int(pal->count);
            std::vector<std::uint8_t> out(indices.size() * std::size_t(channels));
            for (std::size_t i = 0; i < indices.size(); ++i) {
                const liq_color c = pal->entries[indices[i]];
                std::uint8_t* o = out.data() + i * std::size_t(channels);
                o[0] = c.r;
                o[1] = c.g;
                o[2] = c.b;
                if (channels == 4) o[3] = c.a;
            }
            result = std::move(out);
        }
        liq_result_destroy(res);
    }
    if (image) liq_image_destroy(image);
    liq_attr_destroy(attr);
    return result;
}
#else
std::optional<std::vector<std::uint8_t>> liq_quantize(const LiqInput&, int, int, bool, int, int*) {
    return std::nullopt;
}
#endif

CoderPair liq_coder(const LiqInput& in, ConstImageView like, int colors, int speed, bool dither,
                    int* palette_size) {
    auto pixels = std::make_shared<std::vector<std::uint8_t>>();
    CoderPair c;
    c.encode = [&in, like, colors, speed, dither, palette_size, pixels](std::span<const ConstImageView>)
        -> Result<std::size_t> {
        auto out = liq_quantize(in, colors, speed, dither, like.channels(), palette_size);
        if (!out) return make_error(ErrorKind::invalid_argument, "libimagequant failed");
        *pixels = std::move(*out);
        return std::size_t{0};
    };
    c.decode = [pixels, like]() -> Result<std::vector<ConstImageView>> {
        return std::vector<ConstImageView>{packed_like(*pixels, like)};
    };
    return c;
}

}  // namespace imgtool::bench
