// Writing and reading the .itc container (codec/lossless/FORMAT.md); every field of a file being read is
// treated as hostile and checked before use.
#include "codec/lossless/container.hpp"

#include <cstring>

#include "codec/entropy/checksum.hpp"

namespace imgtool::codec {

namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'I', 'T', 'C', 0x0D, 0x0A, 0x1A, 0x0A};

std::uint8_t type_id(SampleType t) {
    switch (t) {
        case SampleType::uint8: return 0;
        case SampleType::uint16: return 1;
        case SampleType::float32: return 2;
    }
    return 0;
}

}  // namespace

void put_le(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}

Error container_error(std::size_t offset, std::string message) {
    Error e = make_error(ErrorKind::corrupt_data, "itc: " + std::move(message));
    e.offset = offset;
    return e;
}

bool is_container(std::span<const std::uint8_t> bytes) {
    return bytes.size() >= sizeof kMagic && std::memcmp(bytes.data(), kMagic, sizeof kMagic) == 0;
}

void write_container_prefix(std::vector<std::uint8_t>& out, std::uint8_t kind,
                            const ImageShape& shape, ColorSpace color_space, std::uint8_t flags) {
    out.insert(out.end(), std::begin(kMagic), std::end(kMagic));
    put_le(out, kContainerVersion, 2);
    put_le(out, kind, 1);
    put_le(out, 0, 1);
    put_le(out, std::uint32_t(shape.width), 4);
    put_le(out, std::uint32_t(shape.height), 4);
    put_le(out, std::uint8_t(shape.channels), 1);
    put_le(out, type_id(shape.type), 1);
    put_le(out, std::uint8_t(color_space), 1);
    put_le(out, flags, 1);
}

Result<ContainerPrefix> read_container_prefix(ByteReader& r, std::span<const std::uint8_t> bytes,
                                              const ImageLimits& limits) {
    if (!is_container(bytes)) return container_error(0, "not an imgtool container (bad magic)");
    r.skip(sizeof kMagic);
    const std::uint16_t version = r.u16le();
    ContainerPrefix p;
    p.kind = r.u8();
    const std::uint8_t reserved = r.u8();
    const std::uint32_t w = r.u32le(), h = r.u32le();
    const std::uint8_t channels = r.u8(), type = r.u8(), cs = r.u8();
    p.flags = r.u8();
    if (Status st = r.check("itc header"); !st) return st.error();
    if (version != kContainerVersion) {
        return container_error(8, "unsupported container version " + std::to_string(version) +
                                      " (this imgtool reads version " +
                                      std::to_string(kContainerVersion) + ")");
    }
    if (p.kind > 1) return container_error(10, "unknown container kind " + std::to_string(p.kind));
    if (reserved != 0) return container_error(11, "reserved byte is " + std::to_string(reserved));
    if (w == 0 || h == 0 || w > INT32_MAX || h > INT32_MAX) {
        return container_error(12, "invalid dimensions " + std::to_string(w) + "x" +
                                       std::to_string(h));
    }
    if (channels < 1 || channels > 4) {
        return container_error(20, "invalid channel count " + std::to_string(channels));
    }
    if (type > 2) return container_error(21, "unknown sample type " + std::to_string(type));
    if (cs > std::uint8_t(kLastColorSpace)) {
        return container_error(22, "unknown colour space " + std::to_string(cs));
    }
    if (p.flags > 1) return container_error(23, "unknown flags " + std::to_string(p.flags));
    p.shape = {int(w), int(h), channels,
               type == 0 ? SampleType::uint8
                         : (type == 1 ? SampleType::uint16 : SampleType::float32)};
    p.color_space = ColorSpace(cs);
    auto size = checked_image_bytes(w, h, channels, p.shape.type, limits);
    if (!size) {
        Error e = size.error();
        e.message = "itc: header declares " + std::to_string(w) + "x" + std::to_string(h) +
                    " pixels in a " + std::to_string(bytes.size()) + "-byte file: " + e.message;
        e.offset = 12;
        return e;
    }
    return p;
}

Status check_container_crc(std::span<const std::uint8_t> bytes) {
    if (bytes.size() < 4) return container_error(bytes.size(), "truncated: no CRC");
    const std::size_t crc_at = bytes.size() - 4;
    std::uint32_t stored = 0;
    for (int i = 0; i < 4; ++i) stored |= std::uint32_t(bytes[crc_at + i]) << (8 * i);
    const std::uint32_t actual = crc32(bytes.first(crc_at));
    if (stored != actual) {
        return container_error(crc_at, "CRC mismatch (stored " + std::to_string(stored) +
                                           ", computed " + std::to_string(actual) +
                                           "): the file is damaged or truncated");
    }
    return {};
}

void write_stage_record(std::vector<std::uint8_t>& out, const ChainEncoding& enc) {
    put_le(out, enc.chain.stages.size(), 1);
    for (Stage s : enc.chain.stages) put_le(out, std::uint8_t(s), 1);
    for (std::uint64_t n : enc.stage_input_bytes) put_le(out, n, 8);
    put_le(out, enc.payload.size(), 8);
    out.insert(out.end(), enc.payload.begin(), enc.payload.end());
}

Result<StageRecord> read_stage_record(ByteReader& r, std::size_t end) {
    StageRecord rec;
    const std::size_t n_at = r.offset();
    const std::uint8_t n = r.u8();
    if (Status st = r.check("itc stage table"); !st) return st.error();
    if (n < 1 || n > kMaxChainStages) {
        return container_error(n_at, "invalid stage count " + std::to_string(n));
    }
    auto ids = r.bytes(n);
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const bool known = ids[i] >= 1 && ids[i] <= 7;  // rle .. deflate, ctx, huffman4
        if (!known) {
            return container_error(n_at + 1 + i, "unknown stage id " + std::to_string(ids[i]));
        }
        rec.chain.stages.push_back(Stage(ids[i]));
    }
    for (int i = 0; i < n; ++i) rec.stage_input_bytes.push_back(r.u64le());
    const std::uint64_t payload = r.u64le();
    if (Status st = r.check("itc stage table"); !st) return st.error();
    rec.payload_offset = r.offset();
    if (rec.payload_offset > end || payload > end - rec.payload_offset) {
        return container_error(end, "truncated: a " + std::to_string(payload) +
                                        "-byte payload is announced, " +
                                        std::to_string(end > rec.payload_offset
                                                           ? end - rec.payload_offset
                                                           : 0) +
                                        " bytes follow");
    }
    rec.payload_bytes = payload;
    r.skip(std::size_t(payload));
    return rec;
}

std::uint8_t rct_flag(const ChainEncoding& enc, int channels) {
    const bool applied = enc.chain.rct && !enc.chain.stages.empty() &&
                         enc.chain.stages.front() == Stage::diff && channels >= 3;
    return applied ? 1 : 0;
}

std::vector<std::uint8_t> write_container(const ImageShape& shape, ColorSpace color_space,
                                          const ChainEncoding& enc) {
    std::vector<std::uint8_t> out;
    out.reserve(64 + enc.payload.size());
    write_container_prefix(out, 0, shape, color_space, rct_flag(enc, shape.channels));
    write_stage_record(out, enc);
    put_le(out, crc32(out), 4);
    return out;
}

Result<ContainerInfo> read_container_info(std::span<const std::uint8_t> bytes,
                                          const ImageLimits& limits) {
    ByteReader r(bytes);
    auto prefix = read_container_prefix(r, bytes, limits);
    if (!prefix) return prefix.error();
    if (prefix->kind != 0) {
        return container_error(10, "this container holds a frame sequence (use seq decode)");
    }
    // The CRC is checked before anything else is believed: a damaged file is reported as such.
    if (Status st = check_container_crc(bytes); !st) return st.error();
    ContainerInfo info;
    info.shape = prefix->shape;
    info.color_space = prefix->color_space;
    auto rec = read_stage_record(r, bytes.size() - 4);
    if (!rec) return rec.error();
    info.chain = rec->chain;
    info.chain.rct = prefix->flags & 1;
    info.stage_input_bytes = rec->stage_input_bytes;
    info.payload_offset = rec->payload_offset;
    info.payload_bytes = rec->payload_bytes;
    if (Status st = check_chain(info.chain, info.shape.type); !st) {
        return container_error(25, st.error().message);
    }
    if (r.offset() != bytes.size() - 4) {
        return container_error(r.offset(), std::to_string(bytes.size() - 4 - r.offset()) +
                                               " unexpected bytes before the CRC");
    }
    return info;
}

Result<Image> decode_container(std::span<const std::uint8_t> bytes, const ImageLimits& limits) {
    auto info = read_container_info(bytes, limits);
    if (!info) return info.error();
    // A stage's error offset is relative to the stream that stage decodes (for the last stage
    // the payload, which starts at info->payload_offset); the message names the stage.
    auto img = decode_chain(info->chain, info->stage_input_bytes,
                            bytes.subspan(info->payload_offset, info->payload_bytes), info->shape,
                            limits);
    if (!img) return img.error();
    img->set_color_space(info->color_space);
    return img;
}

}  // namespace imgtool::codec
