// Internal to the context coder: the sample planes it codes (after the colour transform), padded
// by one column on each side and one row above, and the transforms between them and images.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "codec/lossless/context_coder.hpp"

namespace imgtool::codec::ctx {

struct Planes {
    int width = 0, height = 0, channels = 0, maxval = 0;
    std::array<int, 4> lo{}, hi{};  // value range of each plane
    std::vector<std::int32_t> data; // channels × (height + 1) × (width + 2), row −1 all zero

    // Sample x = 0 of row y (y = −1: the zero row above the image); x = −1 and x = width are
    // the padding columns.
    std::int32_t* row(int c, int y) {
        return data.data() + (std::size_t(c) * std::size_t(height + 1) + std::size_t(y + 1)) * std::size_t(width + 2) + 1;
    }
    const std::int32_t* row(int c, int y) const {
        return data.data() + (std::size_t(c) * std::size_t(height + 1) + std::size_t(y + 1)) * std::size_t(width + 2) + 1;
    }
};

// Zeroed planes and their ranges for an image of this shape and transform (limit_exceeded when
// the planes' memory would overflow).
Result<Planes> empty_planes(int width, int height, int channels, int bits, CtxTransform transform);

// The transform of the header comment of context_coder.hpp, forwards and back.
Result<Planes> to_planes(ConstImageView image, CtxTransform transform);
Result<Image> from_planes(const Planes& planes, CtxTransform transform, SampleType type, const ImageLimits& limits);

// The transform with the smallest sum of |MED residual| over every eighth row (3–4 channels).
CtxTransform choose_transform(ConstImageView image);

}  // namespace imgtool::codec::ctx
