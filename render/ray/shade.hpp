// Whitted shading: Phong local illumination per light with shadow rays, plus recursive mirror
// reflection and refraction, each branch cut off at the maximum depth or when its accumulated
// weight drops below a threshold.
//
//   I = ka·La + Σ_lights ρ·att·[ max(<n,l>,0)·kd·Ld + max(<l,r_v>,0)^s·ks·Ls ]
//       + kr·I(reflected ray) + kt·I(refracted ray)
// with ρ ∈ {0,1} the light's visibility from a shadow ray, att = 1/(c + l·d + q·d²) for point
// and spot lights, and for spot lights L = <d0,d>^n·L0 inside the cutoff cone, 0 outside.
#pragma once

#include <cstdint>
#include <vector>

#include "render/ray/intersect.hpp"
#include "render/ray/plan.hpp"
#include "render/scene/scene.hpp"
#include "render/ray/stats.hpp"

namespace imgtool::render {

enum class RayKind { primary, reflection, refraction };

// The shadow cache of one tile (SceneIntersector::Occluder): an entry per light and
// recursion depth, as shadow rays of neighbouring pixels at the same depth towards the same
// light are coherent. Made afresh for every tile, so the work done (and the statistics) do not
// depend on which thread renders which tile.
struct ShadowCache {
    int depths = 1;
    std::vector<SceneIntersector::Occluder> entries;
    ShadowCache(std::size_t lights, int max_depth)
        : depths(max_depth + 1), entries(lights * std::size_t(max_depth + 1)) {}
    SceneIntersector::Occluder& at(std::size_t light, int depth) {
        return entries[light * std::size_t(depths) + std::size_t(depth)];
    }
};

struct ShadeContext {
    const Scene& scene;
    const SceneIntersector& world;
    const RenderPlan& plan;
    int max_depth = 5;
    double min_weight = 0.01;
    ShadowCache* shadow_cache = nullptr;  // per tile; null: every shadow ray traced in full
};

// Extra outputs of a primary hit (AOVs).
struct SurfaceInfo {
    bool hit = false;
    double depth = INFINITY;  // distance from the ray origin
    Vec3 normal{0}, albedo{0};
};

// Radiance along `ray` (counted as `kind`), recursion level `depth` (0 = primary), with the
// branch weight `weight` (product of kr / kt factors so far).
Vec3 trace(const ShadeContext& ctx, const Ray& ray, int depth, double weight, RayKind kind,
           Stats& stats, SurfaceInfo* info = nullptr);
// Radiance leaving the surface `hit` (the nearest hit of `ray`) towards the ray's origin:
// the part of trace() after the intersection, for hits found by a ray packet.
// `visibility` (optional, one entry per light): 1 or 0 when the caller already traced that
// light's shadow ray (shadow packets, render/ray/tracer.cpp), −1 to trace it here.
Vec3 shade(const ShadeContext& ctx, const Ray& ray, const Hit& hit, int depth, double weight,
           Stats& stats, SurfaceInfo* info = nullptr, const std::int8_t* visibility = nullptr);

// What light `light` contributes at `hit` (of `ray`) before visibility: its colour L and the
// unit direction l towards it, and the shadow ray shade() traces; false when the light casts
// none there (no light arrives, or it lies behind the surface). shade() and the shadow packets
// of render/ray/tracer.cpp both use it, so they cast the same rays.
bool light_at_hit(const Ray& ray, const Hit& hit, const Light& light, Vec3& L, Vec3& l, Ray& shadow);

// Light arriving at `p` from light `light` before visibility: colour and the unit direction l
// towards the light, and the distance to it (infinite for directional lights).
Vec3 light_incidence(const Light& light, const Vec3& p, Vec3& l, double& distance);

// Refraction direction by Snell's law n1·sin θ1 = n2·sin θ2 for the unit direction d hitting
// a surface with unit normal n (facing against d), eta = n1/n2; false on total internal
// reflection (sin θ2 > 1).
bool refract(const Vec3& d, const Vec3& n, double eta, Vec3& out);

// An offset for a new ray starting at p, scaled to the magnitudes that produced p, so that
// it escapes the surface's rounding error at any scene scale.
double ray_offset(const Vec3& p, const Vec3& origin);

}  // namespace imgtool::render
