// Packet (beam) tracing of coherent primary rays: the packet finds exactly the hits single rays
// find, the interval cull never rejects a box a ray of the packet enters, incoherent bundles
// fall back to single rays, and the renderer gives the same image with and without packets.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "render/scene/camera.hpp"
#include "render/ray/intersect.hpp"
#include "render/scene/mesh.hpp"
#include "render/ray/packet.hpp"
#include "render/scene/scene_json.hpp"
#include "render/ray/tracer.hpp"
#include "test_util.hpp"

namespace imgtool::render {
namespace {

Scene bunny() {
    auto d = load_scene(test::repo_path("data/scenes/bunny.json").string());
    EXPECT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    EXPECT_TRUE(s.ok());
    return std::move(*s);
}

// The rays of the 8×8 block at (x0, y0) of a w×h image in packet (Morton) order.
int block_rays(const CameraModel& cam, int x0, int y0, int w, int h, Ray* out) {
    return for_each_in_block(x0, y0, w, h, [&](int i, int x, int y) { out[i] = cam.ray(x + 0.5, y + 0.5); });
}

TEST(Packet, MortonPositionsCoverTheBlockOnce) {
    std::set<std::pair<int, int>> seen;
    for (int i = 0; i < kPacketMax; ++i) {
        int x, y;
        packet_position(i, x, y);
        ASSERT_GE(x, 0);
        ASSERT_LT(x, 8);
        ASSERT_GE(y, 0);
        ASSERT_LT(y, 8);
        seen.insert({x, y});
    }
    EXPECT_EQ(seen.size(), 64u);
    int x, y;
    packet_position(3, x, y);  // the fourth ray closes the first 2×2 square
    EXPECT_EQ(x, 1);
    EXPECT_EQ(y, 1);
}

// `instanced`: the bunny as a mesh instance (its packets continue in the mesh's own BVH,
// SceneIntersector::instance_packets) rather than flattened world-space triangles.
void packets_find_the_hits_of_single_rays(bool instanced) {
    auto d = load_scene(test::repo_path("data/scenes/bunny.json").string());
    ASSERT_TRUE(d.ok());
    FlattenOptions fo;
    fo.instance_meshes = instanced;
    auto scene = scene_at_frame(*d, 0, fo);
    ASSERT_TRUE(scene.ok());
    const Scene& s = *scene;
    ASSERT_EQ(s.instances.empty(), !instanced);
    SceneIntersector world(s, AccelKind::bvh);
    // Several views, some of which put the optical axis inside a block (direction signs
    // differ there, so those blocks take the single-ray path).
    const Vec3 eyes[] = {{0, 0.1, 0.45}, {0.3, 0.25, -0.2}, {-0.05, 0.6, 0.01}, {0.2, 0.1, 0.2}};
    Stats packet_stats, single_stats;
    std::uint64_t hits = 0, rays = 0;
    for (const Vec3& eye : eyes) {
        Camera c = s.camera;
        c.eye = eye;
        c.width = 61;  // not a multiple of 8: partial blocks at the edges
        c.height = 45;
        c.aperture = 0;
        CameraModel cam(c);
        for (int y0 = 0; y0 < c.height; y0 += 8) {
            for (int x0 = 0; x0 < c.width; x0 += 8) {
                Ray block[kPacketMax];
                Hit ph[kPacketMax];
                const int n = block_rays(cam, x0, y0, c.width, c.height, block);
                const std::uint64_t found = world.nearest_packet(block, n, ph, packet_stats);
                for (int i = 0; i < n; ++i) {
                    Hit sh;
                    const bool single = world.nearest(block[i], sh, single_stats);
                    ++rays;
                    ASSERT_EQ(single, bool(found >> i & 1)) << "ray " << i << " of block " << x0 << "," << y0;
                    if (!single) continue;
                    ++hits;
                    // The nearest distance is unique; the primitive may differ only on an exact tie.
                    EXPECT_EQ(sh.t, ph[i].t);
                    if (sh.prim == ph[i].prim) {
                        EXPECT_EQ(sh.normal, ph[i].normal);
                        EXPECT_EQ(sh.point, ph[i].point);
                    }
                }
            }
        }
    }
    EXPECT_GT(hits, rays / 10);
    EXPECT_GT(packet_stats.packets, 0u);
    EXPECT_GT(packet_stats.packet_rays, packet_stats.packets * 8);
    // Sharing the upper levels of the tree: far fewer node tests than ray-by-ray.
    EXPECT_LT(packet_stats.node_visits * 2, single_stats.node_visits);
}

TEST(Packet, FindsExactlyTheHitsOfSingleRays) { packets_find_the_hits_of_single_rays(false); }

TEST(Packet, FindsExactlyTheHitsOfSingleRaysInsideInstances) { packets_find_the_hits_of_single_rays(true); }

TEST(Packet, IncoherentBundlesFallBackToSingleRays) {
    Scene s = bunny();
    SceneIntersector world(s, AccelKind::bvh);
    Ray rays[16];
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> d(-0.05, 0.05);
    for (Ray& r : rays) r = Ray{{d(rng), 0.1 + d(rng), 0.4}, normalize(Vec3{d(rng), d(rng), -1}), 0, INFINITY};
    Hit hits[16];
    Stats st;
    const std::uint64_t found = world.nearest_packet(rays, 16, hits, st);
    EXPECT_EQ(st.packets, 0u);  // different origins: not one packet
    for (int i = 0; i < 16; ++i) {
        Hit h;
        Stats s1;
        ASSERT_EQ(world.nearest(rays[i], h, s1), bool(found >> i & 1));
        if (found >> i & 1) {
            EXPECT_EQ(h.t, hits[i].t);
        }
    }
    // A common origin but directions on both sides of an axis: also single rays.
    for (int i = 0; i < 16; ++i) rays[i].origin = rays[0].origin;
    rays[4].dir.x = std::abs(rays[4].dir.x) + 0.01;
    rays[5].dir.x = -std::abs(rays[5].dir.x) - 0.01;
    Stats st2;
    world.nearest_packet(rays, 16, hits, st2);
    EXPECT_EQ(st2.packets, 0u);
}

TEST(Packet, IntervalCullNeverRejectsABoxARayEnters) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    int culled = 0, entered = 0;
    for (int trial = 0; trial < 400; ++trial) {
        // A packet of 64 rays from one origin inside a narrow cone.
        const Vec3 origin{u(rng) * 5, u(rng) * 5, u(rng) * 5};
        const Vec3 axis = normalize(Vec3{u(rng), u(rng), u(rng)} + Vec3{0.2, 0.2, 0.2});
        Ray rays[kPacketMax];
        for (Ray& r : rays) r = Ray{origin, normalize(axis + 0.08 * Vec3{u(rng), u(rng), u(rng)}), 0, INFINITY};
        RayPacket pk;
        if (!pk.prepare(rays, kPacketMax)) continue;
        for (double& b : pk.best) b = INFINITY;
        pk.update_max_best();
        for (int box = 0; box < 50; ++box) {
            BvhNode n;
            for (int k = 0; k < 3; ++k) {
                const double c = origin[k] + axis[k] * 6 + u(rng) * 3, e = 0.05 + std::abs(u(rng));
                n.lo[k] = float(c - e);
                n.hi[k] = float(c + e);
            }
            bool any = false;
            for (int i = 0; i < kPacketMax; ++i) {
                float t;
                any |= Bvh::slab(n, pk.pre[i], pk.best[i], t);
            }
            const bool may = pk.may_enter(n.lo, n.hi);
            if (any) {
                ++entered;
                ASSERT_TRUE(may) << "trial " << trial << " box " << box;
            } else if (!may) {
                ++culled;
            }
        }
    }
    // The test is not vacuous: many boxes are entered, and the cull rejects many of the rest.
    EXPECT_GT(entered, 1000);
    EXPECT_GT(culled, 1000);
}

TEST(Packet, RendererGivesTheSameImageWithAndWithoutPackets) {
    Scene s = bunny();
    for (AaMode aa : {AaMode::center, AaMode::corners, AaMode::subdivide}) {
        RenderOptions o;
        o.width = 100;
        o.height = 75;
        o.aa = aa;
        o.threads = 2;
        auto with = render(s, o);
        o.packets = false;
        auto without = render(s, o);
        o.packets = true;
        o.threads = 1;
        auto one_thread = render(s, o);
        ASSERT_TRUE(with.ok() && without.ok() && one_thread.ok());
        EXPECT_EQ(with->rgb, one_thread->rgb) << to_string(aa);  // deterministic for any thread count
        double max_diff = 0;
        for (std::size_t i = 0; i < with->rgb.size(); ++i)
            max_diff = std::max(max_diff, double(std::abs(with->rgb[i] - without->rgb[i])));
        // Identical up to ties between primitives at exactly the same distance.
        EXPECT_LT(max_diff, 1e-6) << to_string(aa);
        EXPECT_GT(with->stats.packets, 0u);
        EXPECT_EQ(without->stats.packets, 0u);
        EXPECT_EQ(with->stats.primary_rays, without->stats.primary_rays);
        EXPECT_LT(with->stats.node_visits, without->stats.node_visits);
        if (aa == AaMode::center) {
            // Every pixel's ray in a packet, except blocks the optical axis passes through.
            EXPECT_LE(with->stats.packet_rays, 100u * 75u);
            EXPECT_GE(with->stats.packet_rays, 100u * 75u * 8 / 10);
        }
    }
}

// Occlusion packets (SceneIntersector::occluded_packet): rays from one point towards many points
// (a point light's shadow rays, reversed) get exactly occluded()'s answer, on flattened and on
// instanced meshes, with segments that end before, at and beyond the surfaces.
TEST(Packet, OcclusionPacketsAnswerAsSingleOcclusionQueries) {
    auto d = load_scene(test::repo_path("data/scenes/bunny.json").string());
    ASSERT_TRUE(d.ok());
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(-1, 1), len(0.2, 1.5);
    for (bool instanced : {false, true}) {
        FlattenOptions fo;
        fo.instance_meshes = instanced;
        auto s = scene_at_frame(*d, 0, fo);
        ASSERT_TRUE(s.ok());
        const SceneIntersector world(*s, AccelKind::bvh);
        ASSERT_EQ(world.accel(), AccelKind::bvh);
        int blocked = 0, packets = 0, total = 0;
        for (int k = 0; k < 200; ++k) {
            const Vec3 light{u(rng) * 2, 2 + u(rng), 2 + u(rng)};
            const Vec3 aim{u(rng) * 0.3, 0.4 + u(rng) * 0.3, u(rng) * 0.3};
            Ray rays[kPacketMax];
            const int n = 2 + k % (kPacketMax - 1);
            for (int i = 0; i < n; ++i) {
                const Vec3 to = aim + Vec3{u(rng), u(rng), u(rng)} * 0.05 - light;
                rays[i] = {light, normalize(to), 1e-6, length(to) * len(rng)};
            }
            Stats st;
            const std::uint64_t got = world.occluded_packet(rays, n, st);
            packets += int(st.shadow_packets);
            for (int i = 0; i < n; ++i) {
                Stats one;
                const bool want = world.occluded(rays[i], one);
                ASSERT_EQ(bool(got >> i & 1), want) << "instanced " << instanced << ", packet " << k << ", ray " << i;
                blocked += want;
                ++total;
            }
        }
        EXPECT_GT(packets, 150);         // most bundles were coherent enough for a packet
        EXPECT_GT(blocked, total / 10);  // and both answers occur often
        EXPECT_LT(blocked, total * 9 / 10);
    }
}

// Shadow packets in the renderer: the same image as shadow rays one by one (up to rays that
// graze an edge or an end point within rounding), the same count of shadow rays, and for any
// thread count the same bytes.
TEST(Packet, ShadowPacketsGiveTheImageOfSingleShadowRays) {
    for (const char* name : {"bunny", "polygons"}) {
        auto d = load_scene(test::repo_path(std::string("data/scenes/") + name + ".json").string());
        ASSERT_TRUE(d.ok());
        auto s = scene_at_frame(*d, 0);
        ASSERT_TRUE(s.ok());
        RenderOptions o;
        o.width = 120;
        o.height = 90;
        o.threads = 1;
        auto single = render(*s, o);
        o.shadow_packets = true;
        auto packed = render(*s, o);
        o.threads = 3;
        auto packed3 = render(*s, o);
        ASSERT_TRUE(single.ok() && packed.ok() && packed3.ok());
        EXPECT_EQ(packed->rgb, packed3->rgb) << name;
        EXPECT_GT(packed->stats.shadow_packets, 0u) << name;
        EXPECT_EQ(single->stats.shadow_packets, 0u);
        EXPECT_EQ(packed->stats.shadow_rays, single->stats.shadow_rays) << name;
        std::size_t differ = 0;
        for (std::size_t i = 0; i < packed->rgb.size(); ++i) differ += std::abs(packed->rgb[i] - single->rgb[i]) > 1e-6f;
        EXPECT_LE(differ, packed->rgb.size() / 1000) << name;
    }
}

}  // namespace
}  // namespace imgtool::render
