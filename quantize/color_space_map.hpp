// Coordinates of 8-bit colours in the distance space of a quantizer (quantize/palette.hpp
// Space) and back. Clustering and nearest-entry search run on these 4-float points; the squared
// Euclidean distance between two points is the colour distance of that space.
#pragma once

#include <array>
#include <cstdint>

#include "quantize/palette.hpp"

namespace imgtool::quantize {

using Point = std::array<float, 4>;

inline float distance2(const Point& a, const Point& b) {
    const float d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2], d3 = a[3] - b[3];
    return d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3;
}

class SpaceMap {
public:
    // `alpha`: the image has an alpha channel (otherwise the 4th coordinate is always 0).
    SpaceMap(Space space, bool alpha);

    Space space() const { return space_; }
    Point to_point(Rgba8 c) const;
    // The 8-bit colour nearest to a point (a cluster mean), clamped to the gamut.
    Rgba8 to_rgba(const Point& p) const;

private:
    Space space_;
    bool alpha_;
    float alpha_scale_;
    std::array<float, 256> linear_{};  // 255 · sRGB-decoded v (color/transfer.hpp)
};

}  // namespace imgtool::quantize
