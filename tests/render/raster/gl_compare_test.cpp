// The rasterizer (raster::Context) against Mesa's OpenGL (OSMesa, llvmpipe, through
// apps/bench/osmesa_reference.hpp): every scene is one template drawn on both, then the images
// (float RGBA, no 8-bit quantization on either side) and depth buffers are compared.
//
// "Exact" below means the same covered pixels and colours equal up to float rounding (1e-6).
//
//   coverage     vertices on a 1/256-pixel grid (both snap to 1/256, so the geometry is the same
//                bit for bit): the same pixels, each owned by the same triangle — exact, with
//                the SIMD and the scalar kernels
//   lighting     the GL lighting equation per vertex (OpenGL 2.1 §2.14.1), Gouraud: max channel
//                difference ≤ 3/255 where both cover; silhouette pixels may flip by float
//                rounding of the transforms: ≤ max(2, 0.1 % of covered) covered by one only
//   flat         provoking vertices of table 2.12 (§2.14.7) for each primitive type — exact;
//                lines/points: colours of pixels both cover
//   depth        every compare function (§4.1.5) with the depth mask on and off — exact
//                images, depth within 1e-5 (Mesa stores 24 bits)
//   culling      front/back/both × CCW/CW (§3.5.1) — exact; polygon mode point exact, line:
//                GL's diamond-exit lines and our Bresenham differ, so every lit pixel of one must
//                lie within one pixel (8-neighbourhood) of a lit pixel of the other and the
//                counts agree within 10 %
//   matrices     frustum, ortho, rotate, …, perspective and look_at (gluPerspective/gluLookAt)
//                read back: within 1e-5 relative (Mesa keeps float matrices)
// Without OSMesa every test skips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "gl_compare_util.hpp"

namespace imgtool::render::raster {
namespace {

// ---- (a) coverage and the fill rule ----
// A fan of 24 triangles around an off-grid centre; ring vertices on the 1/256 grid, every third
// one on a pixel centre, with edges through pixel centres on all four sides: a horizontal top
// and bottom edge, a vertical left and right edge (the fill rule's tie cases).
// clockwise: the ring in reverse order (the same pixels must be covered: ownership of a pixel
// centre on an edge does not depend on the winding).
template <class GL>
void fan_scene(GL& gl, bool clockwise) {
    window_coordinates(gl);
    gl.shade_model(ShadeModel::flat);
    const double cx = 128 + 37 / 256.0, cy = 127 + 91 / 256.0;
    std::vector<std::pair<float, float>> ring;
    for (int i = 0; i < 24; ++i) {
        const double a = 2 * std::numbers::pi * (i + 0.3 * std::sin(i * 1.7)) / 24;
        const double r = 60 + 50 * std::abs(std::sin(i * 2.3));
        float x = grid(cx + r * std::cos(a)), y = grid(cy + r * std::sin(a));
        if (i % 3 == 0) x = std::floor(x) + 0.5f, y = std::floor(y) + 0.5f;
        ring.emplace_back(x, y);
    }
    ring[1].first = ring[0].first;    // right edge (ring vertex 0 is at angle 0)
    ring[7].second = ring[6].second;  // top edge (angle 90°, GL window y up)
    ring[13].first = ring[12].first;  // left edge
    ring[19].second = ring[18].second;  // bottom edge
    gl.begin(Primitive::triangle_fan);
    gl.vertex(float(grid(cx)), float(grid(cy)), 0);
    for (int k = 0; k <= 24; ++k) {
        const int i = clockwise ? 24 - k : k;
        const Vec4f c = palette(i);  // flat: triangle i takes vertex i + 2's colour (§2.14.7)
        gl.color(c.x, c.y, c.z, c.w);
        gl.vertex(ring[i % 24].first, ring[i % 24].second, 0);
    }
    gl.end();
}

ContextOptions kernels(bool simd) {
    ContextOptions o;
    o.simd = simd;
    return o;
}

TEST_F(GlCompare, FanCoverageIsExact) {
    for (bool clockwise : {false, true}) {
        for (bool simd : {true, false}) {
            SCOPED_TRACE(std::string(clockwise ? "clockwise, " : "counter-clockwise, ") +
                         (simd ? "simd kernels" : "scalar kernels"));
            Renders r = render_both([&](auto& gl) { fan_scene(gl, clockwise); }, kernels(simd));
            expect_exact(r);
            // No pixel is produced twice on shared edges: fragments = covered pixels, both sides.
            const Diff d = compare(r.ours, r.mesa, 0);
            EXPECT_EQ(r.stats.fragments_shaded + r.stats.fragments_depth_rejected, std::uint64_t(d.both + d.only_ours));
            EXPECT_EQ(r.mesa_samples, std::uint64_t(d.both + d.only_mesa));
        }
    }
}

// 300 random small triangles of both windings, vertices on the 1/256 grid, drawn in order
// without depth test (the later one wins), each in its own colour.
TEST_F(GlCompare, RandomTriangleCoverageIsExact) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> pos(-8, kW + 8), off(-30, 30);
    std::vector<float> v;
    for (int i = 0; i < 300; ++i) {
        const double x = pos(rng), y = pos(rng);
        for (int k = 0; k < 3; ++k) v.insert(v.end(), {grid(x + off(rng)), grid(y + off(rng))});
    }
    for (bool simd : {true, false}) {
        SCOPED_TRACE(simd ? "simd kernels" : "scalar kernels");
        Renders r = render_both([&](auto& gl) {
            window_coordinates(gl);
            gl.begin(Primitive::triangles);
            for (int i = 0; i < 300; ++i) {
                const Vec4f c = palette(i);
                gl.color(c.x, c.y, c.z, c.w);
                for (int k = 0; k < 3; ++k) gl.vertex(v[6 * i + 2 * k], v[6 * i + 2 * k + 1], 0);
            }
            gl.end();
        }, kernels(simd));
        expect_exact(r);
    }
}

// ---- (b) the lighting equation on a Gouraud sphere ----
template <class GL, class Lights>
void lit_scene(GL& gl, const Mesh& m, Lights&& lights) {
    gl.viewport(0, 0, kW, kH);
    gl.clear_color(0, 0, 0, 0);
    gl.clear(color_buffer_bit | depth_buffer_bit);
    gl.enable(Capability::depth_test);
    gl.enable(Capability::cull_face);
    gl.shade_model(ShadeModel::smooth);
    gl.matrix_mode(MatrixMode::projection);
    gl.load_identity();
    gl.perspective(40, 1, 1, 10);
    gl.matrix_mode(MatrixMode::modelview);
    gl.load_identity();
    gl.look_at({0.3, 0.8, 4}, {0, 0, 0}, {0, 1, 0});
    gl.enable(Capability::lighting);
    gl.enable_light(0);
    gl.light_position(0, {2, 2, 3, 1});
    gl.material_ambient(Face::front_and_back, {0.2f, 0.2f, 0.2f, 1});
    gl.material_diffuse(Face::front_and_back, {0.7f, 0.5f, 0.3f, 1});
    gl.material_specular(Face::front_and_back, {0.6f, 0.6f, 0.6f, 1});
    gl.material_shininess(Face::front_and_back, 30);
    lights(gl);
    gl.vertex_pointer(3, m.positions.data());
    gl.normal_pointer(m.normals.data());
    gl.draw_elements(Primitive::triangles, int(m.indices.size()), m.indices.data());
}

// The lighting cases, applied after the common light 0 and material of lit_scene.
const char* const kLightCases[] = {
    "positional light, infinite viewer", "local viewer", "spot light", "attenuation",
    "directional light, emission, model ambient", "two lights", "colour material",
    "normalize under a non-uniform scale", "rescale_normal under a uniform scale",
    "saturated: diffuse + specular > 1"};

template <class GL>
void light_case(GL& g, int k, const Mesh& m) {
    switch (k) {
        case 1: g.light_model_local_viewer(true); break;
        case 2:
            g.light_position(0, {0.5f, 0.5f, 3, 1});
            g.light_spot(0, {-0.15f, -0.15f, -1}, 8, 20);
            break;
        case 3: g.light_attenuation(0, 0.3f, 0.2f, 0.1f); break;
        case 4:
            g.light_position(0, {-1, 1, 1, 0});
            g.light_model_ambient({0.1f, 0.3f, 0.2f, 1});
            g.material_emission(Face::front, {0.1f, 0, 0.05f, 1});
            break;
        case 5:
            g.enable_light(1);
            g.light_position(1, {-3, -1, 2, 1});
            g.light_diffuse(1, {0.2f, 0.4f, 0.9f, 1});
            g.light_specular(1, {0.5f, 0.5f, 1, 1});
            break;
        case 6:
            g.enable(Capability::color_material);
            g.color_material(Face::front, ColorMaterialMode::ambient_and_diffuse);
            g.color_pointer(4, m.colors.data());
            break;
        case 7: g.enable(Capability::normalize); g.scale(1.3, 0.8, 1); break;
        case 8: g.enable(Capability::rescale_normal); g.scale(1.4, 1.4, 1.4); break;
        case 9:
            g.light_diffuse(0, {1.6f, 1.6f, 1.6f, 1});
            g.material_specular(Face::front, {1, 1, 1, 1});
            break;
        default: break;
    }
}

TEST_F(GlCompare, GouraudLighting) {
    const Mesh ball = sphere(1, 48, 24);
    for (int k = 0; k < int(std::size(kLightCases)); ++k) {
        SCOPED_TRACE(kLightCases[k]);
        auto scene = [&](auto& gl) { lit_scene(gl, ball, [&](auto& g) { light_case(g, k, ball); }); };
        const Renders r = render_both(scene);
        expect_close(r, 3.0f / 255, specular_hint(*this, r, scene));
    }
}

// An open bowl seen from above at an angle, culling off: its inside shows back faces, lit with
// the back material and the flipped normal when two-sided lighting is on (§2.14.1).
TEST_F(GlCompare, TwoSidedLighting) {
    const Mesh bowl = sphere(1, 48, 24, true);
    for (bool two_side : {true, false}) {
        SCOPED_TRACE(two_side ? "two-sided" : "one-sided");
        auto scene = [&](auto& gl) {
            lit_scene(gl, bowl, [&](auto& g) {
                g.disable(Capability::cull_face);
                g.light_model_two_side(two_side);
                g.material_diffuse(Face::back, {0.2f, 0.6f, 0.9f, 1});
                g.rotate(-150, 1, 0, 0);  // open side towards the eye
            });
        };
        const Renders r = render_both(scene);
        expect_close(r, 3.0f / 255, specular_hint(*this, r, scene));
    }
}

// ---- (c) flat shading takes the provoking vertex's colour (table 2.12) ----
template <class GL>
void flat_scene(GL& gl, Primitive p, bool lit) {
    window_coordinates(gl);
    gl.shade_model(ShadeModel::flat);
    if (lit) {
        gl.enable(Capability::lighting);
        gl.enable_light(0);
        gl.light_position(0, {100, 200, 300, 1});
        gl.enable(Capability::color_material);
    }
    gl.point_size(1);
    gl.begin(p);
    for (int i = 0; i < 12; ++i) {
        // Two rows of six (a zigzag, so strips and quad strips are well formed) on a circle for
        // fans and polygons.
        const bool round = p == Primitive::triangle_fan || p == Primitive::polygon;
        const double a = 2 * std::numbers::pi * i / 12;
        const float x = round ? grid(128 + 100 * std::cos(a)) : grid(20.3 + 40 * (i / 2));
        const float y = round ? grid(128 + 100 * std::sin(a)) : grid((i % 2 ? 200.6 : 50.2) + 3 * i);
        const Vec4f c = palette(i);
        gl.color(c.x, c.y, c.z, c.w);
        gl.normal(float(std::cos(a)), float(std::sin(a)), 1);
        gl.vertex(x, y, 0);
    }
    gl.end();
}

TEST_F(GlCompare, FlatShadingProvokingVertex) {
    const Primitive fills[] = {Primitive::triangles, Primitive::triangle_strip, Primitive::triangle_fan,
                               Primitive::quad_strip, Primitive::polygon};
    for (bool lit : {false, true}) {
        for (Primitive p : fills) {
            SCOPED_TRACE(std::string(lit ? "lit " : "unlit ") + "primitive " + std::to_string(int(p)));
            Renders r = render_both([&](auto& gl) { flat_scene(gl, p, lit); });
            if (lit) {
                expect_close(r, 1.0f / 255);
            } else {
                expect_exact(r);
            }
        }
    }
}

// Quads: vertices ordered around each quad (the zigzag above would make bow ties).
TEST_F(GlCompare, FlatShadingQuads) {
    Renders r = render_both([](auto& gl) {
        window_coordinates(gl);
        gl.shade_model(ShadeModel::flat);
        gl.begin(Primitive::quads);
        for (int q = 0; q < 4; ++q) {
            const float x0 = grid(10.3 + 60 * q), y0 = grid(40.7 + 20 * q);
            const float corners[4][2] = {{x0, y0}, {x0 + 50, y0}, {x0 + 50, y0 + 120}, {x0, y0 + 120}};
            for (int k = 0; k < 4; ++k) {
                const Vec4f c = palette(4 * q + k);
                gl.color(c.x, c.y, c.z, c.w);
                gl.vertex(corners[k][0], corners[k][1], 0);
            }
        }
        gl.end();
    });
    expect_exact(r);
}

// Lines and points: the colour of every pixel both draw (line rasterization itself differs,
// see (e)); segment joints may be drawn by either neighbour: ≤ one mismatch per vertex.
TEST_F(GlCompare, FlatShadingLinesAndPoints) {
    for (Primitive p : {Primitive::points, Primitive::lines, Primitive::line_strip, Primitive::line_loop}) {
        SCOPED_TRACE("primitive " + std::to_string(int(p)));
        Renders r = render_both([&](auto& gl) { flat_scene(gl, p, false); });
        const Diff d = compare(r.ours, r.mesa, kRounding);
        EXPECT_LE(d.over, 12) << d.where;
        EXPECT_GT(d.both, p == Primitive::points ? 11 : 100);
        if (p == Primitive::points) {
            EXPECT_EQ(d.only_ours + d.only_mesa, 0) << d.where;
        }
    }
}

// ---- (d) depth compare functions ----
// Quad A's depth ramps along x, quad B's along y, offset by a quarter pixel's worth so that no
// pixel centre has equal depths; then B is drawn again over itself to test equality.
template <class GL>
void depth_quad(GL& gl, bool along_x, Vec4f c) {
    gl.color(c.x, c.y, c.z, c.w);
    gl.begin(Primitive::quads);
    const float corners[4][2] = {{0, 0}, {kW, 0}, {kW, kH}, {0, kH}};
    for (const auto& k : corners) {
        const float t = (along_x ? k[0] : k[1] + 0.25f) / kW;  // depth 0.25 .. 0.75
        gl.vertex(k[0], k[1], 1 - 2 * (0.25f + 0.5f * t));
    }
    gl.end();
}

TEST_F(GlCompare, DepthFunctions) {
    for (int f = 0; f <= int(CompareFunc::always); ++f) {
        for (bool mask : {true, false}) {
            SCOPED_TRACE("compare " + std::to_string(f) + (mask ? "" : ", depth mask off"));
            Renders r = render_both([&](auto& gl) {
                window_coordinates(gl);
                gl.enable(Capability::depth_test);
                gl.depth_func(CompareFunc::always);
                depth_quad(gl, true, {0, 0, 1, 1});
                gl.depth_func(CompareFunc(f));
                gl.depth_mask(mask);
                depth_quad(gl, false, {1, 0, 0, 1});
                depth_quad(gl, false, {0, 1, 0, 1});  // equal depths where B was written
            });
            expect_exact(r);
            ASSERT_EQ(r.ours_depth.size(), r.mesa_depth.size());
            float worst = 0;
            for (std::size_t i = 0; i < r.ours_depth.size(); ++i)
                worst = std::max(worst, std::abs(r.ours_depth[i] - r.mesa_depth[i]));
            EXPECT_LE(worst, 1e-5f);
        }
    }
}

// ---- (e) culling and polygon modes ----
template <class GL>
void windings_scene(GL& gl) {
    gl.begin(Primitive::triangles);
    for (int i = 0; i < 6; ++i) {
        const float x = grid(20.4 + 75 * (i % 3)), y = grid(i < 3 ? 30.3 : 140.6);
        const bool ccw = i % 2 == 0;
        const Vec4f c = palette(i);
        gl.color(c.x, c.y, c.z, c.w);
        gl.vertex(x, y, 0);
        gl.vertex(ccw ? x + 60 : x + 10, ccw ? y + 10 : y + 90, 0);
        gl.vertex(ccw ? x + 10 : x + 60, ccw ? y + 90 : y + 10, 0);
    }
    gl.end();
}

TEST_F(GlCompare, Culling) {
    for (FrontFace ff : {FrontFace::ccw, FrontFace::cw}) {
        for (int cull = -1; cull <= int(Face::front_and_back); ++cull) {
            SCOPED_TRACE(std::string(ff == FrontFace::ccw ? "ccw" : "cw") + " cull " + std::to_string(cull));
            Renders r = render_both([&](auto& gl) {
                window_coordinates(gl);
                gl.front_face(ff);
                if (cull >= 0) {
                    gl.enable(Capability::cull_face);
                    gl.cull_face(Face(cull));
                }
                windings_scene(gl);
            });
            expect_exact(r);
            const std::uint64_t expected = cull < 0 ? 0 : cull == int(Face::front_and_back) ? 6 : 3;
            EXPECT_EQ(r.stats.triangles_culled, expected);
        }
    }
}

TEST_F(GlCompare, PolygonModePointAndLine) {
    // Front faces (CCW) as lines, back faces as points.
    Renders r = render_both([](auto& gl) {
        window_coordinates(gl);
        gl.polygon_mode(Face::front, PolygonMode::line);
        gl.polygon_mode(Face::back, PolygonMode::point);
        windings_scene(gl);
    });
    // Points (the CW triangles' 9 vertices): exactly the same pixels and colours.
    Image ours_points = r.ours.clone(), mesa_points = r.mesa.clone();
    int ours_lit = 0, mesa_lit = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            ours_lit += covered(r.ours, x, y);
            mesa_lit += covered(r.mesa, x, y);
        }
    std::string where_ours, where_mesa;
    EXPECT_EQ(strays(r.ours, r.mesa, where_ours), 0) << "ours lit, mesa not near:" << where_ours;
    EXPECT_EQ(strays(r.mesa, r.ours, where_mesa), 0) << "mesa lit, ours not near:" << where_mesa;
    EXPECT_NEAR(ours_lit, mesa_lit, 0.1 * mesa_lit);
    // The points: the pixel under each vertex of the CW triangles (never on a pixel edge).
    for (int i = 1; i < 6; i += 2) {
        const float x = grid(20.4 + 75 * (i % 3)), y = grid(i < 3 ? 30.3 : 140.6);
        for (auto [vx, vy] : {std::pair{x, y}, std::pair{x + 10, y + 90}, std::pair{x + 60, y + 10}}) {
            const int col = int(std::floor(vx)), row = kH - 1 - int(std::floor(vy));
            EXPECT_TRUE(covered(r.mesa, col, row)) << "mesa point at " << col << "," << row;
            EXPECT_TRUE(covered(r.ours, col, row)) << "our point at " << col << "," << row;
        }
    }
}

// ---- the matrix stacks: glFrustum/glOrtho/glRotate and the GLU helpers, read back ----
TEST_F(GlCompare, MatricesAgree) {
    auto mesa = OsMesaGl::create(kW, kH);
    ASSERT_TRUE(mesa) << mesa.error().message;
    Context ours(kW, kH);
    auto build = [](auto& gl) {
        gl.matrix_mode(MatrixMode::projection);
        gl.load_identity();
        gl.perspective(37, 1.3, 0.5, 40);
        gl.push_matrix();
        gl.ortho(-2, 3, -1, 4, -5, 7);
        gl.matrix_mode(MatrixMode::modelview);
        gl.load_identity();
        gl.look_at({1, 2, 5}, {0.2, -0.3, 0}, {0.1, 1, 0});
        gl.rotate(33, 1, 2, 3);
        gl.translate(0.5, -1, 2);
        gl.scale(1, 2, 0.5);
        Mat4 m = Mat4::rotate({0, 1, 0}, 0.3);
        m(0, 3) = 1.5;
        gl.mult_matrix(m);
    };
    build(ours);
    build(**mesa);
    for (MatrixMode mode : {MatrixMode::modelview, MatrixMode::projection}) {
        const Mat4 a = ours.matrix(mode), b = (*mesa)->matrix(mode);
        for (int i = 0; i < 16; ++i) EXPECT_NEAR(a.m[i], b.m[i], 1e-5 * std::max(1.0, std::abs(b.m[i]))) << "element " << i;
    }
}

}  // namespace
}  // namespace imgtool::render::raster
