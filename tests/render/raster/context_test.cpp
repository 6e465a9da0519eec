// The Context and its pipeline: the fill rule (a tessellated mesh covers every pixel exactly
// once), every primitive type, GL's provoking vertex, stack errors, display lists, culling and
// polygon modes, the depth test and its precision, perspective-correct interpolation (where
// affine interpolation is measurably wrong), thread-count and SIMD independence, random
// triangles that never write outside the viewport, and the skip statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pixel_space.hpp"
#include "render/raster/context.hpp"

namespace imgtool::render::raster {
namespace {

using test::count_lit;
using test::pixel_space;
using test::px;

TEST(RasterFillRule, JitteredMeshCoversEveryPixelExactlyOnce) {
    // A 13 × 11 grid over the whole window with interior vertices jittered to sub-pixel
    // positions (and some exactly on pixel centres): every pixel centre lies in exactly one
    // triangle, so the covered-sample count is W·H (no crack: fewer; no double hit: more).
    for (int tile : {8, 64}) {
        ContextOptions o;
        o.tile = tile;
        Context gl(97, 61, o);
        pixel_space(gl);
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> jitter(-2.3f, 2.3f);
        const int nx = 13, ny = 11;
        std::vector<float> pos;
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i) {
                float x = 97.0f * i / nx, y = 61.0f * j / ny;
                if (i > 0 && i < nx && j > 0 && j < ny) {
                    if ((i + j) % 4 == 0) {
                        x = std::floor(x) + 0.5f;  // exactly on a pixel centre
                        y = std::floor(y) + 0.5f;
                    } else {
                        x += jitter(rng);
                        y += jitter(rng);
                    }
                }
                pos.insert(pos.end(), {x, y, 0});
            }
        std::vector<std::uint32_t> idx;
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const std::uint32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
                // alternate the diagonal so both orientations of shared edges occur
                if ((i + j) % 2) idx.insert(idx.end(), {a, b, d, a, d, c});
                else idx.insert(idx.end(), {a, b, c, b, d, c});
            }
        gl.color(1, 1, 1);
        gl.vertex_pointer(3, pos.data());
        gl.draw_elements(Primitive::triangles, int(idx.size()), idx.data());
        Image img = gl.read_back_rgba();
        EXPECT_EQ(gl.stats().samples_covered, std::uint64_t(97 * 61)) << "tile " << tile;
        EXPECT_EQ(count_lit(img), 97 * 61);
    }
}

TEST(RasterFillRule, TopLeftRuleOnPixelCentres) {
    // A square split into two triangles with edges exactly through pixel centres, x = 2.5 and
    // 6.5, y = 3.5 and 7.5: the left edge owns its centres, the right one does not; of the
    // horizontal ones the bottom edge in GL's y-up window coordinates (the top one in memory
    // order, as Mesa counts it) owns them.
    Context gl(10, 10);
    pixel_space(gl);
    gl.begin(Primitive::quads);
    gl.vertex(2.5f, 3.5f, 0);
    gl.vertex(6.5f, 3.5f, 0);
    gl.vertex(6.5f, 7.5f, 0);
    gl.vertex(2.5f, 7.5f, 0);
    gl.end();
    Image img = gl.read_back_rgba();
    EXPECT_EQ(count_lit(img), 16);
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) {
            const bool inside = x >= 2 && x < 6 && y >= 3 && y < 7;
            EXPECT_EQ(px(img, x, y)[0] > 0, inside) << x << "," << y;
        }
}

// Every filled mode drawing the same 8 × 6 pixel rectangle covers exactly its 48 pixels.
TEST(RasterPrimitives, EveryPolygonModeCoversTheSameRectangle) {
    const float x0 = 1, y0 = 2, x1 = 9, y1 = 8;
    auto rect = [&](Context& gl, Primitive p) {
        gl.begin(p);
        switch (p) {
            case Primitive::triangles:
                gl.vertex(x0, y0, 0); gl.vertex(x1, y0, 0); gl.vertex(x1, y1, 0);
                gl.vertex(x0, y0, 0); gl.vertex(x1, y1, 0); gl.vertex(x0, y1, 0);
                break;
            case Primitive::triangle_strip:
                gl.vertex(x0, y0, 0); gl.vertex(x1, y0, 0); gl.vertex(x0, y1, 0); gl.vertex(x1, y1, 0);
                break;
            case Primitive::triangle_fan:
            case Primitive::quads:
            case Primitive::polygon:
                gl.vertex(x0, y0, 0); gl.vertex(x1, y0, 0); gl.vertex(x1, y1, 0); gl.vertex(x0, y1, 0);
                break;
            case Primitive::quad_strip:
                gl.vertex(x0, y0, 0); gl.vertex(x1, y0, 0); gl.vertex(x0, y1, 0); gl.vertex(x1, y1, 0);
                break;
            default: break;
        }
        gl.end();
    };
    for (Primitive p : {Primitive::triangles, Primitive::triangle_strip, Primitive::triangle_fan,
                        Primitive::quads, Primitive::quad_strip, Primitive::polygon}) {
        Context gl(12, 12);
        pixel_space(gl);
        gl.enable(Capability::cull_face);  // every mode must keep counter-clockwise winding
        rect(gl, p);
        Image img = gl.read_back_rgba();
        EXPECT_EQ(count_lit(img), 48) << int(p);
        EXPECT_EQ(gl.stats().triangles_culled, 0u) << int(p);
    }
}

TEST(RasterPrimitives, PointsLinesStripsAndLoops) {
    Context gl(16, 16);
    pixel_space(gl);
    gl.begin(Primitive::points);
    gl.vertex(3.2f, 4.7f, 0);   // pixel (3, 4)
    gl.vertex(10.9f, 1.1f, 0);  // pixel (10, 1)
    gl.end();
    Image img = gl.read_back_rgba();
    EXPECT_EQ(count_lit(img), 2);
    EXPECT_GT(px(img, 3, 4)[0], 0);
    EXPECT_GT(px(img, 10, 1)[0], 0);

    // Bresenham from pixel (1, 1) to (11, 5): 10 steps in x (the last pixel is not drawn), y
    // rises by 4: the midpoint decisions give y = 1,1,2,2,3,3,3,4,4,5 — hand-computed from
    // D = 2Δy − Δx = −2, then D += 2Δy = 8 or D += 2Δy − 2Δx = −12 (the rounded true line
    // y = 1 + 0.4·(x − 1)).
    gl.clear(color_buffer_bit);
    gl.begin(Primitive::lines);
    gl.vertex(1.5f, 1.5f, 0);
    gl.vertex(11.5f, 5.5f, 0);
    gl.end();
    img = gl.read_back_rgba();
    const int expect_y[10] = {1, 1, 2, 2, 3, 3, 3, 4, 4, 5};
    int on = 0;
    for (int x = 1; x <= 10; ++x) {
        bool found = false;
        for (int y = 0; y < 16; ++y)
            if (px(img, x, y)[0] > 0) {
                EXPECT_EQ(y, expect_y[x - 1]) << "x=" << x;
                found = true;
                ++on;
            }
        EXPECT_TRUE(found) << "x=" << x;
    }
    EXPECT_EQ(on, 10);
    EXPECT_EQ(count_lit(img), 10);

    // A line loop around a square of side 6 draws its 4·6 boundary pixels once each; the strip
    // leaves out the closing side.
    for (Primitive p : {Primitive::line_strip, Primitive::line_loop}) {
        gl.clear(color_buffer_bit);
        gl.begin(p);
        gl.vertex(2.5f, 2.5f, 0);
        gl.vertex(8.5f, 2.5f, 0);
        gl.vertex(8.5f, 8.5f, 0);
        gl.vertex(2.5f, 8.5f, 0);
        gl.end();
        img = gl.read_back_rgba();
        EXPECT_EQ(count_lit(img), p == Primitive::line_loop ? 24 : 18) << int(p);
    }
    // Point size 3: a 3 × 3 square.
    gl.clear(color_buffer_bit);
    gl.point_size(3);
    gl.begin(Primitive::points);
    gl.vertex(7.5f, 7.5f, 0);
    gl.end();
    img = gl.read_back_rgba();
    EXPECT_EQ(count_lit(img), 9);
    EXPECT_GT(px(img, 6, 6)[0], 0);
    EXPECT_GT(px(img, 8, 8)[0], 0);
}

TEST(RasterPrimitives, FlatShadingUsesGlsProvokingVertex) {
    // Triangle strip: triangle i takes the colour of vertex i + 2; polygon: of vertex 0; quads:
    // of the 4th vertex (OpenGL 2.1 table 2.8).
    struct Case { Primitive p; int provoking_colour; };
    for (Case c : {Case{Primitive::triangles, 2}, Case{Primitive::triangle_fan, 2},
                   Case{Primitive::polygon, 0}, Case{Primitive::quads, 3}}) {
        Context gl(12, 12);
        pixel_space(gl);
        gl.shade_model(ShadeModel::flat);
        gl.begin(c.p);
        const float colours[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}};
        const float v[4][2] = {{1, 1}, {11, 1}, {11, 11}, {1, 11}};
        const int n = c.p == Primitive::triangles ? 3 : 4;
        for (int i = 0; i < n; ++i) {
            gl.color(colours[i][0], colours[i][1], colours[i][2]);
            gl.vertex(v[i][0], v[i][1], 0);
        }
        gl.end();
        Image img = gl.read_back_rgba();
        const float* p = px(img, 9, 3);  // inside the first triangle
        for (int k = 0; k < 3; ++k) EXPECT_EQ(p[k], colours[c.provoking_colour][k]) << int(c.p);
    }
    // Strip: the second triangle (vertices 1, 2, 3) takes vertex 3's colour.
    Context gl(12, 12);
    pixel_space(gl);
    gl.shade_model(ShadeModel::flat);
    gl.begin(Primitive::triangle_strip);
    gl.color(1, 0, 0); gl.vertex(1, 1, 0);
    gl.color(0, 1, 0); gl.vertex(11, 1, 0);
    gl.color(0, 0, 1); gl.vertex(1, 11, 0);
    gl.color(1, 1, 0); gl.vertex(11, 11, 0);
    gl.end();
    Image img = gl.read_back_rgba();
    EXPECT_EQ(px(img, 2, 2)[2], 1.0f);   // first triangle: vertex 2 (blue)
    EXPECT_EQ(px(img, 10, 10)[0], 1.0f); // second: vertex 3 (yellow)
    EXPECT_EQ(px(img, 10, 10)[1], 1.0f);
}

TEST(RasterState, MatrixStackOverflowAndUnderflowAreErrorsThatChangeNothing) {
    Context gl(4, 4);
    gl.matrix_mode(MatrixMode::modelview);
    gl.translate(1, 2, 3);
    for (int i = 1; i < 32; ++i) gl.push_matrix();
    EXPECT_EQ(gl.get_error(), GlError::no_error);
    gl.push_matrix();
    EXPECT_EQ(gl.get_error(), GlError::stack_overflow);
    EXPECT_EQ(gl.get_error(), GlError::no_error);  // get_error clears
    EXPECT_EQ(gl.matrix(MatrixMode::modelview)(0, 3), 1.0);
    for (int i = 1; i < 32; ++i) gl.pop_matrix();
    EXPECT_EQ(gl.get_error(), GlError::no_error);
    gl.pop_matrix();
    EXPECT_EQ(gl.get_error(), GlError::stack_underflow);
    EXPECT_EQ(gl.matrix(MatrixMode::modelview)(1, 3), 2.0);
    gl.matrix_mode(MatrixMode::projection);
    for (int i = 1; i < 4; ++i) gl.push_matrix();
    gl.push_matrix();
    EXPECT_EQ(gl.get_error(), GlError::stack_overflow);
    // Errors inside begin/end, bad enums and values.
    gl.begin(Primitive::triangles);
    gl.translate(1, 0, 0);
    EXPECT_EQ(gl.get_error(), GlError::invalid_operation);
    gl.end();
    gl.end();
    EXPECT_EQ(gl.get_error(), GlError::invalid_operation);
    gl.enable_light(8);
    EXPECT_EQ(gl.get_error(), GlError::invalid_enum);
    gl.frustum(0, 1, 0, 1, 0, 1);  // near must be > 0
    EXPECT_EQ(gl.get_error(), GlError::invalid_value);
    gl.light_spot(0, {0, 0, -1}, 0, 95);
    EXPECT_EQ(gl.get_error(), GlError::invalid_value);
}

TEST(RasterDisplayLists, RecordAndReplayDrawTheSamePixels) {
    auto draw = [](Context& gl) {
        gl.push_matrix();
        gl.translate(3, 2, 0);
        gl.begin(Primitive::triangles);
        gl.color(0.5f, 0.25f, 1);
        gl.vertex(0, 0, 0);
        gl.vertex(6, 0, 0);
        gl.vertex(0, 6, 0);
        gl.end();
        gl.pop_matrix();
    };
    Context direct(16, 16), listed(16, 16);
    pixel_space(direct);
    pixel_space(listed);
    draw(direct);
    const unsigned list = listed.gen_lists(1);
    listed.new_list(list, false);  // COMPILE: nothing is drawn now
    draw(listed);
    listed.end_list();
    EXPECT_EQ(count_lit(listed.read_back_rgba()), 0);
    EXPECT_TRUE(listed.is_list(list));
    listed.call_list(list);
    Image a = direct.read_back_rgba(), b = listed.read_back_rgba();
    ASSERT_GT(count_lit(a), 10);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x)
            for (int k = 0; k < 4; ++k) EXPECT_EQ(px(a, x, y)[k], px(b, x, y)[k]);
    EXPECT_EQ(listed.matrix(MatrixMode::modelview)(0, 3), 0.0);  // push/pop replayed too

    // Vertex arrays are dereferenced when the list is compiled.
    Context gl(16, 16);
    pixel_space(gl);
    std::vector<float> pos = {1, 1, 0, 9, 1, 0, 1, 9, 0};
    gl.vertex_pointer(3, pos.data());
    const unsigned l2 = gl.gen_lists(1);
    gl.new_list(l2, true);  // COMPILE_AND_EXECUTE draws now as well
    gl.draw_arrays(Primitive::triangles, 0, 3);
    gl.end_list();
    const int first = count_lit(gl.read_back_rgba());
    EXPECT_GT(first, 20);
    pos = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // changing the array must not change the list
    gl.clear(color_buffer_bit);
    gl.call_list(l2);
    EXPECT_EQ(count_lit(gl.read_back_rgba()), first);
    gl.delete_lists(l2, 1);
    EXPECT_FALSE(gl.is_list(l2));
}

TEST(RasterCulling, FrontFaceCullFaceAndPolygonMode) {
    auto tri = [](Context& gl, bool ccw) {
        gl.begin(Primitive::triangles);
        gl.vertex(1, 1, 0);
        if (ccw) { gl.vertex(9, 1, 0); gl.vertex(1, 9, 0); }
        else { gl.vertex(1, 9, 0); gl.vertex(9, 1, 0); }
        gl.end();
    };
    for (bool ccw : {true, false}) {
        for (Face f : {Face::back, Face::front, Face::front_and_back}) {
            Context gl(12, 12);
            pixel_space(gl);
            gl.enable(Capability::cull_face);
            gl.cull_face(f);
            tri(gl, ccw);
            const bool front = ccw;
            const bool culled = f == Face::front_and_back || (f == Face::back) != front;
            EXPECT_EQ(count_lit(gl.read_back_rgba()) > 0, !culled) << ccw << int(f);
            EXPECT_EQ(gl.stats().triangles_culled, culled ? 1u : 0u);
        }
    }
    // front_face(cw) swaps the meaning.
    Context gl(12, 12);
    pixel_space(gl);
    gl.enable(Capability::cull_face);
    gl.front_face(FrontFace::cw);
    tri(gl, true);
    EXPECT_EQ(count_lit(gl.read_back_rgba()), 0);
    // Polygon mode line: a quad draws its 4 edges only (no diagonal), point: its corners.
    Context q(12, 12);
    pixel_space(q);
    q.polygon_mode(Face::front_and_back, PolygonMode::line);
    q.begin(Primitive::quads);
    q.vertex(2.5f, 2.5f, 0); q.vertex(8.5f, 2.5f, 0); q.vertex(8.5f, 8.5f, 0); q.vertex(2.5f, 8.5f, 0);
    q.end();
    EXPECT_EQ(count_lit(q.read_back_rgba()), 24);
    q.clear(color_buffer_bit);
    q.polygon_mode(Face::front_and_back, PolygonMode::point);
    q.begin(Primitive::polygon);
    q.vertex(2.5f, 2.5f, 0); q.vertex(8.5f, 2.5f, 0); q.vertex(8.5f, 8.5f, 0); q.vertex(2.5f, 8.5f, 0);
    q.end();
    EXPECT_EQ(count_lit(q.read_back_rgba()), 4);
}

TEST(RasterDepth, AllEightCompareFunctionsAndTheWriteMask) {
    // A far quad (z = 0.5 → window 0.25 with ortho near −1, far 1 ... depth = (1 − z)/2 here)
    // is drawn first, then a near one; which colour wins follows the function.
    struct Case { CompareFunc f; bool second_wins_nearer; bool second_wins_equal; };
    const Case cases[] = {{CompareFunc::never, false, false},  {CompareFunc::less, true, false},
                          {CompareFunc::equal, false, true},   {CompareFunc::lequal, true, true},
                          {CompareFunc::greater, false, false}, {CompareFunc::notequal, true, false},
                          {CompareFunc::gequal, false, true},  {CompareFunc::always, true, true}};
    for (const Case& c : cases) {
        for (bool equal : {false, true}) {
            Context gl(8, 8);
            pixel_space(gl);
            gl.enable(Capability::depth_test);
            auto quad = [&](float z, float r) {
                gl.color(r, 1 - r, 0);
                gl.begin(Primitive::quads);
                gl.vertex(0, 0, z); gl.vertex(8, 0, z); gl.vertex(8, 8, z); gl.vertex(0, 8, z);
                gl.end();
            };
            gl.depth_func(CompareFunc::always);
            quad(0.0f, 0);  // window depth 0.5 (ortho maps z_eye 0 to the middle)
            gl.depth_func(c.f);
            quad(equal ? 0.0f : 0.5f, 1);  // z_eye 0.5 is nearer (ortho looks down −z)
            const bool wins = equal ? c.second_wins_equal : c.second_wins_nearer;
            Image img = gl.read_back_rgba();
            EXPECT_EQ(px(img, 4, 4)[0], wins ? 1.0f : 0.0f) << int(c.f) << " equal=" << equal;
        }
    }
    // depth_mask(false): the depth buffer keeps the first value.
    Context gl(8, 8);
    pixel_space(gl);
    gl.enable(Capability::depth_test);
    gl.depth_mask(false);
    gl.begin(Primitive::triangles);
    gl.vertex(0, 0, 0.5f); gl.vertex(8, 0, 0.5f); gl.vertex(0, 8, 0.5f);
    gl.end();
    EXPECT_EQ(gl.read_depth()[7 * 8 + 0], 1.0f);
}

TEST(RasterDepth, PrecisionSeparatesCloseSurfacesAtDistance) {
    // Perspective near 0.1, far 100: two parallel quads 0.5 % of their distance apart at z = −20
    // resolve correctly whichever is drawn first.
    for (bool near_first : {true, false}) {
        Context gl(16, 16);
        gl.matrix_mode(MatrixMode::projection);
        gl.perspective(40, 1, 0.1, 100);
        gl.matrix_mode(MatrixMode::modelview);
        gl.clear(color_buffer_bit | depth_buffer_bit);
        gl.enable(Capability::depth_test);
        auto quad = [&](float z, float r) {
            gl.color(r, 0, 1 - r);
            gl.begin(Primitive::quads);
            gl.vertex(-50, -50, z); gl.vertex(50, -50, z); gl.vertex(50, 50, z); gl.vertex(-50, 50, z);
            gl.end();
        };
        if (near_first) { quad(-20.0f, 1); quad(-20.1f, 0); }
        else { quad(-20.1f, 0); quad(-20.0f, 1); }
        Image img = gl.read_back_rgba();
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) ASSERT_EQ(px(img, x, y)[0], 1.0f) << x << "," << y;
    }
}

TEST(RasterInterpolation, PerspectiveCorrectWhereAffineIsMeasurablyWrong) {
    // A floor quad from z = −1 to z = −9 under a perspective camera, colour red 0 at the near
    // edge and 1 at the far edge. Along the screen-space vertical through the middle, the
    // course's α(β) = β·z1 / ((1 − β)·z2 + β·z1) gives the true parameter; affine
    // interpolation would give β itself.
    const int W = 64, H = 64;
    Context gl(W, H);
    gl.matrix_mode(MatrixMode::projection);
    gl.frustum(-1, 1, -1, 1, 1, 20);
    gl.matrix_mode(MatrixMode::modelview);
    gl.clear(color_buffer_bit);
    gl.begin(Primitive::quads);
    gl.color(0, 0, 1); gl.vertex(-1, -1, -1);
    gl.color(0, 0, 1); gl.vertex(1, -1, -1);
    gl.color(1, 0, 0); gl.vertex(9, -1, -9);
    gl.color(1, 0, 0); gl.vertex(-9, -1, -9);
    gl.end();
    Image img = gl.read_back_rgba();
    // Window rows: y_ndc = −1/(−z) = −1/z_dist → near edge (z = 1) at y_ndc = −1 (row 0), far
    // edge (z = 9) at y_ndc = −1/9. Screen parameter β from near to far edge at a row centre.
    const double y_near = -1.0, y_far = -1.0 / 9;
    double worst_ours = 0, worst_affine = 0;
    for (int row = 2; row < 26; ++row) {
        const double y_ndc = (row + 0.5) / H * 2 - 1;
        if (y_ndc >= y_far) break;
        const double beta = (y_ndc - y_near) / (y_far - y_near);
        const double z1 = 1, z2 = 9;  // distances of the near and far edge
        const double alpha = beta * z1 / ((1 - beta) * z2 + beta * z1);
        const float red = px(img, W / 2, row)[0];
        worst_ours = std::max(worst_ours, std::abs(red - alpha));
        worst_affine = std::max(worst_affine, std::abs(beta - alpha));
    }
    EXPECT_LT(worst_ours, 2e-3);
    EXPECT_GT(worst_affine, 0.2);  // affine is wrong by far more than any tolerance
}

// A lit sphere-like mesh drawn with the given options (for determinism and SIMD tests).
Image lit_scene(ContextOptions o, Shading shading, RasterStats* stats = nullptr) {
    Context gl(123, 77, o);
    gl.matrix_mode(MatrixMode::projection);
    gl.perspective(50, 123.0 / 77, 0.5, 50);
    gl.matrix_mode(MatrixMode::modelview);
    gl.look_at({0.3, 0.4, 4}, {0, 0, 0}, {0, 1, 0});
    gl.clear_color(0.1f, 0.1f, 0.2f, 1);
    gl.clear(color_buffer_bit | depth_buffer_bit);
    gl.enable(Capability::depth_test);
    gl.enable(Capability::lighting);
    gl.enable(Capability::cull_face);
    gl.enable_light(0);
    gl.light_position(0, {2, 3, 4, 1});
    gl.material_specular(Face::front_and_back, {0.5f, 0.5f, 0.5f, 1});
    gl.material_shininess(Face::front_and_back, 20);
    gl.shading(shading);
    std::vector<float> pos, nrm;
    std::vector<std::uint32_t> idx;
    const int nu = 40, nv = 20;
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
            const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
            const float x = float(std::sin(th) * std::cos(ph)), y = float(std::cos(th)), z = float(std::sin(th) * std::sin(ph));
            pos.insert(pos.end(), {1.3f * x, 1.3f * y, 1.3f * z});
            nrm.insert(nrm.end(), {x, y, z});
        }
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const std::uint32_t a = j * (nu + 1) + i, b = a + 1, c = a + nu + 1, d = c + 1;
            idx.insert(idx.end(), {a, c, b, b, c, d});
        }
    gl.vertex_pointer(3, pos.data());
    gl.normal_pointer(nrm.data());
    gl.draw_elements(Primitive::triangles, int(idx.size()), idx.data());
    Image img = gl.read_back_rgba();
    if (stats) *stats = gl.stats();
    return img;
}

bool same_pixels(const Image& a, const Image& b) {
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width() * 4; ++x)
            if (a.row_as<float>(y)[x] != b.row_as<float>(y)[x]) return false;
    return true;
}

TEST(RasterDeterminism, IdenticalPixelsForAnyThreadCountAndTileSize) {
    for (Shading s : {Shading::gouraud, Shading::phong}) {
        ContextOptions o;
        o.threads = 1;
        const Image one = lit_scene(o, s);
        o.threads = 2;
        EXPECT_TRUE(same_pixels(one, lit_scene(o, s)));
        o.threads = 3;
        o.tile = 16;
        EXPECT_TRUE(same_pixels(one, lit_scene(o, s)));
        o.samples = 4;
        const Image ms2 = lit_scene(o, s);
        o.threads = 1;
        EXPECT_TRUE(same_pixels(ms2, lit_scene(o, s)));
    }
}

TEST(RasterSimd, VectorAndScalarKernelsDrawTheSamePicture) {
    // Both kernels (vertex transform, span coverage and depth) compute the same operations in
    // the same order, so the pictures are bit-identical.
    for (int samples : {1, 4}) {
        ContextOptions o;
        o.samples = samples;
        o.simd = false;
        const Image scalar = lit_scene(o, Shading::gouraud);
        o.simd = true;
        EXPECT_TRUE(same_pixels(scalar, lit_scene(o, Shading::gouraud))) << samples;
    }
}

TEST(RasterSkips, CullingBeforeLightingAndFlatLightsOnlyProvokingVertices) {
    RasterStats g, f;
    ContextOptions o;
    lit_scene(o, Shading::gouraud, &g);
    lit_scene(o, Shading::flat, &f);
    // Seen from 4 radii' distance, (1 − r/d)/2 ≈ 34 % of a sphere faces away.
    EXPECT_GT(g.triangles_culled, g.triangles_in / 4);
    EXPECT_LT(g.vertices_lit, std::uint64_t(41 * 21));  // back-facing vertices are never lit
    EXPECT_GT(g.vertices_lit, 0u);
    EXPECT_LT(f.vertices_lit, g.vertices_lit);          // flat: one vertex per triangle
    EXPECT_GT(g.fragments_shaded, 1000u);
}

TEST(RasterSkips, NoLightingMathWhenNoLightReachesTheMaterial) {
    // Light 0 is on but black: the colour is emission + ambient · light-model ambient =
    // 0.2 · 0.2 (GL's defaults), and no vertex is lit.
    for (Shading s : {Shading::gouraud, Shading::phong}) {
        Context gl(8, 8);
        pixel_space(gl);
        gl.enable(Capability::lighting);
        gl.enable_light(0);
        gl.light_diffuse(0, {0, 0, 0, 1});
        gl.light_specular(0, {0, 0, 0, 1});
        gl.shading(s);
        gl.begin(Primitive::triangles);
        gl.normal(0, 0, 1);
        gl.vertex(0, 0, 0); gl.vertex(8, 0, 0); gl.vertex(0, 8, 0);
        gl.end();
        Image img = gl.read_back_rgba();
        EXPECT_FLOAT_EQ(px(img, 1, 1)[0], 0.2f * 0.2f);
        EXPECT_EQ(gl.stats().vertices_lit, 0u);
        // A light that does reach it is evaluated.
        gl.light_diffuse(0, {1, 1, 1, 1});
        gl.begin(Primitive::triangles);
        gl.vertex(0, 0, 0); gl.vertex(8, 0, 0); gl.vertex(0, 8, 0);
        gl.end();
        gl.finish();
        EXPECT_EQ(gl.stats().vertices_lit, s == Shading::phong ? 0u : 3u);
    }
}

TEST(RasterRobustness, RandomTrianglesNeverWriteOutsideTheViewport) {
    // Random triangles in clip space, many crossing the near plane, behind the eye or far
    // outside, drawn into a viewport inside a larger framebuffer: pixels outside stay clear,
    // nothing is NaN.
    Context gl(64, 48);
    gl.viewport(10, 8, 40, 30);
    gl.matrix_mode(MatrixMode::projection);
    gl.perspective(60, 4.0 / 3, 0.1, 10);
    gl.matrix_mode(MatrixMode::modelview);
    gl.clear_color(0, 0, 0, 0);
    gl.clear(color_buffer_bit | depth_buffer_bit);
    gl.enable(Capability::depth_test);
    std::mt19937 rng(1234);
    std::uniform_real_distribution<float> u(-30, 30), c(0, 1);
    gl.begin(Primitive::triangles);
    for (int i = 0; i < 3000; ++i) {
        gl.color(c(rng), c(rng), c(rng));
        gl.vertex(u(rng), u(rng), u(rng));
        gl.vertex(u(rng), u(rng), u(rng) * 0.1f, i % 7 == 0 ? 1e-7f : 1.0f);
        gl.vertex(u(rng) * 1e-3f, u(rng) * 1e-3f, -0.1f + u(rng) * 1e-4f);
    }
    gl.end();
    Image img = gl.read_back_rgba();
    int inside = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) {
            const float* p = px(img, x, y);
            for (int k = 0; k < 4; ++k) ASSERT_TRUE(std::isfinite(p[k]));
            const bool in_vp = x >= 10 && x < 50 && y >= 8 && y < 38;
            if (!in_vp) {
                ASSERT_EQ(p[3], 0.0f) << "written outside the viewport at " << x << "," << y;
            }
            inside += p[3] > 0;
        }
    EXPECT_GT(inside, 100);
    EXPECT_GT(gl.stats().triangles_clipped, 100u);
}

TEST(RasterViewport, WindowToViewportMappingAndDepthRange) {
    // The course's p'_x = x_min^V + (x_max^V − x_min^V)/(x_max^W − x_min^W)·(p_x − x_min^W) with
    // the window [−1, 1] (NDC) and the viewport (10, 20, 40 × 30): NDC (0.5, −0.5) lands at
    // x = 10 + 40/2·1.5 = 40, y = 20 + 30/2·0.5 = 27.5 → pixel (40, 27).
    Context gl(64, 64);
    gl.clear(color_buffer_bit | depth_buffer_bit);
    gl.viewport(10, 20, 40, 30);
    gl.depth_range(0.25, 0.75);
    gl.enable(Capability::depth_test);
    gl.depth_func(CompareFunc::always);
    gl.begin(Primitive::points);
    gl.vertex(0.5f, -0.5f, 0.5f);   // z_ndc 0.5 → window depth 0.25·0.5 + 0.5 = 0.625
    gl.vertex(-1.0f, -1.0f, -1.0f); // the viewport's lower-left corner, depth = near = 0.25
    gl.end();
    Image img = gl.read_back_rgba();
    EXPECT_EQ(count_lit(img), 2);
    EXPECT_GT(px(img, 40, 27)[0], 0);
    EXPECT_GT(px(img, 10, 20)[0], 0);
    const std::vector<float> depth = gl.read_depth();
    EXPECT_FLOAT_EQ(depth[std::size_t(63 - 27) * 64 + 40], 0.625f);  // (f − n)/2·z + (n + f)/2
    EXPECT_FLOAT_EQ(depth[std::size_t(63 - 20) * 64 + 10], 0.25f);
}

TEST(RasterFeedback, ReturnsClippedWindowSpacePrimitivesAndDrawsNothing) {
    Context gl(20, 10);
    pixel_space(gl);
    std::vector<FeedbackPrimitive> prims;
    gl.feedback(&prims);
    gl.shade_model(ShadeModel::flat);
    gl.begin(Primitive::quads);  // half outside on the right: clipped at x = 20
    gl.color(0.5f, 0, 0); gl.vertex(10, 2, 0);
    gl.vertex(30, 2, 0);
    gl.vertex(30, 8, 0);
    gl.color(0, 0, 1); gl.vertex(10, 8, 0);  // provoking (4th) vertex: blue
    gl.end();
    gl.begin(Primitive::lines);
    gl.vertex(1, 1, 0);
    gl.vertex(5, 1, 0);
    gl.end();
    gl.feedback(nullptr);
    EXPECT_EQ(count_lit(gl.read_back_rgba()), 0);
    // The quad's triangles (a, b, c) and (a, c, d) clipped at x = 20: a triangle and a
    // quadrilateral (fanned into two triangles), then the line.
    ASSERT_EQ(prims.size(), 4u);
    double area = 0;
    for (int i = 0; i < 3; ++i) {
        const FeedbackPrimitive& p = prims[i];
        EXPECT_EQ(p.kind, FeedbackPrimitive::Kind::triangle);
        for (int k = 0; k < 3; ++k) {
            EXPECT_LE(p.window[k].x, 20.0f);
            EXPECT_GE(p.window[k].x, 10.0f);
            EXPECT_EQ(p.color[k].z, 1.0f);  // flat: the provoking vertex's colour
        }
        area += 0.5 * ((p.window[1].x - p.window[0].x) * (p.window[2].y - p.window[0].y) -
                       (p.window[2].x - p.window[0].x) * (p.window[1].y - p.window[0].y));
    }
    EXPECT_NEAR(area, 10.0 * 6.0, 1e-3);  // the visible 10 × 6 part, counter-clockwise
    EXPECT_EQ(prims[3].kind, FeedbackPrimitive::Kind::line);
    EXPECT_FLOAT_EQ(prims[3].window[1].x, 5.0f);
    // Rendering again after feedback mode.
    gl.color(1, 1, 1);
    gl.begin(Primitive::triangles);
    gl.vertex(1, 1, 0); gl.vertex(9, 1, 0); gl.vertex(1, 9, 0);
    gl.end();
    EXPECT_GT(count_lit(gl.read_back_rgba()), 0);
}

TEST(RasterAccum, EveryOperationAndJitteredAntiAliasing) {
    Context gl(4, 4);
    pixel_space(gl);
    gl.clear_color(0.5f, 0.25f, 1, 1);
    gl.clear(color_buffer_bit);
    gl.clear_accum(0.1f, 0.1f, 0.1f, 0.1f);
    gl.clear(accum_buffer_bit);
    gl.accum(AccumOp::accum, 0.5f);  // 0.1 + 0.5·c
    gl.accum(AccumOp::mult, 2.0f);   // ·2
    gl.accum(AccumOp::add, -0.1f);   // −0.1
    gl.accum(AccumOp::ret, 0.5f);    // colour = 0.5·acc = 0.5·(2·(0.1 + 0.5c) − 0.1) = 0.05 + 0.5c
    const Image first = gl.read_back_rgba();
    const float* p = px(first, 1, 1);
    EXPECT_NEAR(p[0], 0.05f + 0.25f, 1e-6);
    EXPECT_NEAR(p[1], 0.05f + 0.125f, 1e-6);
    EXPECT_NEAR(p[2], 0.05f + 0.5f, 1e-6);
    gl.accum(AccumOp::load, 1.0f);
    gl.accum(AccumOp::ret, 4.0f);  // clamped to 1
    EXPECT_FLOAT_EQ(px(gl.read_back_rgba(), 1, 1)[2], 1.0f);
    // Anti-aliasing: 4 passes with the half-covered edge pixel jittered average to ~0.5.
    Context aa(8, 8);
    aa.clear_accum(0, 0, 0, 0);
    aa.clear(accum_buffer_bit);
    const float jitter[4][2] = {{0.125f, 0.375f}, {0.375f, -0.125f}, {-0.125f, -0.375f}, {-0.375f, 0.125f}};
    for (const auto& j : jitter) {
        pixel_space(aa);
        aa.translate(j[0], j[1], 0);
        aa.begin(Primitive::triangles);
        aa.vertex(0, 0, 0); aa.vertex(4.5f, 0, 0); aa.vertex(4.5f, 8, 0);  // right edge x = 4.5: through pixel 4's centre
        aa.end();
        aa.accum(AccumOp::accum, 0.25f);
    }
    aa.accum(AccumOp::ret, 1.0f);
    const Image img = aa.read_back_rgba();
    EXPECT_FLOAT_EQ(px(img, 4, 0)[0], 0.5f);  // two of the four jittered centres are inside
    EXPECT_FLOAT_EQ(px(img, 2, 0)[0], 1.0f);
    EXPECT_FLOAT_EQ(px(img, 6, 0)[0], 0.0f);
}

TEST(RasterFrame, DoubleBufferingDrawsToTheBackBuffer) {
    Context gl(4, 4);
    pixel_space(gl);
    gl.clear_color(1, 0, 0, 1);
    gl.clear(color_buffer_bit);
    EXPECT_EQ(px(gl.read_front_rgba(), 1, 1)[0], 0.0f);
    gl.swap();
    EXPECT_EQ(px(gl.read_front_rgba(), 1, 1)[0], 1.0f);
    EXPECT_EQ(px(gl.read_back_rgba(), 1, 1)[0], 0.0f);  // the old front is the new back
}

}  // namespace
}  // namespace imgtool::render::raster
