// The framebuffer of the rasterizer (the course's framebuffer: colour front and back, depth —
// the z-buffer — and stencil): float RGBA colour, float window depth in [0, 1], 8-bit stencil,
// `samples` sub-samples per pixel for multisampling. Rows are stored bottom-up as GL's window
// coordinates count them (y = 0 at the bottom); the read functions return images top-down.
#pragma once

#include <cstdint>
#include <vector>

#include "color/core/image.hpp"

namespace imgtool::render::raster {

// Sub-sample positions inside the unit pixel, a rotated grid (the positions D3D standardised,
// which OpenGL implementations also use): no two samples share a row or a column, so
// near-horizontal and near-vertical edges get `samples` distinct coverage levels.
struct SamplePosition {
    float x, y;
};
const SamplePosition* sample_pattern(int samples);  // samples ∈ {1, 2, 4, 8, 16}
bool valid_sample_count(int samples);

class Framebuffer {
public:
    Framebuffer(int width, int height, int samples);
    int width() const { return width_; }
    int height() const { return height_; }
    int samples() const { return samples_; }

    // Index of sample s of pixel (x, y): samples of one pixel are adjacent.
    std::size_t index(int x, int y, int s = 0) const {
        return (std::size_t(y) * width_ + x) * samples_ + s;
    }
    float* color(int buffer) { return color_[buffer].data(); }  // 4 floats per sample
    float* depth() { return depth_.data(); }
    std::uint8_t* stencil() { return stencil_.data(); }
    // The accumulation buffer (§4.2.4): float RGBA per sample, allocated on first use.
    float* accum();
    int back() const { return back_; }
    void swap() { back_ = 1 - back_; }

    // glClear of the rectangle [x0, x1) × [y0, y1) of the back buffer (bands of rows clear in
    // parallel).
    void clear_rect(int x0, int x1, int y0, int y1, unsigned mask, const float rgba[4],
                    const bool color_mask[4], float depth, bool depth_mask, std::uint8_t stencil,
                    std::uint8_t stencil_mask);

    // The buffer as float RGBA, top row first, sub-samples averaged (box filter).
    Image read_rgba(int buffer) const;
    std::vector<float> read_depth() const;           // sample 0, top row first
    std::vector<std::uint8_t> read_stencil() const;  // sample 0, top row first

private:
    int width_, height_, samples_;
    int back_ = 0;
    std::vector<float> color_[2];
    std::vector<float> accum_;
    std::vector<float> depth_;
    std::vector<std::uint8_t> stencil_;
};

}  // namespace imgtool::render::raster
