// The virtual camera: a pinhole at the eye looking at look_at, with a vertical field of view,
// and the course's thin (simple) lens for depth of field: every ray through a point of the
// image plane passes through the point where the pinhole ray meets the focal plane, starting
// from a point sampled on the lens disc of diameter `aperture`.
#pragma once

#include "render/scene/ray.hpp"
#include "render/scene/scene.hpp"

namespace imgtool::render {

class CameraModel {
public:
    explicit CameraModel(const Camera& c);
    // Ray through the image-plane point (px, py) in pixel units (0,0 = top-left corner of the
    // image, (width, height) = bottom-right); (lu, lv) in [0,1)² picks the lens point.
    Ray ray(double px, double py, double lu = 0.5, double lv = 0.5) const;
    bool thin_lens() const { return aperture_ > 0; }
    const Vec3& forward() const { return w_; }
    const Vec3& eye() const { return eye_; }

private:
    Vec3 eye_, u_, v_, w_;  // right, up, forward (unit)
    double half_w_, half_h_, width_, height_;
    double aperture_, focal_;
};

}  // namespace imgtool::render
