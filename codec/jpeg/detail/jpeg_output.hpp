// Internal to the JPEG decoder: the output stage, one MCU row at a time (libjpeg's jdmainct /
// jdsample / jdcolor pipeline). For each component the accurate integer IDCT of an MCU row's
// blocks goes into a ring of three MCU-row strips (the rows above and below are the context the
// fancy vertical upsampling needs), then each image row is upsampled to full resolution and
// colour converted into the output image. The working set is a few strips, not the frame.
//
// Upsampling (as libjpeg-turbo 2.1 jdsample.c chooses it): h2v1, h1v2 and h2v2 by the fancy
// triangle filter, every other integer ratio (T.81 allows sampling factors 1–4) by replication.
// Colour (jdapimin.c default_decompress_parms, jdcolor.c): grey; YCbCr -> RGB; RGB stored as is
// (Adobe transform 0, or component ids 'R','G','B' without a JFIF marker); CMYK as stored
// (Adobe transform 0 or no Adobe marker) and YCCK -> CMYK (Adobe transform 2): C = 255 − R',
// M = 255 − G', Y = 255 − B' of the YCbCr -> RGB conversion, K as stored.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/jpeg/detail/jpeg_frame.hpp"
#include "codec/jpeg/jpeg_decoder.hpp"
#include "color/core/image.hpp"

namespace imgtool::codec::jpeg {

enum class ColorTransform { grey, ycbcr, rgb, cmyk, ycck };

class RowOutput {
public:
    // quant[i]: the table of frame component i (natural order). `out` has the frame's size and
    // out_channels channels (1, 3 or 4; 3 for CMYK/YCCK means converted to RGB by
    // R = C·K/255, G = M·K/255, B = Y·K/255, rounded: libjpeg-turbo's cmyk.h rule for inverted
    // (Adobe) CMYK, as djpeg writes it to PPM).
    RowOutput(const Frame& frame, std::span<const std::uint16_t* const> quant, ColorTransform color,
              JpegUpsampling mode, Image& out);

    // IDCT of MCU row r: blocks[i] holds frame component i's block rows r·v .. r·v + v − 1.
    // With `clear` the blocks are left all zero.
    void idct_row(int r, std::span<const BlockTarget> blocks, bool clear = false);
    // Writes the image rows of MCU row r. Needs idct_row of r and of its neighbours r − 1 and
    // r + 1 (where they exist) done since the strip was last reused.
    void emit_row(int r);

    // Rows of MCU row r that the image has.
    int first_row(int r) const { return r * 8 * frame_.vmax; }

private:
    const std::uint8_t* plane_row(int c, int sy) const {
        const Strip& s = strips_[std::size_t(c)];
        const int rows = 8 * frame_.comps[std::size_t(c)].v;
        return s.data.data() + (std::size_t((sy / rows) % 3) * std::size_t(rows) +
                                std::size_t(sy % rows)) * s.stride;
    }
    // Where component c's sample row for the current image row lies: sample row sy, ring row
    // `ring` of the 3·8·v rows of the strips, `phase` = image row mod fy. Advanced row by row
    // (no division per row).
    struct RowCursor {
        int fy = 1, phase = 0, sy = 0, ring = 0, ring_rows = 0;
        void advance() {
            if (++phase == fy) {
                phase = 0;
                ++sy;
                if (++ring == ring_rows) ring = 0;
            }
        }
    };
    RowCursor cursor(int c, int y) const;
    const std::uint8_t* ring_row(int c, int ring) const {
        const Strip& s = strips_[std::size_t(c)];
        return s.data.data() + std::size_t(ring) * s.stride;
    }
    // Component c's row at full resolution for the image row of the cursor (a pointer into the
    // strip or into the component's scratch row).
    const std::uint8_t* full_row(int c, const RowCursor& at);

    struct Strip {
        std::vector<std::uint8_t> data;  // 3 MCU rows of bw·8 samples
        std::size_t stride = 0;
        std::vector<std::uint8_t> up;    // one upsampled row
    };
    const Frame& frame_;
    std::array<const std::uint16_t*, 4> quant_{};
    ColorTransform color_;
    JpegUpsampling mode_;
    Image& out_;
    std::vector<Strip> strips_;
    std::vector<std::uint8_t> cmyk_;  // one CMYK row before the conversion to RGB
    std::vector<std::uint8_t> rgb_;   // one row of YCCK's YCbCr -> RGB step
};

}  // namespace imgtool::codec::jpeg
