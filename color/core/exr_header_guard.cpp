// OpenEXR header attribute sizes checked against the file size (see exr_header_guard.hpp).
#include "color/core/detail/exr_header_guard.hpp"

#include "color/core/byte_reader.hpp"

namespace imgtool {

namespace {

constexpr std::uint32_t kExrMagic = 20000630;  // 0x762f3101, little-endian on disk
constexpr std::uint32_t kMultipartFlag = 0x1000;

// Reads a null-terminated name; false when no terminator follows within the file.
bool read_name(ByteReader& r, std::string& out) {
    out.clear();
    while (r.remaining() > 0) {
        const char c = char(r.u8());
        if (c == '\0') return true;
        if (out.size() < 256) out.push_back(c);
    }
    return false;
}

}  // namespace

Status check_exr_header_sizes(std::span<const std::uint8_t> bytes, const std::string& path) {
    ByteReader r(bytes);
    if (bytes.size() < 8 || r.u32le() != kExrMagic) return {};
    const std::uint32_t version = r.u32le();
    const bool multipart = (version & kMultipartFlag) != 0;
    std::string name, type;
    // Single part: one header ending in an empty name. Multipart: headers, each ending in an
    // empty name, the list ending in one more empty name.
    for (int header = 0;; ++header) {
        int attributes = 0;
        for (;;) {
            if (!read_name(r, name)) return {};  // truncated: OpenEXR reports that itself
            if (name.empty()) break;
            ++attributes;
            const std::size_t at = r.offset();
            if (!read_name(r, type)) return {};
            const std::uint32_t size = r.u32le();
            if (r.failed()) return {};
            if (size > r.remaining()) {
                Error e = make_error(ErrorKind::corrupt_data,
                                     "OpenEXR header attribute '" + name + "' (" + type +
                                         ") declares " + std::to_string(size) + " bytes, only " +
                                         std::to_string(r.remaining()) + " follow",
                                     path);
                e.offset = at;
                return e;
            }
            r.skip(size);
        }
        if (!multipart || attributes == 0) return {};
    }
}

}  // namespace imgtool
