// The rasterizer's renderer of the shared scenes: agreement with the ray tracer on a scene
// without shadows or reflections (per-pixel Phong, course lighting, PSNR ≥ 35 dB on the 8-bit
// sRGB pictures), every shipped scene renders, the statistics show the skipped work and the
// adaptive tessellation, and scenes it cannot draw get clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <array>
#include <fstream>
#include <sstream>

#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"
#include "render/raster/scene_renderer.hpp"
#include "render/ray/tracer.hpp"
#include "render/scene/scene_json.hpp"

namespace imgtool::render::raster {
namespace {

Scene parse(const std::string& json) {
    auto d = parse_scene(json, "test.json", IMGTOOL_SOURCE_DIR);
    EXPECT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    EXPECT_TRUE(s.ok());
    return std::move(*s);
}

Scene load(const std::string& name) {
    auto d = load_scene(std::string(IMGTOOL_SOURCE_DIR) + "/data/scenes/" + name + ".json");
    EXPECT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    EXPECT_TRUE(s.ok());
    return std::move(*s);
}

// The ray tracer's picture that the rasterizer is compared with: 16 jittered samples per pixel.
Result<RenderResult> reference_render(const Scene& scene) {
    RenderOptions ro;
    ro.aa = AaMode::jitter;
    ro.spp = 16;
    return render(scene, ro);
}

Image srgb8(int w, int h, std::vector<float> rgb) {
    RenderResult film;
    film.width = w;
    film.height = h;
    film.rgb = std::move(rgb);
    auto img = to_srgb8(film);
    EXPECT_TRUE(img.ok());
    return std::move(*img);
}

// Two spheres side by side and a polygon above them, under a point light above and a
// directional light from the front: nothing casts a shadow on anything visible (the shadows
// fall down and back), no mirrors: the two renderers must agree.
const char* kNoShadowScene = R"({
  "camera": {"eye": [0, 0.4, 6], "look_at": [0, 0, 0], "fov": 40, "width": 160, "height": 120},
  "background": [0.2, 0.25, 0.3],
  "ambient": 0.15,
  "materials": {
    "red": {"ka": [0.6, 0.1, 0.1], "kd": [0.8, 0.15, 0.1], "ks": 0.4, "shininess": 30},
    "blue": {"ka": [0.1, 0.1, 0.5], "kd": [0.1, 0.2, 0.8], "ks": 0.6, "shininess": 80},
    "wall": {"ka": 0.5, "kd": 0.6, "ks": 0.1, "shininess": 10}
  },
  "lights": [
    {"type": "point", "position": [3, 4, 6], "intensity": 0.8},
    {"type": "directional", "direction": [0.3, -0.2, -1], "intensity": 0.4}
  ],
  "objects": [
    {"type": "sphere", "center": [-1.2, 0, 0], "radius": 0.9, "material": "red"},
    {"type": "sphere", "center": [1.2, 0.1, 0.3], "radius": 0.8, "material": "blue"},
    {"type": "polygon", "vertices": [[-2.5, 1.1, -1], [2.5, 1.1, -1], [2.0, 1.9, -1.5], [-2.0, 1.9, -1.5]],
     "material": "wall"}
  ]
})";

TEST(RasterScene, AgreesWithTheRayTracerWithoutShadowsOrReflections) {
    const Scene scene = parse(kNoShadowScene);
    auto ray = reference_render(scene);
    ASSERT_TRUE(ray.ok());
    SceneRasterOptions o;
    o.shading = Shading::phong;
    o.lighting = SpecularModel::course;
    o.msaa = 16;
    auto ras = render_scene_raster(scene, o);
    ASSERT_TRUE(ras.ok()) << ras.error().describe();
    const Image a = srgb8(ray->width, ray->height, ray->rgb);
    const Image b = srgb8(ras->width, ras->height, ras->rgb);
    auto e = error_stats(a.view(), b.view());
    ASSERT_TRUE(e.ok());
    EXPECT_GE(e->psnr_db, 35.0);
    // Gouraud shading of the same scene is visibly different in the highlights but still close.
    o.shading = Shading::gouraud;
    auto gouraud = render_scene_raster(scene, o);
    ASSERT_TRUE(gouraud.ok());
    auto eg = error_stats(a.view(), srgb8(gouraud->width, gouraud->height, gouraud->rgb).view());
    ASSERT_TRUE(eg.ok());
    EXPECT_LT(eg->psnr_db, e->psnr_db);
    EXPECT_GE(eg->psnr_db, 25.0);
}

TEST(RasterScene, EveryShippedSceneRendersWithFinitePixels) {
    for (const char* name : {"whitted", "bunny", "polygons", "dof", "animation"}) {
        const Scene scene = load(name);
        SceneRasterOptions o;
        o.width = 96;
        o.height = 64;
        auto r = render_scene_raster(scene, o);
        ASSERT_TRUE(r.ok()) << name << ": " << r.error().describe();
        double sum = 0;
        for (float v : r->rgb) {
            ASSERT_TRUE(std::isfinite(v)) << name;
            sum += v;
        }
        EXPECT_GT(sum, 0) << name;
        EXPECT_GT(r->stats.triangles_rasterized, 0u) << name;
        EXPECT_GT(r->stats.fragments_shaded, 0u) << name;
    }
}

TEST(RasterScene, TessellationAdaptsToProjectedSize) {
    // The same sphere near and far: the near one gets many more triangles.
    auto sphere_at = [](double z) {
        std::ostringstream s;
        s << R"({"camera": {"eye": [0, 0, 10], "look_at": [0, 0, 0], "width": 200, "height": 150},
                 "lights": [{"type": "point", "position": [5, 5, 10]}],
                 "objects": [{"type": "sphere", "center": [0, 0, )" << z << R"(], "radius": 1}]})";
        return s.str();
    };
    auto near = render_scene_raster(parse(sphere_at(7)), {});
    auto far = render_scene_raster(parse(sphere_at(-60)), {});
    ASSERT_TRUE(near.ok());
    ASSERT_TRUE(far.ok());
    ASSERT_EQ(near->objects.size(), 1u);
    EXPECT_GT(near->objects[0].triangles, 8 * far->objects[0].triangles);
    EXPECT_GT(far->objects[0].triangles, 0u);
}

TEST(RasterScene, GouraudKeepsThePoolOfASpotLightOnAPlane) {
    // A floor under a narrow spot light and a close point light: per-vertex lighting on the
    // plane's grid must show the same pools as per-pixel lighting (the grid is refined under
    // the lights), so the two pictures are close; with the plane as one big quad they would not be.
    const Scene scene = parse(R"({
      "camera": {"eye": [0, 3, 6], "look_at": [0, 0, 0], "fov": 50, "width": 160, "height": 120},
      "ambient": 0.05,
      "materials": {"floor": {"ka": 0.2, "kd": 0.8, "ks": 0.3, "shininess": 20}},
      "lights": [
        {"type": "spot", "position": [-1, 2, 0], "direction": [0, -1, 0], "cutoff_deg": 20, "exponent": 4},
        {"type": "point", "position": [1.5, 0.4, 1], "attenuation": [0.2, 0, 1]}
      ],
      "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"}]
    })");
    SceneRasterOptions o;
    o.shading = Shading::phong;
    auto phong = render_scene_raster(scene, o);
    o.shading = Shading::gouraud;
    auto gouraud = render_scene_raster(scene, o);
    ASSERT_TRUE(phong.ok());
    ASSERT_TRUE(gouraud.ok());
    auto e = error_stats(srgb8(160, 120, phong->rgb).view(), srgb8(160, 120, gouraud->rgb).view());
    ASSERT_TRUE(e.ok());
    EXPECT_GE(e->psnr_db, 32.0);  // 34.4 dB measured
    // the pools are there: the brightest pixel is far brighter than the ambient floor
    float brightest = 0;
    for (float v : gouraud->rgb) brightest = std::max(brightest, v);
    EXPECT_GT(brightest, 0.5f);
}

// A scene (camera of w × h) by the ray tracer and by the rasterizer with 16× MSAA, and the PSNR of
// their 8-bit pictures.
struct BothRenders {
    std::vector<float> ray, raster;
    double psnr_db = 0;
};
BothRenders ray_vs_raster(const Scene& scene, int w, int h) {
    BothRenders b;
    auto ray = reference_render(scene);
    EXPECT_TRUE(ray.ok());
    SceneRasterOptions o;
    o.msaa = 16;
    auto ras = render_scene_raster(scene, o);
    EXPECT_TRUE(ras.ok()) << ras.error().describe();
    if (!ray.ok() || !ras.ok()) return b;
    auto e = error_stats(srgb8(w, h, ray->rgb).view(), srgb8(w, h, ras->rgb).view());
    EXPECT_TRUE(e.ok());
    b.ray = ray->rgb;
    b.raster = ras->rgb;
    b.psnr_db = e.ok() ? e->psnr_db : 0;
    return b;
}

// An 8 × 8 sRGB PNG of 2 × 2-texel checks in colours a and b.
void write_checks_png(const std::string& path, std::array<std::uint8_t, 3> a, std::array<std::uint8_t, 3> b) {
    auto img = Image::create(8, 8, 3, SampleType::uint8, ColorSpace::srgb);
    ASSERT_TRUE(img.ok());
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            const auto& c = ((x / 2) + (y / 2)) % 2 ? a : b;
            std::copy(c.begin(), c.end(), img->row_as<std::uint8_t>(y) + 3 * x);
        }
    ASSERT_TRUE(write_image(path, img->view()).ok());
}

TEST(RasterScene, ImageTexturesGoThroughTheTextureUnitAndMatchTheRayTracer) {
    // An 8 × 8 two-colour image on a floor seen from above (texels magnified): the ray tracer
    // (level 0, bilinear) and the rasterizer (texture unit, trilinear, MODULATE) must agree.
    const std::string png = std::string(IMGTOOL_TEST_TMP) + "/raster_floor_texture.png";
    write_checks_png(png, {230, 200, 60}, {40, 90, 200});
    const Scene scene = parse(std::string(R"({
      "camera": {"eye": [0.3, 4, 0.5], "look_at": [0, 0, 0], "fov": 40, "width": 120, "height": 90},
      "ambient": 0.3,
      "textures": {"t": {"type": "image", "file": ")") + png + R"(", "filter": "trilinear", "scale": 0.5}},
      "materials": {"floor": {"ka": 1, "kd": 0.9, "texture": "t"}},
      "lights": [{"type": "directional", "direction": [0.2, -1, 0.1], "intensity": 0.8}],
      "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"}]
    })");
    EXPECT_GE(ray_vs_raster(scene, 120, 90).psnr_db, 30.0);
}

TEST(RasterScene, TexgenGivesAMeshWithoutVtItsCoordinatesInBothRenderers) {
    // A square mesh without vt, textured through "texgen" (object-linear planes s = x/2 + ½,
    // t = z/2 + ½ in the file's coordinates): both renderers show the same checkerboard, and
    // without texgen the square is one colour (every uv is 0).
    const std::string dir = std::string(IMGTOOL_TEST_TMP);
    write_checks_png(dir + "/texgen_checks.png", {230, 210, 50}, {30, 80, 190});
    {
        std::ofstream obj(dir + "/texgen_square.obj");
        obj << "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvn 0 1 0\nf 1//1 3//1 2//1\nf 1//1 4//1 3//1\n";
    }
    auto scene_with = [&](const std::string& texgen) {
        return parse(std::string(R"({
          "camera": {"eye": [0.2, 3.2, 0.4], "look_at": [0, 0, 0], "fov": 45, "width": 96, "height": 72},
          "ambient": 0.4,
          "textures": {"t": {"type": "image", "file": ")") + dir + R"(/texgen_checks.png"}},
          "materials": {"m": {"ka": 1, "kd": 0.8, "texture": "t"}},
          "lights": [{"type": "directional", "direction": [0.1, -1, 0.2], "intensity": 0.7}],
          "objects": [{"type": "mesh", "file": ")" + dir + R"(/texgen_square.obj", "material": "m")" + texgen + R"(}]
        })");
    };
    const Scene scene = scene_with(R"(, "texgen": {"s": [0.5, 0, 0, 0.5], "t": [0, 0, 0.5, 0.5]})");
    const BothRenders both = ray_vs_raster(scene, 96, 72);
    EXPECT_GE(both.psnr_db, 30.0);
    // the checks show: many distinct reds at the centre row
    auto spread = [](const std::vector<float>& rgb, int w, int h) {
        float lo = 1e9f, hi = -1e9f;
        for (int x = w / 4; x < 3 * w / 4; ++x) {
            const float r = rgb[3 * (std::size_t(h / 2) * w + x)];
            lo = std::min(lo, r);
            hi = std::max(hi, r);
        }
        return hi - lo;
    };
    EXPECT_GT(spread(both.raster, 96, 72), 0.2f);
    EXPECT_GT(spread(both.ray, 96, 72), 0.2f);
    SceneRasterOptions o;
    o.msaa = 16;
    auto flat = render_scene_raster(scene_with(""), o);
    ASSERT_TRUE(flat.ok());
    EXPECT_LT(spread(flat->rgb, 96, 72), 0.05f);
}

SceneDesc load_desc(const std::string& name) {
    auto d = load_scene(std::string(IMGTOOL_SOURCE_DIR) + "/data/scenes/" + name + ".json");
    EXPECT_TRUE(d.ok());
    return std::move(*d);
}

double psnr(int w, int h, const std::vector<float>& a, const std::vector<float>& b) {
    auto e = error_stats(srgb8(w, h, a).view(), srgb8(w, h, b).view());
    EXPECT_TRUE(e.ok());
    return e->psnr_db;
}

TEST(RasterAccum, OnePassIsTheSingleFrameAndJitterAntiAliases) {
    const SceneDesc desc = load_desc("polygons");
    SceneRasterOptions o;
    o.width = 96;
    o.height = 64;
    auto single = render_scene_raster(*scene_at_frame(desc, 0), o);
    auto one = render_scene_raster_accum(desc, 0, o, {1, 0, 0});
    auto sixteen = render_scene_raster_accum(desc, 0, o, {16, 0, 0});
    o.msaa = 16;
    auto reference = render_scene_raster(*scene_at_frame(desc, 0), o);
    ASSERT_TRUE(single.ok() && one.ok() && sixteen.ok() && reference.ok());
    EXPECT_EQ(single->rgb, one->rgb);
    EXPECT_EQ(sixteen->passes, 16);
    // 16 jittered passes approach the 16-sample MSAA picture far better than one pass does.
    EXPECT_GT(psnr(96, 64, sixteen->rgb, reference->rgb), psnr(96, 64, one->rgb, reference->rgb) + 5);
}

TEST(RasterAccum, DepthOfFieldAgreesWithTheRayTracersThinLens) {
    const SceneDesc desc = load_desc("dof");
    const Scene scene = *scene_at_frame(desc, 0);
    RenderOptions ro;
    ro.width = 96;
    ro.height = 64;
    ro.spp = 64;
    ro.aa = AaMode::jitter;
    auto ray = render(scene, ro);
    SceneRasterOptions o;
    o.width = 96;
    o.height = 64;
    o.shading = Shading::phong;
    auto pinhole = render_scene_raster(scene, o);
    auto lens = render_scene_raster_accum(desc, 0, o, {64, 0, 0});
    ASSERT_TRUE(ray.ok() && pinhole.ok() && lens.ok());
    // The ray tracer's picture has shadows the rasterizer does not, so compare the gain: the
    // accumulated lens is much closer to the thin-lens ray tracer than the pinhole frame.
    const double with_lens = psnr(96, 64, lens->rgb, ray->rgb), without = psnr(96, 64, pinhole->rgb, ray->rgb);
    EXPECT_GT(with_lens, without + 1.0) << with_lens << " vs " << without;
}

TEST(RasterAccum, MotionBlurAveragesTheShutterInterval) {
    const SceneDesc desc = load_desc("animation");
    SceneRasterOptions o;
    o.width = 80;
    o.height = 60;
    auto blurred = render_scene_raster_accum(desc, 10, o, {8, 8, 16});
    auto start = render_scene_raster(*scene_at_frame(desc, 8), o);
    auto end = render_scene_raster(*scene_at_frame(desc, 16), o);
    ASSERT_TRUE(blurred.ok() && start.ok() && end.ok());
    ASSERT_NE(start->rgb, end->rgb);  // the scene moves in the interval
    // The blurred frame lies between the two ends: nearer to their mean than to either end.
    std::vector<float> mean(start->rgb.size());
    for (std::size_t i = 0; i < mean.size(); ++i) mean[i] = 0.5f * (start->rgb[i] + end->rgb[i]);
    const double to_mean = psnr(80, 60, blurred->rgb, mean);
    EXPECT_GT(to_mean, psnr(80, 60, blurred->rgb, start->rgb));
    EXPECT_GT(to_mean, psnr(80, 60, blurred->rgb, end->rgb));
}

TEST(RasterScene, TranslucentMaterialsBlendInBothRenderers) {
    // A translucent square (alpha 0.4) in front of a red sphere; the light travels along −x, so
    // the square casts no shadow on the sphere: the ray tracer's partial transmission and the
    // rasterizer's sorted blending must give the same picture.
    const char* json = R"({
      "camera": {"eye": [0, 0, 6], "look_at": [0, 0, 0], "fov": 40, "width": 120, "height": 90},
      "background": [0.1, 0.1, 0.3], "ambient": 0.3,
      "materials": {
        "red": {"ka": [0.8, 0.1, 0.1], "kd": [0.8, 0.1, 0.1]},
        "glass": {"ka": [0.2, 0.9, 0.3], "kd": [0.2, 0.9, 0.3], "alpha": 0.4}
      },
      "lights": [{"type": "directional", "direction": [-1, 0, 0], "intensity": 0.8}],
      "objects": [
        {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "red"},
        {"type": "polygon", "vertices": [[-0.6, -1.5, 1.5], [1.5, -1.5, 1.5], [1.5, 1.5, 1.5], [-0.6, 1.5, 1.5]],
         "material": "glass"}
      ]
    })";
    const Scene scene = parse(json);
    auto ray = reference_render(scene);
    SceneRasterOptions o;
    o.msaa = 16;
    o.shading = Shading::phong;
    auto ras = render_scene_raster(scene, o);
    ASSERT_TRUE(ray.ok() && ras.ok());
    EXPECT_GE(psnr(120, 90, ray->rgb, ras->rgb), 35.0);
    // Behind the square: 0.4 · green square + 0.6 · red sphere, neither alone.
    const std::size_t c = (std::size_t(45) * 120 + 62) * 3;  // image centre, slightly right
    EXPECT_GT(ras->rgb[c + 0], 0.1f);
    EXPECT_GT(ras->rgb[c + 1], 0.1f);
    EXPECT_NEAR(ras->rgb[c + 1], ray->rgb[c + 1], 0.03);
    EXPECT_NEAR(ras->rgb[c + 0], ray->rgb[c + 0], 0.03);
}

TEST(RasterScene, StatisticsShowTheSkippedWork) {
    const Scene scene = load("whitted");
    SceneRasterOptions o;
    o.width = 128;
    o.height = 96;
    o.shading = Shading::phong;
    auto r = render_scene_raster(scene, o);
    ASSERT_TRUE(r.ok());
    const RasterStats& s = r->stats;
    EXPECT_GT(s.triangles_culled, 0u);              // back halves of the spheres
    EXPECT_GT(s.fragments_depth_rejected, 0u);      // early depth test before Phong shading
    EXPECT_EQ(s.vertices_lit, 0u);                  // per-pixel lighting: no vertex lighting
    // Every triangle that survives reject and cull is rasterized (clipping may split one).
    EXPECT_LE(s.triangles_in - s.triangles_trivially_rejected - s.triangles_culled, s.triangles_rasterized);
    // notes say once what a rasterizer leaves out
    int kr = 0;
    for (const std::string& n : r->notes) kr += n.find("kr/kt") != std::string::npos;
    EXPECT_EQ(kr, 1);
}

TEST(RasterScene, ThreadCountDoesNotChangeThePicture) {
    const Scene scene = load("polygons");
    SceneRasterOptions o;
    o.width = 120;
    o.height = 80;
    o.msaa = 4;
    o.threads = 1;
    auto one = render_scene_raster(scene, o);
    o.threads = 2;
    auto two = render_scene_raster(scene, o);
    ASSERT_TRUE(one.ok());
    ASSERT_TRUE(two.ok());
    EXPECT_EQ(one->rgb, two->rgb);
}

TEST(RasterScene, WhatTheRasterizerCannotDrawIsAClearError) {
    std::ostringstream nine;
    nine << R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]}, "lights": [)";
    for (int i = 0; i < 9; ++i) nine << (i ? "," : "") << R"({"type": "point", "position": [0, 5, 0]})";
    nine << R"(], "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]})";
    auto r = render_scene_raster(parse(nine.str()), {});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("8"), std::string::npos) << r.error().message;
    auto wide = render_scene_raster(parse(R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]}, "lights": [{"type": "spot", "position": [0, 5, 0],
        "direction": [0, -1, 0], "cutoff_deg": 120}], "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]})"), {});
    ASSERT_FALSE(wide.ok());
    EXPECT_NE(wide.error().message.find("lights[0]"), std::string::npos) << wide.error().message;
}

}  // namespace
}  // namespace imgtool::render::raster
