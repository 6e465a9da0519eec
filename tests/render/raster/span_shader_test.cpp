// The span shader (render/raster/detail/span_shader.hpp): its two builds agree bit for bit, its
// single-precision lookup agrees with the double-precision one of render/scene/texture.hpp, the
// mip level comes from hand-computed derivatives, and a textured, blended scene is the same
// picture with the vector and the scalar kernels.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "render/raster/context.hpp"
#include "render/raster/detail/span_shader.hpp"
#include "render/raster/simd.hpp"
#include "render/scene/mipmap.hpp"
#include "render/scene/texture.hpp"

namespace imgtool::render::raster {
namespace {

using detail::SamplerView;

bool have_avx2() { return detected_simd() == SimdLevel::avx2; }

// A w × h texture of random texels with its pyramid.
Texture random_texture(int w, int h, std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0, 1);
    std::vector<float> rgba(std::size_t(w) * h * 4);
    for (float& x : rgba) x = u(rng);
    auto t = texture_from_texels(w, h, std::move(rgba));
    EXPECT_TRUE(t.ok());
    return *t;
}

// A texture whose level i is the solid colour (i, 0, 0, 1): what a lookup returns names its level.
Texture level_coded_texture(int w, int h) {
    auto t = texture_from_texels(w, h, std::vector<float>(std::size_t(w) * h * 4, 0.0f));
    EXPECT_TRUE(t.ok());
    auto levels = std::make_shared<std::vector<TextureLevel>>(*t->levels);
    for (std::size_t i = 0; i < levels->size(); ++i)
        for (std::size_t k = 0; k < (*levels)[i].rgba.size(); k += 4) {
            (*levels)[i].rgba[k] = float(i);
            (*levels)[i].rgba[k + 3] = 1;
        }
    t->levels = levels;
    return *t;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

constexpr MinFilter kMinFilters[] = {MinFilter::nearest, MinFilter::linear, MinFilter::nearest_mipmap_nearest,
                                     MinFilter::linear_mipmap_nearest, MinFilter::nearest_mipmap_linear,
                                     MinFilter::linear_mipmap_linear};
constexpr TextureWrap kWraps[] = {TextureWrap::repeat, TextureWrap::clamp_to_edge, TextureWrap::mirrored_repeat};

// Coordinates and derivatives from ordinary to hostile: huge, infinite, NaN, zero.
float hostile(std::mt19937& rng, float scale) {
    const float inf = std::numeric_limits<float>::infinity();
    switch (rng() % 16) {
        case 0: return std::numeric_limits<float>::quiet_NaN();
        case 1: return inf;
        case 2: return -inf;
        case 3: return 1e30f;
        case 4: return 0.0f;
        case 5: return -3e9f;
        default: return std::uniform_real_distribution<float>(-scale, scale)(rng);
    }
}

TEST(SpanShader, BothBuildsSampleTheSameBits) {
    if (!have_avx2()) GTEST_SKIP() << "this CPU has no AVX2";
    std::mt19937 rng(11);
    for (int size : {1, 7, 64, 100}) {
        const Texture tex = random_texture(size, size == 100 ? 36 : size, rng);
        for (MinFilter min : kMinFilters)
            for (MagFilter mag : {MagFilter::nearest, MagFilter::linear})
                for (TextureWrap ws : kWraps)
                    for (TextureWrap wt : kWraps) {
                        const SamplerView v = detail::make_sampler_view(tex, {min, mag, ws, wt});
                        ASSERT_TRUE(v.usable);
                        const int n = 37;  // not a multiple of 8: the tail lanes too
                        std::vector<float> s(n), t(n), d(4 * n);
                        for (int k = 0; k < n; ++k) {
                            s[k] = hostile(rng, 3);
                            t[k] = hostile(rng, 3);
                            for (int j = 0; j < 4; ++j) d[4 * k + j] = hostile(rng, 0.2f);
                        }
                        std::vector<float> a(4 * n), b(4 * n);
                        detail::span_portable::sample_texture_span(v, n, s.data(), t.data(), d.data(), a.data());
                        detail::span_avx2::sample_texture_span(v, n, s.data(), t.data(), d.data(), b.data());
                        ASSERT_TRUE(same_bits(a, b)) << "size " << size << " min " << int(min) << " mag " << int(mag);
                        for (float x : a) ASSERT_TRUE(std::isfinite(x));  // texels of the image only
                    }
    }
}

TEST(SpanShader, AgreesWithTheDoublePrecisionLookup) {
    // Away from level boundaries the two lookups read the same texels with the same weights
    // up to single-precision rounding.
    std::mt19937 rng(5);
    const Texture tex = random_texture(64, 32, rng);
    std::uniform_real_distribution<float> coord(-2, 2), deriv(-0.05f, 0.05f);
    int compared = 0;
    for (MinFilter min : kMinFilters)
        for (TextureWrap w : kWraps) {
            const SamplerState sampler{min, MagFilter::linear, w, w};
            const SamplerView v = detail::make_sampler_view(tex, sampler);
            for (int i = 0; i < 400; ++i) {
                const float s = coord(rng), t = coord(rng);
                const float d[4] = {deriv(rng), deriv(rng), deriv(rng), deriv(rng)};
                const double lambda = texture_lod(d[0], d[1], d[2], d[3], tex.width, tex.height);
                // skip λ near the decision points (0, ½, integers + ½, integers) of the level choice
                const double frac = lambda - std::floor(lambda);
                if (std::isfinite(lambda) && (std::fabs(frac) < 1e-3 || std::fabs(frac - 0.5) < 1e-3 || frac > 1 - 1e-3))
                    continue;
                float ours[4];
                detail::sample_texture_span(v, 1, &s, &t, d, ours, false);
                const Vec4 ref = sample_rgba(tex, s, t, lambda, sampler);
                EXPECT_NEAR(ours[0], ref.x, 2e-4) << "min " << int(min) << " s " << s << " t " << t;
                EXPECT_NEAR(ours[1], ref.y, 2e-4);
                EXPECT_NEAR(ours[2], ref.z, 2e-4);
                EXPECT_NEAR(ours[3], ref.w, 2e-4);
                ++compared;
            }
        }
    EXPECT_GT(compared, 6000);
}

TEST(SpanShader, MipLevelFromHandComputedDerivatives) {
    // 256 × 256: ∂s/∂x = k/256 (one axis) gives ρ = k texels per pixel, λ = log2 k.
    const Texture tex = level_coded_texture(256, 256);
    struct Case {
        float texels_per_pixel;
        MinFilter filter;
        float level;  // expected red = level read (or blend of two)
    };
    const Case cases[] = {
        {0.5f, MinFilter::nearest_mipmap_nearest, 0},      // λ = −1: magnified, level 0
        {1.0f, MinFilter::nearest_mipmap_nearest, 0},      // λ = 0 ≤ c: magnified
        {2.0f, MinFilter::nearest_mipmap_nearest, 1},      // λ = 1: ⌈1.5⌉ − 1 = 1
        {2.9f, MinFilter::nearest_mipmap_nearest, 2},      // λ = 1.536: ⌈2.036⌉ − 1 = 2
        {16.0f, MinFilter::nearest_mipmap_nearest, 4},     // λ = 4
        {1e6f, MinFilter::nearest_mipmap_nearest, 8},      // beyond the pyramid: q = 8 (1 × 1)
        {4.0f, MinFilter::linear_mipmap_linear, 2},        // λ = 2 exactly: level 2, weight 0 on 3
        {5.656854f, MinFilter::linear_mipmap_linear, 2.5f},  // λ = 2.5: halfway between 2 and 3
        {8.0f, MinFilter::linear, 0},                       // no mip-maps: level 0 whatever λ
    };
    for (Case c : cases) {
        const float expected = c.level;
        const SamplerView v = detail::make_sampler_view(tex, {c.filter, MagFilter::linear, TextureWrap::repeat,
                                                              TextureWrap::repeat});
        const float s = 0.3f, t = 0.6f;
        for (int axis = 0; axis < 2; ++axis) {
            float d[4] = {0, 0, 0, 0};
            d[axis == 0 ? 0 : 3] = c.texels_per_pixel / 256;  // ∂s/∂x, or ∂t/∂y
            float out[4];
            detail::sample_texture_span(v, 1, &s, &t, d, out, false);
            EXPECT_NEAR(out[0], expected, 1e-4) << c.texels_per_pixel << " texels/pixel, filter " << int(c.filter);
        }
    }
}

TEST(SpanShader, StressNonFiniteCoordinatesReadTexelZero) {
    std::mt19937 rng(3);
    const Texture tex = random_texture(8, 8, rng);
    const SamplerView v = detail::make_sampler_view(tex, {MinFilter::linear, MagFilter::linear, TextureWrap::repeat,
                                                          TextureWrap::repeat});
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float s[2] = {nan, 0.5f}, t[2] = {0.5f, std::numeric_limits<float>::infinity()};
    const float d[8] = {0.01f, 0, 0, 0.01f, 0.01f, 0, 0, 0.01f};
    float out[8];
    detail::sample_texture_span(v, 2, s, t, d, out, false);
    const float* texel0 = (*tex.levels)[0].rgba.data();
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(out[k], texel0[k]);
        EXPECT_EQ(out[4 + k], texel0[k]);
    }
}

// EXT_texture_filter_anisotropic: a floor seen at a grazing angle (footprints long in t, short in
// s). Trilinear blurs it (λ from the long axis); K lookups along the long axis keep the detail.
// Reference: the same floor sampled at 8 × 8 points per pixel from level 0 and averaged (a box
// filter over the pixel); anisotropic filtering must come closer to it than isotropic.
Image floor_picture(int anisotropy, int supersample) {
    const int W = 96, H = 64, S = supersample;
    Context gl(W * S, H * S);
    const int T = 64;
    std::vector<float> texels(std::size_t(T) * T * 4);
    for (int j = 0; j < T; ++j)
        for (int i = 0; i < T; ++i) {
            const float v = ((i / 2 + j / 2) % 2) ? 0.9f : 0.1f;  // 2 × 2-texel checks
            float* p = &texels[(std::size_t(j) * T + i) * 4];
            p[0] = v; p[1] = 0.5f * v; p[2] = 1 - v; p[3] = 1;
        }
    const unsigned tex = gl.gen_texture();
    gl.bind_texture(tex);
    gl.tex_image_2d(T, T, texels.data());
    gl.tex_filter(S > 1 ? MinFilter::linear : MinFilter::linear_mipmap_linear, MagFilter::linear);
    gl.tex_anisotropy(anisotropy);
    gl.tex_env(TexEnvMode::replace);
    gl.enable(Capability::texture_2d);
    gl.matrix_mode(MatrixMode::projection);
    gl.perspective(50, double(W) / H, 0.1, 100);
    gl.matrix_mode(MatrixMode::modelview);
    gl.look_at({0, 0.6, 0}, {0, 0, -8}, {0, 1, 0});
    gl.begin(Primitive::quads);
    gl.texcoord(0, 0); gl.vertex(-3, 0, -0.5f);
    gl.texcoord(2, 0); gl.vertex(3, 0, -0.5f);
    gl.texcoord(2, 12); gl.vertex(3, 0, -40);
    gl.texcoord(0, 12); gl.vertex(-3, 0, -40);
    gl.end();
    Image big = gl.read_back_rgba();
    if (S == 1) return big;
    auto small = Image::create(W, H, 4, SampleType::float32);
    EXPECT_TRUE(small.ok());
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int c = 0; c < 4; ++c) {
                double sum = 0;
                for (int j = 0; j < S; ++j)
                    for (int i = 0; i < S; ++i) sum += big.row_as<float>(y * S + j)[4 * (x * S + i) + c];
                small->row_as<float>(y)[4 * x + c] = float(sum / (S * S));
            }
    return std::move(*small);
}

double rms(const Image& a, const Image& b) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width() * 4; ++x) {
            const double d = double(a.row_as<float>(y)[x]) - b.row_as<float>(y)[x];
            sum += d * d;
            ++n;
        }
    return std::sqrt(sum / n);
}

TEST(SpanShader, AnisotropicFilteringComesCloserToTheSupersampledFloor) {
    const Image reference = floor_picture(1, 8);
    const Image iso = floor_picture(1, 1), aniso = floor_picture(8, 1);
    const double e_iso = rms(iso, reference), e_aniso = rms(aniso, reference);
    EXPECT_LT(e_aniso, 0.8 * e_iso) << "isotropic " << e_iso << ", 8× anisotropic " << e_aniso;
    EXPECT_GT(e_iso - e_aniso, 0.002);
    // One lookup (ratio 1, or max 1) is the isotropic lookup bit for bit.
    std::mt19937 rng(2);
    const Texture tex = random_texture(32, 32, rng);
    SamplerState st{MinFilter::linear_mipmap_linear, MagFilter::linear, TextureWrap::repeat, TextureWrap::repeat};
    const SamplerView iso_view = detail::make_sampler_view(tex, st);
    st.max_anisotropy = 4;
    const SamplerView aniso_view = detail::make_sampler_view(tex, st);
    const float s = 0.3f, t = 0.7f, d[4] = {0.1f, 0, 0, 0.1f};  // a round footprint
    float a[4], b[4];
    detail::sample_texture_span(iso_view, 1, &s, &t, d, a, false);
    detail::sample_texture_span(aniso_view, 1, &s, &t, d, b, false);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(a[k], b[k]);
    Context gl(4, 4);
    gl.tex_anisotropy(0);
    EXPECT_EQ(gl.get_error(), GlError::invalid_value);
    gl.tex_anisotropy(17);
    EXPECT_EQ(gl.get_error(), GlError::invalid_value);
}

// A span of fragments through both builds of shade_span, under every texture function and write
// mode, and fragment by fragment (no pairs, no blocks of eight).
TEST(SpanShader, BothBuildsShadeAndBlendTheSameBits) {
    if (!have_avx2()) GTEST_SKIP() << "this CPU has no AVX2";
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u(0, 1), any(-2, 2);
    const Texture tex = random_texture(32, 16, rng);
    const SamplerView view = detail::make_sampler_view(tex, {MinFilter::linear_mipmap_linear, MagFilter::linear,
                                                             TextureWrap::mirrored_repeat, TextureWrap::repeat});
    const BlendFactor factors[] = {BlendFactor::zero, BlendFactor::one, BlendFactor::src_color,
                                   BlendFactor::one_minus_dst_color, BlendFactor::src_alpha,
                                   BlendFactor::one_minus_src_alpha, BlendFactor::dst_alpha,
                                   BlendFactor::constant_color, BlendFactor::src_alpha_saturate};
    const int n = 45;
    for (int trial = 0; trial < 200; ++trial) {
        detail::VaryingSetup vs;
        const int count = 4 + 3 + 3;  // primary, secondary, texcoord (s, t, q)
        std::vector<float> v0(count), v1(count), v2(count);
        for (int k = 0; k < count; ++k) {
            v0[k] = any(rng);
            v1[k] = any(rng);
            v2[k] = any(rng);
        }
        const bool projective = trial % 5 == 1;
        for (std::vector<float>* v : {&v0, &v1, &v2}) (*v)[9] = projective ? 0.5f + 2 * u(rng) : 1.0f;
        detail::setup_varyings(v0.data(), v1.data(), v2.data(), count, vs);
        detail::SpanShadeSetup su;
        su.vs = &vs;
        su.iw[0] = 0.5f + u(rng);
        su.iw[1] = 0.5f + u(rng);
        su.iw[2] = 0.5f + u(rng);
        su.primary = 0;
        su.secondary = trial % 3 == 0 ? -1 : 4;
        su.texcoord = 7;
        su.projective = projective;
        su.clamp = trial % 5 != 0;
        if (trial % 4 == 1) su.flat_primary = v2.data();
        if (trial % 2 == 0) {
            su.tex = &view;
            su.grad = {true, {any(rng) * 0.1f, any(rng) * 0.1f}, {any(rng) * 0.1f, any(rng) * 0.1f},
                       {any(rng) * 0.01f, any(rng) * 0.01f}};
            su.env = TexEnvMode(trial / 2 % 4);
            for (float& c : su.env_color) c = u(rng);
        }
        std::vector<float> l1(n), l2(n);
        for (int k = 0; k < n; ++k) {
            l1[k] = u(rng);
            l2[k] = u(rng) * (1 - l1[k]);
        }
        std::vector<float> a(4 * n), b(4 * n);
        if (trial % 3 == 2) {  // straight into a colour row, blended
            detail::SpanWrite w;
            w.blend = trial % 7 != 0;
            w.src = factors[rng() % std::size(factors)];
            w.dst = factors[rng() % std::size(factors)];
            if (trial % 4 == 0) {  // the blend functions with their own code path
                w.src = BlendFactor::src_alpha;
                w.dst = BlendFactor::one_minus_src_alpha;
            } else if (trial % 4 == 1) {
                w.src = w.dst = BlendFactor::one;
            }
            if (trial % 11 == 0) w.mask[1] = false;
            for (float& c : w.constant) c = u(rng);
            std::vector<std::uint32_t> hits(n);
            for (int k = 0; k < n; ++k) hits[k] = std::uint32_t(k + k / 5);  // runs of neighbours and gaps
            std::vector<float> row(4 * 2 * n + 8);
            for (float& x : row) x = u(rng);
            std::vector<float> ra = row, rb = row;
            w.hits = hits.data();
            w.row = ra.data();
            su.write = &w;
            detail::span_portable::shade_span(su, n, l1.data(), l2.data(), a.data());
            w.row = rb.data();
            detail::span_avx2::shade_span(su, n, l1.data(), l2.data(), b.data());
            ASSERT_TRUE(same_bits(ra, rb)) << "trial " << trial;
            // Fragment by fragment (no pairs, no blocks): the same bits.
            std::vector<float> rc = row;
            w.row = rc.data();
            for (int k = 0; k < n; ++k) {
                w.hits = hits.data() + k;
                detail::span_portable::shade_span(su, 1, l1.data() + k, l2.data() + k, a.data());
            }
            ASSERT_TRUE(same_bits(ra, rc)) << "trial " << trial;
            if (!w.blend) {
                ASSERT_FALSE(same_bits(ra, row)) << "trial " << trial;  // it wrote
            }
        } else {
            detail::span_portable::shade_span(su, n, l1.data(), l2.data(), a.data());
            detail::span_avx2::shade_span(su, n, l1.data(), l2.data(), b.data());
            ASSERT_TRUE(same_bits(a, b)) << "trial " << trial;
            std::vector<float> c(4 * n);
            for (int k = 0; k < n; ++k)
                detail::span_avx2::shade_span(su, 1, l1.data() + k, l2.data() + k, c.data() + 4 * k);
            ASSERT_TRUE(same_bits(a, c)) << "trial " << trial;
        }
    }
}

// A perspective, textured, blended picture: the vector and the scalar kernels, one and two threads.
Image textured_scene(ContextOptions o, MinFilter filter, TexEnvMode env) {
    Context gl(96, 72, o);
    std::mt19937 rng(9);
    const int W = 48, H = 40;
    std::vector<float> texels(std::size_t(W) * H * 4);
    for (float& x : texels) x = std::uniform_real_distribution<float>(0, 1)(rng);
    const unsigned tex = gl.gen_texture();
    gl.bind_texture(tex);
    gl.tex_image_2d(W, H, texels.data());
    gl.tex_filter(filter, MagFilter::linear);
    gl.tex_wrap(TextureWrap::repeat, TextureWrap::mirrored_repeat);
    gl.tex_env(env);
    gl.tex_env_color({0.2f, 0.7f, 0.4f, 1});
    gl.enable(Capability::texture_2d);
    gl.enable(Capability::depth_test);
    gl.matrix_mode(MatrixMode::projection);
    gl.perspective(60, 96.0 / 72, 0.1, 50);
    gl.matrix_mode(MatrixMode::modelview);
    gl.look_at({0, 1, 2}, {0, 0, -6}, {0, 1, 0});
    // a receding floor (minified far away, magnified near) and a translucent quad over it
    gl.begin(Primitive::quads);
    gl.color(1, 0.9f, 0.8f, 1);
    gl.texcoord(0, 0); gl.vertex(-4, 0, 1);
    gl.color(0.5f, 1, 0.8f, 1);
    gl.texcoord(6, 0); gl.vertex(4, 0, 1);
    gl.texcoord(6, 20); gl.vertex(4, 0, -30);
    gl.color(1, 0.4f, 1, 1);
    gl.texcoord(0, 20); gl.vertex(-4, 0, -30);
    gl.end();
    gl.enable(Capability::blend);
    gl.blend_func(BlendFactor::src_alpha, BlendFactor::one_minus_src_alpha);
    gl.shading(Shading::flat);
    gl.begin(Primitive::triangles);
    gl.color(0.3f, 0.6f, 1, 0.5f);
    gl.texcoord(0, 0); gl.vertex(-1, 0.2f, -2);
    gl.texcoord(1, 0); gl.vertex(1.5f, 0.5f, -3);
    gl.texcoord(0.5f, 1.5f); gl.vertex(0, 1.8f, -2.5f);
    // projective texture coordinates (q ≠ 1, divided per fragment)
    gl.texcoord(0, 0, 0, 1); gl.vertex(-2, 0.1f, -4);
    gl.texcoord(2, 0, 0, 2); gl.vertex(-0.5f, 0.1f, -4);
    gl.texcoord(0.3f, 1.2f, 0, 0.5f); gl.vertex(-1.2f, 1.5f, -4);
    gl.end();
    return gl.read_back_rgba();
}

TEST(SpanShader, TexturedPictureIsTheSameWithEveryKernelAndThreadCount) {
    for (MinFilter f : {MinFilter::linear, MinFilter::nearest_mipmap_nearest, MinFilter::linear_mipmap_linear})
        for (TexEnvMode env : {TexEnvMode::modulate, TexEnvMode::decal, TexEnvMode::blend}) {
            ContextOptions o;
            o.simd = false;
            o.threads = 1;
            const Image scalar = textured_scene(o, f, env);
            o.simd = true;
            o.threads = 2;
            const Image vec = textured_scene(o, f, env);
            ASSERT_EQ(scalar.width(), vec.width());
            ASSERT_EQ(scalar.height(), vec.height());
            bool same = true, textured = false;
            for (int y = 0; y < scalar.height(); ++y) {
                const float* a = scalar.row_as<float>(y);
                const float* b = vec.row_as<float>(y);
                same = same && std::memcmp(a, b, std::size_t(scalar.width()) * 16) == 0;
                for (int x = 1; x < scalar.width(); ++x) textured = textured || a[4 * x] != a[4 * x - 4];
            }
            EXPECT_TRUE(same) << "filter " << int(f) << " env " << int(env);
            EXPECT_TRUE(textured);
        }
}

}  // namespace
}  // namespace imgtool::render::raster
