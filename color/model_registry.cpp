#include "color/model_registry.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "color/device_models.hpp"
#include "color/lab.hpp"

namespace imgtool::color {
namespace {

using M = ColorModel;
constexpr std::array<std::string_view, 4> kRgb{"R", "G", "B", ""};

constexpr std::string_view to_name(ColorSpace cs) { return color_space_names(cs).name; }

constexpr std::array<std::string_view, 4> kXyz{"X", "Y", "Z", ""};

// The models after the RGB spaces, by hand (xyz is named by its tag).
constexpr ColorModelInfo kOtherModels[] = {
    {M::xyz, to_name(ColorSpace::xyz), "CIE 1931 XYZ (white Y = 1)", 3, kXyz, std::nullopt, false},
    {M::xyy, "xyy", "CIE xyY", 3, {"x", "y", "Y", ""}, std::nullopt, false},
    {M::lab, "lab", "CIE L*a*b*, D65 white", 3, {"L*", "a*", "b*", ""}, std::nullopt, false},
    {M::lch, "lch", "CIE LCh(ab), D65 white", 3, {"L*", "C*", "h", ""}, std::nullopt, false},
    {M::cmy, "cmy", "CMY = 1 - sRGB", 3, {"C", "M", "Y", ""}, std::nullopt, true},
    {M::cmyk, "cmyk", "CMYK with under-colour removal", 4, {"C", "M", "Y", "K"}, std::nullopt, true},
    {M::hls, "hls", "HLS of sRGB (H degrees, L, S)", 3, {"H", "L", "S", ""}, std::nullopt, true},
    {M::hsv, "hsv", "HSV of sRGB (H degrees, S, V)", 3, {"H", "S", "V", ""}, std::nullopt, true},
    {M::ycbcr601, "ycbcr601", "YCbCr BT.601 full range (JFIF), Cb/Cr in -0.5..0.5", 3, {"Y", "Cb", "Cr", ""}, std::nullopt, true},
    {M::ycbcr709, "ycbcr709", "YCbCr BT.709 full range, Cb/Cr in -0.5..0.5", 3, {"Y", "Cb", "Cr", ""}, std::nullopt, true},
    {M::rgb565, "rgb565", "HighColor 5-6-5 packed 16-bit value", 1, {"value", "", "", ""}, std::nullopt, true},
    {M::rgb555, "rgb555", "HighColor 5-5-5 packed 15-bit value", 1, {"value", "", "", ""}, std::nullopt, true},
};

// srgb8, the registry's RGB spaces (tag order), the others.
constexpr std::array<ColorModelInfo, kColorModelCount> build_models() {
    std::array<ColorModelInfo, kColorModelCount> out{};
    std::size_t k = 0;
    out[k++] = {M::srgb8, "srgb8", "8-bit sRGB-encoded, 0..255", 3, kRgb, ColorSpace::srgb, true};
    for (const ColorSpaceScience& s : kColorSpaceScience) {
        if (s.kind != SpaceKind::rgb) continue;
        out[k] = {ColorModel(k), to_name(s.id), s.description, 3, kRgb, s.id, true};
        ++k;
    }
    for (const ColorModelInfo& m : kOtherModels) out[k++] = m;
    return out;
}

constexpr std::array<ColorModelInfo, kColorModelCount> kModels = build_models();

constexpr bool models_are_consistent() {
    for (std::size_t k = 0; k < kModels.size(); ++k) {
        if (kModels[k].id != ColorModel(k) || kModels[k].name.empty()) return false;
        // An RGB model names its space as the tag does (srgb8 excepted).
        if (k > 0 && kModels[k].rgb && kModels[k].name != to_name(*kModels[k].rgb)) return false;
        for (std::size_t j = 0; j < k; ++j)
            if (kModels[j].name == kModels[k].name) return false;
    }
    return true;
}
static_assert(models_are_consistent(),
              "kModels: row k must be ColorModel(k), names distinct, RGB names their tags'");
static_assert(kModels[std::size_t(M::xyz)].name == "xyz" && kModels.back().id == M::rgb555);

bool in01(double v, double tol) { return v >= -tol && v <= 1 + tol; }
bool rgb_in01(const Vec3& v, double tol) {
    return in01(v[0], tol) && in01(v[1], tol) && in01(v[2], tol);
}
Vec3 clip01(const Vec3& v) {
    return {std::clamp(v[0], 0.0, 1.0), std::clamp(v[1], 0.0, 1.0), std::clamp(v[2], 0.0, 1.0)};
}
std::uint8_t to8(double v) { return std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255)); }

const RgbSpace& srgb() { return rgb_space(ColorSpace::srgb); }
Vec3 encoded_rgb_to_xyz(const RgbSpace& s, const Vec3& e) {
    return s.to_xyz * Vec3{decode(s.transfer, e[0]), decode(s.transfer, e[1]),
                           decode(s.transfer, e[2])};
}
Vec3 xyz_to_encoded_rgb(const RgbSpace& s, const Vec3& xyz) {
    const Vec3 l = s.from_xyz * xyz;
    return {encode(s.transfer, l[0]), encode(s.transfer, l[1]), encode(s.transfer, l[2])};
}

ColorValue three(const Vec3& v) { return {{v[0], v[1], v[2], 0}, 3}; }

}  // namespace

std::span<const ColorModelInfo> color_models() { return kModels; }
const ColorModelInfo& model_info(ColorModel m) { return kModels[static_cast<std::size_t>(m)]; }

std::optional<ColorModel> parse_color_model(std::string_view name) {
    for (const ColorModelInfo& i : kModels)
        if (i.name == name) return i.id;
    return std::nullopt;
}

std::string model_name_list() {
    std::string s;
    for (const ColorModelInfo& i : kModels) s += (s.empty() ? "" : ", ") + std::string(i.name);
    return s;
}

Result<Vec3> to_xyz(const ColorValue& value, ColorModel from, const ModelOptions& opt) {
    const ColorModelInfo& info = model_info(from);
    if (value.n != info.components)
        return make_error(ErrorKind::invalid_argument,
                          std::string(info.name) + " takes " + std::to_string(info.components) +
                              " component(s), got " + std::to_string(value.n));
    const Vec3 v{value.v[0], value.v[1], value.v[2]};
    switch (from) {
        case M::srgb8: return encoded_rgb_to_xyz(srgb(), {v[0] / 255, v[1] / 255, v[2] / 255});
        case M::xyz: return v;
        case M::xyy: return xyy_to_xyz(v);
        case M::lab: return lab_to_xyz(v);
        case M::lch: return lab_to_xyz(lch_to_lab(v));
        case M::cmy: return encoded_rgb_to_xyz(srgb(), cmy_to_rgb(v));
        case M::cmyk: return encoded_rgb_to_xyz(srgb(), cmyk_to_rgb(value.v));
        case M::hls: return encoded_rgb_to_xyz(srgb(), hls_to_rgb(v));
        case M::hsv: return encoded_rgb_to_xyz(srgb(), hsv_to_rgb(v));
        case M::ycbcr601: return encoded_rgb_to_xyz(srgb(), ycbcr_to_rgb(v, kBt601));
        case M::ycbcr709: return encoded_rgb_to_xyz(srgb(), ycbcr_to_rgb(v, kBt709));
        case M::rgb565:
        case M::rgb555: {
            const double limit = from == M::rgb565 ? 65535 : 32767;
            if (!(v[0] >= 0 && v[0] <= limit && v[0] == std::floor(v[0])))
                return make_error(ErrorKind::invalid_argument,
                                  std::string(info.name) + " value must be an integer 0.." +
                                      std::to_string(int(limit)));
            const auto c = from == M::rgb565 ? unpack_rgb565(std::uint16_t(v[0]))
                                             : unpack_rgb555(std::uint16_t(v[0]));
            return encoded_rgb_to_xyz(srgb(), {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0});
        }
        default: break;
    }
    (void)opt;
    return encoded_rgb_to_xyz(rgb_space(*info.rgb), v);
}

ConvertedColor from_xyz(const Vec3& xyz, ColorModel to, const ModelOptions& opt) {
    const ColorModelInfo& info = model_info(to);
    const double tol = opt.gamut_tolerance;
    if (info.rgb) {
        const Vec3 e = xyz_to_encoded_rgb(rgb_space(*info.rgb), xyz);
        const bool inside = rgb_in01(e, tol);
        if (to == M::srgb8) {
            const Vec3 c = clip01(e);
            return {three({std::round(c[0] * 255), std::round(c[1] * 255), std::round(c[2] * 255)}),
                    inside};
        }
        return {three(e), inside};
    }
    switch (to) {
        case M::xyz: return {three(xyz), true};
        case M::xyy: return {three(xyz_to_xyy(xyz)), true};
        case M::lab: return {three(xyz_to_lab(xyz)), true};
        case M::lch: return {three(lab_to_lch(xyz_to_lab(xyz))), true};
        default: break;
    }
    // Device models of sRGB.
    const Vec3 e = xyz_to_encoded_rgb(srgb(), xyz);
    const bool inside = rgb_in01(e, tol);
    switch (to) {
        case M::cmy: return {three(rgb_to_cmy(e)), inside};
        case M::cmyk: return {{rgb_to_cmyk(e, opt.ucr), 4}, inside};
        case M::hls: return {three(rgb_to_hls(e)), inside};  // clamps to the cube
        case M::hsv: return {three(rgb_to_hsv(e)), inside};
        case M::ycbcr601: return {three(rgb_to_ycbcr(e, kBt601)), inside};
        case M::ycbcr709: return {three(rgb_to_ycbcr(e, kBt709)), inside};
        case M::rgb565: return {{{double(pack_rgb565(to8(e[0]), to8(e[1]), to8(e[2]))), 0, 0, 0}, 1}, inside};
        case M::rgb555: return {{{double(pack_rgb555(to8(e[0]), to8(e[1]), to8(e[2]))), 0, 0, 0}, 1}, inside};
        default: break;
    }
    return {three(e), inside};
}

Result<ConvertedColor> convert_color(const ColorValue& value, ColorModel from, ColorModel to,
                                     const ModelOptions& opt) {
    Result<Vec3> xyz = to_xyz(value, from, opt);
    if (!xyz) return xyz.error();
    return from_xyz(*xyz, to, opt);
}

}  // namespace imgtool::color
