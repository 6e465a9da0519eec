// The raster renderer of the shared scenes (see scene_renderer.hpp).
#include "render/raster/scene_renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>

#include "color/core/parallel.hpp"
#include "render/raster/framebuffer.hpp"
#include "render/raster/transform.hpp"
#include "render/scene/scene_json.hpp"
#include "render/scene/tessellate.hpp"
#include "render/scene/texture.hpp"

namespace imgtool::render::raster {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Float vertex arrays of one mesh, as draw_elements takes them.
struct DrawMesh {
    std::vector<float> pos, nrm, tex;
    Vec3 centre;  // of the bounding box (translucent meshes are sorted by it)
    std::vector<std::uint32_t> idx;
    int material = 0;
    bool closed = false;  // back faces can be culled
};

// A scene linearised for one camera: its view and projection and the meshes to draw.
struct Prepared {
    Mat4 view, proj;
    double near_plane = 0, far_plane = 0, aspect = 1, focus = 1;
    std::vector<DrawMesh> meshes;
};

DrawMesh to_draw(const TriangleMesh& m, bool closed) {
    DrawMesh d;
    d.material = m.material;
    d.closed = closed;
    d.pos.reserve(m.positions.size() * 3);
    Aabb box;
    for (const Vec3& p : m.positions) box.extend(p);
    d.centre = m.positions.empty() ? Vec3{0} : box.center();
    for (const Vec3& p : m.positions) d.pos.insert(d.pos.end(), {float(p.x), float(p.y), float(p.z)});
    for (const Vec3& n : m.normals) d.nrm.insert(d.nrm.end(), {float(n.x), float(n.y), float(n.z)});
    for (const auto& t : m.uv) d.tex.insert(d.tex.end(), {float(t[0]), float(t[1])});
    d.idx = m.indices;
    return d;
}

// Distance from the eye to the nearest point of a box (0 inside).
double box_distance(const Vec3& eye, const Aabb& b) {
    const Vec3 q = vmax(vmax(b.lo - eye, eye - b.hi), Vec3{0});
    return length(q);
}

Vec4f rgb1(const Vec3& c) { return {float(c.x), float(c.y), float(c.z), 1}; }

Status prepare_scene(const Scene& scene, const SceneRasterOptions& o, Prepared& prep, SceneRasterResult& out) {
    const Camera& cam = scene.camera;
    out.width = o.width > 0 ? o.width : cam.width;
    out.height = o.height > 0 ? o.height : cam.height;
    if (scene.lights.size() > std::size_t(kMaxLights))
        return make_error(ErrorKind::invalid_argument,
                          "the scene has " + std::to_string(scene.lights.size()) +
                              " lights; the rasterizer has OpenGL's " + std::to_string(kMaxLights) +
                              " (lights[8] and later cannot be drawn)");
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const Light& l = scene.lights[i];
        if (l.kind != LightKind::spot) continue;
        const double cutoff = std::acos(std::clamp(l.cutoff_cos, -1.0, 1.0)) * 180 / std::numbers::pi;
        if (cutoff > 90 + 1e-9 && cutoff < 180 - 1e-9)
            return make_error(ErrorKind::invalid_argument,
                              "lights[" + std::to_string(i) + "]: spot cutoff " + std::to_string(cutoff) +
                                  "° cannot be drawn by the rasterizer (OpenGL spot cutoffs are 0..90° or 180°)");
        if (l.exponent > 128)
            return make_error(ErrorKind::invalid_argument,
                              "lights[" + std::to_string(i) + "]: spot exponent " + std::to_string(l.exponent) +
                                  " cannot be drawn by the rasterizer (OpenGL allows 0..128)");
    }
    if (!valid_sample_count(o.msaa))
        return make_error(ErrorKind::invalid_argument, "--msaa must be 1, 2, 4, 8 or 16");
    // The framebuffer holds 37 bytes per sample (two RGBA float colours, depth, stencil).
    const double samples = double(out.width) * out.height * o.msaa;
    if (samples > double(1u << 27))
        return make_error(ErrorKind::limit_exceeded,
                          std::to_string(out.width) + "x" + std::to_string(out.height) + " with " +
                              std::to_string(o.msaa) + " samples needs " +
                              std::to_string(int(samples * 37 / 1e9 + 0.5)) +
                              " GB of framebuffer; the limit is 2^27 samples (5 GB): lower --msaa or the size");

    // ---- view: gluPerspective + gluLookAt of the tracer's pinhole camera ----
    Mat4& view = prep.view;
    Mat4& proj = prep.proj;
    if (!look_at_matrix(cam.eye, cam.look_at, cam.up, view))
        return make_error(ErrorKind::invalid_argument, "camera: eye, look_at and up do not define a view");
    // Near and far planes from the geometry: far reaches 50× beyond the farthest bounded object
    // (planes are cut there), near is half the distance to the nearest object (a quarter of a
    // plane's height above it), at least far · 1e-5 (float depth keeps ≥ 1e-3 relative
    // precision at that ratio).
    double dmin = INFINITY, dmax = 0;
    auto extend = [&](const Aabb& b) {
        dmin = std::min(dmin, box_distance(cam.eye, b));
        const Vec3 far_corner = vmax(vabs(b.lo - cam.eye), vabs(b.hi - cam.eye));
        dmax = std::max(dmax, length(far_corner));
    };
    for (const Sphere& s : scene.spheres) extend({s.center - Vec3{s.radius}, s.center + Vec3{s.radius}});
    for (const Box& b : scene.boxes) extend(b.box);
    for (const Polygon& p : scene.polygons) extend(p.bounds);
    for (const Triangle& t : scene.triangles)
        extend({vmin(vmin(t.p[0], t.p[1]), t.p[2]), vmax(vmax(t.p[0], t.p[1]), t.p[2])});
    for (const Quadric& q : scene.quadrics)
        if (q.clip.finite()) extend(q.clip);
    if (!(dmax > 0)) dmax = 10 * std::max(1.0, length(cam.look_at - cam.eye));
    // A plane's visible points lie at least its distance h from the eye, and within the view
    // frustum their depth along the view axis is rarely below h/4 (a floor seen from above).
    for (const Plane& p : scene.planes) {
        const double h = std::abs(dot(cam.eye - p.point, p.normal));
        if (h > 0) dmin = std::min(dmin, 0.5 * h);
    }
    const double far_plane = 50 * dmax;
    const double near_plane = std::max(far_plane * 1e-5, std::isfinite(dmin) && dmin > 0 ? 0.5 * dmin : far_plane * 1e-5);
    out.near_plane = near_plane;
    out.far_plane = far_plane;
    const double aspect = double(out.width) / double(out.height);
    if (!perspective_matrix(cam.fov_deg, aspect, near_plane, far_plane, proj))
        return make_error(ErrorKind::invalid_argument, "camera: field of view out of range");

    // ---- linearise ----
    const auto t_tess = Clock::now();
    TessellationView tv;
    tv.eye = cam.eye;
    tv.world_to_clip = proj * view;
    tv.far_distance = far_plane;
    tv.max_triangles = std::clamp<std::size_t>(std::size_t(16) * out.width * out.height, 2000, 200000);
    for (const Light& l : scene.lights) {
        if (l.kind == LightKind::directional) continue;
        tv.light_positions.push_back(l.position);
        const double c = std::clamp(l.cutoff_cos, -1.0, 1.0);
        tv.light_spread.push_back(l.kind == LightKind::spot && c > 0 ? std::sqrt(1 - c * c) / c : 1.0);
    }
    // World size of one pixel at distance d: d · 2·tan(fov/2) / height.
    const double pixel_at_1 = 2 * std::tan(cam.fov_deg * std::numbers::pi / 360) / out.height;
    auto error_at = [&](double d) { return std::max(1e-9, o.pixel_error * pixel_at_1 * std::max(d, near_plane)); };
    std::vector<DrawMesh>& meshes = prep.meshes;
    meshes.clear();
    out.objects.clear();
    out.notes.clear();
    prep.near_plane = near_plane;
    prep.far_plane = far_plane;
    prep.aspect = aspect;
    prep.focus = cam.focal_distance > 0 ? cam.focal_distance : length(cam.look_at - cam.eye);
    auto add = [&](const char* kind, int index, const TriangleMesh& m, bool closed, double err) {
        out.objects.push_back({kind, index, m.triangle_count(), err});
        if (m.triangle_count()) meshes.push_back(to_draw(m, closed));
    };
    for (std::size_t i = 0; i < scene.spheres.size(); ++i) {
        const Sphere& s = scene.spheres[i];
        const double err = error_at(length(s.center - cam.eye) - s.radius);
        add("sphere", int(i), tessellate_sphere(s, err), true, err);
    }
    for (std::size_t i = 0; i < scene.quadrics.size(); ++i) {
        const Quadric& q = scene.quadrics[i];
        const double err = error_at(q.clip.finite() ? box_distance(cam.eye, q.clip) : near_plane);
        const TriangleMesh mesh = tessellate_quadric(q, err, tv);
        if (mesh.triangle_count() == 0)
            out.notes.push_back("quadric " + std::to_string(i) + " has no triangles: outside the view, or not "
                                "linearised within the tessellation budget (a cone's apex far off)");
        add("quadric", int(i), mesh, false, err);
    }
    // A plane is flat (no geometric error): its cells are sized by angle instead, at most 16
    // pixels seen from the eye, and finer under the lights (render/scene/tessellate.hpp).
    for (std::size_t i = 0; i < scene.planes.size(); ++i) {
        const double cell_angle = 16 * pixel_at_1;
        add("plane", int(i), tessellate_plane(scene.planes[i], cell_angle, tv), false, 0);
    }
    for (std::size_t i = 0; i < scene.boxes.size(); ++i) add("box", int(i), tessellate_box(scene.boxes[i]), true, 0);
    for (std::size_t i = 0; i < scene.polygons.size(); ++i)
        add("polygon", int(i), triangulate_polygon(scene.polygons[i]), false, 0);
    // Triangles (meshes, parametric surfaces): runs of one material become one draw.
    for (std::size_t i = 0; i < scene.triangles.size();) {
        const int material = scene.triangles[i].material;
        std::size_t j = i;
        TriangleMesh m;
        m.material = material;
        for (; j < scene.triangles.size() && scene.triangles[j].material == material; ++j) {
            const Triangle& t = scene.triangles[j];
            const Vec3 fn = normalize(cross(t.p[1] - t.p[0], t.p[2] - t.p[0]));
            for (int k = 0; k < 3; ++k) {
                m.indices.push_back(std::uint32_t(m.positions.size()));
                m.positions.push_back(t.p[k]);
                m.normals.push_back(t.has_normals ? t.n[k] : fn);
                m.uv.push_back({t.uv[k][0], t.uv[k][1]});
            }
        }
        add("triangles", int(i), m, false, 0);
        i = j;
    }
    out.tessellate_s = since(t_tess);

    for (const Material& m : scene.materials) {
        if ((m.kr > 0 || m.kt > 0) &&
            std::none_of(out.notes.begin(), out.notes.end(), [](const std::string& s) { return s.rfind("kr", 0) == 0; }))
            out.notes.push_back("kr/kt (mirror and glass) surfaces are drawn with their local shading only: "
                                "a rasterizer has no reflected or refracted rays");
    }
    if (cam.aperture > 0)
        out.notes.push_back("the camera's thin lens (aperture > 0) is drawn as a pinhole: depth of field needs "
                            "the accumulation buffer (rasterizer part 2)");
    if (!scene.lights.empty() && (scene.spheres.size() + scene.boxes.size() + scene.quadrics.size() +
                                  scene.polygons.size() + scene.triangles.size()) > 0)
        out.notes.push_back("no shadows: a rasterizer has no shadow rays");

    return {};
}

// One texture object per image texture of the scene (shared, not copied).
std::vector<unsigned> setup_textures(Context& gl, const Scene& scene) {
    std::vector<unsigned> ids(scene.textures.size(), 0);
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        const Texture& t = scene.textures[i];
        if (t.kind != TextureKind::image || !t.levels) continue;
        ids[i] = gl.gen_texture();
        gl.bind_texture(ids[i]);
        gl.tex_image(std::make_shared<const Texture>(t));
        gl.tex_filter(t.sampler.min_filter, t.sampler.mag_filter);
        gl.tex_wrap(t.sampler.wrap_s, t.sampler.wrap_t);
        gl.tex_anisotropy(t.sampler.max_anisotropy);
    }
    return ids;
}

// A pass's camera offsets: sub-pixel jitter of the projection (pixels) and the eye moved on the
// lens (eye units, along the camera's right and up axes).
struct PassOffsets {
    double pixel_dx = 0, pixel_dy = 0, eye_dx = 0, eye_dy = 0;
};

// Clears and draws one pass of the prepared scene into gl.
void draw_scene(Context& gl, const Scene& scene, const Prepared& prep, const SceneRasterOptions& o,
                const std::vector<unsigned>& texture_ids, const PassOffsets& pass) {
    const int width = gl.width(), height = gl.height();
    gl.viewport(0, 0, width, height);
    gl.clear_color(float(scene.background.x), float(scene.background.y), float(scene.background.z), 1);
    gl.clear(color_buffer_bit | depth_buffer_bit);
    gl.enable(Capability::depth_test);
    gl.matrix_mode(MatrixMode::projection);
    gl.load_identity();
    if (pass.pixel_dx == 0 && pass.pixel_dy == 0 && pass.eye_dx == 0 && pass.eye_dy == 0) {
        gl.load_matrix(prep.proj);
    } else {
        // The accumulation buffer's jittered frustum (Haeberli & Akeley 1990): the window moves
        // by the sub-pixel offset and, for a lens sample, against the eye's offset scaled to the
        // near plane, so that the focal plane at distance `focus` stays where it was.
        const double n = prep.near_plane, t = n * std::tan(scene.camera.fov_deg * std::numbers::pi / 360);
        const double r = t * prep.aspect;
        const double dx = -(pass.pixel_dx * 2 * r / width + pass.eye_dx * n / prep.focus);
        const double dy = -(pass.pixel_dy * 2 * t / height + pass.eye_dy * n / prep.focus);
        gl.frustum(-r + dx, r + dx, -t + dy, t + dy, n, prep.far_plane);
    }
    gl.matrix_mode(MatrixMode::modelview);
    gl.load_identity();
    gl.translate(-pass.eye_dx, -pass.eye_dy, 0);  // the eye on the lens, in eye coordinates
    gl.mult_matrix(prep.view);
    gl.enable(Capability::lighting);
    gl.enable(Capability::normalize);
    gl.specular_model(o.lighting);
    gl.light_model_ambient(rgb1(scene.ambient));
    gl.light_model_local_viewer(true);
    gl.light_model_two_side(true);
    // The ray tracer's textures multiply kd and ka, not ks: GL's separate specular colour.
    gl.light_model_separate_specular(true);
    gl.shading(o.shading);
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const Light& l = scene.lights[i];
        const int n = int(i);
        gl.light_ambient(n, {0, 0, 0, 1});
        gl.light_diffuse(n, rgb1(l.color));
        gl.light_specular(n, rgb1(l.color));
        if (l.kind == LightKind::directional) {
            // GL's directional position points towards the light.
            gl.light_position(n, {float(-l.direction.x), float(-l.direction.y), float(-l.direction.z), 0});
            gl.light_attenuation(n, 1, 0, 0);
            gl.light_spot(n, {0, 0, -1}, 0, 180);
        } else {
            gl.light_position(n, {float(l.position.x), float(l.position.y), float(l.position.z), 1});
            gl.light_attenuation(n, float(l.att_c), float(l.att_l), float(l.att_q));
            if (l.kind == LightKind::spot) {
                const double cutoff = std::acos(std::clamp(l.cutoff_cos, -1.0, 1.0)) * 180 / std::numbers::pi;
                gl.light_spot(n, {float(l.direction.x), float(l.direction.y), float(l.direction.z)},
                              float(l.exponent), cutoff >= 180 - 1e-9 ? 180.0f : float(cutoff));
            } else {
                gl.light_spot(n, {0, 0, -1}, 0, 180);
            }
        }
        gl.enable_light(n);
    }
    // Opaque meshes first, then the translucent ones (material alpha < 1) back to front by the
    // distance of their centre from the eye, blended SRC_ALPHA / ONE_MINUS_SRC_ALPHA (the course's
    // Destination = (1 − Sα)·Destination + Sα·Source) without writing depth.
    std::vector<const DrawMesh*> order;
    for (const DrawMesh& m : prep.meshes)
        if (scene.materials[std::size_t(m.material)].alpha >= 1) order.push_back(&m);
    std::vector<std::pair<double, const DrawMesh*>> translucent;
    for (const DrawMesh& m : prep.meshes) {
        if (scene.materials[std::size_t(m.material)].alpha >= 1) continue;
        translucent.push_back({-length(m.centre - scene.camera.eye), &m});
    }
    std::stable_sort(translucent.begin(), translucent.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& t : translucent) order.push_back(t.second);
    for (const DrawMesh* mp : order) {
        const DrawMesh& m = *mp;
        const bool blended = scene.materials[std::size_t(m.material)].alpha < 1;
        if (blended) {
            gl.enable(Capability::blend);
            gl.blend_func(BlendFactor::src_alpha, BlendFactor::one_minus_src_alpha);
            gl.depth_mask(false);
        } else {
            gl.disable(Capability::blend);
            gl.depth_mask(true);
        }
        const Material& mat = scene.materials[std::size_t(m.material)];
        gl.material_ambient(Face::front_and_back, rgb1(mat.ka));
        gl.material_diffuse(Face::front_and_back, {float(mat.kd.x), float(mat.kd.y), float(mat.kd.z), float(mat.alpha)});
        gl.material_specular(Face::front_and_back, rgb1(mat.ks));
        gl.material_emission(Face::front_and_back, {0, 0, 0, 1});
        gl.material_shininess(Face::front_and_back, float(mat.shininess));
        if (m.closed) gl.enable(Capability::cull_face);
        else gl.disable(Capability::cull_face);
        gl.fragment_texture({});
        gl.disable(Capability::texture_2d);
        gl.disable(Capability::alpha_test);
        if (mat.texture >= 0) {
            const Texture& tex = scene.textures[std::size_t(mat.texture)];
            if (tex.kind == TextureKind::image && tex.levels) {
                // Image textures through the texture unit: the scene's sampler (mip-maps and
                // trilinear filtering by the level of detail), MODULATE on the primary colour
                // (kd and ka; the separate specular colour is added after), `scale` as the
                // texture matrix.
                gl.bind_texture(texture_ids[std::size_t(mat.texture)]);
                gl.tex_env(TexEnvMode::modulate);
                gl.enable(Capability::texture_2d);
                gl.matrix_mode(MatrixMode::texture);
                gl.load_identity();
                gl.scale(tex.uv_scale, tex.uv_scale, 1);
                gl.matrix_mode(MatrixMode::modelview);
                // Alpha-cut materials (billboards): MODULATE gives the fragment the texel's alpha
                // (the lit primary alpha is 1), the alpha test GEQUAL 0.5 discards the rest — the
                // ray tracer's cut (render/ray/intersect.cpp, alpha < 0.5 does not count).
                if (mat.alpha_test) {
                    gl.alpha_func(CompareFunc::gequal, 0.5f);
                    gl.enable(Capability::alpha_test);
                }
            } else {
                // Procedural (solid) checkers are evaluated per fragment at the world position.
                const Texture* t = &tex;
                gl.fragment_texture([t](const Vec3f& p, float s, float tt) {
                    const Vec3 c = sample_texture(*t, {p.x, p.y, p.z}, s, tt);
                    return Vec3f{float(c.x), float(c.y), float(c.z)};
                });
            }
        }
        gl.vertex_pointer(3, m.pos.data());
        gl.normal_pointer(m.nrm.data());
        if (!m.tex.empty()) gl.texcoord_pointer(2, m.tex.data());
        else gl.texcoord_pointer(2, nullptr);
        gl.draw_elements(Primitive::triangles, int(m.idx.size()), m.idx.data());
    }
    gl.disable(Capability::blend);
    gl.depth_mask(true);
    gl.finish();
}

void read_rgb(Context& gl, SceneRasterResult& out) {
    const Image img = gl.read_back_rgba();
    out.rgb.resize(std::size_t(out.width) * out.height * 3);
    for (int y = 0; y < out.height; ++y) {
        const float* row = img.row_as<float>(y);
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < 3; ++c) out.rgb[(std::size_t(y) * out.width + x) * 3 + c] = row[x * 4 + c];
    }
}

ContextOptions context_options(const SceneRasterOptions& o) {
    ContextOptions co;
    co.samples = o.msaa;
    co.threads = o.threads;
    co.simd = o.simd;
    return co;
}

Status state_error(Context& gl) {
    if (const GlError e = gl.get_error(); e != GlError::no_error)
        return make_error(ErrorKind::invalid_argument, std::string("rasterizer state error ") + gl_error_name(e));
    return {};
}

// The radical inverse of i in `base` (the Halton sequence), in [0, 1).
double halton(std::uint32_t i, std::uint32_t base) {
    double f = 1, r = 0;
    for (; i > 0; i /= base) {
        f /= base;
        r += f * double(i % base);
    }
    return r;
}

}  // namespace

Result<SceneRasterResult> render_scene_raster(const Scene& in, const SceneRasterOptions& o) {
    // The rasterizer draws world-space triangles: instanced meshes are copied out first.
    std::optional<Scene> flat;
    if (!in.instances.empty()) flat = without_instances(in);
    const Scene& scene = flat ? *flat : in;
    SceneRasterResult out;
    Prepared prep;
    if (Status st = prepare_scene(scene, o, prep, out); !st) return st.error();
    const auto t_draw = Clock::now();
    Context gl(out.width, out.height, context_options(o));
    out.threads = resolve_threads(o.threads);
    if (o.feedback) gl.feedback(o.feedback);
    draw_scene(gl, scene, prep, o, setup_textures(gl, scene), {});
    if (Status st = state_error(gl); !st) return st.error();
    out.draw_s = since(t_draw);
    out.stats = gl.stats();
    if (o.feedback) {
        gl.feedback(nullptr);
        return out;
    }
    read_rgb(gl, out);
    return out;
}

Result<SceneRasterResult> render_scene_raster_accum(const SceneDesc& desc, double frame,
                                                    const SceneRasterOptions& o, const AccumOptions& a) {
    if (a.passes < 1 || a.passes > 4096)
        return make_error(ErrorKind::invalid_argument, "--accum must be 1..4096 passes");
    const bool motion = a.shutter_close > a.shutter_open;
    auto first = scene_at_frame(desc, motion ? a.shutter_open : frame);
    if (!first) return first.error();
    SceneRasterResult out;
    Prepared prep;
    if (Status st = prepare_scene(*first, o, prep, out); !st) return st.error();
    const auto t_draw = Clock::now();
    Context gl(out.width, out.height, context_options(o));
    out.threads = resolve_threads(o.threads);
    const std::vector<unsigned> textures = setup_textures(gl, *first);
    gl.clear_accum(0, 0, 0, 0);
    gl.clear(accum_buffer_bit);
    const double aperture = first->camera.aperture;
    // The notes of a single frame say a thin lens is drawn as a pinhole: here it is not.
    std::erase_if(out.notes, [](const std::string& n) { return n.find("thin lens") != std::string::npos; });
    double tessellate_s = out.tessellate_s;
    for (int i = 0; i < a.passes; ++i) {
        // Pass i: sub-pixel jitter from the Halton sequence in bases 2 and 3, a lens point
        // (uniform on the disc of diameter `aperture`) from bases 5 and 7, a shutter time from
        // base 11 — deterministic, and well spread for any number of passes.
        const std::uint32_t k = std::uint32_t(i) + 1;
        PassOffsets pass;
        if (a.passes > 1) {
            pass.pixel_dx = halton(k, 2) - 0.5;
            pass.pixel_dy = halton(k, 3) - 0.5;
        }
        if (aperture > 0 && a.passes > 1) {
            const double r = 0.5 * aperture * std::sqrt(halton(k, 5)), phi = 2 * std::numbers::pi * halton(k, 7);
            pass.eye_dx = r * std::cos(phi);
            pass.eye_dy = r * std::sin(phi);
        }
        std::optional<Scene> moved;
        if (motion && i > 0) {
            auto at = scene_at_frame(desc, a.shutter_open + (a.shutter_close - a.shutter_open) * halton(k, 11));
            if (!at) return at.error();
            moved = std::move(*at);
            SceneRasterResult pass_out = out;
            if (Status st = prepare_scene(*moved, o, prep, pass_out); !st) return st.error();
            tessellate_s += pass_out.tessellate_s;
        }
        draw_scene(gl, moved ? *moved : *first, prep, o, textures, pass);
        gl.accum(AccumOp::accum, 1.0f / float(a.passes));
    }
    gl.accum(AccumOp::ret, 1.0f);
    if (Status st = state_error(gl); !st) return st.error();
    out.tessellate_s = tessellate_s;
    out.draw_s = since(t_draw);
    out.stats = gl.stats();
    out.passes = a.passes;
    read_rgb(gl, out);
    return out;
}

}  // namespace imgtool::render::raster
