// imgtool gamut [--spaces LIST] [--image FILE] -o diagram.png [--report] [--json]: the CIE xy
// chromaticity diagram with each space's gamut triangle (or the printer model's outline), and an
// image's pixels as a scatter; --report prints the share of the image's pixels outside each gamut.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/cli.hpp"
#include "apps/image_formats.hpp"
#include "apps/gamut_diagram.hpp"
#include "apps/gamut_job.hpp"
#include "color/gamut.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::cli {
namespace {

struct GamutArgs : GamutJob {
    bool report = false, json = false;
};

struct Gamut {
    std::string name;
    const color::RgbSpace* rgb = nullptr;         // an RGB space, or
    std::vector<color::Chromaticity> outline;     // the printer's xy outline
};

bool inside_polygon(const std::vector<color::Chromaticity>& poly, color::Chromaticity p) {
    bool in = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
        if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
            p.x < (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
            in = !in;
    return in;
}

bool contains(const Gamut& g, const color::Vec3& xyz) {
    if (g.rgb) return color::in_gamut(xyz, *g.rgb, 1e-6);
    if (xyz[1] <= 0) return true;
    return inside_polygon(g.outline, color::xyz_to_xy(xyz));
}

}  // namespace

Result<GamutResult> gamut_analysis(const GamutJob& args, const ConstImageView* img, bool draw) {
    std::vector<Gamut> gamuts;
    for (const std::string& name : args.spaces) {
        if (name == "printer") {
            gamuts.push_back({name, nullptr, color::printer_gamut_xy(color::PrinterModel::typical())});
            continue;
        }
        const color::RgbSpace* s = color::find_rgb_space(name);
        if (!s) {
            std::string known = "printer";
            for (const auto& r : color::rgb_spaces()) known += ", " + std::string(r.name);
            return make_error(ErrorKind::invalid_argument,
                              "gamut: unknown space '" + name + "'; known: " + known);
        }
        gamuts.push_back({name, s, {}});
    }
    if (gamuts.empty())
        return make_error(ErrorKind::invalid_argument, "gamut: --spaces is empty");

    // The image's pixels as XYZ, through the transfer and matrix of its space.
    std::vector<color::Vec3> pixels;
    std::string image_space;
    if (img) {
        if (img->channels() < 3)
            return make_error(ErrorKind::invalid_argument, "gamut: the image must be RGB or RGBA",
                              args.image);
        image_space = args.image_space;
        // Without --image-space: the space of the image's tag, sRGB when the tag is no RGB space.
        const color::RgbSpace* s = image_space.empty() ? color::find_rgb_space(img->color_space())
                                                       : color::find_rgb_space(image_space);
        if (!s && image_space.empty()) s = &color::rgb_space(ColorSpace::srgb);
        if (image_space.empty()) image_space = s->name;
        if (!s)
            return make_error(ErrorKind::invalid_argument,
                              "gamut: unknown --image-space '" + image_space + "'");
        std::vector<float> row(std::size_t(img->width()) * std::size_t(img->channels()));
        pixels.reserve(std::size_t(img->width()) * std::size_t(img->height()));
        for (int y = 0; y < img->height(); ++y) {
            load_row_normalized(*img, y, row.data());
            for (int x = 0; x < img->width(); ++x) {
                const float* p = row.data() + std::size_t(x) * std::size_t(img->channels());
                pixels.push_back(s->to_xyz * color::Vec3{color::decode(s->transfer, p[0]),
                                                         color::decode(s->transfer, p[1]),
                                                         color::decode(s->transfer, p[2])});
            }
        }
    }

    nlohmann::json j{{"spaces", nlohmann::json::array()}};
    if (!pixels.empty()) {
        j["image"] = args.image;
        j["image_space"] = image_space;
        j["pixels"] = pixels.size();
    }
    for (const Gamut& g : gamuts) {
        nlohmann::json e{{"name", g.name}};
        const double axy = g.rgb ? color::gamut_area_xy(*g.rgb) : color::polygon_area(g.outline);
        const double auv = g.rgb ? color::gamut_area_uv(*g.rgb) : color::polygon_area(g.outline, true);
        e["area_xy"] = axy;
        e["area_uv"] = auv;
        if (!pixels.empty()) {
            std::size_t out = 0;
            for (const auto& p : pixels) out += contains(g, p) ? 0 : 1;
            e["outside_pixels"] = out;
            e["outside_percent"] = 100.0 * double(out) / double(pixels.size());
        }
        j["spaces"].push_back(e);
    }
    GamutResult result;
    if (draw) {
        std::vector<DiagramOutline> outlines;
        for (const Gamut& g : gamuts) {
            if (g.rgb)
                outlines.push_back({g.name, {g.rgb->primaries.red, g.rgb->primaries.green,
                                             g.rgb->primaries.blue},
                                    g.rgb->primaries.white});
            else
                outlines.push_back({g.name, g.outline, std::nullopt});
        }
        DiagramPoints points;
        // Evenly spaced subsample (deterministic), pixels with Y > 0 only.
        const std::size_t step = std::max<std::size_t>(1, pixels.size() / args.max_points);
        for (std::size_t i = 0; i < pixels.size(); i += step) {
            const auto& p = pixels[i];
            if (!(p[0] + p[1] + p[2] > 1e-6)) continue;
            (contains(gamuts.front(), p) ? points.inside : points.outside)
                .push_back(color::xyz_to_xy(p));
        }
        result.diagram = draw_chromaticity_diagram(args.size, outlines, points);
    }
    result.summary = std::move(j);
    return result;
}

Result<nlohmann::json> gamut_job(const GamutJob& args) {
    Image img;
    ConstImageView view;
    if (!args.image.empty()) {
        auto loaded = load_image(args.image);
        if (!loaded) return loaded.error();
        img = std::move(*loaded);
        view = img.view();
    }
    auto r = gamut_analysis(args, args.image.empty() ? nullptr : &view, !args.output.empty());
    if (!r) return r.error();
    if (!args.output.empty()) {
        if (Status s = save_image(args.output, r->diagram.view(), {}); !s) return s.error();
        r->summary["output"] = args.output;
    }
    return std::move(r->summary);
}

namespace {

int run_gamut(const GamutArgs& args) {
    if (args.output.empty() && !args.report)
        return report(make_error(ErrorKind::invalid_argument,
                                 "gamut: give -o DIAGRAM.png, --report, or both"));
    if (args.report && args.image.empty())
        return report(make_error(ErrorKind::invalid_argument, "gamut: --report needs --image"));
    auto j = gamut_job(args);
    if (!j) return report(j.error());
    if (args.report && !args.json) {
        std::cout << "image " << args.image << " (" << (*j)["image_space"].get<std::string>()
                  << ", " << (*j)["pixels"].get<std::size_t>() << " pixels)\n"
                  << std::left << std::setw(16) << "gamut" << std::setw(12) << "area xy"
                  << std::setw(12) << "area u'v'" << "outside\n";
        for (const auto& e : (*j)["spaces"])
            std::cout << std::setw(16) << e["name"].get<std::string>() << std::setw(12)
                      << std::fixed << std::setprecision(4) << e["area_xy"].get<double>()
                      << std::setw(12) << e["area_uv"].get<double>() << std::setprecision(3)
                      << e["outside_percent"].get<double>() << " %\n";
    }
    if (args.json) print_json(*j);
    return kExitOk;
}

}  // namespace

Subcommand gamut_command() {
    return {"gamut", "Draw the CIE xy chromaticity diagram with gamuts and an image's colours",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<GamutArgs>();
                sub.add_option("--spaces", args->spaces,
                               "Gamuts to draw (RGB space names or 'printer'); the first one "
                               "decides which scatter points count as outside")
                    ->delimiter(',')
                    ->capture_default_str();
                sub.add_option("--image", args->image,
                               "Plot this image's pixel chromaticities; reads " + read_formats_help());
                sub.add_option("--image-space", args->image_space,
                               "RGB space of the image's samples (default: from its tag, sRGB)");
                sub.add_option("-o,--output", args->output, "Diagram image to write (PNG, ...)");
                sub.add_option("--size", args->size, "Diagram width and height in pixels")
                    ->check(CLI::Range(200, 4000))
                    ->capture_default_str();
                sub.add_flag("--report", args->report,
                             "Print the percentage of the image's pixels outside each gamut");
                sub.add_flag("--json", args->json, "Print one JSON object");
                set_examples(sub, {"imgtool gamut -o diagram.png",
                                   "imgtool gamut --spaces srgb,p3,printer --image photo.png -o d.png",
                                   "imgtool gamut --spaces srgb,p3 --image wide.exr --image-space rec2020 --report"});
                return [args] { return run_gamut(*args); };
            }};
}

}  // namespace imgtool::cli
