// Ray–quadric: F(V + a·r) = 0 with F(P) = PᵀQP for the symmetric 4×4 matrix of the ten
// coefficients gives α a² + β a + γ = 0 with α = rᵀQr, β = 2 rᵀQV, γ = VᵀQV (r with w = 0,
// V with w = 1). The normal is ∇F = 2QP. Hits outside the clip box are discarded.
#include <cmath>

#include "render/ray/shapes.hpp"

namespace imgtool::render {

namespace {

// Q·(x, y, z, w) for the coefficient order A x² + B y² + C z² + D xy + E yz + F xz + G x + H y
// + I z + J.
void apply(const double* q, const Vec3& p, double w, double out[4]) {
    out[0] = q[0] * p.x + 0.5 * q[3] * p.y + 0.5 * q[5] * p.z + 0.5 * q[6] * w;
    out[1] = 0.5 * q[3] * p.x + q[1] * p.y + 0.5 * q[4] * p.z + 0.5 * q[7] * w;
    out[2] = 0.5 * q[5] * p.x + 0.5 * q[4] * p.y + q[2] * p.z + 0.5 * q[8] * w;
    out[3] = 0.5 * q[6] * p.x + 0.5 * q[7] * p.y + 0.5 * q[8] * p.z + q[9] * w;
}

bool inside(const Aabb& b, const Vec3& p) {
    return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z &&
           p.z <= b.hi.z;
}

}  // namespace

bool intersect(const Quadric& q, const Ray& ray, double& best, Hit& hit) {
    double qd[4], qo[4];
    apply(q.q, ray.dir, 0, qd);
    apply(q.q, ray.origin, 1, qo);
    double alpha = qd[0] * ray.dir.x + qd[1] * ray.dir.y + qd[2] * ray.dir.z;
    double beta = 2 * (qd[0] * ray.origin.x + qd[1] * ray.origin.y + qd[2] * ray.origin.z + qd[3]);
    double gamma = qo[0] * ray.origin.x + qo[1] * ray.origin.y + qo[2] * ray.origin.z + qo[3];
    double r0, r1;
    if (!solve_quadratic(alpha, beta, gamma, r0, r1)) return false;
    for (double t : {r0, r1}) {
        if (!(t > ray.tmin && t < best)) continue;
        Vec3 p = ray.at(t);
        if (!inside(q.clip, p)) continue;
        double g[4];
        apply(q.q, p, 1, g);
        Vec3 n = normalize(Vec3{g[0], g[1], g[2]});
        if (!(dot(n, n) > 0)) continue;  // singular point (cone apex)
        best = t;
        hit.t = t;
        hit.geometric_normal = n;
        hit.material = q.material;
        return true;
    }
    return false;
}

}  // namespace imgtool::render
