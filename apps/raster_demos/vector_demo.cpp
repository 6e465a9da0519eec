// Vector output as a picture: the same drawing as PNG (pixels) and as SVG (polygons in painter's
// order), their sizes, the plain depth sort's failure and a zoom of both.
#include <algorithm>
#include <cmath>

#include "apps/raster_demos/demo_util.hpp"
#include "apps/raster_demos/raster_demos.hpp"
#include "render/raster/painter.hpp"
#include "render/raster/vector_output.hpp"

namespace imgtool::cli::demos {
namespace {

void clear(rr::Context& gl, float r, float g, float b) {
    gl.clear_color(r, g, b, 1);
    gl.clear(rr::color_buffer_bit | rr::depth_buffer_bit);
}

// ================================================================ vector
// Feedback mode (§5.3) gives the clipped, projected, lit triangles instead of pixels;
// render/raster/vector_output.hpp writes them as SVG in painter's order (Newell's algorithm,
// render/raster/painter.hpp). The course's contrast of vector and raster images: the PNG has
// pixels, the SVG polygons — sharp at any zoom, but flat colours and a size that grows with
// the number of triangles, not of pixels.

void vector_scene(rr::Context& gl) {
    static const Mesh ball = sphere_mesh(12, 8, 0.8f);
    static const Mesh cube = box_mesh({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f});
    static const Mesh ground = grid_mesh(1, 1, 2.2f, -0.8f, 1);
    look(gl, 40, {0.6, 1.6, 5}, {0, 0, 0});
    gl.enable(rr::Capability::depth_test);
    gl.enable(rr::Capability::cull_face);
    white_light(gl, {-0.4f, 1, 0.7f, 0});
    material(gl, {0.5f, 0.5f, 0.55f});
    draw_mesh(gl, ground);
    gl.push_matrix();
    gl.translate(-0.75, 0, 0.2);
    material(gl, {0.2f, 0.5f, 0.95f}, 0.4f, 20);
    draw_mesh(gl, ball);
    gl.pop_matrix();
    gl.push_matrix();
    gl.translate(0.85, -0.3, -0.1);
    gl.rotate(30, 0, 1, 0);
    material(gl, {0.95f, 0.65f, 0.15f});
    draw_mesh(gl, cube);
    gl.pop_matrix();
    // Two triangles piercing each other: a plain depth sort cannot order them.
    gl.disable(rr::Capability::cull_face);
    material(gl, {0.9f, 0.15f, 0.2f});
    gl.begin(rr::Primitive::triangles);
    gl.normal(0, 0, 1);
    gl.vertex(-0.2f, -0.8f, 1.3f); gl.vertex(0.9f, -0.8f, 1.0f); gl.vertex(0.3f, 0.5f, 0.4f);
    gl.end();
    material(gl, {0.2f, 0.8f, 0.3f});
    gl.begin(rr::Primitive::triangles);
    gl.normal(0, 0, 1);
    gl.vertex(-0.1f, -0.8f, 0.5f); gl.vertex(0.8f, -0.8f, 0.7f); gl.vertex(0.2f, 0.6f, 1.5f);
    gl.end();
}

// Flat triangles in the given order with no depth buffer (what a vector viewer does), in window
// coordinates scaled by `zoom` about (cx, cy), which lands in the tile's centre; 4×
// multisampling as a viewer's anti-aliasing.
Image paint(const std::vector<rr::PaintTriangle>& tris, double zoom = 1, double cx = kTile / 2.0,
            double cy = kTile / 2.0) {
    rr::ContextOptions o;
    o.samples = 4;
    rr::Context gl(kTile, kTile, o);
    clear(gl, 0.6f, 0.7f, 0.85f);
    pixel_space(gl);
    gl.begin(rr::Primitive::triangles);
    for (const auto& t : tris) {
        gl.color(t.linear_rgb.x, t.linear_rgb.y, t.linear_rgb.z);
        for (const auto& p : t.window)
            gl.vertex(float((p.x - cx) * zoom + kTile / 2.0), float((p.y - cy) * zoom + kTile / 2.0), 0);
    }
    gl.end();
    return read_tile(gl);
}

// A region of `src` (float RGBA) enlarged by an integer factor, nearest neighbour.
Result<Image> enlarge(const Image& src, int x0, int y0, int factor) {
    auto made = Image::create(kTile, kTile, 4, SampleType::float32, ColorSpace::linear_srgb);
    if (!made) return made.error();
    for (int y = 0; y < kTile; ++y)
        for (int x = 0; x < kTile; ++x) {
            const int sx = std::clamp(x0 + x / factor, 0, src.width() - 1), sy = std::clamp(y0 + y / factor, 0, src.height() - 1);
            std::copy_n(src.row_as<float>(sy) + 4 * sx, 4, made->row_as<float>(y) + 4 * x);
        }
    return made;
}

}  // namespace

Status demo_vector(const DemoEnv&, DemoOutput& out) {
    // The raster picture.
    rr::ContextOptions o;
    o.samples = 4;
    rr::Context gl(kTile, kTile, o);
    clear(gl, 0.6f, 0.7f, 0.85f);
    gl.shading(rr::Shading::gouraud);
    vector_scene(gl);
    Image png = read_tile(gl);
    if (Status st = check_gl(gl, "vector"); !st) return st;
    if (Status st = out.png("drawing.png", png.view(), "the raster picture (depth buffer, Gouraud, 4x MSAA)"); !st)
        return st;
    const std::uintmax_t png_bytes = out.files().back().bytes;

    // The same drawing through feedback mode, as SVG.
    rr::Context fbc(kTile, kTile);
    std::vector<rr::FeedbackPrimitive> prims;
    fbc.feedback(&prims);
    vector_scene(fbc);
    fbc.feedback(nullptr);
    if (Status st = check_gl(fbc, "vector"); !st) return st;
    rr::VectorOptions vo;
    vo.width_px = kTile;
    vo.height_px = kTile;
    vo.style = rr::VectorStyle::fill;
    vo.background_linear = Vec3f{0.6f, 0.7f, 0.85f};
    vo.title = "imgtool demo vector";
    auto svg = rr::write_svg(prims, vo);
    if (!svg) return svg.error();
    if (Status st = out.text("drawing.svg", svg->text, "the same drawing as SVG: flat triangles in painter's order"); !st)
        return st;
    const std::uintmax_t svg_bytes = svg->text.size();

    const rr::PainterResult painted = rr::painter_order(prims);
    std::vector<rr::PaintTriangle> plain;  // the plain depth sort, far (max z) first, no splits
    for (std::size_t i = 0; i < prims.size(); ++i) {
        const auto& f = prims[i];
        if (f.kind != rr::FeedbackPrimitive::Kind::triangle) continue;
        rr::PaintTriangle t;
        for (int k = 0; k < 3; ++k) t.window[std::size_t(k)] = {f.window[std::size_t(k)].x, f.window[std::size_t(k)].y, f.window[std::size_t(k)].z};
        t.linear_rgb = (xyz(f.color[0]) + xyz(f.color[1]) + xyz(f.color[2])) * (1.0f / 3);
        t.source = i;
        plain.push_back(t);
    }
    const auto max_z = [](const rr::PaintTriangle& t) { return std::max({t.window[0].z, t.window[1].z, t.window[2].z}); };
    std::stable_sort(plain.begin(), plain.end(), [&](const auto& a, const auto& b) { return max_z(a) > max_z(b); });

    // A zoomed region around the piercing triangles: pixels against polygons.
    const double zx = 150, zy = 100;
    auto zoom_png = enlarge(png, int(zx) - 32, kTile - int(zy) - 32, 4);
    if (!zoom_png) return zoom_png.error();

    const rr::PainterStats& ps = painted.stats;
    std::vector<PanelTile> tiles;
    tiles.push_back({png.clone(), "PNG " + grouped(png_bytes) + " B",
                     "drawing.png: the rasterizer's picture, 256 x 256 pixels, depth buffer, Gouraud shading, "
                     "4x MSAA."});
    tiles.push_back({paint(painted.triangles), "SVG " + grouped(svg_bytes) + " B",
                     "drawing.svg: " + std::to_string(svg->stats.polygons) + " flat polygons, far to near "
                     "(Newell's tests: " + std::to_string(ps.split_intersecting) + " splits of piercing "
                     "triangles). Redrawn here as the SVG says."});
    tiles.push_back({paint(plain), "plain depth sort",
                     "Sorting by the farthest vertex alone (no Newell tests, no splits): " +
                         std::to_string(ps.depth_sort_wrong) + " pairs come out in the wrong order; the "
                         "piercing triangles cannot be ordered at all."});
    tiles.push_back({std::move(*zoom_png), "PNG, 4x",
                     "The PNG enlarged 4 times: pixels and the multisampled edge ramp."});
    tiles.push_back({paint(painted.triangles, 4, zx, zy), "SVG, 4x",
                     "The SVG's polygons drawn 4 times larger: a vector picture stays sharp at any scale."});
    PanelOptions po;
    po.title = "vector";
    po.subtitle = "One drawing, two formats: feedback mode (sec. 5.3) gives the clipped, lit window-space "
                  "triangles; render/raster/vector_output.hpp writes them as SVG. See drawing.html for the "
                  "SVG beside the PNG in a browser.";
    po.columns = 3;
    if (Status st = out.panel("vector.png", tiles, po, "SVG vs PNG: painter's order, sizes, zoom"); !st)
        return st;

    const std::string html =
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<title>imgtool demo vector: SVG beside PNG</title>\n"
        "<style>body{font-family:sans-serif;background:#222;color:#ddd} td{padding:8px;text-align:center}"
        " img{width:512px;height:512px;background:#fff} .png{image-rendering:pixelated}</style>\n</head>\n<body>\n"
        "<h1>The same drawing as SVG and as PNG</h1>\n"
        "<p>Both shown at 2&times; (512 &times; 512): the SVG's polygons stay sharp, the PNG's pixels grow.</p>\n"
        "<table>\n<tr><td><img src=\"drawing.svg\" alt=\"SVG\"></td><td><img class=\"png\" src=\"drawing.png\" alt=\"PNG\"></td></tr>\n"
        "<tr><td>drawing.svg: " + std::to_string(svg_bytes) + " bytes, " + std::to_string(svg->stats.polygons) +
        " polygons in painter's order</td><td>drawing.png: " + std::to_string(png_bytes) +
        " bytes, 256 &times; 256 pixels</td></tr>\n</table>\n</body>\n</html>\n";
    return out.text("drawing.html", html, "an HTML page with the SVG beside the PNG and their sizes");
}

}  // namespace imgtool::cli::demos
