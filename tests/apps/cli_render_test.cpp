// End-to-end tests of `imgtool render`: PNG and EXR output (with AOV channels), --stats on
// stdout and to a file, the same bytes for any --threads, clear errors with exit codes and no
// partial output for bad scenes and options.
#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;

class Render : public CliTest {
protected:
    std::string scene(const char* name) { return repo_path(std::string("data/scenes/") + name + ".json"); }
};

TEST_F(Render, WritesAPngAndPrintsStats) {
    auto r = imgtool({"render", scene("whitted"), "-o", path("w.png"), "--width", "64", "--height", "48",
                      "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    EXPECT_EQ(j["rays"]["primary"], 64 * 48);
    EXPECT_GT(j["rays"]["shadow"].get<int>(), 0);
    EXPECT_GT(j["rays"]["reflection"].get<int>(), 0);
    EXPECT_GT(j["rays"]["refraction"].get<int>(), 0);
    EXPECT_TRUE(j["plan"]["skipped"].is_array());
    ImageInfo info = probe(path("w.png"));
    EXPECT_EQ(info.width, 64);
    EXPECT_EQ(info.height, 48);
    EXPECT_EQ(info.channels, 3);
}

TEST_F(Render, StatsToAFileAndSameBytesForAnyThreadCount) {
    auto a = imgtool({"render", scene("bunny"), "-o", path("a.png"), "--width", "48", "--height", "40",
                      "--threads", "1", "--aa", "jitter", "--spp", "4", "--stats", path("s.json")});
    ASSERT_EQ(a.exit_code, 0) << a;
    EXPECT_EQ(a.out, "");
    auto stats = nlohmann::json::parse(read_bytes(path("s.json")));
    EXPECT_EQ(stats["acceleration"], "bvh");
    EXPECT_EQ(stats["rays"]["refraction"], 0);
    auto b = imgtool({"render", scene("bunny"), "-o", path("b.png"), "--width", "48", "--height", "40",
                      "--threads", "3", "--aa", "jitter", "--spp", "4"});
    ASSERT_EQ(b.exit_code, 0) << b;
    EXPECT_EQ(read_bytes(path("a.png")), read_bytes(path("b.png")));
}

TEST_F(Render, ExrWithAovChannels) {
    auto r = imgtool({"render", scene("bunny"), "-o", path("b.exr"), "--width", "32", "--height", "24",
                      "--aov", "depth,normal,albedo"});
    ASSERT_EQ(r.exit_code, 0) << r;
    ImageInfo info = probe(path("b.exr"));
    EXPECT_EQ(info.file_channels, 10);
    EXPECT_THAT(info.channel_names,
                ::testing::ElementsAre("R", "G", "B", "Z", "N.x", "N.y", "N.z", "albedo.R", "albedo.G", "albedo.B"));
}

// data/scenes/bounce.json: spheres moved by the scene's simulation (render/scene/SCENE.md,
// "Simulation"); two frames differ in both renderers, the same frame twice gives the same bytes.
TEST_F(Render, SimulatedSceneMovesBetweenFramesInBothRenderers) {
    for (const char* renderer : {"ray", "raster"}) {
        SCOPED_TRACE(renderer);
        auto frame = [&](const char* f, const std::string& out) {
            auto r = imgtool({"render", scene("bounce"), "-o", path(out), "--width", "48", "--height", "36",
                              "--renderer", renderer, "--frame", f});
            EXPECT_EQ(r.exit_code, 0) << r;
            return read_bytes(path(out));
        };
        const std::string f0 = frame("0", "f0.png"), f30 = frame("30", "f30.png"), again = frame("30", "again.png");
        EXPECT_NE(f0, f30);
        EXPECT_EQ(f30, again);
    }
}

TEST_F(Render, BadSceneNamesTheJsonPathAndWritesNothing) {
    write_bytes(path("bad.json"),
                R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "objects": [{"type":"sphere","center":[0,0,0],"radius":"x"}]})");
    auto r = imgtool({"render", path("bad.json"), "-o", path("out.png")});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("scene.objects[0].radius: expected a number"));
    EXPECT_FALSE(fs::exists(path("out.png")));
    auto missing = imgtool({"render", path("nope.json"), "-o", path("out.png")});
    EXPECT_EQ(missing.exit_code, 1) << missing;
    EXPECT_FALSE(fs::exists(path("out.png")));
}

TEST_F(Render, UsageErrors) {
    auto raster = imgtool({"render", scene("whitted"), "-o", path("o.png"), "--renderer", "raster",
                           "--shading", "toon"});
    EXPECT_EQ(raster.exit_code, 2) << raster;
    EXPECT_FALSE(fs::exists(path("o.png")));
    auto msaa = imgtool({"render", scene("whitted"), "-o", path("o.png"), "--renderer", "raster", "--msaa", "3"});
    EXPECT_EQ(msaa.exit_code, 2) << msaa;
    // The output goes through the format registry: an unknown extension is an error naming it.
    auto ext = imgtool({"render", scene("whitted"), "-o", path("o.xyz123")});
    EXPECT_EQ(ext.exit_code, 1) << ext;
    EXPECT_THAT(ext.err, HasSubstr("o.xyz123")) << ext;
    EXPECT_FALSE(fs::exists(path("o.xyz123")));
    auto aov = imgtool({"render", scene("whitted"), "-o", path("o.png"), "--aov", "depth"});
    EXPECT_EQ(aov.exit_code, 2) << aov;
    auto aa = imgtool({"render", scene("whitted"), "-o", path("o.png"), "--aa", "fxaa"});
    EXPECT_EQ(aa.exit_code, 2) << aa;
    auto frame = imgtool({"render", scene("whitted"), "-o", path("o.png"), "--frame", "3"});
    EXPECT_EQ(frame.exit_code, 1) << frame;
    EXPECT_FALSE(fs::exists(path("o.png")));
    auto help = imgtool({"render", "--help"});
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_THAT(help.out, HasSubstr("Examples:"));
}

TEST_F(Render, RasterizerWritesPngAndExrAndReportsWhatItSkipped) {
    auto r = imgtool({"render", scene("whitted"), "--renderer", "raster", "-o", path("r.png"), "--width", "80",
                      "--height", "60", "--shading", "phong", "--msaa", "4", "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    EXPECT_EQ(j["renderer"], "raster");
    EXPECT_GT(j["triangles_in"].get<long>(), 0);
    EXPECT_GT(j["triangles_culled"].get<long>(), 0);
    EXPECT_GT(j["triangles_rasterized"].get<long>(), 0);
    EXPECT_GT(j["fragments_shaded"].get<long>(), 0);
    EXPECT_GT(j["fragments_depth_rejected"].get<long>(), 0);
    ASSERT_TRUE(j["tessellated"].is_array());
    EXPECT_EQ(j["tessellated"].size(), 4u);  // three spheres and the floor
    EXPECT_TRUE(j["times_s"].contains("raster"));
    // The mirror and glass spheres: said once on stderr.
    EXPECT_THAT(r.err, HasSubstr("local shading only"));
    ImageInfo info = probe(path("r.png"));
    EXPECT_EQ(info.width, 80);
    EXPECT_EQ(info.channels, 3);
    auto exr = imgtool({"render", scene("polygons"), "--renderer", "raster", "-o", path("p.exr"), "--width", "40",
                        "--height", "30", "--lighting", "gl", "--shading", "flat"});
    ASSERT_EQ(exr.exit_code, 0) << exr;
    EXPECT_EQ(probe(path("p.exr")).channels, 3);
    // Same bytes for any thread count.
    auto t1 = imgtool({"render", scene("bunny"), "--renderer", "raster", "-o", path("t1.png"), "--width", "64",
                       "--height", "48", "--threads", "1"});
    auto t2 = imgtool({"render", scene("bunny"), "--renderer", "raster", "-o", path("t2.png"), "--width", "64",
                       "--height", "48", "--threads", "2"});
    ASSERT_EQ(t1.exit_code, 0) << t1;
    ASSERT_EQ(t2.exit_code, 0) << t2;
    EXPECT_EQ(read_bytes(path("t1.png")), read_bytes(path("t2.png")));
}

TEST_F(Render, RasterizerRejectsWhatItCannotDrawAndWritesNothing) {
    write_bytes(path("spot.json"),
                R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "lights": [{"type": "spot", "position": [0,4,0],
                    "direction": [0,-1,0], "cutoff_deg": 100}], "objects": [{"type":"sphere","center":[0,0,0],"radius":1}]})");
    auto r = imgtool({"render", path("spot.json"), "--renderer", "raster", "-o", path("out.png")});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("lights[0]: spot cutoff"));
    EXPECT_FALSE(fs::exists(path("out.png")));
    // A framebuffer beyond the memory limit is an error, not an allocation failure.
    auto big = imgtool({"render", scene("whitted"), "--renderer", "raster", "-o", path("big.png"), "--width",
                        "16384", "--height", "16384", "--msaa", "16"});
    EXPECT_EQ(big.exit_code, 1) << big;
    EXPECT_THAT(big.err, HasSubstr("2^27 samples"));
    EXPECT_FALSE(fs::exists(path("big.png")));
}

TEST_F(Render, RasterVectorOutputSvgAndEpsAndUsageErrors) {
    auto svg = imgtool({"render", scene("polygons"), "--renderer", "raster", "--vector", path("p.svg"), "--width",
                        "96", "--height", "64", "-o", path("p.png")});
    ASSERT_EQ(svg.exit_code, 0) << svg;
    const std::string text = read_bytes(path("p.svg"));
    EXPECT_TRUE(text.rfind("<svg", 0) == 0 || text.rfind("<?xml", 0) == 0) << text.substr(0, 80);
    EXPECT_NE(text.find("<polygon"), std::string::npos);
    EXPECT_THAT(svg.err, HasSubstr("polygons"));
    EXPECT_EQ(probe(path("p.png")).width, 96);  // the image as usual beside it
    auto wire = imgtool({"render", scene("polygons"), "--renderer", "raster", "--vector", path("w.eps"),
                         "--vector-style", "wire", "--width", "96", "--height", "64", "--json"});
    ASSERT_EQ(wire.exit_code, 0) << wire;
    EXPECT_EQ(read_bytes(path("w.eps")).rfind("%!PS-Adobe-3.0 EPSF-3.0", 0), 0u);
    EXPECT_GT(parse_json(wire)["lines"].get<int>(), 0);
    // Usage errors: exit code 2, nothing written.
    for (const std::vector<std::string>& bad :
         {std::vector<std::string>{"--renderer", "raster", "--vector", path("o.pdf")},
          std::vector<std::string>{"--vector", path("o.svg")},  // the ray tracer has no primitives
          std::vector<std::string>{"--renderer", "raster", "--vector", path("o.svg"), "-o", path("o.png"),
                                   "--vector-style", "dots"},
          std::vector<std::string>{"--renderer", "raster"}}) {  // no output at all
        std::vector<std::string> args = {"render", scene("polygons")};
        args.insert(args.end(), bad.begin(), bad.end());
        auto r = imgtool(args);
        EXPECT_EQ(r.exit_code, 2) << r;
    }
    EXPECT_FALSE(fs::exists(path("o.pdf")));
    EXPECT_FALSE(fs::exists(path("o.svg")));
    EXPECT_FALSE(fs::exists(path("o.png")));
}

TEST_F(Render, RasterAccumulationPassesAndTheShutter) {
    auto r = imgtool({"render", scene("animation"), "--renderer", "raster", "-o", path("blur.png"), "--width", "48",
                      "--height", "32", "--accum", "4", "--shutter", "8:12", "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    EXPECT_EQ(j["accum_passes"], 4);
    EXPECT_EQ(j["shutter"], "8:12");
    EXPECT_EQ(probe(path("blur.png")).width, 48);
    for (const char* bad : {"12:8", "8", "8:x", "0:9999"}) {
        auto e = imgtool({"render", scene("animation"), "--renderer", "raster", "-o", path("bad.png"), "--accum", "4",
                          "--shutter", bad});
        EXPECT_EQ(e.exit_code, 2) << e;
        EXPECT_THAT(e.err, HasSubstr("--shutter")) << e;
    }
    auto no_accum = imgtool({"render", scene("animation"), "--renderer", "raster", "-o", path("bad.png"), "--shutter", "8:12"});
    EXPECT_EQ(no_accum.exit_code, 2) << no_accum;
    EXPECT_FALSE(fs::exists(path("bad.png")));
}

}  // namespace
}  // namespace imgtool::clitest
