// Packet preparation and the interval (beam) test (see packet.hpp).
#include "render/ray/packet.hpp"

#include <algorithm>
#include <cmath>

#include <emmintrin.h>

namespace imgtool::render {

bool RayPacket::prepare(const Ray* r, int count) {
    if (count < 2 || count > kPacketMax) return false;
    n = count;
    for (int i = 0; i < n; ++i) {
        if (!(r[i].origin == r[0].origin) || r[i].tmin != r[0].tmin) return false;
        pre[i] = RayPre(r[i]);
    }
    for (int k = 0; k < 3; ++k) {
        of[k] = pre[0].of[k];
        neg[k] = pre[0].neg[k];
        idf_lo[k] = idf_hi[k] = pre[0].idf[k];
        for (int i = 0; i < n; ++i) {
            // Interval arithmetic below needs one sign and finite values per axis.
            if (r[i].dir[k] == 0 || pre[i].neg[k] != neg[k] || !std::isfinite(pre[i].idf[k])) return false;
            idf_lo[k] = std::min(idf_lo[k], pre[i].idf[k]);
            idf_hi[k] = std::max(idf_hi[k], pre[i].idf[k]);
        }
    }
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < kPacketMax; ++i) idf_soa[k][i] = i < n ? pre[i].idf[k] : 0.0f;
    for (int i = n; i < kPacketMax; ++i) bound[i] = -INFINITY;
    return true;
}

void RayPacket::update_max_best() {
    double m = 0;
    for (int i = 0; i < n; ++i) {
        m = std::max(m, best[i]);
        update_bound(i);
    }
    max_best = m > 3e38 ? INFINITY : float(m) * (1 + 0x1p-20f);
}

unsigned RayPacket::enter4(const float lo[3], const float hi[3], int g) const {
    // The operations of Bvh::slab in the same order (std::min(a, b) is _mm_min_ps(b, a), and
    // likewise for max), so each lane gives exactly the scalar result.
    const int o = 4 * g;
    __m128 t[3][2];
    for (int k = 0; k < 3; ++k) {
        const __m128 id = _mm_load_ps(&idf_soa[k][o]);
        t[k][0] = _mm_mul_ps(_mm_set1_ps(lo[k] - of[k]), id);
        t[k][1] = _mm_mul_ps(_mm_set1_ps(hi[k] - of[k]), id);
    }
    const __m128 near_xy = _mm_max_ps(_mm_min_ps(t[1][1], t[1][0]), _mm_min_ps(t[0][1], t[0][0]));
    const __m128 near_zt = _mm_max_ps(_mm_set1_ps(pre[0].tminf), _mm_min_ps(t[2][1], t[2][0]));
    const __m128 enter = _mm_max_ps(near_zt, near_xy);
    const __m128 far_xy = _mm_min_ps(_mm_max_ps(t[1][1], t[1][0]), _mm_max_ps(t[0][1], t[0][0]));
    const __m128 far_zb = _mm_min_ps(_mm_load_ps(&bound[o]), _mm_max_ps(t[2][1], t[2][0]));
    const __m128 exit = _mm_min_ps(far_zb, far_xy);
    return unsigned(_mm_movemask_ps(_mm_cmple_ps(enter, _mm_mul_ps(exit, _mm_set1_ps(1 + 0x1p-20f)))));
}

bool RayPacket::may_enter(const float lo[3], const float hi[3]) const {
    // For a ray with 1/d_k = q ∈ [idf_lo, idf_hi] (one sign), the slab distances are
    // (plane − o_k)·q; their range over the interval is spanned by the two end points, and
    // float rounding is monotone, so these bounds also hold for the per-ray float slab test.
    float enter = pre[0].tminf, exit = max_best;
    for (int k = 0; k < 3; ++k) {
        const float near_plane = neg[k] ? hi[k] : lo[k], far_plane = neg[k] ? lo[k] : hi[k];
        const float a = near_plane - of[k], b = far_plane - of[k];
        enter = std::max(enter, std::min(a * idf_lo[k], a * idf_hi[k]));
        exit = std::min(exit, std::max(b * idf_lo[k], b * idf_hi[k]));
    }
    return enter <= exit * (1 + 0x1p-20f);
}

}  // namespace imgtool::render
