// The geometry half of the pipeline (detail/pipeline.hpp): object → clip coordinates, primitive
// assembly, trivial reject by outcodes, face culling by the sign of the window-space area,
// lighting of exactly the vertices that survive, Sutherland–Hodgman clipping in homogeneous
// space, perspective divide, window-to-viewport mapping, and binning into screen tiles.
//
// Passes, each parallel over fixed-size pieces (so the result does not depend on the thread
// count): (1) transform every vertex (SIMD kernel), outcode, window position when inside;
// (2) assemble primitives per chunk, reject and cull, mark the vertices (and sides) that need
// lighting; (3) light the marked vertices; (4) clip, project and bin per chunk.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "render/raster/detail/assembly.hpp"
#include "render/raster/detail/pipeline.hpp"
#include "render/raster/detail/vertex_kernels.hpp"
#include "render/raster/transform.hpp"

namespace imgtool::render::raster::detail {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr int kVertexChunk = 32768;

// Round half away from zero, inline (std::lround is a library call). Inside the view volume
// |x_w| ≤ 2^15 + 2^14 pixels, so the fixed-point value fits an int32.
inline std::int32_t round_fixed(double v) { return std::int32_t(v >= 0 ? v + 0.5 : v - 0.5); }

// Window mapping of §2.11.1: x_w = (p_x/2)·x_d + o_x, z_w = ((f − n)/2)·z_d + (n + f)/2.
struct Viewport {
    double ox, oy, px, py, zs, zo;
    explicit Viewport(const GeometryState& gs) {
        px = gs.viewport[2];
        py = gs.viewport[3];
        ox = gs.viewport[0] + px / 2;
        oy = gs.viewport[1] + py / 2;
        zs = (gs.depth_far - gs.depth_near) / 2;
        zo = (gs.depth_far + gs.depth_near) / 2;
    }
    // Clip coordinates (w > 0) to fixed-point x, y (1/256 pixel, rounded) and window z.
    void map(float x, float y, float z, float w, std::int32_t& fx, std::int32_t& fy, float& zw,
             float& inv_w) const {
        const double iw = 1.0 / double(w);
        const double xw = px / 2 * (x * iw) + ox, yw = py / 2 * (y * iw) + oy;
        fx = round_fixed(xw * kSubpixel);
        fy = round_fixed(yw * kSubpixel);
        zw = float(zs * (z * iw) + zo);
        inv_w = float(iw);
    }
};

Mat4f to_float(const Mat4& m) {
    Mat4f r;
    for (int i = 0; i < 16; ++i) r.m[i] = float(m.m[i]);
    return r;
}

float fetch(const AttribSource& s, std::uint32_t v, int k, float fallback) {
    if (k >= s.size) return fallback;
    const int stride = s.stride ? s.stride : s.size;
    return s.data[std::size_t(v) * stride + k];
}

}  // namespace

VaryingLayout make_layout(const FragmentState& fs, bool hook, bool unit) {
    VaryingLayout l;
    int n = 0;
    if (fs.lighting && fs.shading == Shading::phong) {
        l.eye_pos = n; n += 3;
        l.eye_normal = n; n += 3;
        l.primary = n; n += 4;  // current colour, for colour material per fragment
    } else {
        l.primary = n; n += 4;
        if (fs.lighting && fs.separate_specular) { l.secondary = n; n += 3; }
    }
    if (hook) { l.world_pos = n; n += 3; }
    if (hook || unit) { l.texcoord = n; n += 3; }  // s, t, q: divided per fragment (§3.8.8)
    l.count = n;
    return l;
}

void build_batch(const DrawInput& in, const GeometryState& gs, Batch& out, GeometryScratch& scratch,
                 RasterStats& stats) {
    const auto t_begin = Clock::now();
    out.fs = gs.fragment;
    // Feedback returns per-vertex colours: per-pixel lighting is evaluated at the vertices.
    if (gs.feedback && out.fs.shading == Shading::phong) out.fs.shading = Shading::gouraud;
    const bool hook = bool(gs.fragment.texture);
    const bool unit = bool(gs.fragment.tex.texture);
    const bool textured = hook || unit;
    out.fs.layout = make_layout(out.fs, hook, unit);
    if (out.fs.lighting && out.fs.shading == Shading::phong)
        out.fs.light_state = std::make_shared<LightingState>(gs.lighting);
    const VaryingLayout& L = out.fs.layout;
    const AssembledKind kind = assembled_kind(in.mode);
    const std::uint32_t n_seq = std::uint32_t(std::max(in.count, 0));
    const std::uint32_t n_prims = assembled_count(in.mode, n_seq);
    stats.vertices_in += n_seq;
    if (n_prims == 0) {
        for (Chunk& c : out.chunks) c.prims.clear();  // a reused batch must not keep old work
        return;
    }

    // The vertex range the draw touches.
    std::uint32_t base = std::uint32_t(in.first), last = base + n_seq - 1;
    if (in.indices) {
        base = *std::min_element(in.indices, in.indices + n_seq);
        last = *std::max_element(in.indices, in.indices + n_seq);
    }
    const std::uint32_t N = last - base + 1;
    auto vid = [&](std::uint32_t seq) { return in.indices ? in.indices[seq] - base : seq; };

    const bool two_side = out.fs.lighting && gs.lighting.two_side && out.fs.shading != Shading::phong;
    WindowVertices& wv = out.vertices;
    wv.stride = 4 + L.count;
    const std::uint32_t total = two_side ? 2 * N : N;
    // Buffers keep their capacity from frame to frame (no page faults on reuse); every value
    // read later is written first, except unmarked vertices' varyings, which only feed
    // interpolations whose result is unused (flat shading) and are finite either way.
    wv.xy.resize(std::size_t(total) * 2);
    wv.data.resize(std::size_t(total) * wv.stride);
    std::vector<float>& clip = scratch.clip;
    std::vector<std::uint8_t>& codes = scratch.codes;
    clip.resize(std::size_t(N) * 4);
    codes.resize(N);
    const Viewport vp(gs);
    const int threads = gs.threads;

    // ---- (1) transform ----
    const Mat4f mvp = to_float(gs.projection * gs.modelview);
    const int vchunks = int((N + kVertexChunk - 1) / kVertexChunk);
    parallel_for(vchunks, threads, [&](int c, int) {
        const std::uint32_t a = std::uint32_t(c) * kVertexChunk, b = std::min(N, a + kVertexChunk);
        transform_positions(mvp, in.position.data, in.position.size,
                            in.position.stride ? in.position.stride : in.position.size, base + a,
                            b - a, &clip[std::size_t(a) * 4], gs.simd);
        for (std::uint32_t v = a; v < b; ++v) {
            const float* p = &clip[std::size_t(v) * 4];
            codes[v] = outcode(p[0], p[1], p[2], p[3]);
            if (codes[v] == 0) {
                float* d = wv.at(v);
                vp.map(p[0], p[1], p[2], p[3], wv.xy[2 * v], wv.xy[2 * v + 1], d[0], d[1]);
            }
        }
    });
    stats.transform_s += since(t_begin);

    // ---- (2) assemble, reject, cull, mark ----
    const auto t_setup = Clock::now();
    const int pchunks = int((n_prims + kChunkPrimitives - 1) / kChunkPrimitives);
    std::vector<std::vector<Survivor>>& survivors = scratch.survivors;
    if (survivors.size() < std::size_t(pchunks)) survivors.resize(pchunks);
    std::vector<std::uint8_t>& marks = scratch.marks;
    // Front marks at [v], back marks at [N + v]: every write stores 1, so concurrent chunks
    // need only relaxed atomic stores (plain moves), no read-modify-write.
    marks.assign(std::size_t(two_side ? 2 : 1) * N, 0);
    std::vector<RasterStats> chunk_stats(pchunks);
    const bool flat = out.fs.shading == Shading::flat;
    const bool needs_lighting = out.fs.lighting;
    parallel_for(pchunks, threads, [&](int c, int) {
        RasterStats& st = chunk_stats[c];
        std::vector<Survivor>& sv = survivors[c];
        const std::uint32_t a = std::uint32_t(c) * kChunkPrimitives,
                            b = std::min(n_prims, a + kChunkPrimitives);
        sv.clear();
        sv.reserve(b - a);
        for (std::uint32_t i = a; i < b; ++i) {
            // Independent triangles (vertex-array meshes) inline; every other mode by table 2.8.
            const AssembledPrim ap = in.mode == Primitive::triangles
                                         ? AssembledPrim{{3 * i, 3 * i + 1, 3 * i + 2}, 3 * i + 2, 7}
                                         : assemble(in.mode, n_seq, i);
            Survivor s;
            for (int k = 0; k < 3; ++k) s.v[k] = vid(ap.v[k]);
            s.provoking = vid(ap.provoking);
            s.edges = ap.edges;
            s.kind = kind;
            s.back = 0;
            const std::uint8_t c0 = codes[s.v[0]], c1 = codes[s.v[1]], c2 = codes[s.v[2]];
            s.clip = std::uint8_t(c0 | c1 | c2);
            if (kind == AssembledKind::triangle) {
                ++st.triangles_in;
                if (c0 & c1 & c2) { ++st.triangles_trivially_rejected; continue; }
                // Facing (§2.14.1, eq. 2.6): the sign of the window-space area. Inside the view
                // volume from the exact fixed-point positions; otherwise from the homogeneous
                // determinant det[x y w], whose sign is the facing of the visible part.
                double area;
                if (s.clip == 0) {
                    const std::int64_t x0 = wv.xy[2 * s.v[0]], y0 = wv.xy[2 * s.v[0] + 1];
                    const std::int64_t x1 = wv.xy[2 * s.v[1]], y1 = wv.xy[2 * s.v[1] + 1];
                    const std::int64_t x2 = wv.xy[2 * s.v[2]], y2 = wv.xy[2 * s.v[2] + 1];
                    area = double((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0));
                } else {
                    const float* p0 = &clip[std::size_t(s.v[0]) * 4];
                    const float* p1 = &clip[std::size_t(s.v[1]) * 4];
                    const float* p2 = &clip[std::size_t(s.v[2]) * 4];
                    area = double(p0[0]) * (double(p1[1]) * p2[3] - double(p2[1]) * p1[3]) -
                           double(p1[0]) * (double(p0[1]) * p2[3] - double(p2[1]) * p0[3]) +
                           double(p2[0]) * (double(p0[1]) * p1[3] - double(p1[1]) * p0[3]);
                }
                if (area == 0) { ++st.triangles_culled; continue; }
                const bool ccw = area > 0;
                const bool front = (gs.front_face == FrontFace::ccw) == ccw;
                if (gs.cull && (gs.cull_face == Face::front_and_back ||
                                (gs.cull_face == Face::back) != front)) {
                    ++st.triangles_culled;
                    continue;
                }
                s.back = front ? 0 : 1;
            } else if (kind == AssembledKind::line) {
                if (c0 & c1) continue;
            } else {
                if (c0) continue;
            }
            if (needs_lighting && out.fs.shading != Shading::phong) {
                std::uint8_t* side_marks = marks.data() + ((two_side && s.back) ? N : 0);
                if (flat) {
                    std::atomic_ref<std::uint8_t>(side_marks[s.provoking]).store(1, std::memory_order_relaxed);
                } else {
                    for (int k = 0; k < 3; ++k)
                        std::atomic_ref<std::uint8_t>(side_marks[s.v[k]]).store(1, std::memory_order_relaxed);
                }
            }
            sv.push_back(s);
        }
    });
    stats.setup_s += since(t_setup);

    // ---- (3) varyings: lighting of the marked vertices, colours, eye space, world space ----
    const auto t_light = Clock::now();
    const Mat4 mv = gs.modelview;
    Mat4 nm;
    if (!normal_matrix(mv, nm)) nm = Mat4::identity();
    double rescale = 1;
    if (gs.rescale_normal && !gs.normalize) {
        // §2.11.3: f = 1/sqrt(m31² + m32² + m33²) of the inverse's third row (its
        // transpose's third column).
        rescale = 1.0 / std::sqrt(nm(0, 2) * nm(0, 2) + nm(1, 2) * nm(1, 2) + nm(2, 2) * nm(2, 2));
    }
    const Mat4f mvf = to_float(mv), nmf = to_float(nm), owf = to_float(gs.object_to_world),
                texf = to_float(gs.texture);
    const bool phong = out.fs.lighting && out.fs.shading == Shading::phong;
    const bool need_eye = out.fs.lighting;
    // Skip the lighting math where no light can reach a material: the colour is then the
    // constant emission + ambient term, computed once (with every light off) for the draw.
    // Colour material makes the material per vertex, so it is never skipped then.
    bool constant_side[2] = {false, false};
    LitColor constant_lit[2];
    if (out.fs.lighting && !gs.lighting.color_material) {
        LightingState dark = gs.lighting;
        dark.enabled.fill(false);
        for (int side = 0; side < 2; ++side) {
            const MaterialParams mat = effective_material(gs.lighting, side == 1, in.current_color);
            constant_side[side] = lights_reach_nothing(gs.lighting, mat);
            if (constant_side[side]) constant_lit[side] = light_point(dark, mat, {0, 0, 0}, {0, 0, 1});
        }
        if (phong && constant_side[0] && (constant_side[1] || !gs.lighting.two_side)) {
            out.fs.constant_light = true;
            out.fs.constant_color = constant_lit[0];
            if (gs.lighting.two_side && !(constant_lit[0].primary.x == constant_lit[1].primary.x &&
                                          constant_lit[0].primary.y == constant_lit[1].primary.y &&
                                          constant_lit[0].primary.z == constant_lit[1].primary.z &&
                                          constant_lit[0].primary.w == constant_lit[1].primary.w))
                out.fs.constant_light = false;  // two different constants: light per fragment
        }
    }
    // SINGLE_COLOR: primary + secondary per vertex (clamped again in gl mode, §2.14.6);
    // SEPARATE_SPECULAR_COLOR: both kept for the fragment stage.
    const bool separate = out.fs.separate_specular;
    const bool clamp_sum = gs.lighting.specular_model == SpecularModel::gl;
    auto store_lit = [&](float* t, const LitColor& lc) {
        if (separate) {
            t[L.primary] = lc.primary.x; t[L.primary + 1] = lc.primary.y;
            t[L.primary + 2] = lc.primary.z; t[L.primary + 3] = lc.primary.w;
            t[L.secondary] = lc.secondary.x; t[L.secondary + 1] = lc.secondary.y;
            t[L.secondary + 2] = lc.secondary.z;
            return;
        }
        const float c[3] = {lc.primary.x + lc.secondary.x, lc.primary.y + lc.secondary.y,
                            lc.primary.z + lc.secondary.z};
        for (int k = 0; k < 3; ++k) t[L.primary + k] = clamp_sum ? std::min(c[k], 1.0f) : c[k];
        t[L.primary + 3] = lc.primary.w;
    };
    // Without colour material the material is the same for every vertex of the draw.
    const MaterialParams fixed_material[2] = {effective_material(gs.lighting, false, in.current_color),
                                              effective_material(gs.lighting, true, in.current_color)};
    std::vector<std::uint64_t> lit_counts(vchunks, 0);
    parallel_for(vchunks, threads, [&](int c, int) {
        const std::uint32_t a = std::uint32_t(c) * kVertexChunk, b = std::min(N, a + kVertexChunk);
        std::uint64_t lit = 0;
        for (std::uint32_t v = a; v < b; ++v) {
            // Vertices no surviving triangle uses (culled, rejected) cost nothing more.
            if (need_eye && !phong && !two_side && !textured && marks[v] == 0) continue;
            const std::uint32_t src = base + v;
            const float pos[4] = {fetch(in.position, src, 0, 0), fetch(in.position, src, 1, 0),
                                  fetch(in.position, src, 2, 0), fetch(in.position, src, 3, 1)};
            Vec4f col = in.current_color;
            if (in.color.data)
                col = {fetch(in.color, src, 0, 1), fetch(in.color, src, 1, 1), fetch(in.color, src, 2, 1),
                       fetch(in.color, src, 3, 1)};
            float* d = wv.at(v);
            float* vy = d + 4;
            if (hook) {
                const Vec4f w = mul(owf, pos);
                const float iw = w.w != 0 ? 1.0f / w.w : 1.0f;
                vy[L.world_pos] = w.x * iw;
                vy[L.world_pos + 1] = w.y * iw;
                vy[L.world_pos + 2] = w.z * iw;
            }
            if (textured) {
                Vec4f tc = in.current_texcoord;
                if (in.texcoord.data)
                    tc = {fetch(in.texcoord, src, 0, 0), fetch(in.texcoord, src, 1, 0),
                          fetch(in.texcoord, src, 2, 0), fetch(in.texcoord, src, 3, 1)};
                if (gs.texgen[0].enabled || gs.texgen[1].enabled) {
                    // §2.11.4: generated coordinates replace s and/or t.
                    const Vec4f e4 = mul(mvf, pos);
                    Vec3f nrm = in.current_normal;
                    if (in.normal.data)
                        nrm = {fetch(in.normal, src, 0, 0), fetch(in.normal, src, 1, 0), fetch(in.normal, src, 2, 0)};
                    const float n4[4] = {nrm.x, nrm.y, nrm.z, 0};
                    const Vec3f en = normalize(xyz(mul(nmf, n4)));
                    float sm_s = 0.5f, sm_t = 0.5f;
                    if (gs.texgen[0].mode == TexGenMode::sphere_map || gs.texgen[1].mode == TexGenMode::sphere_map)
                        sphere_map(normalize(Vec3f{e4.x, e4.y, e4.z}), en, sm_s, sm_t);
                    float* coord[2] = {&tc.x, &tc.y};
                    for (int k = 0; k < 2; ++k) {
                        const TexGen& g = gs.texgen[k];
                        if (!g.enabled) continue;
                        const Vec4f& pl = g.mode == TexGenMode::object_linear ? g.object_plane : g.eye_plane;
                        const float ep[4] = {e4.x, e4.y, e4.z, e4.w};
                        const float* pp = g.mode == TexGenMode::object_linear ? pos : ep;
                        *coord[k] = g.mode == TexGenMode::sphere_map
                                        ? (k == 0 ? sm_s : sm_t)
                                        : pl.x * pp[0] + pl.y * pp[1] + pl.z * pp[2] + pl.w * pp[3];
                    }
                }
                const float tcv[4] = {tc.x, tc.y, tc.z, tc.w};
                const Vec4f t = mul(texf, tcv);
                // s, t and q are interpolated and divided per fragment (§3.5.1, §3.8.8), not per
                // vertex: s/q is not linear across a primitive whose vertices differ in q.
                vy[L.texcoord] = t.x;
                vy[L.texcoord + 1] = t.y;
                vy[L.texcoord + 2] = t.w;
            }
            if (!need_eye) {
                // Unlit: the current colour, clamped to [0, 1] (§2.14.6).
                const float cc[4] = {col.x, col.y, col.z, col.w};
                for (int k = 0; k < 4; ++k) vy[L.primary + k] = std::clamp(cc[k], 0.0f, 1.0f);
                continue;
            }
            if (two_side) {
                // The back-lit copy shares the position; unmarked copies keep these values.
                wv.xy[2 * (N + v)] = wv.xy[2 * v];
                wv.xy[2 * (N + v) + 1] = wv.xy[2 * v + 1];
                std::copy(d, d + wv.stride, wv.at(N + v));
            }
            const std::uint8_t m = std::uint8_t(marks[v] | (two_side ? marks[N + v] << 1 : 0));
            if (!phong && m == 0) continue;
            if (!phong && (constant_side[0] || !(m & 1)) && (constant_side[1] || !(m & 2))) {
                for (int side = 0; side < 2; ++side)
                    if (m & (1 << side)) store_lit(side ? wv.at(N + v) + 4 : vy, constant_lit[side]);
                continue;
            }
            // Eye coordinates (the lighting equation uses the eye-space point, divided by w).
            const Vec4f e4 = mul(mvf, pos);
            const float iw = e4.w != 0 ? 1.0f / e4.w : 1.0f;
            const Vec3f e{e4.x * iw, e4.y * iw, e4.z * iw};
            Vec3f nrm = in.current_normal;
            if (in.normal.data)
                nrm = {fetch(in.normal, src, 0, 0), fetch(in.normal, src, 1, 0), fetch(in.normal, src, 2, 0)};
            const float n4[4] = {nrm.x, nrm.y, nrm.z, 0};
            Vec3f en = xyz(mul(nmf, n4));
            if (gs.normalize) en = normalize(en);
            else if (rescale != 1) en = en * float(rescale);
            if (phong) {
                vy[L.eye_pos] = e.x; vy[L.eye_pos + 1] = e.y; vy[L.eye_pos + 2] = e.z;
                vy[L.eye_normal] = en.x; vy[L.eye_normal + 1] = en.y; vy[L.eye_normal + 2] = en.z;
                vy[L.primary] = col.x; vy[L.primary + 1] = col.y;
                vy[L.primary + 2] = col.z; vy[L.primary + 3] = col.w;
                continue;
            }
            for (int side = 0; side < 2; ++side) {
                if (!(m & (1 << side))) continue;
                const bool back = side == 1;
                const LitColor lc =
                    constant_side[side] ? constant_lit[side]
                    : gs.lighting.color_material
                        ? light_point(gs.lighting, effective_material(gs.lighting, back, col), e, back ? -en : en)
                        : light_point(gs.lighting, fixed_material[side], e, back ? -en : en);
                lit += constant_side[side] ? 0 : 1;
                store_lit(back ? wv.at(N + v) + 4 : vy, lc);
            }
        }
        lit_counts[c] = lit;
    });
    for (std::uint64_t l : lit_counts) stats.vertices_lit += l;
    stats.lighting_s += since(t_light);

    // ---- (4) clip, project, bin ----
    const auto t_bin = Clock::now();
    if (out.chunks.size() != std::size_t(pchunks)) out.chunks.resize(pchunks);
    const int tiles = gs.tiles_x * gs.tiles_y;
    const std::int64_t tile_fixed = std::int64_t(gs.tile) * kSubpixel;
    parallel_for(pchunks, threads, [&](int c, int) {
        Chunk& ch = out.chunks[c];
        RasterStats& st = chunk_stats[c];
        ch.vertices.stride = wv.stride;
        ch.vertices.xy.clear();
        ch.vertices.data.clear();
        ch.prims.clear();
        ch.feedback.clear();
        if (ch.bins.size() != std::size_t(tiles)) ch.bins.assign(tiles, {});
        for (auto& b : ch.bins) b.clear();
        auto vertex_xy = [&](std::uint32_t id, std::int32_t& x, std::int32_t& y) {
            if (id & kChunkVertexBit) {
                x = ch.vertices.xy[2 * (id & ~kChunkVertexBit)];
                y = ch.vertices.xy[2 * (id & ~kChunkVertexBit) + 1];
            } else {
                x = wv.xy[2 * id];
                y = wv.xy[2 * id + 1];
            }
        };
        auto feedback_vertex = [&](std::uint32_t id, Vec3f& pos, Vec4f& col) {
            const bool local = id & kChunkVertexBit;
            const std::uint32_t i = id & ~kChunkVertexBit;
            const std::int32_t* xy = local ? &ch.vertices.xy[2 * i] : &wv.xy[2 * id];
            const float* d = local ? ch.vertices.at(i) : wv.at(id);
            pos = {float(xy[0]) / kSubpixel, float(xy[1]) / kSubpixel, d[0]};
            col = {d[4 + L.primary], d[5 + L.primary], d[6 + L.primary], d[7 + L.primary]};
            if (L.secondary >= 0) {
                col.x += d[4 + L.secondary];
                col.y += d[5 + L.secondary];
                col.z += d[6 + L.secondary];
            }
            if (out.fs.clamp) col = {std::clamp(col.x, 0.0f, 1.0f), std::clamp(col.y, 0.0f, 1.0f),
                                     std::clamp(col.z, 0.0f, 1.0f), std::clamp(col.w, 0.0f, 1.0f)};
        };
        auto record = [&](const Prim& p, int nv, std::uint8_t edges) {
            FeedbackPrimitive f;
            f.kind = nv == 1 ? FeedbackPrimitive::Kind::point
                     : nv == 2 ? FeedbackPrimitive::Kind::line : FeedbackPrimitive::Kind::triangle;
            f.back = p.back;
            f.edges = edges;
            Vec4f provoking_color;
            Vec3f unused;
            feedback_vertex(p.provoking, unused, provoking_color);
            for (int k = 0; k < nv; ++k) {
                feedback_vertex(p.v[k], f.window[k], f.color[k]);
                if (flat) f.color[k] = provoking_color;
            }
            ch.feedback.push_back(f);
        };
        std::uint8_t current_edges = 7;
        auto bin = [&](const Prim& p, int nv) {
            if (gs.feedback) return record(p, nv, current_edges);
            std::int32_t x0, y0;
            vertex_xy(p.v[0], x0, y0);
            std::int64_t minx = x0, maxx = x0, miny = y0, maxy = y0;
            for (int k = 1; k < nv; ++k) {
                std::int32_t x, y;
                vertex_xy(p.v[k], x, y);
                minx = std::min<std::int64_t>(minx, x); maxx = std::max<std::int64_t>(maxx, x);
                miny = std::min<std::int64_t>(miny, y); maxy = std::max<std::int64_t>(maxy, y);
            }
            // Wide points and lines reach beyond their vertices.
            const std::int64_t pad = p.kind == PrimKind::triangle ? 0
                                     : std::int64_t(std::ceil(std::max(out.fs.point_size, gs.line_width))) * kSubpixel;
            minx -= pad; miny -= pad; maxx += pad; maxy += pad;
            const int tx0 = int(std::clamp<std::int64_t>(minx / tile_fixed, 0, gs.tiles_x - 1));
            const int tx1 = int(std::clamp<std::int64_t>(maxx / tile_fixed, 0, gs.tiles_x - 1));
            const int ty0 = int(std::clamp<std::int64_t>(miny / tile_fixed, 0, gs.tiles_y - 1));
            const int ty1 = int(std::clamp<std::int64_t>(maxy / tile_fixed, 0, gs.tiles_y - 1));
            if (maxx < 0 || maxy < 0 || minx >= gs.tiles_x * tile_fixed || miny >= gs.tiles_y * tile_fixed)
                return;
            const std::uint32_t idx = std::uint32_t(ch.prims.size());
            ch.prims.push_back(p);
            for (int ty = ty0; ty <= ty1; ++ty)
                for (int tx = tx0; tx <= tx1; ++tx) ch.bins[ty * gs.tiles_x + tx].push_back(idx);
        };
        auto side_id = [&](std::uint32_t v, bool back) { return (two_side && back) ? v + N : v; };
        auto to_clip_vertex = [&](std::uint32_t v, bool back, ClipVertex& cv) {
            const float* p = &clip[std::size_t(v) * 4];
            cv.x = p[0]; cv.y = p[1]; cv.z = p[2]; cv.w = p[3];
            const float* vy = wv.at(side_id(v, back)) + 4;
            std::copy(vy, vy + L.count, cv.v.begin());
        };
        auto add_clipped = [&](const ClipVertex& cv) -> std::uint32_t {
            std::int32_t fx, fy;
            float zw, iw;
            vp.map(cv.x, cv.y, cv.z, cv.w, fx, fy, zw, iw);
            const std::uint32_t id = ch.vertices.add(fx, fy);
            float* d = ch.vertices.at(id);
            d[0] = zw;
            d[1] = iw;
            std::copy(cv.v.begin(), cv.v.begin() + L.count, d + 4);
            return id | kChunkVertexBit;
        };
        for (const Survivor& s : survivors[c]) {
            const bool back = s.back;
            const std::uint32_t prov = side_id(s.provoking, back);
            const PolygonMode pm = back ? gs.mode_back : gs.mode_front;
            if (s.kind == AssembledKind::point ||
                (s.kind == AssembledKind::triangle && pm == PolygonMode::point)) {
                const int nv = s.kind == AssembledKind::point ? 1 : 3;
                for (int k = 0; k < nv; ++k) {
                    if (codes[s.v[k]]) continue;  // points are clipped by position (§2.14.8)
                    Prim p{{side_id(s.v[k], back), 0, 0}, prov, PrimKind::point, std::uint8_t(back)};
                    ++st.points_rasterized;
                    bin(p, 1);
                }
                continue;
            }
            auto emit_line = [&](std::uint32_t va, std::uint32_t vb) {
                Prim p{{side_id(va, back), side_id(vb, back), 0}, prov, PrimKind::line, std::uint8_t(back)};
                if (codes[va] | codes[vb]) {
                    if (codes[va] & codes[vb]) return;
                    ClipVertex ca, cb;
                    to_clip_vertex(va, back, ca);
                    to_clip_vertex(vb, back, cb);
                    if (!clip_line(ca, cb, L.count)) return;
                    p.v[0] = add_clipped(ca);
                    p.v[1] = add_clipped(cb);
                }
                ++st.lines_rasterized;
                bin(p, 2);
            };
            if (s.kind == AssembledKind::line) {
                emit_line(s.v[0], s.v[1]);
                continue;
            }
            if (pm == PolygonMode::line) {
                for (int k = 0; k < 3; ++k)
                    if (s.edges & (1 << k)) emit_line(s.v[k], s.v[(k + 1) % 3]);
                continue;
            }
            current_edges = s.edges;
            if (s.clip == 0) {
                Prim p{{side_id(s.v[0], back), side_id(s.v[1], back), side_id(s.v[2], back)}, prov,
                       PrimKind::triangle, std::uint8_t(back)};
                ++st.triangles_rasterized;
                bin(p, 3);
                continue;
            }
            ++st.triangles_clipped;
            ClipVertex cin[3];
            for (int k = 0; k < 3; ++k) to_clip_vertex(s.v[k], back, cin[k]);
            ClippedPolygon poly;
            clip_polygon(cin, 3, s.clip, L.count, poly);
            if (poly.size < 3) continue;
            std::uint32_t ids[kMaxClippedVertices];
            bool ok = true;
            for (int k = 0; k < poly.size; ++k) {
                if (!(poly.v[k].w > 0)) { ok = false; break; }
                ids[k] = add_clipped(poly.v[k]);
            }
            if (!ok) continue;
            current_edges = 7;  // the fan of a clipped polygon: edges not tracked through clipping
            for (int k = 1; k + 1 < poly.size; ++k) {
                Prim p{{ids[0], ids[k], ids[k + 1]}, prov, PrimKind::triangle, std::uint8_t(back)};
                ++st.triangles_rasterized;
                bin(p, 3);
            }
        }
    });
    for (const RasterStats& s : chunk_stats) stats += s;
    stats.setup_s += since(t_bin);
}

}  // namespace imgtool::render::raster::detail
