// Marching tetrahedra of a quadric over a sparse rectilinear grid (detail/quadric_march.hpp), with
// exact on-surface vertices, combinatorial orientation and the certified per-triangle error bound
// stated in tessellate_quadric.cpp.
//
// Sparse: a block of cells is skipped when F cannot vanish on it. With m its centre and r its
// half-widths, F(m + u) = F(m) + ∇F(m)·u + ½uᵀ𝐇u on |u_k| ≤ r_k, so
//   |F(m + u) − F(m)| ≤ Σ_k |∂_k F(m)| r_k + ½ Σ_jk |𝐇_jk| r_j r_k,
// and a block where |F(m)| exceeds that has one sign at all its grid vertices. Other blocks are
// halved along their longest index range down to single cells. The work is proportional to the
// cells near the surface, not to the grid's volume.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "render/scene/detail/quadric_march.hpp"

namespace imgtool::render::detail {

LocalQuadric expand(const double* q, const Vec3& c) {
    LocalQuadric l;
    l.c = c;
    const double hh[3][3] = {{2 * q[0], q[3], q[5]}, {q[3], 2 * q[1], q[4]}, {q[5], q[4], 2 * q[2]}};
    double fro = 0, row_max = 0;
    for (int r = 0; r < 3; ++r) {
        double row = 0;
        for (int k = 0; k < 3; ++k) { l.h[r][k] = hh[r][k]; fro += hh[r][k] * hh[r][k]; row += std::abs(hh[r][k]); }
        row_max = std::max(row_max, row);
    }
    l.h_norm = std::min(std::sqrt(fro), row_max);
    l.f0 = q[0] * c.x * c.x + q[1] * c.y * c.y + q[2] * c.z * c.z + q[3] * c.x * c.y + q[4] * c.y * c.z +
           q[5] * c.x * c.z + q[6] * c.x + q[7] * c.y + q[8] * c.z + q[9];
    l.g0 = Vec3{2 * q[0] * c.x + q[3] * c.y + q[5] * c.z + q[6], q[3] * c.x + 2 * q[1] * c.y + q[4] * c.z + q[7],
                q[5] * c.x + q[4] * c.y + 2 * q[2] * c.z + q[8]};
    return l;
}

namespace {

// Error of a triangle the certified bound does not reach (coarse grid, or ∇F ≈ 0 near a
// singular point), estimated from its centroid and edge midpoints: the length of the Newton
// path P ← P − F·∇F/|∇F|² to the surface (≥ the distance when it converges), else L.
double sampled_error(const LocalQuadric& f, const Vec3& a, const Vec3& b, const Vec3& c, double L) {
    double worst = 0;
    for (const Vec3& start : {(a + b + c) / 3.0, (a + b) * 0.5, (b + c) * 0.5, (c + a) * 0.5}) {
        Vec3 p = start;
        double path = 0;
        bool converged = false;
        for (int i = 0; i < 64 && !converged; ++i) {  // linear (halving) at an apex
            const Vec3 g = f.gradient(p);
            const double gg = dot(g, g), v = f.value(p);
            if (!(gg > 0)) break;
            const Vec3 step = g * (v / gg);
            path += length(step);
            p -= step;
            converged = length(step) <= 1e-9 * L;
        }
        worst = std::max(worst, converged ? std::min(path, L) : L);
    }
    return worst;
}

// The certified bound of tessellate_quadric.cpp for the triangle (a, b, c), or the sampled
// estimate where it does not apply.
double triangle_error(const LocalQuadric& f, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 e[3] = {b - a, c - b, a - c};
    double L2 = 0, qmax = 0, fres = 0;
    for (const Vec3& d : e) { L2 = std::max(L2, dot(d, d)); qmax = std::max(qmax, std::abs(f.q(d))); }
    const Vec3 g3[3] = {f.gradient(a), f.gradient(b), f.gradient(c)};
    const Vec3 axis = normalize(g3[0] + g3[1] + g3[2]);
    double g = INFINITY;  // ∇F is affine: |∇F(Σλ_i V_i)| ≥ Σλ_i ∇F(V_i)·axis ≥ min_i
    for (const Vec3& gi : g3) g = std::min(g, dot(gi, axis));
    for (const Vec3& p : {a, b, c}) fres = std::max(fres, std::abs(f.value(p)));
    const double L = std::sqrt(L2), phi = fres + qmax / 6, disc = g * g - 2 * f.h_norm * phi;
    if (g > 0 && disc >= 0) return std::min(L, 2 * phi / (g + std::sqrt(disc)));
    return sampled_error(f, a, b, c, L);
}

// Kuhn tetrahedra of a cell as corner bit masks (bit 0: +x, 1: +y, 2: +z), each listed so that
// det(w1 − w0, w2 − w0, w3 − w0) > 0: the permutation's sign is det(e_a, e_b, e_c).
constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7},   // (x,y,z), (y,z,x), (z,x,y)
                             {0, 1, 7, 5}, {0, 2, 7, 3}, {0, 4, 7, 6}};  // odd ones, w2 ↔ w3

class Marcher {
public:
    Marcher(const LocalQuadric& f, const Grid& g, int material) : f_(f), g_(g) {
        m_.material = material;
        double diag2 = 0;
        for (int k = 0; k < 3; ++k) diag2 += (g.x[k].back() - g.x[k].front()) * (g.x[k].back() - g.x[k].front());
        snap_ = 1e-12 * std::sqrt(diag2);
        // Roots closer than this to a grid vertex become that vertex: world positions (f.c + d)
        // keep ~1e-16·|f.c| of d, and a sliver thinner than that could turn over in them.
        snap_root_ = 1e-11 * (length(f.c) + std::sqrt(diag2));
        sx_ = g.x[0].size();
        sy_ = g.x[1].size();
    }

    // Visits the blocks of cells recursively; false when the triangle budget ran out.
    bool run(std::size_t max_triangles) {
        struct Block { std::uint32_t lo[3], hi[3]; };
        std::vector<Block> stack{{{0, 0, 0},
                                  {std::uint32_t(g_.x[0].size() - 1), std::uint32_t(g_.x[1].size() - 1),
                                   std::uint32_t(g_.x[2].size() - 1)}}};
        while (!stack.empty()) {
            const Block b = stack.back();
            stack.pop_back();
            Vec3 mid, r;
            for (int k = 0; k < 3; ++k) {
                mid[k] = 0.5 * (g_.x[k][b.lo[k]] + g_.x[k][b.hi[k]]);
                r[k] = 0.5 * (g_.x[k][b.hi[k]] - g_.x[k][b.lo[k]]);
            }
            const double fm = f_.value(mid);
            const Vec3 gm = f_.gradient(mid);
            double bound = std::abs(gm.x) * r.x + std::abs(gm.y) * r.y + std::abs(gm.z) * r.z;
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k) bound += 0.5 * std::abs(f_.h[j][k]) * r[j] * r[k];
            // Margin for rounding and for vertices snapped to 0 (|F| ≤ snap·|∇F|).
            const double margin = bound * 1e-9 + snap_ * (length(gm) + f_.h_norm * length(r)) + 1e-300;
            if (std::abs(fm) > bound + margin) continue;
            int axis = 0;
            for (int k = 1; k < 3; ++k) if (b.hi[k] - b.lo[k] > b.hi[axis] - b.lo[axis]) axis = k;
            if (b.hi[axis] - b.lo[axis] > 1) {
                const std::uint32_t split = (b.lo[axis] + b.hi[axis]) / 2;
                Block lo = b, hi = b;
                lo.hi[axis] = split;
                hi.lo[axis] = split;
                stack.push_back(hi);
                stack.push_back(lo);
                continue;
            }
            cell(b.lo[0], b.lo[1], b.lo[2]);
            if (m_.triangle_count() > max_triangles) return false;
        }
        return true;
    }

    // Normals at vertices where ∇F = 0 (a cone's apex): the mean of their facets'.
    TriangleMesh finish(const Tolerance& tol, double& worst) {
        std::vector<Vec3> acc(m_.positions.size(), Vec3{0});
        worst = 0;
        for (std::size_t t = 0; t < m_.indices.size(); t += 3) {
            const std::uint32_t a = m_.indices[t], b = m_.indices[t + 1], c = m_.indices[t + 2];
            const Vec3 &pa = local_[a], &pb = local_[b], &pc = local_[c];
            if (flat_[a] || flat_[b] || flat_[c]) {
                const Vec3 fn = cross(pb - pa, pc - pa);
                for (std::uint32_t v : {a, b, c}) if (flat_[v]) acc[v] += fn;
            }
            worst = std::max(worst, triangle_error(f_, pa, pb, pc) / tol.at((pa + pb + pc) / 3.0));
        }
        for (std::size_t v = 0; v < m_.positions.size(); ++v)
            if (flat_[v]) m_.normals[v] = dot(acc[v], acc[v]) > 0 ? normalize(acc[v]) : Vec3{0, 1, 0};
        return std::move(m_);
    }

private:
    Vec3 point(std::uint64_t i, std::uint64_t j, std::uint64_t k) const { return {g_.x[0][i], g_.x[1][j], g_.x[2][k]}; }

    std::uint32_t vertex(std::uint64_t key, const Vec3& d) {
        auto [it, fresh] = index_.try_emplace(key, std::uint32_t(m_.positions.size()));
        if (fresh) {
            const Vec3 grad = f_.gradient(d), p = f_.c + d;
            m_.positions.push_back(p);
            m_.normals.push_back(normalize(grad));
            m_.uv.push_back({p.x, p.z});
            local_.push_back(d);
            flat_.push_back(!(dot(grad, grad) > 0));
        }
        return it->second;
    }

    void cell(std::uint64_t i, std::uint64_t j, std::uint64_t k) {
        double val[8];
        Vec3 corner[8];
        std::uint64_t id[8];
        int positives = 0;
        for (int b = 0; b < 8; ++b) {
            const std::uint64_t ci = i + (b & 1), cj = j + ((b >> 1) & 1), ck = k + (b >> 2);
            corner[b] = point(ci, cj, ck);
            id[b] = ci + sx_ * (cj + sy_ * ck);
            double v = f_.value(corner[b]);
            if (std::abs(v) <= snap_ * length(f_.gradient(corner[b]))) v = 0;  // on the surface
            val[b] = v;
            positives += v >= 0;
        }
        if (positives == 0 || positives == 8) return;
        // Vertex on the edge from corner a to corner b (of different signs; a ⊂ b as bit masks,
        // so (id[a], a ^ b) names the edge for every cell that has it). Along the edge
        // φ(t) = F(A) + βt + γt² with γ = ½eᵀ𝐇e; its one root in [0, 1] is solved exactly.
        auto edge = [&](int a, int b) {
            if (a > b) std::swap(a, b);
            if (val[a] == 0) return vertex(id[a] * 8, corner[a]);
            if (val[b] == 0) return vertex(id[b] * 8, corner[b]);
            const Vec3 e = corner[b] - corner[a];
            const double fa = val[a], gamma = 0.5 * f_.q(e), beta = val[b] - fa - gamma;
            double t;
            if (std::abs(gamma) <= 1e-12 * (std::abs(beta) + std::abs(fa))) {
                t = fa / (fa - val[b]);
            } else {
                const double disc = std::max(beta * beta - 4 * gamma * fa, 0.0);
                const double qq = -0.5 * (beta + std::copysign(std::sqrt(disc), beta));
                const double r0 = qq / gamma, r1 = qq != 0 ? fa / qq : r0;
                t = (r0 >= 0 && r0 <= 1) ? r0 : r1;
            }
            t = std::clamp(t, 0.0, 1.0);
            const double len = length(e);
            if (t * len <= snap_root_) return vertex(id[a] * 8, corner[a]);
            if ((1 - t) * len <= snap_root_) return vertex(id[b] * 8, corner[b]);
            return vertex(id[a] * 8 + std::uint64_t(a ^ b), corner[a] + e * t);
        };
        auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
            if (a != b && b != c && a != c) m_.indices.insert(m_.indices.end(), {a, b, c});
        };
        for (const auto& tet : kTets) {
            int neg[4], pos[4], nn = 0, np = 0, pairs = 0;
            for (int w = 0; w < 4; ++w) {
                if (val[tet[w]] >= 0) { pos[np++] = w; pairs += nn; }  // pairs n < p
                else neg[nn++] = w;
            }
            if (nn == 0 || np == 0) continue;
            if (nn == 2) {
                // (n0, n1, p0, p1) made an even permutation of the tetrahedron (for 2 + 2 its
                // parity is that of the pairs n < p): then the quad n0p0 → n0p1 → n1p1 → n1p0
                // turns counter-clockwise about the direction from the negative to the
                // positive side; it is split along its shorter diagonal.
                if (pairs & 1) std::swap(pos[0], pos[1]);
                const int n0 = tet[neg[0]], n1 = tet[neg[1]], p0 = tet[pos[0]], p1 = tet[pos[1]];
                const std::uint32_t q0 = edge(n0, p0), q1 = edge(n0, p1), q2 = edge(n1, p1), q3 = edge(n1, p0);
                const Vec3 &a = local_[q0], &b = local_[q1], &c = local_[q2], &d = local_[q3];
                if (dot(c - a, c - a) <= dot(d - b, d - b)) { emit(q0, q1, q2); emit(q0, q2, q3); }
                else { emit(q0, q1, q3); emit(q1, q2, q3); }
                continue;
            }
            // One vertex o against three: with (o, a, b, c) an even permutation, the triangle on
            // the edges oa, ob, oc turns counter-clockwise about the direction away from o
            // (det(p_a − o, p_b − o, p_c − o) = t_a t_b t_c det(a − o, b − o, c − o) > 0).
            const int ow = nn == 1 ? neg[0] : pos[0];
            int rest[3], r = 0;
            for (int w = 0; w < 4; ++w) if (w != ow) rest[r++] = tet[w];
            if (ow & 1) std::swap(rest[1], rest[2]);  // (o, rest…) has the parity of ow
            if (nn == 3) std::swap(rest[1], rest[2]);  // o positive: the face turns towards o
            const int o = tet[ow];
            emit(edge(o, rest[0]), edge(o, rest[1]), edge(o, rest[2]));
        }
    }

    const LocalQuadric& f_;
    const Grid& g_;
    TriangleMesh m_;
    std::vector<Vec3> local_;  // positions relative to f_.c (full precision far from the origin)
    std::vector<bool> flat_;   // ∇F = 0 at the vertex
    std::unordered_map<std::uint64_t, std::uint32_t> index_;
    double snap_ = 0, snap_root_ = 0;
    std::uint64_t sx_ = 0, sy_ = 0;
};

}  // namespace

MarchResult march(const LocalQuadric& f, const Grid& grid, const Tolerance& tol, int material,
                  std::size_t max_triangles) {
    MarchResult out;
    Marcher m(f, grid, material);
    out.aborted = !m.run(max_triangles);
    if (!out.aborted) out.mesh = m.finish(tol, out.worst);
    return out;
}

}  // namespace imgtool::render::detail
