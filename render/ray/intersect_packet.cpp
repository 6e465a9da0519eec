// Nearest hits of a bundle of rays: unbounded primitives per ray, bounded ones through the
// packet traversal of the BVH (render/ray/bvh_packet.hpp), with single rays as the fallback.
#include "render/ray/bvh4_packet.hpp"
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
    // Instances are collected (which rays reached each) and traced after the top level, each as
    // a packet in its own space; a ray's best then already holds its nearest other hit.
    std::uint32_t inst_slot[kPacketMax];
    std::uint64_t inst_mask[kPacketMax];
    int instances = 0;
    auto test_ray = [&](int i, std::uint32_t slot) {
        if (!meshes_.empty() && bvh_.prims()[slot].kind == PrimKind::instance) {
            int j = 0;
            while (j < instances && inst_slot[j] != slot) ++j;
            if (j < kPacketMax) {
                if (j == instances) {
                    inst_slot[j] = slot;
                    inst_mask[j] = 0;
                    ++instances;
                }
                inst_mask[j] |= std::uint64_t(1) << i;
                return false;
            }
        }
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
    found |= instance_packets(rays, inst_slot, inst_mask, instances, pk, hits, stats);
    for (int i = 0; i < n; ++i)
        if (found >> i & 1) finish(rays[i], hits[i]);
    return found;
}

std::uint64_t SceneIntersector::instance_packets(const Ray* rays, const std::uint32_t* slots, const std::uint64_t* masks,
                                                 int count, RayPacket& pk, Hit* hits, Stats& stats) const {
    std::uint64_t found = 0;
    for (int j = 0; j < count; ++j) {
        const PrimRef p = bvh_.prims()[slots[j]];
        const MeshInstance& in = scene_.instances[p.index];
        const MeshAccel& a = meshes_[instance_mesh_[p.index]];
        // The rays in the mesh's space (same t; the common origin maps to one point).
        Ray obj[kPacketMax];
        int who[kPacketMax];
        int m = 0;
        for (std::uint64_t b = masks[j]; b; b &= b - 1) {
            const int i = __builtin_ctzll(b);
            Ray r = rays[i];
            r.origin = in.to_object.point(rays[i].origin);
            r.dir = in.to_object.vector(rays[i].dir);
            r.tmax = pk.best[i];
            obj[m] = r;
            who[m++] = i;
        }
        auto record = [&](int i, const Hit& h, std::uint32_t slot) {
            hits[i].t = h.t;
            hits[i].u = h.u;
            hits[i].v = h.v;
            hits[i].slot = slot;
            hits[i].material = a.mesh->material;
            hits[i].prim = (std::uint32_t(PrimKind::instance) << 28) | p.index;
            found |= std::uint64_t(1) << i;
        };
        RayPacket ip;
        if (m < 2 || !ip.prepare(obj, m)) {
            for (int k = 0; k < m; ++k) {  // incoherent here: one by one
                const int i = who[k];
                ++stats.intersection_tests;
                if (test(p, rays[i], pk.pre[i], pk.best[i], hits[i], false, stats)) found |= std::uint64_t(1) << i;
            }
            continue;
        }
        ++stats.packets;
        stats.packet_rays += std::uint64_t(m);
        stats.intersection_tests += std::uint64_t(m);  // the instance itself, once per ray
        Hit h[kPacketMax];
        std::uint32_t hit_slot[kPacketMax];
        for (int k = 0; k < m; ++k) {
            ip.best[k] = obj[k].tmax;
            hit_slot[k] = kNoSlot;
        }
        ip.update_max_best();
        auto leaf = [&](int k, std::uint32_t first_pack, std::uint32_t cnt) {
            const std::uint32_t s = mesh_leaf(a, first_pack, cnt, obj[k], ip.pre[k], ip.best[k], h[k], false, stats);
            if (s == kNoSlot) return false;
            hit_slot[k] = s;
            return true;
        };
        auto single = [&](int k, std::uint32_t node) {
            ++stats.packet_fallback_rays;
            a.bvh4.traverse_leaves(ip.pre[k], ip.best[k], false, stats,
                                   [&](std::uint32_t first_pack, std::uint32_t cnt) { return leaf(k, first_pack, cnt); },
                                   node);
        };
        bvh4_traverse_packet(a.bvh4, ip, stats, leaf, single);
        for (int k = 0; k < m; ++k) {
            if (hit_slot[k] == kNoSlot) continue;
            pk.best[who[k]] = ip.best[k];
            record(who[k], h[k], hit_slot[k]);
        }
    }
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
