// Run-length coding: the escape-symbol scheme and PackBits on elements of 1..8 bytes. Bit-exact
// round trips on many data shapes, hand-worked encodings (including Apple's TN1023 example),
// size bounds, and decoders fed truncated, bit-flipped and random streams.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "codec/lossless/rle.hpp"

namespace imgtool::codec {
namespace {

using Bytes = std::vector<std::uint8_t>;

constexpr std::size_t kElementSizes[] = {1, 2, 3, 4, 6, 8};

// ---- generators ---------------------------------------------------------------------------------

Bytes random_bytes(std::size_t n, std::uint32_t seed) {
    std::mt19937 rng(seed);
    Bytes b(n);
    for (auto& v : b) v = std::uint8_t(rng());
    return b;
}

Bytes random_element(std::size_t k, std::mt19937& rng) {
    Bytes e(k);
    for (auto& v : e) v = std::uint8_t(rng());
    return e;
}

void append_run(Bytes& out, const Bytes& element, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) out.insert(out.end(), element.begin(), element.end());
}

// Runs of random elements with lengths drawn from 1..max_run.
Bytes runs(std::size_t k, std::size_t count, std::size_t max_run, std::uint32_t seed) {
    std::mt19937 rng(seed);
    Bytes out;
    for (std::size_t i = 0; i < count; ++i) {
        append_run(out, random_element(k, rng), 1 + rng() % max_run);
    }
    return out;
}

Bytes alternating(std::size_t k, std::size_t elements) {
    Bytes a(k, 0x11), b(k, 0xEE);
    a[0] = 0x12;
    Bytes out;
    for (std::size_t i = 0; i < elements; ++i) append_run(out, i % 2 ? b : a, 1);
    return out;
}

Bytes constant(std::size_t k, std::size_t elements, std::uint8_t v = 0x42) {
    return Bytes(k * elements, v);
}

// ---- the two codecs behind one interface --------------------------------------------------------

struct Codec {
    const char* name;
    Bytes (*encode)(std::span<const std::uint8_t>, std::size_t);
    Result<Bytes> (*decode)(std::span<const std::uint8_t>, std::size_t, std::size_t);
    Result<Bytes> (*decode_exact)(std::span<const std::uint8_t>, std::size_t, std::size_t);
    std::size_t (*split_for)(std::size_t k);  // longest run one token holds, element size k
};

Bytes escape_encode(std::span<const std::uint8_t> d, std::size_t k) {
    return rle_escape_encode(d, k);
}

const Codec kEscape{"escape", escape_encode, rle_escape_decode, rle_escape_decode_exact,
                    [](std::size_t k) -> std::size_t { return k <= 2 ? 256 : 255; }};
const Codec kPackbits{"packbits", packbits_encode, packbits_decode, packbits_decode_exact,
                      [](std::size_t) -> std::size_t { return 128; }};
const Codec* const kCodecs[] = {&kEscape, &kPackbits};

// The largest valid encoding of `size` bytes (the documented bounds).
std::size_t size_bound(const Codec& c, const Bytes& data, std::size_t k) {
    if (&c == &kPackbits) return data.size() + (data.size() / k + 127) / 128;
    const std::uint8_t esc = rle_choose_escape(data);
    return 1 + data.size() + std::size_t(std::count(data.begin(), data.end(), esc));
}

void expect_round_trip(const Codec& c, const Bytes& data, std::size_t k) {
    SCOPED_TRACE(std::string(c.name) + " k=" + std::to_string(k) +
                 " size=" + std::to_string(data.size()));
    const Bytes enc = c.encode(data, k);
    EXPECT_LE(enc.size(), size_bound(c, data, k));
    auto dec = c.decode(enc, k, data.size());
    ASSERT_TRUE(dec.ok()) << dec.error().describe();
    EXPECT_TRUE(*dec == data);
    auto exact = c.decode_exact(enc, k, data.size());
    ASSERT_TRUE(exact.ok()) << exact.error().describe();
    EXPECT_TRUE(*exact == data);
    if (!data.empty()) {
        auto capped = c.decode(enc, k, data.size() - 1);
        ASSERT_FALSE(capped.ok());
        EXPECT_EQ(capped.error().kind, ErrorKind::limit_exceeded);
        EXPECT_TRUE(capped.error().offset.has_value());
        auto wrong = c.decode_exact(enc, k, data.size() + k);
        ASSERT_FALSE(wrong.ok());
        EXPECT_EQ(wrong.error().kind, ErrorKind::corrupt_data);
    }
}

// ---- round trips --------------------------------------------------------------------------------

TEST(RleRoundTrip, RandomConstantAlternatingAndRuns) {
    for (const Codec* c : kCodecs) {
        for (std::size_t k : kElementSizes) {
            expect_round_trip(*c, random_bytes(k * 5000, 1 + std::uint32_t(k)), k);
            expect_round_trip(*c, constant(k, 10000), k);
            expect_round_trip(*c, constant(k, 777, 0x00), k);
            expect_round_trip(*c, alternating(k, 3001), k);
            expect_round_trip(*c, runs(k, 400, 9, 7), k);        // mostly short runs
            expect_round_trip(*c, runs(k, 100, 2000, 8), k);     // long runs
            expect_round_trip(*c, runs(k, 300, 600, 9), k);
        }
    }
}

TEST(RleRoundTrip, EmptyAndSingleElement) {
    for (const Codec* c : kCodecs) {
        for (std::size_t k : kElementSizes) {
            expect_round_trip(*c, Bytes{}, k);
            expect_round_trip(*c, Bytes(k, 0x00), k);
            expect_round_trip(*c, Bytes(k, 0xFF), k);
            std::mt19937 rng{std::uint32_t(k)};
            expect_round_trip(*c, random_element(k, rng), k);
        }
    }
    EXPECT_EQ(packbits_encode({}, 1).size(), 0u);
    EXPECT_EQ(rle_escape_encode({}, 1), Bytes{0x00});  // header only
}

TEST(RleRoundTrip, RunsOfExactlyTheSplitLengthAndAround) {
    for (const Codec* c : kCodecs) {
        for (std::size_t k : kElementSizes) {
            const std::size_t m = c->split_for(k);
            std::mt19937 rng(11);
            for (std::size_t len : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{4},
                                    std::size_t{5}, m - 1, m, m + 1, m + 2, m + 3, m + 4,
                                    2 * m - 1, 2 * m, 2 * m + 1, 3 * m + 3, 5 * m - 2}) {
                // The run alone, and between literals.
                Bytes alone;
                append_run(alone, random_element(k, rng), len);
                expect_round_trip(*c, alone, k);
                Bytes mixed = random_bytes(k * 7, std::uint32_t(len));
                append_run(mixed, random_element(k, rng), len);
                Bytes tail = random_bytes(k * 5, std::uint32_t(len + 1));
                mixed.insert(mixed.end(), tail.begin(), tail.end());
                expect_round_trip(*c, mixed, k);
            }
        }
    }
}

TEST(RleRoundTrip, LiteralRunsOfExactlyThePacketLengthAndAround) {
    // Distinct consecutive elements, so PackBits literal packets of 127..129 and 256+ elements.
    for (const Codec* c : kCodecs) {
        for (std::size_t k : kElementSizes) {
            for (std::size_t n : {127, 128, 129, 255, 256, 257, 385}) {
                Bytes d;
                for (std::size_t i = 0; i < n; ++i) {
                    Bytes e(k, std::uint8_t(i));
                    e[0] = std::uint8_t(i * 7 + 1);
                    append_run(d, e, 1);
                }
                expect_round_trip(*c, d, k);
            }
        }
    }
}

// Data in which the escape byte is everywhere: the encoder is told to use the data's own byte.
TEST(RleEscape, DataFullOfEscapeBytes) {
    for (std::size_t k : kElementSizes) {
        SCOPED_TRACE("k=" + std::to_string(k));
        for (std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{255},
                              std::size_t{256}, std::size_t{257}, std::size_t{1000}}) {
            const Bytes data(k * n, 0xA5);
            const Bytes enc = rle_escape_encode(data, k, 0xA5);
            ASSERT_FALSE(enc.empty());
            EXPECT_EQ(enc[0], 0xA5);
            // Never longer than literals (2 bytes per ESC byte), and runs compress.
            EXPECT_LE(enc.size(), 1 + 2 * data.size());
            if (n >= 2) {
                EXPECT_LE(enc.size(), 1 + ((n + 254) / 255) * (2 + k));
            }
            auto dec = rle_escape_decode_exact(enc, k, data.size());
            ASSERT_TRUE(dec.ok()) << dec.error().describe();
            EXPECT_TRUE(*dec == data);
        }
        // Data where three quarters of the bytes are 0, with 0 and other escapes forced; then data
        // where every byte value is equally frequent (so the chosen escape is common too).
        std::mt19937 rng(5);
        Bytes data(k * 4096);
        for (auto& v : data) v = rng() % 4 ? 0x00 : std::uint8_t(rng());
        for (std::uint8_t esc : {std::uint8_t{0x00}, std::uint8_t{0x01}, std::uint8_t{0xFF}}) {
            const Bytes enc = rle_escape_encode(data, k, esc);
            auto dec = rle_escape_decode_exact(enc, k, data.size());
            ASSERT_TRUE(dec.ok()) << dec.error().describe();
            EXPECT_TRUE(*dec == data);
        }
        Bytes uniform(256 * 3 * k);
        for (std::size_t i = 0; i < uniform.size(); ++i) uniform[i] = std::uint8_t(i / (3 * k));
        const std::uint8_t esc = rle_choose_escape(uniform);
        EXPECT_EQ(esc, 0x00);  // all equally frequent: the smallest value
        expect_round_trip(kEscape, uniform, k);
    }
}

TEST(RleEscape, ChoosesTheLeastFrequentByte) {
    Bytes d;
    for (int v = 0; v < 256; ++v) {
        if (v != 0x37) d.insert(d.end(), std::size_t(1 + v % 5), std::uint8_t(v));
    }
    EXPECT_EQ(rle_choose_escape(d), 0x37);  // absent
    d.push_back(0x37);
    d.push_back(0x37);
    EXPECT_EQ(rle_choose_escape(d), 0x00);  // 0x00, 0x05, ... occur once: the smallest wins
    EXPECT_EQ(rle_choose_escape({}), 0x00);
    EXPECT_EQ(rle_escape_encode(d, 1)[0], 0x00);
}

// ---- hand-worked encodings ----------------------------------------------------------------------

TEST(RleEscape, HandWorkedByteEncodings) {
    // 0 is the least frequent byte, so ESC = 0; five 7s become ESC, 5 - 1, 7.
    EXPECT_EQ(rle_escape_encode(Bytes{7, 7, 7, 7, 7, 3}, 1), (Bytes{0, 0, 4, 7, 3}));
    // Runs of 3 bytes stay literal (a token would not be shorter); 4 become a token.
    EXPECT_EQ(rle_escape_encode(Bytes{7, 7, 7}, 1), (Bytes{0, 7, 7, 7}));
    EXPECT_EQ(rle_escape_encode(Bytes{7, 7, 7, 7}, 1), (Bytes{0, 0, 3, 7}));
    // Literal escape bytes are ESC 0; two or more of them become a run token.
    EXPECT_EQ(rle_escape_encode(Bytes{9, 1}, 1, 9), (Bytes{9, 9, 0, 1}));
    EXPECT_EQ(rle_escape_encode(Bytes{9, 9}, 1, 9), (Bytes{9, 9, 1, 9}));
    // 256 bytes fit one token (count 255); 257 need a literal more; 260 a second token.
    Bytes r256(256, 7), r257(257, 7), r260(260, 7);
    EXPECT_EQ(rle_escape_encode(r256, 1), (Bytes{0, 0, 255, 7}));
    EXPECT_EQ(rle_escape_encode(r257, 1), (Bytes{0, 0, 255, 7, 7}));
    EXPECT_EQ(rle_escape_encode(r260, 1), (Bytes{0, 0, 255, 7, 0, 3, 7}));
    // Every byte value once: ESC = 0 (ties: smallest), itself written ESC 0.
    Bytes all(256);
    for (int i = 0; i < 256; ++i) all[std::size_t(i)] = std::uint8_t(i);
    Bytes expect{0, 0, 0};
    expect.insert(expect.end(), all.begin() + 1, all.end());
    EXPECT_EQ(rle_escape_encode(all, 1), expect);
}

TEST(RleEscape, HandWorkedElementEncodings) {
    // k = 2: runs of 2 plain elements stay literal, 3 become a token (count = n - 1).
    EXPECT_EQ(rle_escape_encode(Bytes{5, 6, 5, 6}, 2), (Bytes{0, 5, 6, 5, 6}));
    EXPECT_EQ(rle_escape_encode(Bytes{5, 6, 5, 6, 5, 6}, 2), (Bytes{0, 0, 2, 5, 6}));
    // k = 3: runs of 2 are tokens (count = n), element bytes raw even when they are ESC.
    EXPECT_EQ(rle_escape_encode(Bytes{1, 2, 3, 1, 2, 3}, 3), (Bytes{0, 0, 2, 1, 2, 3}));
    EXPECT_EQ(rle_escape_encode(Bytes{9, 2, 9, 9, 2, 9}, 3, 9), (Bytes{9, 9, 2, 9, 2, 9}));
    // k = 3, one element of three ESC bytes: a one-element token (5 bytes) beats the 6 bytes of
    // its escaped literals.
    EXPECT_EQ(rle_escape_encode(Bytes{9, 9, 9}, 3, 9), (Bytes{9, 9, 1, 9, 9, 9}));
    // Two ESC bytes in an element: literal (4 bytes) is shorter than a token (5).
    EXPECT_EQ(rle_escape_encode(Bytes{9, 1, 9}, 3, 9), (Bytes{9, 9, 0, 1, 9, 0}));
    // A literal may split an element's bytes between tokens; the decoder accepts it.
    auto dec = rle_escape_decode(Bytes{9, 1, 9, 0, 2}, 3, 100);
    ASSERT_TRUE(dec.ok());
    EXPECT_EQ(*dec, (Bytes{1, 9, 2}));
}

TEST(Packbits, AppleTechNote1023Example) {
    const Bytes unpacked{0xAA, 0xAA, 0xAA, 0x80, 0x00, 0x2A, 0xAA, 0xAA, 0xAA, 0xAA, 0x80, 0x00,
                         0x2A, 0x22, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA};
    const Bytes packed{0xFE, 0xAA, 0x02, 0x80, 0x00, 0x2A, 0xFD, 0xAA,
                       0x03, 0x80, 0x00, 0x2A, 0x22, 0xF7, 0xAA};
    EXPECT_EQ(packbits_encode(unpacked, 1), packed);
    auto dec = packbits_decode(packed, 1, 1000);
    ASSERT_TRUE(dec.ok());
    EXPECT_EQ(*dec, unpacked);
}

TEST(Packbits, HandWorkedPackets) {
    // -128 is a no-op.
    auto noop = packbits_decode(Bytes{0x80, 0x00, 0x41, 0x80}, 1, 10);
    ASSERT_TRUE(noop.ok());
    EXPECT_EQ(*noop, Bytes{0x41});
    // k = 3: a repeat packet repeats a whole element; a literal packet counts elements.
    auto rep = packbits_decode(Bytes{0xFF, 1, 2, 3, 0x00, 4, 5, 6}, 3, 100);
    ASSERT_TRUE(rep.ok());
    EXPECT_EQ(*rep, (Bytes{1, 2, 3, 1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(packbits_encode(Bytes{1, 2, 3, 1, 2, 3, 4, 5, 6}, 3),
              (Bytes{0xFF, 1, 2, 3, 0x00, 4, 5, 6}));
    // Bytes: a run of 2 stays literal, 3 repeats; 128 is the longest repeat, 129 adds a literal.
    EXPECT_EQ(packbits_encode(Bytes{4, 4, 5}, 1), (Bytes{0x02, 4, 4, 5}));
    EXPECT_EQ(packbits_encode(Bytes(128, 4), 1), (Bytes{0x81, 4}));
    EXPECT_EQ(packbits_encode(Bytes(129, 4), 1), (Bytes{0x81, 4, 0x00, 4}));
    EXPECT_EQ(packbits_encode(Bytes(131, 4), 1), (Bytes{0x81, 4, 0xFE, 4}));
    // k = 2: runs of 2 elements repeat.
    EXPECT_EQ(packbits_encode(Bytes{7, 8, 7, 8}, 2), (Bytes{0xFF, 7, 8}));
}

// ---- compression actually happens ---------------------------------------------------------------

TEST(RleRoundTrip, LongRunsCompressToTheTokenBound) {
    for (std::size_t k : kElementSizes) {
        const std::size_t n = 100000;
        const Bytes d = constant(k, n, 0x37);
        const std::size_t m = kEscape.split_for(k);
        const std::size_t esc_bound = 1 + (n + m - 1) / m * (2 + k);
        EXPECT_LE(rle_escape_encode(d, k).size(), esc_bound) << k;
        EXPECT_LE(packbits_encode(d, k).size(), (n + 127) / 128 * (1 + k)) << k;
        // Runs of 50 random elements: at least ~k·50 / (k + 2) times smaller.
        const Bytes r = runs(k, 2000, 1, 3);  // 2000 distinct-ish elements, then each repeated
        Bytes rr;
        for (std::size_t i = 0; i < r.size(); i += k) {
            append_run(rr, Bytes(r.begin() + std::ptrdiff_t(i), r.begin() + std::ptrdiff_t(i + k)),
                       50);
        }
        EXPECT_LT(rle_escape_encode(rr, k).size(), rr.size() / 8) << k;
        EXPECT_LT(packbits_encode(rr, k).size(), rr.size() / 8) << k;
    }
}

TEST(RleRoundTrip, RandomDataBarelyGrows) {
    const Bytes d = random_bytes(1 << 16, 99);
    EXPECT_LE(rle_escape_encode(d, 1).size(), d.size() + d.size() / 128);
    EXPECT_LE(packbits_encode(d, 1).size(), d.size() + d.size() / 128 + 1);
}

// ---- misuse and hostile input -------------------------------------------------------------------

TEST(RleErrors, BadElementSizes) {
    for (const Codec* c : kCodecs) {
        EXPECT_TRUE(c->encode(Bytes{1, 2, 3}, 2).empty()) << c->name;   // not a multiple
        EXPECT_TRUE(c->encode(Bytes{1, 2, 3}, 0).empty()) << c->name;
        EXPECT_TRUE(c->encode(Bytes(9, 1), 9).empty()) << c->name;
        for (std::size_t k : {std::size_t{0}, std::size_t{9}}) {
            auto r = c->decode(Bytes{0, 0}, k, 100);
            ASSERT_FALSE(r.ok());
            EXPECT_EQ(r.error().kind, ErrorKind::invalid_argument);
        }
    }
}

TEST(RleErrors, EscapeDecoderNamesTheProblemAndItsOffset) {
    auto empty = rle_escape_decode(Bytes{}, 1, 100);
    ASSERT_FALSE(empty.ok());
    EXPECT_EQ(empty.error().kind, ErrorKind::corrupt_data);
    EXPECT_EQ(empty.error().offset, 0u);

    auto no_count = rle_escape_decode(Bytes{0, 5, 0}, 1, 100);
    ASSERT_FALSE(no_count.ok());
    EXPECT_EQ(no_count.error().kind, ErrorKind::corrupt_data);
    EXPECT_EQ(no_count.error().offset, 3u);
    EXPECT_NE(no_count.error().message.find("truncated at byte 3"), std::string::npos)
        << no_count.error().message;

    auto no_element = rle_escape_decode(Bytes{0, 0, 7, 1, 2}, 4, 100);
    ASSERT_FALSE(no_element.ok());
    EXPECT_EQ(no_element.error().offset, 5u);
    EXPECT_NE(no_element.error().message.find("truncated at byte 5"), std::string::npos);

    // A run that starts inside an element (one literal byte before it, k = 2).
    auto misaligned = rle_escape_decode(Bytes{0, 5, 0, 1, 8, 9}, 2, 100);
    ASSERT_FALSE(misaligned.ok());
    EXPECT_EQ(misaligned.error().kind, ErrorKind::corrupt_data);
    EXPECT_EQ(misaligned.error().offset, 2u);

    // A decoded size that is not a whole number of elements.
    auto partial = rle_escape_decode(Bytes{0, 5, 6, 7}, 2, 100);
    ASSERT_FALSE(partial.ok());
    EXPECT_EQ(partial.error().offset, 4u);

    // One token of 256 bytes against a cap of 255.
    auto big = rle_escape_decode(Bytes{0, 0, 255, 1}, 1, 255);
    ASSERT_FALSE(big.ok());
    EXPECT_EQ(big.error().kind, ErrorKind::limit_exceeded);
    EXPECT_EQ(big.error().offset, 1u);
    // A literal span that crosses the cap: the offset is the first byte beyond it.
    auto lit = rle_escape_decode(Bytes{0, 1, 2, 3, 4, 5}, 1, 3);
    ASSERT_FALSE(lit.ok());
    EXPECT_EQ(lit.error().kind, ErrorKind::limit_exceeded);
    EXPECT_EQ(lit.error().offset, 4u);

    auto short_exact = rle_escape_decode_exact(Bytes{0, 1, 2}, 1, 3);
    ASSERT_FALSE(short_exact.ok());
    EXPECT_EQ(short_exact.error().kind, ErrorKind::corrupt_data);
    EXPECT_EQ(short_exact.error().offset, 3u);
}

TEST(RleErrors, PackbitsDecoderNamesTheProblemAndItsOffset) {
    auto lit = packbits_decode(Bytes{0x00, 1, 0x02, 1, 2}, 1, 100);  // 3 literals, 2 present
    ASSERT_FALSE(lit.ok());
    EXPECT_EQ(lit.error().kind, ErrorKind::corrupt_data);
    EXPECT_EQ(lit.error().offset, 5u);
    EXPECT_NE(lit.error().message.find("truncated at byte 5"), std::string::npos);

    auto rep = packbits_decode(Bytes{0xFE, 1, 2}, 3, 100);  // repeat without its 3-byte element
    ASSERT_FALSE(rep.ok());
    EXPECT_EQ(rep.error().offset, 3u);

    auto big = packbits_decode(Bytes{0x00, 1, 0x81, 2}, 1, 100);  // 1 + 128 bytes
    ASSERT_FALSE(big.ok());
    EXPECT_EQ(big.error().kind, ErrorKind::limit_exceeded);
    EXPECT_EQ(big.error().offset, 2u);
}

// Every proper prefix of a stream either fails or decodes to a proper prefix of the data; with
// the expected size known (the *_exact decoders) every proper prefix fails.
TEST(RleErrors, EveryPrefixIsRejectedOrShorter) {
    for (const Codec* c : kCodecs) {
        for (std::size_t k : kElementSizes) {
            SCOPED_TRACE(std::string(c->name) + " k=" + std::to_string(k));
            Bytes data = runs(k, 60, 12, 21);
            Bytes noise = random_bytes(k * 40, 22);
            data.insert(data.end(), noise.begin(), noise.end());
            append_run(data, Bytes(k, rle_choose_escape(data)), 5);
            const Bytes enc = c->encode(data, k);
            for (std::size_t len = 0; len < enc.size(); ++len) {
                const std::span<const std::uint8_t> prefix(enc.data(), len);
                auto r = c->decode(prefix, k, data.size());
                if (r.ok()) {
                    ASSERT_LT(r->size(), data.size()) << len;
                    ASSERT_TRUE(std::equal(r->begin(), r->end(), data.begin())) << len;
                } else {
                    ASSERT_TRUE(r.error().offset.has_value());
                    ASSERT_LE(*r.error().offset, len);
                }
                auto e = c->decode_exact(prefix, k, data.size());
                ASSERT_FALSE(e.ok()) << len;
                ASSERT_EQ(e.error().kind, ErrorKind::corrupt_data);
            }
        }
    }
}

TEST(RleErrors, BitFlipsNeverCrashAndRespectTheCap) {
    for (const Codec* c : kCodecs) {
        for (std::size_t k : kElementSizes) {
            SCOPED_TRACE(std::string(c->name) + " k=" + std::to_string(k));
            const Bytes data = runs(k, 40, 30, 31);
            const Bytes enc = c->encode(data, k);
            const std::size_t cap = data.size() + 64;
            Bytes flipped = enc;
            for (std::size_t i = 0; i < enc.size(); ++i) {
                for (int bit = 0; bit < 8; ++bit) {
                    flipped[i] ^= std::uint8_t(1u << bit);
                    auto r = c->decode(flipped, k, cap);
                    if (r.ok()) {
                        ASSERT_LE(r->size(), cap);
                        ASSERT_EQ(r->size() % k, 0u);
                    } else {
                        ASSERT_TRUE(r.error().offset.has_value());
                        ASSERT_LE(*r.error().offset, enc.size());
                    }
                    auto e = c->decode_exact(flipped, k, data.size());
                    if (e.ok()) {
                        ASSERT_EQ(e->size(), data.size());
                    }
                    flipped[i] = enc[i];
                }
            }
        }
    }
}

TEST(RleErrors, RandomStreamsNeverCrashAndRespectTheCap) {
    std::mt19937 rng(77);
    for (int iter = 0; iter < 3000; ++iter) {
        const Bytes garbage = random_bytes(rng() % 300, rng());
        const std::size_t k = kElementSizes[rng() % 6];
        const std::size_t cap = rng() % 4096;
        for (const Codec* c : kCodecs) {
            auto r = c->decode(garbage, k, cap);
            if (r.ok()) {
                ASSERT_LE(r->size(), cap);
                ASSERT_EQ(r->size() % k, 0u);
            }
        }
    }
}

TEST(RleErrors, ExpansionBombsStopAtTheCap) {
    // 300 000 tokens of 255 × 8 bytes (escape) or 128 × 8 bytes (PackBits) would be 600 or 300
    // MB; the cap stops decoding at the first token beyond it.
    Bytes esc{0};
    Bytes pb;
    for (int i = 0; i < 300000; ++i) {
        esc.insert(esc.end(), {0, 255, 1, 2, 3, 4, 5, 6, 7, 8});
        pb.insert(pb.end(), {0x81, 1, 2, 3, 4, 5, 6, 7, 8});
    }
    auto a = rle_escape_decode(esc, 8, 1 << 20);
    ASSERT_FALSE(a.ok());
    EXPECT_EQ(a.error().kind, ErrorKind::limit_exceeded);
    EXPECT_EQ(a.error().offset, 1u + 10u * ((1u << 20) / (255 * 8)));
    auto b = packbits_decode(pb, 8, 1 << 20);
    ASSERT_FALSE(b.ok());
    EXPECT_EQ(b.error().kind, ErrorKind::limit_exceeded);
    EXPECT_EQ(b.error().offset, 9u * ((1u << 20) / (128 * 8)));
}

}  // namespace
}  // namespace imgtool::codec
