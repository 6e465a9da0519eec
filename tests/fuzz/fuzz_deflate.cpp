// Fuzz target: deflate_decode (codec/lossless/deflate.hpp), the zlib stage with its exact-size contract.
//
// Input: bytes 0..1 → expected_bytes (little-endian, 0..65535); the rest is the zlib stream.
// Invariants of a successful decode: exactly expected_bytes; the encoder's output for them
// decodes back to them; one byte more or less is refused.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/lossless/deflate.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace imgtool::codec;
    if (size < 2) return 0;
    const std::size_t expected = std::size_t(data[0]) | std::size_t(data[1]) << 8;
    const std::span<const std::uint8_t> stream(data + 2, size - 2);
    auto out = deflate_decode(stream, expected);
    if (!out) return 0;
    FUZZ_CHECK(out->size() == expected);
    FUZZ_CHECK(!deflate_decode(stream, expected + 1).ok());
    if (expected > 0) FUZZ_CHECK(!deflate_decode(stream, expected - 1).ok());
    const std::vector<std::uint8_t> enc = deflate_encode(*out);
    auto again = deflate_decode(enc, expected);
    FUZZ_CHECK(again.ok());
    FUZZ_CHECK(*again == *out);
    return 0;
}
