// Fuzz target: decode_container (codec/lossless/container.hpp), the whole .itc reader: header, stage
// table, CRC, and every stage decoder behind it.
//
// Each input is decoded twice: as given (so the header and CRC checks are fuzzed), and, when it
// starts with the container magic, once more with its last 4 bytes replaced by the CRC-32 of the
// rest, so that mutations of the stage table and payload reach the stage decoders instead of
// stopping at the CRC check. Limits: ImageLimits{1 << 22} pixels, so no allocation exceeds a few
// tens of MiB whatever the header says.
//
// Invariants of a successful decode: the header parses, the image has exactly the header's
// width, height, channels, sample type and colour space and width·height·channels·bytes bytes
// within the limit; and re-encoding it with the same chain decodes to the same pixels.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/lossless/chain.hpp"
#include "codec/lossless/container.hpp"
#include "codec/entropy/checksum.hpp"
#include "fuzz_check.hpp"

namespace {

using namespace imgtool;
using namespace imgtool::codec;

const ImageLimits kLimits{std::uint64_t{1} << 22};

void decode_and_check(std::span<const std::uint8_t> bytes) {
    auto img = decode_container(bytes, kLimits);
    if (!img) return;
    auto info = read_container_info(bytes, kLimits);
    FUZZ_CHECK(info.ok());
    const ImageShape& s = info->shape;
    FUZZ_CHECK(img->width() == s.width);
    FUZZ_CHECK(img->height() == s.height);
    FUZZ_CHECK(img->channels() == s.channels);
    FUZZ_CHECK(img->type() == s.type);
    FUZZ_CHECK(img->color_space() == info->color_space);
    FUZZ_CHECK(std::uint64_t(s.width) * std::uint64_t(s.height) <= kLimits.max_pixels);
    FUZZ_CHECK(img->size_bytes() ==
               std::size_t(s.width) * std::size_t(s.height) * std::size_t(s.channels) *
                   sample_bytes(s.type));
    FUZZ_CHECK(info->stage_input_bytes.size() == info->chain.stages.size());
    FUZZ_CHECK(info->payload_offset + info->payload_bytes + 4 == bytes.size());

    // Round trip through the encoder of the same chain (small images only: keeps execs fast).
    if (img->size_bytes() > (std::size_t{1} << 16)) return;
    auto enc = encode_chain(img->view(), info->chain);
    FUZZ_CHECK(enc.ok());
    const std::vector<std::uint8_t> file = write_container(s, info->color_space, *enc);
    auto again = decode_container(file, kLimits);
    FUZZ_CHECK(again.ok());
    FUZZ_CHECK(same_pixels(again->view(), img->view()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::uint8_t> bytes(data, size);
    decode_and_check(bytes);
    if (is_container(bytes) && size > 4 + 25) {
        std::vector<std::uint8_t> fixed(bytes.begin(), bytes.end());
        const std::uint32_t crc = crc32(std::span(fixed).first(size - 4));
        for (int i = 0; i < 4; ++i) fixed[size - 4 + i] = std::uint8_t(crc >> (8 * i));
        if (!std::equal(fixed.begin(), fixed.end(), bytes.begin())) decode_and_check(fixed);
    }
    return 0;
}
