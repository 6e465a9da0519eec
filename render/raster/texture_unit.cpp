// Texture functions and sphere mapping (see texture_unit.hpp).
#include "render/raster/texture_unit.hpp"

#include <cmath>

namespace imgtool::render::raster {

Vec4f apply_tex_env(TexEnvMode mode, const Vec4f& p, const Vec4f& s, const Vec4f& c) {
    switch (mode) {
        case TexEnvMode::replace: return s;
        case TexEnvMode::modulate: return {p.x * s.x, p.y * s.y, p.z * s.z, p.w * s.w};
        case TexEnvMode::decal:
            return {p.x * (1 - s.w) + s.x * s.w, p.y * (1 - s.w) + s.y * s.w, p.z * (1 - s.w) + s.z * s.w, p.w};
        case TexEnvMode::blend:
            return {p.x * (1 - s.x) + c.x * s.x, p.y * (1 - s.y) + c.y * s.y, p.z * (1 - s.z) + c.z * s.z,
                    p.w * s.w};
    }
    return p;
}

void sphere_map(const Vec3f& u, const Vec3f& n, float& s, float& t) {
    // §2.11.4 (eq. 2.8): r = u − 2 n (n · u), m = 2 √(r_x² + r_y² + (r_z + 1)²).
    const Vec3f r = u - n * (2 * dot(n, u));
    const float m = 2 * std::sqrt(r.x * r.x + r.y * r.y + (r.z + 1) * (r.z + 1));
    if (!(m > 0)) {  // r = (0, 0, −1): the map's singular point
        s = t = 0.5f;
        return;
    }
    s = r.x / m + 0.5f;
    t = r.y / m + 0.5f;
}

}  // namespace imgtool::render::raster
