// Framebuffer storage, clearing and the multisample resolve (see framebuffer.hpp).
#include "render/raster/framebuffer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace imgtool::render::raster {

namespace {
constexpr SamplePosition k1[] = {{0.5f, 0.5f}};
constexpr SamplePosition k2[] = {{0.75f, 0.75f}, {0.25f, 0.25f}};
constexpr SamplePosition k4[] = {{0.375f, 0.125f}, {0.875f, 0.375f}, {0.125f, 0.625f}, {0.625f, 0.875f}};
constexpr SamplePosition k8[] = {{0.5625f, 0.3125f}, {0.4375f, 0.6875f}, {0.8125f, 0.5625f},
                                 {0.3125f, 0.1875f}, {0.1875f, 0.8125f}, {0.0625f, 0.4375f},
                                 {0.6875f, 0.9375f}, {0.9375f, 0.0625f}};
constexpr SamplePosition k16[] = {{0.5625f, 0.5625f}, {0.4375f, 0.3125f}, {0.3125f, 0.625f},
                                  {0.75f, 0.4375f},   {0.1875f, 0.375f},  {0.625f, 0.8125f},
                                  {0.8125f, 0.6875f}, {0.6875f, 0.1875f}, {0.375f, 0.875f},
                                  {0.5f, 0.0625f},    {0.25f, 0.125f},    {0.125f, 0.75f},
                                  {0.0f, 0.5f},       {0.9375f, 0.25f},   {0.875f, 0.9375f},
                                  {0.0625f, 0.0f}};
}  // namespace

bool valid_sample_count(int samples) {
    return samples == 1 || samples == 2 || samples == 4 || samples == 8 || samples == 16;
}

const SamplePosition* sample_pattern(int samples) {
    switch (samples) {
        case 1: return k1;
        case 2: return k2;
        case 4: return k4;
        case 8: return k8;
        case 16: return k16;
        default: throw std::invalid_argument("sample count must be 1, 2, 4, 8 or 16");
    }
}

Framebuffer::Framebuffer(int width, int height, int samples)
    : width_(width), height_(height), samples_(samples) {
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw std::invalid_argument("framebuffer size must be 1..16384 in each dimension");
    if (!valid_sample_count(samples)) throw std::invalid_argument("sample count must be 1, 2, 4, 8 or 16");
    const std::size_t n = std::size_t(width) * height * samples;
    color_[0].assign(n * 4, 0.0f);
    color_[1].assign(n * 4, 0.0f);
    depth_.assign(n, 1.0f);
    stencil_.assign(n, 0);
}

void Framebuffer::clear_rect(int x0, int x1, int y0, int y1, unsigned mask, const float rgba[4],
                             const bool color_mask[4], float depth, bool depth_mask,
                             std::uint8_t stencil, std::uint8_t stencil_mask) {
    const bool all = color_mask[0] && color_mask[1] && color_mask[2] && color_mask[3];
    for (int y = y0; y < y1; ++y) {
        const std::size_t a = index(x0, y), b = index(x1 - 1, y, samples_ - 1) + 1;
        if (mask & 1u) {
            float* c = color_[back_].data();
            if (all) {
                for (std::size_t i = a; i < b; ++i) std::memcpy(c + i * 4, rgba, 4 * sizeof(float));
            } else {
                for (std::size_t i = a; i < b; ++i)
                    for (int k = 0; k < 4; ++k)
                        if (color_mask[k]) c[i * 4 + k] = rgba[k];
            }
        }
        if ((mask & 2u) && depth_mask) std::fill(depth_.begin() + a, depth_.begin() + b, depth);
        if (mask & 4u) {
            for (std::size_t i = a; i < b; ++i)
                stencil_[i] = std::uint8_t((stencil_[i] & ~stencil_mask) | (stencil & stencil_mask));
        }
    }
}

float* Framebuffer::accum() {
    if (accum_.empty()) accum_.assign(color_[0].size(), 0.0f);
    return accum_.data();
}

Image Framebuffer::read_rgba(int buffer) const {
    auto img = Image::create(width_, height_, 4, SampleType::float32, ColorSpace::linear_srgb);
    if (!img) throw std::runtime_error(img.error().message);
    const float* c = color_[buffer].data();
    const float inv = 1.0f / float(samples_);
    for (int y = 0; y < height_; ++y) {
        float* row = img->row_as<float>(height_ - 1 - y);
        for (int x = 0; x < width_; ++x) {
            const float* p = c + index(x, y) * 4;
            float s[4] = {0, 0, 0, 0};
            for (int k = 0; k < samples_; ++k)
                for (int ch = 0; ch < 4; ++ch) s[ch] += p[k * 4 + ch];
            for (int ch = 0; ch < 4; ++ch) row[x * 4 + ch] = samples_ == 1 ? s[ch] : s[ch] * inv;
        }
    }
    return std::move(*img);
}

std::vector<float> Framebuffer::read_depth() const {
    std::vector<float> out(std::size_t(width_) * height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x)
            out[std::size_t(height_ - 1 - y) * width_ + x] = depth_[index(x, y)];
    return out;
}

std::vector<std::uint8_t> Framebuffer::read_stencil() const {
    std::vector<std::uint8_t> out(std::size_t(width_) * height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x)
            out[std::size_t(height_ - 1 - y) * width_ + x] = stencil_[index(x, y)];
    return out;
}

}  // namespace imgtool::render::raster
