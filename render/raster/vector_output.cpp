// SVG and EPS writers of feedback primitives (see vector_output.hpp). Both are built from one
// drawing list — polygons, lines and points in window coordinates with 8-bit sRGB colours, in
// drawing order — so the two formats always show the same drawing.
#include "render/raster/vector_output.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <unordered_set>

#include "color/transfer.hpp"

namespace imgtool::render::raster {

namespace {

struct Point2 {
    double x = 0, y = 0;
};
using Srgb8 = std::array<std::uint8_t, 3>;

struct Item {
    enum class Kind { polygon, line, point } kind = Kind::polygon;
    std::array<Point2, 3> p{};  // 3 (polygon), 2 (line) or 1 (point) points
    Srgb8 rgb{};
};

Srgb8 to_srgb8(Vec3f linear) {
    auto c = [](float v) { return std::uint8_t(std::lround(color::srgb_encode_clamped(double(v)) * 255.0)); };
    return {c(linear.x), c(linear.y), c(linear.z)};
}

Vec3f mean_rgb(const Vec4f& a, const Vec4f& b) { return (xyz(a) + xyz(b)) * 0.5f; }

// The drawing, in order, with every coordinate inside the viewport (clipping puts it there up to
// rounding; the clamp keeps the files' promise exactly).
struct Drawing {
    std::vector<Item> items;
    VectorStats stats;
};

// A line's endpoints rounded to the written precision, in a canonical order: edges shared by two
// triangles (and the same edge met twice) are written once.
struct EdgeKey {
    std::int64_t a, b, c, d;
    bool operator==(const EdgeKey&) const = default;
};
struct EdgeHash {
    std::size_t operator()(const EdgeKey& k) const {
        std::uint64_t h = 1469598103934665603ull;
        for (std::int64_t v : {k.a, k.b, k.c, k.d}) h = (h ^ std::uint64_t(v)) * 1099511628211ull;
        return std::size_t(h);
    }
};

Drawing build_drawing(std::span<const FeedbackPrimitive> prims, const VectorOptions& o) {
    Drawing d;
    const double w = o.width_px, h = o.height_px;
    auto at = [&](const Vec3f& v) { return Point2{std::clamp(double(v.x), 0.0, w), std::clamp(double(v.y), 0.0, h)}; };
    const double scale = std::pow(10.0, o.decimals);
    std::unordered_set<EdgeKey, EdgeHash> seen;
    auto line = [&](const Vec3f& a, const Vec3f& b, Vec3f rgb, bool dedupe) {
        const Point2 p = at(a), q = at(b);
        if (!std::isfinite(p.x + p.y + q.x + q.y)) return;
        std::int64_t k[4] = {std::llround(p.x * scale), std::llround(p.y * scale), std::llround(q.x * scale),
                             std::llround(q.y * scale)};
        if (k[0] == k[2] && k[1] == k[3]) return;  // nothing to stroke at this precision
        if (std::pair(k[2], k[3]) < std::pair(k[0], k[1])) std::swap(k[0], k[2]), std::swap(k[1], k[3]);
        if (dedupe && !seen.insert({k[0], k[1], k[2], k[3]}).second) return;
        d.items.push_back({Item::Kind::line, {p, q, {}}, to_srgb8(rgb)});
        ++d.stats.lines;
    };
    if (o.style == VectorStyle::fill) {
        PainterResult painted = painter_order(prims, o.painter);
        d.stats.painter = painted.stats;
        for (const PaintTriangle& t : painted.triangles) {
            Item it{Item::Kind::polygon, {}, to_srgb8(t.linear_rgb)};
            for (int k = 0; k < 3; ++k)
                it.p[k] = {std::clamp(t.window[k].x, 0.0, w), std::clamp(t.window[k].y, 0.0, h)};
            d.items.push_back(it);
            ++d.stats.polygons;
        }
    } else {
        for (const FeedbackPrimitive& f : prims) {
            if (f.kind != FeedbackPrimitive::Kind::triangle) continue;
            for (int k = 0; k < 3; ++k)
                if (f.edges & (1u << k)) line(f.window[k], f.window[(k + 1) % 3], mean_rgb(f.color[k], f.color[(k + 1) % 3]), true);
        }
    }
    // Lines and points last, in submission order (not depth-sorted).
    for (const FeedbackPrimitive& f : prims) {
        if (f.kind == FeedbackPrimitive::Kind::line) {
            line(f.window[0], f.window[1], mean_rgb(f.color[0], f.color[1]), false);
        } else if (f.kind == FeedbackPrimitive::Kind::point) {
            const Point2 p = at(f.window[0]);
            if (!std::isfinite(p.x + p.y)) continue;
            d.items.push_back({Item::Kind::point, {p, {}, {}}, to_srgb8(xyz(f.color[0]))});
            ++d.stats.points;
        }
    }
    return d;
}

// A number with at most `decimals` digits after the point, trailing zeros dropped ("12.5", "3").
void put_number(std::string& out, double v, int decimals) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    char* end = r.ptr;
    if (decimals > 0) {
        while (end[-1] == '0') --end;
        if (end[-1] == '.') --end;
    }
    std::string_view s(buf, std::size_t(end - buf));
    if (s == "-0") s = "0";
    out += s;
}

void put_hex(std::string& out, const Srgb8& c) {
    static constexpr char kHex[] = "0123456789abcdef";
    out += '#';
    // #abc for #aabbcc (SVG 1.1 §4.2 <color>): shorter when every channel repeats its digit.
    const bool short_form = std::all_of(c.begin(), c.end(), [](std::uint8_t v) { return v >> 4 == (v & 15); });
    for (std::uint8_t v : c) {
        out += kHex[v >> 4];
        if (!short_form) out += kHex[v & 15];
    }
}

std::string xml_escape(std::string_view s) {
    std::string out;
    for (char ch : s) {
        switch (ch) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += ch;
        }
    }
    return out;
}

std::string summary(const Drawing& d, const VectorOptions& o) {
    const PainterStats& p = d.stats.painter;
    std::string s = std::string(o.style == VectorStyle::fill ? "fill" : "wire") + ": " +
                    std::to_string(d.stats.polygons) + " polygons, " + std::to_string(d.stats.lines) + " lines, " +
                    std::to_string(d.stats.points) + " points";
    if (o.style == VectorStyle::fill)
        s += "; painter's order: " + std::to_string(p.overlapping_pairs) + " overlapping pairs, " +
             std::to_string(p.depth_sort_wrong) + " misordered by the depth sort, " +
             std::to_string(p.split_intersecting + p.split_cyclic) + " splits, " + std::to_string(p.cycles) +
             " cycles, " + std::to_string(p.unresolved_pairs) + " unresolved";
    return s;
}

Status check(const VectorOptions& o) {
    if (o.width_px <= 0 || o.height_px <= 0 || o.width_px > 1 << 20 || o.height_px > 1 << 20)
        return make_error(ErrorKind::invalid_argument, "vector output: viewport " + std::to_string(o.width_px) + "x" +
                                                           std::to_string(o.height_px) + " is not a positive size");
    if (o.decimals < 0 || o.decimals > 6)
        return make_error(ErrorKind::invalid_argument, "vector output: decimals must be 0..6");
    return {};
}

}  // namespace

// SVG 1.1 (W3C 2011): the root's viewBox is the window in pixels with y down, one <polygon> per
// triangle (fill and a same-coloured hairline stroke), <line> per edge or line, a 1×1 <rect>
// per point (GL's square point of size 1), painted in document order (§3.3: later on top).
Result<VectorDocument> write_svg(std::span<const FeedbackPrimitive> prims, const VectorOptions& o) {
    if (Status s = check(o); !s) return s.error();
    const Drawing d = build_drawing(prims, o);
    const double h = o.height_px;
    const int n = o.decimals;
    std::string out;
    out.reserve(64 + d.items.size() * 48);
    const std::string w_s = std::to_string(o.width_px), h_s = std::to_string(o.height_px);
    out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + w_s + "\" height=\"" + h_s +
           "\" viewBox=\"0 0 " + w_s + " " + h_s + "\">\n";
    if (!o.title.empty()) out += "<title>" + xml_escape(o.title) + "</title>\n";
    out += "<desc>" + xml_escape("imgtool rasterizer feedback, " + summary(d, o)) + "</desc>\n";
    if (o.background_linear) {
        out += "<rect width=\"" + w_s + "\" height=\"" + h_s + "\" fill=\"";
        put_hex(out, to_srgb8(*o.background_linear));
        out += "\"/>\n";
    }
    enum class Group { none, polygons, lines, points } group = Group::none;
    auto open = [&](Group g) {
        if (g == group) return;
        if (group != Group::none) out += "</g>\n";
        group = g;
        out += "<g";
        if (g == Group::polygons) {
            out += " stroke-width=\"";
            put_number(out, o.hairline_px, 3);
            out += "\" stroke-linejoin=\"round\"";
        } else if (g == Group::lines) {
            out += " fill=\"none\" stroke-width=\"";
            put_number(out, o.line_width_px, 3);
            out += "\" stroke-linecap=\"round\"";
        }
        out += ">\n";
    };
    auto xy = [&](const Point2& p, char sep) {
        put_number(out, p.x, n);
        out += sep;
        put_number(out, h - p.y, n);
    };
    for (const Item& it : d.items) {
        if (it.kind == Item::Kind::polygon) {
            open(Group::polygons);
            out += "<polygon points=\"";
            for (int k = 0; k < 3; ++k) {
                if (k) out += ' ';
                xy(it.p[k], ',');
            }
            out += "\" fill=\"";
            put_hex(out, it.rgb);
            out += "\" stroke=\"";
            put_hex(out, it.rgb);
            out += "\"/>\n";
        } else if (it.kind == Item::Kind::line) {
            open(Group::lines);
            out += "<line x1=\"";
            put_number(out, it.p[0].x, n);
            out += "\" y1=\"";
            put_number(out, h - it.p[0].y, n);
            out += "\" x2=\"";
            put_number(out, it.p[1].x, n);
            out += "\" y2=\"";
            put_number(out, h - it.p[1].y, n);
            out += "\" stroke=\"";
            put_hex(out, it.rgb);
            out += "\"/>\n";
        } else {
            open(Group::points);
            out += "<rect x=\"";
            put_number(out, it.p[0].x - 0.5, n);
            out += "\" y=\"";
            put_number(out, h - it.p[0].y - 0.5, n);
            out += "\" width=\"1\" height=\"1\" fill=\"";
            put_hex(out, it.rgb);
            out += "\"/>\n";
        }
    }
    if (group != Group::none) out += "</g>\n";
    out += "</svg>\n";
    return VectorDocument{std::move(out), d.stats};
}

// Encapsulated PostScript (PLRM 3rd ed.; EPSF 3.0, Adobe TN 5002): DSC header with the
// %%BoundingBox of the viewport (1 pixel = 1 point, y up as GL's window), a prolog of four
// procedures, and PostScript Level 1 operators only:
//   r g b C      set an 8-bit sRGB colour            x0 y0 x1 y1 x2 y2 T   fill + hairline a triangle
//   x0 y0 x1 y1 L   stroke a line                   x y Q                 fill a 1×1 point square
Result<VectorDocument> write_eps(std::span<const FeedbackPrimitive> prims, const VectorOptions& o) {
    if (Status s = check(o); !s) return s.error();
    const Drawing d = build_drawing(prims, o);
    const int n = o.decimals;
    const std::string w_s = std::to_string(o.width_px), h_s = std::to_string(o.height_px);
    std::string out;
    out.reserve(512 + d.items.size() * 40);
    std::string title = o.title;
    std::replace_if(title.begin(), title.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
    out += "%!PS-Adobe-3.0 EPSF-3.0\n";
    out += "%%BoundingBox: 0 0 " + w_s + " " + h_s + "\n";
    out += "%%HiResBoundingBox: 0 0 " + w_s + " " + h_s + "\n";
    if (!title.empty()) out += "%%Title: " + title + "\n";
    out += "%%Creator: imgtool (rasterizer feedback mode)\n";
    out += "%%LanguageLevel: 1\n%%Pages: 1\n%%EndComments\n";
    out += "% " + summary(d, o) + "\n";
    out += "%%BeginProlog\n"
           "/C {255 div 3 1 roll 255 div 3 1 roll 255 div 3 1 roll setrgbcolor} bind def\n"
           "/T {moveto lineto lineto closepath gsave fill grestore stroke} bind def\n"
           "/L {moveto lineto stroke} bind def\n"
           "/Q {moveto 1 0 rlineto 0 1 rlineto -1 0 rlineto closepath fill} bind def\n"
           "%%EndProlog\n%%Page: 1 1\ngsave\n1 setlinejoin 1 setlinecap\n";
    Srgb8 current{};
    bool have_color = false;
    auto color = [&](const Srgb8& c) {
        if (have_color && c == current) return;
        out += std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + " C\n";
        current = c;
        have_color = true;
    };
    auto xy = [&](double x, double y) {
        put_number(out, x, n);
        out += ' ';
        put_number(out, y, n);
    };
    if (o.background_linear) {
        color(to_srgb8(*o.background_linear));
        out += "0 0 moveto " + w_s + " 0 lineto " + w_s + " " + h_s + " lineto 0 " + h_s + " lineto closepath fill\n";
    }
    double width = -1;
    auto line_width = [&](double v) {
        if (v == width) return;
        width = v;
        put_number(out, v, 3);
        out += " setlinewidth\n";
    };
    for (const Item& it : d.items) {
        color(it.rgb);
        if (it.kind == Item::Kind::polygon) {
            line_width(o.hairline_px);
            for (int k = 0; k < 3; ++k) {
                if (k) out += ' ';
                xy(it.p[k].x, it.p[k].y);
            }
            out += " T\n";
        } else if (it.kind == Item::Kind::line) {
            line_width(o.line_width_px);
            xy(it.p[0].x, it.p[0].y);
            out += ' ';
            xy(it.p[1].x, it.p[1].y);
            out += " L\n";
        } else {
            xy(it.p[0].x - 0.5, it.p[0].y - 0.5);
            out += " Q\n";
        }
    }
    out += "grestore\nshowpage\n%%Trailer\n%%EOF\n";
    return VectorDocument{std::move(out), d.stats};
}

Result<VectorDocument> write_vector(VectorFormat format, std::span<const FeedbackPrimitive> prims,
                                    const VectorOptions& o) {
    return format == VectorFormat::svg ? write_svg(prims, o) : write_eps(prims, o);
}

std::optional<VectorFormat> vector_format_for_path(std::string_view path) {
    if (path.size() < 4) return std::nullopt;
    std::string ext(path.substr(path.size() - 4));
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".svg") return VectorFormat::svg;
    if (ext == ".eps") return VectorFormat::eps;
    return std::nullopt;
}

std::optional<VectorStyle> parse_vector_style(std::string_view name) {
    if (name == "wire") return VectorStyle::wire;
    if (name == "fill") return VectorStyle::fill;
    return std::nullopt;
}

}  // namespace imgtool::render::raster
