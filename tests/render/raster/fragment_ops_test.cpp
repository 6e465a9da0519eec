// The fragment operations of OpenGL 2.1 §4.1 (issue 14): scissor, alpha test, stencil test and
// operations, blending with every factor, colour masks — against hand-computed values of the GL
// tables, and against Mesa's OpenGL (OSMesa) on the same scenes through one template (skipped
// with a message when OSMesa is missing).
#include <gtest/gtest.h>

#include "gl_compare_util.hpp"

namespace imgtool::render::raster {
namespace {

template <class GL>
void quad(GL& gl, float x0, float y0, float x1, float y1, float z, Vec4f c) {
    gl.color(c.x, c.y, c.z, c.w);
    gl.begin(Primitive::quads);
    gl.vertex(x0, y0, z);
    gl.vertex(x1, y0, z);
    gl.vertex(x1, y1, z);
    gl.vertex(x0, y1, z);
    gl.end();
}

// ---- hand-computed (no OSMesa needed) ----

const float* at(const Image& im, int x, int y) { return im.row_as<float>(im.height() - 1 - y) + 4 * x; }

TEST(RasterBlend, EveryFactorAgainstTheGlTable) {
    // Source (0.8, 0.4, 0.2, 0.6) over destination (0.2, 0.5, 1.0, 0.4), constant colour
    // (0.1, 0.2, 0.3, 0.5): C = Cs·S + Cd·D per table 4.1, clamped to [0, 1].
    const float cs[4] = {0.8f, 0.4f, 0.2f, 0.6f}, cd[4] = {0.2f, 0.5f, 1.0f, 0.4f};
    const float cc[4] = {0.1f, 0.2f, 0.3f, 0.5f};
    auto factor = [&](BlendFactor b, int k) -> float {
        switch (b) {
            case BlendFactor::zero: return 0;
            case BlendFactor::one: return 1;
            case BlendFactor::src_color: return cs[k];
            case BlendFactor::one_minus_src_color: return 1 - cs[k];
            case BlendFactor::dst_color: return cd[k];
            case BlendFactor::one_minus_dst_color: return 1 - cd[k];
            case BlendFactor::src_alpha: return cs[3];
            case BlendFactor::one_minus_src_alpha: return 1 - cs[3];
            case BlendFactor::dst_alpha: return cd[3];
            case BlendFactor::one_minus_dst_alpha: return 1 - cd[3];
            case BlendFactor::constant_color: return cc[k];
            case BlendFactor::one_minus_constant_color: return 1 - cc[k];
            case BlendFactor::constant_alpha: return cc[3];
            case BlendFactor::one_minus_constant_alpha: return 1 - cc[3];
            case BlendFactor::src_alpha_saturate: return k == 3 ? 1 : std::min(cs[3], 1 - cd[3]);
        }
        return -1;
    };
    for (int s = 0; s <= int(BlendFactor::src_alpha_saturate); ++s)
        for (int d = 0; d <= int(BlendFactor::one_minus_constant_alpha); ++d) {
            Context gl(4, 4);
            window_coordinates(gl);
            quad(gl, 0, 0, 4, 4, 0, {cd[0], cd[1], cd[2], cd[3]});
            gl.enable(Capability::blend);
            gl.blend_func(BlendFactor(s), BlendFactor(d));
            gl.blend_color(cc[0], cc[1], cc[2], cc[3]);
            quad(gl, 0, 0, 4, 4, 0, {cs[0], cs[1], cs[2], cs[3]});
            ASSERT_EQ(gl.get_error(), GlError::no_error);
            const Image img = gl.read_back_rgba();
            const float* p = at(img, 1, 1);
            for (int k = 0; k < 4; ++k) {
                const float want = std::clamp(cs[k] * factor(BlendFactor(s), k) + cd[k] * factor(BlendFactor(d), k), 0.0f, 1.0f);
                EXPECT_NEAR(p[k], want, 1e-6) << "src " << s << " dst " << d << " channel " << k;
            }
        }
    // The course's formula: Destination = (1 − Sα)·Destination + Sα·Source.
    Context gl(4, 4);
    window_coordinates(gl);
    quad(gl, 0, 0, 4, 4, 0, {0, 0, 1, 1});
    gl.enable(Capability::blend);
    gl.blend_func(BlendFactor::src_alpha, BlendFactor::one_minus_src_alpha);
    quad(gl, 0, 0, 4, 4, 0, {1, 0, 0, 0.25f});
    const Image img = gl.read_back_rgba();
    const float* p = at(img, 2, 2);
    EXPECT_FLOAT_EQ(p[0], 0.25f);
    EXPECT_FLOAT_EQ(p[2], 0.75f);
    // SRC_ALPHA_SATURATE is a source factor only.
    gl.blend_func(BlendFactor::one, BlendFactor::src_alpha_saturate);
    EXPECT_EQ(gl.get_error(), GlError::invalid_enum);
}

TEST(RasterStencil, EveryOperationAndTheWriteMask) {
    // Stored 200, ref 7: each op on pass (dppass), with write mask 0xff and 0x0f.
    struct Case { StencilOp op; int expect; };
    const Case cases[] = {{StencilOp::keep, 200}, {StencilOp::zero, 0}, {StencilOp::replace, 7},
                          {StencilOp::incr, 201}, {StencilOp::decr, 199}, {StencilOp::invert, 55},
                          {StencilOp::incr_wrap, 201}, {StencilOp::decr_wrap, 199}};
    for (const Case& c : cases)
        for (unsigned wmask : {0xffu, 0x0fu}) {
            Context gl(4, 4);
            window_coordinates(gl);
            gl.clear_stencil(200);
            gl.clear(stencil_buffer_bit);
            gl.enable(Capability::stencil_test);
            gl.stencil_func(CompareFunc::always, 7, 0xff);
            gl.stencil_op(StencilOp::keep, StencilOp::keep, c.op);
            gl.stencil_mask(wmask);
            quad(gl, 0, 0, 4, 4, 0, {1, 1, 1, 1});
            const int got = gl.read_stencil()[5];
            const int want = int((200u & ~wmask) | (unsigned(c.expect) & wmask));
            EXPECT_EQ(got, want) << int(c.op) << " mask " << wmask;
        }
    // Clamping and wrapping at the ends.
    Context gl(4, 4);
    window_coordinates(gl);
    gl.clear_stencil(255);
    gl.clear(stencil_buffer_bit);
    gl.enable(Capability::stencil_test);
    gl.stencil_op(StencilOp::keep, StencilOp::keep, StencilOp::incr);
    quad(gl, 0, 0, 2, 4, 0, {1, 1, 1, 1});
    gl.stencil_op(StencilOp::keep, StencilOp::keep, StencilOp::incr_wrap);
    quad(gl, 2, 0, 4, 4, 0, {1, 1, 1, 1});
    const auto st = gl.read_stencil();
    EXPECT_EQ(st[0], 255);  // incr clamps
    EXPECT_EQ(st[3], 0);    // incr_wrap wraps
}

TEST(RasterStencil, MaskLimitsDrawingAndFailOpsRun) {
    // Draw a 2×2 mask with REPLACE 1, then draw only where stencil == 1; sfail and dpfail ops
    // count the other fragments.
    Context gl(8, 8);
    window_coordinates(gl);
    gl.clear_stencil(0);
    gl.clear(stencil_buffer_bit | color_buffer_bit | depth_buffer_bit);
    gl.enable(Capability::stencil_test);
    gl.stencil_func(CompareFunc::always, 1, 0xff);
    gl.stencil_op(StencilOp::keep, StencilOp::keep, StencilOp::replace);
    gl.color_mask(false, false, false, false);
    quad(gl, 2, 2, 4, 4, 0, {1, 1, 1, 1});
    gl.color_mask(true, true, true, true);
    gl.stencil_func(CompareFunc::equal, 1, 0xff);
    gl.stencil_op(StencilOp::incr, StencilOp::keep, StencilOp::keep);  // sfail: 0 → 1 outside
    quad(gl, 0, 0, 8, 8, 0, {0, 1, 0, 1});
    const Image img = gl.read_back_rgba();
    int green = 0;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) green += at(img, x, y)[1] > 0;
    EXPECT_EQ(green, 4);
    EXPECT_GT(at(img, 3, 3)[1], 0);
    const auto st = gl.read_stencil();
    EXPECT_EQ(st[0], 1);  // outside the mask: sfail incremented 0 → 1
    EXPECT_EQ(gl.stats().fragments_discarded, 60u);
    // Depth fail op: with depth test LESS against a nearer surface.
    Context d(4, 4);
    window_coordinates(d);
    d.enable(Capability::depth_test);
    quad(d, 0, 0, 4, 4, 0.5f, {1, 1, 1, 1});  // nearer (ortho: z 0.5 → depth 0.25)
    d.enable(Capability::stencil_test);
    d.stencil_op(StencilOp::keep, StencilOp::replace, StencilOp::zero);
    d.stencil_func(CompareFunc::always, 9, 0xff);
    quad(d, 0, 0, 4, 4, 0, {1, 0, 0, 1});      // behind: depth fails everywhere
    EXPECT_EQ(d.read_stencil()[6], 9);
}

TEST(RasterAlphaTest, EveryFunctionDiscardsBeforeDepthAndStencil) {
    for (int f = 0; f <= int(CompareFunc::always); ++f)
        for (float alpha : {0.25f, 0.5f, 0.75f}) {
            Context gl(4, 4);
            window_coordinates(gl);
            gl.enable(Capability::alpha_test);
            gl.alpha_func(CompareFunc(f), 0.5f);
            gl.enable(Capability::depth_test);
            quad(gl, 0, 0, 4, 4, 0, {1, 0, 0, alpha});
            const bool pass = CompareFunc(f) == CompareFunc::always || (CompareFunc(f) == CompareFunc::less && alpha < 0.5f) ||
                              (CompareFunc(f) == CompareFunc::equal && alpha == 0.5f) ||
                              (CompareFunc(f) == CompareFunc::lequal && alpha <= 0.5f) ||
                              (CompareFunc(f) == CompareFunc::greater && alpha > 0.5f) ||
                              (CompareFunc(f) == CompareFunc::notequal && alpha != 0.5f) ||
                              (CompareFunc(f) == CompareFunc::gequal && alpha >= 0.5f);
            EXPECT_EQ(at(gl.read_back_rgba(), 1, 1)[0] > 0, pass) << f << " " << alpha;
            // a discarded fragment writes no depth either
            EXPECT_EQ(gl.read_depth()[5] < 1.0f, pass) << f << " " << alpha;
        }
}

TEST(RasterScissor, DrawsAndClearsOnlyInsideTheBox) {
    Context gl(16, 16);
    window_coordinates(gl);
    gl.enable(Capability::scissor_test);
    gl.scissor(4, 2, 6, 5);
    gl.clear_color(0, 0, 1, 1);
    gl.clear(color_buffer_bit);
    quad(gl, 0, 0, 16, 16, 0, {1, 0, 0, 1});
    const Image img = gl.read_back_rgba();
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const bool in = x >= 4 && x < 10 && y >= 2 && y < 7;
            EXPECT_EQ(at(img, x, y)[0] > 0, in) << x << "," << y;
            EXPECT_EQ(at(img, x, y)[3] > 0, in) << x << "," << y;  // the clear was scissored too
        }
}

// ---- against Mesa ----

class FragmentOps : public GlCompare {};

TEST_F(FragmentOps, BlendingMatchesMesa) {
    const BlendFactor pairs[][2] = {{BlendFactor::src_alpha, BlendFactor::one_minus_src_alpha},
                                    {BlendFactor::one, BlendFactor::one},
                                    {BlendFactor::dst_color, BlendFactor::zero},
                                    {BlendFactor::one_minus_dst_alpha, BlendFactor::src_color},
                                    {BlendFactor::constant_color, BlendFactor::one_minus_constant_alpha},
                                    {BlendFactor::src_alpha_saturate, BlendFactor::one}};
    for (const auto& bf : pairs) {
        auto scene = [&](auto& gl) {
            window_coordinates(gl);
            for (int i = 0; i < 6; ++i)
                quad(gl, 10.0f + 30 * i, 10, 70.0f + 30 * i, 200, 0, {palette(i).x, palette(i).y, palette(i).z, 0.5f});
            gl.enable(Capability::blend);
            gl.blend_func(bf[0], bf[1]);
            gl.blend_color(0.3f, 0.6f, 0.2f, 0.4f);
            for (int i = 0; i < 5; ++i) {
                const Vec4f c = palette(i + 7);
                quad(gl, 0, 20.0f + 40 * i, 256, 50.0f + 40 * i, 0, {c.x * 0.6f, c.y * 0.6f, c.z * 0.6f, 0.2f + 0.15f * i});
            }
            gl.disable(Capability::blend);
        };
        expect_close(render_both(scene), 1.0f / 255);
    }
}

TEST_F(FragmentOps, StencilMirrorAndAlphaTestMatchMesa) {
    // A stencil mask drawn with REPLACE, then geometry drawn only inside it (the course's mirror
    // through a stencil), and alpha-tested quads with a gradient of alpha.
    auto scene = [](auto& gl) {
        window_coordinates(gl);
        gl.clear_stencil(0);
        gl.clear(stencil_buffer_bit);
        gl.enable(Capability::stencil_test);
        gl.stencil_func(CompareFunc::always, 1, 0xff);
        gl.stencil_op(StencilOp::keep, StencilOp::keep, StencilOp::replace);
        gl.color_mask(false, false, false, false);
        gl.begin(Primitive::triangle_fan);
        gl.vertex(128, 128, 0);
        for (int i = 0; i <= 12; ++i)
            gl.vertex(float(grid(128 + 90 * std::cos(i * std::numbers::pi / 6))),
                      float(grid(128 + 60 * std::sin(i * std::numbers::pi / 6))), 0);
        gl.end();
        gl.color_mask(true, true, true, true);
        gl.stencil_func(CompareFunc::equal, 1, 0xff);
        gl.stencil_op(StencilOp::keep, StencilOp::keep, StencilOp::incr);
        for (int i = 0; i < 4; ++i) quad(gl, 20.0f * i, 10.0f * i, 200.0f + 10 * i, 240, 0, palette(i));
        gl.disable(Capability::stencil_test);
        gl.enable(Capability::alpha_test);
        gl.alpha_func(CompareFunc::gequal, 0.5f);
        gl.shade_model(ShadeModel::smooth);
        gl.begin(Primitive::quads);
        gl.color(1, 1, 0, 0); gl.vertex(0, 0, 0.5f);
        gl.color(1, 1, 0, 1); gl.vertex(256, 0, 0.5f);
        gl.color(1, 1, 0, 1); gl.vertex(256, 30, 0.5f);
        gl.color(1, 1, 0, 0); gl.vertex(0, 30, 0.5f);
        gl.end();
    };
    Renders r = render_both(scene);
    expect_close(r, 1.0f / 255);
}

TEST_F(FragmentOps, ScissorMatchesMesa) {
    auto scene = [](auto& gl) {
        window_coordinates(gl);
        gl.enable(Capability::scissor_test);
        gl.scissor(37, 21, 101, 150);
        gl.clear_color(0.2f, 0.3f, 0.4f, 1);
        gl.clear(color_buffer_bit);
        quad(gl, 0, 0, 256, 256, 0, {1, 0.5f, 0, 1});
    };
    expect_exact(render_both(scene));
}

}  // namespace
}  // namespace imgtool::render::raster
