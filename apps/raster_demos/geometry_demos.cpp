// The geometry stages of the pipeline as pictures: clipping (2D and against the view frustum),
// shading (flat, Gouraud, Phong) and perspective-correct interpolation.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "apps/raster_demos/demo_util.hpp"
#include "apps/raster_demos/raster_demos.hpp"
#include "render/raster/clip2d.hpp"

namespace imgtool::cli::demos {
namespace {

namespace c2 = rr::clip2d;

constexpr float kBg[3] = {0.02f, 0.025f, 0.035f};

void clear(rr::Context& gl, float r = kBg[0], float g = kBg[1], float b = kBg[2]) {
    gl.clear_color(r, g, b, 1);
    gl.clear(rr::color_buffer_bit | rr::depth_buffer_bit | rr::stencil_buffer_bit);
}

void set_color(rr::Context& gl, Vec4f c) { gl.color(c.x, c.y, c.z, c.w); }

// ================================================================ clipping
// The course's 2D clipping (render/raster/clip2d.hpp): window-edge coordinates, 4-bit
// outcodes, Cohen–Sutherland with α-clipping, Sutherland–Hodgman against a convex window; then
// the pipeline's clipping in homogeneous coordinates against the six planes w ± x, w ± y, w ± z
// (OpenGL 2.1 §2.12, "Primitive Clipping"), seen through feedback mode (§5.3).

constexpr Vec4f kAccept{0.15f, 0.85f, 0.2f, 1}, kClipped{1.0f, 0.7f, 0.05f, 1}, kReject{0.95f, 0.1f, 0.08f, 1},
    kAlphaReject{0.8f, 0.25f, 1.0f, 1}, kWindow{1, 1, 1, 1};

// The 2D tiles show [-1.05, 1.05] × [-1.05, 1.25] (glOrtho; room for the tile's label on top),
// the clip window inside it.
const c2::Window kWin{-0.55, 0.55, -0.45, 0.45};
const c2::Vec2 kSegments[][2] = {
    {{-0.3, -0.2}, {0.2, 0.25}},    // inside: trivial accept
    {{-0.95, 0.62}, {-0.62, 0.92}}, // beyond the left and top edges: trivial reject
    {{0.05, -0.15}, {0.92, 0.3}},   // leaves through the right edge
    {{-0.92, -0.32}, {0.85, 0.72}}, // enters left, leaves top
    {{0.32, 0.9}, {0.98, 0.05}},    // passes the top-right corner outside: rejected by α
    {{-0.12, -0.92}, {-0.2, 0.86}}, // crosses bottom and top
};
const std::vector<c2::Vec2> kSubject = {{-0.9, -0.85}, {0.75, -0.6}, {0.1, 0.2}, {-0.25, 0.95}};

void ortho2d(rr::Context& gl) {
    gl.matrix_mode(rr::MatrixMode::projection);
    gl.load_identity();
    gl.ortho(-1.05, 1.05, -1.05, 1.25, -1, 1);
    gl.matrix_mode(rr::MatrixMode::modelview);
    gl.load_identity();
}
int px(double x) { return int(std::lround((x + 1.05) / 2.1 * kTile)); }
int py(double y) { return int(std::lround((1.25 - y) / 2.3 * kTile)); }  // image row, top down

void seg(rr::Context& gl, c2::Vec2 a, c2::Vec2 b, Vec4f c, float width) {
    gl.line_width(width);
    set_color(gl, c);
    gl.begin(rr::Primitive::lines);
    gl.vertex(float(a.x), float(a.y), 0);
    gl.vertex(float(b.x), float(b.y), 0);
    gl.end();
}
void outline(rr::Context& gl, const std::vector<c2::Vec2>& p, Vec4f c, float width) {
    gl.line_width(width);
    set_color(gl, c);
    gl.begin(rr::Primitive::line_loop);
    for (const auto& v : p) gl.vertex(float(v.x), float(v.y), 0);
    gl.end();
}
// A convex polygon filled translucently (GL_POLYGON is convex only, §2.6.1).
void fill(rr::Context& gl, const std::vector<c2::Vec2>& p, Vec4f c) {
    gl.enable(rr::Capability::blend);
    gl.blend_func(rr::BlendFactor::src_alpha, rr::BlendFactor::one_minus_src_alpha);
    set_color(gl, c);
    gl.begin(rr::Primitive::polygon);
    for (const auto& v : p) gl.vertex(float(v.x), float(v.y), 0);
    gl.end();
    gl.disable(rr::Capability::blend);
}
void points(rr::Context& gl, const std::vector<c2::Vec2>& p, Vec4f c, float size) {
    gl.point_size(size);
    set_color(gl, c);
    gl.begin(rr::Primitive::points);
    for (const auto& v : p) gl.vertex(float(v.x), float(v.y), 0);
    gl.end();
}
std::vector<c2::Vec2> rect(const c2::Window& w) {
    return {{w.xmin, w.ymin}, {w.xmax, w.ymin}, {w.xmax, w.ymax}, {w.xmin, w.ymax}};
}
// Outcode as the 4 bits T B R L (top = 8 … left = 1).
std::string code_bits(std::uint8_t c) {
    std::string s;
    for (int b = 3; b >= 0; --b) s += (c >> b & 1) ? '1' : '0';
    return s;
}

enum class Case { accept, reject, alpha_reject, clipped };
Case classify(const c2::Vec2 (&s)[2]) {
    const std::uint8_t a = c2::outcode(s[0], kWin), b = c2::outcode(s[1], kWin);
    if ((a | b) == 0) return Case::accept;
    if (a & b) return Case::reject;
    return c2::clip_line(s[0], s[1], kWin) ? Case::clipped : Case::alpha_reject;
}
Vec4f case_color(Case c) {
    switch (c) {
        case Case::accept: return kAccept;
        case Case::reject: return kReject;
        case Case::alpha_reject: return kAlphaReject;
        case Case::clipped: return kClipped;
    }
    return kWindow;
}

Image clip2d_before() {
    rr::Context gl(kTile, kTile);
    ortho2d(gl);
    clear(gl);
    fill(gl, kSubject, {0.25f, 0.45f, 1.0f, 0.3f});
    outline(gl, kSubject, {0.35f, 0.55f, 1.0f, 1}, 1.5f);
    outline(gl, rect(kWin), kWindow, 2);
    for (const auto& s : kSegments) {
        seg(gl, s[0], s[1], case_color(classify(s)), 2);
        points(gl, {s[0], s[1]}, case_color(classify(s)), 6);
    }
    Image img = read_tile(gl);
    for (const auto& s : kSegments)
        for (const c2::Vec2& p : s) {
            const std::string bits = code_bits(c2::outcode(p, kWin));
            const int x = std::clamp(px(p.x) + 5, 2, kTile - 30), y = std::clamp(py(p.y) - 4, 2, kTile - 12);
            label(img, x, y, bits);
        }
    label(img, px(kWin.xmin) + 3, py(kWin.ymax) + 3, "window", 1, {1, 1, 1, 1});
    return img;
}

Image clip2d_after() {
    rr::Context gl(kTile, kTile);
    ortho2d(gl);
    clear(gl);
    const auto clipped = c2::clip_polygon(kSubject, kWin);
    outline(gl, kSubject, {0.12f, 0.16f, 0.3f, 1}, 1);
    if (!clipped.empty()) {
        fill(gl, clipped, {0.25f, 0.45f, 1.0f, 0.45f});
        outline(gl, clipped, {0.35f, 0.55f, 1.0f, 1}, 2);
    }
    outline(gl, rect(kWin), kWindow, 2);
    std::vector<c2::Vec2> cuts;
    for (const auto& s : kSegments) {
        seg(gl, s[0], s[1], {0.18f, 0.18f, 0.18f, 1}, 1);
        if (auto c = c2::clip_line(s[0], s[1], kWin)) {
            seg(gl, c->p1, c->p2, case_color(classify(s)), 3);
            if (c->alpha_in > 0) cuts.push_back(c->p1);
            if (c->alpha_out < 1) cuts.push_back(c->p2);
        }
    }
    points(gl, cuts, kWindow, 6);
    Image img = read_tile(gl);
    // Each cut point labelled with its alpha, outside the edge that cut it.
    for (const auto& s : kSegments) {
        const auto c = c2::clip_line(s[0], s[1], kWin);
        if (!c) continue;
        for (int end = 0; end < 2; ++end) {
            const double a = end ? c->alpha_out : c->alpha_in;
            if (a == 0 || a == 1) continue;
            const c2::Vec2 p = end ? c->p2 : c->p1;
            char buf[16];
            std::snprintf(buf, sizeof buf, "%.2f", a);
            int x = px(p.x) - 11, y = py(p.y) - 5;
            if (p.y >= kWin.ymax) y -= 14;
            else if (p.y <= kWin.ymin) y += 12;
            else if (p.x <= kWin.xmin) x -= 20;
            else x += 20;
            label(img, x, y, buf);
        }
    }
    return img;
}

// Sutherland–Hodgman against a convex hexagon: each edge's outer normal drawn at its middle.
Image clip2d_convex() {
    std::vector<c2::Vec2> hex;
    for (int k = 0; k < 6; ++k) {
        const double a = 2 * kPi * k / 6 + 0.3;
        hex.push_back({0.58 * std::cos(a), 0.5 * std::sin(a)});
    }
    std::vector<c2::Vec2> subject;  // a rotated square, larger than the hexagon in places
    for (int k = 0; k < 4; ++k) {
        const double a = 2 * kPi * k / 4 + 0.2;
        subject.push_back({0.15 + 0.72 * std::cos(a), -0.1 + 0.72 * std::sin(a)});
    }
    rr::Context gl(kTile, kTile);
    ortho2d(gl);
    clear(gl);
    outline(gl, subject, {0.3f, 0.3f, 0.3f, 1}, 1.5f);
    const auto clipped = c2::clip_polygon(subject, hex);
    if (!clipped.empty()) {
        fill(gl, clipped, {1.0f, 0.55f, 0.1f, 0.45f});
        outline(gl, clipped, {1.0f, 0.65f, 0.15f, 1}, 2);
    }
    outline(gl, hex, kWindow, 2);
    for (int k = 0; k < 6; ++k) {
        const c2::Vec2 a = hex[std::size_t(k)], b = hex[std::size_t((k + 1) % 6)];
        const c2::Vec2 m{(a.x + b.x) / 2, (a.y + b.y) / 2};
        const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
        seg(gl, m, {m.x + 0.16 * dy / len, m.y - 0.16 * dx / len}, {0.4f, 0.9f, 1.0f, 1}, 2);  // n = (dy, −dx)
    }
    points(gl, clipped, kWindow, 5);
    return read_tile(gl);
}

// The 3D scene of the clipping demo: a floor, a sphere across the left plane, a box in front of
// a deliberately far near plane (2.4) so that near clipping shows.
constexpr double kClipFov = 55, kClipNear = 2.4, kClipFar = 30;
const Vec3 kClipEye{0.3, 1.5, 3.2}, kClipAt{0, 0.5, 0};

void clip_scene(rr::Context& gl) {
    static const Mesh floor = grid_mesh(8, 8, 4, 0, 1);
    static const Mesh ball = sphere_mesh(14, 9, 0.9f);
    static const Mesh box = box_mesh({1.0f, 0, 0.2f}, {1.6f, 1.4f, 0.8f});
    material(gl, {0.55f, 0.55f, 0.6f});
    draw_mesh(gl, floor);
    gl.push_matrix();
    gl.translate(-1.75, 0.8, 0.3);
    material(gl, {0.85f, 0.3f, 0.2f}, 0.5f, 30);
    draw_mesh(gl, ball);
    gl.pop_matrix();
    material(gl, {0.25f, 0.7f, 0.35f});
    draw_mesh(gl, box);
}

void clip_state(rr::Context& gl) {
    gl.enable(rr::Capability::depth_test);
    gl.enable(rr::Capability::cull_face);
    white_light(gl, {0.4f, 1, 0.6f, 0});
}

// The camera's own picture.
Image clip3d_camera() {
    rr::Context gl(kTile, kTile);
    clear(gl);
    look(gl, kClipFov, kClipEye, kClipAt, kClipNear, kClipFar);
    clip_state(gl);
    clip_scene(gl);
    return read_tile(gl);
}

// A wider view of the same camera: glFrustum with twice the extent at a near plane of 0.2 maps
// the camera's window onto the middle half of the tile. Everything in grey wireframe, the
// camera's clipped picture (near = 2.4) filled inside its window, scissored.
Image clip3d_wide() {
    rr::Context gl(kTile, kTile);
    clear(gl);
    const double n = 0.2, t = n * std::tan(kClipFov / 2 * kPi / 180) * 2;
    gl.matrix_mode(rr::MatrixMode::projection);
    gl.load_identity();
    gl.frustum(-t, t, -t, t, n, kClipFar);
    gl.matrix_mode(rr::MatrixMode::modelview);
    gl.load_identity();
    gl.look_at(kClipEye, kClipAt, {0, 1, 0});
    gl.polygon_mode(rr::Face::front_and_back, rr::PolygonMode::line);
    gl.enable(rr::Capability::depth_test);
    gl.color(0.35f, 0.35f, 0.38f);
    clip_scene(gl);  // lighting off: the current colour
    gl.polygon_mode(rr::Face::front_and_back, rr::PolygonMode::fill);
    gl.clear(rr::depth_buffer_bit);
    gl.enable(rr::Capability::scissor_test);
    gl.scissor(kTile / 4, kTile / 4, kTile / 2, kTile / 2);
    gl.matrix_mode(rr::MatrixMode::projection);
    gl.load_identity();
    const double tn = kClipNear * std::tan(kClipFov / 2 * kPi / 180) * 2;
    gl.frustum(-tn, tn, -tn, tn, kClipNear, kClipFar);
    gl.matrix_mode(rr::MatrixMode::modelview);
    clip_state(gl);
    clip_scene(gl);
    gl.disable(rr::Capability::scissor_test);
    gl.disable(rr::Capability::lighting);
    gl.disable(rr::Capability::depth_test);
    pixel_space(gl);
    gl.line_width(2);
    gl.color(1, 1, 1);
    gl.begin(rr::Primitive::line_loop);
    const float a = kTile / 4.0f - 0.5f, b = 3 * kTile / 4.0f + 0.5f;
    gl.vertex(a, a, 0); gl.vertex(b, a, 0); gl.vertex(b, b, 0); gl.vertex(a, b, 0);
    gl.end();
    Image img = read_tile(gl);
    label(img, kTile / 4 + 3, kTile / 4 - 14, "the camera's window");
    return img;
}

// Feedback mode: the clipped window-space triangles, filled with their lit colours and outlined —
// orange when clipping made them (a vertex on the window's border or on the near plane).
Result<Image> clip3d_feedback(std::string& counts) {
    rr::Context gl(kTile, kTile);
    clear(gl);
    look(gl, kClipFov, kClipEye, kClipAt, kClipNear, kClipFar);
    clip_state(gl);
    std::vector<rr::FeedbackPrimitive> prims;
    gl.feedback(&prims);
    clip_scene(gl);
    gl.feedback(nullptr);
    if (Status st = check_gl(gl, "clipping"); !st) return st.error();
    const rr::RasterStats& s = gl.stats();
    const auto on_border = [](const rr::FeedbackPrimitive& f) {
        for (int k = 0; k < 3; ++k) {
            const Vec3f& w = f.window[std::size_t(k)];
            if (std::abs(w.x) < 1e-3f || std::abs(w.x - kTile) < 1e-3f || std::abs(w.y) < 1e-3f ||
                std::abs(w.y - kTile) < 1e-3f || w.z < 1e-6f)
                return true;
        }
        return false;
    };
    std::size_t made = 0;
    for (const auto& f : prims) made += on_border(f);
    counts = std::to_string(s.triangles_in) + " triangles in: " + std::to_string(s.triangles_trivially_rejected) +
             " trivially rejected, " + std::to_string(s.triangles_culled) + " culled, " +
             std::to_string(s.triangles_clipped) + " clipped into " + std::to_string(made) + " fan triangles (orange); " +
             std::to_string(prims.size()) + " in the feedback buffer.";

    rr::Context d(kTile, kTile);
    clear(d);
    d.matrix_mode(rr::MatrixMode::projection);
    d.ortho(0, kTile, 0, kTile, 0, 1);  // vertex z = −window depth: the depth test keeps working
    d.matrix_mode(rr::MatrixMode::modelview);
    d.enable(rr::Capability::depth_test);
    d.begin(rr::Primitive::triangles);
    for (const auto& f : prims)
        for (int k = 0; k < 3; ++k) {
            const Vec4f& c = f.color[std::size_t(k)];
            d.color(c.x, c.y, c.z);
            d.vertex(f.window[std::size_t(k)].x, f.window[std::size_t(k)].y, -f.window[std::size_t(k)].z);
        }
    d.end();
    d.depth_func(rr::CompareFunc::lequal);
    for (int pass = 0; pass < 2; ++pass) {  // the clipped ones last, on top
        for (const auto& f : prims) {
            const bool border = on_border(f);
            if (border != (pass == 1)) continue;
            d.line_width(border ? 1.5f : 1.0f);
            border ? d.color(1.0f, 0.55f, 0.05f) : d.color(0.05f, 0.1f, 0.3f);
            d.begin(rr::Primitive::line_loop);
            for (int k = 0; k < 3; ++k)
                d.vertex(f.window[std::size_t(k)].x, f.window[std::size_t(k)].y, -f.window[std::size_t(k)].z + 2e-4f);
            d.end();
        }
    }
    return read_tile(d);
}

// ================================================================ shading
// OpenGL 2.1 §2.14.7 (flat: the provoking vertex's colour; smooth: Gouraud, colours interpolated)
// and the course's Phong shading (the lighting equation of §2.14.1 per fragment, with the
// interpolated normal) on a deliberately coarse sphere: Gouraud loses and smears the highlight
// between vertices, Phong keeps its round shape.

Image shaded_sphere(rr::Shading mode, bool wire) {
    static const Mesh ball = sphere_mesh(16, 12, 1.0f);
    rr::Context gl(kTile, kTile);
    clear(gl);
    look(gl, 34, {0, 0.3, 4.2}, {0, 0, 0});
    gl.enable(rr::Capability::depth_test);
    gl.enable(rr::Capability::cull_face);
    if (wire) {
        gl.polygon_mode(rr::Face::front_and_back, rr::PolygonMode::line);
        gl.color(0.8f, 0.8f, 0.85f);
    } else {
        white_light(gl, {-0.5f, 0.6f, 1.0f, 0});
        material(gl, {0.8f, 0.22f, 0.15f}, 0.9f, 40);
        gl.shading(mode);
    }
    gl.rotate(-20, 0, 1, 0);
    draw_mesh(gl, ball);
    return read_tile(gl);
}

// ================================================================ perspective
// Interpolation of attributes across a projected triangle (§3.5.1, eq. 3.9; the course's
// α(β) = β·z1 / ((1 − β)·z2 + β·z1)): the rasterizer interpolates s/w, t/w and 1/w linearly
// in the window and divides. The affine pictures are made on the CPU: each vertex is taken
// through projection · modelview, divided by w and sent with identity matrices and w = 1, so the
// rasterizer sees screen positions only and interpolates s and t linearly in the window.

const Vec3 kFloorEye{0, 0.8, 2.2}, kFloorAt{0, 0, -2};

void floor_texture(rr::Context& gl) {
    const auto tex = checker_texels(256, 4, {0.9f, 0.85f, 0.7f, 1}, {0.08f, 0.2f, 0.5f, 1});
    gl.bind_texture(gl.gen_texture());
    gl.tex_image_2d(256, 256, tex.data());
    gl.tex_filter(render::MinFilter::linear_mipmap_linear, render::MagFilter::linear);
    gl.tex_env(rr::TexEnvMode::replace);
    gl.enable(rr::Capability::texture_2d);
}

// The floor x in [-1.5, 1.5], z in [-6, 0.5] as n × m quads, texture repeated 1.5 × 2.5 times (6 × 10 checks).
Image perspective_floor(bool affine, int n, int m) {
    rr::Context gl(kTile, kTile);
    clear(gl);
    look(gl, 45, kFloorEye, kFloorAt, 0.1, 50);
    floor_texture(gl);
    const render::Mat4 mvp = gl.matrix(rr::MatrixMode::projection) * gl.matrix(rr::MatrixMode::modelview);
    if (affine) {
        gl.matrix_mode(rr::MatrixMode::projection);
        gl.load_identity();
        gl.matrix_mode(rr::MatrixMode::modelview);
        gl.load_identity();
    }
    const auto vertex = [&](double u, double w) {
        const double x = -1.5 + 3 * u, z = 0.5 - 6.5 * w;
        gl.texcoord(float(1.5 * u), float(2.5 * w));
        if (!affine) return gl.vertex(float(x), 0, float(z));
        double c[4];
        for (int r = 0; r < 4; ++r) c[r] = mvp(r, 0) * x + mvp(r, 2) * z + mvp(r, 3);
        gl.vertex(float(c[0] / c[3]), float(c[1] / c[3]), float(c[2] / c[3]), 1);  // w > 0: in front
    };
    gl.begin(rr::Primitive::triangles);
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < n; ++i) {
            const double u0 = double(i) / n, u1 = double(i + 1) / n, w0 = double(j) / m, w1 = double(j + 1) / m;
            vertex(u0, w0); vertex(u1, w0); vertex(u1, w1);
            vertex(u0, w0); vertex(u1, w1); vertex(u0, w1);
        }
    gl.end();
    return read_tile(gl);
}

}  // namespace

Status demo_clipping(const DemoEnv&, DemoOutput& out) {
    std::string counts;
    auto fb = clip3d_feedback(counts);
    if (!fb) return fb.error();
    std::vector<PanelTile> tiles;
    tiles.push_back({clip2d_before(), "2D: before",
                     "Outcodes (bits T B R L) at the ends. Green: both 0000, trivially accepted. Red: "
                     "both beyond the left and top edges (AND != 0), trivially rejected. Orange, violet: not decided "
                     "by the outcodes. Blue: the polygon."});
    tiles.push_back({clip2d_after(), "2D: after",
                     "Cohen-Sutherland with alpha-clipping: alpha_i = wec_i(P1) / (wec_i(P1) - wec_i(P2)) "
                     "at each crossed edge; alpha_in > alpha_out rejects the violet one (passes the corner "
                     "outside). White dots: the cut points with their alpha. Sutherland-Hodgman clips the polygon edge by edge."});
    tiles.push_back({clip2d_convex(), "2D: convex window",
                     "Sutherland-Hodgman against a convex hexagon: wec_i(P) = -(n_i . (P - Q_i)) with the "
                     "outer normal n_i = (dy, -dx) of each counter-clockwise edge (cyan)."});
    tiles.push_back({clip3d_camera(), "3D: the camera",
                     "What the camera draws: a sphere across the left plane, a box across a far near "
                     "plane (2.4), the floor cut by the near plane at the bottom."});
    tiles.push_back({clip3d_wide(), "3D: wider view",
                     "The same camera with twice the field and near 0.2: grey wireframe is everything, filled "
                     "is what survives clipping against w+-x, w+-y, w+-z inside the camera's window "
                     "(OpenGL 2.1 sec. 2.12)."});
    tiles.push_back({std::move(*fb), "3D: feedback",
                     "Feedback mode (sec. 5.3): the clipped window-space triangles, outlined. " + counts +
                         " Clipped polygons come back as fans."});
    PanelOptions po;
    po.title = "clipping";
    po.subtitle = "The course's 2D clipping (render/raster/clip2d.hpp: window-edge coordinates, outcodes, "
                  "alpha-clipping, Sutherland-Hodgman) and the pipeline's homogeneous clipping against the view "
                  "frustum (render/raster/clip.hpp), read back through feedback mode.";
    po.columns = 3;
    return out.panel("clipping.png", tiles, po, "2D and 3D clipping, before and after");
}

Status demo_shading(const DemoEnv&, DemoOutput& out) {
    std::vector<PanelTile> tiles;
    tiles.push_back({shaded_sphere(rr::Shading::flat, false), "flat",
                     "Flat (glShadeModel(GL_FLAT)): one colour per triangle, the lighting of its provoking "
                     "vertex (sec. 2.14.7). The facets show."});
    tiles.push_back({shaded_sphere(rr::Shading::gouraud, false), "Gouraud",
                     "Gouraud (GL_SMOOTH): lit at the vertices, colours interpolated. The highlight falls "
                     "between vertices and comes out blotchy and too dim: linear interpolation is wrong for "
                     "the specular term."});
    tiles.push_back({shaded_sphere(rr::Shading::phong, false), "Phong",
                     "Phong (per pixel): the normal interpolated and the lighting equation of sec. 2.14.1 "
                     "evaluated per fragment. Round highlight on the same coarse mesh."});
    tiles.push_back({shaded_sphere(rr::Shading::gouraud, true), "the mesh",
                     "The mesh all three draw: 16 x 12 latitude/longitude quads, 352 triangles; back faces "
                     "culled."});
    PanelOptions po;
    po.title = "shading";
    po.subtitle = "The same sphere, light (directional, upper left) and material (Blinn-Phong, shininess 40), "
                  "three shading models of the rasterizer (Context::shading).";
    po.columns = 4;
    return out.panel("shading.png", tiles, po, "flat, Gouraud and Phong shading");
}

Status demo_perspective(const DemoEnv&, DemoOutput& out) {
    std::vector<PanelTile> tiles;
    tiles.push_back({perspective_floor(true, 1, 1), "affine",
                     "Two triangles, texture coordinates interpolated linearly in the window (vertices "
                     "projected on the CPU, sent with w = 1). The checker lines bend and break at the diagonal."});
    tiles.push_back({perspective_floor(true, 4, 12), "affine, 4 x 12",
                     "The old remedy: subdivide. The same affine interpolation on 96 smaller triangles: "
                     "the error shrinks with the triangles but is still there."});
    tiles.push_back({perspective_floor(false, 1, 1), "perspective",
                     "Perspective-correct (sec. 3.5.1): s/w, t/w and 1/w are linear in the window, "
                     "s = (s/w) / (1/w) per fragment. Two triangles, straight lines."});
    PanelOptions po;
    po.title = "perspective";
    po.subtitle = "A textured floor seen at a grazing angle. The rasterizer always interpolates "
                  "perspective-correctly (the course's alpha(beta) = beta z1 / ((1 - beta) z2 + beta z1)); "
                  "the affine tiles are made by projecting on the CPU.";
    po.columns = 3;
    return out.panel("perspective.png", tiles, po, "affine vs perspective-correct texture interpolation");
}

}  // namespace imgtool::cli::demos
