// Dithering kernels shared by palette mapping and depth reduction. A Picker chooses the output
// for a target colour: `std::uint32_t pick(Rgba8 target)` returns a code (a palette index, or a
// packed colour) and `Rgba8 colour(std::uint32_t code)` the colour it stands for. The Sink gets
// `put(std::size_t pixel, std::uint32_t code)`, once per pixel (row-major index).
//   none            the pixel itself
//   Floyd–Steinberg error diffusion (Floyd & Steinberg 1976) with weights 7/16 (ahead),
//                   3/16, 5/16, 1/16 (next row, behind → ahead), serpentine rows (odd rows right
//                   to left); the target (pixel + carried error) is clamped to [0, 255] per
//                   channel, and the error passed on is clamped to ± spread (one palette step:
//                   a colour far outside the palette's reach would otherwise smear its large
//                   error over its neighbours; measured at 256 colours against unclamped
//                   error: kodim01 +2.6 dB PSNR and −0.2 mean ΔE00, kodim05 +2.2 dB, −0.4).
//   Bayer n×n       ordered dither (Bayer 1973): target = pixel + ((M[y%n][x%n] + 0.5)/n² − 0.5)
//                   · spread, with the index matrix M_2n = [[4M, 4M+2], [4M+3, 4M+1]].
// Only R, G, B are dithered; alpha is passed to the picker as it is. For none and Bayer, blocks
// of 16 rows run in parallel (color/core/parallel.hpp), each worker with its own Picker copy
// (a picker's cache only remembers its own answers, so which copy maps a pixel never changes
// the code); Floyd–Steinberg is sequential.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "color/core/image.hpp"
#include "color/core/parallel.hpp"
#include "quantize/palette.hpp"

namespace imgtool::quantize {

// The n×n Bayer index matrix (n = 2, 4, 8), row-major.
std::vector<int> bayer_matrix(int n);

namespace detail {

inline std::uint8_t clamp_round(float v) {
    if (!(v > 0)) return 0;
    if (v >= 255) return 255;
    return std::uint8_t(v + 0.5f);
}

inline Rgba8 load(const std::uint8_t* p, int channels) {
    return channels == 4 ? Rgba8{p[0], p[1], p[2], p[3]} : Rgba8{p[0], p[1], p[2], 255};
}

}  // namespace detail

// src: uint8 RGB or RGBA. spread: one step of the output per colour channel (the ordered-dither
// amplitude and the Floyd–Steinberg error limit).
template <class Picker, class Sink>
void dither_image(ConstImageView src, Dither mode, const std::array<float, 3>& spread,
                  const Picker& picker, Sink& sink, int threads) {
    const int w = src.width(), h = src.height(), ch = src.channels();
    if (mode == Dither::none || mode == Dither::bayer4 || mode == Dither::bayer8) {
        const int n = mode == Dither::bayer4 ? 4 : mode == Dither::bayer8 ? 8 : 1;
        const std::vector<int> m = bayer_matrix(n);
        // offset[c][i] for matrix cell i, channel c.
        std::vector<std::array<float, 3>> offset(m.size());
        for (std::size_t i = 0; i < m.size(); ++i)
            for (int c = 0; c < 3; ++c)
                offset[i][std::size_t(c)] =
                    mode == Dither::none ? 0.0f
                                         : ((float(m[i]) + 0.5f) / float(n * n) - 0.5f) * spread[std::size_t(c)];
        std::vector<std::optional<Picker>> pickers(std::size_t(max_workers(threads)));
        parallel_for_workers(std::size_t(h), threads, 16, [&](std::size_t y0, std::size_t y1, int worker) {
            std::optional<Picker>& slot = pickers[std::size_t(worker)];
            if (!slot) slot.emplace(picker);
            Picker& pick = *slot;
            for (std::size_t y = y0; y < y1; ++y) {
                const auto* row = src.row_as<std::uint8_t>(int(y));
                for (int x = 0; x < w; ++x) {
                    Rgba8 t = detail::load(row + std::size_t(x) * std::size_t(ch), ch);
                    if (mode != Dither::none) {
                        const auto& o = offset[(y % std::size_t(n)) * std::size_t(n) + std::size_t(x % n)];
                        t.r = detail::clamp_round(float(t.r) + o[0]);
                        t.g = detail::clamp_round(float(t.g) + o[1]);
                        t.b = detail::clamp_round(float(t.b) + o[2]);
                    }
                    sink.put(y * std::size_t(w) + std::size_t(x), pick.pick(t));
                }
            }
        });
        return;
    }
    // Floyd–Steinberg, serpentine. err rows are indexed x + 1 so x − 1 and x + 1 stay inside.
    Picker pick = picker;
    const float limit[3] = {spread[0], spread[1], spread[2]};
    const std::size_t row_floats = std::size_t(w + 2) * 3;
    std::vector<float> buffer(2 * row_floats, 0.0f);
    float* cur = buffer.data();
    float* next = buffer.data() + row_floats;
    for (int y = 0; y < h; ++y) {
        const auto* row = src.row_as<std::uint8_t>(y);
        const bool rtl = (y & 1) != 0;
        const int dir = rtl ? -1 : 1;
        std::fill(next, next + row_floats, 0.0f);
        for (int i = 0; i < w; ++i) {
            const int x = rtl ? w - 1 - i : i;
            const Rgba8 px = detail::load(row + std::size_t(x) * std::size_t(ch), ch);
            float* e = &cur[std::size_t(x + 1) * 3];
            float target[3] = {std::clamp(float(px.r) + e[0], 0.0f, 255.0f),
                               std::clamp(float(px.g) + e[1], 0.0f, 255.0f),
                               std::clamp(float(px.b) + e[2], 0.0f, 255.0f)};
            const Rgba8 t{detail::clamp_round(target[0]), detail::clamp_round(target[1]),
                          detail::clamp_round(target[2]), px.a};
            const std::uint32_t code = pick.pick(t);
            sink.put(std::size_t(y) * std::size_t(w) + std::size_t(x), code);
            const Rgba8 q = pick.colour(code);
            float err[3] = {target[0] - q.r, target[1] - q.g, target[2] - q.b};
            for (int c = 0; c < 3; ++c) err[c] = std::clamp(err[c], -limit[c], limit[c]);
            float* ahead = &cur[std::size_t(x + 1 + dir) * 3];
            float* below_behind = &next[std::size_t(x + 1 - dir) * 3];
            float* below = &next[std::size_t(x + 1) * 3];
            float* below_ahead = &next[std::size_t(x + 1 + dir) * 3];
            for (int c = 0; c < 3; ++c) {
                ahead[c] += err[c] * (7.0f / 16);
                below_behind[c] += err[c] * (3.0f / 16);
                below[c] += err[c] * (5.0f / 16);
                below_ahead[c] += err[c] * (1.0f / 16);
            }
        }
        std::swap(cur, next);
    }
}

}  // namespace imgtool::quantize
