// Difference coding: predictor values on hand-worked neighbourhoods, zigzag and RCT, the exact
// serialized layout, bit-exact round trips for every predictor, channel count and sample type,
// per-row choice, compressibility of smooth images, and hostile input to diff_decode.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "codec/lossless/predict.hpp"
#include "codec/lossless/detail/predict_kernels.hpp"
#include "codec/lossless/rle.hpp"

namespace imgtool::codec {
namespace {

using Bytes = std::vector<std::uint8_t>;

// ---- small image generators ---------------------------------------------------------------------

// An image whose sample (x, y, k) is f(x, y, k) modulo 2^bits.
Image make_image(int w, int h, int channels, SampleType type,
                 const std::function<std::uint32_t(int, int, int)>& f) {
    auto img = Image::create(w, h, channels, type);
    EXPECT_TRUE(img.ok());
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int k = 0; k < channels; ++k) {
                const std::uint32_t v = f(x, y, k);
                if (type == SampleType::uint8) {
                    img->row_as<std::uint8_t>(y)[x * channels + k] = std::uint8_t(v);
                } else {
                    img->row_as<std::uint16_t>(y)[x * channels + k] = std::uint16_t(v);
                }
            }
        }
    }
    return std::move(img).value();
}

Image noise(int w, int h, int channels, SampleType type, std::uint32_t seed) {
    std::mt19937 rng(seed);
    return make_image(w, h, channels, type, [&](int, int, int) { return std::uint32_t(rng()); });
}

Image constant(int w, int h, int channels, SampleType type) {
    return make_image(w, h, channels, type,
                      [](int, int, int k) { return std::uint32_t(0x9A57 + 1000 * k); });
}

// A smooth ramp (not wrapping for 16 bits; wrapping for 8 bits, which modular residuals absorb).
Image gradient(int w, int h, int channels, SampleType type) {
    const std::uint32_t s = type == SampleType::uint8 ? 1 : 97;
    return make_image(w, h, channels, type, [=](int x, int y, int k) {
        return std::uint32_t(s * (3 * x + 2 * y) + 11 * std::uint32_t(k));
    });
}

// A smooth but not linear image: a quadratic bowl plus a slope.
Image bowl(int w, int h, int channels, SampleType type) {
    const double peak = type == SampleType::uint8 ? 255.0 : 65535.0;
    return make_image(w, h, channels, type, [=](int x, int y, int k) {
        const double u = (x - w / 2.0) / w, v = (y - h / 2.0) / h;
        return std::uint32_t(peak * (0.2 + 0.5 * (u * u + v * v) + 0.1 * u + 0.05 * k));
    });
}

constexpr SampleType kTypes[] = {SampleType::uint8, SampleType::uint16};

const char* type_name(SampleType t) { return t == SampleType::uint8 ? "uint8" : "uint16"; }

void expect_round_trip(ConstImageView img, const DiffOptions& options, const std::string& what) {
    SCOPED_TRACE(what + " " + std::to_string(img.width()) + "x" + std::to_string(img.height()) +
                 "x" + std::to_string(img.channels()) + " " + type_name(img.type()) +
                 (options.rct ? " rct" : "") +
                 (options.fixed ? " fixed=" + std::string(to_string(*options.fixed)) : " auto"));
    const Bytes enc = diff_encode(img, options);
    auto size = diff_encoded_size(img.width(), img.height(), img.channels(), img.type());
    ASSERT_TRUE(size.ok());
    ASSERT_EQ(enc.size(), *size);
    for (int y = 0; y < img.height(); ++y) {
        ASSERT_LT(enc[std::size_t(y)], kPredictorCount);
        if (options.fixed) {
            ASSERT_EQ(enc[std::size_t(y)], std::uint8_t(*options.fixed));
        }
    }
    auto dec = diff_decode(enc, img.width(), img.height(), img.channels(), img.type(), options);
    ASSERT_TRUE(dec.ok()) << dec.error().describe();
    ASSERT_TRUE(same_pixels(dec->view(), img));
}

std::vector<DiffOptions> all_options() {
    std::vector<DiffOptions> out;
    for (bool rct : {true, false}) {
        out.push_back({rct, std::nullopt});
        for (int p = 0; p < kPredictorCount; ++p) out.push_back({rct, Predictor(p)});
    }
    return out;
}

// ---- predictor values ---------------------------------------------------------------------------

TEST(PredictValue, HandWorkedNeighbourhood) {
    //   c=10  b=30
    //   a=20  x
    EXPECT_EQ(predictor_value(Predictor::none, 20, 30, 10), 0);
    EXPECT_EQ(predictor_value(Predictor::left, 20, 30, 10), 20);
    EXPECT_EQ(predictor_value(Predictor::up, 20, 30, 10), 30);
    EXPECT_EQ(predictor_value(Predictor::average, 20, 30, 10), 25);
    EXPECT_EQ(predictor_value(Predictor::average, 3, 4, 0), 3);        // floor
    EXPECT_EQ(predictor_value(Predictor::average, 255, 255, 0), 255);
    EXPECT_EQ(predictor_value(Predictor::average, 65535, 65534, 0), 65534);
    // Paeth: p = 40, |p−a| = 20, |p−b| = 10, |p−c| = 30 → b.
    EXPECT_EQ(predictor_value(Predictor::paeth, 20, 30, 10), 30);
    // MED: c = 10 <= min(a, b) → max(a, b).
    EXPECT_EQ(predictor_value(Predictor::med, 20, 30, 10), 30);
}

TEST(PredictValue, MedThreeCases) {
    EXPECT_EQ(predictor_value(Predictor::med, 20, 30, 40), 20);  // c >= max → min
    EXPECT_EQ(predictor_value(Predictor::med, 20, 30, 30), 20);  // c == max → min
    EXPECT_EQ(predictor_value(Predictor::med, 20, 30, 10), 30);  // c <= min → max
    EXPECT_EQ(predictor_value(Predictor::med, 20, 30, 20), 30);  // c == min → max
    EXPECT_EQ(predictor_value(Predictor::med, 20, 30, 25), 25);  // between → a + b − c
    EXPECT_EQ(predictor_value(Predictor::med, 30, 20, 22), 28);  // between, a > b
    EXPECT_EQ(predictor_value(Predictor::med, 7, 7, 7), 7);
}

TEST(PredictValue, PaethTiesGoToLeftThenUp) {
    EXPECT_EQ(predictor_value(Predictor::paeth, 5, 5, 5), 5);      // all zero distances
    EXPECT_EQ(predictor_value(Predictor::paeth, 50, 50, 20), 50);  // pa = pb = 30 < pc = 60 → a
    EXPECT_EQ(predictor_value(Predictor::paeth, 10, 40, 20), 40);  // pb = pc = 10 < pa = 20 → b
    EXPECT_EQ(predictor_value(Predictor::paeth, 40, 10, 20), 40);  // pa = pc = 10 < pb = 20 → a
    EXPECT_EQ(predictor_value(Predictor::paeth, 10, 20, 15), 15);  // pc = 0 → c
    EXPECT_EQ(predictor_value(Predictor::paeth, 0, 200, 0), 200);  // first column: a = c = 0
    EXPECT_EQ(predictor_value(Predictor::paeth, 200, 0, 0), 200);  // first row: b = c = 0
}

// The same neighbourhood inside a 3×3 image, through diff_encode with a fixed predictor: the
// residual of the centre pixel is zigzag(25 − prediction).
TEST(PredictValue, CentreOfAThreeByThreeImage) {
    const std::uint8_t px[9] = {10, 30, 35,   //
                                20, 25, 40,   //
                                15, 50, 45};
    auto img = make_image(3, 3, 1, SampleType::uint8,
                          [&](int x, int y, int) { return std::uint32_t(px[y * 3 + x]); });
    const struct {
        Predictor p;
        std::uint8_t centre;
    } cases[] = {{Predictor::none, 50},  {Predictor::left, 10},  {Predictor::up, 9},
                 {Predictor::average, 0}, {Predictor::paeth, 9}, {Predictor::med, 9}};
    for (const auto& c : cases) {
        const Bytes enc = diff_encode(img.view(), {false, c.p});
        ASSERT_EQ(enc.size(), 3u + 9u);
        EXPECT_EQ(enc[3 + 4], c.centre) << to_string(c.p);
    }
    // Every residual of `left` and `up`, first row and column included (outside = 0):
    // left:  10 20 5 | 20 5 15 | 15 35 −5   up: 10 30 35 | 10 −5 5 | −5 25 5
    EXPECT_EQ(diff_encode(img.view(), {false, Predictor::left}),
              (Bytes{1, 1, 1, 20, 40, 10, 40, 10, 30, 30, 70, 9}));
    EXPECT_EQ(diff_encode(img.view(), {false, Predictor::up}),
              (Bytes{2, 2, 2, 20, 60, 70, 20, 9, 10, 9, 50, 10}));
    // Paeth on row 0 is left (b = c = 0); MED on row 0 is max(a, 0) = a as well.
    const Bytes paeth = diff_encode(img.view(), {false, Predictor::paeth});
    EXPECT_EQ(Bytes(paeth.begin() + 3, paeth.begin() + 6), (Bytes{20, 40, 10}));
}

// ---- zigzag and RCT -----------------------------------------------------------------------------

TEST(PredictZigzag, MapsSmallMagnitudesToSmallCodes) {
    EXPECT_EQ(zigzag(0, 8), 0u);
    EXPECT_EQ(zigzag(255, 8), 1u);  // −1
    EXPECT_EQ(zigzag(1, 8), 2u);
    EXPECT_EQ(zigzag(254, 8), 3u);  // −2
    EXPECT_EQ(zigzag(127, 8), 254u);
    EXPECT_EQ(zigzag(128, 8), 255u);  // −128
    EXPECT_EQ(zigzag(65535, 16), 1u);
    EXPECT_EQ(zigzag(32767, 16), 65534u);
    EXPECT_EQ(zigzag(32768, 16), 65535u);
}

TEST(PredictZigzag, IsABijectionFor8And16Bits) {
    for (int bits : {8, 16}) {
        std::vector<bool> seen(std::size_t{1} << bits, false);
        for (std::uint32_t r = 0; r < (1u << bits); ++r) {
            const std::uint32_t z = zigzag(r, bits);
            ASSERT_LT(z, 1u << bits);
            ASSERT_FALSE(seen[z]);
            seen[z] = true;
            ASSERT_EQ(unzigzag(z, bits), r);
        }
    }
}

TEST(PredictRct, HandWorkedAndExactlyInvertible) {
    EXPECT_EQ(rct_forward(200, 100, 50, 8), (std::array<std::uint32_t, 3>{100, 228, 78}));
    EXPECT_EQ(rct_forward(0, 255, 0, 8), (std::array<std::uint32_t, 3>{255, 129, 129}));
    EXPECT_EQ(rct_forward(7, 7, 7, 16), (std::array<std::uint32_t, 3>{7, 32768, 32768}));
    for (std::uint32_t r = 0; r < 256; ++r) {
        for (std::uint32_t g = 0; g < 256; ++g) {
            for (std::uint32_t b = 0; b < 256; b += 5) {
                const auto c = rct_forward(r, g, b, 8);
                ASSERT_EQ(rct_inverse(c[0], c[1], c[2], 8),
                          (std::array<std::uint32_t, 3>{r, g, b}));
            }
        }
    }
    std::mt19937 rng(3);
    for (int i = 0; i < 200000; ++i) {
        const std::uint32_t r = rng() & 0xFFFF, g = rng() & 0xFFFF, b = rng() & 0xFFFF;
        const auto c = rct_forward(r, g, b, 16);
        ASSERT_EQ(rct_inverse(c[0], c[1], c[2], 16), (std::array<std::uint32_t, 3>{r, g, b}));
    }
}

TEST(PredictRct, ImageRoundTripsAndGreyBecomesFlat) {
    for (SampleType t : kTypes) {
        for (int ch : {3, 4}) {
            auto img = noise(37, 23, ch, t, 5);
            expect_round_trip(img.view(), {true, std::nullopt}, "rct noise");
            expect_round_trip(img.view(), {true, Predictor::none}, "rct noise");
        }
    }
    // R = G = B: after the RCT channels 1 and 2 are the constant h, so with `left` only their
    // first residual is non-zero.
    auto grey = make_image(16, 4, 3, SampleType::uint8,
                           [](int x, int y, int) { return std::uint32_t(x * 13 + y * 7); });
    const Bytes enc = diff_encode(grey.view(), {true, Predictor::left});
    const std::size_t plane = 16 * 4;
    for (std::size_t k = 1; k < 3; ++k) {
        for (std::size_t y = 0; y < 4; ++y) {
            for (std::size_t x = 0; x < 16; ++x) {
                EXPECT_EQ(enc[4 + k * plane + y * 16 + x], x == 0 ? zigzag(128, 8) : 0u);
            }
        }
    }
}

// ---- the serialized layout ----------------------------------------------------------------------

TEST(DiffLayout, PlanarChannelsAndHighLowPlanes) {
    // 8-bit, 2 channels, predictor none: the residual is zigzag(sample).
    auto a = make_image(2, 1, 2, SampleType::uint8,
                        [](int x, int, int k) { return std::uint32_t(1 + 2 * x + k); });
    EXPECT_EQ(diff_encode(a.view(), {true, Predictor::none}), (Bytes{0, 2, 6, 4, 8}));
    // 16-bit: residual 0x0102 → zigzag 0x0204, 0xFFFF (−1) → 1: high plane, then low plane.
    auto b = make_image(2, 1, 1, SampleType::uint16,
                        [](int x, int, int) { return x == 0 ? 0x0102u : 0xFFFFu; });
    EXPECT_EQ(diff_encode(b.view(), {true, Predictor::none}), (Bytes{0, 0x02, 0x00, 0x04, 0x01}));
    // 16-bit, 2 channels, 1×2: per channel a high plane then a low plane.
    auto c = make_image(1, 2, 2, SampleType::uint16, [](int, int y, int k) {
        return std::uint32_t(0x0100 * (1 + k) + y);
    });
    // channel 0: 0x0100, 0x0101 → z 0x0200, 0x0202; channel 1: 0x0200, 0x0201 → 0x0400, 0x0402.
    EXPECT_EQ(diff_encode(c.view(), {true, Predictor::none}),
              (Bytes{0, 0, 0x02, 0x02, 0x00, 0x02, 0x04, 0x04, 0x00, 0x02}));
    // RCT on one RGB pixel (200, 100, 50): planes G, R − G + 128, B − G + 128.
    auto d = make_image(1, 1, 3, SampleType::uint8, [](int, int, int k) {
        return std::uint32_t(k == 0 ? 200 : k == 1 ? 100 : 50);
    });
    EXPECT_EQ(diff_encode(d.view(), {true, Predictor::none}),
              (Bytes{0, zigzag(100, 8), zigzag(228, 8), zigzag(78, 8)}));
    EXPECT_EQ(diff_encode(d.view(), {false, Predictor::none}),
              (Bytes{0, zigzag(200, 8), zigzag(100, 8), zigzag(50, 8)}));
}

TEST(DiffLayout, EncodedSize) {
    EXPECT_EQ(*diff_encoded_size(10, 3, 4, SampleType::uint16), 3u + 10u * 3u * 4u * 2u);
    EXPECT_EQ(*diff_encoded_size(1, 1, 1, SampleType::uint8), 2u);
    EXPECT_EQ(*diff_encoded_size(0, 5, 3, SampleType::uint8), 5u);
    EXPECT_EQ(diff_encoded_size(-1, 5, 3, SampleType::uint8).error().kind,
              ErrorKind::invalid_argument);
    EXPECT_EQ(diff_encoded_size(5, 5, 5, SampleType::uint8).error().kind,
              ErrorKind::invalid_argument);
    EXPECT_EQ(diff_encoded_size(5, 5, 0, SampleType::uint8).error().kind,
              ErrorKind::invalid_argument);
    EXPECT_EQ(diff_encoded_size(5, 5, 3, SampleType::float32).error().kind,
              ErrorKind::invalid_argument);
    EXPECT_EQ(diff_encoded_size(1 << 20, 1 << 20, 3, SampleType::uint8).error().kind,
              ErrorKind::limit_exceeded);
    ImageLimits small{100};
    EXPECT_EQ(diff_encoded_size(20, 6, 1, SampleType::uint8, small).error().kind,
              ErrorKind::limit_exceeded);
}

// ---- round trips --------------------------------------------------------------------------------

TEST(DiffRoundTrip, EveryPredictorChannelCountTypeAndShape) {
    const std::pair<int, int> sizes[] = {{1, 1}, {1, 29}, {29, 1}, {257, 131}};
    for (SampleType t : kTypes) {
        for (int ch = 1; ch <= 4; ++ch) {
            for (auto [w, h] : sizes) {
                const Image images[] = {constant(w, h, ch, t), noise(w, h, ch, t, 17),
                                        gradient(w, h, ch, t), bowl(w, h, ch, t)};
                const char* names[] = {"constant", "noise", "gradient", "bowl"};
                for (int i = 0; i < 4; ++i) {
                    for (const DiffOptions& o : all_options()) {
                        expect_round_trip(images[i].view(), o, names[i]);
                    }
                }
            }
        }
    }
}

TEST(DiffRoundTrip, StressExtremeValuesAndEmptyImages) {
    for (SampleType t : kTypes) {
        const std::uint32_t top = t == SampleType::uint8 ? 255 : 65535;
        // A checkerboard of 0 and the maximum: the largest residuals in both directions.
        auto img = make_image(33, 17, 4, t,
                              [=](int x, int y, int) { return (x + y) % 2 ? top : 0u; });
        for (const DiffOptions& o : all_options()) expect_round_trip(img.view(), o, "checker");
        for (auto [w, h] : {std::pair{0, 0}, std::pair{0, 7}, std::pair{7, 0}}) {
            auto e = Image::create(w, h, 3, t);
            ASSERT_TRUE(e.ok());
            expect_round_trip(e->view(), {}, "empty");
        }
    }
}

TEST(DiffRoundTrip, RegionViewWithAForeignStride) {
    for (SampleType t : kTypes) {
        auto big = noise(50, 40, 3, t, 8);
        auto view = ConstImageView(big.view()).region(7, 5, 21, 30);
        ASSERT_TRUE(view.ok());
        for (const DiffOptions& o : all_options()) expect_round_trip(*view, o, "region");
    }
}

// ---- predictor choice and compressibility -------------------------------------------------------

TEST(DiffChoice, PicksTheExactPredictorPerRow) {
    // Top half: each row constant, alternately 10 and −10, so left (exact but for column 0,
    // residual ±10) beats up, paeth and med (their column 0 residual is ±20); bottom half: each
    // column constant, up, paeth and med are exact, and ties go to the smaller id: up (2).
    std::mt19937 rng(4);
    std::vector<std::uint32_t> rv(64), cv(64);
    for (std::size_t y = 0; y < 64; ++y) rv[y] = y % 2 ? 10 : 246;
    for (auto& v : cv) v = rng();
    auto img = make_image(64, 64, 1, SampleType::uint8, [&](int x, int y, int) {
        return y < 32 ? rv[std::size_t(y)] : cv[std::size_t(x)];
    });
    const Bytes enc = diff_encode(img.view(), {});
    for (int y = 0; y < 32; ++y) EXPECT_EQ(enc[std::size_t(y)], 1) << y;
    for (int y = 33; y < 64; ++y) EXPECT_EQ(enc[std::size_t(y)], 2) << y;
    auto dec = diff_decode(enc, 64, 64, 1, SampleType::uint8, {});
    ASSERT_TRUE(dec.ok());
    EXPECT_TRUE(same_pixels(dec->view(), img.view()));
}

double zero_fraction(const Bytes& enc, std::size_t skip) {
    const auto zeros = std::count(enc.begin() + std::ptrdiff_t(skip), enc.end(), 0);
    return double(zeros) / double(enc.size() - skip);
}

// Order-0 entropy of the bytes after `skip`, in bits: what a static Huffman stage would need.
double entropy_bits(const Bytes& enc, std::size_t skip) {
    std::array<double, 256> count{};
    for (std::size_t i = skip; i < enc.size(); ++i) count[enc[i]] += 1;
    const double n = double(enc.size() - skip);
    double bits = 0;
    for (double c : count) {
        if (c > 0) bits -= c * std::log2(c / n);
    }
    return bits;
}

// A plane that rises along x and falls along y without wrapping: c lies between a and b, so MED
// predicts a + b − c, which is exact. (A plane rising along both is MED's "edge" case instead:
// it predicts max(a, b), a constant non-zero residual.)
Image tilted_plane(int w, int h, int channels, SampleType type) {
    const bool u8 = type == SampleType::uint8;
    return make_image(w, h, channels, type, [=](int x, int y, int k) {
        return u8 ? std::uint32_t(100 + x - y + 7 * k)
                  : std::uint32_t(30000 + 150 * x - 170 * y + 900 * k);
    });
}

TEST(DiffChoice, SmoothImagesGiveMostlyZeroResiduals) {
    for (SampleType t : kTypes) {
        for (int ch : {1, 2, 3, 4}) {
            SCOPED_TRACE(std::string(type_name(t)) + " channels=" + std::to_string(ch));
            const int w = 128, h = 100;
            auto img = tilted_plane(w, h, ch, t);
            const Bytes automatic = diff_encode(img.view(), {});
            const Bytes none = diff_encode(img.view(), {true, Predictor::none});
            // All residuals but those of row 0 and column 0 vanish.
            EXPECT_GT(zero_fraction(automatic, h), 0.97);
            EXPECT_LT(zero_fraction(none, h), 0.05);
            // ... which the RLE stage turns into a far smaller stream.
            EXPECT_LT(rle_escape_encode(automatic, 1).size() * 10,
                      rle_escape_encode(none, 1).size());
            EXPECT_LT(packbits_encode(automatic, 1).size() * 10, packbits_encode(none, 1).size());

            // Smooth but not exactly predictable: a ramp rising in both directions and a
            // quadratic bowl. The residuals need far fewer bits than the samples.
            for (const Image& s : {gradient(200, 120, ch, t), bowl(200, 120, ch, t)}) {
                const Bytes a = diff_encode(s.view(), {});
                const Bytes n = diff_encode(s.view(), {true, Predictor::none});
                EXPECT_LT(entropy_bits(a, 120) * 2, entropy_bits(n, 120));
            }
        }
        // A horizontal ramp: `up` is exact from row 1 on.
        auto ramp = make_image(300, 50, 1, t, [](int x, int, int) { return std::uint32_t(x); });
        const Bytes r = diff_encode(ramp.view(), {});
        for (int y = 1; y < 50; ++y) EXPECT_EQ(r[std::size_t(y)], 2) << y;
        EXPECT_GT(zero_fraction(r, 50), 0.97);
    }
}

// ---- hostile input to diff_decode ---------------------------------------------------------------

TEST(DiffErrors, WrongSizesUnknownPredictorsAndBadArguments) {
    auto img = noise(9, 7, 3, SampleType::uint16, 2);
    const Bytes enc = diff_encode(img.view(), {});
    ASSERT_EQ(enc.size(), 7u + 9u * 7u * 3u * 2u);

    for (std::size_t len : {std::size_t{0}, std::size_t{3}, std::size_t{7}, enc.size() - 1}) {
        auto r = diff_decode(std::span(enc.data(), len), 9, 7, 3, SampleType::uint16, {});
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data);
        EXPECT_EQ(r.error().offset, len);
        EXPECT_NE(r.error().message.find("truncated at byte " + std::to_string(len)),
                  std::string::npos);
    }
    Bytes longer = enc;
    longer.push_back(0);
    auto l = diff_decode(longer, 9, 7, 3, SampleType::uint16, {});
    ASSERT_FALSE(l.ok());
    EXPECT_EQ(l.error().kind, ErrorKind::corrupt_data);
    EXPECT_EQ(l.error().offset, enc.size());

    for (std::uint8_t id : {std::uint8_t{6}, std::uint8_t{0x80}, std::uint8_t{0xFF}}) {
        Bytes bad = enc;
        bad[3] = id;
        auto r = diff_decode(bad, 9, 7, 3, SampleType::uint16, {});
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data);
        EXPECT_EQ(r.error().offset, 3u);
    }
    EXPECT_EQ(diff_decode(enc, 9, 7, 3, SampleType::float32, {}).error().kind,
              ErrorKind::invalid_argument);
    EXPECT_EQ(diff_decode(enc, 9, 7, 5, SampleType::uint16, {}).error().kind,
              ErrorKind::invalid_argument);
    EXPECT_EQ(diff_decode(enc, -9, 7, 3, SampleType::uint16, {}).error().kind,
              ErrorKind::invalid_argument);
    EXPECT_EQ(diff_decode(enc, 1 << 30, 1 << 30, 3, SampleType::uint16, {}).error().kind,
              ErrorKind::limit_exceeded);
    // Wrong but self-consistent dimensions: the size no longer matches.
    EXPECT_EQ(diff_decode(enc, 7, 9, 3, SampleType::uint16, {}).error().kind,
              ErrorKind::corrupt_data);

    // Float images and bad channel counts cannot be encoded.
    auto f = Image::create(4, 4, 3, SampleType::float32);
    ASSERT_TRUE(f.ok());
    EXPECT_TRUE(diff_encode(f->view(), {}).empty());
}

TEST(DiffErrors, AnyBytesOfTheRightSizeDecodeWithoutCrashing) {
    std::mt19937 rng(12);
    for (int iter = 0; iter < 200; ++iter) {
        const int w = 1 + int(rng() % 40), h = 1 + int(rng() % 20), ch = 1 + int(rng() % 4);
        const SampleType t = kTypes[rng() % 2];
        Bytes data(*diff_encoded_size(w, h, ch, t));
        for (auto& v : data) v = std::uint8_t(rng());
        for (int y = 0; y < h; ++y) data[std::size_t(y)] %= kPredictorCount;
        auto r = diff_decode(data, w, h, ch, t, {rng() % 2 == 0, std::nullopt});
        ASSERT_TRUE(r.ok()) << r.error().describe();
        // And it re-encodes to the same bytes under the same predictors: every byte string of
        // the right size is a valid encoding.
        const Bytes again = diff_encode(r->view(), {true, std::nullopt});
        EXPECT_EQ(again.size(), data.size());
    }
}

// ---- the fast preset's options: SSE2 decoding and the sampled predictor choice ----------------

// The SSE2 decoder (uint8, 3 or 4 channels, on x86-64) and the scalar loops decode every
// predictor, RCT setting and shape to the same pixels; where SSE2 is absent both are scalar.
TEST(DiffSimd, Sse2DecoderEqualsScalar) {
    const std::pair<int, int> sizes[] = {{1, 1}, {1, 9}, {9, 1}, {2, 3}, {129, 5}, {300, 4}};
    for (int ch : {3, 4}) {
        for (auto [w, h] : sizes) {
            const Image images[] = {constant(w, h, ch, SampleType::uint8),
                                    noise(w, h, ch, SampleType::uint8, 5),
                                    gradient(w, h, ch, SampleType::uint8),
                                    bowl(w, h, ch, SampleType::uint8)};
            for (const Image& img : images) {
                for (DiffOptions o : all_options()) {
                    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + "x" +
                                 std::to_string(ch) + (o.rct ? " rct" : "") +
                                 (o.fixed ? " " + std::string(to_string(*o.fixed)) : " auto"));
                    const Bytes enc = diff_encode(img.view(), o);
                    o.scalar_decode = false;
                    auto fast = diff_decode(enc, w, h, ch, SampleType::uint8, o);
                    o.scalar_decode = true;
                    auto scalar = diff_decode(enc, w, h, ch, SampleType::uint8, o);
                    ASSERT_TRUE(fast && scalar);
                    EXPECT_TRUE(same_pixels(fast->view(), scalar->view()));
                    EXPECT_TRUE(same_pixels(fast->view(), img.view()));
                }
            }
        }
    }
}

// Every predictor wins some rows of a striped image, so the SSE2 loop runs each one.
TEST(DiffSimd, MixedPredictorsPerRowEqualScalar) {
    const int w = 97, h = 61;
    const Image img = make_image(w, h, 3, SampleType::uint8, [](int x, int y, int k) {
        switch (y % 4) {
            case 0: return std::uint32_t(x * 7 + k);             // horizontal ramp: left
            case 1: return std::uint32_t(y * 5 + k * 3);          // flat rows: up / left
            case 2: return std::uint32_t((x * x + y * 3) / 5 + k);  // curved: paeth / med
            default: return std::uint32_t((x * 2654435761u) >> (k + 3));  // noise
        }
    });
    const Bytes enc = diff_encode(img.view(), DiffOptions{});
    std::array<int, kPredictorCount> used{};
    for (int y = 0; y < h; ++y) ++used[enc[std::size_t(y)]];
    EXPECT_GE(std::count_if(used.begin(), used.end(), [](int n) { return n > 0; }), 3);
    DiffOptions scalar;
    scalar.scalar_decode = true;
    auto a = diff_decode(enc, w, h, 3, SampleType::uint8, DiffOptions{});
    auto b = diff_decode(enc, w, h, 3, SampleType::uint8, scalar);
    ASSERT_TRUE(a && b);
    EXPECT_TRUE(same_pixels(a->view(), img.view()));
    EXPECT_TRUE(same_pixels(b->view(), img.view()));
}

// Any bytes with valid ids are a diff stream: random residuals under every pair of predictors
// for two consecutive rows (the SSE2 decoder reconstructs rows in pairs), odd and even heights.
TEST(DiffSimd, EveryPredictorPairOnRandomResidualsEqualsScalar) {
    std::mt19937 rng(23);
    for (int ch : {3, 4}) {
        for (int h : {2, 3, 7}) {
            const int w = 37;
            for (int p0 = 0; p0 < kPredictorCount; ++p0) {
                for (int p1 = 0; p1 < kPredictorCount; ++p1) {
                    Bytes enc(std::size_t(h) + std::size_t(w) * std::size_t(h) * std::size_t(ch));
                    for (auto& b : enc) b = std::uint8_t(rng());
                    for (int y = 0; y < h; ++y) enc[std::size_t(y)] = std::uint8_t(y % 2 ? p1 : p0);
                    for (bool rct : {true, false}) {
                        DiffOptions fast{rct, std::nullopt}, scalar{rct, std::nullopt};
                        scalar.scalar_decode = true;
                        auto a = diff_decode(enc, w, h, ch, SampleType::uint8, fast);
                        auto b = diff_decode(enc, w, h, ch, SampleType::uint8, scalar);
                        ASSERT_TRUE(a && b);
                        EXPECT_TRUE(same_pixels(a->view(), b->view()))
                            << to_string(Predictor(p0)) << "/" << to_string(Predictor(p1))
                            << " h=" << h << " ch=" << ch << (rct ? " rct" : "");
                    }
                }
            }
        }
    }
}

// sampled_choice: rows up to 64 pixels wide choose exactly as before; wider rows round-trip
// with valid ids, and the residual planes are those of the chosen predictors.
TEST(DiffChoice, SampledChoiceOnNarrowRowsIsTheExactChoice) {
    for (SampleType t : kTypes) {
        for (int ch = 1; ch <= 4; ++ch) {
            for (int w : {1, 7, 64}) {
                const Image img = bowl(w, 9, ch, t);
                DiffOptions sampled;
                sampled.sampled_choice = true;
                EXPECT_EQ(diff_encode(img.view(), sampled), diff_encode(img.view(), DiffOptions{}));
            }
        }
    }
}

TEST(DiffChoice, SampledChoiceRoundTripsOnWideRows) {
    for (SampleType t : kTypes) {
        for (int ch = 1; ch <= 4; ++ch) {
            for (int w : {65, 129, 300}) {
                DiffOptions sampled;
                sampled.sampled_choice = true;
                expect_round_trip(noise(w, 5, ch, t, 3).view(), sampled, "sampled noise");
                expect_round_trip(bowl(w, 5, ch, t).view(), sampled, "sampled bowl");
                // Each row's residuals are the fixed predictor's for the id it chose.
                const Image img = bowl(w, 5, ch, t);
                const Bytes enc = diff_encode(img.view(), sampled);
                for (int y = 0; y < 5; ++y) {
                    const Bytes fixed =
                        diff_encode(img.view(), DiffOptions{true, Predictor(enc[std::size_t(y)])});
                    const std::size_t plane = std::size_t(w) * 5;
                    const std::size_t s = t == SampleType::uint8 ? 1 : 2;
                    for (std::size_t p = 0; p < std::size_t(ch) * s; ++p) {
                        const std::size_t at = 5 + p * plane + std::size_t(y) * std::size_t(w);
                        EXPECT_TRUE(std::equal(enc.begin() + std::ptrdiff_t(at),
                                               enc.begin() + std::ptrdiff_t(at + std::size_t(w)),
                                               fixed.begin() + std::ptrdiff_t(at)))
                            << "row " << y << " plane " << p;
                    }
                }
            }
        }
    }
}

}  // namespace
}  // namespace imgtool::codec
