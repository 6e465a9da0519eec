// End-to-end tests of `imgtool demo NAME` (the rasterizer's annotated demos, apps/raster_demos/)
// and `imgtool demo --list`, plus unit tests of the label font (apps/label_font.hpp) that draws
// their titles and captions.
//
// Every demo runs through the built binary into a scratch folder: exit 0, every file it reports
// exists with the reported size, PNGs decode at the reported size and are not uniform (an empty
// or black render fails), NAME.png is the panel; per demo: the false-colour mip-map tile shows at
// least three levels, the stencil buffer has both 0 and non-zero values, the SVG is well-formed
// XML (libxml2, as tests/render/raster/vector_output_test.cpp reads it) with polygons in it.
#include <libxml/parser.h>
#include <libxml/tree.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "apps/label_font.hpp"
#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

const std::vector<std::string> kNames = {"clipping", "shading", "perspective", "mipmap",
                                         "texenv",   "texgen",  "stencil",     "blend",
                                         "billboard", "accum",  "vector"};

// Mean and standard deviation of all samples (any type, as floats in [0, 1]).
std::pair<double, double> sample_stats(const Image& img) {
    double sum = 0, sum2 = 0;
    std::size_t n = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width() * img.channels(); ++x) {
            double v = 0;
            if (img.type() == SampleType::uint8) v = img.row_as<std::uint8_t>(y)[x] / 255.0;
            else if (img.type() == SampleType::uint16) v = img.row_as<std::uint16_t>(y)[x] / 65535.0;
            else v = img.row_as<float>(y)[x];
            sum += v;
            sum2 += v * v;
            ++n;
        }
    const double mean = sum / double(n);
    return {mean, std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean))};
}

// Colours (8-bit RGB) and how many pixels have each.
std::map<std::uint32_t, int> colour_histogram(const Image& img) {
    std::map<std::uint32_t, int> h;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const std::uint8_t* p = img.row_as<std::uint8_t>(y) + std::size_t(x) * std::size_t(img.channels());
            ++h[std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2]];
        }
    return h;
}

// Counts the <polygon> elements of a parsed document.
int count_polygons(xmlNode* n) {
    int count = 0;
    for (; n; n = n->next) {
        if (n->type == XML_ELEMENT_NODE && std::string(reinterpret_cast<const char*>(n->name)) == "polygon") ++count;
        count += count_polygons(n->children);
    }
    return count;
}

// ---------------------------------------------------------------------------------------------
// demo --list and usage errors

class RasterDemoList : public CliTest {};

TEST_F(RasterDemoList, ListsAllElevenDemosOneLineEach) {
    auto r = imgtool({"demo", "--list"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    const auto lines = r.out_lines();
    ASSERT_EQ(lines.size(), kNames.size()) << r;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        SCOPED_TRACE(lines[i]);
        EXPECT_EQ(lines[i].substr(0, lines[i].find(' ')), kNames[i]) << "in the registry's order";
        EXPECT_GT(lines[i].size(), kNames[i].size() + 20) << "a name and a one-line explanation";
    }
}

TEST_F(RasterDemoList, JsonListsNamesAndExplanations) {
    auto r = imgtool({"demo", "--list", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const nlohmann::json j = parse_json(r);
    ASSERT_TRUE(j.contains("demos") && j["demos"].is_array()) << r;
    std::vector<std::string> names;
    for (const auto& d : j["demos"]) {
        names.push_back(d.value("name", ""));
        EXPECT_FALSE(d.value("explanation", "").empty()) << d.dump();
    }
    EXPECT_EQ(names, kNames);
}

TEST_F(RasterDemoList, UnknownNameIsAUsageErrorNamingTheDemos) {
    const std::string out = path("demos");
    auto r = imgtool({"demo", "teapot", "--out", out});
    EXPECT_EQ(r.exit_code, 2) << "the usage error code of apps/cli.hpp" << r;
    EXPECT_EQ(r.out, "") << r;
    EXPECT_THAT(r.err, HasSubstr("teapot")) << r;
    for (const std::string& n : kNames) EXPECT_THAT(r.err, HasSubstr(n)) << r;
    EXPECT_FALSE(fs::exists(out)) << "nothing written";
}

TEST_F(RasterDemoList, HelpNamesTheDemos) {
    auto r = imgtool({"demo", "--help"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, HasSubstr("--list")) << r;
    for (const std::string& n : kNames) EXPECT_THAT(r.out, HasSubstr(n)) << r;
}

// ---------------------------------------------------------------------------------------------
// every demo through the CLI

class RasterDemoBase : public CliTest {
protected:
    // Runs `demo NAME --json` into scratch/demos and checks what every demo must do; returns
    // the files it reported (path → JSON entry).
    std::map<std::string, nlohmann::json> run_demo(const std::string& name) {
        const std::string out = path("demos");
        auto r = imgtool({"demo", name, "--out", out, "--data", repo_path("data"), "--json"});
        EXPECT_EQ(r.exit_code, 0) << r;
        const nlohmann::json j = parse_json(r);
        std::map<std::string, nlohmann::json> files;
        if (!j.contains("demos") || j["demos"].size() != 1) {
            ADD_FAILURE() << "one demo in the JSON\n" << r;
            return files;
        }
        const nlohmann::json& d = j["demos"][0];
        EXPECT_EQ(d.value("name", ""), name);
        EXPECT_GE(d.value("seconds", -1.0), 0.0);
        const fs::path dir = fs::path(out) / name;
        for (const auto& f : d["files"]) {
            const std::string p = f.value("path", "");
            SCOPED_TRACE(p);
            EXPECT_EQ(fs::path(p).parent_path(), dir) << "a named demo writes into OUT/NAME";
            if (!fs::exists(p)) {
                ADD_FAILURE() << "missing\n" << r;
                continue;
            }
            EXPECT_GT(fs::file_size(p), 0u);
            EXPECT_EQ(fs::file_size(p), f.value("bytes", std::uintmax_t{0}));
            EXPECT_FALSE(f.value("what", "").empty());
            files[fs::path(p).filename().string()] = f;
            if (fs::path(p).extension() == ".png") {
                auto img = read_image(p);
                if (!img.ok()) {
                    ADD_FAILURE() << img.error().describe();
                    continue;
                }
                EXPECT_EQ(img->width(), f.value("width", 0));
                EXPECT_EQ(img->height(), f.value("height", 0));
                const auto [mean, sd] = sample_stats(*img);
                EXPECT_GT(sd, 0.05) << "not uniform (mean " << mean << ")";
                EXPECT_GT(mean, 0.02) << "not black";
            }
        }
        EXPECT_TRUE(files.count(name + ".png")) << "the panel NAME.png\n" << r;
        EXPECT_THAT(leftover_temporaries(dir), IsEmpty()) << "atomic writes leave no temporaries";
        return files;
    }
};

class RasterDemo : public RasterDemoBase, public ::testing::WithParamInterface<std::string> {};

TEST_P(RasterDemo, RunsAndWritesItsFiles) {
    const std::string name = GetParam();
    const auto files = run_demo(name);
    // The panel: several 256-pixel tiles side by side, a title bar and captions.
    if (files.count(name + ".png")) {
        const auto& panel = files.at(name + ".png");
        EXPECT_GE(panel.value("width", 0), 3 * 256) << "at least three tiles across";
        EXPECT_GE(panel.value("height", 0), 256 + 40) << "a tile, a title bar and captions";
    }
}

INSTANTIATE_TEST_SUITE_P(Demos, RasterDemo, ::testing::ValuesIn(kNames),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

class RasterDemoFiles : public RasterDemoBase {};

TEST_F(RasterDemoFiles, MipmapFalseColourTileShowsSeveralLevels) {
    const auto files = run_demo("mipmap");
    ASSERT_TRUE(files.count("mipmap-levels.png"));
    auto img = read_image(path("demos/mipmap/mipmap-levels.png"));
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->width(), 256);
    EXPECT_EQ(img->height(), 256);
    // NEAREST_MIPMAP_NEAREST with REPLACE and no multisampling: every floor pixel is exactly one
    // level's colour, the rest the background — so at least 3 level colours plus the background
    // each cover a visible band (≥ 1 % of the tile).
    int large = 0;
    for (const auto& [colour, count] : colour_histogram(*img)) large += count >= 256 * 256 / 100;
    EXPECT_GE(large, 4) << "3 levels + background";
}

TEST_F(RasterDemoFiles, StencilBufferHasTheMirrorMask) {
    const auto files = run_demo("stencil");
    ASSERT_TRUE(files.count("stencil-buffer.png"));
    auto img = read_image(path("demos/stencil/stencil-buffer.png"));
    ASSERT_TRUE(img.ok());
    ASSERT_EQ(img->channels(), 1) << "grey";
    std::size_t zero = 0, nonzero = 0;
    for (int y = 0; y < img->height(); ++y)
        for (int x = 0; x < img->width(); ++x) (img->row_as<std::uint8_t>(y)[x] ? nonzero : zero)++;
    EXPECT_GT(zero, 1000u);
    EXPECT_GT(nonzero, 1000u);
}

TEST_F(RasterDemoFiles, VectorWritesWellFormedSvgBesideThePng) {
    const auto files = run_demo("vector");
    ASSERT_TRUE(files.count("drawing.svg"));
    ASSERT_TRUE(files.count("drawing.png"));
    ASSERT_TRUE(files.count("drawing.html"));
    const std::string svg = read_bytes(path("demos/vector/drawing.svg"));
    xmlDoc* doc = xmlReadMemory(svg.data(), int(svg.size()), "drawing.svg", nullptr, XML_PARSE_NONET);
    ASSERT_NE(doc, nullptr) << "well-formed XML";
    xmlNode* root = xmlDocGetRootElement(doc);
    ASSERT_NE(root, nullptr);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(root->name)), "svg");
    EXPECT_GE(count_polygons(root), 20) << "the drawing's triangles";
    xmlFreeDoc(doc);
    const std::string html = read_bytes(path("demos/vector/drawing.html"));
    EXPECT_THAT(html, HasSubstr("src=\"drawing.svg\""));
    EXPECT_THAT(html, HasSubstr("src=\"drawing.png\""));
    EXPECT_THAT(html, HasSubstr(std::to_string(svg.size()) + " bytes")) << "the SVG's size as a label";
    EXPECT_THAT(html, HasSubstr(std::to_string(fs::file_size(path("demos/vector/drawing.png"))) + " bytes"));
    auto png = read_image(path("demos/vector/drawing.png"));
    ASSERT_TRUE(png.ok());
    EXPECT_EQ(png->width(), 256);
    EXPECT_EQ(png->height(), 256);
}

TEST_F(RasterDemoFiles, TextOutputSaysWhatWasWritten) {
    auto r = imgtool({"demo", "shading", "--out", path("demos")});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, HasSubstr("shading (")) << r;
    EXPECT_THAT(r.out, HasSubstr("wrote " + path("demos/shading/shading.png"))) << r;
    EXPECT_THAT(r.out, HasSubstr(" bytes")) << r;
}

TEST_F(RasterDemoFiles, AllRunsEveryDemoIntoItsOwnFolder) {
    auto r = imgtool({"demo", "all", "--out", path("demos"), "--data", repo_path("data"), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const nlohmann::json j = parse_json(r);
    std::vector<std::string> names;
    for (const auto& d : j["demos"]) names.push_back(d.value("name", ""));
    EXPECT_EQ(names, kNames);
    for (const std::string& n : kNames) EXPECT_TRUE(fs::exists(path("demos/" + n + "/" + n + ".png"))) << n;
}

TEST_F(RasterDemoFiles, MissingSceneFolderFails) {
    auto r = imgtool({"demo", "billboard", "--out", path("demos"), "--data", path("nowhere")});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("billboards.json")) << r;
}

// ---------------------------------------------------------------------------------------------
// the label font, in-process

namespace font = cli::font;

Image grey_image(int w, int h, int channels, SampleType type, float v) {
    auto made = Image::create(w, h, channels, type, ColorSpace::linear_srgb);
    Image img = std::move(made).value();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w * channels; ++x) {
            if (type == SampleType::float32) img.row_as<float>(y)[x] = v;
            else img.row_as<std::uint8_t>(y)[x] = std::uint8_t(std::lround(v * 255));
        }
    return img;
}

TEST(LabelFont, SizesFollowTheFiveBySevenGrid) {
    EXPECT_EQ(font::text_width("A"), 5);
    EXPECT_EQ(font::text_width("AB"), 11);
    EXPECT_EQ(font::text_width("AB", 2), 22);
    EXPECT_EQ(font::text_height("AB"), 7);
    EXPECT_EQ(font::text_height("ag"), 9) << "a descender uses the line's blank rows";
    EXPECT_EQ(font::text_height("A\nB"), 16);
    EXPECT_EQ(font::text_width("long line\nab"), font::text_width("long line"));
    EXPECT_EQ(font::text_width(""), 0);
    EXPECT_EQ(font::text_height(""), 0);
}

TEST(LabelFont, EveryPrintableCharacterHasItsOwnGlyph) {
    std::set<std::array<std::uint8_t, 7>> shapes;
    for (int c = 33; c < 127; ++c) {
        const auto& g = font::glyph(char(c));
        EXPECT_NE(g, font::glyph(' ')) << char(c) << " is not blank";
        shapes.insert(g);
    }
    EXPECT_GE(shapes.size(), 93u) << "(at most a pair look alike)";
    EXPECT_EQ(font::printable("a\xC3\x97z"), "a?z") << "one '?' per UTF-8 character";
    EXPECT_EQ(font::printable("sRGB", true), "SRGB");
}

TEST(LabelFont, WrapsAtSpacesAndCutsLongWords) {
    EXPECT_EQ(font::wrap_text("the quick brown fox", 10), "the quick\nbrown fox");
    EXPECT_EQ(font::wrap_text("abcdefghijkl", 5), "abcde\nfghij\nkl");
    EXPECT_EQ(font::wrap_text("a\nb c", 10), "a\nb c");
}

TEST(LabelFont, ALabelChangesPixelsInsideItsBoxOnly) {
    for (SampleType type : {SampleType::float32, SampleType::uint8})
        for (int channels : {3, 4}) {
            SCOPED_TRACE(std::to_string(channels) + " channels, type " + std::to_string(int(type)));
            Image img = grey_image(80, 40, channels, type, 0.5f);
            const Image before = img.clone();
            font::LabelStyle style;
            style.scale = 2;
            style.color = {1, 0.2f, 0.1f, 1};
            ASSERT_TRUE(font::draw_label(img.view(), 10, 8, "Hi!", style));
            const font::LabelRect box = font::label_rect(10, 8, "Hi!", style);
            EXPECT_EQ(box.x, 8);
            EXPECT_EQ(box.width, font::text_width("Hi!", 2) + 4);
            int changed_inside = 0, changed_outside = 0, ink = 0;
            for (int y = 0; y < img.height(); ++y)
                for (int x = 0; x < img.width(); ++x) {
                    const std::size_t off = std::size_t(y) * img.stride_bytes() + std::size_t(x) * img.pixel_bytes();
                    const bool changed = !std::equal(img.data() + off, img.data() + off + img.pixel_bytes(), before.data() + off);
                    const bool inside = x >= box.x && x < box.x + box.width && y >= box.y && y < box.y + box.height;
                    (inside ? changed_inside : changed_outside) += changed;
                    const float red = type == SampleType::float32 ? img.row_as<float>(y)[x * channels]
                                                                  : img.row_as<std::uint8_t>(y)[x * channels] / 255.0f;
                    ink += red > 0.99f;
                }
            EXPECT_EQ(changed_outside, 0);
            EXPECT_EQ(changed_inside, box.width * box.height) << "the box darkens all of it";
            EXPECT_GT(ink, 40) << "glyph pixels in the text colour";
        }
}

TEST(LabelFont, WithoutABoxOnlyGlyphPixelsChangeAndClippingIsSafe) {
    Image img = grey_image(20, 12, 3, SampleType::float32, 0.0f);
    font::LabelStyle style;
    style.box = false;
    EXPECT_TRUE(font::draw_label(img.view(), -3, 6, "XYZ", style));  // partly outside: clipped
    int lit = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) lit += img.row_as<float>(y)[3 * x] > 0.5f;
    EXPECT_GT(lit, 10);
    EXPECT_LT(lit, 20 * 12 / 2);
    Image grey = grey_image(8, 8, 1, SampleType::uint8, 0.5f);
    EXPECT_FALSE(font::draw_label(grey.view(), 0, 0, "A", style)) << "grey images are not drawn into";
}

}  // namespace
}  // namespace imgtool::clitest
