// The bounded shapes of tessellate.hpp: the sphere's latitude/longitude grid (segment count from
// the exact distance between a grid quad's plane and the sphere), the box's six faces and ear
// clipping of simple polygons (Meisters' two-ears theorem; Eberly, "Triangulation by Ear
// Clipping"). Planes: tessellate_plane.cpp; quadrics: tessellate_quadric.cpp.
#include "render/scene/tessellate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imgtool::render {

namespace {

constexpr double kPi = std::numbers::pi;

// Largest distance between the sphere (radius 1) and a latitude/longitude quad spanning
// latitudes [t0, t1] and longitudes of half-width a. The quad's four corners lie on one plane
// (its two horizontal chords are parallel), so every point of its two triangles is at least
// the plane's distance d from the centre: error ≤ 1 − d. In the plane of the meridian through
// the quad's middle the chords' midpoints are M_i = (cos t_i · cos a, sin t_i), and
// d = |M0 × M1| / |M1 − M0| = cos a · sin(t1 − t0) / |M1 − M0|.
double quad_error_unit(double t0, double t1, double a) {
    double x0 = std::cos(t0) * std::cos(a), y0 = std::sin(t0);
    double x1 = std::cos(t1) * std::cos(a), y1 = std::sin(t1);
    double d = std::cos(a) * std::sin(t1 - t0) / std::hypot(x1 - x0, y1 - y0);
    return 1 - d;
}

// Worst quad error of an n × n/2 grid (equal angular steps 2π/n in longitude and latitude).
double sphere_grid_error_unit(int n_long) {
    const int n_lat = n_long / 2;
    const double a = kPi / n_long;
    double worst = 0;
    for (int r = 0; r < n_lat; ++r) {
        double t0 = -kPi / 2 + kPi * r / n_lat, t1 = -kPi / 2 + kPi * (r + 1) / n_lat;
        worst = std::max(worst, quad_error_unit(t0, t1, a));
    }
    return worst;
}

// Appends one vertex; returns its index.
std::uint32_t add_vertex(TriangleMesh& m, const Vec3& p, const Vec3& n, double u, double v) {
    m.positions.push_back(p);
    m.normals.push_back(n);
    m.uv.push_back({u, v});
    return std::uint32_t(m.positions.size() - 1);
}

void add_triangle(TriangleMesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    m.indices.insert(m.indices.end(), {a, b, c});
}

}  // namespace

TriangleMesh tessellate_sphere(const Sphere& s, double max_error) {
    TriangleMesh m;
    m.material = s.material;
    const double r = s.radius;
    if (!(r > 0) || !std::isfinite(r)) return m;
    // The chord sagitta r·(1 − cos(π/n)) ≤ max_error is the starting guess; a quad of the grid
    // strays up to twice as far (its centre sags in longitude and latitude), so n grows until
    // the exact quad bound of quad_error_unit holds.
    const double rel = std::isfinite(max_error) ? std::max(max_error, 0.0) / r : 0.0;
    int n = 1024;
    if (rel >= 1) n = 8;
    else if (rel > 0) n = int(std::clamp(std::ceil(kPi / std::acos(1 - rel)), 8.0, 1024.0));
    n += n & 1;
    while (n < 1024 && sphere_grid_error_unit(n) > rel) n += 2;
    const int n_long = n, n_lat = n / 2;

    // Rows of vertices from the south pole (v = 0) to the north pole (v = 1); the ray tracer's
    // parameters: u = 1/2 + atan2(z, x)/(2π), v = 1/2 + asin(y)/π, so longitude φ = 2π(u − 1/2).
    // Column n_long repeats column 0 (same position bits, u = 1) for the texture seam; each
    // pole has one vertex per column at the column's middle u. The positions coincide exactly,
    // so the surface is watertight for a rasterizer although the seam's indices differ.
    std::vector<std::uint32_t> row_start(n_lat + 1);
    for (int row = 0; row <= n_lat; ++row) {
        row_start[row] = std::uint32_t(m.positions.size());
        const double v = double(row) / n_lat;
        if (row == 0 || row == n_lat) {
            Vec3 nrm{0, row == 0 ? -1.0 : 1.0, 0};
            for (int c = 0; c < n_long; ++c) add_vertex(m, s.center + r * nrm, nrm, (c + 0.5) / n_long, v);
            continue;
        }
        const double theta = -kPi / 2 + kPi * row / n_lat;
        const double ct = std::cos(theta), st = std::sin(theta);
        for (int c = 0; c <= n_long; ++c) {
            const int cc = c == n_long ? 0 : c;
            const double phi = -kPi + 2 * kPi * cc / n_long;
            Vec3 nrm{ct * std::cos(phi), st, ct * std::sin(phi)};
            add_vertex(m, s.center + r * nrm, nrm, double(c) / n_long, v);
        }
    }
    // Quad (row, c) has corners A = (row, c), B = (row, c+1), C = (row+1, c+1), D = (row+1, c).
    // ∂P/∂φ × ∂P/∂θ points inwards, so (A, D, C) and (A, C, B) are counter-clockwise seen from
    // outside; at the poles one of the two collapses and is left out.
    for (int row = 0; row < n_lat; ++row) {
        for (int c = 0; c < n_long; ++c) {
            const std::uint32_t a = row == 0 ? row_start[0] + c : row_start[row] + c;
            const std::uint32_t b = row == 0 ? a : row_start[row] + c + 1;
            const std::uint32_t d = row + 1 == n_lat ? row_start[n_lat] + c : row_start[row + 1] + c;
            const std::uint32_t cc = row + 1 == n_lat ? d : row_start[row + 1] + c + 1;
            if (row + 1 < n_lat) add_triangle(m, a, d, cc);
            if (row > 0) add_triangle(m, a, cc, b);
        }
    }
    return m;
}

TriangleMesh tessellate_box(const Box& b) {
    TriangleMesh m;
    m.material = b.material;
    if (b.box.empty()) return m;
    // Face k± has normal ±e_k; with the tangents e_{k+1}, e_{k+2} (e_{k+1} × e_{k+2} = e_k) the
    // corners (−,−), (+,−), (+,+), (−,+) run counter-clockwise around +e_k; the − face takes
    // them in reverse. uv = (x, z) as the ray tracer's default surface parameters.
    for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, c = (k + 2) % 3;
        for (int side = 0; side < 2; ++side) {
            Vec3 nrm{0};
            nrm[k] = side ? 1 : -1;
            std::uint32_t idx[4];
            const int sa[4] = {0, 1, 1, 0}, sc[4] = {0, 0, 1, 1};
            for (int i = 0; i < 4; ++i) {
                Vec3 p;
                p[k] = side ? b.box.hi[k] : b.box.lo[k];
                p[a] = sa[i] ? b.box.hi[a] : b.box.lo[a];
                p[c] = sc[i] ? b.box.hi[c] : b.box.lo[c];
                idx[i] = add_vertex(m, p, nrm, p.x, p.z);
            }
            if (side) {
                add_triangle(m, idx[0], idx[1], idx[2]);
                add_triangle(m, idx[0], idx[2], idx[3]);
            } else {
                add_triangle(m, idx[0], idx[2], idx[1]);
                add_triangle(m, idx[0], idx[3], idx[2]);
            }
        }
    }
    return m;
}

TriangleMesh triangulate_polygon(const Polygon& p) {
    TriangleMesh m;
    m.material = p.material;
    const std::size_t n = p.vertices.size();
    if (n < 3 || !(std::abs(p.normal[p.drop]) > 0)) return m;
    for (const Vec3& v : p.vertices) add_vertex(m, v, p.normal, v.x, v.z);

    // 2-D coordinates in the axes kept after dropping `drop`: (e_{drop+1}, e_{drop+2}) has the
    // orientation of e_drop, so y is mirrored when normal[drop] < 0; then "counter-clockwise in
    // 2-D" is "counter-clockwise with respect to the normal". Coordinates are relative to
    // vertex 0 to keep the cross products' digits.
    const int ax = (p.drop + 1) % 3, ay = (p.drop + 2) % 3;
    const double mirror = p.normal[p.drop] > 0 ? 1 : -1;
    std::vector<double> x(n), y(n);
    double size = 0;
    for (std::size_t i = 0; i < n; ++i) {
        x[i] = p.vertices[i][ax] - p.vertices[0][ax];
        y[i] = mirror * (p.vertices[i][ay] - p.vertices[0][ay]);
        size = std::max({size, std::abs(x[i]), std::abs(y[i])});
    }
    // Twice the signed area (shoelace); a polygon listed clockwise about its normal is walked
    // backwards so that the ring is counter-clockwise.
    double area2 = 0;
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) area2 += x[j] * y[i] - x[i] * y[j];
    const double eps = 1e-12 * size * size;  // cross products below this count as collinear
    if (!(std::abs(area2) > eps) || !std::isfinite(area2)) return m;

    std::vector<std::size_t> next(n), prev(n);
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t a = (i + 1) % n, b = (i + n - 1) % n;
        next[i] = area2 > 0 ? a : b;
        prev[i] = area2 > 0 ? b : a;
    }
    // cross(b − a, c − b) > 0: the corner at b turns left (convex in a counter-clockwise ring).
    auto turn = [&](std::size_t a, std::size_t b, std::size_t c) {
        return (x[b] - x[a]) * (y[c] - y[b]) - (y[b] - y[a]) * (x[c] - x[b]);
    };
    auto convex = [&](std::size_t i) { return turn(prev[i], i, next[i]) > eps; };
    auto same_point = [&](std::size_t a, std::size_t b) { return x[a] == x[b] && y[a] == y[b]; };
    // An ear (a, b, c) at a convex b is valid when no other vertex lies inside or on the
    // triangle; only reflex and flat vertices can (Eberly §2), so only they are tested.
    auto is_ear = [&](std::size_t b) {
        const std::size_t a = prev[b], c = next[b];
        if (!convex(b)) return false;
        for (std::size_t q = next[c]; q != a; q = next[q]) {
            if (convex(q) || same_point(q, a) || same_point(q, b) || same_point(q, c)) continue;
            if (turn(a, b, q) >= -eps && turn(b, c, q) >= -eps && turn(c, a, q) >= -eps) return false;
        }
        return true;
    };

    std::size_t remaining = n, cur = 0;
    while (remaining > 3) {
        std::size_t ear = n;
        for (std::size_t k = 0, i = cur; k < remaining; ++k, i = next[i]) {
            if (is_ear(i)) { ear = i; break; }
        }
        if (ear == n) {
            // No clean ear (input not quite simple, or rounding): clip the sharpest convex
            // corner so that the polygon still gets n − 2 triangles; none left: degenerate rest.
            double best = eps;
            for (std::size_t k = 0, i = cur; k < remaining; ++k, i = next[i]) {
                double t = turn(prev[i], i, next[i]);
                if (t > best) { best = t; ear = i; }
            }
            if (ear == n) break;
        }
        add_triangle(m, std::uint32_t(prev[ear]), std::uint32_t(ear), std::uint32_t(next[ear]));
        next[prev[ear]] = next[ear];
        prev[next[ear]] = prev[ear];
        cur = next[ear];
        --remaining;
    }
    if (remaining == 3 && turn(prev[cur], cur, next[cur]) > eps)
        add_triangle(m, std::uint32_t(prev[cur]), std::uint32_t(cur), std::uint32_t(next[cur]));
    return m;
}

}  // namespace imgtool::render
