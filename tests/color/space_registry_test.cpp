// The colour-space registry: the tag's name table (color/core/color_space.hpp) and its science
// table (color/rgb_space.hpp) have one row per tag in tag order, every name resolves both ways,
// the RGB spaces and RGB colour models are derived from them, the derived matrices are those of
// the primaries, and the OCIO names are the shipped config's.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <set>
#include <string>
#include <vector>

#include "color/image_color.hpp"
#include "color/model_registry.hpp"
#include "color/ocio.hpp"
#include "color/rgb_space.hpp"
#include "test_util.hpp"

namespace imgtool::color {
namespace {

std::vector<ColorSpace> all_tags() {
    std::vector<ColorSpace> tags;
    for (int v = 0; v <= int(kLastColorSpace); ++v) tags.push_back(ColorSpace(v));
    return tags;
}

std::string upper(std::string_view s) {
    std::string u(s);
    for (char& c : u) c = char(std::toupper(static_cast<unsigned char>(c)));
    return u;
}

TEST(SpaceRegistry, EveryTagHasItsRowInBothTables) {
    ASSERT_EQ(kColorSpaceNames.size(), kColorSpaceCount);
    ASSERT_EQ(kColorSpaceScience.size(), kColorSpaceCount);
    for (ColorSpace cs : all_tags()) {
        const auto k = std::size_t(cs);
        EXPECT_EQ(kColorSpaceNames[k].id, cs) << k;
        EXPECT_EQ(kColorSpaceScience[k].id, cs) << k;
        EXPECT_EQ(&color_space_names(cs), &kColorSpaceNames[k]);
    }
    // The stored values of the tags never change (.itc files hold them).
    EXPECT_EQ(int(ColorSpace::unknown), 0);
    EXPECT_EQ(int(ColorSpace::srgb), 1);
    EXPECT_EQ(int(ColorSpace::linear_srgb), 2);
    EXPECT_EQ(int(ColorSpace::xyz), 3);
    EXPECT_EQ(int(ColorSpace::adobe_rgb), 4);
    EXPECT_EQ(int(ColorSpace::p3), 5);
    EXPECT_EQ(int(ColorSpace::rec2020), 6);
    EXPECT_EQ(int(ColorSpace::acescg), 7);
    EXPECT_EQ(int(ColorSpace::cie_rgb), 8);
    EXPECT_EQ(int(ColorSpace::cie_rgb_course), 9);
    EXPECT_EQ(kColorSpaceCount, 10u);
    // A value read from a damaged file is not a tag: it gets the unknown row.
    EXPECT_EQ(to_string(ColorSpace(kColorSpaceCount)), "unknown");
    EXPECT_EQ(color_space_to_oiio(ColorSpace(200)), "");
}

TEST(SpaceRegistry, NamesRoundTripAndAreDistinct) {
    std::set<std::string_view> names;
    for (ColorSpace cs : all_tags()) {
        const std::string_view name = to_string(cs);
        EXPECT_TRUE(names.insert(name).second) << name;
        ASSERT_TRUE(parse_color_space(name)) << name;
        EXPECT_EQ(*parse_color_space(name), cs) << name;
        // Project names are exact; OpenImageIO's attribute is read ignoring case.
        if (upper(name) != name) {
            EXPECT_FALSE(parse_color_space(upper(name))) << name;
        }
        EXPECT_EQ(color_space_from_oiio(name), cs) << name;
        EXPECT_EQ(color_space_from_oiio(upper(name)), cs) << name;
    }
    EXPECT_FALSE(parse_color_space(""));
    EXPECT_FALSE(parse_color_space("sRGB"));
}

TEST(SpaceRegistry, OiioNamesAndAliasesRoundTrip) {
    std::set<std::string> seen;
    for (const ColorSpaceNames& row : kColorSpaceNames) {
        if (!row.oiio_name.empty()) {
            EXPECT_EQ(color_space_to_oiio(row.id), row.oiio_name);
            EXPECT_EQ(color_space_from_oiio(row.oiio_name), row.id) << row.oiio_name;
            EXPECT_TRUE(seen.insert(upper(row.oiio_name)).second) << row.oiio_name;
        } else {
            EXPECT_EQ(color_space_to_oiio(row.id), "");
        }
        for (std::string_view alias : row.oiio_aliases) {
            if (alias.empty()) continue;
            EXPECT_EQ(color_space_from_oiio(alias), row.id) << alias;
            EXPECT_EQ(color_space_from_oiio(upper(alias)), row.id) << alias;
            EXPECT_TRUE(seen.insert(upper(alias)).second) << alias << " names two tags";
        }
    }
    // The values earlier versions recognised map as before.
    const std::pair<const char*, ColorSpace> legacy[] = {
        {"sRGB", ColorSpace::srgb},          {"srgb_texture", ColorSpace::srgb},
        {"srgb_rec709_scene", ColorSpace::srgb}, {"Linear", ColorSpace::linear_srgb},
        {"linear", ColorSpace::linear_srgb}, {"lin_srgb", ColorSpace::linear_srgb},
        {"lin_rec709", ColorSpace::linear_srgb}, {"scene_linear", ColorSpace::linear_srgb},
        {"linear-srgb", ColorSpace::linear_srgb}, {"xyz", ColorSpace::xyz},
        {"CIEXYZ", ColorSpace::xyz},         {"lin_ciexyzd65", ColorSpace::xyz},
    };
    for (const auto& [oiio, cs] : legacy) EXPECT_EQ(color_space_from_oiio(oiio), cs) << oiio;
    EXPECT_EQ(color_space_from_oiio(""), ColorSpace::unknown);
    EXPECT_EQ(color_space_from_oiio("Rec709-ish"), ColorSpace::unknown);
    EXPECT_EQ(color_space_to_oiio(ColorSpace::srgb), "sRGB");
    EXPECT_EQ(color_space_to_oiio(ColorSpace::linear_srgb), "Linear");
    EXPECT_EQ(color_space_to_oiio(ColorSpace::xyz), "CIEXYZ");
}

TEST(SpaceRegistry, RgbSpacesAreTheRgbRowsInTagOrder) {
    std::size_t n = 0;
    for (ColorSpace cs : all_tags()) {
        const ColorSpaceScience& row = kColorSpaceScience[std::size_t(cs)];
        EXPECT_EQ(is_rgb_space(cs), row.kind == SpaceKind::rgb) << to_string(cs);
        const RgbSpace* s = find_rgb_space(cs);
        if (row.kind != SpaceKind::rgb) {
            EXPECT_EQ(s, nullptr) << to_string(cs);
            EXPECT_EQ(find_rgb_space(to_string(cs)), nullptr) << to_string(cs);
            continue;
        }
        ASSERT_NE(s, nullptr) << to_string(cs);
        EXPECT_EQ(rgb_space_index(cs), n);
        EXPECT_EQ(&rgb_spaces()[n], s);
        EXPECT_EQ(&rgb_space(cs), s);
        EXPECT_EQ(find_rgb_space(to_string(cs)), s);
        EXPECT_EQ(s->id, cs);
        EXPECT_EQ(s->name, to_string(cs));
        EXPECT_EQ(s->description, row.description);
        EXPECT_EQ(s->ocio_name, row.ocio_name);
        EXPECT_EQ(s->transfer.kind, row.transfer.kind);
        EXPECT_EQ(s->transfer.gamma, row.transfer.gamma);
        ++n;
    }
    EXPECT_EQ(n, kRgbSpaceCount);
    EXPECT_EQ(rgb_spaces().size(), kRgbSpaceCount);
    EXPECT_EQ(kRgbSpaceCount, 8u);
    EXPECT_EQ(kColorSpaceScience[std::size_t(ColorSpace::unknown)].kind, SpaceKind::none);
    EXPECT_EQ(kColorSpaceScience[std::size_t(ColorSpace::xyz)].kind, SpaceKind::xyz);
}

TEST(SpaceRegistry, DerivedMatricesAreThoseOfThePrimaries) {
    for (const RgbSpace& s : rgb_spaces()) {
        SCOPED_TRACE(std::string(s.name));
        const ColorSpaceScience& row = kColorSpaceScience[std::size_t(s.id)];
        if (row.given_from_xyz) {
            // cie-rgb-course: the typed-in matrix, and "primaries" that reproduce it.
            EXPECT_EQ(max_abs_difference(s.from_xyz, *row.given_from_xyz), 0);
            EXPECT_EQ(max_abs_difference(s.to_xyz, inverse(*row.given_from_xyz)), 0);
            const Vec3 white = s.to_xyz * Vec3{1, 1, 1};
            Mat3 rescaled = rgb_to_xyz_matrix(s.primaries);
            for (auto& r : rescaled.m)
                for (double& v : r) v *= white[1];  // its white has Y ≠ 1
            EXPECT_LT(max_abs_difference(rescaled, s.to_xyz), 1e-12);
            continue;
        }
        EXPECT_EQ(max_abs_difference(s.to_xyz, rgb_to_xyz_matrix(row.primaries)), 0);
        EXPECT_EQ(max_abs_difference(s.from_xyz, inverse(rgb_to_xyz_matrix(row.primaries))), 0);
        EXPECT_EQ(s.primaries.white.x, row.primaries.white.x);
        EXPECT_EQ(s.primaries.white.y, row.primaries.white.y);
        EXPECT_EQ(s.primaries.red.x, row.primaries.red.x);
        EXPECT_EQ(s.primaries.blue.y, row.primaries.blue.y);
        // RGB white maps to the white point with Y = 1; the two matrices are inverses.
        const Vec3 w = s.to_xyz * Vec3{1, 1, 1}, want = xy_to_xyz(row.primaries.white);
        for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(w[k], want[k], 1e-12);
        EXPECT_LT(max_abs_difference(s.from_xyz * s.to_xyz, Mat3::identity()), 1e-12);
    }
}

TEST(SpaceRegistry, OcioNamesAreTheShippedConfigs) {
    auto cfg = OcioConfig::load(test::repo_path("data/ocio/config.ocio").string());
    ASSERT_TRUE(cfg.ok()) << cfg.error().describe();
    std::vector<std::string> expected;
    for (const ColorSpaceScience& row : kColorSpaceScience) {
        if (row.kind == SpaceKind::none) {
            EXPECT_EQ(row.ocio_name, "") << to_string(row.id);
            continue;
        }
        ASSERT_FALSE(row.ocio_name.empty()) << to_string(row.id);
        EXPECT_TRUE(cfg->has_color_space(row.ocio_name)) << row.ocio_name;
        EXPECT_EQ(row.ocio_name, to_string(row.id)) << "the config uses the project's names";
        expected.emplace_back(row.ocio_name);
    }
    // And nothing else: every space of the config is a row of the registry.
    EXPECT_THAT(cfg->color_space_names(), ::testing::UnorderedElementsAreArray(expected));
}

TEST(SpaceRegistry, RgbModelsAreDerivedFromTheRegistry) {
    const auto models = color_models();
    ASSERT_EQ(models.size(), kColorModelCount);
    for (std::size_t k = 0; k < models.size(); ++k) EXPECT_EQ(models[k].id, ColorModel(k)) << k;
    EXPECT_EQ(models[0].id, ColorModel::srgb8);
    EXPECT_EQ(models[0].rgb, ColorSpace::srgb);
    std::size_t with_space = 0;
    for (const ColorModelInfo& m : models) with_space += m.rgb.has_value();
    EXPECT_EQ(with_space, 1 + kRgbSpaceCount);  // srgb8 and one model per RGB space
    for (const RgbSpace& s : rgb_spaces()) {
        SCOPED_TRACE(std::string(s.name));
        const ColorModelInfo& m = models[1 + rgb_space_index(s.id)];
        EXPECT_EQ(m.rgb, s.id);
        EXPECT_EQ(m.name, s.name);
        EXPECT_EQ(m.description, s.description);
        EXPECT_EQ(m.components, 3);
        EXPECT_TRUE(m.bounded);
        ASSERT_TRUE(parse_color_model(s.name));
        EXPECT_EQ(&model_info(*parse_color_model(s.name)), &m);
    }
    // The named enumerators are their tags' rows.
    const std::pair<ColorModel, ColorSpace> named[] = {
        {ColorModel::srgb, ColorSpace::srgb},       {ColorModel::linear_srgb, ColorSpace::linear_srgb},
        {ColorModel::adobe_rgb, ColorSpace::adobe_rgb}, {ColorModel::p3, ColorSpace::p3},
        {ColorModel::rec2020, ColorSpace::rec2020}, {ColorModel::acescg, ColorSpace::acescg},
        {ColorModel::cie_rgb, ColorSpace::cie_rgb}, {ColorModel::cie_rgb_course, ColorSpace::cie_rgb_course},
    };
    for (const auto& [m, cs] : named) {
        EXPECT_EQ(model_info(m).rgb, cs);
        EXPECT_EQ(model_info(m).name, to_string(cs));
    }
    EXPECT_EQ(model_info(ColorModel::xyz).name, to_string(ColorSpace::xyz));
    EXPECT_FALSE(model_info(ColorModel::xyz).rgb);
}

TEST(SpaceRegistry, ImageConversionNamesAndTagsFollowTheRegistry) {
    const std::vector<std::string> names = image_color_space_names();
    for (const RgbSpace& s : rgb_spaces()) {
        EXPECT_THAT(names, ::testing::Contains(std::string(s.name)));
        EXPECT_TRUE(is_image_color_space(s.name)) << s.name;
        EXPECT_EQ(color_space_tag(s.name), s.id) << s.name;
    }
    EXPECT_EQ(color_space_tag("srgb8"), ColorSpace::srgb);
    EXPECT_EQ(color_space_tag("xyz"), ColorSpace::xyz);
    EXPECT_EQ(color_space_tag("lab"), ColorSpace::unknown);
}

}  // namespace
}  // namespace imgtool::color
