// Fuzz target: rle_escape_decode and packbits_decode (codec/lossless/rle.hpp).
//
// Input: byte 0 selects the decoder (bit 0: 0 escape RLE, 1 PackBits) and the element size
// (bits 1..3: element_bytes = 1..8); the rest is the encoded stream. max_output_bytes = 1 << 22.
// Invariants of a successful decode: at most max_output_bytes, a multiple of element_bytes; the
// *_exact decoder accepts the same stream for that size and gives the same bytes, and refuses
// any other size; the encoder's output for the decoded bytes decodes back to them.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/lossless/rle.hpp"
#include "fuzz_check.hpp"

namespace {
constexpr std::size_t kMaxOutput = std::size_t{1} << 22;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace imgtool::codec;
    if (size < 1) return 0;
    const bool packbits = (data[0] & 1) != 0;
    const std::size_t k = std::size_t((data[0] >> 1) & 7) + 1;
    const std::span<const std::uint8_t> stream(data + 1, size - 1);

    auto out = packbits ? packbits_decode(stream, k, kMaxOutput)
                        : rle_escape_decode(stream, k, kMaxOutput);
    if (!out) return 0;
    FUZZ_CHECK(out->size() <= kMaxOutput);
    FUZZ_CHECK(out->size() % k == 0);

    auto exact = packbits ? packbits_decode_exact(stream, k, out->size())
                          : rle_escape_decode_exact(stream, k, out->size());
    FUZZ_CHECK(exact.ok());
    FUZZ_CHECK(*exact == *out);
    auto longer = packbits ? packbits_decode_exact(stream, k, out->size() + k)
                           : rle_escape_decode_exact(stream, k, out->size() + k);
    FUZZ_CHECK(!longer.ok());
    if (!out->empty()) {
        auto shorter = packbits ? packbits_decode_exact(stream, k, out->size() - k)
                                : rle_escape_decode_exact(stream, k, out->size() - k);
        FUZZ_CHECK(!shorter.ok());
    }

    if (out->size() <= (std::size_t{1} << 16)) {
        const std::vector<std::uint8_t> enc =
            packbits ? packbits_encode(*out, k) : rle_escape_encode(*out, k);
        auto again = packbits ? packbits_decode_exact(enc, k, out->size())
                              : rle_escape_decode_exact(enc, k, out->size());
        FUZZ_CHECK(again.ok());
        FUZZ_CHECK(*again == *out);
    }
    return 0;
}
