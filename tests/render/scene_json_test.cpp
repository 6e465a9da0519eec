// The scene parser: valid scenes parse into what they say; every kind of error names its JSON
// path; unknown keys, wrong types, unknown references, missing files, degenerate geometry and
// instancing cycles are rejected.
#include <gtest/gtest.h>

#include "render/scene_json.hpp"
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

}  // namespace
}  // namespace imgtool::render
