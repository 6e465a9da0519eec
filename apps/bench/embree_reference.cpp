// Embree reference (see embree_reference.hpp).
#include "apps/bench/embree_reference.hpp"

#include <cmath>
#include <cstdint>

#ifdef IMGTOOL_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace imgtool::bench {

#ifdef IMGTOOL_HAVE_EMBREE
struct EmbreeScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    // Per triangle, its three vertex normals in float (9 floats; empty for flat triangles) —
    // the compact layout an Embree application keeps beside its geometry.
    std::vector<float> normals;
    std::vector<std::uint8_t> smooth;
};

namespace {

// What imgtool's nearest hit also delivers (SceneIntersector::finish), computed from Embree's
// hit the same way, so both sides of the comparison do the same work per hit: the hit point,
// the unit geometric normal, the interpolated unit shading normal, both facing the ray. The
// results are folded into `acc`, which the caller keeps alive.
// Embree's geometric normal Ng (unnormalized) and the triangle's float vertex normals `n`
// (null when flat).
void shade_hit(const float* n, const float ng[3], const render::Ray& r, double t, double u, double v, double& acc) {
    using render::Vec3;
    const Vec3 point = r.origin + t * r.dir;
    Vec3 gn = normalize(Vec3{ng[0], ng[1], ng[2]});
    const double w0 = 1 - u - v;
    Vec3 sn = gn;
    if (n) {
        sn = normalize(w0 * Vec3{n[0], n[1], n[2]} + u * Vec3{n[3], n[4], n[5]} + v * Vec3{n[6], n[7], n[8]});
    }
    if (dot(gn, r.dir) > 0) {
        gn = -gn;
        sn = -sn;
    }
    if (dot(sn, r.dir) > 0) sn = gn;
    acc += point.x + sn.x + sn.y + sn.z + gn.y;
}

// Keeps `v` (the compiler must compute it), as benchmark::DoNotOptimize does.
inline void keep(const double& v) { asm volatile("" : : "g"(&v) : "memory"); }

}  // namespace

bool EmbreeScene::available() { return true; }

EmbreeScene::EmbreeScene(const std::vector<render::Triangle>& tris) : impl_(std::make_unique<Impl>()) {
    impl_->normals.resize(9 * tris.size());
    impl_->smooth.resize(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) {
        impl_->smooth[i] = tris[i].has_normals;
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) impl_->normals[9 * i + 3 * std::size_t(k) + std::size_t(a)] = float(tris[i].n[k][a]);
    }
    impl_->device = rtcNewDevice(nullptr);
    impl_->scene = rtcNewScene(impl_->device);
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), 3 * tris.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), tris.size()));
    for (std::size_t i = 0; i < tris.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            v[9 * i + 3 * k + 0] = float(tris[i].p[k].x);
            v[9 * i + 3 * k + 1] = float(tris[i].p[k].y);
            v[9 * i + 3 * k + 2] = float(tris[i].p[k].z);
            idx[3 * i + k] = unsigned(3 * i + k);
        }
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(impl_->scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(impl_->scene);
}

EmbreeScene::~EmbreeScene() {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    if (impl_->device) rtcReleaseDevice(impl_->device);
}

void EmbreeScene::intersect(const std::vector<render::Ray>& rays, std::size_t begin, std::size_t end,
                            float* t_out) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    double acc = 0;
    for (std::size_t i = begin; i < end; ++i) {
        const render::Ray& r = rays[i];
        RTCRayHit rh;
        rh.ray.org_x = float(r.origin.x);
        rh.ray.org_y = float(r.origin.y);
        rh.ray.org_z = float(r.origin.z);
        rh.ray.dir_x = float(r.dir.x);
        rh.ray.dir_y = float(r.dir.y);
        rh.ray.dir_z = float(r.dir.z);
        rh.ray.tnear = 0;
        rh.ray.tfar = INFINITY;
        rh.ray.mask = 0xffffffffu;
        rh.ray.flags = 0;
        rh.ray.time = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(impl_->scene, &ctx, &rh);
        const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        t_out[i] = hit ? rh.ray.tfar : INFINITY;
        if (hit) {
            const unsigned p = rh.hit.primID;
            const float ng[3] = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
            shade_hit(impl_->smooth[p] ? &impl_->normals[9 * std::size_t(p)] : nullptr, ng, r, rh.ray.tfar, rh.hit.u,
                      rh.hit.v, acc);
        }
    }
    keep(acc);
}

void EmbreeScene::intersect16(const std::vector<render::Ray>& rays, int width, int height, std::size_t begin,
                              std::size_t end, float* t_out) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    const int bx_count = (width + 3) / 4;
    double acc = 0;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    std::size_t index[16];
    for (std::size_t b = begin; b < end; ++b) {
        const int x0 = int(b % std::size_t(bx_count)) * 4, y0 = int(b / std::size_t(bx_count)) * 4;
        for (int i = 0; i < 16; ++i) {
            const int x = x0 + i % 4, y = y0 + i / 4;
            valid[i] = x < width && y < height ? -1 : 0;
            index[i] = valid[i] ? std::size_t(y) * std::size_t(width) + std::size_t(x) : 0;
            const render::Ray& r = rays[index[i]];
            rh.ray.org_x[i] = float(r.origin.x);
            rh.ray.org_y[i] = float(r.origin.y);
            rh.ray.org_z[i] = float(r.origin.z);
            rh.ray.dir_x[i] = float(r.dir.x);
            rh.ray.dir_y[i] = float(r.dir.y);
            rh.ray.dir_z[i] = float(r.dir.z);
            rh.ray.tnear[i] = 0;
            rh.ray.tfar[i] = INFINITY;
            rh.ray.mask[i] = 0xffffffffu;
            rh.ray.flags[i] = 0;
            rh.ray.time[i] = 0;
            rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, impl_->scene, &ctx, &rh);
        for (int i = 0; i < 16; ++i) {
            if (!valid[i]) continue;
            const bool hit = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
            t_out[index[i]] = hit ? rh.ray.tfar[i] : INFINITY;
            if (hit) {
                const unsigned p = rh.hit.primID[i];
                const float ng[3] = {rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]};
                shade_hit(impl_->smooth[p] ? &impl_->normals[9 * std::size_t(p)] : nullptr, ng, rays[index[i]],
                          rh.ray.tfar[i], rh.hit.u[i], rh.hit.v[i], acc);
            }
        }
    }
    keep(acc);
}
#else
struct EmbreeScene::Impl {};
bool EmbreeScene::available() { return false; }
EmbreeScene::EmbreeScene(const std::vector<render::Triangle>&) {}
EmbreeScene::~EmbreeScene() = default;
void EmbreeScene::intersect(const std::vector<render::Ray>&, std::size_t begin, std::size_t end, float* t) const {
    for (std::size_t i = begin; i < end; ++i) t[i] = INFINITY;
}
void EmbreeScene::intersect16(const std::vector<render::Ray>&, int, int, std::size_t, std::size_t, float*) const {}
#endif

}  // namespace imgtool::bench
