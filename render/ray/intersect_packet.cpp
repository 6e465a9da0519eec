// Nearest hits of a bundle of rays: unbounded primitives per ray, bounded ones through the
// packet traversal of the BVH (render/ray/bvh_packet.hpp), with single rays as the fallback.
#include "render/ray/bvh_packet.hpp"
#include "render/ray/intersect.hpp"

namespace imgtool::render {

std::uint64_t SceneIntersector::nearest_packet(const Ray* rays, int n, Hit* hits, Stats& stats) const {
    std::uint64_t found = 0;
    if (n <= 0) return 0;
    RayPacket pk;
    // Alpha-tested scenes trace every ray alone: nearest() skips the cut hits (intersect.cpp).
    if (alpha_cut_ || n > kPacketMax || accel_ != AccelKind::bvh || bvh_.empty() || !pk.prepare(rays, n)) {
        for (int i = 0; i < n; ++i)
            if (nearest(rays[i], hits[i], stats)) found |= std::uint64_t(1) << i;
        return found;
    }
    ++stats.packets;
    stats.packet_rays += std::uint64_t(n);
    for (int i = 0; i < n; ++i) {
        pk.best[i] = rays[i].tmax;
        for (PrimRef p : unbounded_) {
            ++stats.intersection_tests;
            if (test(p, rays[i], pk.pre[i], pk.best[i], hits[i], false, stats)) found |= std::uint64_t(1) << i;
        }
    }
    pk.update_max_best();
    auto test_ray = [&](int i, std::uint32_t slot) {
        ++stats.intersection_tests;
        if (!test_slot(slot, rays[i], pk.pre[i], pk.best[i], hits[i], false, stats)) return false;
        found |= std::uint64_t(1) << i;
        return true;
    };
    auto single = [&](int i, std::uint32_t node) {
        ++stats.packet_fallback_rays;
        auto one = [&](std::uint32_t slot) { return test_ray(i, slot); };
        // From the 4-wide tree where the node has a counterpart there, else the binary one.
        const std::uint32_t wide = wide_ ? bvh4_.from_binary(node) : Bvh4::kNone;
        if (wide != Bvh4::kNone) {
            bvh4_.traverse(pk.pre[i], pk.best[i], false, stats, one, wide);
        } else {
            bvh_.traverse(rays[i], pk.pre[i], pk.best[i], false, stats, one, node);
        }
    };
    bvh_.traverse_packet(pk, stats, test_ray, single);
    for (int i = 0; i < n; ++i)
        if (found >> i & 1) finish(rays[i], hits[i]);
    return found;
}

std::uint64_t SceneIntersector::occluded_packet(const Ray* rays, int n, Stats& stats) const {
    std::uint64_t blocked = 0;
    if (n <= 0) return 0;
    RayPacket pk;
    if (alpha_cut_ || n > kPacketMax || accel_ != AccelKind::bvh || bvh_.empty() || !pk.prepare(rays, n)) {
        for (int i = 0; i < n; ++i)
            if (occluded(rays[i], stats)) blocked |= std::uint64_t(1) << i;
        return blocked;
    }
    ++stats.shadow_packets;
    stats.shadow_packet_rays += std::uint64_t(n);
    Hit scratch;
    // A blocked ray leaves the packet: its bound becomes −∞, so it enters no further box.
    auto block = [&](int i) {
        blocked |= std::uint64_t(1) << i;
        pk.best[i] = -INFINITY;
    };
    for (int i = 0; i < n; ++i) {
        pk.best[i] = rays[i].tmax;
        for (PrimRef p : unbounded_) {
            ++stats.intersection_tests;
            double best = rays[i].tmax;
            if (test(p, rays[i], pk.pre[i], best, scratch, true, stats)) {
                block(i);
                break;
            }
        }
    }
    if (blocked == (n == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << n) - 1)) return blocked;
    pk.update_max_best();
    auto test_ray = [&](int i, std::uint32_t slot) {
        if (blocked >> i & 1) return false;  // already blocked by an earlier primitive of the leaf
        ++stats.intersection_tests;
        double best = pk.best[i];
        if (!test_slot(slot, rays[i], pk.pre[i], best, scratch, true, stats)) return false;
        block(i);
        return true;
    };
    auto single = [&](int i, std::uint32_t node) {
        if (blocked >> i & 1) return;
        ++stats.packet_fallback_rays;
        double best = pk.best[i];
        auto one = [&](std::uint32_t slot) {
            ++stats.intersection_tests;
            return test_slot(slot, rays[i], pk.pre[i], best, scratch, true, stats);
        };
        const std::uint32_t wide = wide_ ? bvh4_.from_binary(node) : Bvh4::kNone;
        const bool hit = wide != Bvh4::kNone ? bvh4_.traverse(pk.pre[i], best, true, stats, one, wide)
                                             : bvh_.traverse(rays[i], pk.pre[i], best, true, stats, one, node);
        if (hit) block(i);
    };
    bvh_.traverse_packet(pk, stats, test_ray, single);
    return blocked;
}

}  // namespace imgtool::render
