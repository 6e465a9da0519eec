// The render bench (see bench_render.hpp).
#include "apps/bench/bench_render.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <cmath>
#include <numbers>

#include "apps/bench/bench_plots.hpp"
#include "apps/bench/bench_process.hpp"
#include "apps/bench/embree_reference.hpp"
#include "apps/cli.hpp"
#include "color/core/file_io.hpp"
#include "color/core/parallel.hpp"
#include "render/scene/camera.hpp"
#include "render/ray/intersect.hpp"
#include "render/scene/compact_mesh.hpp"
#include "render/scene/mesh.hpp"
#include "render/ray/packet.hpp"
#include "render/scene/scene_json.hpp"
#include "render/ray/tracer.hpp"

namespace imgtool::bench {

namespace {

using namespace imgtool::render;

double rmse(const std::vector<float>& a, const std::vector<float>& b) {
    double e = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        // Compared after clamping to the displayable range, as the PNG would show it.
        double d = std::clamp<double>(a[i], 0, 1) - std::clamp<double>(b[i], 0, 1);
        e += d * d;
    }
    return std::sqrt(e / double(a.size()));
}

// Runs fn(begin, end) over [0, n) in chunks [k·chunk, (k+1)·chunk) on `threads` threads
// (oneTBB work stealing, color/core/parallel.hpp): the chunks are aligned, so b / chunk indexes a
// per-chunk slot.
template <class Fn>
void parallel_chunks(std::size_t n, int threads, const Fn& fn, std::size_t chunk = 4096) {
    imgtool::parallel_for(n, threads, chunk, fn);
}

// A torus of about `n` triangles (bumpy, so the BVH is not trivially regular).
std::shared_ptr<const CompactMesh> generated_mesh(int n) {
    const int nu = std::max(8, int(std::sqrt(n / 2.0) * 1.4142)), nv = std::max(4, n / (2 * nu));
    const double R = 1.0, r = 0.35;
    auto tris = tessellate([&](double u, double v) {
        double rr = r * (1 + 0.08 * std::sin(13 * u) * std::sin(7 * v));
        return Vec3{(R + rr * std::cos(v)) * std::cos(u), rr * std::sin(v), (R + rr * std::cos(v)) * std::sin(u)};
    }, 0, 2 * std::numbers::pi, 0, 2 * std::numbers::pi, nu, nv, 0);
    return tris;
}

std::vector<Triangle> expanded(const CompactMesh& mesh) {
    std::vector<Triangle> out(mesh.size());
    for (std::size_t i = 0; i < mesh.size(); ++i) out[i] = mesh.triangle(i);
    return out;
}

Status primary_ray_bench(const std::string& name, Scene scene, const RenderBenchOptions& o, Report& report) {
    // Triangles only: the same geometry Embree gets.
    scene.spheres.clear();
    scene.planes.clear();
    scene.boxes.clear();
    scene.quadrics.clear();
    scene.polygons.clear();
    if (scene.materials.empty()) scene.materials.push_back(Material{});
    Camera cam = scene.camera;
    cam.width = o.ray_width;
    cam.height = o.ray_height;
    cam.aperture = 0;
    CameraModel cm(cam);
    std::vector<Ray> rays;
    rays.reserve(std::size_t(cam.width) * cam.height);
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) rays.push_back(cm.ray(x + 0.5, y + 0.5));
    const double mrays = rays.size() / 1e6;

    cli::Progress progress("bench render rays", 2);
    progress.step(name + " build");
    const auto t_build0 = std::chrono::steady_clock::now();
    SceneIntersector world(scene, AccelKind::bvh, o.threads);
    const double build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_build0).count();
    std::vector<float> ours(rays.size()), binary(rays.size()), theirs(rays.size());
    // Single rays one by one, through the 4-wide SSE BVH (wide) or the binary scalar one.
    auto single_rays = [&](bool wide, std::vector<float>& out, Stats& stats, SceneIntersector& world) {
        world.use_wide_bvh(wide);
        Timing t = time_operation([&] {
            std::vector<Stats> per_chunk(rays.size() / 4096 + 1);
            parallel_chunks(rays.size(), o.threads, [&](std::size_t b, std::size_t e) {
                Stats st;  // counted locally, stored once: no cache line shared while tracing
                for (std::size_t i = b; i < e; ++i) {
                    Hit h;
                    out[i] = world.nearest(rays[i], h, st) ? float(h.t) : INFINITY;
                }
                per_chunk[b / 4096] = st;
            });
            stats = Stats{};
            for (const Stats& st : per_chunk) stats += st;
        }, o.timing);
        world.use_wide_bvh(true);
        return t;
    };
    Stats single_stats, binary_stats;
    const Timing t_ours = single_rays(true, ours, single_stats, world);
    const Timing t_binary = single_rays(false, binary, binary_stats, world);
    // The same triangles as one compact mesh (render/scene/compact_mesh.hpp) under an identity
    // instance: float leaf vertices, the mesh's own 4-wide BVH (what instanced models use).
    progress.step(name + " compact mesh");
    Scene compact = scene;
    std::vector<Triangle>().swap(compact.triangles);
    compact.instances.push_back(make_instance(std::make_shared<const CompactMesh>(CompactMesh::from_triangles(scene.triangles)),
                                              Mat4{}, mesh_bounds(CompactMesh::from_triangles(scene.triangles))));
    const auto t_compact0 = std::chrono::steady_clock::now();
    SceneIntersector world_compact(compact, AccelKind::bvh, o.threads);
    const double compact_build_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_compact0).count();
    std::vector<float> compact_t(rays.size());
    Stats compact_stats;
    const Timing t_compact = single_rays(true, compact_t, compact_stats, world_compact);
    Record r;
    r.area = "render";
    r.input = name + " " + std::to_string(scene.triangles.size()) + " tri";
    r.operation = "primary";
    r.variant = "bvh4 sse " + std::to_string(o.threads) + "t";
    r.measured = {"imgtool", "Mrays/s", mrays / t_ours.median_s, t_ours};
    std::size_t hits = 0;
    for (float t : ours) hits += std::isfinite(t);
    r.extra = {{"rays", rays.size()}, {"hit_fraction", double(hits) / rays.size()},
               {"bvh_nodes", world.bvh().nodes().size()}, {"bvh_depth", world.bvh().depth()},
               {"bytes_per_triangle", double(world.memory().total()) / double(std::max<std::size_t>(1, scene.triangles.size()))},
               {"node_tests_per_ray", double(single_stats.node_visits) / rays.size()},
               {"triangle_tests_per_ray", double(single_stats.intersection_tests) / rays.size()}};
    Record rb = r;
    rb.variant = "bvh2 scalar " + std::to_string(o.threads) + "t";
    rb.measured = {"imgtool", "Mrays/s", mrays / t_binary.median_s, t_binary};
    rb.extra["node_tests_per_ray"] = double(binary_stats.node_visits) / rays.size();
    rb.extra["triangle_tests_per_ray"] = double(binary_stats.intersection_tests) / rays.size();
    std::size_t binary_mismatch = 0;
    for (std::size_t i = 0; i < rays.size(); ++i)
        if (!(binary[i] == ours[i])) ++binary_mismatch;
    r.extra["rays_differing_from_bvh2"] = binary_mismatch;
    Record rc = r;
    rc.variant = "bvh4 sse compact mesh " + std::to_string(o.threads) + "t";
    rc.measured = {"imgtool", "Mrays/s", mrays / t_compact.median_s, t_compact};
    std::size_t compact_mismatch = 0;
    for (std::size_t i = 0; i < rays.size(); ++i)
        if (!(compact_t[i] == ours[i])) ++compact_mismatch;
    rc.extra.erase("rays_differing_from_bvh2");
    rc.extra.erase("speedup_over_bvh2");
    rc.extra["rays_differing_from_flat_bvh4"] = compact_mismatch;
    rc.extra["bytes_per_triangle"] = world_compact.memory().per_mesh_triangle();
    rc.extra["build_ms"] = compact_build_ms;
    rc.extra["speed_vs_flat_bvh4"] = t_ours.median_s / t_compact.median_s;
    rc.extra["node_tests_per_ray"] = double(compact_stats.node_visits) / rays.size();
    rc.extra["triangle_tests_per_ray"] = double(compact_stats.intersection_tests) / rays.size();
    r.extra["speedup_over_bvh2"] = t_binary.median_s / t_ours.median_s;
    // The same rays in 8×8 packets (render/ray/packet.hpp): block b holds the rays of pixels
    // (8·bx .. 8·bx+7, 8·by .. 8·by+7).
    std::vector<float> packed(rays.size());
    const int bx_count = (cam.width + 7) / 8, by_count = (cam.height + 7) / 8;
    auto packets_of = [&](const SceneIntersector& w, std::vector<float>& out, Stats& stats) {
        return time_operation([&] {
            std::vector<Stats> per_chunk((std::size_t(bx_count) * by_count + 63) / 64);
            parallel_chunks(std::size_t(bx_count) * by_count, o.threads, [&](std::size_t b, std::size_t e) {
                Stats& st = per_chunk[b / 64];
                Ray block[kPacketMax];
                Hit hits[kPacketMax];
                std::size_t index[kPacketMax];
                for (std::size_t k = b; k < e; ++k) {
                    const int x0 = int(k % bx_count) * 8, y0 = int(k / bx_count) * 8;
                    const int n = for_each_in_block(x0, y0, cam.width, cam.height, [&](int i, int x, int y) {
                        index[i] = std::size_t(y) * cam.width + x;
                        block[i] = rays[index[i]];
                    });
                    const std::uint64_t found = w.nearest_packet(block, n, hits, st);
                    for (int i = 0; i < n; ++i) out[index[i]] = (found >> i & 1) ? float(hits[i].t) : INFINITY;
                }
            }, 64);
            stats = Stats{};
            for (const Stats& st : per_chunk) stats += st;
        }, o.timing);
    };
    Stats packet_stats;
    const Timing t_packet = packets_of(world, packed, packet_stats);
    // The same packets through the compact mesh (an identity instance: the packets continue
    // in the mesh's own 4-wide BVH, render/ray/bvh4_packet.hpp).
    std::vector<float> packed_compact(rays.size());
    Stats packet_compact_stats;
    const Timing t_packet_compact = packets_of(world_compact, packed_compact, packet_compact_stats);
    std::size_t packet_mismatch = 0;
    for (std::size_t i = 0; i < rays.size(); ++i)
        if (!(packed[i] == ours[i])) ++packet_mismatch;
    Record rp = r;
    rp.extra.erase("rays_differing_from_bvh2");
    rp.extra.erase("speedup_over_bvh2");
    rp.variant = "bvh 8x8 packets " + std::to_string(o.threads) + "t";
    rp.measured = {"imgtool", "Mrays/s", mrays / t_packet.median_s, t_packet};
    rp.extra["speedup_over_bvh4_single_rays"] = t_ours.median_s / t_packet.median_s;
    rp.extra["rays_differing_from_single_rays"] = packet_mismatch;
    rp.extra["packet_fallback_rays"] = std::uint64_t(packet_stats.packet_fallback_rays);
    rp.extra["node_tests_per_ray"] = double(packet_stats.node_visits) / rays.size();
    rp.extra["triangle_tests_per_ray"] = double(packet_stats.intersection_tests) / rays.size();
    Record rpc = rp;
    rpc.variant = "bvh 8x8 packets compact mesh " + std::to_string(o.threads) + "t";
    rpc.measured = {"imgtool", "Mrays/s", mrays / t_packet_compact.median_s, t_packet_compact};
    std::size_t packet_compact_mismatch = 0;
    for (std::size_t i = 0; i < rays.size(); ++i)
        if (!(packed_compact[i] == compact_t[i])) ++packet_compact_mismatch;
    rpc.extra["rays_differing_from_compact_single_rays"] = packet_compact_mismatch;
    rpc.extra.erase("rays_differing_from_single_rays");
    rpc.extra["speedup_over_compact_single_rays"] = t_compact.median_s / t_packet_compact.median_s;
    rpc.extra["speed_vs_flat_packets"] = t_packet.median_s / t_packet_compact.median_s;
    rpc.extra["bytes_per_triangle"] = world_compact.memory().per_mesh_triangle();
    rpc.extra["packet_fallback_rays"] = std::uint64_t(packet_compact_stats.packet_fallback_rays);
    rpc.extra["node_tests_per_ray"] = double(packet_compact_stats.node_visits) / rays.size();
    rpc.extra["triangle_tests_per_ray"] = double(packet_compact_stats.intersection_tests) / rays.size();
    if (EmbreeScene::available()) {
        progress.step(name + " embree");
        // Build times, one build each (ours: the binary SAH BVH, its 4-wide collapse and the leaf
        // copies; Embree: the default-quality BVH of rtcCommitScene plus the vertex upload).
        const auto t_emb0 = std::chrono::steady_clock::now();
        EmbreeScene emb(scene.triangles);
        const double emb_build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_emb0).count();
        r.extra["build_ms"] = build_ms;
        r.extra["embree_build_ms"] = emb_build_ms;
        r.extra["build_ratio_to_embree"] = build_ms / emb_build_ms;
        Timing t_emb = time_operation([&] {
            parallel_chunks(rays.size(), o.threads,
                            [&](std::size_t b, std::size_t e) { emb.intersect(rays, b, e, theirs.data()); });
        }, o.timing);
        r.reference = Measurement{"embree rtcIntersect1", "Mrays/s", mrays / t_emb.median_s, t_emb};
        // Agreement of the two: same hit/miss and distance within float precision.
        std::size_t disagree = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            bool a = std::isfinite(ours[i]), b = std::isfinite(theirs[i]);
            if (a != b || (a && std::abs(ours[i] - theirs[i]) > 1e-3f * std::max(1.0f, ours[i]))) ++disagree;
        }
        r.extra["rays_disagreeing_with_embree"] = disagree;
        // Packets against Embree's packet API: rtcIntersect16 on 4×4 blocks of the same rays.
        std::vector<float> theirs16(rays.size(), INFINITY);
        const std::size_t blocks16 = std::size_t((cam.width + 3) / 4) * std::size_t((cam.height + 3) / 4);
        Timing t_emb16 = time_operation([&] {
            parallel_chunks(blocks16, o.threads, [&](std::size_t b, std::size_t e) {
                emb.intersect16(rays, cam.width, cam.height, b, e, theirs16.data());
            }, 64);
        }, o.timing);
        std::size_t disagree16 = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            bool a = std::isfinite(theirs[i]), b = std::isfinite(theirs16[i]);
            if (a != b || (a && std::abs(theirs[i] - theirs16[i]) > 1e-3f * std::max(1.0f, theirs[i]))) ++disagree16;
        }
        rp.reference = Measurement{"embree rtcIntersect16", "Mrays/s", mrays / t_emb16.median_s, t_emb16};
        rpc.reference = rp.reference;
        rpc.extra["embree_rtcIntersect1_mrays"] = mrays / t_emb.median_s;
        rp.extra["embree_rtcIntersect1_mrays"] = mrays / t_emb.median_s;
        rp.extra["embree16_rays_differing_from_embree1"] = disagree16;
        rb.reference = r.reference;
        rc.reference = r.reference;
        rc.extra["embree_build_ms"] = emb_build_ms;
        rc.extra["build_ratio_to_embree"] = compact_build_ms / emb_build_ms;
    }
    report.add(std::move(rb));
    report.add(std::move(rc));
    report.add(std::move(r));
    report.add(std::move(rp));
    report.add(std::move(rpc));
    return {};
}

// The Whitted scene against POV-Ray's version of it (data/scenes/whitted.pov: same camera,
// lights, materials), whole processes as a user runs them — parse, build, trace, PNG write — at
// --ray-width × --ray-height, centre sampling (POV-Ray: -A), --threads threads; each program
// timed over max(runs, 5) runs after 2 warm-ups. Ratio = our time / POV-Ray's (lower is
// better). Skipped when povray is not installed.
Status povray_bench(const RenderBenchOptions& o, Report& report) {
    if (!program_on_path("povray")) return {};
    std::error_code ec;
    const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
    if (ec) return make_error(ErrorKind::unreadable, "cannot find the imgtool executable", "/proc/self/exe");
    Scratch scratch;
    std::string templ = (std::filesystem::temp_directory_path(ec) / "imgtool-povray-XXXXXX").string();
    if (!::mkdtemp(templ.data())) return make_error(ErrorKind::write_failed, "cannot create a scratch folder", templ);
    scratch.dir = templ;
    const std::string w = std::to_string(o.ray_width), h = std::to_string(o.ray_height);
    const std::string t = std::to_string(o.threads);
    cli::Progress progress("bench render povray", 2);
    progress.step("imgtool whitted.json");
    auto ours = time_command("imgtool render", {self, "render", o.scene_dir + "/whitted.json", "-o",
                                                (scratch.dir / "w.png").string(), "--width", w, "--height", h,
                                                "--threads", t}, o.timing.runs);
    if (!ours) return make_error(ErrorKind::invalid_argument, "imgtool render of whitted.json failed", o.scene_dir);
    progress.step("povray whitted.pov");
    auto theirs = time_command("povray 3.7", {"povray", "+I" + o.scene_dir + "/whitted.pov",
                                              "+O" + (scratch.dir / "p.png").string(), "+W" + w, "+H" + h, "-A",
                                              "+WT" + t, "-D"}, o.timing.runs);
    Record r;
    r.area = "render";
    r.input = "whitted " + w + "x" + h;
    r.operation = "whole process";
    r.variant = "center, " + t + " threads";
    r.measured = *ours;
    if (theirs) r.reference = *theirs;
    r.extra = {{"lower_is_better", true}};
    report.add(std::move(r));
    return {};
}

}  // namespace

// Two-level acceleration against flattening: `count` instances of `mesh` (object space) on a
// grid with varied rotations, under the mesh scene's camera and lights; memory of triangles
// and BVHs (SceneIntersector::memory), build time, and a 1-spp render (scene to image, so the
// BVH build is included), both ways. With `flat` false the flattened variant is left out (it
// would not fit) and the render is timed once.
Status instance_bench(const std::string& name, const Scene& base, std::shared_ptr<const CompactMesh> mesh,
                      int count, double spacing, int width, int height, bool flat, const RenderBenchOptions& o,
                      Report& report) {
    Scene inst = base;
    std::vector<Triangle>().swap(inst.triangles);  // (clear() would keep, and count, the capacity)
    const int side = int(std::ceil(std::sqrt(double(count))));
    const Aabb object_box = mesh_bounds(*mesh);
    for (int i = 0; i < count; ++i) {
        const double a = double((i * 37) % 360) * std::numbers::pi / 180;
        // A rotation about y, then the grid position.
        const Mat4 m = Mat4::translate({(i % side - 0.5 * (side - 1)) * spacing, 0, -(i / side) * spacing}) *
                       Mat4::rotate({0, 1, 0}, a);
        inst.instances.push_back(make_instance(mesh, m, object_box));
    }
    RenderOptions ro;
    ro.width = width;
    ro.height = height;
    ro.threads = o.threads;
    // One placed mesh: its storage, its BVH, one instance record and the top level over it.
    std::size_t one_bytes = 0;
    double per_mesh_triangle = 0;
    {
        Scene one = base;
        std::vector<Triangle>().swap(one.triangles);
        one.instances.push_back(inst.instances.front());
        const auto m = SceneIntersector(one, AccelKind::bvh).memory();
        one_bytes = m.total();
        per_mesh_triangle = m.per_mesh_triangle();
    }
    auto measure = [&](const Scene& scene, double& build_ms, std::size_t& bytes) -> Result<Timing> {
        const auto t0 = std::chrono::steady_clock::now();
        const SceneIntersector world(scene, AccelKind::bvh, o.threads);
        build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        bytes = world.memory().total();
        Status failed = Status::success();
        auto once = [&] {
            auto r = render::render(scene, ro);
            if (!r) failed = r.error();
        };
        Timing t;
        if (flat) {
            t = time_operation(once, o.timing);
        } else {  // the forest: one render of several seconds (no warm-up, no median)
            const auto r0 = std::chrono::steady_clock::now();
            once();
            t.median_s = t.min_s = t.max_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
            t.runs = 1;
        }
        if (!failed) return failed.error();
        return t;
    };
    double build_i = 0, build_f = 0;
    std::size_t bytes_i = 0, bytes_f = 0;
    auto ti = measure(inst, build_i, bytes_i);
    if (!ti) return ti.error();
    const std::size_t records = inst.instances.size() * sizeof(MeshInstance);
    Record r;
    r.area = "render";
    r.input = name + " x" + std::to_string(count);
    r.operation = "instances";
    r.variant = "two-level bvh, " + std::to_string(width) + "x" + std::to_string(height) + " 1 spp";
    r.measured = {"imgtool instanced", "ms", ti->median_s * 1e3, *ti};
    r.extra = {{"triangles_per_mesh", mesh->size()},
               {"memory_bytes", bytes_i},
               {"one_mesh_bytes", one_bytes},
               {"mesh_bytes_per_triangle", per_mesh_triangle},
               {"instance_record_bytes", records},
               {"memory_vs_one_mesh_plus_records", double(bytes_i) / double(one_bytes + records)},
               {"build_ms", build_i}};
    if (flat) {
        Scene flattened = base;
        std::vector<Triangle>().swap(flattened.triangles);
        flattened.triangles.reserve(mesh->size() * std::size_t(count));
        for (const MeshInstance& in : inst.instances) {
            for (std::size_t i = 0; i < mesh->size(); ++i) {
                Triangle t = mesh->triangle(i);
                for (int k = 0; k < 3; ++k) {
                    t.p[k] = in.to_world.point(t.p[k]);
                    t.n[k] = normalize(in.normal_to_world.vector(t.n[k]));
                }
                flattened.triangles.push_back(t);
            }
        }
        auto tf = measure(flattened, build_f, bytes_f);
        if (!tf) return tf.error();
        r.reference = Measurement{"flattened copies", "ms", tf->median_s * 1e3, *tf};
        r.extra["flattened_memory_bytes"] = bytes_f;
        r.extra["flattened_build_ms"] = build_f;
    }
    report.add(std::move(r));
    return Status::success();
}

Result<Report> run_render_bench(const RenderBenchOptions& o) {
    Report report;
    if (!o.skip_aa) {
        struct Mode { AaMode aa; int spp; double threshold = -1; };
        std::vector<Mode> modes = {{AaMode::center, 1}, {AaMode::corners, 1}, {AaMode::subdivide, 1}};
        for (double t : o.adaptive_thresholds) modes.push_back({AaMode::adaptive, 1, t});
        for (int n : {4, 16, 64}) modes.push_back({AaMode::jitter, n});
        cli::Progress progress("bench render", o.scenes.size() * std::size(modes));
        for (const std::string& name : o.scenes) {
            auto desc = load_scene(o.scene_dir + "/" + name + ".json");
            if (!desc) return desc.error();
            auto scene = scene_at_frame(*desc, 0);
            if (!scene) return scene.error();
            RenderOptions base;
            base.width = o.width;
            base.height = o.height;
            base.threads = o.threads;
            RenderOptions ref_opt = base;
            ref_opt.aa = AaMode::jitter;
            ref_opt.spp = o.ref_spp;
            ref_opt.seed = 12345;  // independent of the measured renders' samples
            auto ref = render::render(*scene, ref_opt);
            if (!ref) return ref.error();
            const bool lens = scene->camera.aperture > 0;
            std::vector<std::pair<double, double>> adaptive_curve;  // (RMSE, ms)
            double jitter16_ms = 0, jitter16_rmse = 0;
            for (const Mode& m : modes) {
                progress.step(name + " " + to_string(m.aa));
                RenderOptions opt = base;
                opt.aa = m.aa;
                opt.adaptive_threshold = m.threshold;
                // With a lens, every mode needs lens samples: centre/corners/adaptive take spp
                // lens samples per ray, so they are run with 16.
                opt.spp = lens && m.aa != AaMode::jitter ? 16 : m.spp;
                RenderResult last;
                Timing t = time_operation([&] { last = std::move(*render::render(*scene, opt)); }, o.timing);
                Record r;
                r.area = "render";
                r.input = name;
                r.operation = "render";
                char tbuf[32];
                std::snprintf(tbuf, sizeof tbuf, "/t%g", m.threshold);
                r.variant = std::string(to_string(m.aa)) +
                            (m.aa == AaMode::adaptive ? std::string(tbuf) : "/" + std::to_string(opt.spp));
                r.measured = {"imgtool", "ms", t.median_s * 1e3, t};
                if (!lens && (m.aa == AaMode::center || m.aa == AaMode::corners)) {
                    // The same render with every primary ray traced alone (no 8×8 packets):
                    // ratio = packet time / single-ray time.
                    RenderOptions single = opt;
                    single.packets = false;
                    Timing ts = time_operation([&] { (void)render::render(*scene, single); }, o.timing);
                    r.reference = Measurement{"single rays", "ms", ts.median_s * 1e3, ts};
                    r.extra["packets"] = std::uint64_t(last.stats.packets);
                }
                r.extra = {{"rmse_vs_reference", rmse(last.rgb, ref->rgb)},
                           {"size", std::to_string(o.width) + "x" + std::to_string(o.height)},
                           {"reference_render", "jitter/" + std::to_string(o.ref_spp)},
                           {"primary_rays", std::uint64_t(last.stats.primary_rays)},
                           {"rays_total", std::uint64_t(last.stats.primary_rays + last.stats.shadow_rays +
                                                        last.stats.reflection_rays + last.stats.refraction_rays)},
                           {"threads", o.threads}};
                const double e = rmse(last.rgb, ref->rgb);
                if (m.aa == AaMode::adaptive) {
                    r.extra["samples_per_pixel"] = double(last.stats.samples) / (double(o.width) * o.height);
                    r.extra["cap"] = 64;
                    adaptive_curve.push_back({e, t.median_s * 1e3});
                }
                if (m.aa == AaMode::jitter && m.spp == 16) jitter16_ms = t.median_s * 1e3, jitter16_rmse = e;
                report.add(std::move(r));
            }
            // The adaptive curve's time at jitter/16's RMSE: log-log interpolation between the two
            // thresholds that bracket it (none when the curve does not reach it).
            // When every threshold measured already has a lower RMSE, the fastest one's time is an
            // upper bound (reported as such).
            std::sort(adaptive_curve.begin(), adaptive_curve.end());
            const bool below = !adaptive_curve.empty() && adaptive_curve.back().first <= jitter16_rmse;
            if (below) adaptive_curve.push_back(adaptive_curve.back());
            for (std::size_t i = 0; i + 1 < adaptive_curve.size() && jitter16_ms > 0; ++i) {
                const auto [e0, t0] = adaptive_curve[i];
                const auto [e1, t1] = adaptive_curve[i + 1];
                if (!below && (!(e0 <= jitter16_rmse && jitter16_rmse <= e1) || e0 <= 0)) continue;
                if (below && i + 2 != adaptive_curve.size()) continue;
                const double f = e1 > e0 ? std::log(jitter16_rmse / e0) / std::log(e1 / e0) : 0;
                const double ms = below ? t1 : std::exp(std::log(t0) + f * (std::log(t1) - std::log(t0)));
                Record r;
                r.area = "render";
                r.input = name;
                r.operation = "equal-error";
                r.variant = "adaptive at jitter/16's RMSE";
                Timing ti;
                ti.median_s = ms / 1e3;
                r.measured = {"imgtool adaptive (interpolated)", "ms", ms, ti};
                Timing tj;
                tj.median_s = jitter16_ms / 1e3;
                r.reference = Measurement{"jitter/16", "ms", jitter16_ms, tj};
                r.extra = {{"rmse", jitter16_rmse},
                           {"estimate", below ? "upper bound: the largest threshold measured already has RMSE " +
                                                    std::to_string(e1)
                                              : "log-log interpolation between two thresholds"}};
                report.add(std::move(r));
                break;
            }
        }
    }
    if (!o.skip_aa && !o.plot.empty()) {
        const std::string svg = aa_plot_svg(report);
        if (Status st = write_file_atomic(o.plot, std::span(reinterpret_cast<const std::uint8_t*>(svg.data()), svg.size()));
            !st)
            return st.error();
    }
    if (!o.skip_rays) {
        if (auto st = povray_bench(o, report); !st) return st.error();
        auto desc = load_scene(o.scene_dir + "/bunny.json");
        if (!desc) return desc.error();
        auto bunny = scene_at_frame(*desc, 0);
        if (!bunny) return bunny.error();
        if (auto st = primary_ray_bench("bunny", *bunny, o, report); !st) return st.error();
        Scene big;
        const auto big_mesh = generated_mesh(o.mesh_triangles);
        big.triangles = expanded(*big_mesh);
        big.materials.push_back(Material{});
        big.camera.eye = {0, 1.6, 2.6};
        big.camera.look_at = {0, 0, 0};
        big.camera.fov_deg = 45;
        // Instancing: 100 bunnies (flattened too), and a forest of --forest-instances copies
        // of the generated mesh (instanced only: flattened it would not fit).
        auto bunny_mesh = std::make_shared<const CompactMesh>(CompactMesh::from_triangles(bunny->triangles));
        if (auto st = instance_bench("bunny", *bunny, bunny_mesh, 100, 0.5, 320, 240, true, o, report); !st)
            return st.error();
        Scene forest_base = big;
        std::vector<Triangle>().swap(forest_base.triangles);
        forest_base.camera.eye = {0, 30, 40};
        forest_base.camera.look_at = {0, 0, -40};
        if (o.forest_instances > 0) {
            if (auto st = instance_bench("torus " + std::to_string(big_mesh->size()) + " tri", forest_base, big_mesh,
                                         o.forest_instances, 2.5, 640, 480, false, o, report);
                !st)
                return st.error();
        }
        if (auto st = primary_ray_bench("torus", std::move(big), o, report); !st) return st.error();
    }
    return report;
}

}  // namespace imgtool::bench
