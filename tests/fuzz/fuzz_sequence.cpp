// Fuzz target: the frame-sequence reader (codec/lossless/sequence.hpp): header, frame table, CRC, and the
// keyframe and delta decoders behind it. As for the container target, each input that starts with
// the magic is decoded once as given and once with a corrected CRC, so mutations reach the frame
// decoders. Limits: ImageLimits{1 << 20} pixels per frame.
//
// Invariants of a successful decode: as many frames as the table says, each of the header's
// shape; random access to the last frame equals the sequential decode.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/entropy/checksum.hpp"
#include "codec/lossless/sequence.hpp"
#include "fuzz_check.hpp"

namespace {

using namespace imgtool;
using namespace imgtool::codec;

const ImageLimits kLimits{std::uint64_t{1} << 20};

void decode_and_check(std::span<const std::uint8_t> bytes) {
    auto frames = decode_sequence(bytes, kLimits);
    if (!frames) return;
    auto info = read_sequence_info(bytes, kLimits);
    FUZZ_CHECK(info.ok());
    FUZZ_CHECK(frames->size() == info->frames.size());
    for (const Image& f : *frames) {
        FUZZ_CHECK(f.width() == info->shape.width && f.height() == info->shape.height);
        FUZZ_CHECK(f.channels() == info->shape.channels && f.type() == SampleType::uint8);
    }
    const int last = int(frames->size()) - 1;
    auto one = decode_sequence_frame(bytes, *info, last, kLimits);
    FUZZ_CHECK(one.ok());
    FUZZ_CHECK(same_pixels(one->view(), frames->back().view()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::uint8_t> bytes(data, size);
    decode_and_check(bytes);
    if (is_sequence(bytes) && size > 40) {
        std::vector<std::uint8_t> fixed(bytes.begin(), bytes.end());
        const std::uint32_t crc = crc32(std::span(fixed).first(size - 4));
        for (int i = 0; i < 4; ++i) fixed[size - 4 + i] = std::uint8_t(crc >> (8 * i));
        if (!std::equal(fixed.begin(), fixed.end(), bytes.begin())) decode_and_check(fixed);
    }
    return 0;
}
