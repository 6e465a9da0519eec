// zlib deflate/inflate and CRC-32 for codec chains and the container.
#include "codec/deflate.hpp"

#include <zlib.h>

#include <limits>
#include <string>

namespace imgtool::codec {

std::vector<std::uint8_t> deflate_encode(std::span<const std::uint8_t> data, int level) {
    uLongf bound = compressBound(uLong(data.size()));
    std::vector<std::uint8_t> out(bound);
    // compress2 cannot fail with a correctly sized buffer and a valid level.
    if (compress2(out.data(), &bound, data.data(), uLong(data.size()), level) != Z_OK) return {};
    out.resize(bound);
    return out;
}

Result<std::vector<std::uint8_t>> deflate_decode(std::span<const std::uint8_t> encoded,
                                                 std::size_t expected_bytes) {
    std::vector<std::uint8_t> out(expected_bytes);
    z_stream zs{};
    if (inflateInit(&zs) != Z_OK) {
        return make_error(ErrorKind::corrupt_data, "deflate: cannot initialise zlib");
    }
    zs.next_in = const_cast<Bytef*>(encoded.data());
    zs.avail_in = uInt(encoded.size());
    zs.next_out = out.data();
    zs.avail_out = uInt(out.size());
    int rc = inflate(&zs, Z_FINISH);
    const std::uint64_t consumed = zs.total_in, produced = zs.total_out;
    const std::string msg = zs.msg ? zs.msg : "";
    inflateEnd(&zs);
    if (rc == Z_STREAM_END && produced == expected_bytes && consumed == encoded.size()) return out;
    Error e = make_error(ErrorKind::corrupt_data, "");
    e.offset = consumed;
    if (rc == Z_STREAM_END && produced != expected_bytes) {
        e.message = "deflate: stream decodes to " + std::to_string(produced) + " bytes, expected " +
                    std::to_string(expected_bytes);
    } else if (rc == Z_STREAM_END) {
        e.message = "deflate: " + std::to_string(encoded.size() - consumed) +
                    " bytes after the end of the stream";
    } else if (rc == Z_BUF_ERROR && zs.avail_out == 0) {
        e.message = "deflate: stream decodes to more than the expected " +
                    std::to_string(expected_bytes) + " bytes";
    } else if (rc == Z_BUF_ERROR) {
        e.message = "deflate: truncated at byte " + std::to_string(encoded.size());
    } else {
        e.message = "deflate: invalid stream" + (msg.empty() ? std::string() : " (" + msg + ")");
    }
    return e;
}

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
