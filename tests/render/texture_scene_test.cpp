// Image textures from files and the scene's texture keys (render/scene/texture.hpp,
// render/scene/scene_json.cpp): alpha kept from RGBA and grey-alpha PNGs written by the test,
// opaque where the file has none, colour decoded from sRGB, rows turned t-up; "filter",
// "mipmap" and "wrap" mapped to OpenGL sampler state, and their errors with JSON paths.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "color/core/image_io.hpp"
#include "color/transfer.hpp"
#include "render/scene/scene_json.hpp"
#include "render/scene/texture.hpp"

namespace imgtool::render {
namespace {

namespace fs = std::filesystem;

constexpr TextureWrap kRepeat = TextureWrap::repeat;
constexpr TextureWrap kClamp = TextureWrap::clamp_to_edge;
constexpr TextureWrap kMirror = TextureWrap::mirrored_repeat;

// ---- files ----

fs::path scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    fs::path dir = fs::path(IMGTOOL_TEST_TMP) / "texture_test" / info->name();
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// A 2 × 2 8-bit image of `channels` channels; file rows top to bottom.
fs::path write_png(const fs::path& dir, const std::string& name, int channels,
                   const std::vector<std::uint8_t>& samples) {
    auto img = Image::create(2, 2, channels, SampleType::uint8);
    EXPECT_TRUE(img.ok());
    for (int y = 0; y < 2; ++y)
        for (int k = 0; k < 2 * channels; ++k)
            img->row_as<std::uint8_t>(y)[k] = samples[std::size_t(y * 2 * channels + k)];
    const fs::path p = dir / name;
    const Status st = write_image(p.string(), img->view());
    EXPECT_TRUE(st.ok()) << st.error().describe();
    return p;
}

TEST(TextureFile, AlphaIsKeptFromAnRgbaPng) {
    const fs::path dir = scratch();
    // File rows:  top:    (255, 0, 0, 128)  (0, 255, 0, 255)
    //             bottom: (0, 0, 255, 0)    (188, 188, 188, 64)
    const fs::path p = write_png(dir, "rgba.png", 4,
                                 {255, 0, 0, 128, 0, 255, 0, 255, 0, 0, 255, 0, 188, 188, 188, 64});
    Texture t;
    const Status st = load_image_texture(p.string(), t);
    ASSERT_TRUE(st.ok()) << st.error().describe();
    ASSERT_EQ(t.kind, TextureKind::image);
    ASSERT_EQ(t.width, 2);
    ASSERT_EQ(t.height, 2);
    const std::vector<float>& L0 = t.levels->front().rgba;
    // Texel row 0 is the file's bottom row; colour decoded from sRGB, alpha as stored (/255).
    const float expect[16] = {0, 0, 1, 0,
                              float(color::srgb_decode_clamped(188 / 255.0)),
                              float(color::srgb_decode_clamped(188 / 255.0)),
                              float(color::srgb_decode_clamped(188 / 255.0)), float(64 / 255.0),
                              1, 0, 0, float(128 / 255.0),
                              0, 1, 0, 1};
    for (int k = 0; k < 16; ++k) EXPECT_NEAR(L0[std::size_t(k)], expect[k], 1e-6) << k;
    // The file's top-left pixel at (¼, ¾) through the ray tracer's lookup.
    const Vec4 c = sample_texture_rgba(t, Vec3{}, 0.25, 0.75);
    EXPECT_NEAR(c.w, 128 / 255.0, 1e-6);
    EXPECT_NEAR(c.x, 1, 1e-6);
    // The pyramid averages alpha too: (0 + 64 + 128 + 255)/4/255.
    ASSERT_EQ(t.levels->size(), 2u);
    EXPECT_NEAR((*t.levels)[1].rgba[3], (0 + 64 + 128 + 255) / 4.0 / 255, 1e-6);
}

TEST(TextureFile, FilesWithoutAlphaAreOpaque) {
    const fs::path dir = scratch();
    const fs::path rgb = write_png(dir, "rgb.png", 3, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255});
    const fs::path grey_alpha = write_png(dir, "ya.png", 2, {255, 10, 0, 20, 255, 30, 0, 40});
    Texture t;
    ASSERT_TRUE(load_image_texture(rgb.string(), t).ok());
    for (std::size_t k = 3; k < 16; k += 4) EXPECT_EQ(t.levels->front().rgba[k], 1.0f);
    Texture g;
    ASSERT_TRUE(load_image_texture(grey_alpha.string(), g).ok());
    // Bottom-left texel = the file's (0, 1): grey 255 replicated, alpha 30/255.
    const std::vector<float>& L0 = g.levels->front().rgba;
    EXPECT_NEAR(L0[0], 1, 1e-6);
    EXPECT_NEAR(L0[1], 1, 1e-6);
    EXPECT_NEAR(L0[3], 30 / 255.0, 1e-6);
}

// ---- the scene keys ----

struct Parsed {
    std::string error;  // empty when it parsed
    Texture texture;
};

Parsed parse_texture(const fs::path& dir, const std::string& texture_json) {
    const std::string text = R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "textures": {"t": )" +
                             texture_json + R"(}, "objects": []})";
    auto r = parse_scene(text, "t.json", dir.string());
    if (!r.ok()) return {r.error().message, {}};
    return {"", r->base.textures.at(0)};
}

TEST(TextureScene, FilterMipmapAndWrapKeys) {
    const fs::path dir = scratch();
    write_png(dir, "a.png", 3, std::vector<std::uint8_t>(12, 128));
    struct Case {
        std::string keys;
        MinFilter min;
        MagFilter mag;
        TextureWrap wrap;
    };
    const Case cases[] = {
        {"", MinFilter::linear, MagFilter::linear, kRepeat},
        {R"(,"filter":"nearest")", MinFilter::nearest, MagFilter::nearest, kRepeat},
        {R"(,"filter":"nearest","mipmap":true)", MinFilter::nearest_mipmap_nearest, MagFilter::nearest, kRepeat},
        {R"(,"filter":"bilinear","mipmap":false)", MinFilter::linear, MagFilter::linear, kRepeat},
        {R"(,"filter":"bilinear","mipmap":true)", MinFilter::linear_mipmap_nearest, MagFilter::linear, kRepeat},
        {R"(,"mipmap":true)", MinFilter::linear_mipmap_nearest, MagFilter::linear, kRepeat},
        {R"(,"filter":"trilinear")", MinFilter::linear_mipmap_linear, MagFilter::linear, kRepeat},
        {R"(,"filter":"trilinear","mipmap":true)", MinFilter::linear_mipmap_linear, MagFilter::linear, kRepeat},
        {R"(,"wrap":"repeat")", MinFilter::linear, MagFilter::linear, kRepeat},
        {R"(,"wrap":"clamp")", MinFilter::linear, MagFilter::linear, kClamp},
        {R"(,"wrap":"mirror","filter":"nearest")", MinFilter::nearest, MagFilter::nearest, kMirror},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.keys);
        const Parsed p = parse_texture(dir, R"({"type":"image","file":"a.png")" + c.keys + "}");
        ASSERT_EQ(p.error, "");
        EXPECT_EQ(p.texture.sampler.min_filter, c.min);
        EXPECT_EQ(p.texture.sampler.mag_filter, c.mag);
        EXPECT_EQ(p.texture.sampler.wrap_s, c.wrap);
        EXPECT_EQ(p.texture.sampler.wrap_t, c.wrap);
        EXPECT_EQ(p.texture.levels->size(), 2u);  // the pyramid is always there
        EXPECT_EQ(p.texture.sampler.max_anisotropy, 1);  // off unless asked for
    }
    const Parsed a = parse_texture(dir, R"({"type":"image","file":"a.png","filter":"trilinear","anisotropy":8})");
    ASSERT_EQ(a.error, "");
    EXPECT_EQ(a.texture.sampler.max_anisotropy, 8);
}

TEST(TextureScene, ErrorsNameTheKey) {
    const fs::path dir = scratch();
    write_png(dir, "a.png", 3, std::vector<std::uint8_t>(12, 128));
    const std::pair<std::string, std::string> cases[] = {
        {R"("filter":"cubic")", R"(scene.textures.t.filter: expected "nearest", "bilinear" or "trilinear")"},
        {R"("filter":1)", "scene.textures.t.filter: expected a string"},
        {R"("mipmap":"yes")", "scene.textures.t.mipmap: expected true or false"},
        {R"("filter":"trilinear","mipmap":false)",
         R"(scene.textures.t.mipmap: "trilinear" filters between mip-map levels (needs true))"},
        {R"("wrap":"mirrored")", R"(scene.textures.t.wrap: expected "repeat", "clamp" or "mirror")"},
        {R"("mipmaps":true)", "scene.textures.t.mipmaps: unknown key"},
        {R"("anisotropy":0)", "scene.textures.t.anisotropy: expected an integer in 1..16"},
        {R"("anisotropy":2.5)", "scene.textures.t.anisotropy: expected an integer"},
    };
    for (const auto& [keys, message] : cases) {
        SCOPED_TRACE(keys);
        EXPECT_EQ(parse_texture(dir, R"({"type":"image","file":"a.png",)" + keys + "}").error, message);
    }
}

TEST(TextureScene, TexgenErrorsNameTheKey) {
    const std::string obj = std::string(IMGTOOL_SOURCE_DIR) + "/data/meshes/bunny.obj";
    const std::pair<std::string, std::string> cases[] = {
        {R"("texgen": 1)", R"(scene.objects[0].texgen: expected an object {"s": [a, b, c, d], "t": [a, b, c, d]})"},
        {R"("texgen": {"s": [1, 0, 0]})", "scene.objects[0].texgen.s: expected [a, b, c, d]"},
        {R"("texgen": {"s": [1, 0, 0, 0]})", "scene.objects[0].texgen.t: expected [a, b, c, d]"},
        {R"("texgen": {"s": [1, 0, 0, 0], "t": [0, 1, 0, "x"]})", "scene.objects[0].texgen.t[3]: expected a number"},
        {R"("texgen": {"mode": "sphere_map", "s": [1, 0, 0, 0], "t": [0, 1, 0, 0]})",
         R"(scene.objects[0].texgen.mode: expected "object_linear" (eye-linear and sphere mapping are the rasterizer API's))"},
        {R"("texgen": {"s": [1, 0, 0, 0], "t": [0, 1, 0, 0], "r": [0, 0, 1, 0]})", "scene.objects[0].texgen.r: unknown key"},
    };
    for (const auto& [keys, message] : cases) {
        SCOPED_TRACE(keys);
        const std::string text = R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "objects": [{"type": "mesh", "file": ")" +
                                 obj + R"(", )" + keys + "}]}";
        auto r = parse_scene(text, "t.json", ".");
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().message, message);
    }
}

TEST(TextureScene, FloatAlphaOutsideZeroOneIsAnError) {
    const fs::path dir = scratch();
    auto img = Image::create(1, 1, 4, SampleType::float32);
    ASSERT_TRUE(img.ok());
    float* px = img->row_as<float>(0);
    px[0] = px[1] = px[2] = 0.5f;
    px[3] = 2.0f;
    const Status st = write_image((dir / "a.exr").string(), img->view());
    ASSERT_TRUE(st.ok()) << st.error().describe();
    EXPECT_EQ(parse_texture(dir, R"({"type":"image","file":"a.exr"})").error,
              "scene.textures.t.file: alpha values must be in [0, 1]");
    px[3] = 1.0f;
    ASSERT_TRUE(write_image((dir / "b.exr").string(), img->view()).ok());
    const Parsed ok = parse_texture(dir, R"({"type":"image","file":"b.exr"})");
    ASSERT_EQ(ok.error, "");
    EXPECT_EQ(ok.texture.levels->front().rgba[0], 0.5f);  // float files are taken as linear
}

}  // namespace
}  // namespace imgtool::render
