// imgtool color VALUE --from SPACE [--to LIST] [--json]: one colour in every representation of
// the project's name set (color/model_registry.hpp), with out-of-gamut results flagged.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/cli.hpp"
#include "color/model_registry.hpp"
#include "color/gamut.hpp"

namespace imgtool::cli {
namespace {

struct ColorArgs {
    std::string value, from = "srgb8";
    std::vector<std::string> to;
    double ucr = 1.0;
    bool json = false;
};

Result<color::ColorValue> parse_value(const std::string& text) {
    color::ColorValue v;
    v.n = 0;
    std::string s = text;
    for (char& c : s)
        if (c == ',' || c == ';') c = ' ';
    std::istringstream in(s);
    std::string item;
    while (in >> item) {
        if (v.n == 4)
            return make_error(ErrorKind::invalid_argument,
                              "colour value '" + text + "': at most 4 components");
        // 0x... for packed values (rgb565 0xFC00), decimal otherwise.
        std::size_t used = 0;
        double d = 0;
        try {
            if (item.size() > 2 && item[0] == '0' && (item[1] == 'x' || item[1] == 'X'))
                d = double(std::stoul(item, &used, 16));
            else
                d = std::stod(item, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != item.size() || !std::isfinite(d))
            return make_error(ErrorKind::invalid_argument,
                              "colour value '" + text + "': '" + item + "' is not a number");
        v.v[std::size_t(v.n++)] = d;
    }
    if (v.n == 0) return make_error(ErrorKind::invalid_argument, "empty colour value");
    return v;
}

std::string format(const color::ColorModelInfo& info, const color::ColorValue& v) {
    std::ostringstream s;
    if (info.components == 1) {
        s << "0x" << std::hex << std::uppercase << std::setw(4) << std::setfill('0')
          << static_cast<unsigned>(v.v[0]) << std::dec << " (" << static_cast<unsigned>(v.v[0])
          << ")";
        return s.str();
    }
    for (int i = 0; i < v.n; ++i) {
        s << (i ? "  " : "") << info.labels[std::size_t(i)] << " ";
        if (info.id == color::ColorModel::srgb8) s << static_cast<int>(v.v[std::size_t(i)]);
        else s << std::fixed << std::setprecision(info.id == color::ColorModel::lab ||
                                                     info.id == color::ColorModel::lch ||
                                                     ((info.id == color::ColorModel::hls ||
                                                       info.id == color::ColorModel::hsv) && i == 0)
                                                     ? 3 : 6)
               << v.v[std::size_t(i)];
    }
    return s.str();
}

int run_color(const ColorArgs& args) {
    auto from = color::parse_color_model(args.from);
    if (!from)
        return report(make_error(ErrorKind::invalid_argument,
                                 "unknown colour space '" + args.from +
                                     "'; known: " + color::model_name_list()));
    std::vector<color::ColorModel> targets;
    if (args.to.empty()) {
        for (const auto& m : color::color_models()) targets.push_back(m.id);
    } else {
        for (const std::string& name : args.to) {
            auto m = color::parse_color_model(name);
            if (!m)
                return report(make_error(ErrorKind::invalid_argument,
                                         "unknown colour space '" + name +
                                             "'; known: " + color::model_name_list()));
            targets.push_back(*m);
        }
    }
    auto value = parse_value(args.value);
    if (!value) return report(value.error());
    color::ModelOptions opt;
    opt.ucr = args.ucr;
    auto xyz = color::to_xyz(*value, *from, opt);
    if (!xyz) return report(xyz.error());
    const auto in_srgb = color::in_gamut(*xyz, color::rgb_space(ColorSpace::srgb));

    nlohmann::json j{{"input", {{"space", args.from}, {"value", std::vector<double>(
                                    value->v.begin(), value->v.begin() + value->n)}}},
                     {"xyz", {(*xyz)[0], (*xyz)[1], (*xyz)[2]}},
                     {"in_srgb_gamut", in_srgb},
                     {"results", nlohmann::json::array()}};
    for (color::ColorModel t : targets) {
        const auto& info = color::model_info(t);
        const color::ConvertedColor c = color::from_xyz(*xyz, t, opt);
        j["results"].push_back({{"space", std::string(info.name)},
                                {"value", std::vector<double>(c.value.v.begin(),
                                                              c.value.v.begin() + c.value.n)},
                                {"labels", std::vector<std::string>(info.labels.begin(),
                                                                    info.labels.begin() + c.value.n)},
                                {"in_gamut", c.in_gamut}});
        if (!args.json)
            std::cout << std::left << std::setw(15) << info.name << format(info, c.value)
                      << (c.in_gamut ? "" : "   [out of gamut]") << "\n";
    }
    if (args.json) print_json(j);
    return kExitOk;
}

}  // namespace

Subcommand color_command() {
    return {"color", "Show one colour in every colour space and model",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<ColorArgs>();
                sub.add_option("VALUE", args->value,
                               "Components separated by commas, e.g. 255,128,0 (rgb565: 0xFC00)")
                    ->required();
                sub.add_option("--from", args->from, "Space of VALUE: " + color::model_name_list())
                    ->capture_default_str();
                sub.add_option("--to", args->to, "Spaces to show (comma list; default all)")
                    ->delimiter(',');
                sub.add_option("--ucr", args->ucr, "CMYK under-colour removal fraction 0..1")
                    ->check(CLI::Range(0.0, 1.0))
                    ->capture_default_str();
                sub.add_flag("--json", args->json, "Print one JSON object");
                set_examples(sub, {"imgtool color 255,128,0 --from srgb8 --to hls,hsv,xyz,lab,cmyk,rgb565",
                                   "imgtool color 0,1,0 --from p3 --to srgb,rec2020 --json",
                                   "imgtool color 0xF800 --from rgb565"});
                return [args] { return run_color(*args); };
            }};
}

}  // namespace imgtool::cli
