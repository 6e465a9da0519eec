// Whitted shading (see shade.hpp).
#include "render/ray/shade.hpp"

#include <cmath>

#include "render/scene/texture.hpp"

namespace imgtool::render {

double ray_offset(const Vec3& p, const Vec3& origin) {
    // Relative rounding error of double arithmetic on these magnitudes is ~1e-16; 1e-9 leaves
    // a wide margin while staying far below any feature size that matters.
    return 1e-9 * (max_component(vabs(p)) + max_component(vabs(origin)));
}

bool refract(const Vec3& d, const Vec3& n, double eta, Vec3& out) {
    const double cos_i = -dot(d, n);
    const double sin2_t = eta * eta * (1 - cos_i * cos_i);
    if (sin2_t > 1) return false;  // total internal reflection
    const double cos_t = std::sqrt(1 - sin2_t);
    out = normalize(eta * d + (eta * cos_i - cos_t) * n);
    return true;
}

Vec3 light_incidence(const Light& light, const Vec3& p, Vec3& l, double& distance) {
    if (light.kind == LightKind::directional) {
        l = -light.direction;
        distance = INFINITY;
        return light.color;
    }
    Vec3 to = light.position - p;
    distance = length(to);
    l = to / distance;
    const double att = 1.0 / (light.att_c + light.att_l * distance + light.att_q * distance * distance);
    Vec3 L = light.color * att;
    if (light.kind == LightKind::spot) {
        const double c = dot(light.direction, -l);  // <d0, d>, d from the light to p
        if (c < light.cutoff_cos) return Vec3{0};
        L = L * std::pow(std::max(c, 0.0), light.exponent);
    }
    return L;
}

Vec3 trace(const ShadeContext& ctx, const Ray& ray, int depth, double weight, RayKind kind,
           Stats& stats, SurfaceInfo* info) {
    switch (kind) {
        case RayKind::primary: ++stats.primary_rays; break;
        case RayKind::reflection: ++stats.reflection_rays; break;
        case RayKind::refraction: ++stats.refraction_rays; break;
    }
    Hit hit;
    if (!ctx.world.nearest(ray, hit, stats)) return ctx.scene.background;
    return shade(ctx, ray, hit, depth, weight, stats, info);
}

bool light_at_hit(const Ray& ray, const Hit& hit, const Light& light, Vec3& L, Vec3& l, Ray& shadow) {
    double dist;
    L = light_incidence(light, hit.point, l, dist);
    if (L == Vec3{0}) return false;
    if (dot(hit.normal, l) <= 0 || dot(hit.geometric_normal, l) <= 0) return false;  // light behind
    const double eps = ray_offset(hit.point, ray.origin);
    // Shadow rays leave on the side the ray came from.
    shadow.origin = hit.point + hit.geometric_normal * eps;
    shadow.dir = l;
    shadow.tmin = 0;
    shadow.tmax = std::isinf(dist) ? INFINITY : dist - 2 * eps;
    return true;
}

Vec3 shade(const ShadeContext& ctx, const Ray& ray, const Hit& hit, int depth, double weight,
           Stats& stats, SurfaceInfo* info, const std::int8_t* visibility) {
    const Material& m = ctx.scene.materials[hit.material];
    Vec3 kd = m.kd, ka = m.ka;
    if (m.texture >= 0) {
        Vec3 tex = sample_texture(ctx.scene.textures[m.texture], hit.point, hit.u, hit.v);
        kd = kd * tex;
        ka = ka * tex;
    }
    if (info) {
        info->hit = true;
        info->depth = hit.t * length(ray.dir);
        info->normal = hit.normal;
        info->albedo = kd;
    }
    const Vec3& n = hit.normal;
    const Vec3 d = normalize(ray.dir);
    const Vec3 rv = reflect(d, n);  // mirror direction of the viewing ray
    const double eps = ray_offset(hit.point, ray.origin);
    // Shadow and reflection rays leave on the side the ray came from.
    const Vec3 above = hit.point + hit.geometric_normal * eps;

    Vec3 color = ka * ctx.scene.ambient;
    for (std::size_t li = 0; li < ctx.scene.lights.size(); ++li) {
        const Light& light = ctx.scene.lights[li];
        Vec3 L, l;
        Ray sr;
        if (!light_at_hit(ray, hit, light, L, l, sr)) continue;
        const double ndotl = dot(n, l);
        if (ctx.plan.shadows && visibility && visibility[li] >= 0) {
            ++stats.shadow_rays;  // traced in a packet by the caller
            if (visibility[li] == 0) continue;
        } else if (ctx.plan.shadows) {
            ++stats.shadow_rays;
            if (ctx.shadow_cache && depth <= ctx.max_depth ? ctx.world.occluded(sr, stats, ctx.shadow_cache->at(li, depth))
                                                           : ctx.world.occluded(sr, stats))
                continue;
        }
        color += ndotl * kd * L;
        if (max_component(m.ks) > 0) {
            const double s = dot(l, rv);
            if (s > 0) color += std::pow(s, m.shininess) * m.ks * L;
        }
    }

    const bool can_recurse = depth < ctx.max_depth;
    if (m.kr > 0 && ctx.plan.reflection) {
        const double w = weight * m.kr;
        if (!can_recurse) {
            ++stats.depth_cutoffs;
        } else if (w < ctx.min_weight) {
            ++stats.weight_cutoffs;
        } else {
            Ray r{above, rv, 0, INFINITY};
            color += m.kr * trace(ctx, r, depth + 1, w, RayKind::reflection, stats);
        }
    }
    if (m.kt > 0 && ctx.plan.refraction) {
        const double w = weight * m.kt;
        if (!can_recurse) {
            ++stats.depth_cutoffs;
        } else if (w < ctx.min_weight) {
            ++stats.weight_cutoffs;
        } else {
            // Entering (front face): n1 = 1, n2 = ior; leaving: n1 = ior, n2 = 1.
            const double eta = hit.front_face ? 1.0 / m.ior : m.ior;
            Vec3 t;
            Ray r;
            if (refract(d, hit.geometric_normal, eta, t)) {
                r = {hit.point - hit.geometric_normal * eps, t, 0, INFINITY};
            } else {
                ++stats.total_internal_reflections;
                r = {above, reflect(d, hit.geometric_normal), 0, INFINITY};
            }
            color += m.kt * trace(ctx, r, depth + 1, w, RayKind::refraction, stats);
        }
    }
    if (m.alpha < 1) {
        // Partial transmission (material "alpha"): alpha·(this surface) + (1 − alpha)·(what lies
        // behind it along the same ray, without refraction). Past the recursion limits the
        // surface counts as opaque.
        const double w = weight * (1 - m.alpha);
        if (!can_recurse) {
            ++stats.depth_cutoffs;
        } else if (w < ctx.min_weight) {
            ++stats.weight_cutoffs;
        } else {
            const Ray behind{hit.point - hit.geometric_normal * eps, d, 0, INFINITY};
            color = m.alpha * color + (1 - m.alpha) * trace(ctx, behind, depth + 1, w, RayKind::refraction, stats);
        }
    }
    return color;
}

}  // namespace imgtool::render
