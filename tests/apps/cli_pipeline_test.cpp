// End-to-end tests of `imgtool pipeline`: a small generated image and a small scene through a
// short codec list (every row present, lossless rows exact with PSNR inf and max ΔE00 0, lossy
// rows finite in a plausible range, bytes = the written file, decoded images and error maps
// that decode at the input's size), the JSON against the table, the default codec list and
// output folder, usage errors naming the valid codecs, and a codec that fails on its input
// (JPEG of an image with alpha) while the other rows run and nothing of it is left behind; the
// reference rows of the bench module (TurboJPEG within 0.5 dB of the own JPEG at the same
// quality, libimagequant) and their error rows when the module cannot be loaded.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;

// One row of the text table: the nine columns before the status, and the status.
struct TableRow {
    std::string codec, bytes, bpp, psnr, ssim, de_mean, de_max, enc_ms, dec_ms, status;
};

// The rows between the header line ("codec  bytes ...") and the "error maps:" line.
std::map<std::string, TableRow> table_rows(const RunResult& r,
                                           std::vector<std::string>* order = nullptr) {
    std::map<std::string, TableRow> rows;
    bool in_table = false;
    for (const std::string& line : r.out_lines()) {
        if (line.rfind("codec ", 0) == 0) {
            in_table = true;
            continue;
        }
        if (line.rfind("error maps:", 0) == 0) break;
        if (!in_table) continue;
        std::istringstream in(line);
        TableRow t;
        in >> t.codec >> t.bytes >> t.bpp >> t.psnr >> t.ssim >> t.de_mean >> t.de_max >>
            t.enc_ms >> t.dec_ms;
        std::getline(in >> std::ws, t.status);
        if (order) order->push_back(t.codec);
        rows[t.codec] = t;
    }
    return rows;
}

// A smooth RGB gradient with mild deterministic noise (±8): more distinct colours than any
// palette (so no quantize row is exact), still a photo-like input for JPEG.
void write_textured_png(const std::string& path, int width, int height) {
    auto img = Image::create(width, height, 3, SampleType::uint8, ColorSpace::srgb);
    ASSERT_TRUE(img);
    std::uint32_t state = 12345;
    for (int y = 0; y < height; ++y) {
        auto* row = img->row_as<std::uint8_t>(y);
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 3; ++c) {
                state = state * 1664525u + 1013904223u;
                const int base = c == 0   ? 40 + 170 * x / width
                                 : c == 1 ? 30 + 180 * y / height
                                          : 200 - 150 * x / width;
                row[3 * x + c] = std::uint8_t(std::clamp(base + int(state >> 28) - 8, 0, 255));
            }
    }
    Status st = write_image(path, img->view());
    ASSERT_TRUE(st) << st.error().describe();
}

// A codec name's file stem (':' → '-').
std::string stem(std::string codec) {
    for (char& c : codec)
        if (c == ':') c = '-';
    return codec;
}

class PipelineCli : public CliTest {
  protected:
    // A path of the JSON: relative ones are relative to the folder imgtool ran in.
    fs::path in_scratch(const nlohmann::json& p) const {
        const fs::path path = p.get<std::string>();
        return path.is_absolute() ? path : scratch() / path;
    }

    // Checks one successful JSON row against the files in `dir` and the input size.
    void check_ok_row(const nlohmann::json& row, const fs::path& dir, int width, int height) {
        SCOPED_TRACE(row.dump());
        ASSERT_EQ(row["status"], "ok");
        const std::string codec = row["codec"];
        const fs::path coded = in_scratch(row["file"]);
        EXPECT_EQ(coded.parent_path(), dir);
        EXPECT_EQ(coded.stem().string(), stem(codec));
        ASSERT_TRUE(fs::exists(coded));
        EXPECT_GT(row["bytes"].get<std::uint64_t>(), 0u);
        EXPECT_EQ(row["bytes"].get<std::uint64_t>(), fs::file_size(coded));
        EXPECT_NEAR(row["bits_per_pixel"].get<double>(),
                    8.0 * double(fs::file_size(coded)) / (double(width) * height), 1e-9);
        for (const char* key : {"decoded", "error_map"}) {
            const std::string file = in_scratch(row[key]).string();
            EXPECT_EQ(fs::path(file).parent_path(), dir);
            auto img = read_image(file);
            ASSERT_TRUE(img) << img.error().describe();
            EXPECT_EQ(img->width(), width) << file;
            EXPECT_EQ(img->height(), height) << file;
            EXPECT_EQ(img->type(), SampleType::uint8) << file;
        }
        EXPECT_GE(row["encode_ms"].get<double>(), 0);
        EXPECT_GE(row["decode_ms"].get<double>(), 0);
    }

    static bool is_lossless(const std::string& codec) {
        return codec == "lossless" || codec == "lossless-ctx" || codec == "rle" || codec == "diff+huffman" ||
               codec == "png";
    }

    // Every row present in order; lossless rows exact, lossy rows finite and plausible.
    void check_rows(const nlohmann::json& j, const std::vector<std::string>& codecs,
                    const fs::path& dir) {
        ASSERT_TRUE(j.is_object());
        const int w = j["width"], h = j["height"];
        ASSERT_EQ(j["rows"].size(), codecs.size());
        EXPECT_EQ(j["failed"], 0);
        for (std::size_t i = 0; i < codecs.size(); ++i) {
            const nlohmann::json& row = j["rows"][i];
            EXPECT_EQ(row["codec"], codecs[i]);
            check_ok_row(row, dir, w, h);
            if (is_lossless(codecs[i])) {
                EXPECT_EQ(row["psnr_db"], "inf") << codecs[i];
                EXPECT_EQ(row["delta_e00_max"].get<double>(), 0.0) << codecs[i];
                EXPECT_EQ(row["delta_e00_mean"].get<double>(), 0.0) << codecs[i];
                EXPECT_EQ(row["ssim"].get<double>(), 1.0) << codecs[i];
                EXPECT_TRUE(row["exact"].get<bool>()) << codecs[i];
                // The error map of an exact row is black.
                auto map = read_image(in_scratch(row["error_map"]).string());
                ASSERT_TRUE(map);
                const auto* p = reinterpret_cast<const std::uint8_t*>(map->data());
                EXPECT_EQ(std::count(p, p + map->size_bytes(), 0),
                          std::ptrdiff_t(map->size_bytes()))
                    << codecs[i];
            } else {
                ASSERT_TRUE(row["psnr_db"].is_number()) << codecs[i];
                const double psnr = row["psnr_db"];
                EXPECT_GT(psnr, 15.0) << codecs[i];
                EXPECT_LT(psnr, 70.0) << codecs[i];
                EXPECT_GT(row["delta_e00_max"].get<double>(), 0.0) << codecs[i];
                EXPECT_LE(row["delta_e00_mean"].get<double>(), row["delta_e00_max"].get<double>());
                EXPECT_GT(row["ssim"].get<double>(), 0.3) << codecs[i];
                EXPECT_LT(row["ssim"].get<double>(), 1.0) << codecs[i];
                EXPECT_FALSE(row["exact"].get<bool>()) << codecs[i];
            }
        }
        EXPECT_TRUE(fs::exists(in_scratch(j["error_map"]["legend"])));
        EXPECT_TRUE(leftover_temporaries(dir).empty());
    }
};

const std::vector<std::string> kShortList = {
    "jpeg:q75", "jpeg:q90:444", "lossless", "diff+huffman", "png", "quantize:16:median-cut:fs",
    "depth:565"};

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
    return s;
}

TEST_F(PipelineCli, ImageThroughShortListTableMatchesJson) {
    write_textured_png(path("in.png"), 64, 48);
    const fs::path dir = path("out");
    auto text = imgtool(
        {"pipeline", path("in.png"), "--codecs", joined(kShortList), "--out", dir.string()});
    ASSERT_EQ(text.exit_code, 0) << text;
    std::vector<std::string> order;
    auto table = table_rows(text, &order);
    EXPECT_EQ(order, kShortList) << text;

    auto js = imgtool({"pipeline", path("in.png"), "--codecs", joined(kShortList), "--out",
                       dir.string(), "--json"});
    ASSERT_EQ(js.exit_code, 0) << js;
    auto j = parse_json(js);
    EXPECT_EQ(j["width"], 64);
    EXPECT_EQ(j["height"], 48);
    EXPECT_EQ(j["scene"], false);
    check_rows(j, kShortList, dir);
    // The JSON holds the table's numbers (both runs are deterministic; times are not compared).
    for (const nlohmann::json& row : j["rows"]) {
        const TableRow& t = table[row["codec"].get<std::string>()];
        SCOPED_TRACE(t.codec);
        EXPECT_EQ(t.bytes, std::to_string(row["bytes"].get<std::uint64_t>()));
        EXPECT_NEAR(std::stod(t.bpp), row["bits_per_pixel"].get<double>(), 5e-4);
        if (row["psnr_db"].is_string()) {
            EXPECT_EQ(t.psnr, "inf");
        } else {
            EXPECT_NEAR(std::stod(t.psnr), row["psnr_db"].get<double>(), 5e-3);
        }
        EXPECT_NEAR(std::stod(t.ssim), row["ssim"].get<double>(), 5e-5);
        EXPECT_NEAR(std::stod(t.de_mean), row["delta_e00_mean"].get<double>(), 5e-4);
        EXPECT_NEAR(std::stod(t.de_max), row["delta_e00_max"].get<double>(), 5e-3);
        EXPECT_EQ(t.status.rfind("ok", 0), 0u) << t.status;
        EXPECT_EQ(t.status == "ok, exact", row["exact"].get<bool>());
    }
    // Real extensions: each coded file is what its format's reader recognises.
    EXPECT_EQ(probe((dir / "jpeg-q75.jpg").string()).format, "jpeg");
    EXPECT_EQ(probe((dir / "png.png").string()).format, "png");
    EXPECT_EQ(probe((dir / "quantize-16-median-cut-fs.png").string()).bits_per_sample,
              4);  // paletted, 16 entries
    EXPECT_EQ(fs::file_size(dir / "depth-565.rgb565"), 64u * 48u * 2u);
    auto itc = imgtool({"decode", (dir / "lossless.itc").string(), path("back.png")});
    ASSERT_EQ(itc.exit_code, 0) << itc;
    EXPECT_TRUE(same_decoded_pixels(path("in.png"), path("back.png")));
}

TEST_F(PipelineCli, SceneIsRenderedOnceAndItsExrWritten) {
    const std::vector<std::string> codecs = {"jpeg:q90", "lossless", "quantize:64:kmeans",
                                             "depth:565:bayer4"};
    const fs::path dir = path("w");
    auto r = imgtool({"pipeline", repo_path("data/scenes/whitted.json"), "--width", "48",
                      "--height", "36", "--codecs", joined(codecs), "--out", dir.string(), "--json",
                      "--threads", "2"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    EXPECT_EQ(j["scene"], true);
    EXPECT_EQ(j["renderer"], "ray");
    EXPECT_EQ(j["width"], 48);
    EXPECT_EQ(j["height"], 36);
    check_rows(j, codecs, dir);
    ImageInfo exr = probe(j["render_exr"].get<std::string>());
    EXPECT_EQ(exr.format, "openexr");
    EXPECT_EQ(exr.type, SampleType::float32);
    EXPECT_EQ(exr.width, 48);
    EXPECT_EQ(exr.color_space, ColorSpace::linear_srgb);
    // render.png is the 8-bit input of the codecs: the lossless row decodes to it exactly.
    EXPECT_TRUE(same_decoded_pixels(j["render_png"].get<std::string>(),
                                    j["rows"][1]["decoded"].get<std::string>()));
    // And it is what `imgtool render` writes as PNG for the same scene and size.
    auto render = imgtool({"render", repo_path("data/scenes/whitted.json"), "--width", "48",
                           "--height", "36", "-o", path("w.png")});
    ASSERT_EQ(render.exit_code, 0) << render;
    EXPECT_TRUE(same_decoded_pixels(path("w.png"), j["render_png"].get<std::string>()));

    // The rasterizer, in the table form.
    auto raster = imgtool({"pipeline", repo_path("data/scenes/whitted.json"), "--renderer",
                           "raster", "--width", "40", "--height", "30", "--codecs",
                           "jpeg:q75:rdo,rle", "--out", path("r")});
    ASSERT_EQ(raster.exit_code, 0) << raster;
    EXPECT_THAT(raster.out, HasSubstr("rasterizer"));
    auto rows = table_rows(raster);
    ASSERT_EQ(rows.size(), 2u) << raster;
    EXPECT_EQ(rows["rle"].psnr, "inf");
    EXPECT_EQ(rows["rle"].de_max, "0.00");
    EXPECT_NE(rows["jpeg:q75:rdo"].psnr, "inf");
    EXPECT_TRUE(fs::exists(path("r/render.exr")));
}

TEST_F(PipelineCli, DefaultCodecsAndDefaultOutputFolder) {
    write_textured_png(path("small.png"), 48, 32);
    auto r = imgtool({"pipeline", path("small.png"), "--json"});  // runs in the scratch folder
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    const std::vector<std::string> expected = {"jpeg:q75",
                                               "jpeg:q90",
                                               "jpeg:q75:rdo",
                                               "jpeg:q75:progressive",
                                               "lossless",
                                               "lossless-ctx",
                                               "rle",
                                               "diff+huffman",
                                               "quantize:256:kmeans",
                                               "quantize:64:median-cut:fs",
                                               "depth:565",
                                               "turbojpeg:q75",
                                               "liq:256"};
    const fs::path dir = scratch() / "out" / "pipeline" / "small";
    EXPECT_EQ(j["out"], "out/pipeline/small");
    check_rows(j, expected, dir);
}

TEST_F(PipelineCli, UsageErrorsNameTheValidCodecsAndWriteNothing) {
    write_test_png(path("in.png"), 16, 16, 3);
    auto unknown =
        imgtool({"pipeline", path("in.png"), "--codecs", "jpeg:q75,webp", "--out", path("o")});
    EXPECT_EQ(unknown.exit_code, 2) << unknown;
    EXPECT_THAT(unknown.err, HasSubstr("unknown codec 'webp'"));
    for (const char* valid :
         {"jpeg[:qQ]", "lossless", "CHAIN", "rle, rle-packbits, diff, huffman, deflate", "png",
          "quantize:N", "median-cut", "depth:BITS", "565"})
        EXPECT_THAT(unknown.err, HasSubstr(valid));
    EXPECT_EQ(unknown.out, "");
    for (const std::vector<std::string>& bad :
         {std::vector<std::string>{"--codecs", "quantize:0"},
          std::vector<std::string>{"--codecs", "quantize:300"},
          std::vector<std::string>{"--codecs", "jpeg:q0"},
          std::vector<std::string>{"--codecs", "jpeg:q75:fast"},
          std::vector<std::string>{"--codecs", "diff+lzw"},
          std::vector<std::string>{"--codecs", "depth:9"},
          std::vector<std::string>{"--codecs", "lossless,,rle"},
          std::vector<std::string>{"--codecs", "rle,rle"},
          std::vector<std::string>{"--width", "20"},  // scene options for an image
          std::vector<std::string>{"--renderer", "raster"}}) {
        std::vector<std::string> args = {"pipeline", path("in.png"), "--out", path("o")};
        args.insert(args.end(), bad.begin(), bad.end());
        auto r = imgtool(args);
        EXPECT_EQ(r.exit_code, 2) << r;
        EXPECT_THAT(r.err, HasSubstr("imgtool: pipeline: ")) << r;
    }
    EXPECT_FALSE(fs::exists(path("o")));
    // A missing input is a failure (1), with nothing written either.
    auto missing = imgtool({"pipeline", path("nope.png"), "--out", path("o")});
    EXPECT_EQ(missing.exit_code, 1) << missing;
    EXPECT_FALSE(fs::exists(path("o")));
    auto help = imgtool({"pipeline", "--help"});
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_THAT(help.out, HasSubstr("quantize:N[:METHOD][:DITHER][:SPACE]"));
}

TEST_F(PipelineCli, ReferenceRowsFromTheBenchModule) {
    // TurboJPEG and libimagequant run in imgtool_bench.so, loaded for these rows only.
    write_textured_png(path("in.png"), 64, 48);
    const std::vector<std::string> codecs = {"jpeg:q75",     "turbojpeg:q75", "turbojpeg:q90:444",
                                             "quantize:256", "liq:256",       "liq:16:s1:fs"};
    const fs::path dir = path("out");
    auto r = imgtool(
        {"pipeline", path("in.png"), "--codecs", joined(codecs), "--out", dir.string(), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    check_rows(j, codecs, dir);
    EXPECT_EQ(probe((dir / "turbojpeg-q75.jpg").string()).format, "jpeg");
    EXPECT_EQ(probe((dir / "liq-16-s1-fs.png").string()).bits_per_sample, 4);  // 16 entries
    // The same standard at the same quality and subsampling (baseline JPEG, the Annex K tables
    // scaled as libjpeg scales them, standard Huffman tables, accurate integer DCT, 4:2:0): the
    // two PSNRs agree within 0.5 dB. Measured with libjpeg-turbo 2.1.5 (Debian 12) the agreement
    // is exact, here and on kodim01: the own encoder writes the same bytes as TurboJPEG and the
    // own decoder gives the same pixels, so the difference is 0 dB; the test keeps the margin of
    // the claim (same standard, same quality) rather than byte identity, which another
    // libjpeg-turbo version (its JFIF header, its rounding) need not keep.
    const double own = j["rows"][0]["psnr_db"], turbo = j["rows"][1]["psnr_db"];
    EXPECT_NEAR(own, turbo, 0.5);
    auto photo = imgtool({"pipeline", kodim01(), "--codecs", "jpeg:q75,turbojpeg:q75", "--out",
                          path("k"), "--json"});
    ASSERT_EQ(photo.exit_code, 0) << photo;
    auto k = parse_json(photo);
    EXPECT_NEAR(k["rows"][0]["psnr_db"].get<double>(), k["rows"][1]["psnr_db"].get<double>(), 0.5);

    // Without a loadable module the reference rows say why; the other rows still run.
    fs::create_directories(path("mods"));
    write_bytes(path("mods/imgtool_bench.so"), "not a shared object");
    auto broken = shell("IMGTOOL_MODULE_DIR=" + shell_quote(path("mods")) +
                        " \"$IMGTOOL\" pipeline " + shell_quote(path("in.png")) +
                        " --codecs jpeg:q75,turbojpeg:q75,liq:64 --out " + shell_quote(path("b")));
    EXPECT_EQ(broken.exit_code, 1) << broken;
    EXPECT_THAT(broken.err, HasSubstr("2 of 3 codecs failed"));
    auto rows = table_rows(broken);
    ASSERT_EQ(rows.size(), 3u) << broken;
    EXPECT_EQ(rows["jpeg:q75"].status, "ok");
    EXPECT_THAT(rows["turbojpeg:q75"].status, HasSubstr("error (encode)"));
    EXPECT_THAT(rows["turbojpeg:q75"].status, HasSubstr("cannot load module"));
    EXPECT_THAT(rows["liq:64"].status, HasSubstr("cannot load module"));

    for (const char* bad : {"turbojpeg:q0", "turbojpeg:q75:rdo", "liq", "liq:0", "liq:300",
                            "liq:256:s11", "liq:256:fs:fs", "liq:256:bayer4"}) {
        auto u = imgtool({"pipeline", path("in.png"), "--codecs", bad, "--out", path("u")});
        EXPECT_EQ(u.exit_code, 2) << u;
        EXPECT_THAT(u.err, HasSubstr("imgtool: pipeline: codec '")) << u;
    }
    EXPECT_FALSE(fs::exists(path("u")));
}

TEST_F(PipelineCli, AFailingCodecKeepsTheOtherRowsAndLeavesNothingOfItsOwn) {
    // JPEG has no alpha: on an RGBA image its row fails at encode, the others run.
    write_test_png(path("rgba.png"), 40, 30, 4);
    const fs::path dir = path("out");
    auto r = imgtool({"pipeline", path("rgba.png"), "--codecs",
                      "lossless,jpeg:q75,quantize:32,depth:4444", "--out", dir.string()});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("1 of 4 codecs failed"));
    auto rows = table_rows(r);
    ASSERT_EQ(rows.size(), 4u) << r;
    EXPECT_THAT(rows["jpeg:q75"].status, HasSubstr("error (encode)"));
    EXPECT_THAT(rows["jpeg:q75"].status, HasSubstr("alpha"));
    EXPECT_EQ(rows["jpeg:q75"].bytes, "-");
    EXPECT_EQ(rows["lossless"].status, "ok, exact");
    EXPECT_EQ(rows["quantize:32"].status, "ok");
    EXPECT_EQ(rows["depth:4444"].status, "ok");
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().rfind("jpeg", 0), std::string::npos) << e.path();
    EXPECT_TRUE(leftover_temporaries(dir).empty());

    auto js = imgtool({"pipeline", path("rgba.png"), "--codecs", "lossless,jpeg:q75,depth:4444",
                       "--out", dir.string(), "--json"});
    EXPECT_EQ(js.exit_code, 1) << js;
    auto j = parse_json(js);
    ASSERT_EQ(j["rows"].size(), 3u);
    EXPECT_EQ(j["failed"], 1);
    EXPECT_EQ(j["channels"], 4);
    const nlohmann::json& bad = j["rows"][1];
    EXPECT_EQ(bad["status"], "error");
    EXPECT_EQ(bad["stage"], "encode");
    EXPECT_EQ(bad["error"]["kind"], "invalid-argument");
    EXPECT_THAT(bad["error"]["message"].get<std::string>(), HasSubstr("alpha"));
    EXPECT_FALSE(bad.contains("bytes"));
    check_ok_row(j["rows"][0], dir, 40, 30);
    check_ok_row(j["rows"][2], dir, 40, 30);
    EXPECT_EQ(j["rows"][0]["psnr_db"], "inf");
    // Packed 4444 words of an RGBA image: 2 bytes per pixel, alpha reduced too.
    EXPECT_EQ(j["rows"][2]["bytes"], 40 * 30 * 2);
    EXPECT_EQ(fs::path(j["rows"][2]["file"].get<std::string>()).extension(), ".rgba4444");
}

}  // namespace
}  // namespace imgtool::clitest
