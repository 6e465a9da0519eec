// Fuzz target: huffman_decode_bytes (codec/entropy/huffman.hpp), the Huffman byte-stream stage: LEB128
// length, per-block code-length headers (run-length coded) and table-driven decoding.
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
#include "fuzz_check.hpp"

namespace {
constexpr std::size_t kMaxOutput = std::size_t{1} << 22;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace imgtool::codec;
    const std::span<const std::uint8_t> bytes(data, size);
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
