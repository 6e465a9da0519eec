// Texturing (issue 14) against Mesa's OpenGL (OSMesa, llvmpipe): the same textured geometry drawn
// by raster::Context and by OsMesaGl (apps/bench/osmesa_reference.hpp), the images compared. The
// GL 2.1 sections are §3.8.7 (wrap modes), §3.8.8 (texel selection, λ, mip-mapping), §3.8.9 (the
// magnification switch), §3.8.13 with table 3.22 (texture functions), §2.11.4 (texgen) and
// §2.11.2 (the texture matrix). Skipped without OSMesa (GlCompare).
//
// Why the tolerances can be tight: the reference uploads GL_RGBA floats into GL_RGBA8, so Mesa
// samples 8-bit texels; every texel here is k/255, which RGBA8 holds exactly and our float
// texture holds as the same value, so both sides read the same texels. What remains:
//   NEAREST      the texel itself, k/255 on both sides: 1e-5 (float rounding; measured 0); pixel
//                centres are kept ≥ 0.03 pixel away from texel boundaries, so no texel choice can
//                flip by float rounding of the interpolated coordinate.
//   LINEAR       llvmpipe filters 8-bit texels with 8-bit fixed-point weights (coordinates with
//                8 fraction bits) and rounds the filtered texel back to 8 bits: ≤ ~1.5/255
//                (measured ≤ 1.42/255), so 2/255; 1/255 where the weights are multiples of 1/256
//                and so exact on both sides (the constant-λ quads below; measured ≤ 0.75/255).
//   mip-maps     the 64 × 64 texture's levels are exact box averages in 8 bits (the gradients step
//                by 4/255 so every 2 × 2 mean is an integer over 255, the checker is 0 or 254/255
//                in 4 × 4 cells), so Mesa's glGenerateMipmap and render/scene/mipmap.cpp agree texel
//                for texel; the constant-λ test runs with both Mesa's own pyramid and ours uploaded
//                level by level (OsMesaGl::tex_image_2d_level).
//   λ            ours is per fragment from analytic derivatives, ρ = the larger of the two
//                lengths (eq. 3.20); llvmpipe takes one λ per 2 × 2 quad from finite differences
//                of the quad's coordinates (the same ρ formula: an emulation with its
//                max(|∂u/∂x|, |∂v/∂x|, |∂u/∂y|, |∂v/∂y|) approximation fits Mesa's pictures worse).
//                Where λ is constant (axis-aligned quads minified exactly 2×, 4×, 8×: ρ = 2, 4, 8,
//                no cross terms) they agree per pixel within 1/255. On a receding plane they pick
//                different levels or level weights near every level crossing: compared by PSNR and
//                a bounded share of pixels over 4/255, and ours also against the spec's picture.
//   §3.8.9       Mesa switches between magnification and minification at λ = 0 for every filter,
//                ignoring the c = ½ of mag LINEAR with min NEAREST_MIPMAP_*; see that test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "gl_compare_util.hpp"
#include "render/scene/mipmap.hpp"

namespace imgtool::render::raster {
namespace {

constexpr float u8(int k) { return float(k) / 255; }
constexpr float kNearestTol = 1e-5f, kLinearTol = 2.0f / 255, kExactWeightsTol = 1.0f / 255;

struct TexImage {
    int w = 0, h = 0;
    std::vector<float> rgba;  // texel (i, j) at 4·(j·w + i), row 0 at t = 0
};

// Every texel a different colour: red by column, green by row, blue a pattern of both, alpha
// from `alpha0` by row and column (1 for alpha0 = 255); all k/255.
TexImage distinct_texels(int w, int h, int alpha0 = 255) {
    TexImage t{w, h, {}};
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const int a = alpha0 == 255 ? 255 : alpha0 + ((255 - alpha0) * (i + j)) / (w + h - 2);
            t.rgba.insert(t.rgba.end(), {u8(20 + (220 * i) / std::max(1, w - 1)), u8(20 + (220 * j) / std::max(1, h - 1)),
                                         u8(((i + 2 * j) % 4) * 80 + 10), u8(a)});
        }
    return t;
}

// 64 × 64, every mip level exact in 8 bits (see the header): red a checker of 4 × 4-texel cells,
// 0 or 254/255 (levels 0–2 show it, level 3 on is 127/255); green 4i/255, blue 4j/255.
TexImage mip_exact_checker() {
    TexImage t{64, 64, {}};
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i)
            t.rgba.insert(t.rgba.end(), {u8(((i / 4 + j / 4) % 2) * 254), u8(4 * i), u8(4 * j), 1});
    return t;
}

// Which pyramid Mesa samples: its own (glGenerateMipmap, what OsMesaGl::tex_image_2d does) or
// ours (render/scene/mipmap.hpp) uploaded level by level. raster::Context always builds its own.
enum class Pyramid { mesa_generated, ours_uploaded };

template <class GL>
void upload(GL& gl, const TexImage& t, Pyramid p = Pyramid::mesa_generated) {
    if constexpr (std::is_same_v<GL, OsMesaGl>) {
        if (p == Pyramid::ours_uploaded) {
            const std::vector<TextureLevel> levels = build_mip_pyramid(TextureLevel{t.w, t.h, t.rgba});
            for (std::size_t i = 0; i < levels.size(); ++i)
                gl.tex_image_2d_level(int(i), levels[i].width, levels[i].height, levels[i].rgba.data());
            return;
        }
    }
    gl.tex_image_2d(t.w, t.h, t.rgba.data());
}

template <class GL>
void bind_new_texture(GL& gl, const TexImage& t, MinFilter min, MagFilter mag, TextureWrap ws = TextureWrap::repeat,
                      TextureWrap wt = TextureWrap::repeat, Pyramid p = Pyramid::mesa_generated) {
    gl.bind_texture(gl.gen_texture());
    upload(gl, t, p);
    gl.tex_filter(min, mag);
    gl.tex_wrap(ws, wt);
    gl.enable(Capability::texture_2d);
}

template <class GL>
void textured_quad(GL& gl, float x0, float y0, float x1, float y1, float s0, float t0, float s1, float t1, float z = 0) {
    gl.begin(Primitive::quads);
    gl.texcoord(s0, t0); gl.vertex(x0, y0, z);
    gl.texcoord(s1, t0); gl.vertex(x1, y0, z);
    gl.texcoord(s1, t1); gl.vertex(x1, y1, z);
    gl.texcoord(s0, t1); gl.vertex(x0, y1, z);
    gl.end();
}

// ---- checks that the texture shows (so that a comparison of two wrong images cannot pass) ----

// The pixels of window rectangle [x0, x1) × [y0, y1) (GL y up): covered ones, distinct colours
// (quantized to 1/255) and the variance of red + green + blue.
struct Content {
    int covered = 0, distinct = 0;
    double variance = 0;
};
inline Content content(const Image& im, int x0, int y0, int x1, int y1) {
    Content c;
    std::set<std::tuple<int, int, int>> colours;
    double sum = 0, sum2 = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const int row = kH - 1 - y;
            if (!covered(im, x, row)) continue;
            const float* p = px(im, x, row);
            ++c.covered;
            colours.insert({int(std::lround(p[0] * 255)), int(std::lround(p[1] * 255)), int(std::lround(p[2] * 255))});
            const double v = double(p[0]) + p[1] + p[2];
            sum += v;
            sum2 += v * v;
        }
    c.distinct = int(colours.size());
    if (c.covered > 0) c.variance = sum2 / c.covered - (sum / c.covered) * (sum / c.covered);
    return c;
}

// Both images cover at least `min_covered` pixels of the rectangle with ≥ `min_distinct` colours.
inline void expect_shows_texture(const Renders& r, int x0, int y0, int x1, int y1, int min_covered, int min_distinct,
                                 const std::string& what) {
    for (const Image* im : {&r.ours, &r.mesa}) {
        const Content c = content(*im, x0, y0, x1, y1);
        const char* who = im == &r.ours ? "ours" : "mesa";
        EXPECT_GE(c.covered, min_covered) << who << ": " << what;
        EXPECT_GE(c.distinct, min_distinct) << who << ": " << what;
        EXPECT_GT(c.variance, 1e-3) << who << ": " << what;
    }
}

// Pixels both cover: PSNR over R, G, B, A (peak 1) and the number with a channel over `tol`.
struct Agreement {
    int both = 0, over = 0;
    double psnr = 0;
    float max_channel = 0;
};
inline Agreement agreement(const Image& a, const Image& b, float tol) {
    Agreement g;
    double se = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            if (!covered(a, x, y) || !covered(b, x, y)) continue;
            ++g.both;
            float worst = 0;
            for (int c = 0; c < 4; ++c) {
                const float d = std::abs(px(a, x, y)[c] - px(b, x, y)[c]);
                worst = std::max(worst, d);
                se += double(d) * d;
            }
            g.max_channel = std::max(g.max_channel, worst);
            g.over += worst > tol;
        }
    const double mse = g.both ? se / (4.0 * g.both) : 0;
    g.psnr = mse > 0 ? 10 * std::log10(1 / mse) : 99;
    return g;
}

const char* name(MinFilter f) {
    switch (f) {
        case MinFilter::nearest: return "NEAREST";
        case MinFilter::linear: return "LINEAR";
        case MinFilter::nearest_mipmap_nearest: return "NEAREST_MIPMAP_NEAREST";
        case MinFilter::linear_mipmap_nearest: return "LINEAR_MIPMAP_NEAREST";
        case MinFilter::nearest_mipmap_linear: return "NEAREST_MIPMAP_LINEAR";
        case MinFilter::linear_mipmap_linear: return "LINEAR_MIPMAP_LINEAR";
    }
    return "?";
}
const char* name(TextureWrap w) {
    return w == TextureWrap::repeat ? "REPEAT" : w == TextureWrap::clamp_to_edge ? "CLAMP_TO_EDGE" : "MIRRORED_REPEAT";
}
constexpr MinFilter kMinFilters[] = {MinFilter::nearest,
                                     MinFilter::linear,
                                     MinFilter::nearest_mipmap_nearest,
                                     MinFilter::linear_mipmap_nearest,
                                     MinFilter::nearest_mipmap_linear,
                                     MinFilter::linear_mipmap_linear};

class TextureGl : public GlCompare {};

// The frame of the perspective tests: viewport, cleared colour and depth, a perspective projection
// (fovy degrees, aspect, near, far) and an identity modelview.
template <class GL>
void perspective_frame(GL& gl, double fovy, double aspect, double near, double far) {
    gl.viewport(0, 0, kW, kH);
    gl.clear_color(0, 0, 0, 0);
    gl.clear(color_buffer_bit | depth_buffer_bit);
    gl.matrix_mode(MatrixMode::projection);
    gl.load_identity();
    gl.perspective(fovy, aspect, near, far);
    gl.matrix_mode(MatrixMode::modelview);
    gl.load_identity();
}

// ---- 1. magnification: NEAREST and LINEAR × every wrap mode, power-of-two and not ----
// The quad covers window [16, 240)² with s, t from −1.3 to 2.2: 64 pixels per unit, so the
// pixel centre x + ½ samples s = −1.3 + (x − 16 + ½)/64 exactly (orthographic, w = 1). With 4 or 5
// texels across, texel boundaries fall ≥ 0.1 pixel from pixel centres (with 3: ≥ 0.03), λ = −4 or
// so: magnification everywhere.
TEST_F(TextureGl, MagnificationEveryFilterAndWrapMatchesMesa) {
    const TextureWrap wraps[] = {TextureWrap::repeat, TextureWrap::clamp_to_edge, TextureWrap::mirrored_repeat};
    for (auto [w, h] : {std::pair{4, 4}, std::pair{5, 3}}) {
        const TexImage tex = distinct_texels(w, h);
        for (MagFilter mag : {MagFilter::nearest, MagFilter::linear})
            for (TextureWrap ws : wraps)
                for (TextureWrap wt : wraps) {
                    if (ws != wt && !(ws == TextureWrap::repeat && wt == TextureWrap::mirrored_repeat)) continue;
                    const MinFilter min = mag == MagFilter::nearest ? MinFilter::nearest : MinFilter::linear;
                    auto scene = [&](auto& gl) {
                        window_coordinates(gl);
                        bind_new_texture(gl, tex, min, mag, ws, wt);
                        gl.tex_env(TexEnvMode::replace);
                        textured_quad(gl, 16, 16, 240, 240, -1.3f, -1.3f, 2.2f, 2.2f);
                    };
                    const std::string what = std::to_string(w) + "x" + std::to_string(h) + " " +
                                             (mag == MagFilter::nearest ? "NEAREST" : "LINEAR") + " wrap " + name(ws) + "/" +
                                             name(wt);
                    SCOPED_TRACE(what);
                    const Renders r = render_both(scene);
                    expect_close(r, mag == MagFilter::nearest ? kNearestTol : kLinearTol);
                    // NEAREST shows every texel of the w × h image (the quad spans 3.5 periods);
                    // LINEAR many more colours.
                    const int colours = mag == MagFilter::nearest ? w * h : 4 * w * h;
                    expect_shows_texture(r, 16, 16, 240, 240, 224 * 224, colours, what);
                }
    }
}

// ---- 2. minification ----
// Constant λ: a 64 × 64 texture repeated 4 times over axis-aligned squares of 128, 64 and 32
// pixels (ρ = 2, 4, 8: λ = 1, 2, 3 exactly, ∂u/∂y = ∂v/∂x = 0). s, t start at 1/256 (a quarter
// texel of level 0) so that no level's sample falls on a texel boundary and every LINEAR weight is
// a multiple of 1/256. GL 2.1 §3.8.8: *_MIPMAP_NEAREST reads level ⌈λ + ½⌉ − 1 = λ,
// *_MIPMAP_LINEAR levels ⌊λ⌋ and ⌊λ⌋ + 1 with weight frac λ = 0, NEAREST and LINEAR level 0.
TEST_F(TextureGl, MinificationAtConstantLambdaMatchesMesaPerPixel) {
    const TexImage tex = mip_exact_checker();
    constexpr float d = 1.0f / 256;
    for (Pyramid pyramid : {Pyramid::mesa_generated, Pyramid::ours_uploaded})
        for (MinFilter min : kMinFilters) {
            auto scene = [&](auto& gl) {
                window_coordinates(gl);
                bind_new_texture(gl, tex, min, MagFilter::linear, TextureWrap::repeat, TextureWrap::repeat, pyramid);
                gl.tex_env(TexEnvMode::replace);
                textured_quad(gl, 0, 0, 128, 128, d, d, 4 + d, 4 + d);      // λ = 1
                textured_quad(gl, 128, 0, 192, 64, d, d, 4 + d, 4 + d);     // λ = 2
                textured_quad(gl, 192, 0, 224, 32, d, d, 4 + d, 4 + d);     // λ = 3
                textured_quad(gl, 0, 160, 256, 224, d, d, 8 + d, 2 + d);    // λ = 1 on a wide strip
            };
            const std::string what =
                std::string(name(min)) + (pyramid == Pyramid::mesa_generated ? ", Mesa's glGenerateMipmap" : ", our pyramid");
            SCOPED_TRACE(what);
            const Renders r = render_both(scene);
            expect_close(r, kExactWeightsTol);
            expect_shows_texture(r, 0, 0, 128, 128, 128 * 128, 8, what);
            // λ = 3 with a mip-map filter reads level 3, where the checker has averaged out to
            // 127/255 red; NEAREST and LINEAR read level 0, where the samples (texels 8x + 4 and
            // 8y + 4 of every 8 × 8 block) always fall in cells of the same parity: red 0
            // (NEAREST) or 0.375·254/255 (LINEAR: weights ¼, ¾ across two cells per axis).
            const bool mip = min != MinFilter::nearest && min != MinFilter::linear;
            const float want = mip ? u8(127) : min == MinFilter::nearest ? 0.0f : 0.375f * u8(254);
            int off = 0;
            for (int y = 0; y < 32; ++y)
                for (int x = 192; x < 224; ++x) off += std::abs(px(r.ours, x, kH - 1 - y)[0] - want) > 1e-5f;
            EXPECT_EQ(off, 0) << "λ = 3: red ≠ " << want * 255 << "/255";
        }
}

// The switch point c of §3.8.9: with mag LINEAR and min NEAREST_MIPMAP_NEAREST or
// NEAREST_MIPMAP_LINEAR, c = ½, so at 0 < λ ≤ ½ the texture is MAGNIFIED (LINEAR on level 0),
// "to ensure that a minified texture does not appear sharper than a magnified texture"; with
// the other min filters c = 0. Two quads at ρ = 1.25 (λ = 0.32), then at ρ = 1.5 (λ = 0.58).
// Mesa (llvmpipe, 22.3) switches at λ = 0 for every filter (observed: no c = ½), so at λ = 0.32
// it samples NEAREST on level 0: against the spec. The spec's picture there is what LINEAR/LINEAR
// draws (λ > 0 minifies with LINEAR on level 0 = the LINEAR magnification), so ours with
// NEAREST_MIPMAP_* is compared with Mesa drawing LINEAR/LINEAR; at λ = 0.58 (> ½: minified on
// both) with Mesa drawing the same filter.
TEST_F(TextureGl, MagnificationSwitchPointCIsHalfForNearestMipmapFilters) {
    const TexImage tex = mip_exact_checker();
    constexpr float d = 1.0f / 256;
    for (MinFilter min : {MinFilter::nearest_mipmap_nearest, MinFilter::nearest_mipmap_linear})
        for (double rho : {1.25, 1.5}) {
            const bool below_c = rho < std::sqrt(2.0);
            auto scene = [&](auto& gl) {
                const bool mesa = std::is_same_v<std::decay_t<decltype(gl)>, OsMesaGl>;
                window_coordinates(gl);
                bind_new_texture(gl, tex, mesa && below_c ? MinFilter::linear : min, MagFilter::linear);
                gl.tex_env(TexEnvMode::replace);
                const float e = float(rho * 128 / 64) + d;  // 128 pixels over ρ·128 texels
                textured_quad(gl, 0, 0, 128, 128, d, d, e, e);
                textured_quad(gl, 128, 128, 256, 256, d, d, e, e);
            };
            const std::string what = std::string(name(min)) + ", λ = " + std::to_string(std::log2(rho));
            SCOPED_TRACE(what);
            const Renders r = render_both(scene);
            expect_close(r, kLinearTol);
            expect_shows_texture(r, 0, 0, 128, 128, 128 * 128, 100, what);
        }
    // Mesa's own NEAREST_MIPMAP_NEAREST at λ = 0.32, for the record (not asserted: a later Mesa
    // may follow the spec).
    auto mesa_nmn = [&](auto& gl) {
        window_coordinates(gl);
        bind_new_texture(gl, tex, MinFilter::nearest_mipmap_nearest, MagFilter::linear);
        gl.tex_env(TexEnvMode::replace);
        textured_quad(gl, 0, 0, 128, 128, d, d, 2.5f + d, 2.5f + d);
    };
    const Renders r = render_both(mesa_nmn);
    const Diff diff = compare(r.ours, r.mesa, kLinearTol);
    std::printf("[ info ] NEAREST_MIPMAP_NEAREST + mag LINEAR at λ = 0.32: %d of %d pixels differ from Mesa by > 2/255 "
                "(max %.0f/255; Mesa %s c = 1/2)\n",
                diff.over, diff.both, diff.max_channel * 255, diff.over > 0 ? "ignores" : "honours");
}

// A receding floor (the plane y = −1 under gluPerspective(60, 1, 0.5, 100), s = (x + 8)/2,
// t = 30(−z − 1)/59): λ from about −2 at the bottom of the window (magnified) to the last level
// near the horizon, crossing every level. Three images: ours, Mesa's, and the spec's — per pixel
// from the exact (s, t) of the pixel centre and λ of eq. 3.20 with the analytic derivatives,
// sampled by render/scene's sample_rgba (§3.8.8–3.8.9).
//
// Ours against the spec: ≤ 2 % of the pixels over 4/255 (measured: 0 with the LINEAR_MIPMAP_*
// filters, 0.4–0.5 % with the NEAREST ones, 1.1 % with LINEAR on level 0). The remaining ones lie
// towards the horizon, on checker edges: our window positions of the clipped vertices are snapped
// to 1/256 pixel while their texture coordinates are not, which shifts the interpolated (s, t) by
// up to ∂(u, v)/∂(x, y) · 1/512 pixel (≈ 0.02 texel where ∂v/∂y ≈ 10 texels per pixel, 0.08 near
// the far edge; measured separately with a float ramp texture, where window-exact vertices, not
// snapped, make the error ~100× smaller): a NEAREST texel choice flips (a full 254/255 jump) or a LINEAR blend
// across a 0/254 edge moves by up to ~20/255. PSNR ≥ 50 dB with LINEAR within levels, ≥ 28 dB
// with NEAREST.
//
// Ours against Mesa: llvmpipe takes λ per 2 × 2 quad from finite differences of the pixels' (s, t)
// (checked while writing this test: its LINEAR_MIPMAP_NEAREST picture equals, to 0 pixels over
// 4/255, the spec's lookup at that per-quad λ, and differs from the per-pixel λ in 1.7 %), so
// near every level crossing it picks the other level (the 0/254 checker of levels 0–2 against
// the grey of level 3: up to ½) or another level weight; the NEAREST filters add their flips.
// Measured with Mesa 22.3 (llvmpipe, LLVM 15): PSNR 28–53 dB and 0.9–10 % over 4/255 by filter
// (NEAREST 28.1 dB / 0.9 %, LINEAR 53.4 / 1.0, NEAREST_MIPMAP_NEAREST 28.1 / 2.5,
// LINEAR_MIPMAP_NEAREST 37.9 / 2.1, NEAREST_MIPMAP_LINEAR 29.5 / 10.1, LINEAR_MIPMAP_LINEAR
// 48.1 / 6.8 with max 9/255); the bounds below leave ~3 dB and ~1.5× of margin. The control at
// the end (two different filters) gives 16 dB and 58 %. The NEAREST_MIPMAP_* filters are drawn
// with mag NEAREST: with mag LINEAR §3.8.9's c = ½ applies, which Mesa does not implement (see
// the test above); with mag NEAREST c = 0 on both.
TEST_F(TextureGl, MinificationOnAPerspectivePlaneMatchesMesaStatistically) {
    const TexImage tex = mip_exact_checker();
    auto made = texture_from_texels(tex.w, tex.h, tex.rgba);
    ASSERT_TRUE(made.ok());
    auto floor = [&](MinFilter min, MagFilter mag) {
        return [&tex, min, mag](auto& gl) {
            perspective_frame(gl, 60, 1, 0.5, 100);
            bind_new_texture(gl, tex, min, mag, TextureWrap::repeat, TextureWrap::repeat, Pyramid::ours_uploaded);
            gl.tex_env(TexEnvMode::replace);
            gl.begin(Primitive::quads);
            gl.texcoord(0, 0); gl.vertex(-8, -1, -1);
            gl.texcoord(8, 0); gl.vertex(8, -1, -1);
            gl.texcoord(8, 30); gl.vertex(8, -1, -60);
            gl.texcoord(0, 30); gl.vertex(-8, -1, -60);
            gl.end();
        };
    };
    // The spec's picture where `like` is covered.
    auto spec_image = [&](const Image& like, const SamplerState& sampler) {
        Image im = like.clone();
        const double tf = std::tan(std::numbers::pi / 6);
        for (int row = 0; row < kH; ++row)
            for (int x = 0; x < kW; ++x) {
                if (!covered(like, x, row)) continue;
                const double xn = (x + 0.5) / 128 - 1, yn = (kH - 1 - row + 0.5) / 128 - 1;
                const double depth = -1 / (yn * tf), ddepth_dy = depth * depth * tf / 128;
                const double s = (xn * tf * depth + 8) / 2, t = 30 * (depth - 1) / 59;
                // ∂s/∂x = tf·depth/256, ∂t/∂x = 0, ∂s/∂y = (xn·tf/2)·∂depth/∂y, ∂t/∂y = (30/59)·∂depth/∂y
                const double lambda =
                    texture_lod(tf * depth / 256, 0, xn * tf / 2 * ddepth_dy, 30.0 / 59 * ddepth_dy, 64, 64);
                const Vec4 c = sample_rgba(*made, s, t, lambda, sampler);
                float* p = const_cast<float*>(px(im, x, row));
                p[0] = float(c.x), p[1] = float(c.y), p[2] = float(c.z), p[3] = float(c.w);
            }
        return im;
    };
    struct Bound {
        MinFilter min;
        double psnr_spec, psnr_mesa, over_mesa;  // dB, dB, share of pixels over 4/255
    };
    const Bound bounds[] = {{MinFilter::nearest, 28, 25, 0.03},
                            {MinFilter::linear, 50, 47, 0.03},
                            {MinFilter::nearest_mipmap_nearest, 28, 25, 0.06},
                            {MinFilter::linear_mipmap_nearest, 50, 34, 0.05},
                            {MinFilter::nearest_mipmap_linear, 28, 26, 0.15},
                            {MinFilter::linear_mipmap_linear, 50, 44, 0.10}};
    for (const Bound& bound : bounds) {
        const MinFilter min = bound.min;
        const bool nearest_mip = min == MinFilter::nearest_mipmap_nearest || min == MinFilter::nearest_mipmap_linear;
        const MagFilter mag = nearest_mip ? MagFilter::nearest : MagFilter::linear;
        SCOPED_TRACE(name(min));
        const Renders r = render_both(floor(min, mag));
        const Diff cov = compare(r.ours, r.mesa, 1);
        EXPECT_LE(cov.only_ours + cov.only_mesa, std::max(2, cov.both / 1000)) << cov.where;
        SamplerState sampler;
        sampler.min_filter = min;
        sampler.mag_filter = mag;
        const Agreement gs = agreement(r.ours, spec_image(r.ours, sampler), 4.0f / 255);
        const Agreement gm = agreement(r.ours, r.mesa, 4.0f / 255);
        std::printf("[ info ] floor %-22s ours-spec: PSNR %.1f dB, %.2f %% over 4/255 | ours-Mesa: PSNR %.1f dB, %.2f %% over "
                    "4/255, max %.0f/255\n",
                    name(min), gs.psnr, 100.0 * gs.over / std::max(1, gs.both), gm.psnr,
                    100.0 * gm.over / std::max(1, gm.both), gm.max_channel * 255);
        EXPECT_GT(gm.both, 20000);
        EXPECT_GE(gs.psnr, bound.psnr_spec) << "against the spec";
        EXPECT_LE(gs.over, gs.both / 50) << "against the spec";
        EXPECT_GE(gm.psnr, bound.psnr_mesa) << "against Mesa";
        EXPECT_LE(gm.over, bound.over_mesa * gm.both) << "against Mesa";
        expect_shows_texture(r, 0, 0, 256, 100, 20000, 50, name(min));
    }
    // Control: the statistics tell a wrong filter apart (NEAREST against LINEAR_MIPMAP_LINEAR).
    Context a(kW, kH), b(kW, kH);
    floor(MinFilter::nearest, MagFilter::linear)(a);
    floor(MinFilter::linear_mipmap_linear, MagFilter::linear)(b);
    const Agreement g = agreement(a.read_back_rgba(), b.read_back_rgba(), 4.0f / 255);
    EXPECT_TRUE(g.psnr < 23 && g.over > g.both / 5) << "control: PSNR " << g.psnr << ", " << g.over << " of " << g.both;
    std::printf("[ info ] control NEAREST vs LINEAR_MIPMAP_LINEAR: PSNR %.1f dB, %.1f %% over 4/255\n", g.psnr,
                100.0 * g.over / std::max(1, g.both));
}

// ---- 3. texture functions (table 3.22) on an RGBA texture with alpha over a Gouraud quad ----
// 8 × 8 texels with alpha 48/255 … 1, magnified 28× (texel boundaries half a pixel from pixel
// centres), vertex colours with alpha; no blending, so the written alpha is the function's.
// NEAREST: the products of float colours and exact texels, float rounding only (measured < 0.01/255;
// 0.25/255 allowed for the colour interpolation); LINEAR adds the filter's 8-bit rounding: 2/255.
TEST_F(TextureGl, TextureFunctionsMatchMesa) {
    const TexImage tex = distinct_texels(8, 8, 48);
    const struct {
        TexEnvMode mode;
        const char* name;
    } modes[] = {{TexEnvMode::replace, "REPLACE"}, {TexEnvMode::modulate, "MODULATE"}, {TexEnvMode::decal, "DECAL"},
                 {TexEnvMode::blend, "BLEND"}};
    for (const auto& m : modes)
        for (MagFilter mag : {MagFilter::nearest, MagFilter::linear}) {
            auto scene = [&](auto& gl) {
                window_coordinates(gl);
                bind_new_texture(gl, tex, MinFilter::nearest, mag);
                gl.tex_env(m.mode);
                gl.tex_env_color({0.2f, 0.6f, 0.9f, 0.5f});
                gl.shade_model(ShadeModel::smooth);
                gl.begin(Primitive::quads);
                gl.color(u8(250), u8(40), u8(90), u8(255)); gl.texcoord(0, 0); gl.vertex(16, 16, 0);
                gl.color(u8(30), u8(230), u8(60), u8(128)); gl.texcoord(1, 0); gl.vertex(240, 16, 0);
                gl.color(u8(70), u8(50), u8(240), u8(64));  gl.texcoord(1, 1); gl.vertex(240, 240, 0);
                gl.color(u8(200), u8(200), u8(20), u8(200)); gl.texcoord(0, 1); gl.vertex(16, 240, 0);
                gl.end();
            };
            const std::string what = std::string(m.name) + (mag == MagFilter::nearest ? " NEAREST" : " LINEAR");
            SCOPED_TRACE(what);
            const Renders r = render_both(scene);
            expect_close(r, mag == MagFilter::nearest ? 0.25f / 255 : kLinearTol);
            expect_shows_texture(r, 16, 16, 240, 240, 224 * 224, 64, what);
            // The function is applied: REPLACE writes the texel's alpha, DECAL the fragment's.
            const float* p = px(r.ours, 16 + 14, kH - 1 - (16 + 14));  // texel (0, 0), near vertex 0
            if (m.mode == TexEnvMode::replace) {
                EXPECT_NEAR(p[3], tex.rgba[3], 1.0f / 255);
            }
            if (m.mode == TexEnvMode::decal) {
                EXPECT_GT(p[3], 0.9f);
            }
        }
}

// ---- 4. texgen and the texture matrix ----
// LINEAR for both filters: λ only switches between magnification and minification, both bilinear
// on level 0, so the per-quad λ of Mesa does not matter; tolerance 2/255 as for LINEAR above.
// The texgen values are per vertex (§2.11.4) and interpolated on both sides the same way.

// OBJECT_LINEAR and EYE_LINEAR on a rotated quad in perspective; the eye planes are given under
// a modelview different from the one the quad is drawn with, so EYE_LINEAR must have transformed
// them by the inverse of the modelview of that time (and reads eye, not object, positions).
TEST_F(TextureGl, TexGenObjectAndEyeLinearMatchMesa) {
    const TexImage tex = distinct_texels(8, 8);
    for (TexGenMode mode : {TexGenMode::object_linear, TexGenMode::eye_linear}) {
        auto scene = [&](auto& gl) {
            perspective_frame(gl, 50, 1, 1, 20);
            gl.translate(0.4, -0.2, -5);
            gl.rotate(-20, 0, 1, 0);
            gl.tex_gen(0, mode, {0.3f, 0.1f, 0.05f, 0.5f});
            gl.tex_gen(1, mode, {-0.05f, 0.25f, 0.2f, 0.4f});
            gl.enable(Capability::texture_gen_s);
            gl.enable(Capability::texture_gen_t);
            gl.load_identity();
            gl.translate(0, 0, -5);
            gl.rotate(35, 1, 0.5, 0);
            bind_new_texture(gl, tex, MinFilter::linear, MagFilter::linear);
            gl.tex_env(TexEnvMode::replace);
            textured_quad(gl, -1.8f, -1.8f, 1.8f, 1.8f, 9, 9, 9, 9);  // explicit coordinates are replaced
        };
        const char* what = mode == TexGenMode::object_linear ? "OBJECT_LINEAR" : "EYE_LINEAR";
        SCOPED_TRACE(what);
        const Renders r = render_both(scene);
        expect_close(r, kLinearTol);
        expect_shows_texture(r, 0, 0, 256, 256, 20000, 200, what);
    }
}

// SPHERE_MAP (§2.11.4, eq. 2.8) on a 48 × 24 sphere, unlit (REPLACE) and lit (MODULATE with the
// lit colour; the lighting alone agrees within 3/255 in gl_compare_test; measured here ≤ 1.25/255).
// 4/255, not 2/255: at the silhouette the triangles are nearly edge-on and the sphere-map
// coordinates change fastest across them (∂(s, t)/∂x largest), so small differences in the
// interpolation (ours from window positions snapped to 1/256 pixel, see the floor test) move them
// most: measured, 4 of ~26 000 pixels over 1.5/255, the 3 over 1.6/255 on the silhouette (max
// 2.9/255).
TEST_F(TextureGl, TexGenSphereMapOnASphereMatchesMesa) {
    const TexImage tex = distinct_texels(16, 16);
    const Mesh ball = sphere(1, 48, 24);
    for (bool lit : {false, true}) {
        auto scene = [&](auto& gl) {
            gl.viewport(0, 0, kW, kH);
            gl.clear_color(0, 0, 0, 0);
            gl.clear(color_buffer_bit | depth_buffer_bit);
            gl.enable(Capability::depth_test);
            gl.matrix_mode(MatrixMode::projection);
            gl.load_identity();
            gl.perspective(40, 1, 1, 10);
            gl.matrix_mode(MatrixMode::modelview);
            gl.load_identity();
            gl.translate(0.2, -0.1, -4);
            gl.rotate(25, 1, 0.3, 0);
            gl.tex_gen(0, TexGenMode::sphere_map);
            gl.tex_gen(1, TexGenMode::sphere_map);
            gl.enable(Capability::texture_gen_s);
            gl.enable(Capability::texture_gen_t);
            bind_new_texture(gl, tex, MinFilter::linear, MagFilter::linear);
            if (lit) {
                gl.enable(Capability::lighting);
                gl.enable_light(0);
                gl.light_position(0, {0.5f, 0.8f, 1, 0});
                gl.material_diffuse(Face::front_and_back, {0.8f, 0.8f, 0.8f, 1});
                gl.material_ambient(Face::front_and_back, {0.2f, 0.2f, 0.2f, 1});
                gl.tex_env(TexEnvMode::modulate);
            } else {
                gl.color(1, 1, 1, 1);
                gl.tex_env(TexEnvMode::replace);
            }
            gl.vertex_pointer(3, ball.positions.data());
            gl.normal_pointer(ball.normals.data());
            gl.draw_elements(Primitive::triangles, int(ball.indices.size()), ball.indices.data());
            gl.disable_arrays();
        };
        const char* what = lit ? "SPHERE_MAP, lit, MODULATE" : "SPHERE_MAP, unlit, REPLACE";
        SCOPED_TRACE(what);
        const Renders r = render_both(scene);
        expect_close(r, 4.0f / 255);
        expect_shows_texture(r, 64, 64, 192, 192, 10000, 200, what);
    }
}

// The texture matrix (§2.11.2, applied to given and generated coordinates alike): a
// scale/rotate/translate of the coordinates of a window-aligned quad, and the same matrix after
// OBJECT_LINEAR texgen.
TEST_F(TextureGl, TextureMatrixMatchesMesa) {
    const TexImage tex = distinct_texels(8, 8);
    for (bool texgen : {false, true}) {
        auto scene = [&](auto& gl) {
            window_coordinates(gl);
            gl.matrix_mode(MatrixMode::texture);
            gl.load_identity();
            gl.translate(0.5, 0.5, 0);
            gl.rotate(30, 0, 0, 1);
            gl.scale(2.5, 1.5, 1);
            gl.translate(-0.5, -0.5, 0);
            gl.matrix_mode(MatrixMode::modelview);
            if (texgen) {
                gl.tex_gen(0, TexGenMode::object_linear, {1.0f / 224, 0, 0, -16.0f / 224});
                gl.tex_gen(1, TexGenMode::object_linear, {0, 1.0f / 224, 0, -16.0f / 224});
                gl.enable(Capability::texture_gen_s);
                gl.enable(Capability::texture_gen_t);
            }
            bind_new_texture(gl, tex, MinFilter::linear, MagFilter::linear);
            gl.tex_env(TexEnvMode::replace);
            textured_quad(gl, 16, 16, 240, 240, 0, 0, 1, 1);
        };
        const char* what = texgen ? "texture matrix on OBJECT_LINEAR coordinates" : "texture matrix on given coordinates";
        SCOPED_TRACE(what);
        const Renders r = render_both(scene);
        expect_close(r, kLinearTol);
        expect_shows_texture(r, 16, 16, 240, 240, 224 * 224, 200, what);
    }
}

// Projective coordinates: q ≠ 1 varying over the quad (as a projector's texture matrix makes
// them). GL 2.1 interpolates s, t and q like any associated datum (§3.5.1, eq. 3.9 — here
// orthographic, so linearly over each of the quad's triangles (0, 1, 2), (0, 2, 3)) and the
// texture access uses s/q, t/q per fragment (§3.8.8, "... divided by q"). The spec's picture is
// computed per pixel as well (LINEAR/LINEAR: λ only switches between two identical bilinear
// lookups on level 0, so it is not needed).
//
// This test found that the rasterizer divided by q per vertex (and interpolated s/q, t/q: off by
// up to 207/255 here); it now interpolates s, t, q and divides per fragment.
TEST_F(TextureGl, ProjectiveTextureCoordinatesMatchMesa) {
    const TexImage tex = distinct_texels(8, 8);
    auto made = texture_from_texels(tex.w, tex.h, tex.rgba);
    ASSERT_TRUE(made.ok());
    const float q[4] = {1, 3, 2, 0.5f};
    const float st[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const float xy[4][2] = {{16, 16}, {240, 16}, {240, 240}, {16, 240}};
    auto scene = [&](auto& gl) {
        window_coordinates(gl);
        bind_new_texture(gl, tex, MinFilter::linear, MagFilter::linear);
        gl.tex_env(TexEnvMode::replace);
        gl.begin(Primitive::quads);
        for (int k = 0; k < 4; ++k) {
            gl.texcoord(st[k][0] * q[k], st[k][1] * q[k], 0, q[k]);
            gl.vertex(xy[k][0], xy[k][1], 0);
        }
        gl.end();
    };
    const Renders r = render_both(scene);
    expect_close(r, kLinearTol);
    expect_shows_texture(r, 16, 16, 240, 240, 224 * 224, 200, "projective");
    // Against the spec: the triangle (0, 1, 2) lies below the diagonal x = y, (0, 2, 3) above.
    Renders spec;
    spec.ours = r.ours.clone();
    spec.mesa = r.ours.clone();
    SamplerState sampler;
    sampler.min_filter = MinFilter::linear;
    sampler.mag_filter = MagFilter::linear;
    for (int row = 0; row < kH; ++row)
        for (int x = 0; x < kW; ++x) {
            if (!covered(r.ours, x, row)) continue;
            const double X = x + 0.5, Y = kH - 1 - row + 0.5;
            const int k1 = X - 16 >= Y - 16 ? 1 : 2, k2 = k1 + 1;  // vertices 0, k1, k2
            // barycentrics of (X, Y) in (v0, v_k1, v_k2)
            const double ax = xy[0][0], ay = xy[0][1], bx = xy[k1][0], by = xy[k1][1], cx = xy[k2][0], cy = xy[k2][1];
            const double area = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
            const double l1 = ((X - ax) * (cy - ay) - (cx - ax) * (Y - ay)) / area;
            const double l2 = ((bx - ax) * (Y - ay) - (X - ax) * (by - ay)) / area, l0 = 1 - l1 - l2;
            auto lerp = [&](auto f) { return l0 * f(0) + l1 * f(k1) + l2 * f(k2); };
            const double S = lerp([&](int k) { return double(st[k][0]) * q[k]; });
            const double T = lerp([&](int k) { return double(st[k][1]) * q[k]; });
            const double Q = lerp([&](int k) { return double(q[k]); });
            const Vec4 c = sample_rgba(*made, S / Q, T / Q, 0, sampler);
            float* p = const_cast<float*>(px(spec.mesa, x, row));
            p[0] = float(c.x), p[1] = float(c.y), p[2] = float(c.z), p[3] = float(c.w);
        }
    expect_close(spec, kLinearTol, "\n  (ours against the spec's s/q, t/q per fragment)");
}

// ---- 5. a translucent textured quad blended over another (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) ----
// MODULATE with a texture whose alpha varies and a colour of alpha 0.8, over an opaque Gouraud
// quad and, in part, over a second translucent textured quad. 2/255: the LINEAR filter's rounding
// (the blend itself is float on both sides).
TEST_F(TextureGl, TranslucentTexturedQuadBlendsLikeMesa) {
    const TexImage tex = distinct_texels(8, 8, 32);
    auto scene = [&](auto& gl) {
        window_coordinates(gl);
        gl.shade_model(ShadeModel::smooth);
        gl.begin(Primitive::quads);
        gl.color(u8(20), u8(40), u8(200)); gl.vertex(0, 0, 0);
        gl.color(u8(200), u8(40), u8(20)); gl.vertex(256, 0, 0);
        gl.color(u8(20), u8(220), u8(20)); gl.vertex(256, 256, 0);
        gl.color(u8(240), u8(240), u8(240)); gl.vertex(0, 256, 0);
        gl.end();
        gl.enable(Capability::blend);
        gl.blend_func(BlendFactor::src_alpha, BlendFactor::one_minus_src_alpha);
        bind_new_texture(gl, tex, MinFilter::linear, MagFilter::linear);
        gl.tex_env(TexEnvMode::modulate);
        gl.color(1, 1, 1, 0.8f);
        textured_quad(gl, 24, 24, 200, 200, 0, 0, 1, 1);
        gl.color(1, 0.9f, 0.7f, 0.6f);
        textured_quad(gl, 100, 60, 240, 230, -0.5f, 0.25f, 1.5f, 1.75f);
        gl.disable(Capability::blend);
    };
    const Renders r = render_both(scene);
    expect_close(r, kLinearTol);
    expect_shows_texture(r, 24, 24, 200, 200, 176 * 176, 200, "blended");
    // Blended, not replaced: under the first quad's most transparent texel (alpha 32/255 · 0.8)
    // the background shows through mostly.
    const Image bg = [] {
        Context gl(kW, kH);
        window_coordinates(gl);
        gl.begin(Primitive::quads);
        gl.color(u8(20), u8(40), u8(200)); gl.vertex(0, 0, 0);
        gl.color(u8(200), u8(40), u8(20)); gl.vertex(256, 0, 0);
        gl.color(u8(20), u8(220), u8(20)); gl.vertex(256, 256, 0);
        gl.color(u8(240), u8(240), u8(240)); gl.vertex(0, 256, 0);
        gl.end();
        return gl.read_back_rgba();
    }();
    const int x = 34, row = kH - 1 - 34;  // near the centre of texel (0, 0) (LINEAR: ≈ 2 % of texel 1)
    const float a = u8(32) * 0.8f;
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(px(r.ours, x, row)[c], (1 - a) * px(bg, x, row)[c] + a * tex.rgba[c], 3.0f / 255) << c;
}

}  // namespace
}  // namespace imgtool::render::raster
