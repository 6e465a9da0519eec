// Tests of the huffman4 stage (codec/entropy/huffman4.hpp): round trips over sizes, block
// layouts and distributions (including ones whose unlimited Huffman code is deeper than 12
// bits), determinism, the stated layout, and hostile inputs: truncation at every length, every
// byte flipped, wrong sizes, over-long codes, trailing bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "codec/entropy/bit_io.hpp"
#include "codec/entropy/huffman.hpp"
#include "codec/entropy/huffman4.hpp"

namespace imgtool::codec {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes random_bytes(std::size_t n, std::uint32_t seed, int spread) {
    std::mt19937 rng(seed);
    std::geometric_distribution<int> g(1.0 / spread);
    Bytes out(n);
    for (auto& b : out) b = std::uint8_t(g(rng));
    return out;
}

void expect_round_trip(const Bytes& data, std::span<const std::size_t> blocks,
                       const std::string& what) {
    const Bytes enc = huffman4_encode_bytes(data, blocks);
    auto dec = huffman4_decode_bytes(enc, data.size());
    ASSERT_TRUE(dec) << what << ": " << dec.error().describe();
    EXPECT_EQ(*dec, data) << what;
    EXPECT_EQ(huffman4_encode_bytes(data, blocks), enc) << what << ": not deterministic";
    if (!data.empty()) {
        auto small = huffman4_decode_bytes(enc, data.size() - 1);
        ASSERT_FALSE(small) << what;
        EXPECT_EQ(small.error().kind, ErrorKind::limit_exceeded) << what;
    }
}

TEST(Huffman4RoundTrip, SizesAroundTheQuartersAndGroups) {
    for (std::size_t n : {0, 1, 2, 3, 4, 5, 7, 8, 9, 31, 32, 33, 63, 64, 65, 1000, 4099}) {
        expect_round_trip(random_bytes(n, 7 + std::uint32_t(n), 4), {}, "n=" + std::to_string(n));
        expect_round_trip(Bytes(n, 0xA5), {}, "constant n=" + std::to_string(n));
    }
}

TEST(Huffman4RoundTrip, AllByteValuesAndTwoSymbols) {
    Bytes all(256 * 37);
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = std::uint8_t(i * 97);
    expect_round_trip(all, {}, "all 256 values");
    Bytes two(5000);
    for (std::size_t i = 0; i < two.size(); ++i) two[i] = (i % 3 == 0) ? 200 : 3;
    expect_round_trip(two, {}, "two values");
}

TEST(Huffman4RoundTrip, DeepDistributionsAreLimitedTo12Bits) {
    // Fibonacci frequencies make the unlimited Huffman code as deep as there are symbols.
    Bytes data;
    std::uint64_t a = 1, b = 1;
    for (int s = 0; s < 24; ++s) {
        for (std::uint64_t k = 0; k < a; ++k) data.push_back(std::uint8_t(s));
        const std::uint64_t c = a + b;
        a = b;
        b = c;
    }
    std::mt19937 rng(3);
    std::shuffle(data.begin(), data.end(), rng);
    expect_round_trip(data, {}, "fibonacci");
    std::array<std::uint64_t, 256> freq{};
    for (std::uint8_t v : data) ++freq[v];
    const auto unlimited = huffman_code_lengths(freq, 32);
    EXPECT_GT(*std::max_element(unlimited.begin(), unlimited.end()), kHuffman4MaxCodeLength)
        << "the test distribution must need the limit";
}

TEST(Huffman4RoundTrip, BlockLayouts) {
    const Bytes data = random_bytes(300000, 11, 6);
    const std::vector<std::size_t> layouts[] = {
        {},                              // 256 KiB blocks
        {1, 2, 3},                       // tiny first blocks, the rest 256 KiB
        {0, 100000, 0, 200000},          // zero lengths skipped
        {300000},                        // one block
        {1000000},                       // longer than the data: clipped
        {150000, 150000, 5, 5},          // blocks beyond the data dropped
    };
    for (const auto& l : layouts) expect_round_trip(data, l, "layout of " + std::to_string(l.size()));
    // More than one 256 KiB block by default.
    expect_round_trip(random_bytes(700001, 5, 3), {}, "three default blocks");
}

TEST(Huffman4Layout, HeaderFieldsAsDocumented) {
    const Bytes data = random_bytes(1000, 2, 5);
    const std::size_t blocks[] = {600, 400};
    const Bytes enc = huffman4_encode_bytes(data, blocks);
    // varint 1000 = E8 07, block count 2, lengths 600 = D8 04 and 400 = 90 03.
    ASSERT_GE(enc.size(), 7u);
    EXPECT_EQ(enc[0], 0xE8);
    EXPECT_EQ(enc[1], 0x07);
    EXPECT_EQ(enc[2], 2);
    EXPECT_EQ(enc[3], 0xD8);
    EXPECT_EQ(enc[4], 0x04);
    EXPECT_EQ(enc[5], 0x90);
    EXPECT_EQ(enc[6], 0x03);
    EXPECT_EQ(huffman4_encode_bytes({}), Bytes({0, 0}));
}

// ---- hostile inputs -----------------------------------------------------------------------------

void expect_corrupt(const Bytes& enc, std::size_t limit, const std::string& what) {
    auto dec = huffman4_decode_bytes(enc, limit);
    ASSERT_FALSE(dec) << what << ": accepted";
    EXPECT_EQ(dec.error().kind, ErrorKind::corrupt_data) << what << ": " << dec.error().describe();
    EXPECT_TRUE(dec.error().offset.has_value()) << what << ": " << dec.error().describe();
    EXPECT_NE(dec.error().message.find("huffman4"), std::string::npos) << what;
}

TEST(Huffman4Hostile, EveryTruncationIsRefused) {
    const Bytes data = random_bytes(3000, 9, 4);
    const Bytes enc = huffman4_encode_bytes(data);
    for (std::size_t n = 0; n < enc.size(); ++n) {
        expect_corrupt(Bytes(enc.begin(), enc.begin() + std::ptrdiff_t(n)), data.size(),
                       "truncated to " + std::to_string(n));
    }
}

TEST(Huffman4Hostile, TrailingBytesAreRefused) {
    Bytes enc = huffman4_encode_bytes(random_bytes(500, 1, 4));
    enc.push_back(0);
    expect_corrupt(enc, 500, "trailing byte");
}

TEST(Huffman4Hostile, FlippedBytesNeverCrashAndKeepTheLength) {
    const Bytes data = random_bytes(2000, 4, 4);
    const Bytes enc = huffman4_encode_bytes(data, std::vector<std::size_t>{700, 1300});
    for (std::size_t i = 0; i < enc.size(); ++i) {
        for (std::uint8_t mask : {0x01, 0x80, 0xFF}) {
            Bytes bad = enc;
            bad[i] ^= mask;
            auto dec = huffman4_decode_bytes(bad, 4 * data.size());
            if (dec) {
                EXPECT_LE(dec->size(), 4 * data.size());
            } else {
                EXPECT_TRUE(dec.error().kind == ErrorKind::corrupt_data ||
                            dec.error().kind == ErrorKind::limit_exceeded)
                    << dec.error().describe();
            }
        }
    }
}

TEST(Huffman4Hostile, BadCountsAndLengths) {
    // Declared length beyond the limit.
    {
        auto dec = huffman4_decode_bytes(huffman4_encode_bytes(Bytes(100, 1)), 99);
        ASSERT_FALSE(dec);
        EXPECT_EQ(dec.error().kind, ErrorKind::limit_exceeded);
    }
    // n = 10 with 0 blocks, with a block count larger than the input, and with lengths that do
    // not add up; a zero block length.
    expect_corrupt({10, 0}, 100, "no blocks for 10 bytes");
    expect_corrupt({0, 1, 1}, 100, "a block for 0 bytes");
    expect_corrupt({10, 0x80, 0x80, 0x01}, 100, "block count beyond the input");
    expect_corrupt({10, 2, 4, 5, 0}, 100, "lengths 4 + 5 for 10 bytes");
    expect_corrupt({10, 2, 0, 10, 0}, 100, "zero block length");
    // Stream sizes beyond the input.
    {
        Bytes enc = huffman4_encode_bytes(random_bytes(400, 8, 3));
        // Header: 90 03 | 01 | 90 03 | code lengths ... | 4 x u32 sizes: patch the first size.
        BitReader r(std::span<const std::uint8_t>(enc).subspan(5));
        ASSERT_TRUE(read_code_lengths(r, 256));
        r.align();
        const std::size_t sizes_at = 5 + r.byte_position();
        Bytes bad = enc;
        bad[sizes_at + 3] = 0x7F;
        expect_corrupt(bad, 400, "stream size beyond the input");
        // A stream one byte shorter than stated, the next one byte longer: the split is wrong.
        bad = enc;
        bad[sizes_at] = std::uint8_t(bad[sizes_at] - 1);
        bad[sizes_at + 4] = std::uint8_t(bad[sizes_at + 4] + 1);
        expect_corrupt(bad, 400, "stream boundary moved");
    }
}

TEST(Huffman4Hostile, CodesLongerThan12BitsAreRefused) {
    // A complete code with lengths 1, 2, ..., 12, 13, 13: valid for `huffman`, not here.
    std::vector<std::uint8_t> lengths(256, 0);
    for (int s = 0; s < 12; ++s) lengths[std::size_t(s)] = std::uint8_t(s + 1);
    lengths[12] = lengths[13] = 13;
    ASSERT_TRUE(check_code_lengths(lengths));
    BitWriter w;
    write_code_lengths(w, lengths);
    const Bytes head = w.finish();
    Bytes enc = {8, 1, 8};
    enc.insert(enc.end(), head.begin(), head.end());
    for (int i = 0; i < 4 * 4 + 8; ++i) enc.push_back(0);
    expect_corrupt(enc, 8, "13-bit code");
}

}  // namespace
}  // namespace imgtool::codec
