// End-to-end tests of `imgtool bench all` (the CSVs, summary.md, the plots, JSON mode, area
// selection, a failing area) and of --shard on the per-area benches. Kept fast: the quick mode
// on the two cheap areas (sim, seq), and tiny generated images for the shard.
#include <set>
#include <sstream>
#include <vector>

#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

// Well-formedness of an SVG document without an XML library (cli_test links none): every tag
// closed in order, one root element <svg>, attribute quotes balanced. Returns "" or the problem.
std::string xml_problem(const std::string& doc) {
    std::vector<std::string> open;
    std::size_t roots = 0, pos = 0;
    while ((pos = doc.find('<', pos)) != std::string::npos) {
        const std::size_t end = doc.find('>', pos);
        if (end == std::string::npos) return "unterminated tag at " + std::to_string(pos);
        const std::string tag = doc.substr(pos + 1, end - pos - 1);
        pos = end + 1;
        if (tag.empty()) return "empty tag";
        if (tag[0] == '?' || tag[0] == '!') continue;
        std::size_t quotes = 0;
        for (char c : tag) quotes += c == '"';
        if (quotes % 2) return "unbalanced quotes in <" + tag + ">";
        if (tag[0] == '/') {
            const std::string name = tag.substr(1);
            if (open.empty() || open.back() != name) return "</" + name + "> closes nothing open";
            open.pop_back();
            continue;
        }
        const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
        if (open.empty()) {
            ++roots;
            if (name != "svg") return "root element <" + name + ">";
        }
        if (tag.back() != '/') open.push_back(name);
    }
    if (!open.empty()) return "<" + open.back() + "> not closed";
    if (roots != 1) return std::to_string(roots) + " root elements";
    return "";
}

// The rows of summary.md's capability table (the first table) for an area.
std::vector<std::string> summary_rows(const std::string& summary, const std::string& area) {
    std::vector<std::string> rows;
    bool in_table = false;
    for (const std::string& line : lines_of(summary)) {
        if (line.rfind("| area | capability |", 0) == 0) in_table = true;
        if (in_table && line.empty()) break;
        if (in_table && line.rfind("| " + area + " | ", 0) == 0) rows.push_back(line);
    }
    return rows;
}

class BenchAll : public CliTest {};

TEST_F(BenchAll, QuickSimAndSeqWriteCsvsSummaryAndPlot) {
    const std::string out = path("bench");
    auto r = imgtool({"bench", "all", "--quick", "--areas", "sim,seq", "--out", out, "--data", repo_path("data")});
    ASSERT_EQ(r.exit_code, 0) << r;
    // One CSV per area: a header and one row per record (sim: 3 integrators x 5 steps; seq: 3
    // modes and the context coder's two lossless rows, and FFV1 when built with libavcodec, x
    // encode/decode).
    const auto sim = lines_of(read_bytes(out + "/sim.csv"));
    ASSERT_EQ(sim.size(), 16u) << read_bytes(out + "/sim.csv");
    EXPECT_THAT(sim[0], HasSubstr("spring_err_m"));
    const auto seq = lines_of(read_bytes(out + "/seq.csv"));
#if IMGTOOL_HAVE_AVCODEC
    ASSERT_EQ(seq.size(), 13u) << read_bytes(out + "/seq.csv");
#else
    ASSERT_EQ(seq.size(), 11u) << read_bytes(out + "/seq.csv");
#endif
    EXPECT_THAT(seq[0], HasSubstr("max_abs_error"));

    // summary.md: one table row per capability, the run line, the areas' times.
    const std::string summary = read_bytes(out + "/summary.md");
    EXPECT_THAT(summary, HasSubstr("| area | capability | ours | reference | ratio | figures |"));
    EXPECT_THAT(summary, HasSubstr("cores (std::thread::hardware_concurrency)"));
    EXPECT_THAT(summary, HasSubstr("mode --quick"));
    EXPECT_THAT(summary, HasSubstr("total run time"));
    std::set<std::string> capabilities;
    for (const std::string& row : summary_rows(summary, "sim")) {
        EXPECT_THAT(row, HasSubstr(" ns |")) << row;
        EXPECT_THAT(row, HasSubstr("spring error m")) << row;
        capabilities.insert(row.substr(0, row.find(" | ", 8)));
    }
    EXPECT_EQ(capabilities.size(), 15u) << summary;
    EXPECT_THAT(summary, HasSubstr("| sim | RK4 at dt=0.01 | "));
    EXPECT_THAT(summary, HasSubstr("| sim | explicit Euler at dt=0.1 | "));
    const auto seq_rows = summary_rows(summary, "seq");
    EXPECT_EQ(seq_rows.size(), 10u) << "5 variants (3 modes, 2 context-coder rows) x encode/decode\n" << summary;
    for (const std::string& row : seq_rows) EXPECT_THAT(row, HasSubstr(" MP/s |")) << row;

    // sim.svg: a well-formed SVG with a polyline per integrator and log axes; no plot of an area
    // that did not run.
    const std::string svg = read_bytes(out + "/sim.svg");
    EXPECT_EQ(xml_problem(svg), "") << svg.substr(0, 400);
    std::size_t polylines = 0;
    for (std::size_t p = 0; (p = svg.find("<polyline", p)) != std::string::npos; ++p) ++polylines;
    EXPECT_EQ(polylines, 3u);
    EXPECT_THAT(svg, HasSubstr("(log scale)"));
    EXPECT_THAT(svg, HasSubstr("rk4"));
    EXPECT_FALSE(fs::exists(out + "/rd.svg"));
    EXPECT_FALSE(fs::exists(out + "/io.csv"));

    // stdout: the table, then the files written.
    EXPECT_THAT(r.out, HasSubstr("| sim | RK4 at dt=0.01 | "));
    EXPECT_THAT(r.out, HasSubstr("wrote " + out + "/summary.md"));
    EXPECT_THAT(r.out, HasSubstr("wrote " + out + "/sim.svg"));
    EXPECT_THAT(leftover_temporaries(out), IsEmpty());
}

TEST_F(BenchAll, JsonHasAreasSummaryAndFiles) {
    const std::string out = path("bench");
    auto r = imgtool({"bench", "all", "--quick", "--areas", "sim", "--out", out, "--data", repo_path("data"), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const auto doc = parse_json(r);
    ASSERT_TRUE(doc.is_object()) << r;
    ASSERT_TRUE(doc["areas"].is_object());
    EXPECT_EQ(doc["areas"].size(), 1u);
    ASSERT_TRUE(doc["areas"]["sim"].is_array());
    EXPECT_EQ(doc["areas"]["sim"].size(), 15u);
    EXPECT_EQ(doc["areas"]["sim"][0].value("area", ""), "sim");
    ASSERT_TRUE(doc["summary"].is_array());
    EXPECT_EQ(doc["summary"].size(), 15u);
    for (const auto& row : doc["summary"]) {
        EXPECT_EQ(row.value("area", ""), "sim");
        EXPECT_EQ(row["ours"].value("unit", ""), "ns");
        EXPECT_GT(row["ours"].value("value", 0.0), 0.0);
        EXPECT_TRUE(row["figures"].contains("spring error m")) << row.dump();
    }
    std::set<std::string> files;
    for (const auto& f : doc["files"]) files.insert(f.get<std::string>());
    EXPECT_EQ(files, (std::set<std::string>{out + "/summary.md", out + "/sim.csv", out + "/sim.svg"}));
    for (const auto& f : files) EXPECT_TRUE(fs::exists(f)) << f;
    EXPECT_TRUE(doc["errors"].empty());
    EXPECT_TRUE(doc.value("quick", false));
    EXPECT_GT(doc["machine"].value("cores", 0), 0);
}

TEST_F(BenchAll, UnknownAreaIsAUsageErrorListingTheNames) {
    auto r = imgtool({"bench", "all", "--areas", "sim,bogus", "--out", path("bench")});
    EXPECT_EQ(r.exit_code, 2) << r;
    EXPECT_THAT(r.err, HasSubstr("bogus")) << r;
    for (const char* name : {"io", "color", "codec-lossless", "codec-lossy", "seq", "quantize", "render", "raster",
                             "sim", "startup"}) {
        EXPECT_THAT(r.err, HasSubstr(name)) << r;
    }
    EXPECT_EQ(r.out, "") << r;
    EXPECT_FALSE(fs::exists(path("bench"))) << "nothing written on a usage error";
    auto bad_shard = imgtool({"bench", "all", "--shard", "2/2", "--out", path("bench")});
    EXPECT_EQ(bad_shard.exit_code, 2) << bad_shard;
    EXPECT_THAT(bad_shard.err, HasSubstr("shard")) << bad_shard;
}

// A failing area (io: no images in --data) is reported; the others still run and write their
// files; the exit status is 1 and summary.md says what failed.
TEST_F(BenchAll, FailingAreaIsReportedAndTheOthersRun) {
    fs::create_directories(path("data"));
    const std::string out = path("bench");
    auto r = imgtool({"bench", "all", "--quick", "--areas", "io,sim", "--out", out, "--data", path("data")});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("area io failed")) << r;
    EXPECT_TRUE(fs::exists(out + "/sim.csv"));
    EXPECT_FALSE(fs::exists(out + "/io.csv"));
    const std::string summary = read_bytes(out + "/summary.md");
    EXPECT_THAT(summary, HasSubstr("| io | - | "));
    EXPECT_THAT(summary, HasSubstr("failed: "));
    EXPECT_THAT(summary, HasSubstr("| sim | RK4 at dt=0.01 | "));
    EXPECT_THAT(leftover_temporaries(out), IsEmpty());
}

// --shard I/N on a per-area bench: of two images (sorted by name), shard 0/2 measures the first
// and 1/2 the second.
TEST_F(BenchAll, ShardOfATwoImageCodecBenchGivesOneImagesRecords) {
    fs::create_directories(path("images"));
    write_test_png(path("images/a.png"), 48, 32, 3);
    write_test_png(path("images/b.png"), 40, 24, 3);
    for (int shard = 0; shard < 2; ++shard) {
        SCOPED_TRACE(shard);
        auto r = imgtool({"bench", "codec", "--lossless", path("images"), "--chains", "lossless", "--shard",
                          std::to_string(shard) + "/2", "--json"});
        ASSERT_EQ(r.exit_code, 0) << r;
        std::set<std::string> inputs;
        for (const std::string& line : r.out_lines()) {
            const auto j = nlohmann::json::parse(line);
            if (j.value("input", "").rfind("mean", 0) != 0) inputs.insert(j.value("input", ""));  // "mean", "mean photo"
        }
        EXPECT_EQ(inputs, std::set<std::string>{path(shard == 0 ? "images/a.png" : "images/b.png")}) << r;
    }
    auto bad = imgtool({"bench", "codec", path("images"), "--shard", "1/1"});
    EXPECT_EQ(bad.exit_code, 2) << bad;
}

// The lossless bench's --plot (also bench all's lossless.svg): well-formed, one row of an encode
// and a decode panel per kind of input.
TEST_F(BenchAll, LosslessPlotIsWellFormedWithTwoPanelsPerKind) {
    fs::create_directories(path("images"));
    fs::create_directories(path("synthetic"));
    write_test_png(path("images/a.png"), 40, 24, 3);
    write_test_png(path("synthetic/b.png"), 32, 16, 3);
    auto r = imgtool({"bench", "codec", "--lossless", path("images"), path("synthetic"), "--chains", "lossless,rle",
                      "--references", "png-6,qoi", "--plot", path("lossless.svg")});
    ASSERT_EQ(r.exit_code, 0) << r;
    const std::string svg = read_bytes(path("lossless.svg"));
    EXPECT_EQ(xml_problem(svg), "") << svg.substr(0, 400);
    std::size_t panels = 0;
    for (std::size_t p = 0; (p = svg.find("<g transform=\"translate(", p)) != std::string::npos; ++p) ++panels;
    EXPECT_EQ(panels, 4u) << "encode and decode, photographs and synthetic images";
    EXPECT_THAT(svg, HasSubstr("Lossless, photographs: size vs decode speed"));
    EXPECT_THAT(svg, HasSubstr("Lossless, synthetic images: size vs encode speed"));
    EXPECT_THAT(svg, HasSubstr("(log scale)"));
    EXPECT_THAT(svg, HasSubstr(">qoi<"));
    EXPECT_THAT(leftover_temporaries(scratch()), IsEmpty());
}

}  // namespace
}  // namespace imgtool::clitest
