// The shipped OpenColorIO config (data/ocio/config.ocio) against the library, read through OCIO's
// own API: every space's matrix must equal color/rgb_space.hpp's to 1e-9 and every curve must be
// the space's transfer function, so the file cannot drift from the code. On a mismatch the test
// prints the line to paste into the config. Also the wrapper color/ocio.hpp: config resolution,
// typed errors, alpha pass-through.
#include <OpenColorIO/OpenColorIO.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "color/ocio.hpp"
#include "color/rgb_space.hpp"
#include "test_util.hpp"

namespace OCIO = OCIO_NAMESPACE;

namespace imgtool::color {
namespace {

using ::testing::HasSubstr;

std::string shipped() { return test::repo_path("data/ocio/config.ocio").string(); }

std::string yaml_matrix(const Mat3& m) {
    std::string s = "!<MatrixTransform> {matrix: [";
    char buf[40];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            std::snprintf(buf, sizeof buf, "%.17g, ", m[i][j]);
            s += buf;
        }
        s += "0, ";
    }
    return s + "0, 0, 0, 1]}";
}

// The config's transform list (to the reference) of a space, groups flattened.
std::vector<OCIO::ConstTransformRcPtr> to_reference(const OCIO::ConstConfigRcPtr& cfg,
                                                    const std::string& name) {
    std::vector<OCIO::ConstTransformRcPtr> out;
    auto cs = cfg->getColorSpace(name.c_str());
    if (!cs) return out;
    auto t = cs->getTransform(OCIO::COLORSPACE_DIR_TO_REFERENCE);
    if (!t) return out;
    if (auto g = OCIO::DynamicPtrCast<const OCIO::GroupTransform>(t)) {
        for (int i = 0; i < g->getNumTransforms(); ++i) out.push_back(g->getTransform(i));
    } else {
        out.push_back(t);
    }
    return out;
}

void expect_matrix(const OCIO::ConstTransformRcPtr& t, const Mat3& expected,
                   const std::string& space) {
    auto mt = OCIO::DynamicPtrCast<const OCIO::MatrixTransform>(t);
    ASSERT_TRUE(mt) << space << ": expected a MatrixTransform";
    EXPECT_EQ(mt->getDirection(), OCIO::TRANSFORM_DIR_FORWARD) << space;
    double m[16], offset[4];
    mt->getMatrix(m);
    mt->getOffset(offset);
    double worst = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) worst = std::fmax(worst, std::fabs(m[4 * i + j] - expected[i][j]));
    EXPECT_LE(worst, 1e-9) << space << ": the config's matrix differs from the library's; use\n  "
                           << yaml_matrix(expected);
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(m[4 * k + 3], 0) << space;
        EXPECT_EQ(m[12 + k], 0) << space;
        EXPECT_EQ(offset[k], 0) << space;
    }
    EXPECT_EQ(m[15], 1) << space << ": alpha must pass through";
}

void expect_curve(const OCIO::ConstTransformRcPtr& t, const Transfer& tf, const std::string& space) {
    if (tf.kind == TransferKind::gamma) {
        auto e = OCIO::DynamicPtrCast<const OCIO::ExponentTransform>(t);
        ASSERT_TRUE(e) << space << ": expected an ExponentTransform";
        double v[4];
        e->getValue(v);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[c], tf.gamma, 1e-12) << space;
        EXPECT_EQ(v[3], 1) << space << ": alpha must pass through";
        EXPECT_EQ(e->getNegativeStyle(), OCIO::NEGATIVE_MIRROR) << space << ": odd extension";
        EXPECT_EQ(e->getDirection(), OCIO::TRANSFORM_DIR_FORWARD) << space;
        return;
    }
    auto e = OCIO::DynamicPtrCast<const OCIO::ExponentWithLinearTransform>(t);
    ASSERT_TRUE(e) << space << ": expected an ExponentWithLinearTransform";
    const double gamma = tf.kind == TransferKind::srgb ? kSrgbExponent : 1 / 0.45;
    const double offset = tf.kind == TransferKind::srgb ? kSrgbOffset : kRec709Alpha - 1;
    double g[4], o[4];
    e->getGamma(g);
    e->getOffset(o);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(g[c], gamma, 1e-12) << space;
        EXPECT_NEAR(o[c], offset, 1e-12) << space;
    }
    EXPECT_EQ(g[3], 1) << space;
    EXPECT_EQ(o[3], 0) << space;
    EXPECT_EQ(e->getNegativeStyle(), OCIO::NEGATIVE_MIRROR) << space << ": odd extension";
    EXPECT_EQ(e->getDirection(), OCIO::TRANSFORM_DIR_FORWARD) << space;
}

TEST(OcioConfig, ShippedConfigIsValidAndNamesTheProjectSpaces) {
    auto cfg = OCIO::Config::CreateFromFile(shipped().c_str());
    ASSERT_NO_THROW(cfg->validate());
    EXPECT_EQ(cfg->getMajorVersion(), 2u);
    EXPECT_STREQ(cfg->getColorSpace(OCIO::ROLE_SCENE_LINEAR)->getName(), "linear-srgb");
    EXPECT_STREQ(cfg->getColorSpace(OCIO::ROLE_REFERENCE)->getName(), "linear-srgb");
    std::vector<std::string> names;
    for (int i = 0; i < cfg->getNumColorSpaces(); ++i) names.emplace_back(cfg->getColorSpaceNameByIndex(i));
    std::vector<std::string> expected{"xyz"};
    for (const RgbSpace& s : rgb_spaces()) expected.emplace_back(s.ocio_name);
    EXPECT_THAT(names, ::testing::UnorderedElementsAreArray(expected));
}

TEST(OcioConfig, EveryMatrixAndCurveIsTheLibrarys) {
    auto cfg = OCIO::Config::CreateFromFile(shipped().c_str());
    const RgbSpace& ref = rgb_space(ColorSpace::linear_srgb);
    for (const RgbSpace& s : rgb_spaces()) {
        const std::string name(s.ocio_name);
        SCOPED_TRACE(name);
        auto ts = to_reference(cfg, name);
        const bool curve = s.transfer.kind != TransferKind::linear;
        const bool matrix = &s != &ref && s.id != ColorSpace::srgb;  // Rec.709 primaries
        ASSERT_EQ(ts.size(), std::size_t(curve) + std::size_t(matrix));
        if (curve) expect_curve(ts[0], s.transfer, name);
        if (matrix) expect_matrix(ts.back(), rgb_to_rgb_matrix(s, ref), name);
    }
    auto xyz = to_reference(cfg, "xyz");
    ASSERT_EQ(xyz.size(), 1u);
    expect_matrix(xyz[0], ref.from_xyz, "xyz");
}

// The check above must be able to fail: a config with one digit changed is caught.
TEST(OcioConfig, DriftIsDetected) {
    std::ifstream in(shipped());
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string good = "1.7050509926579842";  // ACEScg → linear-srgb, entry (0, 0)
    const auto at = text.find(good);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, good.size(), "1.7050519926579842");  // +1e-6
    std::istringstream stream(text);
    auto cfg = OCIO::Config::CreateFromStream(stream);
    auto ts = to_reference(cfg, "acescg");
    ASSERT_EQ(ts.size(), 1u);
    auto mt = OCIO::DynamicPtrCast<const OCIO::MatrixTransform>(ts[0]);
    double m[16];
    mt->getMatrix(m);
    const Mat3 lib = rgb_to_rgb_matrix(rgb_space(ColorSpace::acescg), rgb_space(ColorSpace::linear_srgb));
    EXPECT_GT(std::fabs(m[0] - lib[0][0]), 1e-9);
}

// ---- the wrapper ----------------------------------------------------------------------------

class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        if (value) setenv(name, value, 1); else unsetenv(name);
    }
    ~ScopedEnv() {
        if (old_) setenv(name_, old_->c_str(), 1); else unsetenv(name_);
    }

private:
    const char* name_;
    std::optional<std::string> old_;
};

TEST(OcioWrapper, ResolvesOptionThenEnvironmentThenShipped) {
    ScopedEnv no_ocio("OCIO", nullptr);
    auto shipped_loc = resolve_ocio_config();
    ASSERT_TRUE(shipped_loc.ok()) << shipped_loc.error().describe();
    EXPECT_EQ(shipped_loc->origin, OcioConfigOrigin::shipped);
    EXPECT_TRUE(std::filesystem::equivalent(shipped_loc->path, shipped()));
    {
        ScopedEnv env("OCIO", "/somewhere/env.ocio");
        auto r = resolve_ocio_config();
        ASSERT_TRUE(r.ok());
        EXPECT_EQ(r->origin, OcioConfigOrigin::environment);
        EXPECT_EQ(r->path, "/somewhere/env.ocio");
        auto o = resolve_ocio_config("/x/option.ocio");
        EXPECT_EQ(o->origin, OcioConfigOrigin::option);
        EXPECT_EQ(o->path, "/x/option.ocio");
        // $OCIO naming a missing file is an error, not a silent fallback to the shipped one.
        auto missing = OcioConfig::load_default();
        ASSERT_FALSE(missing.ok());
        EXPECT_EQ(missing.error().kind, ErrorKind::file_not_found);
        EXPECT_EQ(missing.error().path, "/somewhere/env.ocio");
    }
    ScopedEnv data("IMGTOOL_DATA_DIR", test::repo_path("data").c_str());
    auto via_data_dir = shipped_ocio_config_path();
    ASSERT_TRUE(via_data_dir.ok());
    EXPECT_TRUE(std::filesystem::equivalent(*via_data_dir, shipped()));
}

TEST(OcioWrapper, TypedErrors) {
    auto missing = OcioConfig::load("/nonexistent/config.ocio");
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().kind, ErrorKind::file_not_found);

    const auto dir = test::scratch_dir();
    const std::string bad = (dir / "bad.ocio").string();
    std::ofstream(bad) << "ocio_profile_version: 2\ncolorspaces: [this is: not, {valid\n";
    auto invalid = OcioConfig::load(bad);
    ASSERT_FALSE(invalid.ok());
    EXPECT_EQ(invalid.error().kind, ErrorKind::corrupt_data);
    EXPECT_THAT(invalid.error().message, HasSubstr("not a valid OpenColorIO config"));

    auto cfg = OcioConfig::load(shipped());
    ASSERT_TRUE(cfg.ok()) << cfg.error().describe();
    auto unknown = cfg->processor("srgb", "prophoto");
    ASSERT_FALSE(unknown.ok());
    EXPECT_EQ(unknown.error().kind, ErrorKind::invalid_argument);
    EXPECT_THAT(unknown.error().message, HasSubstr("'prophoto'"));
    EXPECT_THAT(unknown.error().message, HasSubstr("acescg"));  // lists the available spaces
}

TEST(OcioWrapper, AppliesToImagesAndPassesAlphaThrough) {
    auto cfg = OcioConfig::load(shipped());
    ASSERT_TRUE(cfg.ok());
    auto p = cfg->processor("srgb", "linear-srgb");
    ASSERT_TRUE(p.ok()) << p.error().describe();
    EXPECT_FALSE(p->is_noop());

    Image rgba = test::make_image(5, 3, 4, SampleType::float32);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x)
            for (int c = 0; c < 4; ++c) test::set_sample(rgba.view(), x, y, c, 0.1 * c + 0.05 * x + 0.02 * y);
    Image before = rgba.clone();
    ASSERT_TRUE(p->apply(rgba.view()).ok());
    for (int y = 0; y < 3; ++y) {
        for (int x = 0; x < 5; ++x) {
            for (int c = 0; c < 3; ++c) {
                const double v = test::sample_at(before.view(), x, y, c);
                EXPECT_NEAR(test::sample_at(rgba.view(), x, y, c), srgb_decode(v), 2e-6);
            }
            EXPECT_EQ(test::sample_at(rgba.view(), x, y, 3), test::sample_at(before.view(), x, y, 3));
        }
    }

    // uint8 source → float destination, alpha scaled by 1/255 and not transformed.
    Image u8 = test::make_image(4, 2, 4, SampleType::uint8);
    for (int x = 0; x < 4; ++x)
        for (int c = 0; c < 4; ++c) test::set_sample(u8.view(), x, 1, c, 60 * c + x);
    Image out = test::make_image(4, 2, 4, SampleType::float32);
    ASSERT_TRUE(p->apply(u8.view(), out.view()).ok());
    for (int x = 0; x < 4; ++x) {
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(test::sample_at(out.view(), x, 1, c), srgb_decode((60 * c + x) / 255.0), 2e-6);
        EXPECT_FLOAT_EQ(float(test::sample_at(out.view(), x, 1, 3)), (180 + x) / 255.0f);
    }

    Image grey = test::make_image(2, 2, 1, SampleType::float32);
    EXPECT_EQ(p->apply(grey.view()).error().kind, ErrorKind::invalid_argument);
    Image small = test::make_image(3, 2, 4, SampleType::float32);
    EXPECT_EQ(p->apply(u8.view(), small.view()).error().kind, ErrorKind::size_mismatch);
}

}  // namespace
}  // namespace imgtool::color
