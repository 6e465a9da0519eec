// Huffman building blocks: package-merge lengths against a heap-based Huffman and an exact
// length-limited DP, canonical codes (RFC 1951 example), decoder validation and table decoding,
// code-length serialization, and the byte-stream stage on random, skewed, constant, empty and
// real (Kodak file) data, including truncated, bit-flipped and oversized inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <random>
#include <string>
#include <vector>

#include "codec/entropy/bit_io.hpp"
#include "codec/entropy/huffman.hpp"

namespace imgtool::codec {
namespace {

using Bytes = std::vector<std::uint8_t>;
using Freqs = std::vector<std::uint64_t>;

// Σ 2^-len over used symbols, exactly, in units of 2^-63 (lengths 1..63).
std::uint64_t kraft_units(const Bytes& lengths) {
    std::uint64_t sum = 0;
    for (std::uint8_t len : lengths) {
        if (len > 0) sum += std::uint64_t{1} << (63 - len);
    }
    return sum;
}
constexpr std::uint64_t kKraftOne = std::uint64_t{1} << 63;

std::uint64_t cost(const Freqs& f, const Bytes& lengths) {
    std::uint64_t c = 0;
    for (std::size_t i = 0; i < f.size(); ++i) c += f[i] * lengths[i];
    return c;
}

int max_length(const Bytes& lengths) {
    return lengths.empty() ? 0 : *std::max_element(lengths.begin(), lengths.end());
}

// Plain unlimited Huffman with a binary heap: code lengths = leaf depths.
Bytes reference_huffman(const Freqs& f) {
    Bytes len(f.size(), 0);
    std::vector<int> parent;
    using Item = std::pair<std::uint64_t, int>;  // weight, node
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    std::vector<int> leaf_node(f.size(), -1);
    for (std::size_t i = 0; i < f.size(); ++i) {
        if (f[i] == 0) continue;
        leaf_node[i] = static_cast<int>(parent.size());
        heap.emplace(f[i], static_cast<int>(parent.size()));
        parent.push_back(-1);
    }
    if (heap.size() == 1) {
        for (std::size_t i = 0; i < f.size(); ++i) {
            if (f[i]) len[i] = 1;
        }
        return len;
    }
    while (heap.size() > 1) {
        const Item a = heap.top();
        heap.pop();
        const Item b = heap.top();
        heap.pop();
        const int node = static_cast<int>(parent.size());
        parent.push_back(-1);
        parent[static_cast<std::size_t>(a.second)] = node;
        parent[static_cast<std::size_t>(b.second)] = node;
        heap.emplace(a.first + b.first, node);
    }
    for (std::size_t i = 0; i < f.size(); ++i) {
        if (leaf_node[i] < 0) continue;
        int depth = 0;
        for (int n = leaf_node[i]; parent[static_cast<std::size_t>(n)] >= 0;
             n = parent[static_cast<std::size_t>(n)]) {
            ++depth;
        }
        len[i] = static_cast<std::uint8_t>(depth);
    }
    return len;
}

// Exact minimal cost of a prefix code with lengths ≤ L for the used symbols (n ≥ 2), by DP over
// depths: with the frequencies sorted in decreasing order, depth d takes the next a leaves out of
// its s free nodes and the other s - a nodes split into 2(s - a) nodes of depth d + 1.
std::uint64_t optimal_limited_cost_dp(const Freqs& freqs, int L) {
    Freqs f;
    for (std::uint64_t v : freqs) {
        if (v) f.push_back(v);
    }
    std::sort(f.rbegin(), f.rend());
    const std::size_t n = f.size();
    std::vector<std::uint64_t> prefix(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + f[i];
    constexpr std::uint64_t inf = std::numeric_limits<std::uint64_t>::max();
    std::vector<std::uint64_t> memo(static_cast<std::size_t>(L + 2) * (n + 1) * (n + 1), inf - 1);
    std::function<std::uint64_t(int, std::size_t, std::size_t)> best =
        [&](int d, std::size_t i, std::size_t s) -> std::uint64_t {
        if (i == n) return 0;
        if (d > L || s == 0) return inf;
        std::uint64_t& m = memo[(static_cast<std::size_t>(d) * (n + 1) + i) * (n + 1) + s];
        if (m != inf - 1) return m;
        std::uint64_t r = inf;
        for (std::size_t a = 0; a <= std::min(s, n - i); ++a) {
            const std::uint64_t rest =
                best(d + 1, i + a, std::min(2 * (s - a), n - i - a));
            if (rest == inf) continue;
            r = std::min(r, rest + static_cast<std::uint64_t>(d) * (prefix[i + a] - prefix[i]));
        }
        return m = r;
    };
    return best(1, 0, 2);
}

// Exhaustive search over nondecreasing length sequences (for tiny alphabets; checks the DP).
std::uint64_t optimal_limited_cost_brute(const Freqs& freqs, int L) {
    Freqs f;
    for (std::uint64_t v : freqs) {
        if (v) f.push_back(v);
    }
    std::sort(f.rbegin(), f.rend());
    std::uint64_t best = std::numeric_limits<std::uint64_t>::max();
    std::vector<int> len(f.size());
    std::function<void(std::size_t, int, std::uint64_t, std::uint64_t)> rec =
        [&](std::size_t i, int min_len, std::uint64_t kraft, std::uint64_t c) {
            if (kraft > (std::uint64_t{1} << L)) return;
            if (i == f.size()) {
                best = std::min(best, c);
                return;
            }
            for (int l = min_len; l <= L; ++l) {
                rec(i + 1, l, kraft + (std::uint64_t{1} << (L - l)), c + f[i] * static_cast<std::uint64_t>(l));
            }
        };
    rec(0, 1, 0, 0);
    return best;
}

std::vector<std::uint64_t> fibonacci(std::size_t n) {
    std::vector<std::uint64_t> f(n);
    for (std::size_t i = 0; i < n; ++i) f[i] = i < 2 ? 1 : f[i - 1] + f[i - 2];
    return f;
}

Bytes read_repo_file(const std::string& rel) {
    std::ifstream in(std::string(IMGTOOL_SOURCE_DIR) + "/" + rel, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), {});
}

// ---- huffman_code_lengths ----------------------------------------------------------------

TEST(HuffmanCodeLengths, NoUsedSymbolGivesAllZeros) {
    EXPECT_TRUE(huffman_code_lengths(Freqs{}).empty());
    EXPECT_EQ(huffman_code_lengths(Freqs{0, 0, 0}), (Bytes{0, 0, 0}));
}

TEST(HuffmanCodeLengths, SingleSymbolGetsLengthOne) {
    EXPECT_EQ(huffman_code_lengths(Freqs{0, 0, 7, 0}), (Bytes{0, 0, 1, 0}));
    EXPECT_EQ(huffman_code_lengths(Freqs{1}), (Bytes{1}));
}

TEST(HuffmanCodeLengths, TwoSymbolsGetLengthOne) {
    EXPECT_EQ(huffman_code_lengths(Freqs{5, 0, 1000000}), (Bytes{1, 0, 1}));
    EXPECT_EQ(huffman_code_lengths(Freqs{1, 1}, 1), (Bytes{1, 1}));
}

TEST(HuffmanCodeLengths, Uniform256GivesAllEight) {
    const Bytes len = huffman_code_lengths(Freqs(256, 1234));
    EXPECT_EQ(len, Bytes(256, 8));
}

TEST(HuffmanCodeLengths, SmallExampleAndZeroFrequencies) {
    // Frequencies 1 1 2 4 → lengths 3 3 2 1; zero-frequency symbols in between get 0.
    EXPECT_EQ(huffman_code_lengths(Freqs{4, 0, 2, 1, 0, 1}), (Bytes{1, 0, 2, 3, 0, 3}));
}

TEST(HuffmanCodeLengths, KraftSumIsExactlyOneForRandomFrequencies) {
    std::mt19937_64 rng(1);
    for (int trial = 0; trial < 200; ++trial) {
        const std::size_t n = 2 + rng() % 300;
        Freqs f(n);
        for (auto& v : f) v = rng() % 3 == 0 ? 0 : 1 + (rng() % (std::uint64_t{1} << (rng() % 40)));
        const int limit = 9 + static_cast<int>(rng() % 7);
        const Bytes len = huffman_code_lengths(f, limit);
        const std::size_t used = static_cast<std::size_t>(std::count_if(f.begin(), f.end(), [](auto v) { return v != 0; }));
        if (used < 2) continue;
        EXPECT_EQ(kraft_units(len), kKraftOne) << "trial " << trial;
        EXPECT_LE(max_length(len), limit);
        for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(len[i] == 0, f[i] == 0);
    }
}

TEST(HuffmanCodeLengths, MatchesUnlimitedHuffmanWhenTheLimitDoesNotBind) {
    std::mt19937_64 rng(2);
    int compared = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const std::size_t n = 2 + rng() % 400;
        Freqs f(n);
        for (auto& v : f) v = rng() % 4 == 0 ? 0 : 1 + rng() % 100000;
        const Bytes ref = reference_huffman(f);
        if (max_length(ref) > kMaxCodeLength) continue;
        const Bytes len = huffman_code_lengths(f);
        EXPECT_EQ(cost(f, len), cost(f, ref)) << "trial " << trial;
        ++compared;
    }
    EXPECT_GT(compared, 250);
}

TEST(HuffmanCodeLengths, ExactDpAgreesWithBruteForce) {
    std::mt19937_64 rng(3);
    for (int trial = 0; trial < 100; ++trial) {
        const std::size_t n = 2 + rng() % 7;
        Freqs f(n);
        for (auto& v : f) v = 1 + rng() % (1 + (rng() % 1000));
        int L = 1;
        while ((std::size_t{1} << L) < n) ++L;
        L += static_cast<int>(rng() % 3);
        EXPECT_EQ(optimal_limited_cost_dp(f, L), optimal_limited_cost_brute(f, L));
    }
}

TEST(HuffmanCodeLengths, LimitedCodesAreOptimalOnSmallAlphabets) {
    std::mt19937_64 rng(4);
    for (int trial = 0; trial < 300; ++trial) {
        const std::size_t n = 2 + rng() % 20;
        Freqs f(n);
        // Exponentially spread counts make the limit bind often.
        for (auto& v : f) v = rng() % 5 == 0 ? 0 : std::uint64_t{1} << (rng() % 30);
        const std::size_t used = static_cast<std::size_t>(std::count_if(f.begin(), f.end(), [](auto v) { return v != 0; }));
        if (used < 2) continue;
        int min_l = 1;
        while ((std::size_t{1} << min_l) < used) ++min_l;
        const int L = min_l + static_cast<int>(rng() % 4);
        const Bytes len = huffman_code_lengths(f, L);
        EXPECT_LE(max_length(len), L);
        EXPECT_EQ(kraft_units(len), kKraftOne);
        EXPECT_EQ(cost(f, len), optimal_limited_cost_dp(f, L)) << "trial " << trial << " L " << L;
    }
}

TEST(HuffmanCodeLengths, StressFibonacciFrequenciesRespectThe15BitLimitOptimally) {
    const Freqs f = fibonacci(40);  // unlimited Huffman would need 39-bit codes
    EXPECT_EQ(max_length(reference_huffman(f)), 39);
    const Bytes len = huffman_code_lengths(f, 15);
    EXPECT_EQ(max_length(len), 15);
    EXPECT_EQ(kraft_units(len), kKraftOne);
    EXPECT_EQ(cost(f, len), optimal_limited_cost_dp(f, 15));
    // Other limits too, including tight ones (40 symbols need at least 6 bits).
    for (int L : {6, 7, 10, 12, 20, 38, 39, 50}) {
        const Bytes l = huffman_code_lengths(f, L);
        EXPECT_LE(max_length(l), L);
        EXPECT_EQ(kraft_units(l), kKraftOne);
        EXPECT_EQ(cost(f, l), optimal_limited_cost_dp(f, L)) << "L " << L;
    }
    // With no binding limit the result is a plain Huffman code.
    EXPECT_EQ(cost(f, huffman_code_lengths(f, 60)), cost(f, reference_huffman(f)));
}

TEST(HuffmanCodeLengths, RaisesTheLimitWhenTooManySymbols) {
    const Bytes len = huffman_code_lengths(Freqs{1, 1, 1, 1, 1}, 2);
    EXPECT_EQ(max_length(len), 3);
    EXPECT_EQ(kraft_units(len), kKraftOne);
    EXPECT_EQ(cost(Freqs(5, 1), len), 12u);  // 2+2+2+3+3
}

TEST(HuffmanCodeLengths, StressHugeFrequenciesDoNotOverflow) {
    const std::uint64_t big = std::numeric_limits<std::uint64_t>::max() / 3;
    const Bytes len = huffman_code_lengths(Freqs{big, big, big, 1, 1}, 15);
    EXPECT_EQ(kraft_units(len), kKraftOne);
    EXPECT_EQ(len[3], len[4]);
    EXPECT_GE(len[3], len[0]);
}

TEST(HuffmanCodeLengths, LargeAlphabetsAreFast) {
    std::mt19937_64 rng(5);
    // 65536-symbol alphabet, 30000 used with Zipf-like counts: the 15-bit limit binds.
    Freqs f(65536, 0);
    for (int k = 0; k < 30000; ++k) {
        f[rng() % 65536] += 1 + 100000000 / static_cast<std::uint64_t>(k + 1);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const Bytes len = huffman_code_lengths(f, 15);
    const auto t1 = std::chrono::steady_clock::now();
    EXPECT_LE(max_length(len), 15);
    EXPECT_EQ(kraft_units(len), kKraftOne);
    EXPECT_EQ(cost(f, len) <= cost(f, Bytes(65536, 16)), true);
    // All 65536 symbols used: 2^16 symbols need (and get) a 16-bit limit.
    Freqs all(65536);
    for (auto& v : all) v = 1 + rng() % 1000;
    const Bytes len_all = huffman_code_lengths(all, 15);
    EXPECT_EQ(max_length(len_all), 16);
    EXPECT_EQ(kraft_units(len_all), kKraftOne);
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    std::printf("[ info     ] package-merge, 65536-symbol alphabet, L=15: %.1f ms\n", ms);
    EXPECT_LT(ms, 2000.0);  // O(n · L): milliseconds, even under the sanitizers
}

// ---- canonical codes, encoder and decoder ------------------------------------------------

TEST(CanonicalCodes, MatchTheRfc1951Example) {
    // RFC 1951 §3.2.2: lengths (3, 3, 3, 3, 3, 2, 4, 4) for A..H.
    const Bytes len = {3, 3, 3, 3, 3, 2, 4, 4};
    const std::vector<std::uint32_t> codes = canonical_codes(len);
    EXPECT_EQ(codes, (std::vector<std::uint32_t>{0b010, 0b011, 0b100, 0b101, 0b110, 0b00, 0b1110,
                                                 0b1111}));
    // Unused symbols get 0 and do not disturb the others.
    EXPECT_EQ(canonical_codes(Bytes{0, 1, 0, 1}), (std::vector<std::uint32_t>{0, 0, 0, 1}));
}

TEST(CanonicalCodes, ArePrefixFree) {
    std::mt19937_64 rng(6);
    Freqs f(200);
    for (auto& v : f) v = 1 + (rng() % (1u << (rng() % 20)));
    const Bytes len = huffman_code_lengths(f, 15);
    const std::vector<std::uint32_t> codes = canonical_codes(len);
    for (std::size_t a = 0; a < len.size(); ++a) {
        for (std::size_t b = 0; b < len.size(); ++b) {
            if (a == b || len[a] > len[b]) continue;
            EXPECT_NE(codes[b] >> (len[b] - len[a]), codes[a]) << a << " is a prefix of " << b;
        }
    }
}

TEST(HuffmanDecoder, RejectsOverSubscribedLengths) {
    const Result<HuffmanDecoder> d = HuffmanDecoder::from_lengths(Bytes{1, 1, 1});
    ASSERT_FALSE(d.ok());
    EXPECT_EQ(d.error().kind, ErrorKind::corrupt_data);
    EXPECT_NE(d.error().message.find("over-subscribed"), std::string::npos);
    EXPECT_FALSE(HuffmanDecoder::from_lengths(Bytes{2, 2, 2, 2, 3}).ok());
    EXPECT_FALSE(HuffmanEncoder::from_lengths(Bytes{1, 1, 1}).ok());
}

TEST(HuffmanDecoder, RejectsLengthsAbove15) {
    Bytes len(16, 0);
    len[0] = 1;
    len[1] = 16;  // even inside an otherwise fine set
    const Result<HuffmanDecoder> d = HuffmanDecoder::from_lengths(len);
    ASSERT_FALSE(d.ok());
    EXPECT_EQ(d.error().kind, ErrorKind::corrupt_data);
    EXPECT_NE(d.error().message.find("exceeds 15"), std::string::npos);
}

TEST(HuffmanDecoder, RejectsIncompleteCodesExceptTheDegenerateOnes) {
    EXPECT_FALSE(HuffmanDecoder::from_lengths(Bytes{1, 2}).ok());
    EXPECT_FALSE(HuffmanDecoder::from_lengths(Bytes{2, 2, 2}).ok());
    EXPECT_FALSE(HuffmanDecoder::from_lengths(Bytes{0, 3, 0}).ok());  // single symbol, length 3

    // Empty code: every bit string is invalid.
    Result<HuffmanDecoder> empty = HuffmanDecoder::from_lengths(Bytes{0, 0, 0});
    ASSERT_TRUE(empty.ok());
    EXPECT_EQ(empty->used_symbols(), 0u);
    const Bytes data = {0x00, 0xFF};
    BitReader r0(data);
    EXPECT_EQ(empty->decode(r0), -1);

    // Single symbol: "0" decodes to it, "1" is invalid.
    Result<HuffmanDecoder> single = HuffmanDecoder::from_lengths(Bytes{0, 0, 1});
    ASSERT_TRUE(single.ok());
    EXPECT_EQ(single->only_symbol(), 2);
    const Bytes bits = {0b0010'0000};
    BitReader r(bits);
    EXPECT_EQ(single->decode(r), 2);
    EXPECT_EQ(single->decode(r), 2);
    EXPECT_EQ(single->decode(r), -1);
    EXPECT_EQ(r.bit_position(), 2u);  // an invalid code consumes nothing
}

TEST(HuffmanDecoder, DecodesEveryCodeIncludingSecondLevelOnes) {
    std::mt19937_64 rng(7);
    int second_level = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const std::size_t n = 2 + rng() % 700;
        Freqs f(n);
        for (auto& v : f) v = rng() % 3 == 0 ? 0 : 1 + (rng() % (std::uint64_t{1} << (rng() % 24)));
        const Bytes len = huffman_code_lengths(f, 15);
        Result<HuffmanEncoder> enc = HuffmanEncoder::from_lengths(len);
        Result<HuffmanDecoder> dec = HuffmanDecoder::from_lengths(len);
        ASSERT_TRUE(enc.ok() && dec.ok()) << (dec.ok() ? "" : dec.error().message);
        std::vector<int> used;
        for (std::size_t s = 0; s < n; ++s) {
            if (len[s]) used.push_back(static_cast<int>(s));
        }
        if (used.size() < 2) continue;
        second_level += dec->max_length() > HuffmanDecoder::kRootBits;
        // Every used symbol once, then random ones.
        std::vector<int> msg = used;
        for (int k = 0; k < 3000; ++k) msg.push_back(used[rng() % used.size()]);
        BitWriter w;
        for (int s : msg) enc->put(w, static_cast<std::size_t>(s));
        const Bytes bytes = w.finish();
        BitReader r(bytes), rf(bytes);
        for (std::size_t k = 0; k < msg.size(); ++k) {
            ASSERT_EQ(dec->decode(r), msg[k]) << "trial " << trial << " symbol " << k;
            if (k % 3 == 0) rf.refill();
            ASSERT_EQ(dec->decode_fast(rf), msg[k]);
        }
        EXPECT_FALSE(r.overrun());
        EXPECT_EQ(r.byte_position(), bytes.size());
    }
    EXPECT_GE(second_level, 10);  // many of the codes had second-level tables
}

TEST(HuffmanDecoder, StressHandlesFifteenBitCodesOfFibonacciLengths) {
    const Freqs f = fibonacci(40);
    const Bytes len = huffman_code_lengths(f, 15);
    Result<HuffmanEncoder> enc = HuffmanEncoder::from_lengths(len);
    Result<HuffmanDecoder> dec = HuffmanDecoder::from_lengths(len);
    ASSERT_TRUE(enc.ok() && dec.ok());
    EXPECT_EQ(dec->max_length(), 15);
    EXPECT_EQ(dec->root_bits(), HuffmanDecoder::kRootBits);
    BitWriter w;
    for (std::size_t s = 0; s < f.size(); ++s) enc->put(w, s);
    const Bytes bytes = w.finish();
    BitReader r(bytes);
    for (std::size_t s = 0; s < f.size(); ++s) ASSERT_EQ(dec->decode(r), static_cast<int>(s));
}

// ---- code-length serialization -----------------------------------------------------------

Bytes round_trip_lengths(const Bytes& len, std::size_t* bytes_used = nullptr) {
    BitWriter w;
    write_code_lengths(w, len);
    w.put(0x2A, 6);  // a trailer, to check that the reader stops at the right bit
    const Bytes bytes = w.finish();
    if (bytes_used) *bytes_used = bytes.size();
    BitReader r(bytes);
    Result<Bytes> back = read_code_lengths(r, len.size());
    EXPECT_TRUE(back.ok()) << (back.ok() ? "" : back.error().message);
    if (!back.ok()) return {};
    EXPECT_EQ(r.get(6), 0x2Au);
    return *back;
}

TEST(CodeLengthSerialization, RoundTripsRandomSets) {
    std::mt19937_64 rng(8);
    for (std::size_t n : {0, 1, 2, 3, 19, 20, 138, 139, 140, 256, 1000, 65536, 70000}) {
        for (int trial = 0; trial < 5; ++trial) {
            Freqs f(n);
            const int density = 1 + static_cast<int>(rng() % 10);
            for (auto& v : f) v = static_cast<int>(rng() % 10) < density ? 1 + rng() % 1000 : 0;
            Bytes len = huffman_code_lengths(f, 15);
            for (auto& l : len) l = std::min<std::uint8_t>(l, 15);
            EXPECT_EQ(round_trip_lengths(len), len) << "n " << n;
        }
    }
    // Arbitrary values (not a valid code) and long equal runs round-trip too.
    Bytes odd(5000);
    for (auto& l : odd) l = static_cast<std::uint8_t>(rng() % 3 == 0 ? 0 : rng() % 16);
    EXPECT_EQ(round_trip_lengths(odd), odd);
    EXPECT_EQ(round_trip_lengths(Bytes(300, 8)), Bytes(300, 8));
    EXPECT_EQ(round_trip_lengths(Bytes(200000, 0)), Bytes(200000, 0));
}

TEST(CodeLengthSerialization, IsCompactForSparseAndFlatAlphabets) {
    Bytes sparse(65536, 0);
    for (std::size_t s : {3, 900, 901, 20000, 40000, 65535}) sparse[s] = 3;
    sparse[77] = 2;
    sparse[50000] = 2;
    std::size_t bytes = 0;
    EXPECT_EQ(round_trip_lengths(sparse, &bytes), sparse);
    EXPECT_LE(bytes, 32u);
    EXPECT_EQ(round_trip_lengths(Bytes(256, 8), &bytes), Bytes(256, 8));
    EXPECT_LE(bytes, 32u);
}

TEST(CodeLengthSerialization, TruncationIsAnError) {
    Freqs f(256);
    std::mt19937_64 rng(9);
    for (auto& v : f) v = 1 + rng() % 5000;
    const Bytes len = huffman_code_lengths(f, 15);
    BitWriter w;
    write_code_lengths(w, len);
    const Bytes full = w.finish();
    for (std::size_t cut = 0; cut < full.size(); ++cut) {
        BitReader r(std::span<const std::uint8_t>(full.data(), cut));
        Result<Bytes> back = read_code_lengths(r, len.size());
        ASSERT_FALSE(back.ok()) << "cut " << cut;
        EXPECT_EQ(back.error().kind, ErrorKind::corrupt_data);
    }
    BitReader r(std::span<const std::uint8_t>(full.data(), 3));
    Result<Bytes> back = read_code_lengths(r, len.size());
    ASSERT_FALSE(back.ok());
    EXPECT_EQ(back.error().message, "code lengths: truncated at byte 3");
}

TEST(CodeLengthSerialization, GarbageNeverCrashes) {
    std::mt19937_64 rng(10);
    int ok = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        Bytes junk(1 + rng() % 64);
        for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
        BitReader r(junk);
        Result<Bytes> back = read_code_lengths(r, 1 + rng() % 300);
        if (back.ok()) {
            ++ok;
            for (std::uint8_t l : *back) EXPECT_LE(l, 15);
        } else {
            EXPECT_EQ(back.error().kind, ErrorKind::corrupt_data);
        }
    }
    // A valid code-length code followed by garbage: exercises the run symbols' checks.
    int tail_ok = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        Freqs f(300);
        for (auto& v : f) v = rng() % 2 ? 0 : 1 + rng() % 100;
        BitWriter w;
        write_code_lengths(w, huffman_code_lengths(f, 15));
        Bytes bytes = w.finish();
        for (std::size_t k = 8; k < bytes.size(); ++k) bytes[k] = static_cast<std::uint8_t>(rng());
        BitReader r(bytes);
        Result<Bytes> back = read_code_lengths(r, 300);
        if (back.ok()) {
            ++tail_ok;
            EXPECT_EQ(back->size(), 300u);
        } else {
            EXPECT_EQ(back.error().kind, ErrorKind::corrupt_data);
        }
    }
    std::printf("[ info     ] garbage headers parsed: %d of 2000 random, %d of 2000 with a valid "
                "code-length code\n", ok, tail_ok);
    const Bytes zero = {0};
    BitReader r(zero);
    EXPECT_EQ(read_code_lengths(r, kMaxAlphabetSize + 1).error().kind, ErrorKind::limit_exceeded);
}

// ---- byte-stream stage -------------------------------------------------------------------

constexpr std::size_t kNoLimit = std::size_t{1} << 30;

void expect_round_trip(const Bytes& data, const char* what) {
    const Bytes enc = huffman_encode_bytes(data);
    Result<Bytes> dec = huffman_decode_bytes(enc, data.size());
    ASSERT_TRUE(dec.ok()) << what << ": " << dec.error().message;
    EXPECT_TRUE(*dec == data) << what;
}

double entropy_bits(const Bytes& data) {
    std::vector<double> count(256, 0);
    for (std::uint8_t b : data) count[b] += 1;
    double h = 0;
    for (double c : count) {
        if (c > 0) h -= c * std::log2(c / static_cast<double>(data.size()));
    }
    return h;
}

TEST(HuffmanBytes, EmptyInputRoundTrips) {
    const Bytes enc = huffman_encode_bytes(Bytes{});
    EXPECT_EQ(enc, Bytes{0});
    Result<Bytes> dec = huffman_decode_bytes(enc, 0);
    ASSERT_TRUE(dec.ok());
    EXPECT_TRUE(dec->empty());
    EXPECT_FALSE(huffman_decode_bytes(Bytes{}, 10).ok());
}

TEST(HuffmanBytes, SingleSymbolAndConstantInputsRoundTrip) {
    expect_round_trip(Bytes{42}, "one byte");
    expect_round_trip(Bytes{0, 0}, "two zeros");
    const Bytes constant(3 * kHuffmanBlockSize + 17, 0xC3);
    expect_round_trip(constant, "constant");
    EXPECT_LE(huffman_encode_bytes(constant).size(), 64u);  // no bits per byte at all
}

TEST(HuffmanBytes, TwoSymbolAndRandomInputsRoundTrip) {
    std::mt19937_64 rng(11);
    Bytes two(10001);
    for (auto& b : two) b = rng() % 2 ? 'a' : 'b';
    expect_round_trip(two, "two symbols");
    for (std::size_t n : {1, 2, 3, 4, 5, 7, 100, 4095, 65536, 300000}) {
        Bytes data(n);
        for (auto& b : data) b = static_cast<std::uint8_t>(rng());
        expect_round_trip(data, "random");
        // Incompressible data grows by the header only.
        EXPECT_LE(huffman_encode_bytes(data).size(), n + 200 * (n / kHuffmanBlockSize + 1));
    }
}

TEST(HuffmanBytes, SkewedInputCompressesCloseToItsEntropy) {
    std::mt19937_64 rng(12);
    std::geometric_distribution<int> geo(0.08);
    Bytes data(1 << 20);
    for (auto& b : data) b = static_cast<std::uint8_t>(std::min(geo(rng), 255));
    expect_round_trip(data, "skewed");
    const double bits = static_cast<double>(huffman_encode_bytes(data).size()) * 8;
    const double h = entropy_bits(data);
    EXPECT_LE(bits, h * 1.01 + 8000) << "entropy " << h / 8 << " bytes";
    EXPECT_GE(bits, h);
}

TEST(HuffmanBytes, BlockBoundariesAndChangingStatistics) {
    std::mt19937_64 rng(13);
    for (std::size_t n : {kHuffmanBlockSize - 1, kHuffmanBlockSize, kHuffmanBlockSize + 1,
                          2 * kHuffmanBlockSize + 5}) {
        Bytes data(n);
        for (std::size_t i = 0; i < n; ++i) {
            // Each block region has a different alphabet; one is constant, one very skewed.
            const std::size_t block = i / kHuffmanBlockSize;
            data[i] = block == 0   ? static_cast<std::uint8_t>(rng() % 7)
                      : block == 1 ? std::uint8_t{9}
                                   : static_cast<std::uint8_t>(rng() % 1000 == 0 ? rng() : 200);
        }
        expect_round_trip(data, "blocks");
    }
}

TEST(HuffmanBytes, KodakFileBytesRoundTrip) {
    const Bytes png = read_repo_file("data/images/kodim01.png");
    ASSERT_GT(png.size(), 100000u);
    expect_round_trip(png, "kodim01.png");
    // Deflated data stays about the same size (Huffman cannot gain on it, and must not lose).
    const Bytes enc = huffman_encode_bytes(png);
    EXPECT_LE(enc.size(), png.size() + 1000);
    std::printf("[ info     ] kodim01.png: %zu -> %zu bytes\n", png.size(), enc.size());
}

TEST(HuffmanBytes, MaxOutputBytesIsEnforcedBeforeDecoding) {
    const Bytes data(1000, 7);
    const Bytes enc = huffman_encode_bytes(data);
    ASSERT_TRUE(huffman_decode_bytes(enc, 1000).ok());
    Result<Bytes> dec = huffman_decode_bytes(enc, 999);
    ASSERT_FALSE(dec.ok());
    EXPECT_EQ(dec.error().kind, ErrorKind::limit_exceeded);
    // A header declaring 2^63 bytes is refused without allocating.
    const Bytes hostile = {0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x01};
    EXPECT_EQ(huffman_decode_bytes(hostile, kNoLimit).error().kind, ErrorKind::limit_exceeded);
    const Bytes overlong = {0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x02};
    EXPECT_EQ(huffman_decode_bytes(overlong, kNoLimit).error().kind, ErrorKind::corrupt_data);
}

TEST(HuffmanBytes, TruncatedInputIsATypedError) {
    std::mt19937_64 rng(14);
    std::geometric_distribution<int> geo(0.2);
    Bytes data(5000);
    for (auto& b : data) b = static_cast<std::uint8_t>(std::min(geo(rng), 255));
    const Bytes enc = huffman_encode_bytes(data);
    for (std::size_t cut = 0; cut < enc.size(); ++cut) {
        Result<Bytes> dec = huffman_decode_bytes(std::span(enc.data(), cut), kNoLimit);
        ASSERT_FALSE(dec.ok()) << "cut " << cut;
        EXPECT_EQ(dec.error().kind, ErrorKind::corrupt_data);
        EXPECT_EQ(dec.error().message.find("huffman: "), 0u) << dec.error().message;
    }
    Result<Bytes> dec = huffman_decode_bytes(std::span(enc.data(), enc.size() - 1), kNoLimit);
    EXPECT_EQ(dec.error().message,
              "huffman: truncated at byte " + std::to_string(enc.size() - 1));
}

TEST(HuffmanBytes, TrailingBytesAreRejected) {
    Bytes enc = huffman_encode_bytes(Bytes{1, 2, 3, 4});
    enc.push_back(0);
    Result<Bytes> dec = huffman_decode_bytes(enc, kNoLimit);
    ASSERT_FALSE(dec.ok());
    EXPECT_EQ(dec.error().kind, ErrorKind::corrupt_data);
}

TEST(HuffmanBytes, BitFlipsNeverCrash) {
    std::mt19937_64 rng(15);
    std::geometric_distribution<int> geo(0.1);
    Bytes data(3000);
    for (auto& b : data) b = static_cast<std::uint8_t>(std::min(geo(rng), 255));
    const Bytes enc = huffman_encode_bytes(data);
    int errors = 0, decoded = 0;
    // Every single-bit flip of the stream.
    for (std::size_t bit = 0; bit < enc.size() * 8; ++bit) {
        Bytes bad = enc;
        bad[bit / 8] ^= static_cast<std::uint8_t>(0x80 >> (bit % 8));
        Result<Bytes> dec = huffman_decode_bytes(bad, 1 << 20);
        if (dec.ok()) {
            ++decoded;
            // The declared length is the varint's (possibly flipped) value.
            std::uint64_t declared = 0;
            for (int k = 0; k < 10; ++k) {
                declared |= std::uint64_t{bad[static_cast<std::size_t>(k)] & 0x7Fu} << (7 * k);
                if ((bad[static_cast<std::size_t>(k)] & 0x80) == 0) break;
            }
            EXPECT_EQ(dec->size(), declared);
        } else {
            ++errors;
        }
    }
    // Random multi-byte corruption of a larger stream.
    Bytes big(200000);
    for (auto& b : big) b = static_cast<std::uint8_t>(std::min(geo(rng), 255));
    const Bytes enc_big = huffman_encode_bytes(big);
    for (int trial = 0; trial < 100; ++trial) {
        Bytes bad = enc_big;
        for (int k = 0; k < 1 + trial % 5; ++k) bad[rng() % bad.size()] = static_cast<std::uint8_t>(rng());
        Result<Bytes> dec = huffman_decode_bytes(bad, 1 << 20);
        if (dec.ok()) {
            EXPECT_LE(dec->size(), std::size_t{1} << 20);
        }
    }
    std::printf("[ info     ] single bit flips: %d errors, %d decoded\n", errors, decoded);
    EXPECT_GT(errors, 0);
}

}  // namespace
}  // namespace imgtool::codec
