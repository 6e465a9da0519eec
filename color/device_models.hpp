// The device-RGB colour models of the course and the pixel packings. All act on sRGB-encoded
// values in [0, 1] (the "device RGB" of the course), one colour at a time, in double.
//   CMY:   C = 1 − R, M = 1 − G, Y = 1 − B (course notes, subtractive model).
//   CMYK:  under-colour removal: K = u · min(C, M, Y), C' = C − K, M' = M − K, Y' = Y − K with the
//          removal fraction u ∈ [0, 1] (u = 1: all grey replaced by black; u = 0: K = 0).
//   HLS:   Foley/van Dam (1990, 13.3.5): L = (max + min)/2; S = Δ/(max + min) for L ≤ ½, else
//          Δ/(2 − max − min); H in degrees [0, 360): 0 red, 120 green, 240 blue; grey: H = S = 0.
//   HSV:   Smith (1978): V = max, S = Δ/max (0 for black), H as for HLS.
//   YCbCr: Y = Kr R + (1 − Kr − Kb) G + Kb B, Cb = (B − Y)/(2(1 − Kb)), Cr = (R − Y)/(2(1 − Kr)),
//          full range, Cb, Cr ∈ [−½, ½]: BT.601 (Kr 0.299, Kb 0.114; JFIF) and BT.709 (0.2126,
//          0.0722). For 8-bit JFIF add 128 to 255·Cb, 255·Cr.
// Out-of-range input (documented, tested): CMY, CMYK and YCbCr are linear and pass any value
// through. HLS and HSV are defined on the RGB cube only: components are clamped to [0, 1] first
// (±Inf clamps to the nearest face); a NaN component makes every output component NaN.
#pragma once

#include <array>
#include <cstdint>

#include "color/color_math.hpp"

namespace imgtool::color {

Vec3 rgb_to_cmy(const Vec3& rgb);
Vec3 cmy_to_rgb(const Vec3& cmy);
std::array<double, 4> rgb_to_cmyk(const Vec3& rgb, double removal = 1.0);
Vec3 cmyk_to_rgb(const std::array<double, 4>& cmyk);

Vec3 rgb_to_hls(const Vec3& rgb);  // (H°, L, S)
Vec3 hls_to_rgb(const Vec3& hls);
Vec3 rgb_to_hsv(const Vec3& rgb);  // (H°, S, V)
Vec3 hsv_to_rgb(const Vec3& hsv);

struct YCbCrCoefficients {
    double kr, kb;
};
inline constexpr YCbCrCoefficients kBt601{0.299, 0.114};
inline constexpr YCbCrCoefficients kBt709{0.2126, 0.0722};
Vec3 rgb_to_ycbcr(const Vec3& rgb, YCbCrCoefficients k);
Vec3 ycbcr_to_rgb(const Vec3& ycc, YCbCrCoefficients k);

// Pixel packings (course: HighColor 5-6-5 / 5-5-5, TrueColor 8-8-8 / 8-8-8-8).
// Packing rounds each 8-bit value to the nearest level, v·(2ⁿ − 1)/255 rounded half up;
// unpacking replicates the top bits into the low ones (v5 → v5 << 3 | v5 >> 2), so that 0 and the
// top level map to 0 and 255 exactly. RGB565: R in bits 15–11, G 10–5, B 4–0; RGB555: bit 15 = 0.
std::uint16_t pack_rgb565(std::uint8_t r, std::uint8_t g, std::uint8_t b);
std::array<std::uint8_t, 3> unpack_rgb565(std::uint16_t v);
std::uint16_t pack_rgb555(std::uint8_t r, std::uint8_t g, std::uint8_t b);
std::array<std::uint8_t, 3> unpack_rgb555(std::uint16_t v);

// TrueColor 8888 as 0xRRGGBBAA. Premultiplied alpha stores c·a/255 rounded half up;
// un-premultiplying returns round(c'·255/a) clamped to 255 (a = 0 gives 0: the colour is lost).
std::uint32_t pack_rgba8888(std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a);
std::array<std::uint8_t, 4> unpack_rgba8888(std::uint32_t v);
std::array<std::uint8_t, 4> premultiply(const std::array<std::uint8_t, 4>& rgba);
std::array<std::uint8_t, 4> unpremultiply(const std::array<std::uint8_t, 4>& rgba);

}  // namespace imgtool::color
