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

void check_golden(const char* scene, AaMode aa, int spp, int frame = 0) {
    auto d = load_scene(test::repo_path(std::string("data/scenes/") + scene + ".json").string());
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, frame);
    ASSERT_TRUE(s.ok());
    RenderOptions o;
    o.width = 96;
    o.height = 72;
    o.aa = aa;
    o.spp = spp;
    o.frame = frame;
    auto r = render(*s, o);
    ASSERT_TRUE(r.ok());
    auto img = to_srgb8(*r);
    ASSERT_TRUE(img.ok());
    test::compare_with_golden(*img, std::string("tests/render/golden/") + scene + ".png", 40.0);
}

TEST(Golden, Whitted) { check_golden("whitted", AaMode::adaptive, 1); }
TEST(Golden, Bunny) { check_golden("bunny", AaMode::corners, 1); }
TEST(Golden, Polygons) { check_golden("polygons", AaMode::jitter, 4); }
TEST(Golden, DepthOfField) { check_golden("dof", AaMode::center, 16); }
TEST(Golden, AnimationFrame12) { check_golden("animation", AaMode::center, 1, 12); }

}  // namespace
}  // namespace imgtool::render
