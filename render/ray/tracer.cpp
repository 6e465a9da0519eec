// Tiled, multi-threaded rendering with the anti-aliasing modes of sampling.hpp.
#include "render/ray/tracer.hpp"

#include <atomic>
#include <chrono>
#include <cmath>

#include "color/core/parallel.hpp"
#include "color/transfer.hpp"
#include "render/scene/camera.hpp"
#include "render/ray/adaptive.hpp"
#include "render/ray/packet.hpp"
#include "render/ray/shade.hpp"
#include "render/scene/texture.hpp"

namespace imgtool::render {

namespace {

constexpr int kTile = 16;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Renderer {
    const Scene& scene;
    const RenderOptions& opt;
    const CameraModel& cam;
    const ShadeContext& ctx;
    int width, height;
    RenderResult& out;

    // One camera sample through image point (px, py) with its own generator (lens point).
    Vec3 sample(double px, double py, Pcg32& rng, Stats& st) const {
        ++st.samples;
        double lu = 0.5, lv = 0.5;
        if (cam.thin_lens()) {
            lu = rng.uniform();
            lv = rng.uniform();
        }
        return trace(ctx, cam.ray(px, py, lu, lv), 0, 1.0, RayKind::primary, st);
    }

    // A sample at an image point shared between pixels (corner rays): its generator depends
    // on the point only, so each pixel that shares it computes the same colour. Coordinates
    // are in units of 1/2^levels pixel.
    Vec3 shared_sample(long long gx, long long gy, int levels, Stats& st) const {
        const double s = 1.0 / double(1 << levels);
        Pcg32 rng(pixel_seed(opt.seed, int(gx), int(gy), opt.frame ^ (levels << 24)), 7);
        Vec3 c{0};
        const int lens = cam.thin_lens() ? std::max(1, opt.spp) : 1;
        for (int i = 0; i < lens; ++i) c += sample(gx * s, gy * s, rng, st);
        return c / double(lens);
    }

    static double difference(const Vec3& a, const Vec3& b) { return max_component(vabs(a - b)); }

    // Subdividing supersampling of the square with corner grid coordinates (x0, y0) and side
    // `size` (in fine units, 2^levels per pixel): if the corners differ by more than the
    // threshold and the square can still be split, split it into four.
    Vec3 subdivide(long long x0, long long y0, long long size, const Vec3 c[4], int level,
                  Stats& st) const {
        const Vec3 mean = (c[0] + c[1] + c[2] + c[3]) * 0.25;
        double diff = 0;
        for (int i = 0; i < 4; ++i) diff = std::max(diff, difference(c[i], mean));
        const double threshold = opt.adaptive_threshold >= 0 ? opt.adaptive_threshold : 0.05;
        if (diff <= threshold || level >= opt.adaptive_levels || size < 2) return mean;
        ++st.adaptive_subdivisions;
        const int L = opt.adaptive_levels;
        const long long h = size / 2;
        const Vec3 top = shared_sample(x0 + h, y0, L, st);
        const Vec3 left = shared_sample(x0, y0 + h, L, st);
        const Vec3 mid = shared_sample(x0 + h, y0 + h, L, st);
        const Vec3 right = shared_sample(x0 + size, y0 + h, L, st);
        const Vec3 bottom = shared_sample(x0 + h, y0 + size, L, st);
        // Corner order: top-left, top-right, bottom-left, bottom-right.
        const Vec3 q0[4] = {c[0], top, left, mid}, q1[4] = {top, c[1], mid, right};
        const Vec3 q2[4] = {left, mid, c[2], bottom}, q3[4] = {mid, right, bottom, c[3]};
        return (subdivide(x0, y0, h, q0, level + 1, st) + subdivide(x0 + h, y0, h, q1, level + 1, st) +
                subdivide(x0, y0 + h, h, q2, level + 1, st) +
                subdivide(x0 + h, y0 + h, h, q3, level + 1, st)) * 0.25;
    }

    // Packets apply to pinhole cameras: a thin lens gives every ray its own origin.
    bool use_packets() const { return opt.packets && !cam.thin_lens(); }

    // Colours of a gw×gh grid of primary rays (ray_at(x, y) gives each), traced in 8×8
    // packets; out[y·gw + x].
    template <class RayAt>
    void trace_grid(int gw, int gh, RayAt&& ray_at, Vec3* out, Stats& st) const {
        constexpr int kBlock = 8;
        Ray rays[kBlock * kBlock];
        Hit hits[kBlock * kBlock];
        std::vector<std::int8_t> visibility;
        for (int by = 0; by < gh; by += kBlock) {
            for (int bx = 0; bx < gw; bx += kBlock) {
                std::size_t index[kBlock * kBlock];
                const int n = for_each_in_block(bx, by, gw, gh, [&](int i, int x, int y) {
                    index[i] = std::size_t(y) * gw + x;
                    rays[i] = ray_at(x, y);
                });
                st.samples += std::uint64_t(n);
                st.primary_rays += std::uint64_t(n);
                const std::uint64_t found = ctx.world.nearest_packet(rays, n, hits, st);
                shadow_packets(rays, hits, n, found, visibility, st);
                for (int i = 0; i < n; ++i)
                    out[index[i]] = (found >> i & 1) ? shade(ctx, rays[i], hits[i], 0, 1.0, st, nullptr,
                                                             visibility.data() + std::size_t(i) * scene.lights.size())
                                                     : scene.background;
            }
        }
    }

    // Shadow packets: the shadow rays of a primary packet's hits towards one point or spot light
    // share an end point, so they are traced reversed — from the light, a common origin — as one
    // packet of occlusion queries (SceneIntersector::occluded_packet); visibility[i·lights + l]
    // gets 1 (lit) or 0 (blocked), or −1 where shade() traces the ray itself (directional
    // lights, no shadow ray needed, packets off). The segment is the same one the forward ray
    // tests, so the answer agrees with it except for hits that graze within rounding of an
    // edge or an end point.
    void shadow_packets(const Ray* rays, const Hit* hits, int n, std::uint64_t found, std::vector<std::int8_t>& visibility,
                        Stats& st) const {
        const std::size_t lights = scene.lights.size();
        visibility.assign(std::size_t(n) * lights, -1);
        if (!ctx.plan.shadows || !opt.packets || !opt.shadow_packets || ctx.plan.accel != AccelKind::bvh) return;
        Ray back[kPacketMax];
        int who[kPacketMax];
        for (std::size_t li = 0; li < lights; ++li) {
            const Light& light = scene.lights[li];
            if (light.kind == LightKind::directional) continue;
            int m = 0;
            double tmin = 0;
            for (int i = 0; i < n; ++i) {
                Ray sr;
                Vec3 L, l;
                if (!(found >> i & 1) || !light_at_hit(rays[i], hits[i], light, L, l, sr)) continue;
                // Reversed: from the light to the forward ray's origin; the forward ray's 2·eps
                // gap at the light becomes the common tmin.
                const Vec3 to = sr.origin - light.position;
                const double len = length(to);
                back[m] = {light.position, to / len, 0, len};
                tmin = std::max(tmin, len - sr.tmax);
                who[m++] = i;
            }
            if (m < 2) continue;  // nothing to share: shade() traces it
            for (int k = 0; k < m; ++k) back[k].tmin = tmin;
            const std::uint64_t blocked = ctx.world.occluded_packet(back, m, st);
            for (int k = 0; k < m; ++k) visibility[std::size_t(who[k]) * lights + li] = std::int8_t(!(blocked >> k & 1));
        }
    }

    void aov_pixel(int x, int y, Stats& st) const {
        Ray r = cam.ray(x + 0.5, y + 0.5);
        Hit hit;
        const std::size_t i = std::size_t(y) * width + x;
        if (!ctx.world.nearest(r, hit, st)) {
            out.depth[i] = INFINITY;
            return;
        }
        const Material& m = scene.materials[hit.material];
        Vec3 kd = m.kd;
        if (m.texture >= 0) kd = kd * sample_texture(scene.textures[m.texture], hit.point, hit.u, hit.v);
        out.depth[i] = float(hit.t * length(r.dir));
        for (int k = 0; k < 3; ++k) {
            out.normal[3 * i + k] = float(hit.normal[k]);
            out.albedo[3 * i + k] = float(kd[k]);
        }
    }

    AdaptiveSampling adaptive_cfg;

    // The adaptive sampler over the tile (render/ray/adaptive.hpp), before the pixel loop.
    void adaptive_samples(int x0, int y0, int tw, int th, std::vector<AdaptivePixel>& px,
                          std::vector<std::uint16_t>& cells, Stats& st) const {
        const int levels = std::clamp(adaptive_cfg.levels, 1, 6);
        const std::size_t cap = std::size_t(1) << (2 * levels);
        const bool lens = cam.thin_lens();
        px.assign(std::size_t(tw) * th, AdaptivePixel{});
        cells.assign(px.size() * cap * (lens ? 2 : 1), 0);
        for (int y = 0; y < th; ++y) {
            for (int x = 0; x < tw; ++x) {
                AdaptivePixel& p = px[std::size_t(y) * tw + x];
                p.rng = Pcg32(pixel_seed(opt.seed, x0 + x, y0 + y, opt.frame), 3);
                p.cells = cells.data() + (std::size_t(y) * tw + x) * cap;
                if (lens) p.lens_cells = cells.data() + (px.size() + std::size_t(y) * tw + x) * cap;
            }
        }
        AdaptivePixel::Scratch scratch;
        st.adaptive_subdivisions += adaptive_tile(adaptive_cfg, tw, th, px.data(), scratch,
                                                  [&](int i, double u, double v, double lu, double lv) {
            ++st.samples;
            return trace(ctx, cam.ray(x0 + i % tw + u, y0 + i / tw + v, lu, lv), 0, 1.0, RayKind::primary, st);
        });
    }

    void tile(int tx, int ty, Stats& st) const {
        const int x0 = tx * kTile, y0 = ty * kTile;
        const int x1 = std::min(width, x0 + kTile), y1 = std::min(height, y0 + kTile);
        const int tw = x1 - x0, th = y1 - y0;
        std::vector<Vec3> corners;
        const int L = opt.aa == AaMode::subdivide ? opt.adaptive_levels : 0;
        if (opt.aa == AaMode::corners || opt.aa == AaMode::subdivide) {
            // The corner grid of the tile: (tw+1)·(th+1) rays for tw·th pixels.
            corners.resize(std::size_t(tw + 1) * (th + 1));
            if (use_packets()) {
                // Without a lens a shared sample is the one ray through the corner point.
                trace_grid(tw + 1, th + 1, [&](int x, int y) { return cam.ray(x0 + x, y0 + y); },
                           corners.data(), st);
            } else {
                for (int y = 0; y <= th; ++y)
                    for (int x = 0; x <= tw; ++x)
                        corners[std::size_t(y) * (tw + 1) + x] =
                            shared_sample((long long)(x0 + x) << L, (long long)(y0 + y) << L, L, st);
            }
        }
        std::vector<AdaptivePixel> adaptive_px;
        std::vector<std::uint16_t> adaptive_cells;
        if (opt.aa == AaMode::adaptive) adaptive_samples(x0, y0, tw, th, adaptive_px, adaptive_cells, st);
        std::vector<Vec3> centre;
        if (opt.aa == AaMode::center && opt.spp == 1 && use_packets()) {
            centre.resize(std::size_t(tw) * th);
            trace_grid(tw, th, [&](int x, int y) { return cam.ray(x0 + x + 0.5, y0 + y + 0.5); },
                       centre.data(), st);
        }
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                ++st.pixels;
                Vec3 c{0};
                switch (opt.aa) {
                    case AaMode::center: {
                        if (!centre.empty()) {
                            c = centre[std::size_t(y - y0) * tw + (x - x0)];
                            break;
                        }
                        Pcg32 rng(pixel_seed(opt.seed, x, y, opt.frame), 1);
                        const int n = std::max(1, opt.spp);
                        for (int i = 0; i < n; ++i) c += sample(x + 0.5, y + 0.5, rng, st);
                        c = c / double(n);
                        break;
                    }
                    case AaMode::jitter: {
                        Pcg32 rng(pixel_seed(opt.seed, x, y, opt.frame), 2);
                        const int n = std::max(1, int(std::ceil(std::sqrt(double(opt.spp)) - 1e-9)));
                        for (int j = 0; j < n; ++j)
                            for (int i = 0; i < n; ++i)
                                c += sample(x + (i + rng.uniform()) / n, y + (j + rng.uniform()) / n, rng, st);
                        c = c / double(n * n);
                        break;
                    }
                    case AaMode::adaptive:
                        c = adaptive_px[std::size_t(y - y0) * tw + (x - x0)].mean();
                        break;
                    case AaMode::corners:
                    case AaMode::subdivide: {
                        const int lx = x - x0, ly = y - y0;
                        auto at = [&](int cx, int cy) { return corners[std::size_t(cy) * (tw + 1) + cx]; };
                        const Vec3 q[4] = {at(lx, ly), at(lx + 1, ly), at(lx, ly + 1), at(lx + 1, ly + 1)};
                        if (opt.aa == AaMode::corners) {
                            c = (q[0] + q[1] + q[2] + q[3]) * 0.25;
                        } else {
                            c = subdivide((long long)x << L, (long long)y << L, 1LL << L, q, 0, st);
                        }
                        break;
                    }
                }
                float* px = &out.rgb[3 * (std::size_t(y) * width + x)];
                px[0] = float(c.x);
                px[1] = float(c.y);
                px[2] = float(c.z);
                if (opt.aov) aov_pixel(x, y, st);
            }
        }
    }
};

}  // namespace

Result<RenderResult> render(const Scene& scene, const RenderOptions& options) {
    RenderResult out;
    Camera cam = scene.camera;
    if (options.width > 0) cam.width = options.width;
    if (options.height > 0) cam.height = options.height;
    if (cam.width <= 0 || cam.height <= 0 || std::uint64_t(cam.width) * cam.height > (1ull << 28)) {
        return make_error(ErrorKind::invalid_argument,
                          "image size " + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                              " is out of range");
    }
    if (options.spp < 1 || options.spp > 65536)
        return make_error(ErrorKind::invalid_argument, "spp must be in 1..65536");
    if (options.adaptive_levels < 0 || options.adaptive_levels > 6)
        return make_error(ErrorKind::invalid_argument, "adaptive levels must be in 0..6");
    if (options.aa == AaMode::adaptive && options.adaptive_levels < 1)
        return make_error(ErrorKind::invalid_argument, "adaptive sampling needs levels in 1..6 (4^levels samples at most)");
    if (!std::isfinite(options.adaptive_threshold))
        return make_error(ErrorKind::invalid_argument, "adaptive threshold must be a finite number");
    out.width = cam.width;
    out.height = cam.height;
    const auto t_build = Clock::now();
    out.plan = make_plan(scene, options.accel);
    SceneIntersector world(scene, out.plan.accel, options.threads);
    out.accel_nodes = world.bvh().nodes().size();
    out.memory = world.memory();
    out.triangles = scene.triangles.size();
    out.times.build_s = seconds_since(t_build);

    ShadeContext ctx{scene, world, out.plan,
                     options.max_depth >= 0 ? options.max_depth : scene.max_depth,
                     options.min_weight >= 0 ? options.min_weight : scene.min_weight};
    CameraModel camera(cam);
    out.rgb.assign(std::size_t(out.width) * out.height * 3, 0.0f);
    if (options.aov) {
        out.depth.assign(std::size_t(out.width) * out.height, 0.0f);
        out.normal.assign(std::size_t(out.width) * out.height * 3, 0.0f);
        out.albedo.assign(std::size_t(out.width) * out.height * 3, 0.0f);
    }
    Renderer r{scene, options, camera, ctx, out.width, out.height, out, {}};
    if (options.adaptive_threshold >= 0) r.adaptive_cfg.threshold = options.adaptive_threshold;
    r.adaptive_cfg.levels = options.adaptive_levels;
    const int tiles_x = (out.width + kTile - 1) / kTile, tiles_y = (out.height + kTile - 1) / kTile;
    const int tiles = tiles_x * tiles_y;
    // Tiles are handed out one at a time by oneTBB's work stealing (color/core/parallel.hpp):
    // each tile writes only its own pixels, so the image does not depend on the thread count or
    // the schedule; the integer counters are summed per worker.
    out.threads = std::min(resolve_threads(options.threads), std::max(1, tiles));
    std::vector<Stats> per_worker(std::size_t(max_workers(out.threads)));
    std::atomic<int> done{0};
    const auto t_trace = Clock::now();
    parallel_for_workers(std::size_t(tiles), out.threads, 1, [&](std::size_t begin, std::size_t end, int worker) {
        for (std::size_t t = begin; t < end; ++t) {
            // Each tile with its own shadow cache (and so its own context and renderer view).
            ShadowCache cache(scene.lights.size(), std::max(0, ctx.max_depth));
            ShadeContext tile_ctx = ctx;
            if (options.shadow_cache) tile_ctx.shadow_cache = &cache;
            const Renderer rt{scene, options, camera, tile_ctx, out.width, out.height, out, r.adaptive_cfg};
            rt.tile(int(t) % tiles_x, int(t) / tiles_x, per_worker[std::size_t(worker)]);
            const int d = done.fetch_add(1) + 1;
            if (options.progress) options.progress(d, tiles);
        }
    });
    out.times.trace_s = seconds_since(t_trace);
    for (const Stats& s : per_worker) out.stats += s;
    return out;
}

Result<Image> to_srgb8(const RenderResult& r) {
    auto img = Image::create(r.width, r.height, 3, SampleType::uint8, ColorSpace::srgb);
    if (!img) return img.error();
    for (int y = 0; y < r.height; ++y) {
        std::uint8_t* row = img->row_as<std::uint8_t>(y);
        const float* src = &r.rgb[std::size_t(y) * r.width * 3];
        for (int i = 0; i < r.width * 3; ++i)
            row[i] = std::uint8_t(std::lround(color::srgb_encode_clamped(src[i]) * 255.0));
    }
    return img;
}

Result<Image> to_linear_float(const RenderResult& r) {
    auto img = Image::create(r.width, r.height, 3, SampleType::float32, ColorSpace::linear_srgb);
    if (!img) return img.error();
    for (int y = 0; y < r.height; ++y) {
        float* row = img->row_as<float>(y);
        const float* src = &r.rgb[std::size_t(y) * r.width * 3];
        std::copy(src, src + std::size_t(r.width) * 3, row);
    }
    return img;
}

}  // namespace imgtool::render
