// The tile pass (detail/pipeline.hpp): every screen tile walks the batches, chunks and binned
// primitives in submission order and rasterizes them into its own pixels, so tiles run in
// parallel without locks and the image does not depend on the thread count.
//
// Triangles: edge functions E_ab(p) = (b_x − a_x)(p_y − a_y) − (b_y − a_y)(p_x − a_x) on the
// 1/256-pixel fixed-point grid (exact 64-bit integers), evaluated at pixel centres (x + ½,
// y + ½) or at the sub-sample positions; E > 0 inside a counter-clockwise triangle, and E = 0
// counts only on a left edge or on the edge that is the top one in memory order (the top-left
// fill rule of D3D and Mesa), so two triangles sharing an edge cover every pixel centre on it
// exactly once. Depth is interpolated linearly in window space
// (§3.5.1); colours and the other varyings perspective-correctly: with barycentrics λ_i and
// q_i = λ_i / w_i, a = Σ q_i a_i / Σ q_i — on an edge this is the course's
// α(β) = β·z1 / ((1 − β)·z2 + β·z1).
// Lines: Bresenham's midpoint algorithm (see draw_line). Points: GL's non-antialiased squares.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "color/core/parallel.hpp"
#include "render/raster/detail/fragment.hpp"
#include "render/raster/detail/pipeline.hpp"
#include "render/raster/detail/raster_kernels.hpp"
#include "render/raster/detail/span_shader.hpp"
#include "render/raster/simd.hpp"

namespace imgtool::render::raster::detail {

// On oneTBB through color/core/parallel.hpp: one item per task, load-balanced by work stealing,
// worker ∈ [0, min(threads, n)). threads ≤ 1 runs inline (as the pipeline's callers expect of 0).
void parallel_for(int n, int threads, const std::function<void(int, int)>& f) {
    if (n <= 0) return;
    imgtool::parallel_for_workers(std::size_t(n), std::max(1, threads), 1,
                                  [&](std::size_t begin, std::size_t end, int worker) {
                                      for (std::size_t i = begin; i < end; ++i) f(int(i), worker);
                                  });
}

namespace {

inline std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    std::int64_t q = a / b;
    if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
    return q;
}

struct TileTarget {
    Framebuffer& fb;
    float* color;
    float* depth;
    std::uint8_t* stencil;
    int x0, y0, x1, y1;  // pixel rectangle [x0, x1) × [y0, y1), GL window rows (bottom up)
    int samples;
    const SamplePosition* pattern;
    RasterStats& st;
    std::uint32_t* hits;  // the span kernel's per-thread output rows
    float* hz;
    float* hl;
    bool avx2;  // the varying kernel to use
};

struct VertexRef {
    std::int64_t x, y;
    const float* d;  // z, 1/w, _, _, varyings
};

inline VertexRef vertex(const Batch& b, const Chunk& c, std::uint32_t id) {
    if (id & kChunkVertexBit) {
        const std::uint32_t i = id & ~kChunkVertexBit;
        return {c.vertices.xy[2 * i], c.vertices.xy[2 * i + 1], c.vertices.at(i)};
    }
    return {b.vertices.xy[2 * id], b.vertices.xy[2 * id + 1], b.vertices.at(id)};
}

// The colour of a fragment: its varyings a = a0 + b·(a1 − a0) + c·(a2 − a0) (b, c the
// perspective-correct weights, exact for constant attributes: a flat-coloured triangle keeps its
// colour bit for bit), with flat shading's colour from the provoking vertex, then shaded.
inline void fragment_derivatives(const TexGradients& g, float s, float t, float w, float d[4]) {
    if (!g.on) {
        d[0] = d[1] = d[2] = d[3] = 0;
        return;
    }
    d[0] = w * (g.sw[0] - s * g.iw[0]);  // ∂s/∂x
    d[1] = w * (g.tw[0] - t * g.iw[0]);  // ∂t/∂x
    d[2] = w * (g.sw[1] - s * g.iw[1]);  // ∂s/∂y
    d[3] = w * (g.tw[1] - t * g.iw[1]);  // ∂t/∂y
}

inline void fragment_color(const FragmentState& fs, const VaryingSetup& vs, float b, float c, float w,
                           const TexGradients& tg, const float* provoking, bool back, bool avx2,
                           float out[4]) {
    alignas(32) float v[kMaxVaryingsPadded];
    interpolate_varyings(vs, b, c, v, avx2);
    float deriv[4] = {0, 0, 0, 0};
    if (fs.layout.texcoord >= 0) {
        // s/q, t/q per fragment; their derivatives by the quotient rule on the screen-linear
        // s/w, t/w and q/w: ∂(s/q)/∂x = (w/q)·(∂(s/w)/∂x − (s/q)·∂(q/w)/∂x). With q = 1 every
        // step is exact (÷1, ×1), as the span shader, which skips them there, relies on.
        const int tc = fs.layout.texcoord;
        const float rq = 1.0f / v[tc + 2];
        v[tc] *= rq;
        v[tc + 1] *= rq;
        if (fs.tex.texture) fragment_derivatives(tg, v[tc], v[tc + 1], w * rq, deriv);
    }
    if (fs.shading == Shading::flat) {
        // Flat shading holds the colours; positions and normals of per-pixel work still vary.
        const VaryingLayout& L = fs.layout;
        std::copy(provoking + 4 + L.primary, provoking + 4 + L.primary + 4, v + L.primary);
        if (L.secondary >= 0) std::copy(provoking + 4 + L.secondary, provoking + 4 + L.secondary + 3, v + L.secondary);
    }
    shade_fragment(fs, v, back, deriv, out);
}

// Whether varyings [at, at + n) are the same at the three vertices, so that interpolating them
// gives a0 exactly: d1 = d2 = +0 and no a0 is −0 (−0 + 0 would be +0).
inline bool constant_varying(const VaryingSetup& vs, int at, int n) {
    for (int k = at; k < at + n; ++k) {
        std::uint32_t bits;
        std::memcpy(&bits, &vs.a0[k], sizeof bits);
        if (vs.d1[k] != 0 || vs.d2[k] != 0 || bits == 0x80000000u) return false;
    }
    return true;
}

// Perspective-correct weights (b, c) of vertices 1 and 2 from screen-space barycentrics λ1, λ2:
// q_i = λ_i / w_i normalised (the course's α(β) on every edge).
inline void perspective_weights(float l1, float l2, const float iw[3], float& b, float& c, float& w) {
    const float q0 = (1.0f - l1 - l2) * iw[0], q1 = l1 * iw[1], q2 = l2 * iw[2];
    w = 1.0f / (q0 + q1 + q2);  // the fragment's w: 1 / interpolated 1/w
    b = q1 * w;
    c = q2 * w;
}

void draw_triangle(const Batch& b, const Chunk& c, const Prim& p, TileTarget& t, bool simd) {
    VertexRef v[3] = {vertex(b, c, p.v[0]), vertex(b, c, p.v[1]), vertex(b, c, p.v[2])};
    std::int64_t area = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y);
    if (area == 0) return;
    if (area < 0) {  // clockwise in window space: walk it counter-clockwise
        std::swap(v[1], v[2]);
        area = -area;
    }
    // The pixels whose sample points the bounding box can contain — with one sample, the
    // pixel centres (at 128 + 256·x) inside it: sub-pixel triangles between centres stop here.
    const std::int64_t minx = std::min({v[0].x, v[1].x, v[2].x}), maxx = std::max({v[0].x, v[1].x, v[2].x});
    const std::int64_t miny = std::min({v[0].y, v[1].y, v[2].y}), maxy = std::max({v[0].y, v[1].y, v[2].y});
    // Sample offsets inside a pixel lie in [omin, omax] (one sample: the centre, 128).
    const std::int64_t omin = t.samples == 1 ? kSubpixel / 2 : 0;
    const std::int64_t omax = t.samples == 1 ? kSubpixel / 2 : kSubpixel - 1;
    const int px0 = int(std::max<std::int64_t>(t.x0, floor_div(minx - omax + kSubpixel - 1, kSubpixel)));
    const int px1 = int(std::min<std::int64_t>(t.x1 - 1, floor_div(maxx - omin, kSubpixel)));
    const int py0 = int(std::max<std::int64_t>(t.y0, floor_div(miny - omax + kSubpixel - 1, kSubpixel)));
    const int py1 = int(std::min<std::int64_t>(t.y1 - 1, floor_div(maxy - omin, kSubpixel)));
    if (px0 > px1 || py0 > py1) return;

    const FragmentState& fs = b.fs;
    // Edge i is opposite vertex i: E_0 = E_{v1 v2}, E_1 = E_{v2 v0}, E_2 = E_{v0 v1}.
    EdgeSetup e;
    for (int i = 0; i < 3; ++i) {
        const VertexRef& a = v[(i + 1) % 3];
        const VertexRef& bb = v[(i + 2) % 3];
        const std::int64_t dx = bb.x - a.x, dy = bb.y - a.y;
        // Top-left rule, counted as D3D and Mesa count it, with rows going down in memory: in
        // GL's y-up window coordinates (interior on the left of a counter-clockwise edge) the
        // owners of the pixel centres exactly on an edge are the left edges (running down,
        // dy < 0) and the bottom edges (running in +x).
        const bool top_left = dy < 0 || (dy == 0 && dx > 0);
        e.a[i] = -dy;  // ∂E/∂x per 1/256 pixel
        e.b[i] = dx;   // ∂E/∂y
        e.c[i] = dy * a.x - dx * a.y;  // E(p) = a·p_x + b·p_y + c
        e.bias[i] = top_left ? 0 : -1;
    }
    const float* d[3] = {v[0].d, v[1].d, v[2].d};
    const VertexRef pv = vertex(b, c, p.provoking);
    const double inv_area = 1.0 / double(area);
    const float z0 = d[0][0], dz1 = d[1][0] - d[0][0], dz2 = d[2][0] - d[0][0];
    const float iw[3] = {d[0][1], d[1][1], d[2][1]};
    const bool back = p.back != 0;
    VaryingSetup vs;
    setup_varyings(d[0] + 4, d[1] + 4, d[2] + 4, fs.layout.count, vs);
    TexGradients tg;
    if (fs.tex.texture) {
        // Gradients of a screen-linear A with values A_i at the window vertices (pixels):
        // ∂A/∂x = ((A1 − A0)(y2 − y0) − (A2 − A0)(y1 − y0)) / 2·area, ∂A/∂y likewise.
        const double x1 = double(v[1].x - v[0].x) / kSubpixel, y1 = double(v[1].y - v[0].y) / kSubpixel;
        const double x2 = double(v[2].x - v[0].x) / kSubpixel, y2 = double(v[2].y - v[0].y) / kSubpixel;
        const double inv2a = 1.0 / (x1 * y2 - x2 * y1);
        auto grad = [&](float a0, float a1, float a2, float g[2]) {
            g[0] = float(((a1 - a0) * y2 - (a2 - a0) * y1) * inv2a);
            g[1] = float(((a2 - a0) * x1 - (a1 - a0) * x2) * inv2a);
        };
        const int tc = 4 + fs.layout.texcoord;
        grad(d[0][tc] * iw[0], d[1][tc] * iw[1], d[2][tc] * iw[2], tg.sw);
        grad(d[0][tc + 1] * iw[0], d[1][tc + 1] * iw[1], d[2][tc + 1] * iw[2], tg.tw);
        grad(d[0][tc + 2] * iw[0], d[1][tc + 2] * iw[1], d[2][tc + 2] * iw[2], tg.iw);  // q/w
        tg.on = true;
    }

    if (t.samples == 1) {
        const bool late = fs.late_depth();
        // The span shader takes the fragments whose colour is the interpolated colour and the
        // texture unit (no per-pixel lighting, no procedural hook): eight at a time.
        const bool use_span = fs.layout.eye_normal < 0 && !fs.texture && !fs.constant_light &&
                              fs.layout.primary >= 0 &&
                              (!fs.tex.texture || (fs.tex_view.usable && fs.tex_view.max_anisotropy == 1));
        SpanShadeSetup su;
        SpanWrite wr;
        if (use_span) {
            wr.blend = fs.blend;
            wr.src = fs.blend_src;
            wr.dst = fs.blend_dst;
            std::copy(fs.blend_color, fs.blend_color + 4, wr.constant);
            wr.clamp = fs.clamp;
            std::copy(fs.color_write, fs.color_write + 4, wr.mask);
            su.vs = &vs;
            std::copy(iw, iw + 3, su.iw);
            su.primary = fs.layout.primary;
            su.secondary = fs.layout.secondary;
            su.texcoord = fs.layout.texcoord;
            if (fs.layout.texcoord >= 0) {
                const int q = 4 + fs.layout.texcoord + 2;
                su.projective = !(d[0][q] == 1 && d[1][q] == 1 && d[2][q] == 1);
            }
            if (fs.shading == Shading::flat) {
                su.flat_primary = pv.d + 4 + fs.layout.primary;
                if (fs.layout.secondary >= 0) su.flat_secondary = pv.d + 4 + fs.layout.secondary;
            } else if (constant_varying(vs, fs.layout.primary, 4)) {
                su.flat_primary = vs.a0 + fs.layout.primary;  // one colour: nothing to interpolate
            }
            su.clamp = fs.clamp;
            if (fs.tex.texture) {
                su.tex = &fs.tex_view;
                su.grad = tg;
                su.env = fs.tex.env;
                su.env_color[0] = fs.tex.env_color.x;
                su.env_color[1] = fs.tex.env_color.y;
                su.env_color[2] = fs.tex.env_color.z;
                su.env_color[3] = fs.tex.env_color.w;
            }
        }
        // Early depth: the span kernel tests depth before anything is shaded; late: coverage
        // only, and the tests run after shading in GL's order.
        TriangleSpan span{e, px0, px1, inv_area, z0, dz1, dz2, fs.depth_test && !late, fs.depth_func,
                          fs.depth_write};
        for (int py = py0; py <= py1; ++py) {
            const std::int64_t sy = std::int64_t(py) * kSubpixel + kSubpixel / 2;
            float* zrow = t.depth + t.fb.index(0, py);
            float* crow = t.color + t.fb.index(0, py) * 4;
            std::uint8_t* srow = t.stencil + t.fb.index(0, py);
            std::uint32_t* hits = t.hits;
            float* hz = t.hz;
            float* hl = t.hl;
            const int count = rasterize_span(span, sy, zrow, hits, hz, hl, t.st, simd);
            for (int k0 = 0; k0 < count; k0 += kShadeChunk) {
                const int m = std::min(kShadeChunk, count - k0);
                alignas(16) float cols[4 * kShadeChunk];
                if (use_span && !late) {  // straight to the colour buffer
                    if (fs.depth_test && fs.depth_write)
                        for (int k = k0; k < k0 + m; ++k) zrow[hits[k]] = hz[k];
                    wr.row = crow;
                    wr.hits = hits + k0;
                    su.write = &wr;
                    shade_span(su, m, hl + k0, hl + kSpanLambda2 + k0, cols, t.avx2);
                    continue;
                }
                if (use_span) {
                    su.write = nullptr;
                    shade_span(su, m, hl + k0, hl + kSpanLambda2 + k0, cols, t.avx2);
                } else {
                    for (int k = 0; k < m; ++k) {
                        float wb, wc, ww;
                        perspective_weights(hl[k0 + k], hl[kSpanLambda2 + k0 + k], iw, wb, wc, ww);
                        fragment_color(fs, vs, wb, wc, ww, tg, pv.d, back, t.avx2, cols + 4 * k);
                    }
                }
                for (int k = 0; k < m; ++k) {
                    const int px = int(hits[k0 + k]);
                    const float* col = cols + 4 * k;
                    if (late) {
                        if (!alpha_passes(fs, col[3]) ||
                            !stencil_and_depth(fs, hz[k0 + k], zrow[px], srow[px])) {
                            ++t.st.fragments_discarded;
                            continue;
                        }
                    } else if (fs.depth_test && fs.depth_write) {
                        zrow[px] = hz[k0 + k];
                    }
                    write_color(fs, col, crow + std::size_t(px) * 4);
                }
            }
            t.st.fragments_shaded += std::uint64_t(count);
        }
        return;
    }

    // Multisampling: coverage and depth per sample, the colour once per pixel (at its centre).
    const int S = t.samples;
    const bool late = fs.late_depth();
    std::int64_t so[16][3];
    for (int s = 0; s < S; ++s) {
        const std::int64_t ox = std::int64_t(std::lround(t.pattern[s].x * kSubpixel));
        const std::int64_t oy = std::int64_t(std::lround(t.pattern[s].y * kSubpixel));
        for (int i = 0; i < 3; ++i) so[s][i] = e.a[i] * ox + e.b[i] * oy;
    }
    for (int py = py0; py <= py1; ++py) {
        for (int px = px0; px <= px1; ++px) {
            const std::int64_t cx = std::int64_t(px) * kSubpixel, cy = std::int64_t(py) * kSubpixel;
            std::int64_t base[3];
            for (int i = 0; i < 3; ++i) base[i] = e.a[i] * cx + e.b[i] * cy + e.c[i];
            unsigned pass = 0;
            bool any = false;
            const std::size_t idx = t.fb.index(px, py);
            float zs[16];
            for (int s = 0; s < S; ++s) {
                const std::int64_t w0 = base[0] + so[s][0], w1 = base[1] + so[s][1], w2 = base[2] + so[s][2];
                if (w0 + e.bias[0] < 0 || w1 + e.bias[1] < 0 || w2 + e.bias[2] < 0) continue;
                any = true;
                ++t.st.samples_covered;
                const float l1 = float(double(w1) * inv_area), l2 = float(double(w2) * inv_area);
                const float z = z0 + l1 * dz1 + l2 * dz2;
                if (!late && fs.depth_test && !depth_passes(fs.depth_func, z, t.depth[idx + s])) continue;
                zs[s] = z;
                pass |= 1u << s;
            }
            if (!any) continue;
            if (!pass) {
                ++t.st.fragments_depth_rejected;
                continue;
            }
            // Centre barycentrics (may lie slightly outside when the centre is not covered).
            const std::int64_t mx = cx + kSubpixel / 2, my = cy + kSubpixel / 2;
            const double w1 = double(e.a[1] * mx + e.b[1] * my + e.c[1]) * inv_area;
            const double w2 = double(e.a[2] * mx + e.b[2] * my + e.c[2]) * inv_area;
            const float l1 = float(std::clamp(w1, 0.0, 1.0)), l2 = float(std::clamp(w2, 0.0, 1.0 - std::clamp(w1, 0.0, 1.0)));
            float wb, wc, ww;
            perspective_weights(l1, l2, iw, wb, wc, ww);
            float col[4];
            fragment_color(fs, vs, wb, wc, ww, tg, pv.d, back, t.avx2, col);
            ++t.st.fragments_shaded;
            if (late && !alpha_passes(fs, col[3])) {
                ++t.st.fragments_discarded;
                continue;
            }
            for (int s = 0; s < S; ++s) {
                if (!(pass & (1u << s))) continue;
                if (late) {
                    if (!stencil_and_depth(fs, zs[s], t.depth[idx + s], t.stencil[idx + s])) continue;
                } else if (fs.depth_test && fs.depth_write) {
                    t.depth[idx + s] = zs[s];
                }
                write_color(fs, col, t.color + (idx + s) * 4);
            }
        }
    }
}

// One fragment of a line or point at pixel (px, py) with weight wb of the second vertex.
void plot(const Batch& b, TileTarget& t, int px, int py, float z, const VaryingSetup& vs, float wb,
          const float* provoking) {
    if (px < t.x0 || px >= t.x1 || py < t.y0 || py >= t.y1) return;
    const FragmentState& fs = b.fs;
    const std::size_t idx = t.fb.index(px, py);
    const bool late = fs.late_depth();
    if (!late && fs.depth_test && !depth_passes(fs.depth_func, z, t.depth[idx])) {
        ++t.st.fragments_depth_rejected;
        return;
    }
    float col[4];
    fragment_color(fs, vs, wb, 0, 1, TexGradients{}, provoking, false, t.avx2, col);
    ++t.st.fragments_shaded;
    if (late && !alpha_passes(fs, col[3])) {
        ++t.st.fragments_discarded;
        return;
    }
    for (int s = 0; s < t.samples; ++s) {
        if (late) {
            if (!stencil_and_depth(fs, z, t.depth[idx + s], t.stencil[idx + s])) continue;
        } else if (fs.depth_test && fs.depth_write) {
            t.depth[idx + s] = z;
        }
        write_color(fs, col, t.color + (idx + s) * 4);
    }
}

// Bresenham's line algorithm (the course's derivation): for |slope| ≤ 1 step x by one pixel and
// keep the decision variable D = 2·Δy·(x + 1) − Δx·(2y + 1) (the sign of the line's distance
// from the midpoint between the two candidate pixels); D < 0 keeps y, otherwise y steps and
// D −= 2Δx; each step adds 2Δy. Steep lines swap the roles of x and y. The last pixel is not
// drawn (half-open, so connected segments do not draw their shared vertex twice). Width w > 1
// draws w pixels across the minor axis (§3.4.2.1).
void draw_line(const Batch& b, const Chunk& c, const Prim& p, TileTarget& t, float width) {
    const VertexRef a = vertex(b, c, p.v[0]), e = vertex(b, c, p.v[1]);
    const VertexRef pv = vertex(b, c, p.provoking);
    const int x0 = int(floor_div(a.x, kSubpixel)), y0 = int(floor_div(a.y, kSubpixel));
    const int x1 = int(floor_div(e.x, kSubpixel)), y1 = int(floor_div(e.y, kSubpixel));
    const int dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
    const int sx = x1 >= x0 ? 1 : -1, sy = y1 >= y0 ? 1 : -1;
    const bool steep = dy > dx;
    const int steps = steep ? dy : dx;
    if (steps == 0) return;
    const int wpx = std::max(1, int(std::lround(width)));
    const int off = (wpx - 1) / 2;
    VaryingSetup vs;
    setup_varyings(a.d + 4, e.d + 4, e.d + 4, b.fs.layout.count, vs);
    int x = x0, y = y0;
    int D = steep ? 2 * dx - dy : 2 * dy - dx;
    for (int i = 0; i < steps; ++i) {
        const float tt = float(i) / float(steps);
        // Perspective-correct along the line: weight of the end ∝ t/w1 (the course's α(β)).
        const float q0 = (1 - tt) * a.d[1], q1 = tt * e.d[1];
        const float wb = q1 / (q0 + q1);
        const float z = a.d[0] + tt * (e.d[0] - a.d[0]);
        for (int k = 0; k < wpx; ++k) {
            if (steep) plot(b, t, x - off + k, y, z, vs, wb, pv.d);
            else plot(b, t, x, y - off + k, z, vs, wb, pv.d);
        }
        if (steep) {
            y += sy;
            if (D >= 0) { x += sx; D -= 2 * dy; }
            D += 2 * dx;
        } else {
            x += sx;
            if (D >= 0) { y += sy; D -= 2 * dx; }
            D += 2 * dy;
        }
    }
}

// Non-antialiased points (§3.3): a square of size s (rounded to an integer ≥ 1) centred on the
// pixel (odd s) or on the pixel corner (even s) nearest to the point.
void draw_point(const Batch& b, const Chunk& c, const Prim& p, TileTarget& t) {
    const VertexRef a = vertex(b, c, p.v[0]);
    const int s = std::max(1, int(std::lround(b.fs.point_size)));
    int x0, y0;
    if (s % 2) {
        x0 = int(floor_div(a.x, kSubpixel)) - (s - 1) / 2;
        y0 = int(floor_div(a.y, kSubpixel)) - (s - 1) / 2;
    } else {
        x0 = int(floor_div(a.x + kSubpixel / 2, kSubpixel)) - s / 2;
        y0 = int(floor_div(a.y + kSubpixel / 2, kSubpixel)) - s / 2;
    }
    VaryingSetup vs;
    setup_varyings(a.d + 4, a.d + 4, a.d + 4, b.fs.layout.count, vs);
    for (int yy = y0; yy < y0 + s; ++yy)
        for (int xx = x0; xx < x0 + s; ++xx) plot(b, t, xx, yy, a.d[0], vs, 0, a.d);
}

}  // namespace

void rasterize_batches(const Batch* batches, std::size_t count, Framebuffer& fb, const TileGrid& grid,
                       int threads, bool simd, RasterStats& stats) {
    const int tiles = grid.tiles_x * grid.tiles_y;
    const int workers = std::max(1, std::min(threads, tiles));
    std::vector<RasterStats> per(workers);
    float* color = fb.color(fb.back());
    float* depth = fb.depth();
    const SamplePosition* pattern = sample_pattern(fb.samples());
    parallel_for(tiles, workers, [&](int tile, int worker) {
        const int tx = tile % grid.tiles_x, ty = tile / grid.tiles_x;
        TileTarget tile_rect{fb, color, depth, fb.stencil(), tx * grid.tile, ty * grid.tile,
                     std::min(fb.width(), (tx + 1) * grid.tile), std::min(fb.height(), (ty + 1) * grid.tile),
                     fb.samples(), pattern, per[worker], span_hits_buffer(), span_depth_buffer(),
                     span_lambda_buffer(), chosen_simd(simd) == SimdLevel::avx2};
        for (std::size_t bi = 0; bi < count; ++bi) {
            const Batch& b = batches[bi];
            if (b.is_clear) {  // this tile's part of a deferred clear
                const ClearCommand& cc = b.clear;
                const int x0 = std::max(cc.x0, tile_rect.x0), x1 = std::min(cc.x1, tile_rect.x1);
                const int y0 = std::max(cc.y0, tile_rect.y0), y1 = std::min(cc.y1, tile_rect.y1);
                if (x0 < x1 && y0 < y1)
                    fb.clear_rect(x0, x1, y0, y1, cc.mask, cc.rgba, cc.color_mask, cc.depth, cc.depth_mask,
                                  cc.stencil, cc.stencil_mask);
                continue;
            }
            // §4.1.2: the scissor box narrows the tile's rectangle for this draw.
            TileTarget t = tile_rect;
            if (b.fs.scissor) {
                const int* sb = b.fs.scissor_box;
                t.x0 = std::max(t.x0, sb[0]);
                t.y0 = std::max(t.y0, sb[1]);
                t.x1 = std::min(t.x1, sb[0] + sb[2]);
                t.y1 = std::min(t.y1, sb[1] + sb[3]);
                if (t.x0 >= t.x1 || t.y0 >= t.y1) continue;
            }
            for (const Chunk& c : b.chunks) {
                if (c.bins.empty()) continue;
                for (std::uint32_t pi : c.bins[tile]) {
                    const Prim& p = c.prims[pi];
                    switch (p.kind) {
                        case PrimKind::triangle: draw_triangle(b, c, p, t, simd); break;
                        case PrimKind::line: draw_line(b, c, p, t, b.fs.line_width); break;
                        case PrimKind::point: draw_point(b, c, p, t); break;
                    }
                }
            }
        }
    });
    for (const RasterStats& s : per) stats += s;
}

}  // namespace imgtool::render::raster::detail
