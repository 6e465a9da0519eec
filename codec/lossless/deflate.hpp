// The `deflate` stage: zlib (RFC 1950/1951) at a chosen level, the reference stage a codec chain
// is measured against. Decoding requires the exact decoded size, known from the container.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "color/core/error.hpp"

namespace imgtool::codec {

std::vector<std::uint8_t> deflate_encode(std::span<const std::uint8_t> data, int level = 9);

// Inflates exactly `expected_bytes`; corrupt_data (with the offset reached) when the stream is
// invalid, truncated, or decodes to another size.
Result<std::vector<std::uint8_t>> deflate_decode(std::span<const std::uint8_t> encoded,
                                                 std::size_t expected_bytes);

}  // namespace imgtool::codec
