// BitWriter / BitReader: MSB-first layout, random round trips, alignment, positions, and the
// sticky overrun flag with its error when reading past the end.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "codec/entropy/bit_io.hpp"

namespace imgtool::codec {
namespace {

std::uint64_t low_bits(std::uint64_t v, int count) {
    return count == 64 ? v : v & ((std::uint64_t{1} << count) - 1);
}

TEST(BitWriter, IsMsbFirst) {
    BitWriter w;
    w.put(0b1, 1);
    w.put(0b01, 2);
    w.put(0b00110, 5);   // first byte 1 01 00110 = 0xA6
    w.put(0xBEEF, 16);
    w.put(0b11, 2);      // then 11 + six zero bits of padding
    EXPECT_EQ(w.bit_count(), 26u);
    const std::vector<std::uint8_t> bytes = w.finish();
    EXPECT_EQ(bytes, (std::vector<std::uint8_t>{0xA6, 0xBE, 0xEF, 0xC0}));
}

TEST(BitWriter, IgnoresBitsAboveCountAndZeroCounts) {
    BitWriter w;
    w.put(0xFFFF'FFFF'FFFF'FFF0u, 4);  // only the low 4 bits (0000) count
    w.put(0xFFu, 0);
    w.put(0xFu, 4);
    EXPECT_EQ(w.finish(), (std::vector<std::uint8_t>{0x0F}));
}

TEST(BitWriter, AlignPadsWithZerosAndFinishResets) {
    BitWriter w;
    w.align();
    EXPECT_EQ(w.bit_count(), 0u);
    w.put(1, 1);
    w.align();
    EXPECT_EQ(w.bit_count(), 8u);
    w.align();
    EXPECT_EQ(w.bit_count(), 8u);
    w.put(0x5, 3);
    EXPECT_EQ(w.finish(), (std::vector<std::uint8_t>{0x80, 0xA0}));
    EXPECT_EQ(w.bit_count(), 0u);
    EXPECT_TRUE(w.finish().empty());
    w.put(0xAB, 8);
    EXPECT_EQ(w.finish(), (std::vector<std::uint8_t>{0xAB}));
}

TEST(BitWriter, WidePutsOf58To64Bits) {
    BitWriter w;
    w.put(1, 1);
    w.put(0x0123'4567'89AB'CDEFu, 64);
    w.put(0x7F, 7);
    const std::vector<std::uint8_t> b = w.finish();
    ASSERT_EQ(b.size(), 9u);
    BitReader r(b);
    EXPECT_EQ(r.get(1), 1u);
    EXPECT_EQ(r.get(32), 0x0123'4567u);
    EXPECT_EQ(r.get(32), 0x89AB'CDEFu);
    EXPECT_EQ(r.get(7), 0x7Fu);
    EXPECT_FALSE(r.overrun());
}

TEST(BitIo, RandomSequencesRoundTrip) {
    std::mt19937_64 rng(12345);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<std::pair<std::uint64_t, int>> items;
        const int count = static_cast<int>(rng() % 5000);
        BitWriter w;
        std::size_t bits = 0;
        for (int i = 0; i < count; ++i) {
            // Mostly short codes, some wide ones, and occasional aligns (count -1).
            const int kind = static_cast<int>(rng() % 16);
            int n = kind < 10 ? static_cast<int>(rng() % 17)
                              : kind < 15 ? static_cast<int>(rng() % 65) : -1;
            if (n < 0) {
                w.align();
                bits = (bits + 7) / 8 * 8;
                items.emplace_back(0, -1);
                continue;
            }
            const std::uint64_t v = rng();
            w.put(v, n);
            bits += static_cast<std::size_t>(n);
            items.emplace_back(low_bits(v, n), n);
            ASSERT_EQ(w.bit_count(), bits);
        }
        const std::vector<std::uint8_t> bytes = w.finish();
        ASSERT_EQ(bytes.size(), (bits + 7) / 8);

        BitReader r(bytes);
        std::size_t pos = 0;
        for (const auto& [v, n] : items) {
            if (n < 0) {
                r.align();
                pos = (pos + 7) / 8 * 8;
                ASSERT_EQ(r.byte_position(), pos / 8);
                continue;
            }
            std::uint64_t got;
            if (n > 32) {
                const std::uint64_t hi = r.get(n - 32);
                got = hi << 32 | r.get(32);
            } else if (n > 0 && rng() % 2) {
                got = r.peek(n);
                ASSERT_EQ(r.peek(n), got);  // peek does not consume
                r.skip(n);
            } else {
                got = r.get(n);
            }
            ASSERT_EQ(got, v) << "trial " << trial << " at bit " << pos;
            pos += static_cast<std::size_t>(n);
            ASSERT_EQ(r.bit_position(), pos);
        }
        EXPECT_FALSE(r.overrun());
        EXPECT_TRUE(r.check("test").ok());
    }
}

TEST(BitReader, FastPathsAgreeWithCheckedOnes) {
    std::vector<std::uint8_t> data(1000);
    std::mt19937 rng(7);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    BitReader a(data), b(data);
    while (a.bit_position() < data.size() * 8 - 64) {
        b.refill();
        for (int k = 0; k < 4; ++k) {
            const int n = 1 + static_cast<int>(rng() % 14);
            ASSERT_EQ(b.peek_fast(n), a.peek(n));
            a.skip(n);
            b.skip_fast(n);
        }
    }
    EXPECT_EQ(a.bit_position(), b.bit_position());
}

TEST(BitReader, ReadingExactlyToTheEndIsNoOverrun) {
    const std::vector<std::uint8_t> data = {0x12, 0x34, 0x56};
    BitReader r(data);
    EXPECT_EQ(r.get(20), 0x12345u);
    EXPECT_EQ(r.peek(32), 0x6000'0000u);  // peeking past the end gives zeros, no overrun
    EXPECT_FALSE(r.overrun());
    EXPECT_EQ(r.get(4), 0x6u);
    EXPECT_FALSE(r.overrun());
    EXPECT_EQ(r.byte_position(), 3u);
    EXPECT_TRUE(r.check("block").ok());
}

TEST(BitReader, OverrunGivesZerosAndIsSticky) {
    const std::vector<std::uint8_t> data = {0xFF, 0xFF, 0xFF};
    BitReader r(data);
    EXPECT_EQ(r.get(20), 0xFFFFFu);
    EXPECT_EQ(r.get(8), 0xF0u);  // four real one bits, then zeros
    EXPECT_TRUE(r.overrun());
    for (int i = 0; i < 100; ++i) EXPECT_EQ(r.get(32), 0u);
    r.align();
    EXPECT_TRUE(r.overrun());
    const Status st = r.check("block");
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().kind, ErrorKind::corrupt_data);
    EXPECT_EQ(st.error().message, "block: truncated at byte 3");
}

TEST(BitReader, EmptyInput) {
    BitReader r(std::span<const std::uint8_t>{});
    EXPECT_EQ(r.get(0), 0u);
    EXPECT_FALSE(r.overrun());
    EXPECT_EQ(r.get(1), 0u);
    EXPECT_TRUE(r.overrun());
    EXPECT_EQ(r.check("x").error().message, "x: truncated at byte 0");
}

TEST(BitReader, NeverReadsOutsideTheSpan) {
    // The span is a window into a larger buffer filled with ones: bits after the window must
    // still read as zeros (and AddressSanitizer would catch a read beyond a heap buffer).
    std::vector<std::uint8_t> big(64, 0xFF);
    for (std::size_t len = 0; len <= 20; ++len) {
        BitReader r(std::span<const std::uint8_t>(big.data() + 10, len));
        std::size_t ones = 0;
        for (int i = 0; i < 40; ++i) ones += static_cast<std::size_t>(__builtin_popcount(r.get(13)));
        EXPECT_EQ(ones, len * 8) << len;
        EXPECT_TRUE(r.overrun());
    }
    // Exactly sized heap buffers of every length up to 17, read in odd-sized steps.
    for (std::size_t len = 0; len <= 17; ++len) {
        std::vector<std::uint8_t> exact(len, 0xA5);
        BitReader r(exact);
        for (int i = 0; i < 30; ++i) (void)r.get(7);
        EXPECT_EQ(r.overrun(), 30 * 7 > static_cast<int>(len * 8));
    }
}

TEST(BitReader, AlignAndBytePosition) {
    const std::vector<std::uint8_t> data = {0xAB, 0xCD, 0xEF, 0x01};
    BitReader r(data);
    EXPECT_EQ(r.byte_position(), 0u);
    r.align();
    EXPECT_EQ(r.byte_position(), 0u);
    (void)r.get(3);
    EXPECT_EQ(r.byte_position(), 1u);  // a partly read byte counts as read
    r.align();
    EXPECT_EQ(r.bit_position(), 8u);
    EXPECT_EQ(r.get(8), 0xCDu);
    r.align();
    EXPECT_EQ(r.get(16), 0xEF01u);
    EXPECT_EQ(r.byte_position(), 4u);
    EXPECT_FALSE(r.overrun());
}

}  // namespace
}  // namespace imgtool::codec
