// End-to-end tests of `imgtool pipeline SCENE --frames A:B`: the keyframed scene
// data/scenes/animation.json (a camera path) rendered small through the sequence codec in its
// three modes and a per-frame codec — the renders written as frames/frameNNNN.png, the sequence
// containers and per-frame files written with the sizes the JSON gives, seq:lossless exact on
// every frame (and its container decoding to the renders), the closed loop within floor(Q/2) on
// every frame, the open loop's drift figures matching its per-frame errors, the "each frame
// alone" comparison, the table's bound and drift lines; and the usage errors of the frames mode.
#include <cmath>

#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;

class PipelineFrames : public CliTest {
  protected:
    // Frames 0..5 of the animation at 48×36, keyframe every 4 (frames 0 and 4).
    RunResult run_frames(const std::string& codecs, const std::vector<std::string>& extra = {}) {
        std::vector<std::string> args = {"pipeline",
                                         repo_path("data/scenes/animation.json"),
                                         "--frames",
                                         "0:5",
                                         "--width",
                                         "48",
                                         "--height",
                                         "36",
                                         "--keyframe-interval",
                                         "4",
                                         "--threads",
                                         "2",
                                         "--codecs",
                                         codecs,
                                         "--out",
                                         path("out")};
        args.insert(args.end(), extra.begin(), extra.end());
        return imgtool(args);
    }

    static const nlohmann::json* row(const nlohmann::json& j, const std::string& codec) {
        for (const nlohmann::json& r : j["rows"])
            if (r["codec"] == codec) return &r;
        ADD_FAILURE() << "no row " << codec;
        return nullptr;
    }
};

TEST_F(PipelineFrames, SequenceCodecsOnAKeyframedScene) {
    auto r = run_frames("seq:lossless,seq:closed:8,seq:open:8,jpeg:q75,lossless", {"--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const nlohmann::json j = parse_json(r);
    ASSERT_TRUE(j.is_object());
    for (const char* key : {"input", "renderer", "source", "width", "height", "frames",
                            "keyframe_interval", "out", "render_ms", "rows", "failed"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["width"], 48);
    EXPECT_EQ(j["height"], 36);
    EXPECT_EQ(j["keyframe_interval"], 4);
    EXPECT_EQ(j["failed"], 0);
    EXPECT_EQ(j["frames"]["count"], 6);
    ASSERT_EQ(j["frames"]["files"].size(), 6u);
    for (int f = 0; f < 6; ++f) {
        const std::string file = j["frames"]["files"][std::size_t(f)];
        EXPECT_EQ(file, path("out/frames/frame000" + std::to_string(f) + ".png"));
        ImageInfo info = probe(file);
        EXPECT_EQ(info.width, 48);
        EXPECT_EQ(info.height, 36);
    }
    // Frame 3 of the pipeline is what `imgtool render --frame 3` writes.
    auto render = imgtool({"render", repo_path("data/scenes/animation.json"), "--frame", "3",
                           "--width", "48", "--height", "36", "-o", path("f3.png")});
    ASSERT_EQ(render.exit_code, 0) << render;
    EXPECT_TRUE(same_decoded_pixels(path("f3.png"), path("out/frames/frame0003.png")));

    ASSERT_EQ(j["rows"].size(), 5u);
    for (const nlohmann::json& row : j["rows"]) {
        SCOPED_TRACE(row["codec"].get<std::string>());
        ASSERT_EQ(row["status"], "ok");
        for (const char* key : {"description", "kind", "files", "bytes", "bits_per_pixel",
                                "psnr_db", "psnr_db_min", "psnr_db_max", "max_abs_error_mean",
                                "max_abs_error_max", "encode_ms", "decode_ms", "frames"})
            EXPECT_TRUE(row.contains(key)) << key;
        ASSERT_EQ(row["frames"].size(), 6u);
        // bytes = the files written = the per-frame bytes (sequences: plus header and table).
        std::uint64_t on_disk = 0, per_frame = 0;
        for (const nlohmann::json& f : row["files"]) on_disk += fs::file_size(f.get<std::string>());
        for (const nlohmann::json& f : row["frames"]) per_frame += f["bytes"].get<std::uint64_t>();
        EXPECT_EQ(row["bytes"].get<std::uint64_t>(), on_disk);
        EXPECT_NEAR(row["bits_per_pixel"].get<double>(), 8.0 * double(on_disk) / (48 * 36 * 6),
                    1e-9);
        if (row["kind"] == "sequence") {
            ASSERT_EQ(row["files"].size(), 1u);
            EXPECT_EQ(fs::path(row["files"][0].get<std::string>()).extension(), ".itc");
            EXPECT_LT(per_frame, on_disk);
            ASSERT_TRUE(row.contains("alone"));
            EXPECT_GT(row["alone"]["bytes"].get<std::uint64_t>(), 0u);
            // Keyframes at 0 and 4 (interval 4); the lossy modes keep the schedule, the
            // lossless mode may add keyframes where a frame codes smaller alone (sequence.hpp).
            for (int f = 0; f < 6; ++f) {
                const bool key = row["frames"][std::size_t(f)]["keyframe"];
                if (f % 4 == 0 || row["codec"] != "seq:lossless") {
                    EXPECT_EQ(key, f % 4 == 0) << f;
                }
            }
        } else {
            ASSERT_EQ(row["files"].size(), 6u);
            EXPECT_EQ(per_frame, on_disk);
        }
    }

    // seq:lossless: exact on every frame, its container decodes to the renders.
    const nlohmann::json* lossless = row(j, "seq:lossless");
    ASSERT_TRUE(lossless);
    for (const nlohmann::json& f : (*lossless)["frames"]) {
        EXPECT_EQ(f["max_abs_error"].get<double>(), 0.0);
        EXPECT_EQ(f["psnr_db"], "inf");
    }
    EXPECT_EQ((*lossless)["psnr_db"], "inf");
    EXPECT_EQ((*lossless)["bound"]["bound"], 0);
    EXPECT_EQ((*lossless)["bound"]["held"], true);
    // Its "alone" is the lossless preset per frame: the bytes of the `lossless` row exactly.
    const nlohmann::json* per_frame_lossless = row(j, "lossless");
    ASSERT_TRUE(per_frame_lossless);
    EXPECT_EQ((*lossless)["alone"]["bytes"], (*per_frame_lossless)["bytes"]);
    EXPECT_EQ((*lossless)["alone"]["saved_bytes"].get<std::int64_t>(),
              (*lossless)["alone"]["bytes"].get<std::int64_t>() -
                  (*lossless)["bytes"].get<std::int64_t>());
    fs::create_directories(path("dec"));
    auto dec = imgtool({"seq", "decode", path("out/seq-lossless.itc"), "-o", path("dec/f%d.png")});
    ASSERT_EQ(dec.exit_code, 0) << dec;
    for (int f = 0; f < 6; ++f)
        EXPECT_TRUE(same_decoded_pixels(path("dec/f" + std::to_string(f) + ".png"),
                                        path("out/frames/frame000" + std::to_string(f) + ".png")))
            << f;

    // Closed loop, step 8: every frame within floor(8/2) = 4, keyframes exact.
    const nlohmann::json* closed = row(j, "seq:closed:8");
    ASSERT_TRUE(closed);
    EXPECT_EQ((*closed)["bound"]["bound"], 4);
    EXPECT_EQ((*closed)["bound"]["held"], true);
    EXPECT_TRUE((*closed)["bound"]["violations"].empty());
    double closed_worst = 0;
    for (const nlohmann::json& f : (*closed)["frames"]) {
        EXPECT_LE(f["max_abs_error"].get<double>(), 4.0);
        if (f["keyframe"].get<bool>()) {
            EXPECT_EQ(f["max_abs_error"].get<double>(), 0.0);
        }
        closed_worst = std::max(closed_worst, f["max_abs_error"].get<double>());
    }
    EXPECT_EQ((*closed)["bound"]["worst"].get<double>(), closed_worst);
    EXPECT_GT(closed_worst, 0.0) << "the camera moves: the deltas are quantized";
    // Lossy alone = keyframe interval 1 = every frame an exact keyframe: more bytes.
    EXPECT_GT((*closed)["alone"]["bytes"].get<std::uint64_t>(),
              (*closed)["bytes"].get<std::uint64_t>());

    // Open loop: the drift figures are the per-frame errors, per keyframe group.
    const nlohmann::json* open = row(j, "seq:open:8");
    ASSERT_TRUE(open);
    ASSERT_TRUE(open->contains("drift"));
    EXPECT_FALSE(open->contains("bound"));
    const nlohmann::json& drift = (*open)["drift"];
    EXPECT_EQ(drift["closed_loop_bound"], 4);
    ASSERT_EQ(drift["max_abs_error"].size(), 6u);
    int above = 0;
    for (int f = 0; f < 6; ++f) {
        const double e = (*open)["frames"][std::size_t(f)]["max_abs_error"];
        EXPECT_EQ(drift["max_abs_error"][std::size_t(f)].get<double>(), e);
        above += e > 4;
    }
    EXPECT_EQ(drift["frames_above_bound"], above);
    ASSERT_EQ(drift["segments"].size(), 2u);
    const nlohmann::json& g0 = drift["segments"][0];
    EXPECT_EQ(g0["keyframe"], 0);
    EXPECT_EQ(g0["first"], 1);
    EXPECT_EQ(g0["last"], 3);
    EXPECT_EQ(g0["from"], drift["max_abs_error"][1]);
    EXPECT_EQ(g0["to"], drift["max_abs_error"][3]);
    EXPECT_EQ(g0["steps"], 2);
    EXPECT_NEAR(g0["per_frame"].get<double>(),
                (g0["to"].get<double>() - g0["from"].get<double>()) / 2.0, 1e-12);
    EXPECT_EQ(drift["segments"][1]["keyframe"], 4);
    EXPECT_EQ(drift["segments"][1]["first"], 5);
    EXPECT_EQ(drift["segments"][1]["last"], 5);
    // On this scene the open loop's errors add up past the closed loop's bound (the camera
    // moves every frame, so every pixel's difference is rounded every frame).
    EXPECT_GT(above, 0);
    EXPECT_GE(g0["to"].get<double>(), g0["from"].get<double>());

    // jpeg:q75 frame by frame: lossy, finite, no keyframe structure.
    const nlohmann::json* jpeg = row(j, "jpeg:q75");
    ASSERT_TRUE(jpeg);
    EXPECT_EQ((*jpeg)["kind"], "per-frame");
    EXPECT_FALSE(jpeg->contains("alone"));
    ASSERT_TRUE((*jpeg)["psnr_db"].is_number());
    EXPECT_GT((*jpeg)["psnr_db"].get<double>(), 20.0);
    EXPECT_LE((*jpeg)["psnr_db_min"].get<double>(), (*jpeg)["psnr_db"].get<double>() + 1e-9);
    EXPECT_GE((*jpeg)["psnr_db_max"].get<double>(), (*jpeg)["psnr_db"].get<double>() - 1e-9);
    EXPECT_EQ(probe(path("out/jpeg-q75/frame0005.jpg")).format, "jpeg");
    EXPECT_TRUE(leftover_temporaries(path("out")).empty());
}

TEST_F(PipelineFrames, TableStatesTheBoundAndTheDrift) {
    auto r = run_frames("seq:closed:8,seq:open:8,seq:lossless");
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, HasSubstr("seq:closed:8: max |error| ≤ floor(Q/2) = floor(8/2) = 4: "
                                 "bound ≤ 4 held on all frames"));
    EXPECT_THAT(r.out, HasSubstr("seq:lossless: max |error| ≤ 0 (exact differences): bound ≤ 0 "
                                 "held on all frames"));
    EXPECT_THAT(r.out, HasSubstr("seq:open:8: max |error| per frame 0 "));
    EXPECT_THAT(r.out, HasSubstr("keyframe 0: frames 1..3 grow from "));
    EXPECT_THAT(r.out, HasSubstr("above the closed loop's bound 4 on "));
    EXPECT_THAT(r.out, HasSubstr("each frame alone"));
    EXPECT_THAT(r.out, HasSubstr("per frame (type K keyframe"));
    // Without --codecs the frames mode runs its own default list.
    auto d = imgtool({"pipeline", repo_path("data/scenes/animation.json"), "--frames", "2:4",
                      "--width", "24", "--height", "18", "--json", "--out", path("d")});
    ASSERT_EQ(d.exit_code, 0) << d;
    auto j = parse_json(d);
    std::vector<std::string> codecs;
    for (const auto& row : j["rows"]) codecs.push_back(row["codec"]);
    EXPECT_EQ(codecs,
              (std::vector<std::string>{"seq:lossless", "seq:closed:8", "seq:open:8", "jpeg:q75"}));
    EXPECT_EQ(j["keyframe_interval"], 8);
    EXPECT_TRUE(fs::exists(path("d/frames/frame0004.png")));
    EXPECT_FALSE(fs::exists(path("d/frames/frame0001.png")));
}

TEST_F(PipelineFrames, UsageErrors) {
    write_test_png(path("in.png"), 16, 16, 3);
    const std::string scene = repo_path("data/scenes/animation.json");
    // An unknown sequence codec: exit 2, the sequence names and the whole list.
    auto unknown =
        imgtool({"pipeline", scene, "--frames", "0:1", "--codecs", "seq:fast", "--out", path("o")});
    EXPECT_EQ(unknown.exit_code, 2) << unknown;
    EXPECT_THAT(unknown.err, HasSubstr("unknown sequence codec 'seq:fast'"));
    for (const char* valid : {"seq:lossless", "seq:closed:STEP", "seq:open:STEP", "jpeg[:qQ]",
                              "turbojpeg", "liq:N", "quantize:N"})
        EXPECT_THAT(unknown.err, HasSubstr(valid));
    // A seq: codec without --frames.
    auto alone =
        imgtool({"pipeline", scene, "--codecs", "jpeg:q75,seq:closed:8", "--out", path("o")});
    EXPECT_EQ(alone.exit_code, 2) << alone;
    EXPECT_THAT(alone.err, HasSubstr("codec 'seq:closed:8' codes a frame sequence: it needs "
                                     "--frames A:B"));
    for (const std::vector<std::string>& bad : {
             std::vector<std::string>{scene, "--frames", "0:3", "--codecs", "seq:closed:0"},
             std::vector<std::string>{scene, "--frames", "0:3", "--codecs", "seq:open"},
             std::vector<std::string>{scene, "--frames", "0:3", "--codecs", "seq:lossless:4"},
             std::vector<std::string>{scene, "--frames", "3:1"},
             std::vector<std::string>{scene, "--frames", "x"},
             std::vector<std::string>{scene, "--frames", "0:3", "--keyframe-interval", "0"},
             std::vector<std::string>{scene, "--keyframe-interval", "4"},  // without --frames
             std::vector<std::string>{path("in.png"), "--frames", "0:3"},  // not a scene
         }) {
        std::vector<std::string> args = {"pipeline", "--out", path("o")};
        args.insert(args.end(), bad.begin(), bad.end());
        auto r = imgtool(args);
        EXPECT_EQ(r.exit_code, 2) << r;
        EXPECT_EQ(r.out, "");
    }
    // Past the scene's last frame (24 frames): a failure of the input, nothing written.
    auto past = imgtool({"pipeline", scene, "--frames", "20:30", "--width", "8", "--height", "6",
                         "--out", path("o")});
    EXPECT_EQ(past.exit_code, 1) << past;
    EXPECT_THAT(past.err, HasSubstr("0..23"));
    EXPECT_FALSE(fs::exists(path("o")));
    auto help = imgtool({"pipeline", "--help"});
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_THAT(help.out, HasSubstr("--frames"));
    EXPECT_THAT(help.out, HasSubstr("seq:lossless | seq:closed:STEP | seq:open:STEP"));
}

}  // namespace
}  // namespace imgtool::clitest
