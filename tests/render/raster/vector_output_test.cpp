// Vector output (render/raster/vector_output.hpp, painter.hpp): the SVG parsed back by libxml2
// (well-formed, one <polygon> per triangle drawn, coordinates inside the viewBox, colours
// sRGB), the painter's order checked against an independent depth buffer at every pixel centre
// (two overlapping triangles, a depth sort that gets it wrong, interpenetration, the cyclic
// overlap of three triangles — and the same checker failing on the plain sort), wire edges,
// the EPS structure and Ghostscript's rendering of it, and a shipped scene end to end.
#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <libxml/tree.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "color/core/image_io.hpp"
#include "color/transfer.hpp"
#include "render/raster/context.hpp"
#include "render/raster/scene_renderer.hpp"
#include "render/raster/vector_output.hpp"
#include "render/scene/scene_json.hpp"

namespace imgtool::render::raster {
namespace {

FeedbackPrimitive tri(Vec3f a, Vec3f b, Vec3f c, Vec3f rgb) {
    FeedbackPrimitive f;
    f.window = {a, b, c};
    f.color = {Vec4f{rgb.x, rgb.y, rgb.z, 1}, Vec4f{rgb.x, rgb.y, rgb.z, 1}, Vec4f{rgb.x, rgb.y, rgb.z, 1}};
    return f;
}

// ---------------------------------------------------------------- SVG read back (libxml2)
struct SvgPolygon {
    std::vector<std::pair<double, double>> points;
    std::string fill, stroke;
};
struct ParsedSvg {
    std::string error;  // empty: well-formed SVG
    double view[4] = {0, 0, 0, 0};
    std::vector<SvgPolygon> polygons;
    int lines = 0, rects = 0;
};

std::string attr(xmlNode* n, const char* name) {
    xmlChar* v = xmlGetProp(n, reinterpret_cast<const xmlChar*>(name));
    if (!v) return {};
    std::string s(reinterpret_cast<const char*>(v));
    xmlFree(v);
    return s;
}

void walk(xmlNode* n, ParsedSvg& out) {
    for (; n; n = n->next) {
        if (n->type != XML_ELEMENT_NODE) continue;
        const std::string name(reinterpret_cast<const char*>(n->name));
        if (name == "polygon") {
            SvgPolygon p;
            std::string pts = attr(n, "points");
            std::replace(pts.begin(), pts.end(), ',', ' ');
            std::istringstream in(pts);
            double x, y;
            while (in >> x >> y) p.points.emplace_back(x, y);
            p.fill = attr(n, "fill");
            p.stroke = attr(n, "stroke");
            out.polygons.push_back(p);
        } else if (name == "line") {
            ++out.lines;
        } else if (name == "rect") {
            ++out.rects;
        }
        walk(n->children, out);
    }
}

ParsedSvg parse_svg(const std::string& text) {
    ParsedSvg out;
    xmlDoc* doc = xmlReadMemory(text.data(), int(text.size()), "out.svg", nullptr,
                                XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    if (!doc) {
        out.error = "not well-formed XML";
        return out;
    }
    xmlNode* root = xmlDocGetRootElement(doc);
    if (!root || std::string(reinterpret_cast<const char*>(root->name)) != "svg" || !root->ns ||
        std::string(reinterpret_cast<const char*>(root->ns->href)) != "http://www.w3.org/2000/svg") {
        out.error = "the root is not an SVG <svg> element";
    } else {
        std::istringstream vb(attr(root, "viewBox"));
        if (!(vb >> out.view[0] >> out.view[1] >> out.view[2] >> out.view[3])) out.error = "no viewBox";
        walk(root->children, out);
    }
    xmlFreeDoc(doc);
    return out;
}

// ---------------------------------------------------------------- the depth-buffer oracle
// Which triangle each pixel centre shows: the nearest by interpolated window z (what GL's LESS
// depth test keeps), and what painting a list in order leaves (the last one covering it).
struct Bary {
    bool inside = false;
    double z = 0;
};
Bary at(const std::array<WindowPoint, 3>& v, double x, double y) {
    const double d = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y);
    if (d == 0) return {};
    const double l1 = ((x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (y - v[0].y)) / d;
    const double l2 = ((v[1].x - v[0].x) * (y - v[0].y) - (x - v[0].x) * (v[1].y - v[0].y)) / d;
    const double l0 = 1 - l1 - l2, e = -1e-9;
    if (l0 < e || l1 < e || l2 < e) return {};
    return {true, l0 * v[0].z + l1 * v[1].z + l2 * v[2].z};
}
std::array<WindowPoint, 3> points(const FeedbackPrimitive& f) {
    std::array<WindowPoint, 3> v;
    for (int k = 0; k < 3; ++k) v[k] = {f.window[k].x, f.window[k].y, f.window[k].z};
    return v;
}

std::vector<long> depth_buffer_ids(const std::vector<FeedbackPrimitive>& prims, int w, int h) {
    std::vector<long> id(std::size_t(w) * h, -1);
    std::vector<double> depth(id.size(), INFINITY);
    for (std::size_t i = 0; i < prims.size(); ++i) {
        const auto v = points(prims[i]);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const Bary b = at(v, x + 0.5, y + 0.5);
                if (b.inside && b.z < depth[std::size_t(y) * w + x]) {
                    depth[std::size_t(y) * w + x] = b.z;
                    id[std::size_t(y) * w + x] = long(i);
                }
            }
    }
    return id;
}

std::vector<long> painted_ids(const std::vector<PaintTriangle>& order, int w, int h) {
    std::vector<long> id(std::size_t(w) * h, -1);
    for (const PaintTriangle& t : order) {
        const double x0 = std::min({t.window[0].x, t.window[1].x, t.window[2].x});
        const double x1 = std::max({t.window[0].x, t.window[1].x, t.window[2].x});
        const double y0 = std::min({t.window[0].y, t.window[1].y, t.window[2].y});
        const double y1 = std::max({t.window[0].y, t.window[1].y, t.window[2].y});
        for (int y = std::max(0, int(y0) - 1); y < std::min(h, int(y1) + 2); ++y)
            for (int x = std::max(0, int(x0) - 1); x < std::min(w, int(x1) + 2); ++x)
                if (at(t.window, x + 0.5, y + 0.5).inside) id[std::size_t(y) * w + x] = long(t.source);
    }
    return id;
}

std::size_t mismatches(const std::vector<long>& a, const std::vector<long>& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
    return n;
}

// The plain depth sort (farthest max z first) without Newell's tests: what the checker must
// catch.
std::vector<PaintTriangle> plain_sort(const std::vector<FeedbackPrimitive>& prims) {
    std::vector<PaintTriangle> out;
    for (std::size_t i = 0; i < prims.size(); ++i) out.push_back({points(prims[i]), {}, i});
    auto maxz = [](const PaintTriangle& t) { return std::max({t.window[0].z, t.window[1].z, t.window[2].z}); };
    std::stable_sort(out.begin(), out.end(), [&](const auto& a, const auto& b) { return maxz(a) > maxz(b); });
    return out;
}

// Three sticks along the sides of a triangle, each over the next at one corner and under the
// previous at the other: the classic cyclic overlap no depth order can draw. Stick i runs from
// corner i (depth 0.7, far) to corner i+1 (depth 0.3, near) and beyond, z affine along it.
std::vector<FeedbackPrimitive> three_sticks() {
    std::vector<FeedbackPrimitive> prims;
    const Vec3f colors[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double cx[3], cy[3];
    for (int i = 0; i < 3; ++i) {
        const double a = (90 + 120 * i) * std::numbers::pi / 180;
        cx[i] = 80.3 + 35 * std::cos(a);
        cy[i] = 80.1 + 35 * std::sin(a);
    }
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        const double len = std::hypot(cx[j] - cx[i], cy[j] - cy[i]);
        const double dx = (cx[j] - cx[i]) / len, dy = (cy[j] - cy[i]) / len;
        auto z = [&](double s) { return float(0.7 - 0.4 * s / len); };
        const double s0 = -12, s1 = len + 25, half = 12;
        prims.push_back(tri({float(cx[i] + s0 * dx - half * dy), float(cy[i] + s0 * dy + half * dx), z(s0)},
                            {float(cx[i] + s0 * dx + half * dy), float(cy[i] + s0 * dy - half * dx), z(s0)},
                            {float(cx[i] + s1 * dx), float(cy[i] + s1 * dy), z(s1)}, colors[i]));
    }
    return prims;
}

VectorOptions fill_options(int w, int h) {
    VectorOptions o;
    o.width_px = w;
    o.height_px = h;
    return o;
}

std::string hex(Vec3f linear) {
    char buf[8];
    auto c = [](float v) { return int(std::lround(color::srgb_encode_clamped(v) * 255)); };
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c(linear.x), c(linear.y), c(linear.z));
    return buf;
}

// "#abc" → "#aabbcc" (SVG's short colour form).
std::string long_hex(const std::string& c) {
    if (c.size() != 4) return c;
    return std::string("#") + c[1] + c[1] + c[2] + c[2] + c[3] + c[3];
}

// ---------------------------------------------------------------- SVG
TEST(VectorSvg, WellFormedWithOnePolygonPerTriangleInsideTheViewBox) {
    std::vector<FeedbackPrimitive> prims;
    for (int i = 0; i < 5; ++i) {
        const float x = 10.0f + 30 * i;
        prims.push_back(tri({x, 10, 0.5f}, {x + 20, 10, 0.5f}, {x + 10, 40.126f, 0.5f}, {0.2f * i, 0.5f, 0.04f}));
    }
    FeedbackPrimitive line;
    line.kind = FeedbackPrimitive::Kind::line;
    line.window = {Vec3f{0, 50, 0}, Vec3f{160, 55, 0}, Vec3f{}};
    FeedbackPrimitive point;
    point.kind = FeedbackPrimitive::Kind::point;
    point.window = {Vec3f{80, 70, 0}, Vec3f{}, Vec3f{}};
    prims.push_back(line);
    prims.push_back(point);
    VectorOptions o = fill_options(160, 80);
    o.background_linear = Vec3f{0, 0, 0};
    o.title = "five <triangles> & a line";
    auto doc = write_svg(prims, o);
    ASSERT_TRUE(doc) << doc.error().message;
    EXPECT_EQ(doc->stats.polygons, 5u);
    EXPECT_EQ(doc->stats.lines, 1u);
    EXPECT_EQ(doc->stats.points, 1u);
    const ParsedSvg svg = parse_svg(doc->text);
    ASSERT_EQ(svg.error, "") << doc->text;
    EXPECT_EQ(svg.view[2], 160);
    EXPECT_EQ(svg.view[3], 80);
    ASSERT_EQ(svg.polygons.size(), 5u);
    EXPECT_EQ(svg.lines, 1);
    EXPECT_EQ(svg.rects, 2);  // the background and the point
    for (std::size_t i = 0; i < svg.polygons.size(); ++i) {
        const SvgPolygon& p = svg.polygons[i];
        ASSERT_EQ(p.points.size(), 3u);
        for (auto [x, y] : p.points) {
            EXPECT_GE(x, 0);
            EXPECT_LE(x, 160);
            EXPECT_GE(y, 0);
            EXPECT_LE(y, 80);
        }
        // y flipped (window y up, SVG y down); 2 decimals, trailing zeros dropped.
        EXPECT_DOUBLE_EQ(p.points[2].second, 39.87);
        EXPECT_EQ(long_hex(p.fill), hex({0.2f * float(i), 0.5f, 0.04f}));
        EXPECT_EQ(p.fill, p.stroke);  // the hairline hides the seams in the fill's colour
    }
    EXPECT_EQ(svg.polygons[0].fill, "#00bc38");  // linear (0, 0.5, 0.04) → sRGB 8-bit (0, 188, 56)
    EXPECT_NE(doc->text.find("points=\"10,70 30,70 20,39.87\""), std::string::npos) << doc->text;
    EXPECT_NE(doc->text.find("&lt;triangles&gt; &amp;"), std::string::npos);
}

TEST(VectorSvg, TheCheckerRejectsMalformedSvg) {
    auto doc = write_svg({}, fill_options(10, 10));
    ASSERT_TRUE(doc);
    EXPECT_EQ(parse_svg(doc->text).error, "");
    EXPECT_NE(parse_svg(doc->text.substr(0, doc->text.size() - 4)).error, "");  // unclosed <svg>
    EXPECT_NE(parse_svg("<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=0 0 1 1></svg>").error, "");
    EXPECT_NE(parse_svg("<svg viewBox=\"0 0 1 1\"></svg>").error, "");  // not in the SVG namespace
}

// ---------------------------------------------------------------- painter's order
TEST(VectorPainter, TwoOverlappingTrianglesFarOneFirst) {
    // Submitted near first: submission order would paint the far one over it.
    const std::vector<FeedbackPrimitive> prims = {
        tri({10, 10, 0.2f}, {60, 12, 0.2f}, {30, 50, 0.2f}, {1, 0, 0}),
        tri({25, 5, 0.6f}, {75, 30, 0.6f}, {40, 55, 0.6f}, {0, 0, 1}),
    };
    const PainterResult r = painter_order(prims);
    ASSERT_EQ(r.triangles.size(), 2u);
    EXPECT_EQ(r.triangles[0].source, 1u);
    EXPECT_EQ(r.triangles[1].source, 0u);
    EXPECT_EQ(r.stats.overlapping_pairs, 1u);
    EXPECT_EQ(mismatches(painted_ids(r.triangles, 80, 60), depth_buffer_ids(prims, 80, 60)), 0u);
    // Read back from the SVG: the far (blue) polygon comes first in document order.
    auto doc = write_svg(prims, fill_options(80, 60));
    ASSERT_TRUE(doc);
    const ParsedSvg svg = parse_svg(doc->text);
    ASSERT_EQ(svg.polygons.size(), 2u);
    EXPECT_EQ(svg.polygons[0].fill, "#00f");
    EXPECT_EQ(svg.polygons[1].fill, "#f00");
}

TEST(VectorPainter, NewellsTestsFixWhatTheDepthSortGetsWrong) {
    // A long tilted triangle (a floor: near at the bottom, far at the top) and a small upright
    // one standing behind its near end: the floor's farthest point is farther than the small
    // triangle, so the sort paints the floor first — and the small one wrongly over it.
    const std::vector<FeedbackPrimitive> prims = {
        tri({5, 5, 0.1f}, {95, 5, 0.1f}, {50, 95, 0.9f}, {0.5f, 0.5f, 0.5f}),
        tri({40, 10, 0.3f}, {60, 10, 0.3f}, {50, 25, 0.3f}, {1, 1, 0}),
    };
    const PainterResult r = painter_order(prims);
    ASSERT_EQ(r.triangles.size(), 2u);
    EXPECT_EQ(r.triangles[0].source, 1u);  // the small one first: the floor covers it
    EXPECT_EQ(r.stats.depth_sort_wrong, 1u);
    const auto truth = depth_buffer_ids(prims, 100, 100);
    EXPECT_EQ(mismatches(painted_ids(r.triangles, 100, 100), truth), 0u);
    EXPECT_GT(mismatches(painted_ids(plain_sort(prims), 100, 100), truth), 100u);  // the checker can fail
}

TEST(VectorPainter, InterpenetratingTrianglesAreSplitAlongTheirIntersection) {
    // Two triangles crossing in depth: each is in front on one side of x = 50.
    const std::vector<FeedbackPrimitive> prims = {
        tri({10, 10, 0.2f}, {90, 10, 0.8f}, {50, 90, 0.5f}, {1, 0, 0}),
        tri({10, 20, 0.8f}, {90, 20, 0.2f}, {50, 85, 0.5f}, {0, 1, 0}),
    };
    const PainterResult r = painter_order(prims);
    EXPECT_GE(r.stats.split_intersecting, 1u);
    EXPECT_EQ(r.stats.unresolved_pairs, 0u);
    EXPECT_GT(r.triangles.size(), 2u);
    const auto truth = depth_buffer_ids(prims, 100, 100);
    // Pixel centres on the intersection line (x = 50) are ties: either triangle is right there.
    EXPECT_LE(mismatches(painted_ids(r.triangles, 100, 100), truth), 2u);
    EXPECT_GT(mismatches(painted_ids(plain_sort(prims), 100, 100), truth), 100u);
}

TEST(VectorPainter, CyclicOverlapOfThreeTrianglesIsSplit) {
    const std::vector<FeedbackPrimitive> prims = three_sticks();
    const auto truth = depth_buffer_ids(prims, 160, 160);
    // Every stick is seen somewhere over another (the overlap really is cyclic).
    for (long id : {0L, 1L, 2L}) EXPECT_NE(std::count(truth.begin(), truth.end(), id), 0);
    EXPECT_GT(mismatches(painted_ids(plain_sort(prims), 160, 160), truth), 10u);

    const PainterResult r = painter_order(prims);
    EXPECT_GE(r.stats.cycles, 1u);
    EXPECT_GE(r.stats.split_cyclic, 1u);
    EXPECT_EQ(r.stats.split_intersecting, 0u);  // no two sticks intersect
    EXPECT_EQ(r.stats.unresolved_pairs, 0u);
    EXPECT_GE(r.stats.overlapping_pairs, 3u);
    EXPECT_EQ(mismatches(painted_ids(r.triangles, 160, 160), truth), 0u);

    // Without splits the failure is counted, and the checker sees it.
    PainterOptions no_splits;
    no_splits.max_splits = 0;
    const PainterResult bad = painter_order(prims, no_splits);
    EXPECT_EQ(bad.triangles.size(), 3u);
    EXPECT_GE(bad.stats.cycles, 1u);
    EXPECT_EQ(bad.stats.unresolved_pairs, 1u);
    EXPECT_GT(mismatches(painted_ids(bad.triangles, 160, 160), truth), 10u);

    // The SVG holds the pieces: one polygon per triangle drawn.
    auto doc = write_svg(prims, fill_options(160, 160));
    ASSERT_TRUE(doc);
    const ParsedSvg svg = parse_svg(doc->text);
    ASSERT_EQ(svg.error, "");
    EXPECT_EQ(svg.polygons.size(), r.triangles.size());
    EXPECT_EQ(doc->stats.polygons, r.triangles.size());
}

TEST(VectorPainter, RandomInterpenetratingSoupsAgreeWithADepthBuffer) {
    // Large random triangles at random tilts: many intersections and cycles. Where the two
    // nearest surfaces at a pixel centre are further apart than 1e-4 in depth, the painted
    // triangle must be the depth buffer's.
    std::mt19937 rng(14);
    std::uniform_real_distribution<float> xy(0, 64), depth(0.05f, 0.95f);
    std::size_t splits = 0, cycles = 0;
    for (int trial = 0; trial < 40; ++trial) {
        std::vector<FeedbackPrimitive> prims;
        for (int i = 0; i < 24; ++i)
            prims.push_back(tri({xy(rng), xy(rng), depth(rng)}, {xy(rng), xy(rng), depth(rng)},
                                {xy(rng), xy(rng), depth(rng)}, {0.5f, 0.5f, 0.5f}));
        const PainterResult r = painter_order(prims);
        EXPECT_EQ(r.stats.unresolved_pairs, 0u) << "trial " << trial;
        splits += r.stats.split_intersecting + r.stats.split_cyclic;
        cycles += r.stats.cycles;
        const auto painted = painted_ids(r.triangles, 64, 64);
        std::size_t wrong = 0;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                double z0 = INFINITY, z1 = INFINITY;
                long id = -1;
                for (std::size_t i = 0; i < prims.size(); ++i) {
                    const Bary b = at(points(prims[i]), x + 0.5, y + 0.5);
                    if (!b.inside) continue;
                    if (b.z < z0) z1 = z0, z0 = b.z, id = long(i);
                    else z1 = std::min(z1, b.z);
                }
                if (z1 - z0 > 1e-4) wrong += painted[std::size_t(y) * 64 + x] != id;
            }
        EXPECT_EQ(wrong, 0u) << "trial " << trial;
    }
    EXPECT_GT(splits, 400u);  // the soups do exercise the splits
    std::printf("random soups: %zu splits, %zu cycles\n", splits, cycles);
}

// ---------------------------------------------------------------- wire
TEST(VectorWire, FlaggedEdgesOnceNoFill) {
    // Through the context: a quad (its diagonal is not an edge of the polygon) and two
    // triangles sharing an edge (written once).
    Context gl(100, 50);
    gl.viewport(0, 0, 100, 50);
    gl.matrix_mode(MatrixMode::projection);
    gl.load_identity();
    gl.ortho(0, 100, 0, 50, -1, 1);
    gl.matrix_mode(MatrixMode::modelview);
    gl.load_identity();
    std::vector<FeedbackPrimitive> prims;
    gl.feedback(&prims);
    gl.color(1, 1, 1);
    gl.begin(Primitive::quads);
    gl.vertex(5, 5, 0); gl.vertex(40, 5, 0); gl.vertex(40, 40, 0); gl.vertex(5, 40, 0);
    gl.end();
    gl.begin(Primitive::triangles);
    gl.vertex(50, 5, 0); gl.vertex(90, 5, 0); gl.vertex(70, 40, 0);
    gl.vertex(90, 5, 0); gl.vertex(95, 40, 0); gl.vertex(70, 40, 0);
    gl.end();
    gl.feedback(nullptr);
    ASSERT_EQ(prims.size(), 4u);
    VectorOptions o = fill_options(100, 50);
    o.style = VectorStyle::wire;
    auto doc = write_svg(prims, o);
    ASSERT_TRUE(doc);
    const ParsedSvg svg = parse_svg(doc->text);
    ASSERT_EQ(svg.error, "");
    EXPECT_EQ(svg.polygons.size(), 0u);
    EXPECT_EQ(svg.lines, 4 + 5);
    EXPECT_EQ(doc->stats.lines, 9u);
    EXPECT_NE(doc->text.find("fill=\"none\""), std::string::npos);
}

// ---------------------------------------------------------------- EPS
std::string tmp_path(const std::string& name) {
    std::filesystem::create_directories(IMGTOOL_TEST_TMP "/vector");
    return std::string(IMGTOOL_TEST_TMP "/vector/") + name;
}

TEST(VectorEps, StructureAndGhostscriptShowsTheFillsInPaintersOrder) {
    const Vec3f red{0.8f, 0.05f, 0.05f}, green{0.1f, 0.6f, 0.1f}, blue{0.05f, 0.1f, 0.9f}, grey{0.18f, 0.18f, 0.18f};
    const std::vector<FeedbackPrimitive> prims = {
        tri({10, 10, 0.5f}, {50, 10, 0.5f}, {30, 50, 0.5f}, red),
        tri({70, 10, 0.5f}, {110, 10, 0.5f}, {90, 50, 0.5f}, green),
        tri({130, 60, 0.2f}, {150, 60, 0.2f}, {140, 80, 0.2f}, blue),   // near, submitted first
        tri({110, 55, 0.7f}, {155, 55, 0.7f}, {135, 90, 0.7f}, grey),   // far, over it by submission
    };
    VectorOptions o = fill_options(160, 100);
    o.background_linear = Vec3f{1, 1, 1};
    auto doc = write_eps(prims, o);
    ASSERT_TRUE(doc) << doc.error().message;
    EXPECT_EQ(doc->text.rfind("%!PS-Adobe-3.0 EPSF-3.0\n", 0), 0u);
    EXPECT_NE(doc->text.find("\n%%BoundingBox: 0 0 160 100\n"), std::string::npos);
    EXPECT_NE(doc->text.find("\n%%EOF\n"), std::string::npos);
    EXPECT_EQ(doc->stats.polygons, 4u);
    // PostScript's y axis points up like the window's: coordinates are written unchanged.
    EXPECT_NE(doc->text.find("10 10 50 10 30 50 T"), std::string::npos) << doc->text;

    if (std::system("command -v gs >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "Ghostscript (gs) is not installed: the EPS is not rendered (scripts/deps.sh installs it)";
    const std::string eps = tmp_path("fills.eps"), png = tmp_path("fills.png");
    std::ofstream(eps, std::ios::binary) << doc->text;
    std::filesystem::remove(png);
    const std::string cmd = "gs -q -dSAFER -dBATCH -dNOPAUSE -dEPSCrop -sDEVICE=png16m -r72 -sOutputFile=" + png +
                            " " + eps + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    auto img = read_image(png);
    ASSERT_TRUE(img) << img.error().message;
    ASSERT_EQ(img->width(), 160);
    ASSERT_EQ(img->height(), 100);
    auto expect_color = [&](double x, double y, Vec3f linear, const char* what) {
        const int row = 100 - 1 - int(y), col = int(x);  // PNG rows top-down, window y up
        const std::uint8_t* p = img->view().row_as<std::uint8_t>(row) + col * img->channels();
        for (int c = 0; c < 3; ++c) {
            const double v = c == 0 ? linear.x : c == 1 ? linear.y : linear.z;
            EXPECT_NEAR(p[c], std::lround(color::srgb_encode_clamped(v) * 255), 2) << what << " channel " << c;
        }
    };
    expect_color(30, 23, red, "red centre");
    expect_color(90, 23, green, "green centre");
    expect_color(140, 66, blue, "the near triangle, over the far one");
    expect_color(120, 60, grey, "the far triangle beside it");
    expect_color(5, 95, {1, 1, 1}, "background");
}

// ---------------------------------------------------------------- a shipped scene
TEST(VectorScene, WhittedInFeedbackModeAgreesWithADepthBuffer) {
    auto desc = load_scene(std::string(IMGTOOL_SOURCE_DIR) + "/data/scenes/whitted.json");
    ASSERT_TRUE(desc);
    auto scene = scene_at_frame(*desc, 0);
    ASSERT_TRUE(scene);
    std::vector<FeedbackPrimitive> prims;
    SceneRasterOptions so;
    so.width = 96;
    so.height = 72;
    so.feedback = &prims;
    auto rr = render_scene_raster(*scene, so);
    ASSERT_TRUE(rr) << rr.error().message;
    EXPECT_TRUE(rr->rgb.empty());
    ASSERT_GT(prims.size(), 100u);
    for (const FeedbackPrimitive& f : prims) ASSERT_EQ(f.kind, FeedbackPrimitive::Kind::triangle);

    const PainterResult r = painter_order(prims);
    EXPECT_EQ(r.stats.unresolved_pairs, 0u);
    const auto truth = depth_buffer_ids(prims, 96, 72);
    const std::size_t wrong = mismatches(painted_ids(r.triangles, 96, 72), truth);
    // Different ids at a pixel centre are right only where the two are at the same depth (a
    // shared edge, a silhouette grazing a centre); well under 1% of the 6912 pixels.
    EXPECT_LE(wrong, 30u) << "painter vs depth buffer";

    auto svg = write_svg(prims, fill_options(96, 72));
    ASSERT_TRUE(svg);
    const ParsedSvg parsed = parse_svg(svg->text);
    ASSERT_EQ(parsed.error, "");
    EXPECT_EQ(parsed.polygons.size(), svg->stats.polygons);
    EXPECT_EQ(svg->stats.polygons, r.triangles.size());
}

// ---------------------------------------------------------------- names and errors
TEST(VectorOutput, NamesAndErrors) {
    EXPECT_EQ(vector_format_for_path("a/b.SVG"), VectorFormat::svg);
    EXPECT_EQ(vector_format_for_path("x.eps"), VectorFormat::eps);
    EXPECT_EQ(vector_format_for_path("x.png"), std::nullopt);
    EXPECT_EQ(vector_format_for_path("svg"), std::nullopt);
    EXPECT_EQ(parse_vector_style("wire"), VectorStyle::wire);
    EXPECT_EQ(parse_vector_style("fill"), VectorStyle::fill);
    EXPECT_EQ(parse_vector_style("solid"), std::nullopt);
    EXPECT_FALSE(write_svg({}, fill_options(0, 10)));
    EXPECT_FALSE(write_eps({}, fill_options(10, -1)));
    VectorOptions o = fill_options(10, 10);
    o.decimals = 9;
    EXPECT_FALSE(write_svg({}, o));
}

}  // namespace
}  // namespace imgtool::render::raster
