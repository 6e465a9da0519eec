// The imgtool container (.itc): one losslessly coded image with its shape, chain, stream sizes,
// payload and CRC-32, as specified in codec/lossless/FORMAT.md.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/lossless/chain.hpp"
#include "color/core/byte_reader.hpp"
#include "color/core/color_space.hpp"

namespace imgtool::codec {

inline constexpr std::uint16_t kContainerVersion = 1;

// True when the bytes start with the container's magic.
bool is_container(std::span<const std::uint8_t> bytes);

struct ContainerInfo {
    ImageShape shape;
    ColorSpace color_space = ColorSpace::unknown;
    Chain chain;
    std::vector<std::uint64_t> stage_input_bytes;
    std::uint64_t payload_offset = 0, payload_bytes = 0;
};

// Serialises an encoded image.
std::vector<std::uint8_t> write_container(const ImageShape& shape, ColorSpace color_space,
                                          const ChainEncoding& encoding);

// Parses and validates the header, sizes and CRC (corrupt_data with the byte offset on failure;
// limit_exceeded for dimensions beyond the limits).
Result<ContainerInfo> read_container_info(std::span<const std::uint8_t> bytes,
                                          const ImageLimits& limits = {});

// Parses and decodes; the image carries the stored colour space.
Result<Image> decode_container(std::span<const std::uint8_t> bytes, const ImageLimits& limits = {});

// Pieces shared by both container kinds (single image, frame sequence).
struct ContainerPrefix {
    std::uint8_t kind = 0;
    ImageShape shape;
    ColorSpace color_space = ColorSpace::unknown;
    std::uint8_t flags = 0;
};
// Magic .. flags (24 bytes).
void write_container_prefix(std::vector<std::uint8_t>& out, std::uint8_t kind,
                            const ImageShape& shape, ColorSpace color_space, std::uint8_t flags);
// Reads and validates the prefix; `bytes` is the whole file (for the magic and messages).
Result<ContainerPrefix> read_container_prefix(ByteReader& r, std::span<const std::uint8_t> bytes,
                                              const ImageLimits& limits);
// The last 4 bytes must be the CRC-32 of all bytes before them.
Status check_container_crc(std::span<const std::uint8_t> bytes);

// A stage record: stage count, ids, stage input sizes, payload length, payload.
struct StageRecord {
    Chain chain;
    std::vector<std::uint64_t> stage_input_bytes;
    std::uint64_t payload_offset = 0, payload_bytes = 0;
};
void write_stage_record(std::vector<std::uint8_t>& out, const ChainEncoding& encoding);
// Flag bit 0 of a coded image: 1 when its diff stage really applied the colour transform
// (rct asked, diff first, 3 or 4 channels); the single-image header and sequence keyframes
// both store it.
std::uint8_t rct_flag(const ChainEncoding& encoding, int channels);
// Reads a record whose payload must end at or before byte `end` of the file.
Result<StageRecord> read_stage_record(ByteReader& r, std::size_t end);

void put_le(std::vector<std::uint8_t>& out, std::uint64_t value, int bytes);
// corrupt_data "itc: <message>" at a byte offset.
Error container_error(std::size_t offset, std::string message);

}  // namespace imgtool::codec
