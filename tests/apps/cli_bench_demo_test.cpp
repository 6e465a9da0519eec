// End-to-end tests of `imgtool bench io` (JSON Lines, CSV, table) and `imgtool demo`.
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using ::testing::StartsWith;

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> split(const std::string& line, char sep) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, sep)) fields.push_back(field);
    if (!line.empty() && line.back() == sep) fields.emplace_back();
    return fields;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

// ---------------------------------------------------------------------------------------------
// imgtool bench io

class BenchIo : public CliTest {};

TEST_F(BenchIo, JsonLinesAndCsvForPngAndPpm) {
    const std::string csv = path("io.csv");
    auto r = imgtool({"bench", "io", kodim03(), "--formats", "png,ppm", "--runs", "5", "--json",
                      "--csv", csv});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << "no progress when stderr is no terminal" << r;

    const auto lines = r.out_lines();
    ASSERT_EQ(lines.size(), 4u) << "read/write x 2 formats" << r;
    std::set<std::pair<std::string, std::string>> seen;
    for (const std::string& line : lines) {
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(line);
        } catch (const nlohmann::json::exception& e) {
            ADD_FAILURE() << "line is not JSON: " << e.what() << "\n" << line;
            continue;
        }
        SCOPED_TRACE(line);
        EXPECT_EQ(j.value("area", ""), "io");
        EXPECT_EQ(j.value("input", ""), kodim03());
        const std::string op = j.value("operation", "");
        const std::string variant = j.value("variant", "");
        EXPECT_TRUE(op == "read" || op == "write") << op;
        seen.insert({op, variant});
        ASSERT_TRUE(j.contains("measured") && j["measured"].is_object());
        const auto& m = j["measured"];
        EXPECT_EQ(m.value("name", ""), "imgtool");
        EXPECT_EQ(m.value("unit", ""), "MP/s");
        EXPECT_GT(m.value("value", 0.0), 0.0);
        EXPECT_GE(m.value("runs", 0), 5);
        EXPECT_GT(m.value("median_s", 0.0), 0.0);
        EXPECT_LE(m.value("min_s", 1e9), m.value("median_s", 0.0));
        EXPECT_LE(m.value("median_s", 1e9), m.value("max_s", 0.0));
        // The throughput is the image's megapixels over the median time.
        EXPECT_NEAR(m.value("value", 0.0) * m.value("median_s", 0.0), 768 * 512 / 1e6, 1e-6);
        EXPECT_EQ(j.value("width", 0), 768);
        EXPECT_EQ(j.value("height", 0), 512);
        EXPECT_GT(j.value("file_bytes", 0), 0);
        if (variant == "png") {
            ASSERT_TRUE(j.contains("reference") && j["reference"].is_object());
            EXPECT_EQ(j["reference"].value("name", ""), "libpng");
            EXPECT_EQ(j["reference"].value("unit", ""), "MP/s");
            EXPECT_GT(j["reference"].value("value", 0.0), 0.0);
            EXPECT_GE(j["reference"].value("runs", 0), 5);
            ASSERT_TRUE(j.contains("ratio"));
            EXPECT_GT(j.value("ratio", 0.0), 0.0);
            EXPECT_NEAR(j.value("ratio", 0.0),
                        m.value("value", 0.0) / j["reference"].value("value", 1.0), 1e-9);
        } else {
            EXPECT_FALSE(j.contains("reference")) << "no reference library for " << variant;
            EXPECT_FALSE(j.contains("ratio"));
        }
    }
    // ppm is written by OIIO's "pnm" plugin; the variant is the format's name.
    const std::set<std::pair<std::string, std::string>> expected = {
        {"read", "png"}, {"write", "png"}, {"read", "pnm"}, {"write", "pnm"}};
    EXPECT_EQ(seen, expected);

    ASSERT_TRUE(fs::exists(csv));
    const auto rows = lines_of(read_bytes(csv));
    ASSERT_EQ(rows.size(), 5u) << "a header and 4 data rows\n" << read_bytes(csv);
    EXPECT_THAT(rows[0], StartsWith("area,input,operation,variant,name,value,unit")) << rows[0];
    const auto header = split(rows[0], ',');
    std::map<std::string, std::size_t> column;
    for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
    for (std::size_t k = 1; k < rows.size(); ++k) {
        SCOPED_TRACE(rows[k]);
        const auto fields = split(rows[k], ',');
        ASSERT_EQ(fields.size(), header.size());
        EXPECT_EQ(fields[column["area"]], "io");
        EXPECT_EQ(fields[column["unit"]], "MP/s");
        EXPECT_GT(std::stod(fields[column["value"]]), 0.0);
        EXPECT_GE(std::stoi(fields[column["runs"]]), 5);
        if (fields[column["variant"]] == "png") {
            EXPECT_EQ(fields[column["reference"]], "libpng");
            EXPECT_GT(std::stod(fields[column["ratio"]]), 0.0);
        }
    }
    EXPECT_THAT(leftover_temporaries(scratch()), IsEmpty());
    EXPECT_EQ(entry_count(tmpdir()), 0u) << "the bench's scratch folder in $TMPDIR is removed";
}

TEST_F(BenchIo, TablePrintsOneRowPerMeasurement) {
    auto r = imgtool({"bench", "io", kodim03(), "--formats", "ppm"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const auto lines = r.out_lines();
    ASSERT_EQ(lines.size(), 3u) << "header + read + write" << r;
    EXPECT_THAT(lines[0], StartsWith("input")) << r;
    EXPECT_THAT(lines[1], HasSubstr("read")) << r;
    EXPECT_THAT(lines[2], HasSubstr("write")) << r;
    EXPECT_THAT(lines[1], HasSubstr("MP/s")) << r;
    EXPECT_THAT(lines[1], HasSubstr("kodim03.png")) << r;
}

TEST_F(BenchIo, FolderInputIsExpanded) {
    fs::create_directories(path("images"));
    write_test_png(path("images/b.png"), 64, 32, 3);
    write_test_png(path("images/a.png"), 32, 16, 3);
    write_bytes(path("images/notes.txt"), "not an image");
    auto r = imgtool({"bench", "io", path("images"), "--formats", "ppm", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const auto lines = r.out_lines();
    ASSERT_EQ(lines.size(), 4u) << r;
    std::vector<std::string> inputs;
    for (const auto& line : lines) inputs.push_back(nlohmann::json::parse(line).value("input", ""));
    EXPECT_THAT(inputs[0], HasSubstr("a.png")) << "sorted by name" << r;
    EXPECT_THAT(inputs[2], HasSubstr("b.png")) << "sorted by name" << r;
}

TEST_F(BenchIo, MissingInputFails) {
    auto r = imgtool({"bench", "io", path("missing.png"), "--formats", "ppm", "--json"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr(path("missing.png"))) << r;
    EXPECT_EQ(r.out, "") << r;
}

TEST_F(BenchIo, UnknownFormatFails) {
    auto r = imgtool({"bench", "io", kodim03(), "--formats", "nosuchformat", "--json"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("nosuchformat")) << r;
    EXPECT_EQ(entry_count(tmpdir()), 0u) << "the bench's scratch folder is removed on failure";
}

// ---------------------------------------------------------------------------------------------
// imgtool bench sim

class BenchSim : public CliTest {};

// One row per integrator and step, the closed-form errors as extras: the orders show (Euler 1,
// RK4 4), explicit Euler's spring energy grows, symplectic Euler's stays in its band.
TEST_F(BenchSim, JsonRowsPerIntegratorAndStepAndCsv) {
    auto r = imgtool({"bench", "sim", "--steps", "0.02,0.01", "--energy-steps", "2000", "--json", "--csv",
                      path("sim.csv")});
    ASSERT_EQ(r.exit_code, 0) << r;
    const auto lines = r.out_lines();
    ASSERT_EQ(lines.size(), 6u) << r;
    std::map<std::pair<std::string, double>, nlohmann::json> rows;
    for (const std::string& line : lines) {
        const auto j = nlohmann::json::parse(line);
        EXPECT_EQ(j.value("area", ""), "sim");
        EXPECT_EQ(j["measured"].value("unit", ""), "ns");
        EXPECT_GT(j["measured"].value("value", 0.0), 0.0);
        EXPECT_EQ(j.value("energy_steps", 0), 2000);
        rows[{j.value("variant", ""), j.value("dt", 0.0)}] = j;
    }
    ASSERT_EQ(rows.size(), 6u);
    auto row = [&](const char* integrator, double dt) { return rows[{integrator, dt}]; };
    EXPECT_NEAR(row("euler", 0.01)["spring_order"].get<double>(), 1, 0.1);
    EXPECT_NEAR(row("symplectic", 0.01)["spring_order"].get<double>(), 1, 0.1);
    EXPECT_NEAR(row("rk4", 0.01)["spring_order"].get<double>(), 4, 0.2);
    EXPECT_TRUE(row("rk4", 0.02)["spring_order"].is_null()) << "no coarser step to compare with";
    EXPECT_LT(row("rk4", 0.01).value("projectile_err_m", 1.0), 1e-12);
    EXPECT_GT(row("euler", 0.02).value("energy_drift", 0.0), row("euler", 0.01).value("energy_drift", 0.0));
    EXPECT_GT(row("euler", 0.02).value("energy_drift", 0.0), 0.5);
    EXPECT_LE(row("symplectic", 0.02).value("max_energy_drift", 1.0), 0.02 / (2 - 0.02) * (1 + 1e-9));
    const auto csv = lines_of(read_bytes(path("sim.csv")));
    ASSERT_EQ(csv.size(), 7u);
    EXPECT_THAT(csv[0], HasSubstr("spring_err_m"));

    auto bad = imgtool({"bench", "sim", "--integrators", "verlet"});
    EXPECT_EQ(bad.exit_code, 2) << bad;
}

// ---------------------------------------------------------------------------------------------
// imgtool demo

const std::vector<std::string> kDemoSteps = {"png-8",    "png-16",   "exr-float",
                                             "tiff-16",  "ppm-8",    "jpeg-q90",
                                             "jpeg-q50", "gray-pgm", "itc-lossless"};

class Demo : public CliTest {
protected:
    void SetUp() override {
        CliTest::SetUp();
        fs::create_directories(path("data/images"));
        write_test_png(path("data/images/small.png"), 96, 64, 3);
    }
};

TEST_F(Demo, JsonRowsForEveryStep) {
    const std::string out_dir = path("out");
    auto r = imgtool({"demo", "--data", path("data"), "--out", out_dir, "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    const auto doc = parse_json(r);
    ASSERT_TRUE(doc.is_object()) << r;
    const auto rows = doc["images"];
    ASSERT_TRUE(rows.is_array()) << r;
    ASSERT_TRUE(doc["sequences"].is_array()) << r;
    ASSERT_EQ(rows.size(), kDemoSteps.size()) << r;
    std::vector<std::string> steps;
    for (const auto& row : rows) {
        SCOPED_TRACE(row.dump());
        const std::string step = row.value("step", "");
        steps.push_back(step);
        EXPECT_EQ(row.value("image", ""), path("data/images/small.png"));
        const std::string output = row.value("output", "");
        ASSERT_FALSE(output.empty());
        EXPECT_EQ(fs::path(output).parent_path(), fs::path(out_dir));
        ASSERT_TRUE(fs::exists(output)) << output;
        EXPECT_EQ(row.value("file_bytes", std::uint64_t{0}), fs::file_size(output));
        EXPECT_GT(row.value("bits_per_pixel", 0.0), 0.0);
        ASSERT_TRUE(row.contains("psnr_db"));
        ASSERT_TRUE(row.contains("ssim"));
        const bool lossless = step != "jpeg-q90" && step != "jpeg-q50";
        if (lossless) {
            EXPECT_EQ(row["psnr_db"], "inf") << step << " is lossless";
            EXPECT_EQ(row.value("max_abs_error", -1.0), 0.0);
        } else {
            ASSERT_TRUE(row["psnr_db"].is_number());
            EXPECT_GT(row["psnr_db"].get<double>(), 20.0);
            EXPECT_GT(row.value("ssim", 0.0), 0.5);
        }
    }
    EXPECT_EQ(steps, kDemoSteps);
    EXPECT_EQ(rows[0].value("step", ""), "png-8");
    EXPECT_EQ(rows[0]["psnr_db"], "inf");
    EXPECT_EQ(entry_count(out_dir), kDemoSteps.size() + 2)
        << "one file per step, the extras folder and the report, no leftovers";
    EXPECT_THAT(leftover_temporaries(out_dir), IsEmpty());
    // The extras: own JPEG and 256-colour quantization of the image, a gamut diagram.
    const auto extras = doc["extras"]["images"];
    ASSERT_EQ(extras.size(), 2u) << r;
    EXPECT_EQ(extras[0].value("step", ""), "own-jpeg-q75");
    ASSERT_TRUE(extras[0]["psnr_db"].is_number());
    EXPECT_GT(extras[0]["psnr_db"].get<double>(), 20.0);
    EXPECT_EQ(extras[1].value("step", ""), "kmeans-256");
    EXPECT_LT(extras[1].value("de2000_mean", 99.0), 2.0);  // a smooth image: 256 colours do well
    for (const auto& e : extras) {
        ASSERT_TRUE(fs::exists(e.value("output", ""))) << e.dump();
        EXPECT_EQ(e.value("file_bytes", std::uint64_t{0}), fs::file_size(e.value("output", "")));
    }
    EXPECT_TRUE(fs::exists(doc["extras"]["gamut"].value("output", "")));
    EXPECT_FALSE(doc["extras"].contains("render")) << "no scenes folder in this data";
    EXPECT_THAT(leftover_temporaries(fs::path(out_dir) / "extras"), IsEmpty());
}

// Text mode prints the short summary table (one row per pipeline input) and the report's path;
// the report is one self-contained page: its pictures are data: URIs, not files.
TEST_F(Demo, SummaryTableReportAndOutputFiles) {
    const std::string out_dir = path("deeper/out");  // created by demo
    auto r = imgtool({"demo", "--data", path("data"), "--out", out_dir});
    ASSERT_EQ(r.exit_code, 0) << r;
    const auto lines = r.out_lines();
    ASSERT_GE(lines.size(), 4u) << r;
    EXPECT_THAT(lines[0], StartsWith("input")) << r;
    EXPECT_THAT(lines[0], HasSubstr("JPEG q75 PSNR")) << r;
    EXPECT_THAT(lines[1], StartsWith("Photograph small.png")) << r;
    EXPECT_THAT(lines[1], HasSubstr("96×64")) << r;
    const std::string page = (fs::path(out_dir) / "index.html").string();
    EXPECT_EQ(lines.back(), "report: " + page) << r;
    ASSERT_TRUE(fs::exists(page));
    const std::string html = read_text(page);
    EXPECT_THAT(html, StartsWith("<!DOCTYPE html>"));
    EXPECT_THAT(html, HasSubstr("<section id=\"photo\">"));
    EXPECT_THAT(html, HasSubstr("<section id=\"formats\">"));
    EXPECT_THAT(html, HasSubstr("<section id=\"gamut\">"));
    EXPECT_THAT(html, Not(HasSubstr("<section id=\"renders\">"))) << "no scenes in this data";
    EXPECT_THAT(html, HasSubstr("<svg")) << "the RD and time plots are inline";
    EXPECT_THAT(html, Not(HasSubstr("src=\"out"))) << "no picture is a file reference";
    std::size_t images = 0;
    for (std::size_t at = html.find("<img src=\"data:image/png;base64,"); at != std::string::npos;
         at = html.find("<img src=\"data:image/png;base64,", at + 1))
        ++images;
    EXPECT_GE(images, 20u) << "per codec a crop and an error map";
    EXPECT_EQ(html.find("<img src=\"\""), std::string::npos);
    for (const char* f : {"small.png-8.png", "small.png-16.png", "small.exr-float.exr",
                          "small.tiff-16.tif", "small.ppm-8.ppm", "small.jpeg-q90.jpg",
                          "small.jpeg-q50.jpg", "small.gray-pgm.pgm", "small.itc-lossless.itc"}) {
        EXPECT_TRUE(fs::exists(fs::path(out_dir) / f)) << f;
    }
    EXPECT_THAT(leftover_temporaries(out_dir), IsEmpty());
}

// --json: the pipeline rows of the report, with the lossless ones exact.
TEST_F(Demo, JsonHasThePipelinesAndTheReport) {
    auto r = imgtool({"demo", "--data", path("data"), "--out", path("out"), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const auto doc = parse_json(r);
    EXPECT_EQ(doc.value("report", ""), (fs::path(path("out")) / "index.html").string());
    const auto pipelines = doc["pipelines"];
    ASSERT_EQ(pipelines.size(), 1u) << "the photograph only: no scenes here" << r;
    EXPECT_EQ(pipelines[0].value("width", 0), 96);
    std::map<std::string, nlohmann::json> rows;
    for (const auto& row : pipelines[0]["rows"]) rows[row.value("codec", "")] = row;
    for (const char* c : {"jpeg:q75", "lossless", "rle", "diff+huffman", "png", "quantize:256:kmeans"})
        ASSERT_TRUE(rows.count(c)) << c << r;
    for (const char* c : {"lossless", "rle", "diff+huffman", "png"}) {
        EXPECT_EQ(rows[c].value("status", ""), "ok") << c;
        EXPECT_TRUE(rows[c].value("exact", false)) << c;
        EXPECT_EQ(rows[c]["psnr_db"], "inf") << c;
    }
    // The test image is a smooth synthetic one: JPEG loses a little (and, on so smooth an image,
    // is larger than the lossless coders); the quantizer's 256 colours stay close.
    EXPECT_FALSE(rows["jpeg:q75"].value("exact", true));
    EXPECT_GT(rows["jpeg:q75"].value("psnr_db", 0.0), 20.0);
    EXPECT_LT(rows["quantize:256:kmeans"].value("delta_e00_mean", 99.0), 2.0);
}

// An image with alpha: the steps into formats without alpha (PPM, JPEG) must still run
// (dropping alpha, as `bench io` does) rather than abort the whole demo.
TEST_F(Demo, ImageWithAlphaRunsEveryStep) {
    fs::remove(path("data/images/small.png"));
    write_test_png(path("data/images/alpha.png"), 64, 32, 4);
    auto r = imgtool({"demo", "--data", path("data"), "--out", path("out"), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const auto doc = parse_json(r);
    ASSERT_TRUE(doc.is_object()) << r;
    const auto rows = doc["images"];
    ASSERT_TRUE(rows.is_array()) << r;
    ASSERT_TRUE(doc["sequences"].is_array()) << r;
    std::vector<std::string> steps;
    for (const auto& row : rows) steps.push_back(row.value("step", ""));
    EXPECT_EQ(steps, kDemoSteps) << r;
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(rows[0]["psnr_db"], "inf") << "png-8 keeps alpha and is lossless" << r;
}

// With a sequence folder the demo also codes it in the three temporal modes; the closed loop
// stays within Q/2 = 4 per frame, the open loop may not.
TEST_F(Demo, SequenceFolderIsCodedInThreeModes) {
    fs::create_directories(path("data/sequence"));
    for (const char* f : {"frame01.png", "frame02.png", "frame03.png"}) {
        fs::copy_file(repo_path(std::string("data/sequence/") + f), path(std::string("data/sequence/") + f));
    }
    auto r = imgtool({"demo", "--data", path("data"), "--out", path("out"), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const auto seqs = parse_json(r)["sequences"];
    ASSERT_EQ(seqs.size(), 3u) << r;
    std::vector<std::string> modes;
    for (const auto& s : seqs) {
        modes.push_back(s.value("mode", ""));
        ASSERT_EQ(s["frames"].size(), 3u);
        EXPECT_TRUE(fs::exists(s.value("output", ""))) << s.dump();
        if (s.value("mode", "") == "lossless") {
            EXPECT_EQ(s.value("max_abs_error", -1.0), 0.0);
        }
        if (s.value("mode", "") == "closed-loop") {
            EXPECT_LE(s.value("max_abs_error", 99.0), 4.0);
        }
    }
    EXPECT_EQ(modes, (std::vector<std::string>{"lossless", "open-loop", "closed-loop"}));
}

TEST_F(Demo, MissingDataFolderFails) {
    auto r = imgtool({"demo", "--data", path("nowhere"), "--out", path("out"), "--json"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr(path("nowhere"))) << r;
}

}  // namespace
}  // namespace imgtool::clitest

// With DATA/scenes/whitted.json the demo's extras also ray trace it.
namespace imgtool::clitest {
namespace {
TEST_F(Demo, ScenesFolderRendersTheWhittedScene) {
    fs::create_directories(path("data/scenes"));
    fs::copy_file(repo_path("data/scenes/whitted.json"), path("data/scenes/whitted.json"));
    auto r = imgtool({"demo", "--data", path("data"), "--out", path("out"), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const auto render = parse_json(r)["extras"]["render"];
    ASSERT_TRUE(render.is_object()) << r;
    const ImageInfo info = probe(render.value("output", ""));
    EXPECT_EQ(info.width, 320);
    EXPECT_EQ(info.height, 240);
}
}  // namespace
}  // namespace imgtool::clitest
