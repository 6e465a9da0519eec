// Golden images: small renders of the example scenes compared with stored PNGs in
// tests/render/golden. Tolerance: PSNR >= 40 dB against the golden 8-bit image (allows
// last-bit differences of libm functions and a few checker-edge pixels flipping on another
// compiler, not a change of the picture). IMGTOOL_UPDATE_GOLDEN=1 rewrites the files.
#include <gtest/gtest.h>

#include "golden_compare.hpp"
#include "render/ray/tracer.hpp"
#include "render/scene/scene_json.hpp"

namespace imgtool::render {
namespace {

void check_golden(const char* scene_name, AaMode aa, int spp, int frame = 0) {
    const Scene scene = test::load_scene_frame(scene_name, frame);
    RenderOptions o;
    o.width = 96;
    o.height = 72;
    o.aa = aa;
    o.spp = spp;
    o.frame = frame;
    auto r = render(scene, o);
    ASSERT_TRUE(r.ok());
    auto img = to_srgb8(*r);
    ASSERT_TRUE(img.ok());
    test::compare_with_golden(*img, std::string("tests/render/golden/") + scene_name + ".png", 40.0);
}

TEST(Golden, Whitted) { check_golden("whitted", AaMode::subdivide, 1); }
TEST(Golden, Bunny) { check_golden("bunny", AaMode::corners, 1); }
TEST(Golden, Polygons) { check_golden("polygons", AaMode::jitter, 4); }
TEST(Golden, DepthOfField) { check_golden("dof", AaMode::center, 16); }
TEST(Golden, AnimationFrame12) { check_golden("animation", AaMode::center, 1, 12); }

}  // namespace
}  // namespace imgtool::render
