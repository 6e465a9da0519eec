// The decoder's output stage; see detail/jpeg_output.hpp.
#include "codec/jpeg/detail/jpeg_output.hpp"

#include <algorithm>
#include <cstring>

#include "codec/jpeg/dct.hpp"
#include "codec/jpeg/detail/jpeg_color.hpp"

namespace imgtool::codec::jpeg {

RowOutput::RowOutput(const Frame& frame, std::span<const std::uint16_t* const> quant,
                     ColorTransform color, JpegUpsampling mode, Image& out)
    : frame_(frame), color_(color), mode_(mode), out_(out) {
    strips_.resize(frame.comps.size());
    const std::size_t full = std::size_t(frame.mcux) * frame.hmax * 8 + 16;
    for (std::size_t c = 0; c < frame.comps.size(); ++c) {
        const FrameComponent& k = frame.comps[c];
        quant_[c] = quant[c];
        Strip& s = strips_[c];
        s.stride = std::size_t(k.bw) * 8;
        s.data.resize(s.stride * std::size_t(k.v) * 8 * 3);
        s.up.resize(full);
    }
    if ((color == ColorTransform::cmyk || color == ColorTransform::ycck) && out.channels() == 3) {
        cmyk_.resize(std::size_t(frame.width) * 4);
    }
    if (color == ColorTransform::ycck) rgb_.resize(std::size_t(frame.width) * 3);
}

void RowOutput::idct_row(int r, std::span<const BlockTarget> blocks, bool clear) {
    for (std::size_t c = 0; c < frame_.comps.size(); ++c) {
        const FrameComponent& k = frame_.comps[c];
        const Strip& s = strips_[c];
        for (int v = 0; v < k.v; ++v) {
            const int by = r * k.v + v;
            std::uint8_t* dst = const_cast<std::uint8_t*>(plane_row(int(c), by * 8));
            if (clear) {
                idct_islow_u8_row_clear(blocks[c].at(0, by), quant_[c], dst, std::ptrdiff_t(s.stride), k.bw);
            } else {
                idct_islow_u8_row(blocks[c].at(0, by), quant_[c], dst, std::ptrdiff_t(s.stride), k.bw);
            }
        }
    }
}

RowOutput::RowCursor RowOutput::cursor(int c, int y) const {
    const FrameComponent& k = frame_.comps[std::size_t(c)];
    RowCursor at;
    at.fy = frame_.vmax / k.v;
    at.sy = y / at.fy;
    at.phase = y % at.fy;
    at.ring_rows = 3 * 8 * k.v;
    at.ring = at.sy % at.ring_rows;
    return at;
}

const std::uint8_t* RowOutput::full_row(int c, const RowCursor& at) {
    const FrameComponent& k = frame_.comps[std::size_t(c)];
    Strip& s = strips_[std::size_t(c)];
    const int fx = frame_.hmax / k.h, fy = at.fy;
    const int sy = at.sy;
    const std::uint8_t* row = ring_row(c, at.ring);
    if (fx == 1 && fy == 1) return row;
    std::uint8_t* out = s.up.data();
    const bool fancy = mode_ == JpegUpsampling::fancy;
    if (fancy && fx == 2 && fy == 1) {
        upsample_h2v1_fancy(row, k.width, out);
    } else if (fancy && fy == 2 && (fx == 1 || fx == 2)) {
        // Vertical neighbour: the row above for the upper output row, below for the lower one,
        // the edge row repeated at the top and bottom (libjpeg's context rows).
        const bool lower = at.phase != 0;
        const int far_y = lower ? std::min(sy + 1, k.height - 1) : std::max(sy - 1, 0);
        const int far_ring = far_y == sy ? at.ring
                             : far_y > sy ? (at.ring + 1 == at.ring_rows ? 0 : at.ring + 1)
                                          : (at.ring == 0 ? at.ring_rows - 1 : at.ring - 1);
        const std::uint8_t* far = ring_row(c, far_ring);
        if (fx == 2) {
            upsample_h2v2_fancy(row, far, k.width, out);
        } else {
            upsample_v2_fancy(row, far, frame_.width, lower, out);
        }
    } else if (fx == 1) {
        return row;  // vertical replication only
    } else {
        upsample_box_row(row, k.width, fx, out);
    }
    return out;
}

namespace {

// libjpeg-turbo cmyk.h cmyk_to_rgb: (double)c·k/255 + 0.5, truncated = floor((2ck + 255) / 510).
void cmyk_to_rgb_row(const std::uint8_t* cmyk, int width, std::uint8_t* rgb) {
    for (int i = 0; i < width; ++i) {
        const int k = cmyk[4 * i + 3];
        for (int j = 0; j < 3; ++j) rgb[3 * i + j] = std::uint8_t((2 * cmyk[4 * i + j] * k + 255) / 510);
    }
}

}  // namespace

void RowOutput::emit_row(int r) {
    const int y0 = first_row(r), y1 = std::min(frame_.height, y0 + 8 * frame_.vmax);
    const int w = frame_.width;
    const int nc = int(frame_.comps.size());
    RowCursor at[4];
    for (int c = 0; c < nc; ++c) at[c] = cursor(c, y0);
    for (int y = y0; y < y1; ++y) {
        std::uint8_t* dst = out_.row_as<std::uint8_t>(y);
        const std::uint8_t* p[4] = {};
        for (int c = 0; c < nc; ++c) {
            p[c] = full_row(c, at[c]);
            at[c].advance();
        }
        switch (color_) {
            case ColorTransform::grey: std::memcpy(dst, p[0], std::size_t(w)); break;
            case ColorTransform::ycbcr: ycbcr_to_rgb_row(p[0], p[1], p[2], w, dst); break;
            case ColorTransform::rgb:
                for (int x = 0; x < w; ++x) {
                    dst[3 * x] = p[0][x], dst[3 * x + 1] = p[1][x], dst[3 * x + 2] = p[2][x];
                }
                break;
            case ColorTransform::cmyk:
            case ColorTransform::ycck: {
                std::uint8_t* cmyk = out_.channels() == 4 ? dst : cmyk_.data();
                if (color_ == ColorTransform::ycck) {
                    // jdcolor.c ycck_cmyk_convert: 255 − (the YCbCr -> RGB value), clamped.
                    ycbcr_to_rgb_row(p[0], p[1], p[2], w, rgb_.data());
                    for (int x = 0; x < w; ++x) {
                        for (int j = 0; j < 3; ++j) cmyk[4 * x + j] = std::uint8_t(255 - rgb_[3 * std::size_t(x) + j]);
                        cmyk[4 * x + 3] = p[3][x];
                    }
                } else {
                    for (int x = 0; x < w; ++x) {
                        cmyk[4 * x] = p[0][x], cmyk[4 * x + 1] = p[1][x];
                        cmyk[4 * x + 2] = p[2][x], cmyk[4 * x + 3] = p[3][x];
                    }
                }
                if (out_.channels() == 3) cmyk_to_rgb_row(cmyk, w, dst);
                break;
            }
        }
    }
}

}  // namespace imgtool::codec::jpeg
