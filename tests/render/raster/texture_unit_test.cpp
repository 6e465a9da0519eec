// The texture unit: the four texture functions against table 3.22, the level of detail from
// screen-space derivatives (a quad minified exactly 4× selects λ = 2, a perspective floor
// grows λ with distance), wrap and filter modes through the pipeline, texgen (object linear, eye
// linear, sphere map) and the texture matrix.
#include <gtest/gtest.h>

#include <cmath>

#include "pixel_space.hpp"
#include "render/raster/context.hpp"
#include "render/scene/texture.hpp"

namespace imgtool::render::raster {
namespace {

using test::pixel_space;
using test::px;

// A w × h texture whose texel (i, j) = (i / w, j / h, 0.5, 1 − i / w).
std::vector<float> ramp(int w, int h) {
    std::vector<float> t;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) t.insert(t.end(), {float(i) / w, float(j) / h, 0.5f, 1 - float(i) / w});
    return t;
}

void textured_quad(Context& gl, float x0, float y0, float x1, float y1, float s0, float t0, float s1, float t1) {
    gl.begin(Primitive::quads);
    gl.texcoord(s0, t0); gl.vertex(x0, y0, 0);
    gl.texcoord(s1, t0); gl.vertex(x1, y0, 0);
    gl.texcoord(s1, t1); gl.vertex(x1, y1, 0);
    gl.texcoord(s0, t1); gl.vertex(x0, y1, 0);
    gl.end();
}

TEST(RasterTexEnv, TheFourFunctionsOfTable322) {
    const Vec4f p{0.8f, 0.6f, 0.4f, 0.5f}, s{0.5f, 0.25f, 1.0f, 0.75f}, c{0.1f, 0.2f, 0.3f, 0.4f};
    Vec4f r = apply_tex_env(TexEnvMode::replace, p, s, c);
    EXPECT_FLOAT_EQ(r.x, 0.5f); EXPECT_FLOAT_EQ(r.w, 0.75f);
    r = apply_tex_env(TexEnvMode::modulate, p, s, c);
    EXPECT_FLOAT_EQ(r.x, 0.4f); EXPECT_FLOAT_EQ(r.y, 0.15f); EXPECT_FLOAT_EQ(r.w, 0.375f);
    r = apply_tex_env(TexEnvMode::decal, p, s, c);  // C_p(1 − A_s) + C_s A_s, A_p
    EXPECT_FLOAT_EQ(r.x, 0.8f * 0.25f + 0.5f * 0.75f); EXPECT_FLOAT_EQ(r.w, 0.5f);
    r = apply_tex_env(TexEnvMode::blend, p, s, c);  // C_p(1 − C_s) + C_c C_s, A_p A_s
    EXPECT_FLOAT_EQ(r.y, 0.6f * 0.75f + 0.2f * 0.25f); EXPECT_FLOAT_EQ(r.z, 0.3f); EXPECT_FLOAT_EQ(r.w, 0.375f);
}

TEST(RasterTexture, NearestMagnificationReadsTheTexelsExactly) {
    // A 4 × 2 texture magnified 4× (16 × 8 pixels): pixel (x, y) shows texel (x / 4, y / 4).
    Context gl(16, 8);
    pixel_space(gl);
    const std::vector<float> tex = ramp(4, 2);
    gl.bind_texture(gl.gen_texture());
    gl.tex_image_2d(4, 2, tex.data());
    gl.tex_filter(MinFilter::nearest, MagFilter::nearest);
    gl.tex_env(TexEnvMode::replace);
    gl.enable(Capability::texture_2d);
    textured_quad(gl, 0, 0, 16, 8, 0, 0, 1, 1);
    ASSERT_EQ(gl.get_error(), GlError::no_error);
    const Image img = gl.read_back_rgba();
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) {
            const float* p = px(img, x, y);
            EXPECT_FLOAT_EQ(p[0], float(x / 4) / 4) << x << "," << y;
            EXPECT_FLOAT_EQ(p[1], float(y / 4) / 2) << x << "," << y;
            EXPECT_FLOAT_EQ(p[3], 1 - float(x / 4) / 4);
        }
}

TEST(RasterTexture, MinificationByFourSelectsLevelTwo) {
    // A 64 × 64 one-texel checkerboard on a 16 × 16 quad: ∂u/∂x = 4 texels per pixel, ρ = 4,
    // λ = 2. With NEAREST_MIPMAP_NEAREST level d = ⌈λ + ½⌉ − 1 = 2 is read: every level above 0
    // averages the checker to 0.5, level 0 would show 0 or 1. The pixels must also equal a direct
    // lookup at λ = 2 (green carries a ramp, so positions are checked too).
    Context gl(16, 16);
    pixel_space(gl);
    std::vector<float> tex;
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) tex.insert(tex.end(), {float((i + j) % 2), float(i) / 64, float(j) / 64, 1});
    gl.bind_texture(gl.gen_texture());
    gl.tex_image_2d(64, 64, tex.data());
    gl.tex_filter(MinFilter::nearest_mipmap_nearest, MagFilter::nearest);
    gl.tex_env(TexEnvMode::replace);
    gl.enable(Capability::texture_2d);
    textured_quad(gl, 0, 0, 16, 16, 0, 0, 1, 1);
    const Image img = gl.read_back_rgba();
    auto made = texture_from_texels(64, 64, tex);
    ASSERT_TRUE(made.ok());
    SamplerState sampler;
    sampler.min_filter = MinFilter::nearest_mipmap_nearest;
    sampler.mag_filter = MagFilter::nearest;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const double s = (x + 0.5) / 16, t = (y + 0.5) / 16;
            const Vec4 want = sample_rgba(*made, s, t, 2.0, sampler);
            EXPECT_FLOAT_EQ(px(img, x, y)[0], 0.5f) << x << "," << y;
            EXPECT_NEAR(px(img, x, y)[1], want.y, 1e-6) << x << "," << y;
            EXPECT_NE(sample_rgba(*made, s, t, 0.0, sampler).x, 0.5);  // level 0 differs
        }
}

TEST(RasterTexture, PerspectiveFloorPicksCoarserLevelsWithDistance) {
    // A floor in perspective with NEAREST_MIPMAP_NEAREST on a texture whose levels are told apart
    // by their mean: rows further away must read coarser (greyer) levels.
    Context gl(64, 64);
    gl.matrix_mode(MatrixMode::projection);
    gl.frustum(-1, 1, -1, 1, 1, 100);
    gl.matrix_mode(MatrixMode::modelview);
    gl.clear(color_buffer_bit | depth_buffer_bit);
    std::vector<float> tex;
    for (int j = 0; j < 128; ++j)
        for (int i = 0; i < 128; ++i) {
            const float v = ((i + j) % 2) ? 1.0f : 0.0f;
            tex.insert(tex.end(), {v, v, v, 1});
        }
    gl.bind_texture(gl.gen_texture());
    gl.tex_image_2d(128, 128, tex.data());
    gl.tex_filter(MinFilter::nearest_mipmap_nearest, MagFilter::nearest);
    gl.tex_env(TexEnvMode::replace);
    gl.enable(Capability::texture_2d);
    gl.begin(Primitive::quads);
    gl.texcoord(0, 0); gl.vertex(-100, -1, -1.01f);  // s: 1/16 per unit of x, t: 4 over the depth
    gl.texcoord(12.5f, 0); gl.vertex(100, -1, -1.01f);
    gl.texcoord(12.5f, 4); gl.vertex(100, -1, -90);
    gl.texcoord(0, 4); gl.vertex(-100, -1, -90);
    gl.end();
    const Image img = gl.read_back_rgba();
    // Near the bottom the checker is magnified (about 0.25 texel per pixel across, 0.2 per row:
    // λ < 0, black and white texels), near the horizon (~80 texels per row, λ ≈ 6) every level
    // above 0 averages it to 0.5 grey.
    int extreme_near = 0, grey_far = 0;
    for (int x = 0; x < 64; ++x) {
        const float n = px(img, x, 1)[0], f = px(img, x, 30)[0];
        extreme_near += (n == 0.0f || n == 1.0f);
        grey_far += std::abs(f - 0.5f) < 1e-6f;
    }
    EXPECT_GT(extreme_near, 60);
    EXPECT_GT(grey_far, 60);
}

TEST(RasterTexture, WrapModesThroughThePipeline) {
    // s from −1 to 2 over 12 pixels on a 2 × 1 texture (texels red, green), NEAREST:
    // repeat → R G R G R G, clamp → R R R G G G... per 2-pixel texel.
    const float tex[8] = {1, 0, 0, 1, 0, 1, 0, 1};
    struct Case { TextureWrap wrap; const char* expect; };
    for (Case c : {Case{TextureWrap::repeat, "RGRGRG"}, Case{TextureWrap::clamp_to_edge, "RRRGGG"},
                   Case{TextureWrap::mirrored_repeat, "GRRGGR"}}) {
        Context gl(12, 2);
        pixel_space(gl);
        gl.bind_texture(gl.gen_texture());
        gl.tex_image_2d(2, 1, tex);
        gl.tex_filter(MinFilter::nearest, MagFilter::nearest);
        gl.tex_wrap(c.wrap, c.wrap);
        gl.tex_env(TexEnvMode::replace);
        gl.enable(Capability::texture_2d);
        textured_quad(gl, 0, 0, 12, 2, -1, 0, 2, 1);
        const Image img = gl.read_back_rgba();
        std::string got;
        for (int x = 0; x < 12; x += 2) got += px(img, x, 0)[0] > 0.5f ? 'R' : 'G';
        EXPECT_EQ(got, c.expect) << int(c.wrap);
    }
}

TEST(RasterTexGen, ObjectLinearEyeLinearAndSphereMap) {
    // Object linear s = x / 16 on a pixel-space quad reproduces the explicit coordinates; eye
    // linear with a translated modelview at specification time follows the eye, not the object.
    const std::vector<float> tex = ramp(16, 1);
    auto draw = [&](bool texgen, TexGenMode mode) {
        Context gl(16, 4);
        pixel_space(gl);
        gl.bind_texture(gl.gen_texture());
        gl.tex_image_2d(16, 1, tex.data());
        gl.tex_filter(MinFilter::nearest, MagFilter::nearest);
        gl.tex_env(TexEnvMode::replace);
        gl.enable(Capability::texture_2d);
        if (texgen) {
            gl.tex_gen(0, mode, {1.0f / 16, 0, 0, 0});
            gl.tex_gen(1, mode, {0, 0, 0, 0.5f});
            gl.enable(Capability::texture_gen_s);
            gl.enable(Capability::texture_gen_t);
            textured_quad(gl, 0, 0, 16, 4, 9, 9, 9, 9);  // explicit coordinates are replaced
        } else {
            textured_quad(gl, 0, 0, 16, 4, 0, 0.5f, 1, 0.5f);
        }
        return gl.read_back_rgba();
    };
    const Image plain = draw(false, TexGenMode::object_linear);
    const Image object = draw(true, TexGenMode::object_linear);
    const Image eye = draw(true, TexGenMode::eye_linear);  // identity modelview: the same
    for (int x = 0; x < 16; ++x) {
        EXPECT_FLOAT_EQ(px(object, x, 1)[0], px(plain, x, 1)[0]) << x;
        EXPECT_FLOAT_EQ(px(eye, x, 1)[0], px(plain, x, 1)[0]) << x;
    }
    // Sphere map: a surface facing the viewer (n = (0, 0, 1)) at the view axis reads the centre
    // of the map (s, t) = (½, ½) (r = u − 2n(n·u) = (0, 0, 1) for u = (0, 0, −1)).
    float s = 0, t = 0;
    sphere_map({0, 0, -1}, {0, 0, 1}, s, t);
    EXPECT_FLOAT_EQ(s, 0.5f);
    EXPECT_FLOAT_EQ(t, 0.5f);
    sphere_map({0, 0, -1}, normalize(Vec3f{1, 0, 1}), s, t);  // tilted right: r = (1, 0, 0)
    EXPECT_NEAR(s, 0.5f + 1 / (2 * std::sqrt(2.0f)), 1e-6);
}

TEST(RasterTexture, TextureMatrixScalesCoordinates) {
    const std::vector<float> tex = ramp(4, 1);
    Context gl(16, 2);
    pixel_space(gl);
    gl.matrix_mode(MatrixMode::texture);
    gl.scale(0.5, 1, 1);  // s' = s / 2: only the left half of the texture
    gl.matrix_mode(MatrixMode::modelview);
    gl.bind_texture(gl.gen_texture());
    gl.tex_image_2d(4, 1, tex.data());
    gl.tex_filter(MinFilter::nearest, MagFilter::nearest);
    gl.tex_env(TexEnvMode::replace);
    gl.enable(Capability::texture_2d);
    textured_quad(gl, 0, 0, 16, 2, 0, 0, 1, 1);
    const Image img = gl.read_back_rgba();
    EXPECT_FLOAT_EQ(px(img, 15, 0)[0], 0.25f);  // texel 1 of 4, not texel 3
}

}  // namespace
}  // namespace imgtool::render::raster
