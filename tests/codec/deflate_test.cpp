// The zlib stage: round trips, exact-size decoding, and hostile streams (truncated, too long,
// claiming more than they hold) — the output grows with what the stream really produces.
#include <gtest/gtest.h>

#include <random>

#include "codec/entropy/checksum.hpp"
#include "codec/lossless/deflate.hpp"

namespace imgtool::codec {
namespace {

std::vector<std::uint8_t> sample_bytes_of(std::size_t n, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<std::uint8_t> v(n);
    for (auto& b : v) b = std::uint8_t(rng() % 7);  // compressible
    return v;
}

TEST(Deflate, RoundTripsIncludingTheEmptyStream) {
    for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(1000), std::size_t(300000)}) {
        auto data = sample_bytes_of(n, 5);
        auto enc = deflate_encode(data, 9);
        ASSERT_FALSE(enc.empty());
        auto dec = deflate_decode(enc, n);
        ASSERT_TRUE(dec.ok()) << n << ": " << dec.error().describe();
        EXPECT_EQ(*dec, data);
    }
}

TEST(Deflate, WrongExpectedSizesAreCorrupt) {
    auto data = sample_bytes_of(5000, 1);
    auto enc = deflate_encode(data, 6);
    auto shorter = deflate_decode(enc, 4999);
    ASSERT_FALSE(shorter.ok());
    EXPECT_EQ(shorter.error().kind, ErrorKind::corrupt_data);
    EXPECT_NE(shorter.error().message.find("more than"), std::string::npos);
    auto longer = deflate_decode(enc, 5001);
    ASSERT_FALSE(longer.ok());
    EXPECT_EQ(longer.error().kind, ErrorKind::corrupt_data);
}

TEST(Deflate, TruncatedAndTrailingBytesAreCorrupt) {
    auto data = sample_bytes_of(20000, 2);
    auto enc = deflate_encode(data, 9);
    for (std::size_t n = 0; n < enc.size(); n += 17) {
        auto r = deflate_decode(std::span(enc.data(), n), data.size());
        ASSERT_FALSE(r.ok()) << n;
        EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data);
    }
    auto padded = enc;
    padded.push_back(0);
    EXPECT_FALSE(deflate_decode(padded, data.size()).ok());
}

TEST(Deflate, AHugeClaimInATinyStreamFailsWithoutFillingTheClaim) {
    // 100 bytes of zeros claimed to be 1 GiB: the decoder fails after producing 100 bytes; it
    // does not allocate the gigabyte first (the ASan build would notice the RSS).
    auto enc = deflate_encode(std::vector<std::uint8_t>(100, 0), 9);
    auto r = deflate_decode(enc, std::size_t(1) << 30);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data);
    EXPECT_NE(r.error().message.find("decodes to 100 bytes"), std::string::npos)
        << r.error().message;
}

TEST(Deflate, Crc32MatchesTheCheckValue) {
    const std::string s = "123456789";
    EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}), 0xCBF43926u);
    EXPECT_EQ(crc32({}), 0u);
}

}  // namespace
}  // namespace imgtool::codec
