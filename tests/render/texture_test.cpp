// Texture sampling as OpenGL 2.1 defines it (render/scene/texture.hpp): wrap modes (§3.8.7),
// NEAREST and LINEAR texel selection (§3.8.8) on 2×2, 3×2 and 4×4 textures with expected values
// worked out by hand in the comments, the index form of the wraps against the coordinate form
// of the 2.1 text, the mip-map pyramid (render/scene/mipmap.hpp) on known and odd-sized
// textures, λ from hand-computed derivatives (eq. 3.20), level choice at the switch points of
// §3.8.9 and trilinear blending. Files and the scene keys: texture_scene_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "render/scene/mipmap.hpp"
#include "render/scene/texture.hpp"

namespace imgtool::render {
namespace {

// A texture whose texel (i, j) (j = 0 the bottom row) has grey value values[j·w + i], alpha 1.
Texture grey_texture(int w, int h, const std::vector<float>& values) {
    std::vector<float> rgba;
    for (float v : values) rgba.insert(rgba.end(), {v, v, v, 1.0f});
    auto t = texture_from_texels(w, h, std::move(rgba));
    EXPECT_TRUE(t.ok()) << t.error().describe();
    return std::move(t).value();
}

SamplerState sampler(MinFilter min, MagFilter mag, TextureWrap wrap = TextureWrap::repeat) {
    SamplerState s;
    s.min_filter = min;
    s.mag_filter = mag;
    s.wrap_s = s.wrap_t = wrap;
    return s;
}

// Level 0 alone, grey channel.
double level0(const Texture& t, double s, double tc, bool linear, TextureWrap wrap) {
    return sample_level(t.levels->front(), s, tc, linear, wrap, wrap).x;
}

constexpr TextureWrap kRepeat = TextureWrap::repeat;
constexpr TextureWrap kClamp = TextureWrap::clamp_to_edge;
constexpr TextureWrap kMirror = TextureWrap::mirrored_repeat;

// ---- wrap modes ----

TEST(TextureWrap, IndicesOfEachMode) {
    // size 3: REPEAT is i mod 3; CLAMP_TO_EDGE clamps to [0, 2]; MIRRORED_REPEAT has period 6,
    // 0 1 2 | 2 1 0 | 0 1 2 ..., and reflects about −½ (−1 reads 0, −3 reads 2).
    const long long i[] = {-7, -6, -4, -3, -2, -1, 0, 1, 2, 3, 4, 5, 6, 8};
    const int repeat[] = {2, 0, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 2};
    const int clamp[] = {0, 0, 0, 0, 0, 0, 0, 1, 2, 2, 2, 2, 2, 2};
    const int mirror[] = {0, 0, 2, 2, 1, 0, 0, 1, 2, 2, 1, 0, 0, 2};
    for (std::size_t k = 0; k < std::size(i); ++k) {
        SCOPED_TRACE(i[k]);
        EXPECT_EQ(wrap_texel(i[k], 3, kRepeat), repeat[k]);
        EXPECT_EQ(wrap_texel(i[k], 3, kClamp), clamp[k]);
        EXPECT_EQ(wrap_texel(i[k], 3, kMirror), mirror[k]);
    }
    // A single texel: every mode reads it.
    for (TextureWrap w : {kRepeat, kClamp, kMirror}) EXPECT_EQ(wrap_texel(-5, 1, w), 0);
}

// GL 2.1 says the wraps on coordinates: REPEAT keeps frac(s); CLAMP_TO_EDGE clamps s to
// [1/2N, 1 − 1/2N]; MIRRORED_REPEAT takes mirror(s) = frac(s) for even ⌊s⌋, 1 − frac(s) for odd,
// then clamps like CLAMP_TO_EDGE. Texels are then selected from the wrapped s (§3.8.8).
double gl21_wrapped_coordinate(double s, int n, TextureWrap w) {
    const double lo = 0.5 / n, hi = 1 - 0.5 / n;
    const double f = std::floor(s), fr = s - f;
    switch (w) {
        case TextureWrap::repeat: return fr;
        case TextureWrap::clamp_to_edge: return std::clamp(s, lo, hi);
        case TextureWrap::mirrored_repeat:
            return std::clamp(std::fmod(f, 2.0) == 0 ? fr : 1 - fr, lo, hi);
    }
    return 0;
}

double gl21_sample_1d(const std::vector<float>& texels, double s, bool linear, TextureWrap w) {
    const int n = int(texels.size());
    const double u = gl21_wrapped_coordinate(s, n, w) * n;
    if (!linear) return texels[std::size_t(std::min(int(std::floor(u)), n - 1))];
    const double a = std::floor(u - 0.5), alpha = u - 0.5 - a;
    int i0 = int(a), i1 = i0 + 1;
    if (w == TextureWrap::repeat) {
        i0 = (i0 % n + n) % n;
        i1 = i1 % n;
    } else {
        i1 = std::min(i1, n - 1);  // only reached with weight α = 0
    }
    return (1 - alpha) * texels[std::size_t(i0)] + alpha * texels[std::size_t(i1)];
}

TEST(TextureWrap, IndexFormAgreesWithTheCoordinateFormOfGl21) {
    // A 1-texel-high row, sampled at t = ½ (one row: every wrap reads row 0, β = 0).
    for (int n : {1, 2, 4, 5}) {
        std::vector<float> texels;
        for (int i = 0; i < n; ++i) texels.push_back(float(1 + i * i));
        const Texture t = grey_texture(n, 1, texels);
        for (TextureWrap w : {kRepeat, kClamp, kMirror}) {
            // Steps of 0.0371 from an offset of 0.0013 never land on a texel boundary k/n,
            // where NEAREST on a mirrored period may round either way (the 2.1 text's floor of
            // the mirrored coordinate and the integer form choose different neighbours there).
            for (double s = -3.0013; s < 3; s += 0.0371) {
                SCOPED_TRACE(::testing::Message() << "n " << n << " wrap " << int(w) << " s " << s);
                EXPECT_EQ(level0(t, s, 0.5, false, w), gl21_sample_1d(texels, s, false, w));
                EXPECT_NEAR(level0(t, s, 0.5, true, w), gl21_sample_1d(texels, s, true, w), 1e-9);
            }
        }
    }
}

// ---- NEAREST and LINEAR on small textures ----

TEST(TextureFilter, NearestOnATwoByTwo) {
    // Texels (row j = 0 at the bottom):  j=1: 3 4
    //                                    j=0: 1 2
    const Texture t = grey_texture(2, 2, {1, 2, 3, 4});
    // i = ⌊2s⌋, j = ⌊2t⌋.
    EXPECT_EQ(level0(t, 0.25, 0.25, false, kRepeat), 1);
    EXPECT_EQ(level0(t, 0.75, 0.25, false, kRepeat), 2);
    EXPECT_EQ(level0(t, 0.25, 0.75, false, kRepeat), 3);
    EXPECT_EQ(level0(t, 0.99, 0.99, false, kRepeat), 4);
    EXPECT_EQ(level0(t, 0.5, 0.5, false, kRepeat), 4);  // u = 1: ⌊1⌋ = 1, the upper texel
    // (1.25, −0.75): u = 2.5 → i = 2 → 0; v = −1.5 → j = −2 → 0 (repeat).
    EXPECT_EQ(level0(t, 1.25, -0.75, false, kRepeat), 1);
    // s = −0.25: u = −0.5, i = −1: repeat → 1, clamp → 0, mirror → 0.
    EXPECT_EQ(level0(t, -0.25, 0.25, false, kRepeat), 2);
    EXPECT_EQ(level0(t, -0.25, 0.25, false, kClamp), 1);
    EXPECT_EQ(level0(t, -0.25, 0.25, false, kMirror), 1);
    // s = 1 exactly: u = 2, i = 2: repeat → 0, clamp → 1, mirror → 1 (2 reads n − 1 = 1).
    EXPECT_EQ(level0(t, 1.0, 0.25, false, kRepeat), 1);
    EXPECT_EQ(level0(t, 1.0, 0.25, false, kClamp), 2);
    EXPECT_EQ(level0(t, 1.0, 0.25, false, kMirror), 2);
}

TEST(TextureFilter, LinearOnAThreeByTwo) {
    // T(i, j) = 3i + 12j:  j=1: 12 15 18
    //                      j=0:  0  3  6
    // Inside, bilinear interpolation of a linear function is that function at (u − ½, v − ½).
    const Texture t = grey_texture(3, 2, {0, 3, 6, 12, 15, 18});
    // (½, ½): u = 1.5, v = 1 → i0 = 1, α = 0; j0 = 0, β = ½ → ½·3 + ½·15 = 9.
    EXPECT_EQ(level0(t, 0.5, 0.5, true, kRepeat), 9);
    // (¼, 3/8): u = ¾, v = ¾ → i0 = j0 = 0, α = β = ¼:
    // (¾·¾)·0 + (¼·¾)·3 + (¾·¼)·12 + (¼·¼)·15 = 0.5625 + 2.25 + 0.9375 = 3.75.
    EXPECT_EQ(level0(t, 0.25, 0.375, true, kRepeat), 3.75);
    // At a texel centre only that texel counts, whatever the wrap: (5/6, ¾) is texel (2, 1).
    for (TextureWrap w : {kRepeat, kClamp, kMirror}) EXPECT_NEAR(level0(t, 5.0 / 6, 0.75, true, w), 18, 1e-12);

    // s = −¼, t = ¼: u = −¾ → i0 = −2, α = ¾; v = ½ → j0 = 0, β = 0 (row 0 only).
    //   repeat: −2 → 1, −1 → 2:  ¼·3 + ¾·6 = 5.25
    //   clamp:  −2 → 0, −1 → 0:  0
    //   mirror: −2 → 1, −1 → 0:  ¼·3 + ¾·0 = 0.75
    EXPECT_EQ(level0(t, -0.25, 0.25, true, kRepeat), 5.25);
    EXPECT_EQ(level0(t, -0.25, 0.25, true, kClamp), 0);
    EXPECT_EQ(level0(t, -0.25, 0.25, true, kMirror), 0.75);
    // s = 1/16, t = ¼: u = 3/16 → i0 = −1, α = 11/16 → repeat: (5/16)·T(2,0) + (11/16)·T(0,0)
    // = 1.875; clamp and mirror both read texel 0 twice (within ½ texel of the edge) → 0.
    EXPECT_EQ(level0(t, 0.0625, 0.25, true, kRepeat), 1.875);
    EXPECT_EQ(level0(t, 0.0625, 0.25, true, kClamp), 0);
    EXPECT_EQ(level0(t, 0.0625, 0.25, true, kMirror), 0);

    // Wrap in t, at s = ½ (u = 1.5: column 1 only).
    // t = −¼: v = −½ → j0 = −1, β = 0: repeat → row 1 (15), clamp → row 0 (3), mirror → row 0.
    EXPECT_EQ(level0(t, 0.5, -0.25, true, kRepeat), 15);
    EXPECT_EQ(level0(t, 0.5, -0.25, true, kClamp), 3);
    EXPECT_EQ(level0(t, 0.5, -0.25, true, kMirror), 3);
    // t = −¾: v = −1.5 → j0 = −2: repeat → row 0 (3), clamp → row 0, mirror → row 1 (15).
    EXPECT_EQ(level0(t, 0.5, -0.75, true, kRepeat), 3);
    EXPECT_EQ(level0(t, 0.5, -0.75, true, kClamp), 3);
    EXPECT_EQ(level0(t, 0.5, -0.75, true, kMirror), 15);
    // t = 1.5: v = 3 → j0 = 2, β = ½: repeat rows 0, 1 → 9; clamp rows 1, 1 → 15; mirror: 2 → 1,
    // 3 → 0 → ½·15 + ½·3 = 9.
    EXPECT_EQ(level0(t, 0.5, 1.5, true, kRepeat), 9);
    EXPECT_EQ(level0(t, 0.5, 1.5, true, kClamp), 15);
    EXPECT_EQ(level0(t, 0.5, 1.5, true, kMirror), 9);
}

TEST(TextureFilter, MirroredRepeatOnNegativeCoordinatesOfAFourByFour) {
    // T(i, j) = i + 4j. NEAREST, i = ⌊4s⌋: s in [−¼, 0) is i = −1 → 0, then 1, 2, 3 going left;
    // [−1¼, −1) is i = −5 → 3 (the period 8 is 0 1 2 3 3 2 1 0), down to 0 at [−2, −1¾).
    std::vector<float> v;
    for (int k = 0; k < 16; ++k) v.push_back(float(k));
    const Texture t = grey_texture(4, 4, v);
    const double s[] = {-0.125, -0.375, -0.625, -0.875, -1.125, -1.375, -1.625, -1.875, -2.125};
    const int column[] = {0, 1, 2, 3, 3, 2, 1, 0, 0};
    for (std::size_t k = 0; k < std::size(s); ++k) {
        SCOPED_TRACE(s[k]);
        // in s (t = 1/8: row 0), and in t (s = 1/8: column 0), so row r reads 4r
        EXPECT_EQ(level0(t, s[k], 0.125, false, kMirror), column[k]);
        EXPECT_EQ(level0(t, 0.125, s[k], false, kMirror), 4 * column[k]);
    }
    // LINEAR across the mirror seam at s = 0: u = −¼ → i0 = −1 (→ 0), i1 = 0, α = ¼: texel 0.
    EXPECT_EQ(level0(t, -0.0625, 0.125, true, kMirror), 0);
    // u = −1 (s = −¼) → i0 = −2 (→ 1), α = ½, i1 = −1 (→ 0): ½·1 + ½·0 = 0.5.
    EXPECT_EQ(level0(t, -0.25, 0.125, true, kMirror), 0.5);
    // Both axes negative: (−0.375, −0.625) → column 1, row 2 → 1 + 8 = 9.
    EXPECT_EQ(level0(t, -0.375, -0.625, false, kMirror), 9);
}

TEST(TextureFilter, AllFourChannelsAreFiltered) {
    // Two texels side by side, (1, 0, 0.5, 1) and (0, 1, 0.5, 0); halfway: (½, ½, ½, ½).
    auto t = texture_from_texels(2, 1, {1, 0, 0.5f, 1, 0, 1, 0.5f, 0});
    ASSERT_TRUE(t.ok());
    const Vec4 c = sample_level(t->levels->front(), 0.5, 0.5, true, kClamp, kClamp);
    EXPECT_EQ(c.x, 0.5);
    EXPECT_EQ(c.y, 0.5);
    EXPECT_EQ(c.z, 0.5);
    EXPECT_EQ(c.w, 0.5);
}

TEST(TextureFilter, NonFiniteCoordinatesReadTheFirstTexel) {
    const Texture t = grey_texture(2, 2, {1, 2, 3, 4});
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (bool linear : {false, true}) {
        EXPECT_EQ(level0(t, nan, 0.75, linear, kRepeat), 1);
        EXPECT_EQ(level0(t, 0.75, inf, linear, kMirror), 1);
    }
    // Huge but finite coordinates stay in range (no integer overflow).
    EXPECT_GE(level0(t, 1e300, -1e300, true, kMirror), 1);
}

// ---- the pyramid ----

TEST(Mipmap, LevelSizesFollowGl) {
    // max(1, ⌊w/2^i⌋) × max(1, ⌊h/2^i⌋) down to 1 × 1.
    struct Case {
        int w, h;
        std::vector<std::pair<int, int>> sizes;
    };
    const Case cases[] = {
        {1, 1, {{1, 1}}},
        {4, 4, {{4, 4}, {2, 2}, {1, 1}}},
        {5, 3, {{5, 3}, {2, 1}, {1, 1}}},
        {8, 2, {{8, 2}, {4, 1}, {2, 1}, {1, 1}}},
        {1, 7, {{1, 7}, {1, 3}, {1, 1}}},
        {256, 256, {}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(::testing::Message() << c.w << "x" << c.h);
        const Texture t = grey_texture(c.w, c.h, std::vector<float>(std::size_t(c.w * c.h), 0.5f));
        ASSERT_EQ(int(t.levels->size()), mip_level_count(c.w, c.h));
        if (c.w == 256) {
            EXPECT_EQ(t.levels->size(), 9u);  // 256, 128, ..., 1
            continue;
        }
        ASSERT_EQ(t.levels->size(), c.sizes.size());
        for (std::size_t i = 0; i < c.sizes.size(); ++i) {
            EXPECT_EQ((*t.levels)[i].width, c.sizes[i].first);
            EXPECT_EQ((*t.levels)[i].height, c.sizes[i].second);
            EXPECT_EQ((*t.levels)[i].rgba.size(), std::size_t(4 * c.sizes[i].first * c.sizes[i].second));
        }
    }
}

TEST(Mipmap, FourByFourBoxAverages) {
    // Grey T(i, j) = i + 4j, alpha 1 in columns 0–1 and 0 in columns 2–3.
    //   level 1: the 2×2 blocks' means 2.5 (0 1 4 5), 4.5 (2 3 6 7), 10.5 (8 9 12 13),
    //            12.5 (10 11 14 15); alpha 1, 0, 1, 0;
    //   level 2: the mean 7.5, alpha ½.
    std::vector<float> rgba;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const float g = float(i + 4 * j);
            rgba.insert(rgba.end(), {g, g, g, i < 2 ? 1.0f : 0.0f});
        }
    auto t = texture_from_texels(4, 4, rgba);
    ASSERT_TRUE(t.ok());
    const auto& L = *t->levels;
    ASSERT_EQ(L.size(), 3u);
    const float grey1[] = {2.5f, 4.5f, 10.5f, 12.5f}, alpha1[] = {1, 0, 1, 0};
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(L[1].rgba[std::size_t(4 * k)], grey1[k]) << k;
        EXPECT_EQ(L[1].rgba[std::size_t(4 * k + 2)], grey1[k]) << k;
        EXPECT_EQ(L[1].rgba[std::size_t(4 * k + 3)], alpha1[k]) << k;
    }
    EXPECT_EQ(L[2].rgba[0], 7.5f);
    EXPECT_EQ(L[2].rgba[3], 0.5f);
}

TEST(Mipmap, OddSizesWeighByOverlap) {
    // 5×3 with T(i, j) = 10i + j. Across, 5 → 2: output 0 covers source [0, 2.5) with weights
    // 2/5, 2/5, 1/5 on columns 0, 1, 2; output 1 covers [2.5, 5) with 1/5, 2/5, 2/5 on 2, 3, 4.
    // Down, 3 → 1: ⅓ each. Level 1 (2×1): 10·(2/5 + 2/5) + 1 = 9 and 10·(2/5 + 6/5 + 8/5) + 1 = 33;
    // level 2: (9 + 33)/2 = 21 = 10·2 + 1, the mean of level 0.
    std::vector<float> v;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 5; ++i) v.push_back(float(10 * i + j));
    const Texture t = grey_texture(5, 3, v);
    const auto& L = *t.levels;
    ASSERT_EQ(L.size(), 3u);
    EXPECT_NEAR(L[1].rgba[0], 9, 1e-5);
    EXPECT_NEAR(L[1].rgba[4], 33, 1e-5);
    EXPECT_NEAR(L[1].rgba[3], 1, 1e-6);  // alpha stays 1
    EXPECT_NEAR(L[2].rgba[0], 21, 1e-5);

    // 3×3 → 1×1 is the mean (every weight ⅓·⅓).
    const Texture u = grey_texture(3, 3, {1, 2, 3, 4, 5, 6, 7, 8, 9});
    ASSERT_EQ(u.levels->size(), 2u);
    EXPECT_NEAR((*u.levels)[1].rgba[0], 5, 1e-6);
}

TEST(Mipmap, EveryLevelKeepsTheMeanAtAnySize) {
    // The area-weighted box keeps the mean exactly (up to float rounding); a 2 × 2 box that drops
    // the last column of an odd size does not, which shows this check can fail.
    for (int w : {1, 2, 3, 5, 6, 7, 9, 16, 17}) {
        for (int h : {1, 3, 4, 11}) {
            std::vector<float> v;
            double sum = 0;
            for (int k = 0; k < w * h; ++k) {
                v.push_back(float((k * 37 % 101) / 100.0));
                sum += v.back();
            }
            const double mean = sum / (w * h);
            const Texture t = grey_texture(w, h, v);
            for (const TextureLevel& l : *t.levels) {
                double s = 0;
                for (std::size_t k = 0; k < l.rgba.size(); k += 4) s += l.rgba[k];
                EXPECT_NEAR(s / (l.width * l.height), mean, 1e-5) << w << "x" << h << " level " << l.width << "x" << l.height;
            }
        }
    }
    // A 3 × 1 row (1, 2, 9), mean 4: the area-weighted level 1 is 4; the naive box keeps ⌊3/2⌋
    // = 1 texel of (1 + 2)/2 = 1.5 and fails the mean check above by 2.5.
    const std::vector<float> row = {1, 2, 9};
    const Texture t = grey_texture(3, 1, row);
    EXPECT_NEAR((*t.levels)[1].rgba[0], 4, 1e-6);
    const double naive = (row[0] + row[1]) / 2.0;
    EXPECT_GT(std::abs(naive - 4), 1e-5);
}

// ---- level of detail ----

TEST(TextureLod, FromHandComputedDerivatives) {
    const double n = 256;
    // A 256 × 256 texture minified by 4: one pixel steps 4 texels in u (x) and in v (y).
    EXPECT_EQ(texture_lod(4 / n, 0, 0, 4 / n, 256, 256), 2);
    // Magnified by 2: half a texel per pixel.
    EXPECT_EQ(texture_lod(0.5 / n, 0, 0, 0.5 / n, 256, 256), -1);
    // Anisotropic footprint: ρ is the larger of 2 and 8 → λ = 3.
    EXPECT_EQ(texture_lod(2 / n, 0, 0, 8 / n, 256, 256), 3);
    // Rotated: ∂(u, v)/∂x = (3, 4), ∂(u, v)/∂y = (−4, 3): both of length 5.
    EXPECT_DOUBLE_EQ(texture_lod(3 / n, 4 / n, -4 / n, 3 / n, 256, 256), std::log2(5.0));
    // Non-square 64 × 16: t scales by the height; ∂t/∂x = 2/16 → ∂v/∂x = 2 → λ = 1.
    EXPECT_EQ(texture_lod(0, 2.0 / 16, 1.0 / 64, 0, 64, 16), 1);
    // No change across the pixel: λ = −∞, which magnifies.
    EXPECT_EQ(texture_lod(0, 0, 0, 0, 256, 256), -std::numeric_limits<double>::infinity());
}

TEST(TextureLod, SwitchPointC) {
    // c = 0.5 only for mag LINEAR with NEAREST_MIPMAP_NEAREST or NEAREST_MIPMAP_LINEAR.
    for (MinFilter min : {MinFilter::nearest, MinFilter::linear, MinFilter::nearest_mipmap_nearest,
                          MinFilter::linear_mipmap_nearest, MinFilter::nearest_mipmap_linear,
                          MinFilter::linear_mipmap_linear}) {
        const bool half = min == MinFilter::nearest_mipmap_nearest || min == MinFilter::nearest_mipmap_linear;
        EXPECT_EQ(magnification_threshold(sampler(min, MagFilter::linear)), half ? 0.5 : 0.0) << int(min);
        EXPECT_EQ(magnification_threshold(sampler(min, MagFilter::nearest)), 0.0) << int(min);
    }
}

TEST(TextureLod, LevelChoiceAtTheSwitchPoints) {
    const int levels = 4;  // q = 3, e.g. 8 × 8
    const double eps = 1e-9;
    auto choose = [&](double lambda, MinFilter min, MagFilter mag) {
        return choose_mip_levels(lambda, sampler(min, mag), levels);
    };
    using MF = MinFilter;
    // c = 0.5 (mag LINEAR, NEAREST_MIPMAP_NEAREST): λ = ½ still magnifies (LINEAR on level 0);
    // just above, d = ⌈λ + ½⌉ − 1 = 1, NEAREST.
    MipChoice c = choose(0.5, MF::nearest_mipmap_nearest, MagFilter::linear);
    EXPECT_TRUE(c.magnified);
    EXPECT_TRUE(c.linear);
    EXPECT_EQ(c.level1, 0);
    c = choose(0.5 + eps, MF::nearest_mipmap_nearest, MagFilter::linear);
    EXPECT_FALSE(c.magnified);
    EXPECT_FALSE(c.linear);
    EXPECT_EQ(c.level1, 1);
    // c = 0 (mag NEAREST): λ = 0 magnifies; (0, ½] is minified on level 0; above ½ level 1.
    EXPECT_TRUE(choose(0, MF::nearest_mipmap_nearest, MagFilter::nearest).magnified);
    c = choose(eps, MF::nearest_mipmap_nearest, MagFilter::nearest);
    EXPECT_FALSE(c.magnified);
    EXPECT_EQ(c.level1, 0);
    EXPECT_EQ(choose(0.5, MF::nearest_mipmap_nearest, MagFilter::nearest).level1, 0);
    EXPECT_EQ(choose(0.5 + eps, MF::nearest_mipmap_nearest, MagFilter::nearest).level1, 1);
    // LINEAR_MIPMAP_NEAREST with mag LINEAR has c = 0: λ = 0.3 is minified on level 0, LINEAR.
    c = choose(0.3, MF::linear_mipmap_nearest, MagFilter::linear);
    EXPECT_FALSE(c.magnified);
    EXPECT_TRUE(c.linear);
    EXPECT_EQ(c.level1, 0);
    // d steps at every λ = k + ½, and stops at q.
    EXPECT_EQ(choose(1.5, MF::linear_mipmap_nearest, MagFilter::linear).level1, 1);
    EXPECT_EQ(choose(1.5 + eps, MF::linear_mipmap_nearest, MagFilter::linear).level1, 2);
    EXPECT_EQ(choose(3.5, MF::linear_mipmap_nearest, MagFilter::linear).level1, 3);
    EXPECT_EQ(choose(3.6, MF::linear_mipmap_nearest, MagFilter::linear).level1, 3);
    EXPECT_EQ(choose(1e300, MF::linear_mipmap_nearest, MagFilter::linear).level1, 3);
    // *_MIPMAP_LINEAR: ⌊λ⌋ and ⌊λ⌋ + 1 with weight frac λ, both q from λ = q on.
    c = choose(1.5, MF::linear_mipmap_linear, MagFilter::linear);
    EXPECT_EQ(c.level1, 1);
    EXPECT_EQ(c.level2, 2);
    EXPECT_EQ(c.blend, 0.5);
    c = choose(2.75, MF::linear_mipmap_linear, MagFilter::linear);
    EXPECT_EQ(c.level1, 2);
    EXPECT_EQ(c.level2, 3);
    EXPECT_EQ(c.blend, 0.75);
    for (double lambda : {3.0, 7.25, std::numeric_limits<double>::infinity()}) {
        c = choose(lambda, MF::linear_mipmap_linear, MagFilter::linear);
        EXPECT_EQ(c.level1, 3);
        EXPECT_EQ(c.level2, 3);
    }
    // NEAREST_MIPMAP_LINEAR with mag LINEAR: c = ½, so λ = 0.75 blends levels 0 and 1 by ¾.
    EXPECT_TRUE(choose(0.5, MF::nearest_mipmap_linear, MagFilter::linear).magnified);
    c = choose(0.75, MF::nearest_mipmap_linear, MagFilter::linear);
    EXPECT_FALSE(c.magnified);
    EXPECT_FALSE(c.linear);
    EXPECT_EQ(c.level1, 0);
    EXPECT_EQ(c.level2, 1);
    EXPECT_EQ(c.blend, 0.75);
    // NEAREST / LINEAR minification never leave level 0; NaN magnifies.
    EXPECT_EQ(choose(5, MF::linear, MagFilter::linear).level1, 0);
    EXPECT_TRUE(choose(std::nan(""), MF::linear_mipmap_linear, MagFilter::linear).magnified);
}

// Levels built by hand, each one constant: 8 × 8 = 10, 4 × 4 = 20, 2 × 2 = 30, 1 × 1 = 40.
Texture constant_levels() {
    Texture t;
    t.kind = TextureKind::image;
    t.width = t.height = 8;
    auto levels = std::make_shared<std::vector<TextureLevel>>();
    for (int k = 0, n = 8; n >= 1; ++k, n /= 2) {
        TextureLevel l;
        l.width = l.height = n;
        const float g = float(10 * (k + 1));
        for (int p = 0; p < n * n; ++p) l.rgba.insert(l.rgba.end(), {g, g, g, 1.0f});
        levels->push_back(std::move(l));
    }
    t.levels = std::move(levels);
    return t;
}

TEST(TextureLod, TrilinearBlendsNeighbouringLevels) {
    // At (3/8, 5/8) every level's α and β are dyadic (u = 3, 1.5, 0.75, 0.375), so the
    // bilinear weights of a constant level sum to 1 exactly.
    const Texture t = constant_levels();
    const SamplerState tri = sampler(MinFilter::linear_mipmap_linear, MagFilter::linear);
    EXPECT_EQ(sample_rgba(t, 0.375, 0.625, 1.5, tri).x, 25);       // halfway between 20 and 30
    EXPECT_EQ(sample_rgba(t, 0.375, 0.625, 1.25, tri).x, 22.5);    // ¾·20 + ¼·30
    EXPECT_EQ(sample_rgba(t, 0.375, 0.625, 1.0, tri).x, 20);
    EXPECT_EQ(sample_rgba(t, 0.375, 0.625, 9.0, tri).x, 40);       // clamped to the last level
    EXPECT_EQ(sample_rgba(t, 0.375, 0.625, -2.0, tri).x, 10);      // magnified: level 0
    EXPECT_EQ(sample_rgba(t, 0.375, 0.625, 1.5, tri).w, 1);
    const SamplerState nmn = sampler(MinFilter::nearest_mipmap_nearest, MagFilter::nearest);
    EXPECT_EQ(sample_rgba(t, 0.375, 0.625, 1.49, nmn).x, 20);
    EXPECT_EQ(sample_rgba(t, 0.375, 0.625, 1.51, nmn).x, 30);
}

TEST(TextureLod, MagnificationSwitchSeenInTheSamples) {
    // 2 × 2 (1 2 / 3 4, row 0 first) at (½, ¼): LINEAR gives ½·1 + ½·2 = 1.5 (u = 1, v = ½ so
    // α = ½, β = 0); NEAREST texel (1, 0) = 2; level 1 is the mean 2.5.
    const Texture t = grey_texture(2, 2, {1, 2, 3, 4});
    const SamplerState lin_mag = sampler(MinFilter::nearest_mipmap_nearest, MagFilter::linear);
    const SamplerState near_mag = sampler(MinFilter::nearest_mipmap_nearest, MagFilter::nearest);
    EXPECT_EQ(sample_rgba(t, 0.5, 0.25, 0.5, lin_mag).x, 1.5);   // c = ½: magnified, LINEAR
    EXPECT_EQ(sample_rgba(t, 0.5, 0.25, 0.5, near_mag).x, 2);    // c = 0: minified, d = 0
    EXPECT_EQ(sample_rgba(t, 0.5, 0.25, 0.51, lin_mag).x, 2.5);  // d = 1
}

// ---- the renderers' entry points ----

TEST(TextureSample, TheRayTracerReadsLevelZeroWithTheSceneFilter) {
    Texture t = constant_levels();
    t.sampler = sampler(MinFilter::linear_mipmap_linear, MagFilter::linear);
    EXPECT_EQ(sample_image(t, 0.375, 0.625).x, 10);
    // uv_scale multiplies the surface parameters: 2 × 2 texture, u = 0.375·2 = 0.75 → column 1.
    Texture g = grey_texture(2, 2, {1, 2, 3, 4});
    g.sampler = sampler(MinFilter::nearest, MagFilter::nearest);
    g.uv_scale = 2;
    EXPECT_EQ(sample_texture(g, Vec3{}, 0.375, 0.125).x, 2);
    EXPECT_EQ(sample_texture_rgba(g, Vec3{}, 0.375, 0.125).w, 1);
    // A checker is opaque.
    Texture c;
    c.color_a = Vec3(0.25);
    EXPECT_EQ(sample_texture_rgba(c, Vec3(0.5), 0, 0).w, 1);
    EXPECT_EQ(sample_texture(c, Vec3(0.5), 0, 0).x, 0.25);
}

TEST(TextureSample, TexelsNeedAMatchingSize) {
    EXPECT_FALSE(texture_from_texels(0, 2, {}).ok());
    EXPECT_EQ(texture_from_texels(2, 2, std::vector<float>(15)).error().kind, ErrorKind::size_mismatch);
    EXPECT_EQ(sample_rgba(Texture{}, 0.5, 0.5, 0, SamplerState{}).w, 1);  // no image: opaque black
}

}  // namespace
}  // namespace imgtool::render
