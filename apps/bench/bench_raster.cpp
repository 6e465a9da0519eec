// The raster bench (see bench_raster.hpp).
#include "apps/bench/bench_raster.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <tuple>
#include <unordered_map>

#include "apps/bench/osmesa_reference.hpp"
#include "apps/cli.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"
#include "color/core/parallel.hpp"
#include "render/raster/context.hpp"
#include "render/scene/mesh.hpp"

namespace imgtool::bench {

namespace {

namespace raster = render::raster;
using render::Vec3;

// An indexed triangle mesh as GL's vertex arrays want it: 3 floats per position and normal.
struct ArrayMesh {
    std::string name;
    std::vector<float> positions, normals;
    std::vector<std::uint32_t> indices;  // 3 per triangle, counter-clockwise from outside
    render::Aabb bounds;
    std::size_t triangles() const { return indices.size() / 3; }
};

// The camera and the light of a frame: a perspective view framing the mesh's bounding sphere.
struct View {
    Vec3 eye, center, up{0, 1, 0};
    double fovy_deg = 40, near = 0.1, far = 10;
    raster::Vec4f light_position;  // world coordinates, w = 1 (positional)
    bool depth_test = true;        // off only to count every rasterized fragment (llvmpipe)
};

// The bounding sphere about the box centre (the farthest vertex) fills the frame's height.
View framing(const ArrayMesh& m) {
    View v;
    v.center = m.bounds.center();
    double r2 = 0;
    for (std::size_t i = 0; i + 2 < m.positions.size(); i += 3) {
        const Vec3 p{m.positions[i], m.positions[i + 1], m.positions[i + 2]};
        r2 = std::max(r2, render::dot(p - v.center, p - v.center));
    }
    const double r = std::sqrt(r2);
    const double distance = r / std::sin(v.fovy_deg * std::numbers::pi / 360.0);
    v.eye = v.center + render::normalize(Vec3{0.25, 0.3, 1}) * distance;
    v.near = std::max(1e-3 * distance, distance - 1.2 * r);
    v.far = distance + 1.2 * r;
    const Vec3 light = v.center + Vec3{-1.5 * r, 2.5 * r, 2.5 * r};
    v.light_position = {float(light.x), float(light.y), float(light.z), 1};
    return v;
}

// The frame, written once for raster::Context and OsMesaGl: state, then one draw_elements.
template <class GL>
void draw(GL& gl, const ArrayMesh& mesh, const View& v) {
    gl.viewport(0, 0, gl.width(), gl.height());
    if (v.depth_test) {
        gl.enable(raster::Capability::depth_test);
    } else {
        gl.disable(raster::Capability::depth_test);
    }
    gl.depth_func(raster::CompareFunc::less);
    gl.enable(raster::Capability::cull_face);
    gl.cull_face(raster::Face::back);
    gl.front_face(raster::FrontFace::ccw);
    gl.shade_model(raster::ShadeModel::smooth);
    gl.matrix_mode(raster::MatrixMode::projection);
    gl.load_identity();
    gl.perspective(v.fovy_deg, double(gl.width()) / gl.height(), v.near, v.far);
    gl.matrix_mode(raster::MatrixMode::modelview);
    gl.load_identity();
    gl.look_at(v.eye, v.center, v.up);
    gl.enable(raster::Capability::lighting);
    gl.enable_light(0);
    gl.light_position(0, v.light_position);  // by the view matrix into eye coordinates
    gl.light_ambient(0, {0.05f, 0.05f, 0.05f, 1});
    gl.light_diffuse(0, {1, 1, 1, 1});
    gl.light_specular(0, {1, 1, 1, 1});
    gl.material_ambient(raster::Face::front, {0.2f, 0.2f, 0.2f, 1});
    gl.material_diffuse(raster::Face::front, {0.8f, 0.65f, 0.5f, 1});
    gl.material_specular(raster::Face::front, {0.3f, 0.3f, 0.3f, 1});
    gl.material_shininess(raster::Face::front, 32);
    gl.vertex_pointer(3, mesh.positions.data());
    gl.normal_pointer(mesh.normals.data());
    gl.draw_elements(raster::Primitive::triangles, int(mesh.indices.size()), mesh.indices.data());
}

template <class GL>
void frame(GL& gl, const ArrayMesh& mesh, const View& v) {
    gl.clear_color(0.1f, 0.1f, 0.12f, 1);
    gl.clear(raster::color_buffer_bit | raster::depth_buffer_bit);
    draw(gl, mesh, v);
    gl.finish();
}

// The OBJ's triangles welded into shared vertices (equal position and normal).
Result<ArrayMesh> load_bunny(const std::string& path) {
    auto tris = render::load_obj(path, true, 0);
    if (!tris) return tris.error();
    struct KeyHash {
        std::size_t operator()(const std::array<float, 6>& k) const {
            std::size_t h = 0;
            for (float f : k) {
                std::uint32_t u;
                std::memcpy(&u, &f, 4);
                h = h * 0x9E3779B97F4A7C15ull + u;
            }
            return h;
        }
    };
    std::unordered_map<std::array<float, 6>, std::uint32_t, KeyHash> index_of;
    ArrayMesh m;
    m.name = "bunny";
    for (const render::Triangle& t : **tris) {
        for (int k = 0; k < 3; ++k) {
            const std::array<float, 6> key{float(t.p[k].x), float(t.p[k].y), float(t.p[k].z),
                                           float(t.n[k].x), float(t.n[k].y), float(t.n[k].z)};
            auto [it, fresh] = index_of.try_emplace(key, std::uint32_t(index_of.size()));
            if (fresh) {
                m.positions.insert(m.positions.end(), key.begin(), key.begin() + 3);
                m.normals.insert(m.normals.end(), key.begin() + 3, key.end());
                m.bounds.extend(t.p[k]);
            }
            m.indices.push_back(it->second);
        }
    }
    return m;
}

// A bumpy sphere F(u, v) = (1 + 0.04·sin 12u·sin 9v)·(sin v cos u, cos v, sin v sin u) on an
// nu × nv grid (u wraps; the pole rows' degenerate triangles are left out), normals
// ∂F/∂u × ∂F/∂v by central differences, which points outwards; ≈ `triangles` triangles.
ArrayMesh bumpy_sphere(int triangles) {
    const int nu = std::max(8, int(std::lround(std::sqrt(double(triangles))))), nv = std::max(4, nu / 2);
    auto f = [](double u, double v) {
        const double r = 1 + 0.04 * std::sin(12 * u) * std::sin(9 * v);
        return Vec3{r * std::sin(v) * std::cos(u), r * std::cos(v), r * std::sin(v) * std::sin(u)};
    };
    ArrayMesh m;
    m.name = "mesh";
    const double du = 2 * std::numbers::pi / nu, dv = std::numbers::pi / nv, h = 1e-5;
    for (int j = 0; j <= nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const double u = i * du, v = j * dv;
            const Vec3 p = f(u, v);
            Vec3 n = render::cross(f(u + h, v) - f(u - h, v), f(u, v + h) - f(u, v - h));
            n = render::length(n) > 1e-12 ? render::normalize(n) : render::normalize(p);  // poles
            m.positions.insert(m.positions.end(), {float(p.x), float(p.y), float(p.z)});
            m.normals.insert(m.normals.end(), {float(n.x), float(n.y), float(n.z)});
            m.bounds.extend(p);
        }
    }
    auto at = [nu](int i, int j) { return std::uint32_t(j * nu + i % nu); };
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (j > 0) m.indices.insert(m.indices.end(), {a, b, c});       // a = b on the top pole row
            if (j < nv - 1) m.indices.insert(m.indices.end(), {a, c, d});  // c = d on the bottom one
        }
    }
    return m;
}

struct ImageDiff {
    double psnr_db = 0, mean_abs = 0, max_abs = 0, fraction_over_2 = 0;  // in [0, 1] units
};

ImageDiff compare_images(const Image& a, const Image& b) {
    ImageDiff d;
    if (auto st = error_stats(a.view(), b.view())) {
        d.psnr_db = st->psnr_db;
        d.max_abs = st->max_abs_error;
    }
    if (a.width() != b.width() || a.height() != b.height() || a.empty()) return d;
    double sum = 0;
    std::size_t over = 0;
    for (int y = 0; y < a.height(); ++y) {
        const float* pa = a.row_as<float>(y);
        const float* pb = b.row_as<float>(y);
        for (int x = 0; x < a.width(); ++x) {
            float worst = 0;
            for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(pa[4 * x + c] - pb[4 * x + c]));
            for (int c = 0; c < 4; ++c) sum += std::abs(pa[4 * x + c] - pb[4 * x + c]);
            over += worst > 2.0f / 255;
        }
    }
    const double pixels = double(a.width()) * a.height();
    d.mean_abs = sum / (4 * pixels);
    d.fraction_over_2 = double(over) / pixels;
    return d;
}

// Warm-ups, then frames of both renderers alternately (ours, llvmpipe, ours, ...), so that a
// change of machine load during the bench hits both alike; median and min per renderer.
std::pair<Timing, Timing> time_alternately(const std::function<void()>& a, const std::function<void()>& b,
                                           const TimingOptions& o) {
    using clock = std::chrono::steady_clock;
    for (int i = 0; i < o.warmup_runs; ++i) {
        a();
        b();
    }
    std::vector<double> sa, sb;
    for (int i = 0; i < std::max(5, o.runs); ++i) {
        for (auto [op, out] : {std::pair{&a, &sa}, std::pair{&b, &sb}}) {
            const auto t0 = clock::now();
            (*op)();
            out->push_back(std::chrono::duration<double>(clock::now() - t0).count());
        }
    }
    auto timing = [](const std::vector<double>& s) {
        return Timing{median(s), *std::min_element(s.begin(), s.end()), *std::max_element(s.begin(), s.end()),
                      int(s.size())};
    };
    return {timing(sa), timing(sb)};
}

Status measure(const ArrayMesh& mesh, const RasterBenchOptions& o, int threads, Report& report,
               cli::Progress& progress) {
    const View view = framing(mesh);
    const double mtri = mesh.triangles() / 1e6;
    const std::string size = std::to_string(o.width) + "x" + std::to_string(o.height);

    progress.step(mesh.name);
    raster::ContextOptions copt;
    copt.threads = threads;
    raster::Context ours(o.width, o.height, copt);
    auto reference = OsMesaGl::create(o.width, o.height);
    Timing t_ours, t_mesa;
    if (reference) {
        std::tie(t_ours, t_mesa) = time_alternately([&] { frame(ours, mesh, view); },
                                                    [&] { frame(**reference, mesh, view); }, o.timing);
    } else {
        t_ours = time_operation([&] { frame(ours, mesh, view); }, o.timing);
    }
    // The stage times: the mean of a few more frames (counts are the same in every frame).
    constexpr int kStatFrames = 3;
    ours.reset_stats();
    for (int i = 0; i < kStatFrames; ++i) frame(ours, mesh, view);
    raster::RasterStats st = ours.stats();
    for (std::uint64_t* n : {&st.triangles_culled, &st.triangles_rasterized, &st.fragments_shaded,
                             &st.fragments_depth_rejected})
        *n /= kStatFrames;
    for (double* t : {&st.transform_s, &st.lighting_s, &st.setup_s, &st.raster_s}) *t /= kStatFrames;
    Image ours_image = ours.read_back_rgba();
    const std::uint64_t fragments = st.fragments_shaded + st.fragments_depth_rejected;

    // Two rows per mesh: the frame (triangles/s, stage times, image difference) and the fill
    // rate (fragments rasterized, i.e. shaded + depth-rejected, per second of frame time).
    Record r;
    r.area = "raster";
    r.input = mesh.name + " " + std::to_string(mesh.triangles()) + " tri";
    r.operation = "frame";
    r.variant = size + " " + std::to_string(threads) + "t";
    r.measured = {"imgtool raster", "Mtri/s", mtri / t_ours.median_s, t_ours};
    r.extra = {{"frame_ms_median", t_ours.median_s * 1e3},
               {"frame_ms_min", t_ours.min_s * 1e3},
               {"triangles_per_s", mesh.triangles() / t_ours.median_s},
               {"triangles_culled", st.triangles_culled},
               {"triangles_rasterized", st.triangles_rasterized},
               {"transform_ms", st.transform_s * 1e3},
               {"lighting_ms", st.lighting_s * 1e3},
               {"setup_ms", st.setup_s * 1e3},
               {"raster_ms", st.raster_s * 1e3},
               {"threads", threads}};
    Record fill = r;
    fill.operation = "fill";
    fill.measured = {"imgtool raster", "Mfrag/s", fragments / 1e6 / t_ours.median_s, t_ours};
    fill.extra = {{"fragments", fragments},
                  {"fragments_shaded", st.fragments_shaded},
                  {"fragments_depth_rejected", st.fragments_depth_rejected},
                  {"fill_rate_fragments_per_s", fragments / t_ours.median_s}};

    if (!reference) {
        r.extra["reference"] = reference.error().message;
    } else {
        OsMesaGl& gl = **reference;
        frame(gl, mesh, view);
        Image mesa_image = gl.read_back_rgba();
        // Counted by occlusion queries: every fragment llvmpipe rasterizes (depth test off, so
        // all pass), and the ones that pass the depth test in the real frame.
        View count_view = view;
        count_view.depth_test = false;
        gl.clear(raster::color_buffer_bit | raster::depth_buffer_bit);
        gl.begin_sample_count();
        draw(gl, mesh, count_view);
        const std::uint64_t mesa_fragments = gl.end_sample_count();
        gl.clear(raster::color_buffer_bit | raster::depth_buffer_bit);
        gl.begin_sample_count();
        draw(gl, mesh, view);
        const std::uint64_t mesa_passed = gl.end_sample_count();
        r.reference = Measurement{"llvmpipe (OSMesa)", "Mtri/s", mtri / t_mesa.median_s, t_mesa};
        r.extra["llvmpipe_frame_ms_median"] = t_mesa.median_s * 1e3;
        r.extra["llvmpipe_frame_ms_min"] = t_mesa.min_s * 1e3;
        r.extra["llvmpipe_triangles_per_s"] = mesh.triangles() / t_mesa.median_s;
        r.extra["llvmpipe_renderer"] = gl.renderer();
        const ImageDiff d = compare_images(ours_image, mesa_image);
        r.extra["image_psnr_db"] = d.psnr_db;
        r.extra["image_mean_abs_diff"] = d.mean_abs;
        r.extra["image_max_abs_diff"] = d.max_abs;
        r.extra["image_fraction_pixels_over_2_255"] = d.fraction_over_2;
        fill.reference = Measurement{"llvmpipe (OSMesa)", "Mfrag/s", mesa_fragments / 1e6 / t_mesa.median_s, t_mesa};
        fill.extra["llvmpipe_fragments"] = mesa_fragments;
        fill.extra["llvmpipe_fragments_depth_passed"] = mesa_passed;
        fill.extra["llvmpipe_fill_rate_fragments_per_s"] = mesa_fragments / t_mesa.median_s;
        if (!o.save_dir.empty()) {
            if (auto s = write_image(o.save_dir + "/" + mesh.name + "_llvmpipe.png", mesa_image.view()); !s) return s;
        }
    }
    if (!o.save_dir.empty()) {
        if (auto s = write_image(o.save_dir + "/" + mesh.name + "_imgtool.png", ours_image.view()); !s) return s;
    }
    report.add(std::move(r));
    report.add(std::move(fill));
    return {};
}

// The fill-rate rows (issue 14): `layers` full-screen quads per frame, textured with a 256×256
// RGBA image under MODULATE — bilinear (LINEAR, magnified 4×: one level) and trilinear
// (LINEAR_MIPMAP_LINEAR, the texture repeated 16× so that it is minified) — and the same with
// SRC_ALPHA / ONE_MINUS_SRC_ALPHA blending; depth test off. Pixels/s = W·H·layers / frame time.
struct FillCase {
    const char* name;
    render::MinFilter min;
    float repeats;
    bool blend;
};

template <class GL>
void fill_frame(GL& gl, unsigned texture, const FillCase& c, int layers) {
    gl.viewport(0, 0, gl.width(), gl.height());
    gl.clear_color(0.1f, 0.1f, 0.12f, 1);
    gl.clear(raster::color_buffer_bit);
    gl.disable(raster::Capability::depth_test);
    gl.disable(raster::Capability::lighting);
    gl.disable(raster::Capability::cull_face);
    gl.matrix_mode(raster::MatrixMode::projection);
    gl.load_identity();
    gl.matrix_mode(raster::MatrixMode::modelview);
    gl.load_identity();
    gl.bind_texture(texture);
    gl.tex_filter(c.min, render::MagFilter::linear);
    gl.tex_wrap(render::TextureWrap::repeat, render::TextureWrap::repeat);
    gl.tex_env(raster::TexEnvMode::modulate);
    gl.enable(raster::Capability::texture_2d);
    if (c.blend) {
        gl.enable(raster::Capability::blend);
        gl.blend_func(raster::BlendFactor::src_alpha, raster::BlendFactor::one_minus_src_alpha);
    } else {
        gl.disable(raster::Capability::blend);
    }
    for (int i = 0; i < layers; ++i) {
        gl.color(1, 1 - 0.05f * i, 0.9f, 0.6f);
        gl.begin(raster::Primitive::quads);
        gl.texcoord(0, 0); gl.vertex(-1, -1, 0);
        gl.texcoord(c.repeats, 0); gl.vertex(1, -1, 0);
        gl.texcoord(c.repeats, c.repeats); gl.vertex(1, 1, 0);
        gl.texcoord(0, c.repeats); gl.vertex(-1, 1, 0);
        gl.end();
    }
    gl.disable(raster::Capability::blend);
    gl.disable(raster::Capability::texture_2d);
    gl.finish();
}

Status measure_fill(const RasterBenchOptions& o, int threads, Report& report, cli::Progress& progress) {
    constexpr int kLayers = 4, kSize = 256;
    std::vector<float> tex;
    tex.reserve(std::size_t(kSize) * kSize * 4);
    for (int j = 0; j < kSize; ++j)
        for (int i = 0; i < kSize; ++i) {
            const bool cell = ((i / 16) + (j / 16)) % 2;
            tex.insert(tex.end(), {cell ? 0.9f : 0.2f, float(i) / kSize, float(j) / kSize, cell ? 1.0f : 0.5f});
        }
    raster::ContextOptions copt;
    copt.threads = threads;
    raster::Context ours(o.width, o.height, copt);
    const unsigned ours_tex = ours.gen_texture();
    ours.bind_texture(ours_tex);
    ours.tex_image_2d(kSize, kSize, tex.data());
    auto reference = OsMesaGl::create(o.width, o.height);
    unsigned mesa_tex = 0;
    if (reference) {
        mesa_tex = (*reference)->gen_texture();
        (*reference)->bind_texture(mesa_tex);
        (*reference)->tex_image_2d(kSize, kSize, tex.data());
    }
    const double mpix = double(o.width) * o.height * kLayers / 1e6;
    const FillCase cases[] = {{"bilinear", render::MinFilter::linear, 0.25f, false},
                              {"trilinear", render::MinFilter::linear_mipmap_linear, 16, false},
                              {"bilinear+blend", render::MinFilter::linear, 0.25f, true},
                              {"trilinear+blend", render::MinFilter::linear_mipmap_linear, 16, true}};
    for (const FillCase& c : cases) {
        progress.step(std::string("fill ") + c.name);
        Timing t_ours, t_mesa;
        if (reference) {
            std::tie(t_ours, t_mesa) = time_alternately([&] { fill_frame(ours, ours_tex, c, kLayers); },
                                                        [&] { fill_frame(**reference, mesa_tex, c, kLayers); }, o.timing);
        } else {
            t_ours = time_operation([&] { fill_frame(ours, ours_tex, c, kLayers); }, o.timing);
        }
        Record r;
        r.area = "raster";
        r.input = std::to_string(kLayers) + " full-screen quads, 256x256 texture";
        r.operation = "fill";
        r.variant = std::string(c.name) + " " + std::to_string(o.width) + "x" + std::to_string(o.height) + " " +
                    std::to_string(threads) + "t";
        r.measured = {"imgtool raster", "Mpix/s", mpix / t_ours.median_s, t_ours};
        r.extra = {{"frame_ms_median", t_ours.median_s * 1e3}, {"frame_ms_min", t_ours.min_s * 1e3}, {"threads", threads}};
        if (reference) {
            r.reference = Measurement{"llvmpipe (OSMesa)", "Mpix/s", mpix / t_mesa.median_s, t_mesa};
            r.extra["llvmpipe_frame_ms_median"] = t_mesa.median_s * 1e3;
            const Image a = ours.read_back_rgba(), b = (*reference)->read_back_rgba();
            const ImageDiff d = compare_images(a, b);
            r.extra["image_psnr_db"] = d.psnr_db;
            r.extra["image_fraction_pixels_over_2_255"] = d.fraction_over_2;
        } else {
            r.extra["reference"] = reference.error().message;
        }
        report.add(std::move(r));
    }
    return {};
}

}  // namespace

Result<Report> run_raster_bench(const RasterBenchOptions& o) {
    const int threads = resolve_threads(o.threads);
    // llvmpipe reads LP_NUM_THREADS when the process creates its first OSMesa context.
    if (!OsMesaGl::available()) {
        cli::warn("bench raster: OSMesa not installed; measuring the rasterizer alone");
    } else if (!OsMesaGl::set_threads(threads)) {
        cli::warn("bench raster: llvmpipe already runs with " + std::to_string(OsMesaGl::threads()) +
                  " threads, not " + std::to_string(threads));
    }
    Report report;
    cli::Progress progress("bench raster", (o.skip_bunny ? 0 : 1) + (o.skip_mesh ? 0 : 1) + (o.skip_fill ? 0 : 4));
    if (!o.skip_bunny) {
        auto bunny = load_bunny(o.bunny);
        if (!bunny) return bunny.error();
        if (auto st = measure(*bunny, o, threads, report, progress); !st) return st.error();
    }
    if (!o.skip_mesh) {
        const ArrayMesh mesh = bumpy_sphere(o.mesh_triangles);
        if (auto st = measure(mesh, o, threads, report, progress); !st) return st.error();
    }
    if (!o.skip_fill) {
        if (auto st = measure_fill(o, threads, report, progress); !st) return st.error();
    }
    return report;
}

}  // namespace imgtool::bench
