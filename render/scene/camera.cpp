// Pinhole and thin-lens camera rays (see camera.hpp).
#include "render/scene/camera.hpp"

#include <cmath>
#include <numbers>

namespace imgtool::render {

CameraModel::CameraModel(const Camera& c)
    : eye_(c.eye), width_(c.width), height_(c.height), aperture_(c.aperture) {
    w_ = normalize(c.look_at - c.eye);
    u_ = normalize(cross(w_, c.up));
    v_ = cross(u_, w_);
    half_h_ = std::tan(0.5 * c.fov_deg * std::numbers::pi / 180.0);
    half_w_ = half_h_ * double(c.width) / double(c.height);
    focal_ = c.focal_distance > 0 ? c.focal_distance : length(c.look_at - c.eye);
}

Ray CameraModel::ray(double px, double py, double lu, double lv) const {
    // Image plane at distance 1 along w: x in [−half_w, half_w] left to right, y top down.
    const double sx = (2 * px / width_ - 1) * half_w_;
    const double sy = (1 - 2 * py / height_) * half_h_;
    Vec3 d = w_ + sx * u_ + sy * v_;
    Ray r;
    if (aperture_ <= 0) {
        r.origin = eye_;
        r.dir = normalize(d);
        return r;
    }
    // Thin lens: the focal point lies where the pinhole ray reaches the plane at distance
    // `focal` along w; the ray starts at a point of the lens disc (concentric mapping of
    // Shirley & Chiu keeps stratified samples stratified).
    Vec3 focus = eye_ + d * focal_;
    double a = 2 * lu - 1, b = 2 * lv - 1, rad, phi;
    if (a == 0 && b == 0) {
        rad = 0;
        phi = 0;
    } else if (std::abs(a) > std::abs(b)) {
        rad = a;
        phi = std::numbers::pi / 4 * (b / a);
    } else {
        rad = b;
        phi = std::numbers::pi / 2 - std::numbers::pi / 4 * (a / b);
    }
    rad *= 0.5 * aperture_;
    r.origin = eye_ + u_ * (rad * std::cos(phi)) + v_ * (rad * std::sin(phi));
    r.dir = normalize(focus - r.origin);
    return r;
}

}  // namespace imgtool::render
