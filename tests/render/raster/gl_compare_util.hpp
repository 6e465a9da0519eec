// What the OSMesa comparisons (gl_compare_test.cpp) share: the fixture that draws one scene on
// raster::Context and on OsMesaGl, the pixel comparison with its report (the first mismatching
// pixels with both values, and the image rows of coverage mismatches), window-coordinate set-up,
// the 1/256-pixel grid, a palette, a sphere mesh and the tolerance checks.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "apps/bench/osmesa_reference.hpp"
#include "render/raster/context.hpp"

namespace imgtool::render::raster {

using bench::OsMesaGl;
constexpr int kW = 256, kH = 256;  // powers of two: ortho(0, W, 0, H) maps the grid exactly

struct Renders {
    Image ours, mesa;
    std::vector<float> ours_depth, mesa_depth;
    RasterStats stats;
    std::uint64_t mesa_samples = 0;  // fragments passing the depth test (occlusion query)
};

class GlCompare : public ::testing::Test {
public:
    void SetUp() override {
        if (!OsMesaGl::available()) GTEST_SKIP() << "OSMesa not installed (Debian: libosmesa6-dev)";
    }

    // mesa_separate_specular: Mesa with LIGHT_MODEL_COLOR_CONTROL = SEPARATE_SPECULAR_COLOR
    // instead of GL's default SINGLE_COLOR (only to diagnose a lighting mismatch).
    template <class Scene>
    Renders render_both(Scene&& scene, ContextOptions options = {}, bool mesa_separate_specular = false) {
        Renders r;
        Context ours(kW, kH, options);
        scene(ours);
        ours.finish();
        r.stats = ours.stats();
        r.ours = ours.read_back_rgba();
        r.ours_depth = ours.read_depth();
        auto mesa = OsMesaGl::create(kW, kH);
        if (!mesa) {
            ADD_FAILURE() << mesa.error().message;
            return r;
        }
        (*mesa)->light_model_separate_specular(mesa_separate_specular);
        (*mesa)->begin_sample_count();
        scene(**mesa);
        r.mesa_samples = (*mesa)->end_sample_count();
        r.mesa = (*mesa)->read_back_rgba();
        r.mesa_depth = (*mesa)->read_depth();
        EXPECT_EQ((*mesa)->get_error(), GlError::no_error);
        EXPECT_EQ(ours.get_error(), GlError::no_error);
        return r;
    }
};

// ---- comparison of two renders ----
inline const float* px(const Image& im, int x, int y) { return im.row_as<float>(y) + 4 * x; }
inline bool covered(const Image& im, int x, int y) { return px(im, x, y)[3] > 0; }  // cleared to alpha 0

inline std::string rgba(const float* p) {
    char s[96];
    std::snprintf(s, sizeof s, "(%.4f %.4f %.4f %.4f)", p[0], p[1], p[2], p[3]);
    return s;
}

struct Diff {
    int only_ours = 0, only_mesa = 0, both = 0, over = 0;  // over: both cover, a channel > tol
    float max_channel = 0;
    std::string where;  // the first mismatches: image (x, row) (GL window y = 255 − row)
    std::map<int, int> rows_only_ours, rows_only_mesa;  // image row → pixels covered by one only
};

inline std::string rows(const std::map<int, int>& m) {
    std::string s;
    for (auto [row, n] : m) s += " " + std::to_string(row) + "×" + std::to_string(n);
    return s.empty() ? " none" : s;
}

inline Diff compare(const Image& a, const Image& b, float tol) {
    Diff d;
    if (a.empty() || b.empty()) return d;
    int listed = 0;
    auto note = [&](int x, int y, const char* what) {
        if (listed++ >= 10) return;
        d.where += "\n  (" + std::to_string(x) + "," + std::to_string(y) + ") " + what +
                   " ours=" + rgba(px(a, x, y)) + " mesa=" + rgba(px(b, x, y));
    };
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            const bool ca = covered(a, x, y), cb = covered(b, x, y);
            if (ca != cb) {
                ++(ca ? d.only_ours : d.only_mesa);
                ++(ca ? d.rows_only_ours : d.rows_only_mesa)[y];
                note(x, y, ca ? "only ours" : "only mesa");
                continue;
            }
            if (!ca) continue;
            ++d.both;
            float worst = 0;
            for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(px(a, x, y)[c] - px(b, x, y)[c]));
            d.max_channel = std::max(d.max_channel, worst);
            if (worst > tol) {
                ++d.over;
                note(x, y, "colour");
            }
        }
    }
    if (d.only_ours + d.only_mesa > 0)
        d.where += "\n  image rows × pixels only ours:" + rows(d.rows_only_ours) + "; only mesa:" + rows(d.rows_only_mesa);
    return d;
}

// Coverage exact; colours equal up to float rounding of the interpolation (1e-6: a constant
// colour interpolated with barycentric weights is off by a few ulp, llvmpipe's plane equations
// reproduce it exactly).
constexpr float kRounding = 1e-6f;

inline void expect_exact(const Renders& r) {
    const Diff d = compare(r.ours, r.mesa, kRounding);
    EXPECT_EQ(d.only_ours + d.only_mesa + d.over, 0)
        << d.only_ours << " pixels only ours, " << d.only_mesa << " only mesa, " << d.over
        << " of " << d.both << " common ones differ (max " << d.max_channel << "):" << d.where;
}

// ---- scene helpers (templates over raster::Context and OsMesaGl) ----
template <class GL>
void window_coordinates(GL& gl) {  // vertex (x, y) = window position, y up; z = 1 − 2·depth
    gl.viewport(0, 0, kW, kH);
    gl.clear_color(0, 0, 0, 0);
    gl.clear_depth(1);
    gl.clear(color_buffer_bit | depth_buffer_bit);
    gl.matrix_mode(MatrixMode::projection);
    gl.load_identity();
    gl.ortho(0, kW, 0, kH, -1, 1);
    gl.matrix_mode(MatrixMode::modelview);
    gl.load_identity();
}

inline float grid(double v) { return float(std::round(v * 256) / 256); }  // the 1/256-pixel grid

// A distinct fully opaque colour per index.
inline Vec4f palette(int i) {
    return {float((i * 37) % 11 + 1) / 12, float((i * 53) % 13 + 1) / 14, float((i * 29) % 7 + 1) / 8, 1};
}

struct Mesh {
    std::vector<float> positions, normals, colors;
    std::vector<std::uint32_t> indices;
};

// A latitude/longitude sphere of radius `r` (or its upper half: an open bowl), CCW outside.
inline Mesh sphere(float r, int nu, int nv, bool upper_half_only = false) {
    Mesh m;
    const int rows = upper_half_only ? nv / 2 : nv;
    for (int j = 0; j <= rows; ++j) {
        for (int i = 0; i <= nu; ++i) {
            const double u = 2 * std::numbers::pi * i / nu, v = std::numbers::pi * j / nv;
            const float n[3] = {float(std::sin(v) * std::cos(u)), float(std::cos(v)), float(std::sin(v) * std::sin(u))};
            for (int k = 0; k < 3; ++k) {
                m.positions.push_back(r * n[k]);
                m.normals.push_back(n[k]);
                m.colors.push_back(0.5f + 0.5f * n[k]);
            }
            m.colors.push_back(1);
        }
    }
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < nu; ++i) {
            const std::uint32_t a = j * (nu + 1) + i, b = a + 1, c = b + nu + 1, d = a + nu + 1;
            m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
        }
    }
    return m;
}

inline void expect_close(const Renders& r, float tol = 3.0f / 255, const std::string& hint = {}) {
    const Diff d = compare(r.ours, r.mesa, tol);
    const int allowed = std::max(2, d.both / 1000);
    EXPECT_LE(d.only_ours + d.only_mesa, allowed) << d.only_ours << " pixels only ours, " << d.only_mesa
                                                  << " only mesa (of " << d.both << "):" << d.where;
    EXPECT_EQ(d.over, 0) << d.over << " of " << d.both << " pixels differ by more than " << tol * 255
                         << "/255, max " << d.max_channel * 255 << "/255:" << d.where << hint;
    EXPECT_GT(d.both, 1000);  // the scene drew something
}

// When a lit scene differs, the same scene against Mesa in SEPARATE_SPECULAR_COLOR mode tells
// whether the difference is the colour sum: GL's default SINGLE_COLOR clamps e + a + d + s per
// vertex before interpolation (§2.14.1, §2.14.6); the separate mode interpolates the clamped
// specular sum apart and adds it per fragment (§3.10), which differs wherever a vertex sum > 1.
template <class Fixture, class Scene>
std::string specular_hint(Fixture& f, const Renders& r, Scene&& scene) {
    if (compare(r.ours, r.mesa, 3.0f / 255).over == 0) return {};
    const Renders s = f.render_both(scene, {}, true);
    const Diff d = compare(s.ours, s.mesa, 3.0f / 255);
    return "\n  against Mesa with SEPARATE_SPECULAR_COLOR: " + std::to_string(d.over) + " pixels over, max " +
           std::to_string(d.max_channel * 255) + "/255" +
           (d.over == 0 ? " -> ours sums the specular colour per fragment, GL's default is SINGLE_COLOR" : "");
}

// Lit pixels of `a` farther than one pixel (Chebyshev) from every lit pixel of `b`.
inline int strays(const Image& a, const Image& b, std::string& where) {
    int n = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            if (!covered(a, x, y)) continue;
            bool near = false;
            for (int dy = -1; dy <= 1 && !near; ++dy)
                for (int dx = -1; dx <= 1 && !near; ++dx) {
                    const int u = x + dx, v = y + dy;
                    near = u >= 0 && v >= 0 && u < kW && v < kH && covered(b, u, v);
                }
            if (!near && n++ < 10) where += " (" + std::to_string(x) + "," + std::to_string(y) + ")";
        }
    return n;
}

}  // namespace imgtool::render::raster
