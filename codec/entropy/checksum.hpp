// CRC-32 of ISO/IEC 3309 (ISO-HDLC; polynomial 0x04C11DB7, reflected, initial and final
// value 0xFFFFFFFF), the check PNG, zlib and gzip use; computed by zlib. The `.itc` container and
// the sequence format end with it (codec/lossless/FORMAT.md).
#pragma once

#include <cstdint>
#include <span>

namespace imgtool::codec {

// CRC-32 continued from `crc` (start with 0): crc32(b, crc32(a)) == crc32(a ++ b).
std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);

}  // namespace imgtool::codec
