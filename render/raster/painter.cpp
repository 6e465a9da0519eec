// The painter's algorithm with Newell's tests and plane splits (see painter.hpp).
#include "render/raster/painter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <queue>

namespace imgtool::render::raster {

namespace {

using P = WindowPoint;

// One triangle to order: its window vertices, extents, and its plane as z = a·x + b·y + c
// (window z is affine in window x, y over a planar triangle: the perspective divide maps planes
// to planes).
struct Plane {
    double a = 0, b = 0, c = 0;
};
struct Node {
    std::array<P, 3> v{};
    double minx = 0, maxx = 0, miny = 0, maxy = 0, minz = 0, maxz = 0;
    Plane plane;
    double orient = 1;  // sign of the projected area: +1 counter-clockwise
    Vec3f rgb;
    std::size_t source = 0;
    bool alive = true;
    std::vector<std::uint32_t> succ, pred;  // succ: drawn after this one
};

double cross2(const P& o, const P& a, const P& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// z of q's plane above (x, y); gap > 0: p lies behind q's plane (farther from the eye).
double plane_z(const Plane& q, double x, double y) { return q.a * x + q.b * y + q.c; }
double gap(const Plane& q, const P& p) { return p.z - plane_z(q, p.x, p.y); }

P lerp(const P& p, const P& q, double t) { return {p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), p.z + t * (q.z - p.z)}; }

// A node from three window points; false for a triangle without projected area. `plane`, when
// given, is kept (the pieces of a split stay exactly in their parent's plane).
bool make_node(const std::array<P, 3>& v, Vec3f rgb, std::size_t source, double area_eps, const Plane* plane,
               Node& n) {
    for (const P& p : v)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
    const double area2 = cross2(v[0], v[1], v[2]);
    if (!(std::abs(area2) * 0.5 > area_eps)) return false;
    n = Node{};
    n.v = v;
    n.rgb = rgb;
    n.source = source;
    n.orient = area2 > 0 ? 1 : -1;
    n.minx = std::min({v[0].x, v[1].x, v[2].x});
    n.maxx = std::max({v[0].x, v[1].x, v[2].x});
    n.miny = std::min({v[0].y, v[1].y, v[2].y});
    n.maxy = std::max({v[0].y, v[1].y, v[2].y});
    n.minz = std::min({v[0].z, v[1].z, v[2].z});
    n.maxz = std::max({v[0].z, v[1].z, v[2].z});
    if (plane) {
        n.plane = *plane;
    } else {
        // The normal (v1 − v0) × (v2 − v0) = (nx, ny, area2): z = z0 − (nx·(x − x0) + ny·(y − y0)) / area2.
        const double ux = v[1].x - v[0].x, uy = v[1].y - v[0].y, uz = v[1].z - v[0].z;
        const double wx = v[2].x - v[0].x, wy = v[2].y - v[0].y, wz = v[2].z - v[0].z;
        const double nx = uy * wz - uz * wy, ny = uz * wx - ux * wz;
        n.plane.a = -nx / area2;
        n.plane.b = -ny / area2;
        n.plane.c = v[0].z - n.plane.a * v[0].x - n.plane.b * v[0].y;
    }
    return true;
}

// Where p lies relative to q's plane, within eps (Newell's tests 3 and 4).
enum class Side { on, behind, front, straddle };
Side side_of(const Node& p, const Node& q, double eps) {
    bool far = false, near = false;
    for (const P& v : p.v) {
        const double g = gap(q.plane, v);
        far |= g > eps;
        near |= g < -eps;
    }
    return far && near ? Side::straddle : far ? Side::behind : near ? Side::front : Side::on;
}

// A convex polygon in the window plane (x, y): a triangle clipped by three half-planes has at
// most six vertices.
struct Poly2 {
    std::array<P, 9> p{};
    int n = 0;
};

// P's projection clipped by Q's (Sutherland–Hodgman against Q's three edges, inside on the left
// of a counter-clockwise edge).
Poly2 overlap_polygon(const Node& pn, const Node& qn) {
    Poly2 poly;
    for (int k = 0; k < 3; ++k) poly.p[k] = pn.v[k];
    poly.n = 3;
    for (int e = 0; e < 3 && poly.n > 0; ++e) {
        const P& a = qn.v[e];
        const P& b = qn.v[(e + 1) % 3];
        Poly2 out;
        for (int k = 0; k < poly.n; ++k) {
            const P& cur = poly.p[k];
            const P& nxt = poly.p[(k + 1) % poly.n];
            const double dc = qn.orient * cross2(a, b, cur), dn = qn.orient * cross2(a, b, nxt);
            if (dc >= 0) out.p[out.n++] = cur;
            if ((dc >= 0) != (dn >= 0)) out.p[out.n++] = lerp(cur, nxt, dc / (dc - dn));
        }
        poly = out;
    }
    return poly;
}

double area(const Poly2& poly) {
    double s = 0;
    for (int k = 0; k < poly.n; ++k) {
        const P& a = poly.p[k];
        const P& b = poly.p[(k + 1) % poly.n];
        s += a.x * b.y - a.y * b.x;
    }
    return 0.5 * std::abs(s);
}

// coplanar: overlapping in one plane, where GL's LESS depth test keeps the first submitted.
enum class Order { none, p_first, q_first, coplanar, intersect };

// What Newell's tests say about drawing p and q (see painter.hpp for the order of the tests).
Order compare(const Node& p, const Node& q, const PainterOptions& o, PainterStats& st) {
    // Tests 1 and 2: the x and y extents.
    if (p.maxx <= q.minx || q.maxx <= p.minx || p.maxy <= q.miny || q.maxy <= p.miny) return Order::none;
    // Test 5 (here first: only overlapping projections constrain the order).
    const Poly2 ov = overlap_polygon(p, q);
    if (ov.n < 3 || area(ov) <= o.area_epsilon_px2) return Order::none;
    ++st.overlapping_pairs;
    const double eps = o.depth_epsilon;
    // The z extents: disjoint depth ranges need no more tests.
    if (p.minz >= q.maxz && p.maxz > q.minz) return Order::p_first;
    if (q.minz >= p.maxz && q.maxz > p.minz) return Order::q_first;
    // Tests 3 and 4, both ways.
    const Side pq = side_of(p, q, eps), qp = side_of(q, p, eps);
    const bool p_first = pq == Side::behind || pq == Side::on || qp == Side::front || qp == Side::on;
    const bool q_first = qp == Side::behind || qp == Side::on || pq == Side::front || pq == Side::on;
    if (p_first != q_first) return p_first ? Order::p_first : Order::q_first;
    // Exactly: z_p − z_q is affine over the convex overlap, so its vertices bound it.
    bool far = false, near = false;
    for (int k = 0; k < ov.n; ++k) {
        const double d = plane_z(p.plane, ov.p[k].x, ov.p[k].y) - plane_z(q.plane, ov.p[k].x, ov.p[k].y);
        far |= d > eps;
        near |= d < -eps;
    }
    if (far && near) return Order::intersect;
    return far ? Order::p_first : near ? Order::q_first : Order::coplanar;
}

// A uniform grid over the window of the triangles' bounding boxes, to find the pairs whose
// boxes overlap; each pair is reported once, in the cell holding the low corner of the boxes'
// intersection.
class Grid {
public:
    Grid(double x0, double y0, double x1, double y1, std::size_t count) : x0_(x0), y0_(y0) {
        const double w = std::max(x1 - x0, 1.0), h = std::max(y1 - y0, 1.0);
        cell_ = std::max(2.0, std::sqrt(w * h / double(std::max<std::size_t>(count, 1))));
        nx_ = std::clamp(int(std::ceil(w / cell_)), 1, 1024);
        ny_ = std::clamp(int(std::ceil(h / cell_)), 1, 1024);
        cells_.resize(std::size_t(nx_) * ny_);
    }
    int cx(double x) const { return std::clamp(int(std::floor((x - x0_) / cell_)), 0, nx_ - 1); }
    int cy(double y) const { return std::clamp(int(std::floor((y - y0_) / cell_)), 0, ny_ - 1); }
    void insert(const Node& n, std::uint32_t id) {
        for (int y = cy(n.miny); y <= cy(n.maxy); ++y)
            for (int x = cx(n.minx); x <= cx(n.maxx); ++x) cells_[std::size_t(y) * nx_ + x].push_back(id);
    }
    // Calls f(id) once for every inserted node whose box may overlap n's.
    template <class F>
    void for_each_candidate(const Node& n, const std::vector<Node>& nodes, F&& f) const {
        for (int y = cy(n.miny); y <= cy(n.maxy); ++y)
            for (int x = cx(n.minx); x <= cx(n.maxx); ++x)
                for (std::uint32_t id : cells_[std::size_t(y) * nx_ + x]) {
                    const Node& m = nodes[id];
                    if (cx(std::max(n.minx, m.minx)) != x || cy(std::max(n.miny, m.miny)) != y) continue;
                    if (!f(id)) return;
                }
    }

private:
    double x0_, y0_, cell_ = 1;
    int nx_ = 1, ny_ = 1;
    std::vector<std::vector<std::uint32_t>> cells_;
};

class Painter {
public:
    Painter(const PainterOptions& o, PainterStats& st) : o_(o), st_(st) {}

    void run(std::span<const FeedbackPrimitive> prims, std::vector<PaintTriangle>& out) {
        double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
        for (std::size_t i = 0; i < prims.size(); ++i) {
            const FeedbackPrimitive& f = prims[i];
            if (f.kind != FeedbackPrimitive::Kind::triangle) continue;
            ++st_.triangles_in;
            std::array<P, 3> v;
            Vec3f rgb;
            for (int k = 0; k < 3; ++k) {
                v[k] = {f.window[k].x, f.window[k].y, f.window[k].z};
                rgb = rgb + xyz(f.color[k]) * (1.0f / 3);
            }
            Node n;
            if (!make_node(v, rgb, i, o_.area_epsilon_px2, nullptr, n)) {
                ++st_.degenerate;
                continue;
            }
            x0 = std::min(x0, n.minx), y0 = std::min(y0, n.miny);
            x1 = std::max(x1, n.maxx), y1 = std::max(y1, n.maxy);
            nodes_.push_back(std::move(n));
        }
        if (nodes_.empty()) return;
        budget_ = o_.max_splits >= 0 ? std::size_t(o_.max_splits) : 4 * nodes_.size() + 4096;
        grid_.emplace(x0, y0, x1, y1, nodes_.size());
        const auto originals = std::uint32_t(nodes_.size());  // pieces of splits are settled as they are made
        for (std::uint32_t i = 0; i < originals; ++i) settle(i);
        std::vector<std::uint32_t> order;
        int restarts = 0;
        while (!topological_order(order, restarts < 1024)) ++restarts;
        for (std::uint32_t id : order) out.push_back({nodes_[id].v, nodes_[id].rgb, nodes_[id].source});
    }

private:
    // Drawn earlier by the plain sort: farther max z; ties in submission order.
    bool sort_before(std::uint32_t u, std::uint32_t v) const {
        const Node& a = nodes_[u];
        const Node& b = nodes_[v];
        if (a.maxz != b.maxz) return a.maxz > b.maxz;
        if (a.source != b.source) return a.source < b.source;
        return u < v;
    }

    void add_edge(std::uint32_t first, std::uint32_t second) {
        nodes_[first].succ.push_back(second);
        nodes_[second].pred.push_back(first);
        if (sort_before(second, first)) ++st_.depth_sort_wrong;
    }

    // Splits node w by the plane of `cutter` into up to three triangles (each side fanned).
    // (The pieces are queued in pending_; nodes_ grows, so the cutter's plane is taken by value.)
    void split(std::uint32_t w, const Plane cutter) {
        nodes_[w].alive = false;
        const std::array<P, 3> v = nodes_[w].v;
        const Plane own = nodes_[w].plane;
        const Vec3f rgb = nodes_[w].rgb;
        const std::size_t source = nodes_[w].source;
        std::array<double, 3> g;
        for (int k = 0; k < 3; ++k) g[k] = gap(cutter, v[k]);
        for (double sign : {1.0, -1.0}) {
            std::array<P, 4> poly;
            int n = 0;
            for (int k = 0; k < 3; ++k) {
                const double dc = sign * g[k], dn = sign * g[(k + 1) % 3];
                if (dc >= 0) poly[n++] = v[k];
                if ((dc >= 0) != (dn >= 0)) poly[n++] = lerp(v[k], v[(k + 1) % 3], dc / (dc - dn));
            }
            for (int k = 1; k + 1 < n; ++k) {
                Node piece;
                if (!make_node({poly[0], poly[k], poly[k + 1]}, rgb, source, o_.area_epsilon_px2, &own, piece))
                    continue;
                nodes_.push_back(std::move(piece));
                pending_.push_back(std::uint32_t(nodes_.size() - 1));
            }
        }
    }

    // Tests node i against every node already settled; either records the constraints and
    // settles i, or splits i by the plane of a triangle it interpenetrates (the pieces are
    // settled in turn).
    void settle(std::uint32_t first) {
        pending_.push_back(first);
        settle_pending();
    }
    void settle_pending() {
        while (!pending_.empty()) {
            const std::uint32_t i = pending_.back();
            pending_.pop_back();
            std::vector<std::pair<std::uint32_t, Order>> found;
            std::int64_t cut_by = -1;
            grid_->for_each_candidate(nodes_[i], nodes_, [&](std::uint32_t j) {
                if (!nodes_[j].alive) return true;
                const Order r = compare(nodes_[i], nodes_[j], o_, st_);
                if (r == Order::intersect) {
                    if (st_.split_intersecting + st_.split_cyclic < budget_) {
                        cut_by = j;
                        return false;
                    }
                    ++st_.unresolved_pairs;  // out of splits: the sort's order stands
                    return true;
                }
                if (r != Order::none) found.emplace_back(j, r);
                return true;
            });
            if (cut_by >= 0) {
                ++st_.split_intersecting;
                split(i, nodes_[std::size_t(cut_by)].plane);
                continue;
            }
            for (const auto& [j, r] : found) {
                // Coplanar and overlapping: the later submitted first, so that the first stays on top.
                const bool i_first = r == Order::p_first || (r == Order::coplanar && nodes_[i].source > nodes_[j].source);
                i_first ? add_edge(i, j) : add_edge(j, i);
            }
            grid_->insert(nodes_[i], i);
        }
    }

    // Kahn's topological sort of the live nodes, the farthest ready node first. On a cycle:
    // split one member by another's plane and return false (sort again), or, when no plane of
    // the cycle cuts another member (or `may_split` is false), draw its farthest member first.
    bool topological_order(std::vector<std::uint32_t>& order, bool may_split) {
        order.clear();
        const std::size_t n = nodes_.size();
        std::vector<std::uint32_t> indeg(n, 0);
        std::vector<char> done(n, 0);
        std::size_t live = 0;
        for (std::uint32_t u = 0; u < n; ++u) {
            if (!nodes_[u].alive) continue;
            ++live;
            for (std::uint32_t v : nodes_[u].succ)
                if (nodes_[v].alive) ++indeg[v];
        }
        auto later = [this](std::uint32_t u, std::uint32_t v) { return sort_before(v, u); };
        std::priority_queue<std::uint32_t, std::vector<std::uint32_t>, decltype(later)> ready(later);
        for (std::uint32_t u = 0; u < n; ++u)
            if (nodes_[u].alive && indeg[u] == 0) ready.push(u);
        while (order.size() < live) {
            if (ready.empty()) {
                ++st_.cycles;
                const std::vector<std::uint32_t> cycle = find_cycle(indeg, done);
                if (may_split && break_cycle(cycle)) return false;
                std::uint32_t f = cycle[0];
                for (std::uint32_t u : cycle)
                    if (sort_before(u, f)) f = u;
                st_.unresolved_pairs += indeg[f];
                indeg[f] = 0;
                ready.push(f);
            }
            const std::uint32_t u = ready.top();
            ready.pop();
            done[u] = 1;
            order.push_back(u);
            for (std::uint32_t v : nodes_[u].succ)
                if (nodes_[v].alive && !done[v] && indeg[v] > 0 && --indeg[v] == 0) ready.push(v);
        }
        return true;
    }

    // When the sort stalls every remaining node has a remaining predecessor: walking back from
    // the farthest remaining node must revisit one, and the walk from there is a cycle.
    std::vector<std::uint32_t> find_cycle(const std::vector<std::uint32_t>& indeg, const std::vector<char>& done) const {
        std::uint32_t start = UINT32_MAX;
        for (std::uint32_t u = 0; u < nodes_.size(); ++u)
            if (nodes_[u].alive && !done[u] && indeg[u] > 0 && (start == UINT32_MAX || sort_before(u, start))) start = u;
        std::vector<std::int64_t> pos(nodes_.size(), -1);
        std::vector<std::uint32_t> path;
        std::uint32_t cur = start;
        while (pos[cur] < 0) {
            pos[cur] = std::int64_t(path.size());
            path.push_back(cur);
            for (std::uint32_t p : nodes_[cur].pred)
                if (nodes_[p].alive && !done[p]) {
                    cur = p;
                    break;
                }
        }
        return {path.begin() + pos[cur], path.end()};
    }

    // Splits one member of the cycle by the plane of another that cuts it strictly.
    bool break_cycle(const std::vector<std::uint32_t>& cycle) {
        if (st_.split_intersecting + st_.split_cyclic >= budget_) return false;
        for (std::uint32_t cutter : cycle)
            for (std::uint32_t victim : cycle) {
                if (victim == cutter || side_of(nodes_[victim], nodes_[cutter], o_.depth_epsilon) != Side::straddle)
                    continue;
                ++st_.split_cyclic;
                split(victim, nodes_[cutter].plane);
                settle_pending();
                return true;
            }
        return false;
    }

    const PainterOptions& o_;
    PainterStats& st_;
    std::vector<Node> nodes_;
    std::vector<std::uint32_t> pending_;
    std::optional<Grid> grid_;
    std::size_t budget_ = 0;
};

}  // namespace

PainterResult painter_order(std::span<const FeedbackPrimitive> primitives, const PainterOptions& options) {
    PainterResult r;
    Painter(options, r.stats).run(primitives, r.triangles);
    return r;
}

}  // namespace imgtool::render::raster
