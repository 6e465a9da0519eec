// Compares a render with its stored golden image (tests/render/golden/, tests/render/raster/golden/):
// PSNR of the 8-bit sRGB pictures ≥ min_psnr; IMGTOOL_UPDATE_GOLDEN=1 rewrites the file instead.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"
#include "render/scene/scene_json.hpp"
#include "test_util.hpp"

namespace imgtool::test {

// Frame `frame` of data/scenes/NAME.json, flattened (a failed test if it does not load).
inline render::Scene load_scene_frame(const std::string& name, double frame) {
    auto d = render::load_scene(repo_path("data/scenes/" + name + ".json").string());
    EXPECT_TRUE(d.ok()) << d.error().describe();
    if (!d) return {};
    auto s = render::scene_at_frame(*d, frame);
    EXPECT_TRUE(s.ok());
    return s ? std::move(*s) : render::Scene{};
}

inline void compare_with_golden(const Image& img, const std::string& relative_path, double min_psnr) {
    const std::string golden = repo_path(relative_path).string();
    if (std::getenv("IMGTOOL_UPDATE_GOLDEN")) {
        ASSERT_TRUE(write_image(golden, img.view()).ok());
        GTEST_SKIP() << "rewrote " << golden;
    }
    auto ref = read_image(golden);
    ASSERT_TRUE(ref.ok()) << ref.error().describe();
    auto st = error_stats(ref->view(), img.view());
    ASSERT_TRUE(st.ok()) << st.error().describe();
    EXPECT_GE(st->psnr_db, min_psnr) << relative_path;
}

}  // namespace imgtool::test
