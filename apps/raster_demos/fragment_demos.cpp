// The per-fragment operations and whole-frame techniques as pictures: the stencil test (OpenGL 2.1
// §4.1.5), blending (§4.1.8), billboards (alpha test, §4.1.4) and the accumulation buffer
// (§4.2.4).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "apps/raster_demos/demo_util.hpp"
#include "apps/raster_demos/raster_demos.hpp"
#include "render/raster/scene_renderer.hpp"
#include "render/scene/scene_json.hpp"

namespace imgtool::cli::demos {
namespace {

namespace fs = std::filesystem;

void clear(rr::Context& gl, float r, float g, float b) {
    gl.clear_color(r, g, b, 1);
    gl.clear_stencil(0);
    gl.clear(rr::color_buffer_bit | rr::depth_buffer_bit | rr::stencil_buffer_bit);
}

// ================================================================ stencil
// The classic planar mirror (the course; Kilgard, "Improving shadows and reflections via the
// stencil buffer"): (1) the mirror's pixels are marked in the stencil buffer (ALWAYS, REPLACE 1,
// colour and depth writes off); (2) the scene mirrored by scale(1, −1, 1) is drawn where
// stencil = 1 (EQUAL 1), with the light mirrored too and the front faces turned clockwise;
// (3) the mirror is blended over it (SRC_ALPHA, ONE_MINUS_SRC_ALPHA); (4) the real scene. Without
// the stencil test the reflection also shows beyond the mirror's edges.

const Vec4f kLight{2.5f, 4, 2.5f, 1};

void stencil_objects(rr::Context& gl) {
    static const Mesh torus = torus_mesh(0.42f, 0.16f, 36, 16);
    static const Mesh ball = sphere_mesh(24, 16, 0.35f);
    static const Mesh cube = box_mesh({-0.28f, 0, -0.28f}, {0.28f, 0.56f, 0.28f});
    gl.push_matrix();
    gl.translate(-0.25, 0.75, -0.2);
    gl.rotate(80, 1, 0, 0);
    gl.rotate(20, 0, 0, 1);
    material(gl, {0.95f, 0.55f, 0.1f}, 0.6f, 40);
    draw_mesh(gl, torus);
    gl.pop_matrix();
    gl.push_matrix();
    gl.translate(0.75, 0.4, 0.45);
    material(gl, {0.2f, 0.45f, 0.95f}, 0.7f, 60);
    draw_mesh(gl, ball);
    gl.pop_matrix();
    gl.push_matrix();
    gl.translate(-0.8, 0.05, 0.6);
    gl.rotate(25, 0, 1, 0);
    material(gl, {0.3f, 0.8f, 0.35f});
    draw_mesh(gl, cube);
    gl.pop_matrix();
}

void mirror_quad(rr::Context& gl) {
    const float h = 1.0f;
    gl.begin(rr::Primitive::quads);
    gl.normal(0, 1, 0);
    gl.vertex(-h, 0, h); gl.vertex(h, 0, h); gl.vertex(h, 0, -h); gl.vertex(-h, 0, -h);
    gl.end();
}

enum class MirrorStep { mask_only, reflection_only, with_stencil, without_stencil };

struct MirrorResult {
    Image image;
    std::vector<std::uint8_t> stencil;  // after the mask pass
};

MirrorResult mirror(MirrorStep step) {
    rr::Context gl(kTile, kTile);
    clear(gl, 0.03f, 0.03f, 0.05f);
    look(gl, 40, {0.4, 2.2, 3.6}, {0, 0.15, 0}, 0.5, 30);
    gl.enable(rr::Capability::depth_test);
    gl.enable(rr::Capability::cull_face);
    const bool stencil = step != MirrorStep::without_stencil;
    MirrorResult r;
    if (stencil) {  // (1) the mask
        gl.enable(rr::Capability::stencil_test);
        gl.stencil_func(rr::CompareFunc::always, 1, 0xff);
        gl.stencil_op(rr::StencilOp::keep, rr::StencilOp::keep, rr::StencilOp::replace);
        gl.color_mask(false, false, false, false);
        gl.depth_mask(false);
        mirror_quad(gl);
        gl.color_mask(true, true, true, true);
        gl.depth_mask(true);
        r.stencil = gl.read_stencil();
        gl.stencil_func(rr::CompareFunc::equal, 1, 0xff);
        gl.stencil_op(rr::StencilOp::keep, rr::StencilOp::keep, rr::StencilOp::keep);
    }
    if (step == MirrorStep::mask_only) {
        r.image = read_tile(gl);
        return r;
    }
    // (2) the reflection
    white_light(gl, kLight);
    gl.push_matrix();
    gl.scale(1, -1, 1);
    gl.light_position(0, kLight);  // the light mirrored with the scene
    gl.front_face(rr::FrontFace::cw);
    stencil_objects(gl);
    gl.front_face(rr::FrontFace::ccw);
    gl.pop_matrix();
    gl.light_position(0, kLight);
    gl.disable(rr::Capability::stencil_test);
    if (step != MirrorStep::reflection_only) {
        // (3) the mirror's glass, (4) the real scene
        gl.disable(rr::Capability::lighting);
        gl.enable(rr::Capability::blend);
        gl.blend_func(rr::BlendFactor::src_alpha, rr::BlendFactor::one_minus_src_alpha);
        gl.color(0.55f, 0.65f, 0.8f, 0.3f);
        mirror_quad(gl);
        gl.disable(rr::Capability::blend);
        gl.enable(rr::Capability::lighting);
        stencil_objects(gl);
    }
    r.image = read_tile(gl);
    return r;
}

// ================================================================ blend
// §4.1.8 with SRC_ALPHA, ONE_MINUS_SRC_ALPHA, the course's D' = (1 − α_S)·D + α_S·S: "over" is
// not commutative, so translucent surfaces must be drawn back to front — and with depth writes
// on, a near translucent surface drawn first hides what is behind it from the depth test.
// ONE, ONE (additive) commutes: any order gives the same sum.

enum class BlendCase { back_to_front, front_to_back_depth, front_to_back_nodepth, additive };

Image blend_tile(BlendCase c) {
    rr::Context gl(kTile, kTile);
    clear(gl, 0, 0, 0);
    pixel_space(gl);
    gl.matrix_mode(rr::MatrixMode::projection);
    gl.load_identity();
    gl.ortho(0, kTile, 0, kTile, 0, 10);  // z = −depth: near quads have small depth
    gl.matrix_mode(rr::MatrixMode::modelview);
    gl.enable(rr::Capability::depth_test);
    // A grey checkerboard far behind.
    for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
            const float v = (i + j) % 2 ? 0.35f : 0.12f;
            gl.color(v, v, v);
            const float x = i * 32.0f, y = j * 32.0f;
            gl.begin(rr::Primitive::quads);
            gl.vertex(x, y, -9); gl.vertex(x + 32, y, -9); gl.vertex(x + 32, y + 32, -9); gl.vertex(x, y + 32, -9);
            gl.end();
        }
    struct Quad { float x, y, depth; Vec4f c; };
    const Quad quads[3] = {{38, 96, 1, {1, 0.1f, 0.1f, 0.5f}},     // near: red
                           {86, 46, 2, {0.1f, 1, 0.15f, 0.5f}},    // middle: green
                           {134, 100, 3, {0.15f, 0.3f, 1, 0.5f}}}; // far: blue
    gl.enable(rr::Capability::blend);
    if (c == BlendCase::additive)
        gl.blend_func(rr::BlendFactor::one, rr::BlendFactor::one);
    else
        gl.blend_func(rr::BlendFactor::src_alpha, rr::BlendFactor::one_minus_src_alpha);
    if (c == BlendCase::front_to_back_nodepth || c == BlendCase::additive) gl.depth_mask(false);
    const bool back_to_front = c == BlendCase::back_to_front || c == BlendCase::additive;
    for (int k = 0; k < 3; ++k) {
        const Quad& q = quads[back_to_front ? 2 - k : k];
        gl.color(q.c.x, q.c.y, q.c.z, q.c.w);
        gl.begin(rr::Primitive::quads);
        gl.vertex(q.x, q.y, -q.depth); gl.vertex(q.x + 90, q.y, -q.depth);
        gl.vertex(q.x + 90, q.y + 110, -q.depth); gl.vertex(q.x, q.y + 110, -q.depth);
        gl.end();
    }
    Image img = read_tile(gl);
    const char* names[3] = {"1 near", "2", "3 far"};
    for (int k = 0; k < 3; ++k) {
        const Quad& q = quads[k];
        label(img, int(q.x) + 3, kTile - int(q.y) - 12, names[k]);
    }
    const char* order = back_to_front ? "drawn: 3, 2, 1" : "drawn: 1, 2, 3";
    label(img, 6, kTile - 16, order);
    return img;
}

// ================================================================ scenes
// The scene renderer (render/raster/scene_renderer.hpp) on shipped scenes at tile size.

Result<render::SceneDesc> load(const DemoEnv& env, const char* name) {
    return render::load_scene((fs::path(env.data_dir) / "scenes" / name).string());
}

rr::SceneRasterOptions tile_options(int msaa = 1) {
    rr::SceneRasterOptions o;
    o.width = kTile;
    o.height = kTile * 3 / 4;
    o.msaa = msaa;
    return o;
}

Result<Image> render(const render::Scene& scene, const rr::SceneRasterOptions& o) {
    auto r = rr::render_scene_raster(scene, o);
    if (!r) return r.error();
    return rgb_image(r->width, r->height, r->rgb);
}

Result<Image> render_accum(const render::SceneDesc& desc, double frame, const rr::SceneRasterOptions& o,
                           const rr::AccumOptions& a) {
    auto r = rr::render_scene_raster_accum(desc, frame, o, a);
    if (!r) return r.error();
    return rgb_image(r->width, r->height, r->rgb);
}

// A kTile² crop of `src` around (cx, cy) enlarged `factor` times (nearest neighbour).
Result<Image> zoom(const Image& src, int cx, int cy, int factor) {
    auto made = Image::create(kTile, kTile * 3 / 4, 3, SampleType::float32, ColorSpace::linear_srgb);
    if (!made) return made.error();
    const int x0 = cx - made->width() / (2 * factor), y0 = cy - made->height() / (2 * factor);
    for (int y = 0; y < made->height(); ++y)
        for (int x = 0; x < made->width(); ++x) {
            const int sx = std::clamp(x0 + x / factor, 0, src.width() - 1), sy = std::clamp(y0 + y / factor, 0, src.height() - 1);
            std::copy_n(src.row_as<float>(sy) + 3 * sx, 3, made->row_as<float>(y) + 3 * x);
        }
    return made;
}

// The eye turned about the look-at point's vertical axis.
Vec3 turned_eye(const render::Camera& c, double degrees) {
    const double a = degrees * kPi / 180;
    const Vec3 d = c.eye - c.look_at;
    return c.look_at + Vec3{d.x * std::cos(a) + d.z * std::sin(a), d.y, -d.x * std::sin(a) + d.z * std::cos(a)};
}

}  // namespace

Status demo_stencil(const DemoEnv&, DemoOutput& out) {
    MirrorResult mask = mirror(MirrorStep::mask_only);
    // The stencil buffer as grey: 0 black, 1 white.
    auto grey = Image::create(kTile, kTile, 1, SampleType::uint8, ColorSpace::srgb);
    if (!grey) return grey.error();
    for (int y = 0; y < kTile; ++y)
        for (int x = 0; x < kTile; ++x)
            grey->row_as<std::uint8_t>(y)[x] = mask.stencil[std::size_t(y) * kTile + std::size_t(x)] ? 255 : 0;
    if (Status st = out.png("stencil-buffer.png", grey->view(), "the stencil buffer after the mask pass (0 black, 1 white)"); !st)
        return st;
    std::vector<PanelTile> tiles;
    tiles.push_back({std::move(*grey), "1. stencil",
                     "Pass 1: the mirror quad drawn with ALWAYS, REPLACE 1, colour and depth writes off. The "
                     "stencil buffer (read_stencil): 1 on the mirror, 0 elsewhere."});
    tiles.push_back({mirror(MirrorStep::reflection_only).image, "2. reflection",
                     "Pass 2: the scene mirrored by scale(1, -1, 1), light mirrored, front faces clockwise, "
                     "drawn where stencil = 1 (EQUAL 1, KEEP)."});
    tiles.push_back({mirror(MirrorStep::with_stencil).image, "3. mirror",
                     "Passes 3 and 4: the mirror's glass blended over the reflection (alpha 0.3), then the "
                     "real scene."});
    tiles.push_back({mirror(MirrorStep::without_stencil).image, "no stencil",
                     "The same without the stencil test: the reflection leaks out beyond the mirror's edges."});
    PanelOptions po;
    po.title = "stencil";
    po.subtitle = "A planar mirror through a stencil mask (OpenGL 2.1 sec. 4.1.5, the stencil test; sec. 4.1.8 "
                  "blending for the glass).";
    po.columns = 4;
    return out.panel("stencil.png", tiles, po, "a stencilled planar mirror, step by step");
}

Status demo_blend(const DemoEnv&, DemoOutput& out) {
    std::vector<PanelTile> tiles;
    tiles.push_back({blend_tile(BlendCase::back_to_front), "back to front",
                     "SRC_ALPHA, ONE_MINUS_SRC_ALPHA, alpha 0.5, far to near, depth test and writes on: each "
                     "quad is blended over what lies behind it. Correct."});
    tiles.push_back({blend_tile(BlendCase::front_to_back_depth), "front to back",
                     "Near to far with depth writes on: the near quad writes its depth first, the quads "
                     "behind fail the depth test where it covers them and vanish. Wrong."});
    tiles.push_back({blend_tile(BlendCase::front_to_back_nodepth), "no depth writes",
                     "Near to far with depth writes off: everything is drawn, but D' = (1 - a) D + a S is not "
                     "commutative - the far quad ends up on top. Wrong."});
    tiles.push_back({blend_tile(BlendCase::additive), "ONE, ONE",
                     "Additive blending D' = D + S: commutative, so any order gives this picture; it only "
                     "brightens (light, glow), it cannot darken."});
    PanelOptions po;
    po.title = "blend";
    po.subtitle = "Transparency by blending (OpenGL 2.1 sec. 4.1.8): three translucent quads at depths 1, 2, 3 "
                  "over a grey checkerboard; order and depth writes matter.";
    po.columns = 4;
    return out.panel("blend.png", tiles, po, "blending order and depth writes");
}

Status demo_billboard(const DemoEnv& env, DemoOutput& out) {
    auto desc = load(env, "billboards.json");
    if (!desc) return desc.error();
    desc->camera_keys.clear();
    auto front = render::scene_at_frame(*desc, 0);
    if (!front) return front.error();
    const rr::SceneRasterOptions o = tile_options(4);
    auto a = render(*front, o);
    if (!a) return a.error();
    // The camera turned by 65 degrees about the scene's centre: flattened again for the new eye,
    // the quads turn to face it ...
    render::SceneDesc moved = *desc;
    moved.base.camera.eye = turned_eye(desc->base.camera, 65);
    auto side = render::scene_at_frame(moved, 0);
    if (!side) return side.error();
    auto b = render(*side, o);
    if (!b) return b.error();
    // ... while the frame flattened for the first camera, seen from there, shows them still
    // facing the first camera.
    render::Scene observer = *front;
    observer.camera = side->camera;
    auto c = render(observer, o);
    if (!c) return c.error();
    std::vector<PanelTile> tiles;
    tiles.push_back({std::move(*a), "the camera",
                     "data/scenes/billboards.json, rasterized: each tree is one textured quad turned to face "
                     "the camera (cylindrically, about the up axis; the small one spherically), cut by the alpha "
                     "test (GEQUAL 0.5, sec. 4.1.4)."});
    tiles.push_back({std::move(*b), "camera turned 65",
                     "The camera moved 65 degrees around: the scene is flattened again for the new eye and "
                     "every quad turns to face it. The trees look the same from everywhere."});
    tiles.push_back({std::move(*c), "not turned",
                     "The frame flattened for the first camera, seen from the turned one: the quads still face "
                     "the first camera and show as thin slanted cards."});
    PanelOptions po;
    po.title = "billboard";
    po.subtitle = "Billboards (render/scene/SCENE.md): a textured quad oriented per frame towards the eye, "
                  "drawn by the rasterizer's scene renderer with 4x MSAA.";
    po.columns = 3;
    return out.panel("billboard.png", tiles, po, "billboards from the camera and from aside");
}

Status demo_accum(const DemoEnv& env, DemoOutput& out) {
    auto whitted = load(env, "whitted.json");
    if (!whitted) return whitted.error();
    auto frame = render::scene_at_frame(*whitted, 0);
    if (!frame) return frame.error();
    rr::SceneRasterOptions o = tile_options();
    o.shading = rr::Shading::phong;
    auto one = render(*frame, o);
    if (!one) return one.error();
    rr::AccumOptions aa;
    aa.passes = 16;
    auto many = render_accum(*whitted, 0, o, aa);
    if (!many) return many.error();
    const int zx = 214, zy = 120;  // the blue sphere against the checkerboard
    auto zoom_one = zoom(*one, zx, zy, 4);
    auto zoom_many = zoom(*many, zx, zy, 4);
    if (!zoom_one) return zoom_one.error();
    if (!zoom_many) return zoom_many.error();

    auto anim = load(env, "animation.json");
    if (!anim) return anim.error();
    rr::AccumOptions blur;
    blur.passes = 12;
    blur.shutter_open = 8;
    blur.shutter_close = 12;
    auto moving = render_accum(*anim, 10, tile_options(), blur);
    if (!moving) return moving.error();

    auto dof = load(env, "dof.json");
    if (!dof) return dof.error();
    rr::SceneRasterOptions od = tile_options();
    od.shading = rr::Shading::phong;
    rr::AccumOptions lens;
    lens.passes = 16;
    auto focused = render_accum(*dof, 0, od, lens);
    if (!focused) return focused.error();

    std::vector<PanelTile> tiles;
    tiles.push_back({std::move(*one), "1 pass",
                     "data/scenes/whitted.json, one pass: every pixel samples its centre; edges are stair steps."});
    tiles.push_back({std::move(*many), "16 passes",
                     "16 passes, each with the projection jittered by a sub-pixel Halton offset, summed with "
                     "glAccum(ACCUM, 1/16) and returned (RETURN): anti-aliased."});
    tiles.push_back({std::move(*moving), "motion blur",
                     "data/scenes/animation.json at frame 10: 12 passes at times spread over the shutter, "
                     "frames 8 to 12, averaged: what moves is blurred along its path."});
    tiles.push_back({std::move(*zoom_one), "1 pass, 4x",
                     "The blue sphere of the 1-pass picture enlarged 4 times (nearest neighbour): hard jaggies."});
    tiles.push_back({std::move(*zoom_many), "16 passes, 4x",
                     "The same region of the 16-pass picture: the edge pixels hold the covered fraction."});
    tiles.push_back({std::move(*focused), "depth of field",
                     "data/scenes/dof.json: 16 passes with the eye moved on the lens disc and the frustum "
                     "sheared so the focal plane stays put (Haeberli and Akeley): near and far spheres blur."});
    PanelOptions po;
    po.title = "accum";
    po.subtitle = "The accumulation buffer (OpenGL 2.1 sec. 4.2.4, glAccum): several renders of a frame averaged - "
                  "anti-aliasing, motion blur and depth of field with the same mechanism "
                  "(render_scene_raster_accum).";
    po.columns = 3;
    return out.panel("accum.png", tiles, po, "accumulation: anti-aliasing, motion blur, depth of field");
}

}  // namespace imgtool::cli::demos
