// Colour and resampling steps of JFIF (JPEG File Interchange Format 1.02, ITU-T T.871):
// RGB <-> YCbCr with full-range BT.601 coefficients, chroma downsampling by box averaging and
// upsampling by replication or by libjpeg's "fancy" triangle filter. The fixed-point arithmetic
// (16 fractional bits) and the rounding biases are libjpeg's (jccolor.c, jdcolor.c, jcsample.c,
// jdsample.c), so that the files and the decoded pixels agree with libjpeg-turbo exactly.
#pragma once

#include <cstddef>
#include <cstdint>

namespace imgtool::codec::jpeg {

// T.871 §7: Y = 0.299 R + 0.587 G + 0.114 B, Cb = -0.1687 R - 0.3313 G + 0.5 B + 128,
// Cr = 0.5 R - 0.4187 G - 0.0813 B + 128, each rounded.
void rgb_to_ycbcr_row(const std::uint8_t* rgb, int width, std::uint8_t* y, std::uint8_t* cb,
                      std::uint8_t* cr);
// R = Y + 1.402 (Cr-128), G = Y - 0.34414 (Cb-128) - 0.71414 (Cr-128), B = Y + 1.772 (Cb-128),
// clamped to 0..255.
void ycbcr_to_rgb_row(const std::uint8_t* y, const std::uint8_t* cb, const std::uint8_t* cr,
                      int width, std::uint8_t* rgb);

// The same without SIMD: the table form of libjpeg's jdcolor.c resp. plain loops compiled for
// baseline x86-64 (the two functions above use AVX2 builds of their loops when the CPU has it;
// the tests compare both).
void rgb_to_ycbcr_row_scalar(const std::uint8_t* rgb, int width, std::uint8_t* y,
                             std::uint8_t* cb, std::uint8_t* cr);
void ycbcr_to_rgb_row_scalar(const std::uint8_t* y, const std::uint8_t* cb,
                             const std::uint8_t* cr, int width, std::uint8_t* rgb);

// Box downsampling by 2 horizontally (h2v1) or 2×2 (h2v2): the mean of the source samples with
// libjpeg's alternating rounding bias (0,1 resp. 1,2), so that no direction is favoured.
// `out_width` outputs; the source rows must hold 2·out_width samples.
void downsample_h2v1(const std::uint8_t* in, int out_width, std::uint8_t* out);
void downsample_h2v2(const std::uint8_t* in0, const std::uint8_t* in1, int out_width,
                     std::uint8_t* out);

// Fancy upsampling by 2 horizontally: each output sample is 3/4 of the nearer and 1/4 of the
// further input sample (a triangle filter centred between samples). `width` inputs (>= 1; when
// width == 1, in[1] is read as libjpeg does) give 2·width outputs.
void upsample_h2v1_fancy(const std::uint8_t* in, int width, std::uint8_t* out);
// Fancy 2×2: the vertical triangle (3·near + far) of rows `near` and `far`, then horizontally
// as above: output weights 9/16, 3/16, 3/16, 1/16.
void upsample_h2v2_fancy(const std::uint8_t* near, const std::uint8_t* far, int width,
                         std::uint8_t* out);
// Vertical only (h1v2): (3·near + far + 1 or 2) / 4 for the upper / lower output row.
void upsample_v2_fancy(const std::uint8_t* near, const std::uint8_t* far, int width, bool lower,
                       std::uint8_t* out);
// Replication by an integer factor.
void upsample_box_row(const std::uint8_t* in, int width, int factor, std::uint8_t* out);

}  // namespace imgtool::codec::jpeg
