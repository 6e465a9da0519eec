// Fuzz target: huffman_decode_bytes (codec/entropy/huffman.hpp), the Huffman byte-stream stage: LEB128
// length, per-block code-length headers (run-length coded) and table-driven decoding; and on the
// same input huffman4_decode_bytes (codec/entropy/huffman4.hpp), the four-stream stage (block
// table, 12-bit codes, stream sizes, the interleaved fast loop and the checked tails). The seeds
// named h4-* are huffman4 streams.
//
// The whole input is the encoded stream; max_output_bytes = 1 << 22.
// Invariants of a successful decode: the output holds at most max_output_bytes and exactly the
// length the varint declares; a one-byte-shorter limit is refused; the encoder's output for the
// decoded bytes decodes back to them.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/entropy/huffman.hpp"
#include "codec/entropy/huffman4.hpp"
#include "fuzz_check.hpp"

namespace {
constexpr std::size_t kMaxOutput = std::size_t{1} << 22;
}

namespace {

// huffman4: a successful decode has the declared length (within the limit), is refused with a
// one-byte-smaller limit, and re-encodes (default blocks) to a stream that decodes back.
void check_huffman4(std::span<const std::uint8_t> bytes) {
    using namespace imgtool::codec;
    auto out = huffman4_decode_bytes(bytes, kMaxOutput);
    if (!out) return;
    FUZZ_CHECK(out->size() <= kMaxOutput);
    std::uint64_t declared = 0;
    int shift = 0;
    for (std::size_t i = 0; i < bytes.size() && shift < 64; ++i, shift += 7) {
        declared |= std::uint64_t(bytes[i] & 0x7F) << shift;
        if (!(bytes[i] & 0x80)) break;
    }
    FUZZ_CHECK(declared == out->size());
    if (!out->empty()) FUZZ_CHECK(!huffman4_decode_bytes(bytes, out->size() - 1).ok());
    if (out->size() <= (std::size_t{1} << 16)) {
        const std::vector<std::uint8_t> enc = huffman4_encode_bytes(*out);
        auto again = huffman4_decode_bytes(enc, out->size());
        FUZZ_CHECK(again.ok());
        FUZZ_CHECK(*again == *out);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace imgtool::codec;
    const std::span<const std::uint8_t> bytes(data, size);
    check_huffman4(bytes);
    auto out = huffman_decode_bytes(bytes, kMaxOutput);
    if (!out) return 0;
    FUZZ_CHECK(out->size() <= kMaxOutput);

    // The declared length (LEB128 varint at the start) is the decoded size.
    std::uint64_t declared = 0;
    int shift = 0;
    for (std::size_t i = 0; i < size && shift < 64; ++i, shift += 7) {
        declared |= std::uint64_t(bytes[i] & 0x7F) << shift;
        if (!(bytes[i] & 0x80)) break;
    }
    FUZZ_CHECK(declared == out->size());
    if (!out->empty()) FUZZ_CHECK(!huffman_decode_bytes(bytes, out->size() - 1).ok());

    if (out->size() <= (std::size_t{1} << 16)) {
        const std::vector<std::uint8_t> enc = huffman_encode_bytes(*out);
        auto again = huffman_decode_bytes(enc, out->size());
        FUZZ_CHECK(again.ok());
        FUZZ_CHECK(*again == *out);
    }
    return 0;
}
