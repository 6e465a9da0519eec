// Embree reference (see embree_reference.hpp).
#include "apps/bench/embree_reference.hpp"

#include <cmath>

#ifdef IMGTOOL_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace imgtool::bench {

#ifdef IMGTOOL_HAVE_EMBREE
struct EmbreeScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
};

bool EmbreeScene::available() { return true; }

EmbreeScene::EmbreeScene(const std::vector<render::Triangle>& tris) : impl_(std::make_unique<Impl>()) {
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
        t_out[i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? INFINITY : rh.ray.tfar;
    }
}

void EmbreeScene::intersect16(const std::vector<render::Ray>& rays, int width, int height, std::size_t begin,
                              std::size_t end, float* t_out) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    const int bx_count = (width + 3) / 4;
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
            if (valid[i]) t_out[index[i]] = rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID ? INFINITY : rh.ray.tfar[i];
        }
    }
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
