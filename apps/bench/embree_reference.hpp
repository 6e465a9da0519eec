// Embree 3 as the reference for primary-ray throughput: a triangle scene built with the default
// (high-quality off) BVH, traced with single rays (rtcIntersect1) or 16-ray packets
// (rtcIntersect16). Available when the build
// found Embree (IMGTOOL_HAVE_EMBREE).
#pragma once

#include <memory>
#include <vector>

#include "render/scene/ray.hpp"
#include "render/scene/scene.hpp"

namespace imgtool::bench {

class EmbreeScene {
public:
    static bool available();
    explicit EmbreeScene(const std::vector<render::Triangle>& triangles);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;
    // Nearest-hit distance (INFINITY on a miss) of each ray in [begin, end); each hit is also
    // finished as imgtool's are (point, unit geometric and interpolated shading normals facing
    // the ray; the vertex normals kept compactly in float beside Embree's geometry, as an
    // application would), so both sides do the same work per hit.
    void intersect(const std::vector<render::Ray>& rays, std::size_t begin, std::size_t end,
                   float* t_out) const;
    // The same through Embree's packet API: rtcIntersect16 on each 4×4 pixel block of the
    // width×height ray image (raster order), for the blocks [begin, end) in block raster order.
    void intersect16(const std::vector<render::Ray>& rays, int width, int height, std::size_t begin,
                     std::size_t end, float* t_out) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace imgtool::bench
