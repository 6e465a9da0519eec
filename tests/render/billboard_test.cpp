// Billboards (render/scene/SCENE.md, "Billboards"): the scene keys and their errors, the
// camera-facing quad made when a frame is flattened (render/scene/hierarchy.cpp), the ray
// tracer's alpha cut for nearest hits and shadow rays (render/ray/intersect.cpp), and the
// rasterizer's alpha-tested drawing of data/scenes/billboards.json against the ray tracer's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "color/core/image_io.hpp"
#include "color/transfer.hpp"
#include "render/raster/scene_renderer.hpp"
#include "render/ray/intersect.hpp"
#include "render/ray/plan.hpp"
#include "render/ray/shade.hpp"
#include "render/ray/tracer.hpp"
#include "render/scene/scene_json.hpp"

namespace imgtool::render {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    fs::path dir = fs::path(IMGTOOL_TEST_TMP) / "billboard_test" / info->name();
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// A 2 × 1 RGBA texture: left texel transparent red, right texel opaque white. With "nearest"
// and "clamp", u < ½ is cut and u ≥ ½ is solid.
void write_half_texture(const fs::path& dir) {
    auto img = Image::create(2, 1, 4, SampleType::uint8);
    ASSERT_TRUE(img.ok());
    const std::uint8_t px[8] = {255, 0, 0, 0, 255, 255, 255, 255};
    for (int k = 0; k < 8; ++k) img->row_as<std::uint8_t>(0)[k] = px[k];
    const Status st = write_image((dir / "half.png").string(), img->view());
    ASSERT_TRUE(st.ok()) << st.error().describe();
}

// A scene around one billboard: `objects` is the JSON of the objects array.
std::string scene_text(const std::string& objects, const std::string& camera = R"({"eye": [0, 1, 5], "look_at": [0, 1, 0]})",
                       const std::string& lights = "[]") {
    return R"({"camera": )" + camera + R"(,
      "textures": {"half": {"type": "image", "file": "half.png", "filter": "nearest", "wrap": "clamp"},
                   "check": {"type": "checker"}},
      "materials": {"wall": {"ka": 0.5, "kd": 0.5}, "leaf": {"ka": 0.3, "kd": 0.6, "ks": 0.2}},
      "lights": )" + lights + R"(,
      "objects": )" + objects + "}";
}

Result<SceneDesc> parse(const fs::path& dir, const std::string& text) { return parse_scene(text, "test.json", dir.string()); }

std::string error_of(const fs::path& dir, const std::string& objects) {
    auto d = parse(dir, scene_text(objects));
    return d ? std::string("(parsed)") : d.error().describe();
}

Vec3 normal_of(const Triangle& t) { return normalize(cross(t.p[1] - t.p[0], t.p[2] - t.p[0])); }

// ---- parser ----

TEST(BillboardParse, KeysAndDefaults) {
    const fs::path dir = scratch();
    write_half_texture(dir);
    auto d = parse(dir, scene_text(R"([{"type": "billboard", "position": [1, 0, 2], "size": 2, "texture": "half"},
        {"type": "billboard", "position": [0, 0, 0], "size": [1, 3], "texture": "half", "axis": "spherical", "material": "leaf"},
        {"type": "billboard", "position": [0, 0, 1], "size": 1, "texture": "half"}])"));
    ASSERT_TRUE(d.ok()) << d.error().describe();
    const auto& shapes = d->nodes[0].shapes;
    ASSERT_EQ(shapes.size(), 3u);
    EXPECT_TRUE(shapes[0].is_billboard);
    EXPECT_EQ(shapes[0].billboard.position, (Vec3{1, 0, 2}));
    EXPECT_EQ(shapes[0].billboard.width, 2);
    EXPECT_EQ(shapes[0].billboard.height, 2);
    EXPECT_FALSE(shapes[0].billboard.spherical);
    EXPECT_EQ(shapes[1].billboard.width, 1);
    EXPECT_EQ(shapes[1].billboard.height, 3);
    EXPECT_TRUE(shapes[1].billboard.spherical);
    // The default material: ka = kd = 1, ks = 0, the texture, the alpha test; made once.
    const Material& m0 = d->base.materials[std::size_t(shapes[0].billboard.material)];
    EXPECT_EQ(m0.ka, Vec3(1));
    EXPECT_EQ(m0.kd, Vec3(1));
    EXPECT_EQ(m0.ks, Vec3(0));
    EXPECT_TRUE(m0.alpha_test);
    EXPECT_GE(m0.texture, 0);
    EXPECT_EQ(shapes[2].billboard.material, shapes[0].billboard.material);
    // A named material is copied with the texture and the alpha test added.
    const Material& m1 = d->base.materials[std::size_t(shapes[1].billboard.material)];
    EXPECT_EQ(m1.kd, Vec3(0.6));
    EXPECT_EQ(m1.ks, Vec3(0.2));
    EXPECT_TRUE(m1.alpha_test);
    EXPECT_EQ(m1.texture, m0.texture);
    // The named material itself is untouched.
    for (const Material& m : d->base.materials)
        if (m.name == "leaf") {
            EXPECT_FALSE(m.alpha_test);
        }
}

TEST(BillboardParse, ErrorsCarryTheJsonPath) {
    const fs::path dir = scratch();
    write_half_texture(dir);
    auto has = [](const std::string& e, const std::string& part) {
        EXPECT_NE(e.find(part), std::string::npos) << "expected \"" << part << "\" in: " << e;
    };
    const std::string o = R"([{"type": "billboard", "position": [0, 0, 0], )";
    has(error_of(dir, o + R"("size": 0, "texture": "half"}])"), "scene.objects[0].size");
    has(error_of(dir, o + R"("size": -1, "texture": "half"}])"), "must be > 0");
    has(error_of(dir, o + R"("size": [1, 0], "texture": "half"}])"), "scene.objects[0].size[1]");
    has(error_of(dir, o + R"("size": [1, 2, 3], "texture": "half"}])"), "scene.objects[0].size");
    has(error_of(dir, o + R"("texture": "half"}])"), "scene.objects[0].size");
    has(error_of(dir, o + R"("size": 1, "texture": "nope"}])"), "unknown texture \"nope\"");
    has(error_of(dir, o + R"("size": 1, "texture": "check"}])"), "not an image texture");
    has(error_of(dir, o + R"("size": 1}])"), "scene.objects[0]");
    has(error_of(dir, o + R"("size": 1, "texture": "half", "axis": "conical"}])"), "scene.objects[0].axis");
    has(error_of(dir, o + R"("size": 1, "texture": "half", "material": "nope"}])"), "scene.objects[0].material");
    has(error_of(dir, o + R"("size": 1, "texture": "half", "radius": 1}])"), "radius");
    has(error_of(dir, R"([{"type": "billboard", "size": 1, "texture": "half"}])"), "scene.objects[0].position");
}

// ---- flattening ----

TEST(BillboardFlatten, CylindricalFacesTheEyeAndStaysUpright) {
    const fs::path dir = scratch();
    write_half_texture(dir);
    auto d = parse(dir, scene_text(R"([{"type": "billboard", "position": [1, 0, -2], "size": [1, 2], "texture": "half"}])",
                                   R"({"eye": [4, 6, 3], "look_at": [0, 0, 0]})"));
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    ASSERT_TRUE(s.ok()) << s.error().describe();
    ASSERT_EQ(s->triangles.size(), 2u);
    const Vec3 eye{4, 6, 3}, centre{1, 1, -2};
    for (const Triangle& t : s->triangles) {
        const Vec3 n = normal_of(t);
        EXPECT_GT(dot(n, eye - centre), 0);
        EXPECT_NEAR(n.y, 0, 1e-12);  // vertical quad
        // Facing the eye's horizontal direction.
        const Vec3 h = normalize(Vec3{eye.x - 1, 0, eye.z + 2});
        EXPECT_NEAR(dot(n, h), 1, 1e-12);
    }
    const Triangle& a = s->triangles[0];
    // Bottom edge centred on the position, width 1; the right edge vertical, height 2.
    EXPECT_NEAR(length((a.p[0] + a.p[1]) * 0.5 - Vec3{1, 0, -2}), 0, 1e-12);
    EXPECT_NEAR(length(a.p[1] - a.p[0]), 1, 1e-12);
    EXPECT_NEAR(length(a.p[2] - a.p[1] - Vec3{0, 2, 0}), 0, 1e-12);
    // uv (0,0) bottom-left, (1,0) bottom-right, (1,1) top-right.
    EXPECT_EQ(a.uv[0][0], 0); EXPECT_EQ(a.uv[0][1], 0);
    EXPECT_EQ(a.uv[1][0], 1); EXPECT_EQ(a.uv[1][1], 0);
    EXPECT_EQ(a.uv[2][0], 1); EXPECT_EQ(a.uv[2][1], 1);
    // Seen from the eye, u grows to the right: (p1 − p0) along the camera's right vector.
    const Vec3 fwd = normalize(Vec3{0, 0, 0} - eye), right = normalize(cross(fwd, Vec3{0, 1, 0}));
    EXPECT_GT(dot(a.p[1] - a.p[0], right), 0);
}

TEST(BillboardFlatten, SphericalFacesTheEyeFully) {
    const fs::path dir = scratch();
    write_half_texture(dir);
    auto d = parse(dir, scene_text(R"([{"type": "billboard", "position": [0, 0, 0], "size": 1, "texture": "half", "axis": "spherical"}])",
                                   R"({"eye": [2, 7, 3], "look_at": [0, 0, 0]})"));
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    ASSERT_TRUE(s.ok());
    ASSERT_EQ(s->triangles.size(), 2u);
    const Vec3 eye{2, 7, 3};
    for (const Triangle& t : s->triangles) {
        EXPECT_NEAR(dot(normal_of(t), normalize(eye)), 1, 1e-12);  // rotated about the bottom centre
        const Vec3 centre = (t.p[0] + t.p[1] + t.p[2]) / 3;
        EXPECT_GT(dot(normal_of(t), eye - centre), 0);
    }
}

TEST(BillboardFlatten, GroupTransformsMoveAndScaleIt) {
    const fs::path dir = scratch();
    write_half_texture(dir);
    auto d = parse(dir, scene_text(R"([{"type": "group", "transform": [{"scale": 2}, {"translate": [3, 0, 0]}],
        "objects": [{"type": "billboard", "position": [0, 1, 0], "size": [1, 1.5], "texture": "half"}]}])"));
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    ASSERT_TRUE(s.ok());
    ASSERT_EQ(s->triangles.size(), 2u);
    const Triangle& a = s->triangles[0];
    EXPECT_NEAR(length((a.p[0] + a.p[1]) * 0.5 - Vec3{3, 2, 0}), 0, 1e-12);
    EXPECT_NEAR(length(a.p[1] - a.p[0]), 2, 1e-12);
    EXPECT_NEAR(length(a.p[2] - a.p[1]), 3, 1e-12);
}

// ---- the ray tracer's alpha cut ----

// A billboard of width 2, height 2 at z = 0 in front of a wall (a plane at z = −2); the eye on +z.
Scene cut_scene(const fs::path& dir, const std::string& lights = "[]", const std::string& extra = "") {
    auto d = parse(dir, scene_text(R"([{"type": "billboard", "position": [0, 0, 0], "size": 2, "texture": "half"},
        {"type": "plane", "point": [0, 0, -2], "normal": [0, 0, 1], "material": "wall"})" + extra + "]",
                                   R"({"eye": [0, 1, 5], "look_at": [0, 1, 0]})", lights));
    EXPECT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    EXPECT_TRUE(s.ok());
    return std::move(*s);
}

TEST(BillboardRay, TransparentTexelsLetTheRayThrough) {
    const fs::path dir = scratch();
    write_half_texture(dir);
    const Scene s = cut_scene(dir);
    for (AccelKind accel : {AccelKind::none, AccelKind::bvh, AccelKind::octree}) {
        SceneIntersector world(s, accel);
        EXPECT_TRUE(world.alpha_tested());
        Stats st;
        // Through u = ¼ (x = −0.5, transparent): the wall behind at z = −2.
        Ray r{{-0.5, 1, 5}, {0, 0, -1}};
        Hit h;
        ASSERT_TRUE(world.nearest(r, h, st)) << to_string(accel);
        EXPECT_NEAR(h.t, 7, 1e-9) << to_string(accel);
        EXPECT_FALSE(s.materials[std::size_t(h.material)].alpha_test);
        // Through u = ¾ (x = +0.5, opaque): the billboard at z = 0, uv there.
        Ray q{{0.5, 1, 5}, {0, 0, -1}};
        Hit g;
        ASSERT_TRUE(world.nearest(q, g, st));
        EXPECT_NEAR(g.t, 5, 1e-9);
        EXPECT_TRUE(s.materials[std::size_t(g.material)].alpha_test);
        EXPECT_NEAR(g.u, 0.75, 1e-9);
        EXPECT_NEAR(g.v, 0.5, 1e-9);
        // Occlusion between the eye side and a point just in front of the wall.
        Ray o1{{-0.5, 1, 5}, {0, 0, -1}, 0, 6.5};
        Ray o2{{0.5, 1, 5}, {0, 0, -1}, 0, 6.5};
        EXPECT_FALSE(world.occluded(o1, st));
        EXPECT_TRUE(world.occluded(o2, st));
        // A packet of rays over both halves agrees with the single rays.
        Ray rays[8];
        Hit hits[8];
        for (int i = 0; i < 8; ++i) rays[i] = Ray{{-0.875 + 0.25 * i, 1, 5}, {0, 0, -1}};
        const std::uint64_t found = world.nearest_packet(rays, 8, hits, st);
        EXPECT_EQ(found, 0xffu);
        for (int i = 0; i < 8; ++i) EXPECT_NEAR(hits[i].t, i < 4 ? 7 : 5, 1e-9) << i;
    }
}

TEST(BillboardRay, NoAlphaTestWithoutBillboards) {
    const fs::path dir = scratch();
    write_half_texture(dir);
    auto d = parse(dir, scene_text(R"([{"type": "plane", "normal": [0, 1, 0], "material": "wall"}])"));
    ASSERT_TRUE(d.ok());
    auto s = scene_at_frame(*d, 0);
    ASSERT_TRUE(s.ok());
    SceneIntersector world(*s, AccelKind::bvh);
    EXPECT_FALSE(world.alpha_tested());
}

TEST(BillboardRay, ShadowHasHolesWhereTheTextureIsTransparent) {
    const fs::path dir = scratch();
    write_half_texture(dir);
    // A floor at y = 0 and the billboard standing on it; a directional light from the front
    // (travelling towards −z, 45° down) throws its shadow onto the floor behind it (z in [−2, 0]).
    const Scene s = cut_scene(dir, R"([{"type": "directional", "direction": [0, -1, -1]}])",
                              R"(, {"type": "plane", "normal": [0, 1, 0], "material": "wall"})");
    const RenderPlan plan = make_plan(s, AccelChoice::bvh);
    ASSERT_TRUE(plan.shadows);
    SceneIntersector world(s, plan.accel);
    ShadeContext ctx{s, world, plan, 0, 0.01};
    Stats st;
    // Floor points at z = −1 seen straight from above (the vertical ray misses the billboard):
    // behind the opaque half (x > 0) in shadow, behind the cut half (x < 0) lit; beside it lit.
    auto floor_at = [&](double x) {
        Ray r{{x, 0.9, -1}, {0, -1, 0}};
        return trace(ctx, r, 0, 1, RayKind::primary, st).y;
    };
    const double hole = floor_at(-0.5), shadow = floor_at(0.5), open = floor_at(2.5);
    EXPECT_NEAR(hole, open, 1e-9);
    EXPECT_LT(shadow, 0.5 * open);
}

// ---- the rasterizer's alpha test ----

TEST(BillboardRaster, AlphaTestCutsTheQuadLikeTheRayTracer) {
    const fs::path dir = scratch();
    write_half_texture(dir);
    const Scene s = cut_scene(dir);  // no lights: ka·texture·La = 0.2 on the billboard, 0.1 on the wall
    raster::SceneRasterOptions o;
    auto ras = raster::render_scene_raster(s, o);
    ASSERT_TRUE(ras.ok()) << ras.error().describe();
    auto ray = render(s, RenderOptions{});
    ASSERT_TRUE(ray.ok());
    // 320 × 240, fov 45°: x = ∓0.5 at z = 0 (distance 5) falls on columns 160 ∓ 0.5/(5·tan 22.5°)·120.
    const int dx = int(std::lround(0.5 / (5 * std::tan(22.5 * M_PI / 180)) * 120));
    auto px = [](const std::vector<float>& rgb, int x, int y, int c) { return rgb[(std::size_t(y) * 320 + x) * 3 + c]; };
    for (const std::vector<float>* img : {&ras->rgb, &ray->rgb}) {
        // Cut half: the wall shows through (grey 0.1, not the texel's red 0.2, 0, 0).
        EXPECT_NEAR(px(*img, 160 - dx, 120, 0), 0.1, 1e-3);
        EXPECT_NEAR(px(*img, 160 - dx, 120, 1), 0.1, 1e-3);
        // Solid half: the white texel under La = 0.2.
        EXPECT_NEAR(px(*img, 160 + dx, 120, 1), 0.2, 1e-3);
    }
}

// ---- both renderers on data/scenes/billboards.json ----

// PSNR (dB) of two linear RGB renders after sRGB 8-bit encoding, as `imgtool compare` reports.
double psnr_srgb8(const std::vector<float>& a, const std::vector<float>& b) {
    double se = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double x = std::floor(color::srgb_encode_clamped(a[i]) * 255 + 0.5);
        const double y = std::floor(color::srgb_encode_clamped(b[i]) * 255 + 0.5);
        se += (x - y) * (x - y);
    }
    const double mse = se / double(a.size());
    return mse == 0 ? INFINITY : 10 * std::log10(255.0 * 255.0 / mse);
}

double ray_vs_raster(const Scene& s) {
    RenderOptions ro;
    auto ray = render(s, ro);
    EXPECT_TRUE(ray.ok());
    raster::SceneRasterOptions o;
    o.msaa = 4;
    auto ras = raster::render_scene_raster(s, o);
    EXPECT_TRUE(ras.ok()) << ras.error().describe();
    EXPECT_EQ(ray->rgb.size(), ras->rgb.size());
    return psnr_srgb8(ray->rgb, ras->rgb);
}

TEST(BillboardScene, RasterizerAndRayTracerAgree) {
    auto d = load_scene(std::string(IMGTOOL_SOURCE_DIR) + "/data/scenes/billboards.json");
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    ASSERT_TRUE(s.ok());
    EXPECT_EQ(s->triangles.size(), 8u);  // four billboards
    // Shadow-free variant: no lights (only ka·texture·La, where the two renderers differ only
    // by sampling: 4× MSAA and the mip-mapped trees against one ray per pixel).
    Scene flat = *s;
    flat.lights.clear();
    flat.ambient = Vec3(0.9);
    const double p_flat = ray_vs_raster(flat);
    EXPECT_GT(p_flat, 34.0) << "shadow-free";
    // The scene as it is: the ray tracer adds the trees' shadows.
    const double p_full = ray_vs_raster(*s);
    EXPECT_GT(p_full, 28.0) << "with the ray tracer's shadows";
    std::printf("billboards.json ray vs raster PSNR: %.2f dB shadow-free, %.2f dB with shadows\n", p_flat, p_full);
}

}  // namespace
}  // namespace imgtool::render
