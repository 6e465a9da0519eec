// The `deflate` stage: zlib (RFC 1950/1951) at a chosen level, the reference stage a codec chain
// is measured against. Decoding requires the exact decoded size, known from the container.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "color/error.hpp"

namespace imgtool::codec {

std::vector<std::uint8_t> deflate_encode(std::span<const std::uint8_t> data, int level = 9);

// Inflates exactly `expected_bytes`; corrupt_data (with the offset reached) when the stream is
// invalid, truncated, or decodes to another size.
Result<std::vector<std::uint8_t>> deflate_decode(std::span<const std::uint8_t> encoded,
                                                 std::size_t expected_bytes);

// CRC-32 (ISO-HDLC, as zlib's crc32), continued from `crc` (start with 0).
std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);

}  // namespace imgtool::codec
