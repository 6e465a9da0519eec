// zlib deflate/inflate, the reference stage of codec chains.
#include "codec/lossless/deflate.hpp"

#include <zlib.h>

#include <algorithm>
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
    // The output grows with what the stream really produces (doubling, capped at the expected
    // size), so a tiny hostile file cannot make the decoder allocate the size it claims.
    std::vector<std::uint8_t> out(std::min<std::size_t>(expected_bytes,
                                                        4 * encoded.size() + 65536));
    z_stream zs{};
    if (inflateInit(&zs) != Z_OK) {
        return make_error(ErrorKind::corrupt_data, "deflate: cannot initialise zlib");
    }
    zs.next_in = const_cast<Bytef*>(encoded.data());
    int rc = Z_OK;
    std::size_t in_left = encoded.size();
    for (;;) {
        // zlib counts in uInt: feed input and output in pieces below 4 GiB.
        if (zs.avail_in == 0 && in_left > 0) {
            zs.avail_in = uInt(std::min<std::size_t>(in_left, 1u << 30));
            in_left -= zs.avail_in;
        }
        if (zs.total_out == out.size()) {
            if (out.size() >= expected_bytes) {
                // Full: the stream must end here; one probe byte tells.
                std::uint8_t probe;
                zs.next_out = &probe;
                zs.avail_out = 1;
                rc = inflate(&zs, Z_NO_FLUSH);
                if (rc != Z_STREAM_END || zs.avail_out == 0) {
                    rc = rc == Z_STREAM_END ? Z_BUF_ERROR : rc;
                    if (zs.avail_out == 0) rc = Z_BUF_ERROR;
                }
                break;
            }
            out.resize(std::min(expected_bytes, 2 * out.size() + 1));
        }
        zs.next_out = out.data() + zs.total_out;
        zs.avail_out = uInt(std::min<std::size_t>(out.size() - zs.total_out, 1u << 30));
        rc = inflate(&zs, Z_NO_FLUSH);
        if (rc == Z_STREAM_END) break;
        if (rc != Z_OK && !(rc == Z_BUF_ERROR && zs.avail_out == 0)) break;
        if (rc == Z_OK && zs.avail_in == 0 && in_left == 0 && zs.avail_out > 0) {
            rc = Z_BUF_ERROR;  // input exhausted before the end of the stream: truncated
            break;
        }
    }
    const std::uint64_t consumed = zs.total_in, produced = zs.total_out;
    const bool overflow = produced >= expected_bytes && rc == Z_BUF_ERROR && zs.avail_out == 0;
    const std::string msg = zs.msg ? zs.msg : "";
    inflateEnd(&zs);
    if (rc == Z_STREAM_END && produced == expected_bytes && consumed == encoded.size()) {
        out.resize(expected_bytes);
        return out;
    }
    Error e = make_error(ErrorKind::corrupt_data, "");
    e.offset = consumed;
    if (rc == Z_STREAM_END && produced != expected_bytes) {
        e.message = "deflate: stream decodes to " + std::to_string(produced) + " bytes, expected " +
                    std::to_string(expected_bytes);
    } else if (rc == Z_STREAM_END) {
        e.message = "deflate: " + std::to_string(encoded.size() - consumed) +
                    " bytes after the end of the stream";
    } else if (overflow) {
        e.message = "deflate: stream decodes to more than the expected " +
                    std::to_string(expected_bytes) + " bytes";
    } else if (rc == Z_BUF_ERROR) {
        e.message = "deflate: truncated at byte " + std::to_string(encoded.size());
    } else {
        e.message = "deflate: invalid stream" + (msg.empty() ? std::string() : " (" + msg + ")");
    }
    return e;
}

}  // namespace imgtool::codec
