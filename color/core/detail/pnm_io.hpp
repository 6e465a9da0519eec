// Netpbm images (PBM, PGM, PPM: P1–P6), read and written by imgtool itself so that the common
// case of piping PNM through stdin/stdout never loads OpenImageIO.
//
// Format (netpbm's pbm(5), pgm(5), ppm(5)):
//     magic  "P1".."P6"   P1/P4 bitmap, P2/P5 grey, P3/P6 RGB; P1–P3 ASCII, P4–P6 binary
//     then whitespace-separated decimal fields (a '#' starts a comment to the end of the line):
//     width  height  [maxval 1..65535; absent for bitmaps]
//     then exactly one whitespace byte (binary forms), then the raster:
//       P4: rows of ceil(width/8) bytes, MSB first, 1 = black;
//       P5/P6: samples of 1 byte (maxval < 256) or 2 bytes big-endian (maxval >= 256).
// Reading: samples above maxval are corrupt data; maxval other than 255 / 65535 is rescaled to
// the full range of uint8 / uint16 with rounding (v·M + maxval/2) / maxval; bitmaps become uint8
// grey 0 (black) / 255 (white). The raster a header declares is checked against the bytes the
// file holds before any pixel buffer is allocated. Writing: P5 (grey) or P6 (RGB), maxval 255
// for uint8 and 65535 for uint16; PNM has no alpha and no colour-space tag (read: unknown).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "color/core/file_io.hpp"
#include "color/core/image.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::detail {

// "P1".."P6" followed by whitespace.
bool looks_like_pnm(std::span<const std::uint8_t> bytes);

Result<ImageInfo> pnm_probe(std::span<const std::uint8_t> bytes, const std::string& name,
                            const ImageLimits& limits);
Result<Image> pnm_decode(std::span<const std::uint8_t> bytes, const std::string& name,
                         const ImageLimits& limits);
// uint8 / uint16 grey or RGB; any other layout is an invalid_argument error.
Result<std::vector<std::uint8_t>> pnm_encode(ConstImageView image, const std::string& name);
// The same written straight to `out` from the image's rows (8-bit rows unchanged, 16-bit
// through a small reused byte-swap buffer): no second copy of the raster in memory.
Status pnm_write(ConstImageView image, const std::string& name, TempFile& out);

}  // namespace imgtool::detail
