// The mip-map pyramid of an image texture (OpenGL 2.1 §3.8.8, "Mipmapping"): level i of a
// w × h image is max(1, ⌊w/2^i⌋) × max(1, ⌊h/2^i⌋), down to 1 × 1, each level computed from the
// one above by an area-weighted box filter (below). Built once when a texture is made.
//
// The filter: output texel k of an axis that shrinks from n to m = max(1, ⌊n/2⌋) texels covers
// the source interval [k·n/m, (k+1)·n/m), and every source texel weighs by the length of its
// overlap with that interval, divided by n/m. Even n: the plain 2 × 2 box (½, ½). Odd n = 2m + 1:
// three taps, e.g. n = 5 → (2/5, 2/5, 1/5) and (1/5, 2/5, 2/5), so no source row or column is
// dropped (a 2 × 2 box over odd sizes skips the last one) and the mean of the image is kept
// exactly. n = 1 stays 1 (identity). Separable: the 2-D weight is the product of the two axes'.
// Channels are averaged independently, alpha too (straight alpha, as glGenerateMipmap does).
#pragma once

#include <vector>

#include "render/scene/scene.hpp"

namespace imgtool::render {

// ⌊log2 max(w, h)⌋ + 1 for w, h ≥ 1: levels 0 .. q with q the 1 × 1 level.
int mip_level_count(int width, int height);

// The next level of `src` (its size halved per axis, rounded down, at least 1).
// Precondition: src.width, src.height ≥ 1 and src.rgba.size() == 4·width·height.
TextureLevel downsample_level(const TextureLevel& src);

// Level 0 (= base) followed by every smaller level down to 1 × 1.
std::vector<TextureLevel> build_mip_pyramid(TextureLevel base);

}  // namespace imgtool::render
