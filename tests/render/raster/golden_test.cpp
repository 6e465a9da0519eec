// Golden images of the rasterizer: the example scenes at 96×72 in each shading mode and both
// lighting models, against stored PNGs in tests/render/raster/golden. Tolerance: PSNR ≥ 40 dB on
// the 8-bit sRGB pictures — room for last-bit differences of libm (tessellation, pow) on another
// compiler, not for a change of the picture. They catch regressions against the rasterizer's own
// earlier output; agreement with other renderers is tested in scene_renderer_test.cpp and
// gl_compare_test.cpp. IMGTOOL_UPDATE_GOLDEN=1 rewrites the files.
#include <gtest/gtest.h>

#include "golden_compare.hpp"
#include "render/raster/scene_renderer.hpp"
#include "render/ray/tracer.hpp"
#include "render/scene/scene_json.hpp"

namespace imgtool::render::raster {
namespace {

void check(const char* scene_name, Shading shading, SpecularModel lighting, int msaa, const char* tag, int frame = 0) {
    const Scene scene = test::load_scene_frame(scene_name, frame);
    SceneRasterOptions o;
    o.width = 96;
    o.height = 72;
    o.shading = shading;
    o.lighting = lighting;
    o.msaa = msaa;
    auto r = render_scene_raster(scene, o);
    ASSERT_TRUE(r.ok()) << r.error().describe();
    RenderResult film;
    film.width = r->width;
    film.height = r->height;
    film.rgb = r->rgb;
    auto img = to_srgb8(film);
    ASSERT_TRUE(img.ok());
    test::compare_with_golden(*img, std::string("tests/render/raster/golden/") + scene_name + "_" + tag + ".png", 40.0);
}

TEST(RasterGolden, WhittedGouraud) { check("whitted", Shading::gouraud, SpecularModel::course, 1, "gouraud"); }
TEST(RasterGolden, WhittedPhongMsaa4) { check("whitted", Shading::phong, SpecularModel::course, 4, "phong_msaa4"); }
TEST(RasterGolden, BunnyGlLighting) { check("bunny", Shading::gouraud, SpecularModel::gl, 1, "gl"); }
TEST(RasterGolden, PolygonsFlat) { check("polygons", Shading::flat, SpecularModel::course, 1, "flat"); }
TEST(RasterGolden, PolygonsPhong) { check("polygons", Shading::phong, SpecularModel::course, 4, "phong"); }
TEST(RasterGolden, DofSpheres) { check("dof", Shading::phong, SpecularModel::course, 1, "phong"); }
TEST(RasterGolden, AnimationFrame12) { check("animation", Shading::gouraud, SpecularModel::course, 1, "f12", 12); }

}  // namespace
}  // namespace imgtool::render::raster
