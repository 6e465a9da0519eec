// The scene parser: valid scenes parse into what they say; every kind of error names its JSON
// path; unknown keys, wrong types, unknown references, missing files, degenerate geometry and
// instancing cycles are rejected; every number is bounded by its kind (SCENE.md, "Bounds"), and
// a scene at all the bounds still renders finite pixels.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>

#include "color/core/file_io.hpp"
#include "render/scene/scene_json.hpp"
#include "render/ray/tracer.hpp"
#include "test_util.hpp"

namespace imgtool::render {
namespace {

const char* kMinimal = R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "objects": [%s]})";

std::string with_objects(const std::string& objs) {
    std::string s = kMinimal;
    return s.replace(s.find("%s"), 2, objs);
}

std::string error_of(const std::string& text) {
    auto r = parse_scene(text, "t.json", test::repo_path("data/scenes").string());
    if (r.ok()) return "<parsed>";
    EXPECT_EQ(r.error().path, "t.json");
    return r.error().message;
}

TEST(SceneJson, ParsesTheExampleScenes) {
    for (const char* name : {"whitted", "bunny", "polygons", "dof", "animation"}) {
        auto d = load_scene(test::repo_path(std::string("data/scenes/") + name + ".json").string());
        ASSERT_TRUE(d.ok()) << name << ": " << d.error().describe();
        auto s = scene_at_frame(*d, 0);
        ASSERT_TRUE(s.ok()) << name << ": " << s.error().describe();
        EXPECT_GT(s->primitive_count(), 0u) << name;
    }
}

TEST(SceneJson, ErrorsCarryTheJsonPath) {
    EXPECT_EQ(error_of(with_objects(R"({"type":"sphere","center":[0,0,0],"radius":"big"})")),
              "scene.objects[0].radius: expected a number");
    EXPECT_EQ(error_of(with_objects(R"({"type":"sphere","center":[0,0,0],"radius":1},
                                       {"type":"sphere","center":[0,0],"radius":1})")),
              "scene.objects[1].center: expected an array of 3 numbers");
    EXPECT_EQ(error_of(with_objects(R"({"type":"sphere","center":[0,0,0],"radius":1,"colour":[1,0,0]})")),
              "scene.objects[0].colour: unknown key");
    EXPECT_EQ(error_of(with_objects(R"({"type":"sphere","center":[0,0,0],"radius":-1})")),
              "scene.objects[0].radius: must be > 0");
    EXPECT_EQ(error_of(with_objects(R"({"type":"sphere","center":[0,0,0],"radius":1,"material":"gold"})")),
              "scene.objects[0].material: unknown material \"gold\"");
    EXPECT_EQ(error_of(with_objects(R"({"type":"teapot"})")).substr(0, 51),
              "scene.objects[0].type: unknown object type \"teapot\"");
    EXPECT_EQ(error_of(with_objects(R"({"type":"polygon","vertices":[[0,0,0],[1,1,1],[2,2,2]]})")),
              "scene.objects[0].vertices: degenerate polygon (zero area or not planar)");
    EXPECT_EQ(error_of(with_objects(R"({"type":"box","min":[0,0,0],"max":[1,0,1]})")),
              "scene.objects[0]: min must be < max in every axis");
    EXPECT_EQ(error_of(with_objects(R"({"type":"sphere","center":[0,0,0],"radius":1,
                                       "transform":[{"scale":[1,0,1]}]})")),
              "scene.objects[0].transform[0]: singular transform");
    EXPECT_EQ(error_of(with_objects(R"({"type":"group","objects":[{"type":"sphere","center":[0,0,0]}]})")),
              "scene.objects[0].objects[0].radius: missing");
    EXPECT_EQ(error_of(R"({"camera": {"eye": [0,0,5], "look_at": [0,0,5]}})"),
              "scene.camera: eye and look_at coincide");
    EXPECT_EQ(error_of(R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "lights": [{"type":"spot",
              "position":[0,1,0],"direction":[0,-1,0],"cutoff_deg":200}]})"),
              "scene.lights[0].cutoff_deg: expected degrees in (0, 180]");
    EXPECT_EQ(error_of(R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "materials": {"m": {"kr": 2}}})"),
              "scene.materials.m.kr: must be in [0, 1]");
    EXPECT_EQ(error_of(R"({"objects": []})"), "scene.camera: missing");
    EXPECT_EQ(error_of(R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "extra": 1})"),
              "scene.extra: unknown key");
}

TEST(SceneJson, MissingMeshFileIsReportedWithPathAndKind) {
    auto r = parse_scene(with_objects(R"({"type":"mesh","file":"nope.obj"})"), "t.json", "/nonexistent");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::file_not_found);
    EXPECT_NE(r.error().message.find("scene.objects[0].file: "), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("nope.obj"), std::string::npos);
}

TEST(SceneJson, InvalidJsonGivesTheByteOffset) {
    auto r = parse_scene("{\"camera\": [1, 2,,]}", "t.json", ".");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data);
    ASSERT_TRUE(r.error().offset.has_value());
    EXPECT_EQ(*r.error().offset, 18u);  // nlohmann counts the bytes read, 1-based: the second ','
}

TEST(SceneJson, InstancingCyclesAreRejected) {
    std::string s = R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]},
        "models": {"a": {"objects": [{"type":"instance","model":"b"}]},
                   "b": {"objects": [{"type":"instance","model":"a"}]}},
        "objects": [{"type":"instance","model":"a"}]})";
    EXPECT_NE(error_of(s).find("instances itself (cycle)"), std::string::npos) << error_of(s);
}

TEST(SceneJson, DeepNestingIsAnErrorNotACrash) {
    std::string objs = R"({"type":"sphere","center":[0,0,0],"radius":1})";
    for (int i = 0; i < 2000; ++i) objs = R"({"type":"group","objects":[)" + objs + "]}";
    auto r = parse_scene(with_objects(objs), "t.json", ".");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::limit_exceeded);
    EXPECT_NE(r.error().message.find("nested deeper than 64"), std::string::npos) << r.error().message;
}

TEST(SceneJson, InstancingExplosionIsALimitError) {
    // 30 levels of models, each instancing the one below twice: 2^30 spheres.
    std::string models;
    for (int i = 0; i < 30; ++i) {
        models += "\"m" + std::to_string(i) + "\": {\"objects\": [" +
                  (i == 0 ? std::string(R"({"type":"sphere","center":[0,0,0],"radius":1})")
                          : R"({"type":"instance","model":"m)" + std::to_string(i - 1) +
                                R"("},{"type":"instance","model":"m)" + std::to_string(i - 1) + R"("})") +
                  "]},";
    }
    models.pop_back();
    std::string s = R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "models": {)" + models +
                    R"(}, "objects": [{"type":"instance","model":"m29"}]})";
    auto d = parse_scene(s, "t.json", ".");
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto sc = scene_at_frame(*d, 0);
    ASSERT_FALSE(sc.ok());
    EXPECT_EQ(sc.error().kind, ErrorKind::limit_exceeded);
}

TEST(SceneJson, InstancesShareAModelAndTransformsApply) {
    std::string s = R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]},
        "models": {"ball": {"objects": [{"type":"sphere","center":[0,0,0],"radius":1}]}},
        "objects": [{"type":"instance","model":"ball","transform":[{"translate":[2,0,0]}]},
                    {"type":"instance","model":"ball","transform":[{"scale":2},{"translate":[0,3,0]}]},
                    {"type":"instance","model":"ball","transform":[{"scale":[1,2,1]}]}]})";
    auto d = parse_scene(s, "t.json", ".");
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto sc = scene_at_frame(*d, 0);
    ASSERT_TRUE(sc.ok());
    ASSERT_EQ(sc->spheres.size(), 2u);
    EXPECT_EQ(sc->spheres[0].center, (Vec3{2, 0, 0}));
    EXPECT_EQ(sc->spheres[1].center, (Vec3{0, 3, 0}));
    EXPECT_DOUBLE_EQ(sc->spheres[1].radius, 2);
    // Non-uniform scale turns the sphere into an ellipsoid quadric: x² + y²/4 + z² − 1 = 0.
    ASSERT_EQ(sc->quadrics.size(), 1u);
    EXPECT_NEAR(sc->quadrics[0].q[0], 1, 1e-12);
    EXPECT_NEAR(sc->quadrics[0].q[1], 0.25, 1e-12);
    EXPECT_NEAR(sc->quadrics[0].q[9], -1, 1e-12);
}

TEST(SceneJson, KeyframesInterpolate) {
    std::string s = R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "frames": 11,
        "camera_keyframes": [{"frame":0,"eye":[0,0,5],"look_at":[0,0,0]},{"frame":10,"eye":[10,0,5],"look_at":[0,0,0]}],
        "objects": [{"type":"sphere","center":[0,0,0],"radius":1,
                     "keyframes":[{"frame":0,"translate":[0,0,0]},{"frame":10,"translate":[0,4,0]}]}]})";
    auto d = parse_scene(s, "t.json", ".");
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto f5 = scene_at_frame(*d, 5);
    ASSERT_TRUE(f5.ok());
    EXPECT_NEAR(f5->spheres[0].center.y, 2, 1e-12);
    EXPECT_NEAR(f5->camera.eye.x, 5, 1e-12);
    auto f20 = scene_at_frame(*d, 20);  // clamped to the last key
    EXPECT_NEAR(f20->spheres[0].center.y, 4, 1e-12);
}

const char* kCamera = R"("camera": {"eye": [0,0,5], "look_at": [0,0,0]})";

std::string scene(const std::string& rest) { return std::string("{") + kCamera + ", " + rest + "}"; }

TEST(SceneBounds, RefusesTheFuzzersSpotLightIntensity) {
    // tests/fuzz/regressions/scene: a 420 s libFuzzer run found a spot light of intensity
    // 7.8e94; it parsed and rendered to infinite pixels (float overflow of colour × intensity).
    auto bytes = read_file_bytes(test::repo_path("tests/fuzz/regressions/scene/spot-intensity-7.8e94.json").string());
    ASSERT_TRUE(bytes.ok());
    const std::string text(bytes->begin(), bytes->end());
    EXPECT_EQ(error_of(text), "scene.lights[0].intensity: must be in [0, 1e6]");
    auto r = parse_scene(text, "t.json", ".");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::invalid_argument);
    // The same scene at the bound parses.
    std::string ok = text;
    ok.replace(ok.find("7.8e94"), 6, "1e6");
    EXPECT_EQ(error_of(ok), "<parsed>");
}

TEST(SceneBounds, EveryKindOfNumberHasARangeAndThePathOfTheValue) {
    const std::pair<std::string, std::string> cases[] = {
        {scene(R"("objects": [{"type":"sphere","center":[0,1e13,0],"radius":1}])"),
         "scene.objects[0].center[1]: must be in [-1e12, 1e12]"},
        {scene(R"("objects": [{"type":"sphere","center":[0,0,0],"radius":2e12}])"),
         "scene.objects[0].radius: must be in [-1e12, 1e12]"},
        {scene(R"("background": [0, 2000, 0])"), "scene.background[1]: must be in [0, 1000]"},
        {scene(R"("ambient": -1)"), "scene.ambient: must be in [0, 1000]"},
        {scene(R"("materials": {"m": {"kd": [0.5, 0.5, 1e4]}})"), "scene.materials.m.kd[2]: must be in [0, 1000]"},
        {scene(R"("materials": {"m": {"shininess": 1e7}})"), "scene.materials.m.shininess: must be in [0, 1e6]"},
        {scene(R"("materials": {"m": {"ior": 1e-4}})"), "scene.materials.m.ior: must be in [0.001, 1000]"},
        {scene(R"("materials": {"m": {"kr": 0.6, "kt": 0.6}})"), "scene.materials.m: kr + kt must be <= 1"},
        {scene(R"("textures": {"t": {"type":"checker","scale":1e-7}})"),
         "scene.textures.t.scale: must be in [1e-6, 1e12]"},
        {scene(R"("textures": {"t": {"type":"checker","color_b":[0,1e300,0]}})"),
         "scene.textures.t.color_b[1]: must be in [0, 1000]"},
        {scene(R"("lights": [{"type":"point","position":[0,1,0],"color":[1,1,5000]}])"),
         "scene.lights[0].color[2]: must be in [0, 1000]"},
        {scene(R"("lights": [{"type":"point","position":[0,1,0],"attenuation":[0,0,1]}])"),
         "scene.lights[0].attenuation[0]: must be in [1e-9, 1e6]"},
        {scene(R"("lights": [{"type":"point","position":[0,1,0],"attenuation":[1,-1,0]}])"),
         "scene.lights[0].attenuation[1]: must be in [0, 1e6]"},
        {scene(R"("lights": [{"type":"spot","position":[0,1,0],"direction":[0,-1,0],"cutoff_deg":30,"exponent":1e9}])"),
         "scene.lights[0].exponent: must be in [0, 1e6]"},
        {scene(R"("settings": {"min_weight": 2})"), "scene.settings.min_weight: must be in [0, 1]"},
        {scene(R"("objects": [{"type":"sphere","center":[0,0,0],"radius":1,"transform":[{"scale":1e7}]}])"),
         "scene.objects[0].transform[0].scale: must be in [-1e6, 1e6]"},
        {scene(R"("objects": [{"type":"sphere","center":[0,0,0],"radius":1,
                               "transform":[{"rotate":{"axis":[0,1,0],"angle_deg":1e7}}]}])"),
         "scene.objects[0].transform[0].rotate.angle_deg: must be in [-1e6, 1e6]"},
        {scene(R"("objects": [{"type":"sphere","center":[0,0,0],"radius":1,
                               "keyframes":[{"frame":1e10}]}])"),
         "scene.objects[0].keyframes[0].frame: must be in [-1e9, 1e9]"},
        {scene(R"("objects": [{"type":"quadric","coefficients":[1,1,1,0,0,0,0,0,0,-1e13]}])"),
         "scene.objects[0].coefficients[9]: must be in [-1e12, 1e12]"},
    };
    for (const auto& [text, message] : cases) EXPECT_EQ(error_of(text), message) << text;
}

TEST(SceneBounds, TheFuzzSeedAtTheBoundsParsesAndRendersFinitePixels) {
    // tests/fuzz/corpus/scene/bounds.json puts values at the edges of their ranges, so that the
    // fuzzer starts next to them; it must stay a valid scene.
    auto d = load_scene(test::repo_path("tests/fuzz/corpus/scene/bounds.json").string());
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    ASSERT_TRUE(s.ok()) << s.error().describe();
    EXPECT_EQ(s->quadrics.size(), 2u);  // the written one and the squashed sphere
    RenderOptions o;
    o.threads = 1;
    o.max_depth = 8;
    auto r = render(*s, o);
    ASSERT_TRUE(r.ok());
    for (float v : r->rgb) EXPECT_TRUE(std::isfinite(v) && v >= 0) << v;
}

TEST(SceneBounds, TooManyLightsIsALimitError) {
    std::string lights;
    for (int i = 0; i <= 65536; ++i) lights += std::string(i ? "," : "") + R"({"type":"directional","direction":[0,-1,0]})";
    auto r = parse_scene(scene(R"("lights": [)" + lights + "]"), "t.json", ".");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::limit_exceeded);
    EXPECT_EQ(r.error().message, "scene.lights: more than 65536 lights");
}

TEST(SceneBounds, WorldSpaceGeometryIsBoundedAfterTransforms) {
    // Each value is in range, the product is not: 1e12 + 1e12, and 20 nested scales of 1e6.
    auto d = parse_scene(scene(R"("objects": [{"type":"sphere","center":[1e12,0,0],"radius":1,
                                               "transform":[{"translate":[1e12,0,0]}]}])"),
                         "t.json", ".");
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().message, "scene.objects[0]: world-space coordinate outside [-1e12, 1e12] after transforms");

    std::string objs = R"({"type":"polygon","vertices":[[0,0,0],[1,0,0],[0,1,0]]})";
    for (int i = 0; i < 20; ++i) objs = R"({"type":"group","transform":[{"scale":1e6}],"objects":[)" + objs + "]}";
    auto d2 = parse_scene(scene(R"("objects": [)" + objs + "]"), "t.json", ".");
    ASSERT_TRUE(d2.ok()) << d2.error().describe();
    auto s2 = scene_at_frame(*d2, 0);
    ASSERT_FALSE(s2.ok());
    EXPECT_NE(s2.error().message.find("world-space coordinate outside [-1e12, 1e12]"), std::string::npos)
        << s2.error().message;

    // A sphere squashed by 1e-6 thrice becomes a quadric with coefficients ~1e36: still fine;
    // twenty times (1e-120 → coefficients 1e240) is refused.
    std::string ell = R"({"type":"sphere","center":[0,0,0],"radius":1})";
    for (int i = 0; i < 20; ++i) ell = R"({"type":"group","transform":[{"scale":[1e-6,1,1]}],"objects":[)" + ell + "]}";
    auto d3 = parse_scene(scene(R"("objects": [)" + ell + "]"), "t.json", ".");
    ASSERT_TRUE(d3.ok());
    auto s3 = scene_at_frame(*d3, 0);
    ASSERT_FALSE(s3.ok());
    EXPECT_NE(s3.error().message.find("quadric coefficient beyond 1e100"), std::string::npos) << s3.error().message;
}

TEST(SceneBounds, ASceneAtEveryRadianceBoundRendersFinitePixels) {
    // The budget of SCENE.md "Bounds": ka, kd, ks, texels, La, light colour at 1e3, intensity
    // 1e6, attenuation constant 1e-9 (factor 1e9), shininess 0 (the highlight term is ks·L
    // wherever <l, r_v> > 0), and kr = 1 between two parallel mirrors so that every one of the
    // 65 levels of max_depth 64 adds its local term. 200 lights (the budget is linear in
    // their count; 65536 would take minutes): each pixel is at most
    // 65 · (1e3·1e3 + 1e3·1e3·1e3 + 200·(1e3·1e3 + 1e3)·1e3·1e6·1e9) ≈ 1.3e28, far below
    // FLT_MAX = 3.4e38 (at 65536 lights ≈ 4.3e30).
    std::string lights;
    for (int i = 0; i < 200; ++i)
        lights += std::string(i ? "," : "") + R"({"type":"point","position":[)" + std::to_string(0.01 * i - 1) +
                  R"(,0.5,-2],"color":1000,"intensity":1e6,"attenuation":[1e-9,0,0]})";
    const std::string text = R"({"camera": {"eye": [0,0.5,5], "look_at": [0,0.2,0], "width": 8, "height": 6},
        "ambient": 1000, "background": 1000, "settings": {"max_depth": 64, "min_weight": 0},
        "textures": {"t": {"type":"checker","color_a":1000,"color_b":1000}},
        "materials": {"m": {"ka":1000,"kd":1000,"ks":1000,"shininess":0,"kr":1,"texture":"t"}},
        "lights": [)" + lights + R"(],
        "objects": [{"type":"plane","point":[0,0,0],"normal":[0,1,0],"material":"m"},
                    {"type":"plane","point":[0,1,0],"normal":[0,-1,0],"material":"m"}]})";
    auto d = parse_scene(text, "t.json", ".");
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    ASSERT_TRUE(s.ok());
    RenderOptions o;
    o.threads = 2;
    auto r = render(*s, o);
    ASSERT_TRUE(r.ok());
    float peak = 0;
    for (float v : r->rgb) {
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_GE(v, 0);
        peak = std::max(peak, v);
    }
    EXPECT_GT(peak, 1e25f);   // the render really reaches the magnitudes of the budget
    EXPECT_LT(peak, 1.3e28f);  // and stays below the bound computed above
    EXPECT_LT(double(peak), double(FLT_MAX) * 1e-8);
}

}  // namespace
}  // namespace imgtool::render
