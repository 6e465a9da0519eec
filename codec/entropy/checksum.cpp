// CRC-32 through zlib's crc32 (the container's and the sequence format's integrity check).
#include "codec/entropy/checksum.hpp"

#include <zlib.h>

#include <algorithm>
#include <limits>

namespace imgtool::codec {

std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc) {
    // zlib takes uInt lengths: feed large inputs in pieces.
    uLong c = crc;
    std::size_t done = 0;
    while (done < data.size()) {
        const std::size_t n = std::min<std::size_t>(data.size() - done, std::numeric_limits<uInt>::max());
        c = ::crc32(c, data.data() + done, uInt(n));
        done += n;
    }
    return std::uint32_t(c);
}

}  // namespace imgtool::codec
