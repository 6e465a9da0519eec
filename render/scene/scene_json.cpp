// JSON scene parser (format: render/scene/SCENE.md). Values are read through a small checker that
// carries the JSON path, so every error says where it is.
#include "render/scene/scene_json.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "color/core/file_io.hpp"
#include "render/scene/mesh.hpp"
#include "render/scene/scene_fields.hpp"
#include "render/scene/polygon.hpp"
#include "render/scene/simulation_json.hpp"
#include "render/scene/texture.hpp"

namespace imgtool::render {

namespace {

using namespace scene_fields;

// "filter", "mipmap" and "wrap" of an image texture as OpenGL sampler state (SCENE.md,
// "Textures"): nearest → NEAREST, or NEAREST_MIPMAP_NEAREST with "mipmap"; bilinear → LINEAR, or
// LINEAR_MIPMAP_NEAREST with "mipmap"; trilinear → LINEAR_MIPMAP_LINEAR, which needs the
// mip-maps. Magnification: NEAREST for nearest, LINEAR otherwise.
SamplerState image_sampler(const json& j, const std::string& path) {
    SamplerState s;
    const std::string f = string(j, "filter", path, "bilinear");
    const bool trilinear = f == "trilinear";
    if (f != "nearest" && f != "bilinear" && !trilinear)
        fail(key_path(path, "filter"), "expected \"nearest\", \"bilinear\" or \"trilinear\"");
    const bool mipmap = boolean(j, "mipmap", path, trilinear);
    if (trilinear && !mipmap)
        fail(key_path(path, "mipmap"), "\"trilinear\" filters between mip-map levels (needs true)");
    if (f == "nearest") {
        s.mag_filter = MagFilter::nearest;
        s.min_filter = mipmap ? MinFilter::nearest_mipmap_nearest : MinFilter::nearest;
    } else {
        s.mag_filter = MagFilter::linear;
        s.min_filter = trilinear ? MinFilter::linear_mipmap_linear
                       : mipmap  ? MinFilter::linear_mipmap_nearest
                                 : MinFilter::linear;
    }
    const std::string w = string(j, "wrap", path, "repeat");
    if (w == "repeat") s.wrap_s = TextureWrap::repeat;
    else if (w == "clamp") s.wrap_s = TextureWrap::clamp_to_edge;
    else if (w == "mirror") s.wrap_s = TextureWrap::mirrored_repeat;
    else fail(key_path(path, "wrap"), "expected \"repeat\", \"clamp\" or \"mirror\"");
    s.wrap_t = s.wrap_s;
    if (j.contains("anisotropy")) s.max_anisotropy = integer(j["anisotropy"], key_path(path, "anisotropy"), 1, 16);
    return s;
}

struct Parser {
    SceneDesc desc;
    std::string base_dir;
    std::map<std::string, int> materials, textures, models;
    std::map<std::string, std::shared_ptr<const CompactMesh>> mesh_cache;
    std::map<std::string, const json*> model_json;
    std::set<std::string> models_in_progress;
    // Billboard materials by (named material or -1 for the default, texture): made once each.
    std::map<std::pair<int, int>, int> billboard_materials;

    std::string resolve(const std::string& file) const {
        std::filesystem::path p(file);
        if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
        return p.lexically_normal().string();
    }

    void camera(const json& j, const std::string& path) {
        check_keys(j, path, {"eye", "look_at", "up", "fov", "width", "height", "aperture", "focal_distance"});
        Camera& c = desc.base.camera;
        c.eye = req_vec3(j, "eye", path);
        c.look_at = req_vec3(j, "look_at", path);
        c.up = opt_vec3(j, "up", path, {0, 1, 0});
        c.fov_deg = opt_number(j, "fov", path, 45, range::degrees);
        if (!(c.fov_deg > 0 && c.fov_deg < 180)) fail(key_path(path, "fov"), "expected degrees in (0, 180)");
        if (j.contains("width")) c.width = integer(j["width"], key_path(path, "width"), 1, 16384);
        if (j.contains("height")) c.height = integer(j["height"], key_path(path, "height"), 1, 16384);
        c.aperture = opt_number(j, "aperture", path, 0, range::coordinate);
        c.focal_distance = opt_number(j, "focal_distance", path, 0, range::coordinate);
        if (c.aperture < 0) fail(key_path(path, "aperture"), "must be >= 0");
        if (c.focal_distance < 0) fail(key_path(path, "focal_distance"), "must be >= 0");
        Vec3 w = c.look_at - c.eye;
        if (!(length(w) > 0)) fail(path, "eye and look_at coincide");
        if (!(length(cross(w, c.up)) > 1e-12 * length(w) * length(c.up)))
            fail(key_path(path, "up"), "up is parallel to the viewing direction");
    }

    void texture(const std::string& name, const json& j, const std::string& path) {
        Texture t;
        std::string type = string(j, "type", path);
        if (type == "checker") {
            check_keys(j, path, {"type", "color_a", "color_b", "scale", "space"});
            t.kind = TextureKind::checker;
            t.color_a = color(j, "color_a", path, Vec3(1));
            t.color_b = color(j, "color_b", path, Vec3(0));
            t.scale = opt_number(j, "scale", path, 1, range::checker_scale);
            std::string space = string(j, "space", path, "world");
            if (space != "world" && space != "uv") fail(key_path(path, "space"), "expected \"world\" or \"uv\"");
            t.use_uv = space == "uv";
        } else if (type == "image") {
            check_keys(j, path, {"type", "file", "filter", "mipmap", "wrap", "scale", "anisotropy"});
            // The keys first: a typo should not cost decoding the image.
            t.sampler = image_sampler(j, path);
            t.uv_scale = opt_number(j, "scale", path, 1, range::uv_scale);
            std::string file = resolve(string(j, "file", path));
            if (auto st = load_image_texture(file, t); !st)
                fail(key_path(path, "file"), st.error().describe(), st.error().kind);
            // Texels multiply kd and ka like colours do (a float EXR may hold anything); alpha
            // weighs blending. The pyramid's levels are averages of level 0, so within its range.
            const std::vector<float>& texels = t.levels->front().rgba;
            for (std::size_t i = 0; i < texels.size(); ++i) {
                const float v = texels[i];
                if (i % 4 == 3) {
                    if (!(v >= 0 && v <= 1))
                        fail(key_path(path, "file"), "alpha values must be in [0, 1]");
                } else if (!(v >= range::colour.lo && v <= range::colour.hi)) {
                    fail(key_path(path, "file"),
                         "texel values must be in " + describe(range::colour));
                }
            }
        } else {
            fail(key_path(path, "type"), "unknown texture type \"" + type + "\" (checker, image)");
        }
        textures[name] = int(desc.base.textures.size());
        desc.base.textures.push_back(std::move(t));
    }

    void material(const std::string& name, const json& j, const std::string& path) {
        check_keys(j, path, {"ka", "kd", "ks", "shininess", "kr", "kt", "ior", "texture", "alpha"});
        Material m;
        m.name = name;
        m.ka = color(j, "ka", path, m.ka);
        m.kd = color(j, "kd", path, m.kd);
        m.ks = color(j, "ks", path, m.ks);
        m.shininess = opt_number(j, "shininess", path, m.shininess, range::exponent);
        m.kr = opt_number(j, "kr", path, 0, range::unit);
        m.kt = opt_number(j, "kt", path, 0, range::unit);
        m.ior = opt_number(j, "ior", path, 1, range::ior);
        m.alpha = opt_number(j, "alpha", path, 1, range::unit);
        // Energy: a surface does not send on more than it receives, so a path's weight never
        // grows and radiance stays within (depth + 1)·(largest local term) (SCENE.md, "Bounds").
        if (m.kr + m.kt > 1) fail(path, "kr + kt must be <= 1");
        if (j.contains("texture")) {
            std::string t = string(j, "texture", path);
            auto it = textures.find(t);
            if (it == textures.end()) fail(key_path(path, "texture"), "unknown texture \"" + t + "\"");
            m.texture = it->second;
        }
        materials[name] = int(desc.base.materials.size());
        desc.base.materials.push_back(m);
    }

    void light(const json& j, const std::string& path) {
        Light l;
        std::string type = string(j, "type", path);
        const double intensity = opt_number(j, "intensity", path, 1, range::intensity);
        l.color = color(j, "color", path, Vec3(1)) * intensity;
        auto attenuation = [&] {
            if (!j.contains("attenuation")) return;
            const std::string ap = key_path(path, "attenuation");
            const json& a = j["attenuation"];
            if (!a.is_array() || a.size() != 3) fail(ap, "expected [constant, linear, quadratic]");
            // The constant term bounds 1/(c + l·d + q·d²) also where the light touches a surface.
            l.att_c = number(a[0], index_path(ap, 0), range::attenuation_constant);
            l.att_l = number(a[1], index_path(ap, 1), range::attenuation);
            l.att_q = number(a[2], index_path(ap, 2), range::attenuation);
        };
        if (type == "point") {
            check_keys(j, path, {"type", "position", "color", "intensity", "attenuation"});
            l.kind = LightKind::point;
            l.position = req_vec3(j, "position", path);
            attenuation();
        } else if (type == "directional") {
            check_keys(j, path, {"type", "direction", "color", "intensity"});
            l.kind = LightKind::directional;
            Vec3 d = req_vec3(j, "direction", path);
            if (!(length(d) > 0)) fail(key_path(path, "direction"), "zero vector");
            l.direction = normalize(d);
        } else if (type == "spot") {
            check_keys(j, path, {"type", "position", "direction", "cutoff_deg", "exponent", "color", "intensity", "attenuation"});
            l.kind = LightKind::spot;
            l.position = req_vec3(j, "position", path);
            Vec3 d = req_vec3(j, "direction", path);
            if (!(length(d) > 0)) fail(key_path(path, "direction"), "zero vector");
            l.direction = normalize(d);
            double cut = req_number(j, "cutoff_deg", path, range::degrees);
            if (!(cut > 0 && cut <= 180)) fail(key_path(path, "cutoff_deg"), "expected degrees in (0, 180]");
            l.cutoff_cos = std::cos(radians(cut));
            l.exponent = opt_number(j, "exponent", path, 1, range::exponent);
            attenuation();
        } else {
            fail(key_path(path, "type"), "unknown light type \"" + type + "\" (point, directional, spot)");
        }
        desc.base.lights.push_back(l);
    }

    Mat4 transform(const json& j, const std::string& path) {
        if (!j.is_array()) fail(path, "expected an array of transform steps");
        Mat4 m;
        for (std::size_t i = 0; i < j.size(); ++i) {
            const std::string p = index_path(path, i);
            const json& s = j[i];
            if (!s.is_object() || s.size() != 1)
                fail(p, "expected an object with one of translate, rotate, scale, matrix");
            Mat4 step;
            if (s.contains("translate")) {
                step = Mat4::translate(vec3(s["translate"], p + ".translate"));
            } else if (s.contains("scale")) {
                const json& v = s["scale"];
                step = Mat4::scale(v.is_number() ? Vec3(number(v, p + ".scale", range::scale))
                                                  : vec3(v, p + ".scale", range::scale));
            } else if (s.contains("rotate")) {
                const json& r = s["rotate"];
                check_keys(r, p + ".rotate", {"axis", "angle_deg"});
                Vec3 axis = req_vec3(r, "axis", p + ".rotate");
                if (!(length(axis) > 0)) fail(p + ".rotate.axis", "zero vector");
                step = Mat4::rotate(axis, radians(req_number(r, "angle_deg", p + ".rotate", range::degrees)));
            } else if (s.contains("matrix")) {
                const json& a = s["matrix"];
                if (!a.is_array() || a.size() != 16) fail(p + ".matrix", "expected 16 numbers (row-major 4x4)");
                for (int k = 0; k < 16; ++k) step.m[k] = number(a[k], index_path(p + ".matrix", k), range::coordinate);
                if (step(3, 0) != 0 || step(3, 1) != 0 || step(3, 2) != 0 || step(3, 3) != 1)
                    fail(p + ".matrix", "last row must be 0 0 0 1 (affine)");
            } else {
                fail(key_path(p, s.begin().key()), "unknown transform step (translate, rotate, scale, matrix)");
            }
            if (!(std::abs(step.det3()) > 1e-300)) fail(p, "singular transform");
            m = step * m;  // later steps apply after earlier ones
        }
        return m;
    }

    std::vector<TransformKey> keyframes(const json& j, const std::string& path) {
        if (!j.is_array() || j.empty()) fail(path, "expected a non-empty array of keyframes");
        std::vector<TransformKey> keys;
        for (std::size_t i = 0; i < j.size(); ++i) {
            const std::string p = index_path(path, i);
            check_keys(j[i], p, {"frame", "translate", "rotate", "scale"});
            TransformKey k;
            k.frame = req_number(j[i], "frame", p, range::frame);
            if (!keys.empty() && !(k.frame > keys.back().frame)) fail(key_path(p, "frame"), "frames must increase");
            k.translate = opt_vec3(j[i], "translate", p, Vec3(0));
            if (j[i].contains("scale")) {
                const json& v = j[i]["scale"];
                k.scale = v.is_number() ? Vec3(number(v, p + ".scale", range::scale)) : vec3(v, p + ".scale", range::scale);
                if (k.scale.x == 0 || k.scale.y == 0 || k.scale.z == 0) fail(p + ".scale", "singular scale");
            }
            if (j[i].contains("rotate")) {
                const json& r = j[i]["rotate"];
                check_keys(r, p + ".rotate", {"axis", "angle_deg"});
                k.rotate_axis = req_vec3(r, "axis", p + ".rotate");
                if (!(length(k.rotate_axis) > 0)) fail(p + ".rotate.axis", "zero vector");
                k.rotate_deg = req_number(r, "angle_deg", p + ".rotate", range::degrees);
            }
            keys.push_back(k);
        }
        return keys;
    }

    int material_ref(const json& j, const std::string& path) {
        if (!j.contains("material")) {
            auto it = materials.find("default");
            if (it != materials.end()) return it->second;
            materials["default"] = int(desc.base.materials.size());
            Material m;
            m.name = "default";
            desc.base.materials.push_back(m);
            return materials["default"];
        }
        std::string name = string(j, "material", path);
        auto it = materials.find(name);
        if (it == materials.end()) fail(key_path(path, "material"), "unknown material \"" + name + "\"");
        return it->second;
    }

    LocalShape shape(const json& j, const std::string& path, const std::string& type);
    LocalShape billboard(const json& j, const std::string& path);
    // Adds the object to `node` (shapes directly; transforms/keyframes/groups/instances as
    // child nodes).
    void object(const json& j, const std::string& path, int node, int depth = 0);
    int model(const std::string& name, const std::string& path, int depth);
};

// A billboard (SCENE.md, "Billboards"): validated here, turned into a camera-facing quad when a
// frame is flattened. Its material is a copy of the named one (default ka = kd = 1, ks = 0) with
// the billboard's texture and the alpha test on.
LocalShape Parser::billboard(const json& j, const std::string& path) {
    check_keys(j, path, {"type", "material", "transform", "keyframes", "position", "size", "texture", "axis"});
    LocalShape s;
    s.path = path;
    s.kind = PrimKind::triangle;
    s.is_billboard = true;
    LocalShape::Billboard& b = s.billboard;
    b.position = req_vec3(j, "position", path);
    if (!j.contains("size")) fail(key_path(path, "size"), "missing (a number or [width, height])");
    const json& sz = j["size"];
    const std::string sp = key_path(path, "size");
    if (sz.is_array()) {
        if (sz.size() != 2) fail(sp, "expected a number or [width, height]");
        b.width = number(sz[0], index_path(sp, 0), range::coordinate);
        b.height = number(sz[1], index_path(sp, 1), range::coordinate);
        if (!(b.width > 0)) fail(index_path(sp, 0), "must be > 0");
        if (!(b.height > 0)) fail(index_path(sp, 1), "must be > 0");
    } else {
        b.width = b.height = number(sz, sp, range::coordinate);
        if (!(b.width > 0)) fail(sp, "must be > 0");
    }
    const std::string axis = string(j, "axis", path, "cylindrical");
    if (axis != "cylindrical" && axis != "spherical")
        fail(key_path(path, "axis"), "expected \"cylindrical\" or \"spherical\"");
    b.spherical = axis == "spherical";
    const std::string tn = string(j, "texture", path);
    auto ti = textures.find(tn);
    if (ti == textures.end()) fail(key_path(path, "texture"), "unknown texture \"" + tn + "\"");
    if (desc.base.textures[std::size_t(ti->second)].kind != TextureKind::image)
        fail(key_path(path, "texture"), "texture \"" + tn + "\" is not an image texture (billboards are cut by its alpha)");
    int base = -1;
    if (j.contains("material")) {
        const std::string mn = string(j, "material", path);
        auto mi = materials.find(mn);
        if (mi == materials.end()) fail(key_path(path, "material"), "unknown material \"" + mn + "\"");
        base = mi->second;
    }
    auto [it, fresh] = billboard_materials.try_emplace({base, ti->second}, int(desc.base.materials.size()));
    if (fresh) {
        Material m;
        if (base >= 0) {
            m = desc.base.materials[std::size_t(base)];
        } else {
            m.ka = Vec3(1);
            m.kd = Vec3(1);
            m.ks = Vec3(0);
        }
        m.name = "billboard:" + (base >= 0 ? m.name : std::string("default")) + ":" + tn;
        m.texture = ti->second;
        m.alpha_test = true;
        desc.base.materials.push_back(m);
    }
    b.material = it->second;
    return s;
}

LocalShape Parser::shape(const json& j, const std::string& path, const std::string& type) {
    if (type == "billboard") return billboard(j, path);
    LocalShape s;
    s.path = path;
    const int mat = material_ref(j, path);
    if (type == "sphere") {
        check_keys(j, path, {"type", "name", "material", "transform", "keyframes", "center", "radius"});
        s.kind = PrimKind::sphere;
        s.sphere = {req_vec3(j, "center", path), req_number(j, "radius", path, range::coordinate), mat};
        if (!(s.sphere.radius > 0)) fail(key_path(path, "radius"), "must be > 0");
    } else if (type == "plane") {
        check_keys(j, path, {"type", "name", "material", "transform", "keyframes", "point", "normal"});
        s.kind = PrimKind::plane;
        Vec3 n = req_vec3(j, "normal", path);
        if (!(length(n) > 0)) fail(key_path(path, "normal"), "zero vector");
        s.plane = {opt_vec3(j, "point", path, Vec3(0)), normalize(n), mat};
    } else if (type == "box") {
        check_keys(j, path, {"type", "material", "transform", "keyframes", "min", "max"});
        s.kind = PrimKind::box;
        s.box.box.lo = req_vec3(j, "min", path);
        s.box.box.hi = req_vec3(j, "max", path);
        s.box.material = mat;
        for (int k = 0; k < 3; ++k)
            if (!(s.box.box.lo[k] < s.box.box.hi[k])) fail(path, "min must be < max in every axis");
    } else if (type == "quadric") {
        check_keys(j, path, {"type", "material", "transform", "keyframes", "coefficients", "bounds"});
        s.kind = PrimKind::quadric;
        const json& c = j.contains("coefficients") ? j["coefficients"] : json();
        if (!c.is_array() || c.size() != 10) fail(key_path(path, "coefficients"), "expected 10 numbers A..J");
        bool any = false;
        for (int k = 0; k < 10; ++k) {
            s.quadric.q[k] = number(c[k], index_path(key_path(path, "coefficients"), k), range::quadric);
            any = any || (k < 6 && s.quadric.q[k] != 0);
        }
        if (!any) fail(key_path(path, "coefficients"), "degenerate: no quadratic term");
        s.quadric.clip = Aabb{Vec3(-INFINITY), Vec3(INFINITY)};
        if (j.contains("bounds")) {
            const std::string bp = key_path(path, "bounds");
            check_keys(j["bounds"], bp, {"min", "max"});
            s.quadric.clip.lo = req_vec3(j["bounds"], "min", bp);
            s.quadric.clip.hi = req_vec3(j["bounds"], "max", bp);
            for (int k = 0; k < 3; ++k)
                if (!(s.quadric.clip.lo[k] < s.quadric.clip.hi[k])) fail(bp, "min must be < max in every axis");
        }
        s.quadric.material = mat;
    } else if (type == "polygon" || type == "triangle") {
        check_keys(j, path, {"type", "material", "transform", "keyframes", "vertices"});
        s.kind = PrimKind::polygon;
        const json& v = array(j, "vertices", path);
        const std::string vp = key_path(path, "vertices");
        if (type == "triangle" ? v.size() != 3 : v.size() < 3)
            fail(vp, type == "triangle" ? "expected 3 vertices" : "expected at least 3 vertices");
        for (std::size_t i = 0; i < v.size(); ++i) s.polygon.vertices.push_back(vec3(v[i], index_path(vp, i)));
        s.polygon.material = mat;
        if (!prepare_polygon(s.polygon)) fail(vp, "degenerate polygon (zero area or not planar)");
    } else if (type == "mesh") {
        check_keys(j, path, {"type", "material", "transform", "keyframes", "file", "smooth", "texgen"});
        s.kind = PrimKind::triangle;
        std::string file = resolve(string(j, "file", path));
        bool smooth = boolean(j, "smooth", path, true);
        std::string key = file + (smooth ? "#s" : "#f") + std::to_string(mat);
        // "texgen": texture coordinates from planes in the file's coordinates (OpenGL's
        // OBJECT_LINEAR, §2.11.4; the course's linear mapping) for meshes without vt: s = a·x +
        // b·y + c·z + d per vertex, and t likewise — linear, so interpolating them over a triangle
        // is the per-point mapping exactly, in both renderers.
        double planes[2][4] = {};
        const bool texgen = j.contains("texgen");
        if (texgen) {
            const std::string tp = key_path(path, "texgen");
            const json& g = j["texgen"];
            if (!g.is_object()) fail(tp, "expected an object {\"s\": [a, b, c, d], \"t\": [a, b, c, d]}");
            check_keys(g, tp, {"mode", "s", "t"});
            if (string(g, "mode", tp, "object_linear") != "object_linear")
                fail(key_path(tp, "mode"), "expected \"object_linear\" (eye-linear and sphere mapping are the rasterizer API's)");
            for (int k = 0; k < 2; ++k) {
                const char* name = k == 0 ? "s" : "t";
                const std::string pp = key_path(tp, name);
                if (!g.contains(name) || !g[name].is_array() || g[name].size() != 4) fail(pp, "expected [a, b, c, d]");
                for (int c = 0; c < 4; ++c)
                    planes[k][c] = number(g[name][std::size_t(c)], pp + "[" + std::to_string(c) + "]", range::scale);
                key += "#g";
                for (double v : planes[k]) key += ":" + std::to_string(v);
            }
        }
        auto it = mesh_cache.find(key);
        if (it == mesh_cache.end()) {
            auto m = load_obj(file, smooth, mat);
            if (!m) fail(key_path(path, "file"), m.error().describe(), m.error().kind);
            std::shared_ptr<const CompactMesh> mesh = *m;
            if (texgen) {
                // Texture coordinates per vertex from its position (vertices that differed only
                // in their file uv may now coincide; they stay separate, harmlessly).
                auto generated = std::make_shared<CompactMesh>(*mesh);
                generated->uvs.resize(generated->positions.size());
                for (std::size_t v = 0; v < generated->positions.size(); ++v) {
                    const Vec3 p = generated->position(std::uint32_t(v));
                    for (int k = 0; k < 2; ++k)
                        generated->uvs[v][std::size_t(k)] =
                            float(planes[k][0] * p.x + planes[k][1] * p.y + planes[k][2] * p.z + planes[k][3]);
                }
                mesh = generated;
            }
            it = mesh_cache.emplace(key, mesh).first;
        }
        s.mesh = it->second;
    } else if (type == "parametric") {
        check_keys(j, path, {"type", "material", "transform", "keyframes", "surface", "major_radius",
                             "minor_radius", "radius", "u_steps", "v_steps"});
        s.kind = PrimKind::triangle;
        std::string surf = string(j, "surface", path);
        int nu = j.contains("u_steps") ? integer(j["u_steps"], key_path(path, "u_steps"), 3, 4096) : 48;
        int nv = j.contains("v_steps") ? integer(j["v_steps"], key_path(path, "v_steps"), 3, 4096) : 24;
        if (std::int64_t(nu) * nv > (std::int64_t(1) << 20))
            fail(path, "u_steps × v_steps must be at most 2^20 (2 triangles each)", ErrorKind::limit_exceeded);
        const double pi = std::numbers::pi;
        if (surf == "torus") {
            // F(u,v) = ((R + r cos v) cos u, r sin v, (R + r cos v) sin u)
            double R = req_number(j, "major_radius", path, range::coordinate),
                   r = req_number(j, "minor_radius", path, range::coordinate);
            if (!(R > 0 && r > 0)) fail(path, "torus radii must be > 0");
            s.mesh = tessellate([R, r](double u, double v) {
                return Vec3{(R + r * std::cos(v)) * std::cos(u), r * std::sin(v), (R + r * std::cos(v)) * std::sin(u)};
            }, 0, 2 * pi, 0, 2 * pi, nu, nv, mat);
        } else if (surf == "sphere") {
            // F(u,v) = r (cos u sin v, cos v, sin u sin v)
            double r = req_number(j, "radius", path, range::coordinate);
            if (!(r > 0)) fail(key_path(path, "radius"), "must be > 0");
            s.mesh = tessellate([r](double u, double v) {
                return Vec3{r * std::cos(u) * std::sin(v), r * std::cos(v), r * std::sin(u) * std::sin(v)};
            }, 0, 2 * pi, pi, 0, nu, nv, mat);
        } else {
            fail(key_path(path, "surface"), "unknown surface \"" + surf + "\" (torus, sphere)");
        }
    } else {
        fail(key_path(path, "type"), "unknown object type \"" + type +
                                         "\" (sphere, plane, box, quadric, polygon, triangle, mesh, parametric, billboard, group, instance)");
    }
    return s;
}

int Parser::model(const std::string& name, const std::string& path, int depth) {
    auto done = models.find(name);
    if (done != models.end()) return done->second;
    auto it = model_json.find(name);
    if (it == model_json.end()) fail(path, "unknown model \"" + name + "\"");
    if (models_in_progress.count(name)) fail(path, "model \"" + name + "\" instances itself (cycle)");
    models_in_progress.insert(name);
    const int node = int(desc.nodes.size());
    desc.nodes.emplace_back();
    const std::string mp = "scene.models." + name;
    check_keys(*it->second, mp, {"objects"});
    const json& objs = array(*it->second, "objects", mp);
    for (std::size_t i = 0; i < objs.size(); ++i) object(objs[i], index_path(mp + ".objects", i), node, depth + 1);
    models_in_progress.erase(name);
    models[name] = node;
    return node;
}

void Parser::object(const json& j, const std::string& path, int parent, int depth) {
    // Bounded nesting: hostile files must not exhaust the stack (flattening allows 64 too).
    if (depth > 64) fail(path, "groups nested deeper than 64 levels", ErrorKind::limit_exceeded);
    expect_object(j, path);
    std::string type = string(j, "type", path);
    const bool has_xf = j.contains("transform") || j.contains("keyframes");
    int target = parent;
    if (has_xf || type == "group" || type == "instance") {
        target = int(desc.nodes.size());
        desc.nodes.emplace_back();
        desc.nodes[parent].children.push_back(target);
        Node n;
        if (j.contains("transform")) n.transform = transform(j["transform"], key_path(path, "transform"));
        if (j.contains("keyframes")) n.keys = keyframes(j["keyframes"], key_path(path, "keyframes"));
        desc.nodes[target].transform = n.transform;
        desc.nodes[target].keys = std::move(n.keys);
    }
    if (type == "group") {
        check_keys(j, path, {"type", "transform", "keyframes", "objects"});
        const json& objs = array(j, "objects", path);
        for (std::size_t i = 0; i < objs.size(); ++i)
            object(objs[i], index_path(key_path(path, "objects"), i), target, depth + 1);
    } else if (type == "instance") {
        check_keys(j, path, {"type", "transform", "keyframes", "model"});
        int m = model(string(j, "model", path), key_path(path, "model"), depth + 1);
        desc.nodes[target].children.push_back(m);
    } else {
        LocalShape s = shape(j, path, type);
        desc.nodes[target].shapes.push_back(std::move(s));
    }
}

SceneDesc parse(const json& root, const std::string& base_dir) {
    Parser p;
    p.base_dir = base_dir;
    const std::string path = "scene";
    check_keys(root, path, {"camera", "camera_keyframes", "frames", "background", "ambient", "settings",
                            "textures", "materials", "lights", "models", "objects", "simulation"});
    if (!root.contains("camera")) fail("scene.camera", "missing");
    p.camera(root["camera"], "scene.camera");
    p.desc.base.background = color(root, "background", path, Vec3(0));
    p.desc.base.ambient = color(root, "ambient", path, Vec3(0.2));
    if (root.contains("settings")) {
        const json& s = root["settings"];
        check_keys(s, "scene.settings", {"max_depth", "min_weight"});
        if (s.contains("max_depth")) p.desc.base.max_depth = integer(s["max_depth"], "scene.settings.max_depth", 0, 64);
        p.desc.base.min_weight = opt_number(s, "min_weight", "scene.settings", 0.01, range::unit);
    }
    if (root.contains("frames")) p.desc.frames = integer(root["frames"], "scene.frames", 1, 100000);
    if (root.contains("textures")) {
        expect_object(root["textures"], "scene.textures");
        for (auto it = root["textures"].begin(); it != root["textures"].end(); ++it)
            p.texture(it.key(), it.value(), "scene.textures." + it.key());
    }
    if (root.contains("materials")) {
        expect_object(root["materials"], "scene.materials");
        for (auto it = root["materials"].begin(); it != root["materials"].end(); ++it)
            p.material(it.key(), it.value(), "scene.materials." + it.key());
    }
    const json& lights = array(root, "lights", path);
    if (lights.size() > range::kMaxLights)
        fail("scene.lights", "more than " + std::to_string(range::kMaxLights) + " lights", ErrorKind::limit_exceeded);
    for (std::size_t i = 0; i < lights.size(); ++i) p.light(lights[i], index_path("scene.lights", i));
    if (root.contains("camera_keyframes")) {
        const json& ck = root["camera_keyframes"];
        if (!ck.is_array() || ck.empty()) fail("scene.camera_keyframes", "expected a non-empty array");
        for (std::size_t i = 0; i < ck.size(); ++i) {
            const std::string kp = index_path("scene.camera_keyframes", i);
            check_keys(ck[i], kp, {"frame", "eye", "look_at"});
            CameraKey k{req_number(ck[i], "frame", kp, range::frame), req_vec3(ck[i], "eye", kp), req_vec3(ck[i], "look_at", kp)};
            if (!p.desc.camera_keys.empty() && !(k.frame > p.desc.camera_keys.back().frame))
                fail(key_path(kp, "frame"), "frames must increase");
            if (!(length(k.look_at - k.eye) > 0)) fail(kp, "eye and look_at coincide");
            p.desc.camera_keys.push_back(k);
        }
    }
    p.desc.nodes.emplace_back();  // root
    if (root.contains("models")) {
        expect_object(root["models"], "scene.models");
        for (auto it = root["models"].begin(); it != root["models"].end(); ++it) p.model_json[it.key()] = &it.value();
    }
    const json& objs = array(root, "objects", path);
    // What the simulation refers to: each top-level object's type, "name" (spheres and planes
    // may have one, unique) and where its shape went.
    std::vector<TopLevelObject> top;
    std::map<std::string, std::size_t> names;
    for (std::size_t i = 0; i < objs.size(); ++i) {
        const std::string op = index_path("scene.objects", i);
        const std::size_t shapes = p.desc.nodes[0].shapes.size(), children = p.desc.nodes[0].children.size();
        p.object(objs[i], op, 0);
        TopLevelObject t;
        t.type = objs[i]["type"].get<std::string>();  // checked by object()
        if (p.desc.nodes[0].shapes.size() > shapes) {
            t.node = 0;
            t.shape = int(shapes);
        } else if (p.desc.nodes[0].children.size() > children) {
            t.node = p.desc.nodes[0].children[children];
            if (!p.desc.nodes[std::size_t(t.node)].shapes.empty()) t.shape = 0;
        }
        if (objs[i].contains("name")) {
            t.name = string(objs[i], "name", op);
            if (auto [it, fresh] = names.emplace(t.name, i); !fresh)
                fail(key_path(op, "name"), "\"" + t.name + "\" is already the name of scene.objects[" +
                                               std::to_string(it->second) + "]");
        }
        top.push_back(std::move(t));
    }
    if (root.contains("simulation"))
        p.desc.simulation = parse_simulation(root["simulation"], "scene.simulation", p.desc, top);
    return std::move(p.desc);
}

}  // namespace

Result<SceneDesc> parse_scene(const std::string& text, const std::string& name, const std::string& base_dir) {
    json root;
    try {
        root = json::parse(text);
    } catch (const json::parse_error& e) {
        Error err = make_error(ErrorKind::corrupt_data, std::string("invalid JSON: ") + e.what(), name);
        err.offset = e.byte;
        return err;
    } catch (const json::exception& e) {
        // Not only parse_error: a number beyond double's range throws out_of_range (found by
        // fuzz_scene; regressions/scene).
        return make_error(ErrorKind::corrupt_data, std::string("invalid JSON: ") + e.what(), name);
    }
    try {
        return parse(root, base_dir);
    } catch (const SceneError& e) {
        return make_error(e.kind, e.message, name);
    } catch (const json::exception& e) {
        return make_error(ErrorKind::invalid_argument, std::string("scene: ") + e.what(), name);
    }
}

Result<SceneDesc> load_scene(const std::string& path) {
    auto bytes = read_file_bytes(path, std::uint64_t{64} << 20);
    if (!bytes) return bytes.error();
    std::string text(bytes->begin(), bytes->end());
    return parse_scene(text, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace imgtool::render
