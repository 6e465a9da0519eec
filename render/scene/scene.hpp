// The scene: camera, lights, materials, textures and geometry, as the JSON format of
// render/scene/SCENE.md describes it. A SceneDesc is what the file says (a hierarchy of nodes with
// transforms and keyframes, models instanced by name); a Scene is one frame of it flattened to
// world space, which the tracer and (later) the rasterizer consume.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "color/core/image.hpp"
#include "render/scene/vec.hpp"

namespace imgtool::render {

namespace sim {
class Simulation;  // render/scene/simulation.hpp
}

// ---- textures (render/scene/texture.hpp samples them, render/scene/mipmap.hpp builds the
// pyramid); the sampler state is OpenGL's (2.1 §3.8.4 TEXTURE_MIN_FILTER, TEXTURE_MAG_FILTER,
// TEXTURE_WRAP_S/T) ----
enum class TextureKind { checker, image };
// TEXTURE_WRAP_S/T (§3.8.7): REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT.
enum class TextureWrap { repeat, clamp_to_edge, mirrored_repeat };
// TEXTURE_MIN_FILTER (§3.8.8): NEAREST, LINEAR and the four mip-map filters
// <filter within a level>_MIPMAP_<choice of level>.
enum class MinFilter {
    nearest,
    linear,
    nearest_mipmap_nearest,
    linear_mipmap_nearest,
    nearest_mipmap_linear,
    linear_mipmap_linear,
};
// TEXTURE_MAG_FILTER (§3.8.9).
enum class MagFilter { nearest, linear };
struct SamplerState {
    MinFilter min_filter = MinFilter::linear;
    MagFilter mag_filter = MagFilter::linear;
    TextureWrap wrap_s = TextureWrap::repeat, wrap_t = TextureWrap::repeat;
    // TEXTURE_MAX_ANISOTROPY (EXT_texture_filter_anisotropic): 1 = isotropic (the default); N > 1
    // lets the rasterizer take up to N mip-mapped lookups along the footprint's long axis.
    int max_anisotropy = 1;
};

// One level of an image texture's mip-map pyramid: linear RGBA floats (straight alpha, 1 where
// the file has none), texel (i, j) at rgba[4·(j·width + i)], row j = 0 at t = 0, i.e. the bottom
// of the image file (glTexImage2D's order; the file's top row is j = height − 1).
struct TextureLevel {
    int width = 0, height = 0;
    std::vector<float> rgba;
};

struct Texture {
    TextureKind kind = TextureKind::checker;
    // checker: a 3-D solid checkerboard of cell size `scale` in object space (or uv cells)
    Vec3 color_a{1}, color_b{0};
    double scale = 1;
    bool use_uv = false;
    // image: levels[0] is the image, levels[1..] its pyramid down to 1×1, built once at load
    // (render/scene/mipmap.hpp); shared between copies and frames, never written after load, so
    // any number of threads may read it.
    std::shared_ptr<const std::vector<TextureLevel>> levels;
    int width = 0, height = 0;  // of level 0
    // What the scene's "filter", "mipmap" and "wrap" say (SCENE.md, "Textures").
    SamplerState sampler;
    double uv_scale = 1;
};

// ---- materials: the Phong coefficients and the Whitted branches ----
struct Material {
    std::string name;
    Vec3 ka{0.1}, kd{0.7}, ks{0.0};
    double shininess = 32;
    double kr = 0;    // mirror reflection weight
    double kt = 0;    // transmission weight
    double ior = 1.0; // index of refraction inside the surface
    // Opacity: 1 opaque; below 1 the surface is partly see-through — the ray tracer mixes its
    // local shading with what lies behind (partial transmission, no refraction), the rasterizer
    // blends it over what is drawn (SRC_ALPHA, ONE_MINUS_SRC_ALPHA, sorted back to front).
    double alpha = 1.0;
    int texture = -1; // replaces kd (and ka's colour) when >= 0
    // Alpha test (billboards, SCENE.md "Billboards"): where the image texture's alpha is < 0.5
    // the surface is not there. The ray tracer skips such hits (render/ray/intersect.cpp), the
    // rasterizer draws with GL's alpha test GEQUAL 0.5 (render/raster/scene_renderer.cpp).
    bool alpha_test = false;
};

// ---- lights ----
enum class LightKind { point, directional, spot };
struct Light {
    LightKind kind = LightKind::point;
    Vec3 color{1};           // L0 (colour × intensity)
    Vec3 position;           // point, spot
    Vec3 direction{0, -1, 0};  // directional: direction the light travels; spot: d0 (unit)
    double cutoff_cos = -1;  // spot: cos of the cutoff angle
    double exponent = 1;     // spot: n in <d0,d>^n
    double att_c = 1, att_l = 0, att_q = 0;  // 1/(c + l·d + q·d²)
};

// ---- camera: pinhole, or thin lens when aperture > 0 ----
struct Camera {
    Vec3 eye{0, 0, 5}, look_at{0}, up{0, 1, 0};
    double fov_deg = 45;  // vertical field of view
    int width = 320, height = 240;
    double aperture = 0;        // lens diameter (0: pinhole)
    double focal_distance = 0;  // distance of the plane in focus (0: |look_at − eye|)
};

// ---- geometry in world space ----
struct Sphere { Vec3 center; double radius; int material; };
struct Plane { Vec3 point, normal; int material; };       // unbounded
struct Box { Aabb box; int material; };                    // axis-aligned
// General quadric F(P) = A x² + B y² + C z² + D xy + E yz + F xz + G x + H y + I z + J = 0,
// clipped to `clip` (infinite bounds: unbounded).
struct Quadric { double q[10]; Aabb clip; int material; };
// Planar polygon (convex or concave, simple), n >= 3 vertices.
struct Polygon {
    std::vector<Vec3> vertices;
    Vec3 normal;     // unit, by Newell's method
    double d = 0;    // plane <normal, P> = d
    int drop = 2;    // axis dropped for the 2-D crossing test (largest |normal| component)
    Aabb bounds;
    int material;
};
struct Triangle {
    Vec3 p[3];
    Vec3 n[3];          // vertex normals (smooth shading) when has_normals
    double uv[3][2]{};  // texture coordinates
    bool has_normals = false;
    int material;
};

enum class PrimKind : std::uint8_t { sphere, box, quadric, polygon, triangle, plane, instance };

// One bounded or unbounded primitive: kind + index into its array.
struct PrimRef { PrimKind kind; std::uint32_t index; };

// A mesh placed by a transform and traced in its own space (two-level acceleration: one BVH
// per mesh, shared by its instances, under the scene's BVH) instead of copied into world
// space. Built by scene_at_frame with FlattenOptions::instance_meshes.
struct CompactMesh;  // render/scene/compact_mesh.hpp

struct MeshInstance {
    std::shared_ptr<const CompactMesh> mesh;  // object space
    Mat4 to_world, to_object;  // affine, to_object = to_world⁻¹
    Mat4 normal_to_world;      // (to_world⁻¹)ᵀ: object normals to world normals
    double det_sign = 1;       // sign of det(to_world): a mirroring transform flips the winding
    // The linear part is a similarity (rotation, mirror, uniform scale: MᵀM = s²·I to 1e-12),
    // so M⁻ᵀ scales every normal by the same factor and normalize(Σ wₖ·normalize(M⁻ᵀnₖ)) =
    // normalize(M⁻ᵀ Σ wₖ·nₖ): the shading normal takes one transform instead of three.
    bool similarity = false;
    Aabb bounds;               // world-space box of the transformed mesh
};

// The instance of `mesh` placed by the affine, invertible `to_world` (inverse, normal matrix,
// determinant sign). Its world box is that of the eight transformed corners of the mesh's
// object-space box `object_box` (conservative, O(1) per instance, as Embree bounds instances).
MeshInstance make_instance(std::shared_ptr<const CompactMesh> mesh, const Mat4& to_world,
                           const Aabb& object_box);

struct Scene {
    Camera camera;
    Vec3 background{0};
    Vec3 ambient{0.2};  // La
    std::vector<Texture> textures;
    std::vector<Material> materials;
    std::vector<Light> lights;
    std::vector<Sphere> spheres;
    std::vector<Plane> planes;
    std::vector<Box> boxes;
    std::vector<Quadric> quadrics;
    std::vector<Polygon> polygons;
    std::vector<Triangle> triangles;
    std::vector<MeshInstance> instances;
    // Render settings the file may give (the CLI overrides them).
    int max_depth = 5;
    double min_weight = 0.01;

    std::size_t primitive_count() const {
        return spheres.size() + planes.size() + boxes.size() + quadrics.size() + polygons.size() +
               triangles.size() + instances.size();
    }
};

// The scene with its mesh instances copied into world-space triangles (what scene_at_frame gives
// without FlattenOptions::instance_meshes); for consumers that draw triangles only.
Scene without_instances(const Scene& scene);

// ---- the hierarchy as written (SceneDesc), flattened per frame ----
struct TransformKey {  // one keyframe: T · R · S
    double frame = 0;
    Vec3 translate{0}, rotate_axis{0, 1, 0}, scale{1};
    double rotate_deg = 0;
};
struct CameraKey {
    double frame = 0;
    Vec3 eye, look_at;
};

// A local shape before transformation; meshes share their triangles between instances.
struct LocalShape {
    PrimKind kind;
    Sphere sphere{};
    Plane plane{};
    Box box{};
    Quadric quadric{};
    Polygon polygon{};
    std::shared_ptr<const CompactMesh> mesh;
    int material_override = -1;  // material for meshes (applied to every triangle)
    // A billboard (kind == triangle, mesh empty): turned into a camera-facing quad of two
    // triangles when the frame is flattened (render/scene/hierarchy.cpp), from the frame's eye.
    struct Billboard {
        Vec3 position;              // centre of the bottom edge, local coordinates
        double width = 1, height = 1;
        bool spherical = false;     // false: cylindrical, about the world's y axis
        int material = -1;          // the billboard's alpha-tested material (texture set)
    };
    bool is_billboard = false;
    Billboard billboard{};
    std::string path;            // JSON path, for errors found while flattening
    // A sphere moved by the scene's simulation: index of its body, whose centre at the frame's
    // time replaces sphere.center (render/scene/hierarchy.cpp); -1: not simulated.
    int body = -1;
};

struct Node {
    Mat4 transform;                  // static part, applied before the keyframes' part
    std::vector<TransformKey> keys;  // animation (empty: static)
    std::vector<LocalShape> shapes;
    std::vector<int> children;       // node indices (a DAG: models are shared)
};

struct SceneDesc {
    Scene base;  // camera, lights, materials, settings (geometry arrays stay empty)
    std::vector<CameraKey> camera_keys;
    std::vector<Node> nodes;  // nodes[0] is the root
    int frames = 1;
    // The "simulation" block (SCENE.md, "Simulation"), or null. Shared by copies of the
    // description, with its cache of states (thread-safe).
    std::shared_ptr<const sim::Simulation> simulation;
};

}  // namespace imgtool::render
