// The imgtool container (.itc): one losslessly coded image with its shape, chain, stream sizes,
// payload and CRC-32, as specified in codec/FORMAT.md.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/chain.hpp"
#include "color/color_space.hpp"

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

}  // namespace imgtool::codec
