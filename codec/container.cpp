// Writing and reading the .itc container (codec/FORMAT.md); every field of a file being read is
// treated as hostile and checked before use.
#include "codec/container.hpp"

#include <cstring>

#include "codec/deflate.hpp"
#include "color/byte_reader.hpp"

namespace imgtool::codec {

namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'I', 'T', 'C', 0x0D, 0x0A, 0x1A, 0x0A};

void put(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}

std::uint8_t type_id(SampleType t) {
    switch (t) {
        case SampleType::uint8: return 0;
        case SampleType::uint16: return 1;
        case SampleType::float32: return 2;
    }
    return 0;
}

Error corrupt_at(std::size_t offset, std::string message) {
    Error e = make_error(ErrorKind::corrupt_data, "itc: " + std::move(message));
    e.offset = offset;
    return e;
}

}  // namespace

bool is_container(std::span<const std::uint8_t> bytes) {
    return bytes.size() >= sizeof kMagic && std::memcmp(bytes.data(), kMagic, sizeof kMagic) == 0;
}

std::vector<std::uint8_t> write_container(const ImageShape& shape, ColorSpace color_space,
                                          const ChainEncoding& enc) {
    std::vector<std::uint8_t> out(std::begin(kMagic), std::end(kMagic));
    out.reserve(64 + enc.payload.size());
    put(out, kContainerVersion, 2);
    put(out, 0, 1);  // kind: single image
    put(out, 0, 1);
    put(out, std::uint32_t(shape.width), 4);
    put(out, std::uint32_t(shape.height), 4);
    put(out, std::uint8_t(shape.channels), 1);
    put(out, type_id(shape.type), 1);
    put(out, std::uint8_t(color_space), 1);
    put(out, enc.chain.rct ? 1 : 0, 1);
    put(out, enc.chain.stages.size(), 1);
    for (Stage s : enc.chain.stages) put(out, std::uint8_t(s), 1);
    for (std::uint64_t n : enc.stage_input_bytes) put(out, n, 8);
    put(out, enc.payload.size(), 8);
    out.insert(out.end(), enc.payload.begin(), enc.payload.end());
    put(out, crc32(out), 4);
    return out;
}

Result<ContainerInfo> read_container_info(std::span<const std::uint8_t> bytes,
                                          const ImageLimits& limits) {
    if (!is_container(bytes)) {
        return corrupt_at(0, "not an imgtool container (bad magic)");
    }
    ByteReader r(bytes);
    r.skip(sizeof kMagic);
    const std::size_t version_at = r.offset();
    const std::uint16_t version = r.u16le();
    const std::uint8_t kind = r.u8();
    r.u8();
    if (Status st = r.check("itc header"); !st) return st.error();
    if (version != kContainerVersion) {
        return corrupt_at(version_at, "unsupported container version " + std::to_string(version) +
                                          " (this imgtool reads version " +
                                          std::to_string(kContainerVersion) + ")");
    }
    if (kind != 0) {
        return corrupt_at(version_at + 2, "container kind " + std::to_string(kind) +
                                              " is not a single image");
    }
    ContainerInfo info;
    const std::uint32_t w = r.u32le(), h = r.u32le();
    const std::size_t channels_at = r.offset();
    const std::uint8_t channels = r.u8(), type = r.u8(), cs = r.u8(), flags = r.u8();
    const std::uint8_t n = r.u8();
    if (Status st = r.check("itc header"); !st) return st.error();
    if (w == 0 || h == 0 || w > INT32_MAX || h > INT32_MAX) {
        return corrupt_at(12, "invalid dimensions " + std::to_string(w) + "x" + std::to_string(h));
    }
    if (channels < 1 || channels > 4) {
        return corrupt_at(channels_at, "invalid channel count " + std::to_string(channels));
    }
    if (type > 2) return corrupt_at(channels_at + 1, "unknown sample type " + std::to_string(type));
    if (cs > std::uint8_t(ColorSpace::xyz)) {
        return corrupt_at(channels_at + 2, "unknown colour space " + std::to_string(cs));
    }
    if (flags > 1) return corrupt_at(channels_at + 3, "unknown flags " + std::to_string(flags));
    if (n < 1 || n > kMaxChainStages) {
        return corrupt_at(channels_at + 4, "invalid stage count " + std::to_string(n));
    }
    info.shape = {int(w), int(h), channels,
                  type == 0 ? SampleType::uint8
                            : (type == 1 ? SampleType::uint16 : SampleType::float32)};
    info.color_space = ColorSpace(cs);
    info.chain.rct = flags & 1;
    auto size = checked_image_bytes(w, h, channels, info.shape.type, limits);
    if (!size) {
        Error e = size.error();
        e.message = "itc: header declares " + std::to_string(w) + "x" + std::to_string(h) +
                    " pixels in a " + std::to_string(bytes.size()) + "-byte file: " + e.message;
        e.offset = 12;
        return e;
    }
    const std::size_t stages_at = r.offset();
    auto ids = r.bytes(n);
    for (std::size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] < 1 || ids[i] > 5) {
            return corrupt_at(stages_at + i, "unknown stage id " + std::to_string(ids[i]));
        }
        info.chain.stages.push_back(Stage(ids[i]));
    }
    for (int i = 0; i < n; ++i) info.stage_input_bytes.push_back(r.u64le());
    const std::size_t payload_len_at = r.offset();
    const std::uint64_t payload = r.u64le();
    if (Status st = r.check("itc header"); !st) return st.error();
    if (Status st = check_chain(info.chain, info.shape.type); !st) {
        return corrupt_at(stages_at, st.error().message);
    }
    info.payload_offset = r.offset();
    if (payload > r.remaining() || r.remaining() - payload < 4) {
        Error e = corrupt_at(bytes.size(), "truncated: the header announces a " +
                                               std::to_string(payload) +
                                               "-byte payload and a CRC, " +
                                               std::to_string(r.remaining()) + " bytes follow");
        (void)payload_len_at;
        return e;
    }
    if (r.remaining() - payload > 4) {
        return corrupt_at(info.payload_offset + payload + 4,
                          std::to_string(r.remaining() - payload - 4) +
                              " unexpected bytes after the CRC");
    }
    info.payload_bytes = payload;
    const std::size_t crc_at = info.payload_offset + payload;
    std::uint32_t stored = 0;
    for (int i = 0; i < 4; ++i) stored |= std::uint32_t(bytes[crc_at + i]) << (8 * i);
    const std::uint32_t actual = crc32(bytes.first(crc_at));
    if (stored != actual) {
        return corrupt_at(crc_at, "CRC mismatch (stored " + std::to_string(stored) +
                                      ", computed " + std::to_string(actual) +
                                      "): the file is damaged");
    }
    return info;
}

Result<Image> decode_container(std::span<const std::uint8_t> bytes, const ImageLimits& limits) {
    auto info = read_container_info(bytes, limits);
    if (!info) return info.error();
    auto img = decode_chain(info->chain, info->stage_input_bytes,
                            bytes.subspan(info->payload_offset, info->payload_bytes), info->shape,
                            limits);
    // A stage's error offset is relative to the stream that stage decodes (for the last stage
    // the payload, which starts at info->payload_offset); the message names the stage.
    if (!img) return img.error();
    img->set_color_space(info->color_space);
    return img;
}

}  // namespace imgtool::codec
