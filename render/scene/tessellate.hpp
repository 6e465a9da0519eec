// Linearising the curved and unbounded shapes of a flattened scene for the rasterizer (the
// course: "Rundungen linearisieren" before projection). Every function returns an indexed
// triangle mesh in world space with normals taken from the surface (not the facets) and
// counter-clockwise winding seen from the side the normal points to.
//
// Error bound: `max_error` is the largest allowed distance, in world units, between a point of
// a triangle and the true surface. Callers derive it from the projected size (render/raster:
// pixel tolerance × distance to the eye / focal length in pixels), so a distant sphere gets few
// triangles and a near one many.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "render/scene/scene.hpp"

namespace imgtool::render {

struct TriangleMesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;                 // unit, one per position
    std::vector<std::array<double, 2>> uv;     // one per position: the ray tracer's surface
                                               // parameters (sphere: longitude/latitude in [0,1];
                                               // plane: in-plane coordinates; others: (x, z))
    std::vector<std::uint32_t> indices;        // 3 per triangle, counter-clockwise
    int material = 0;
    std::size_t triangle_count() const { return indices.size() / 3; }
};

// What the tessellators may know of the view: the eye, the world → clip matrix of the camera
// (for the visible part of unbounded shapes: planes and unbounded quadrics are cut to the
// view frustum's near..far range), and the positional lights (a plane's grid is refined
// under them so that per-vertex lighting keeps the pool of a point or spot light).
struct TessellationView {
    Vec3 eye;
    Mat4 world_to_clip;              // projection · view
    double far_distance = 1e4;       // unbounded shapes are cut at this distance from the eye
    std::vector<Vec3> light_positions;
    // Per light (same order; missing: 1): the pool's radius per unit of height above the plane —
    // tan(cutoff) for a spot light, 1 for a point light. A narrow spot's pool gets cells ≤ 1/4 of
    // its radius h·spread instead of h/4.
    std::vector<double> light_spread;
    // At most this many triangles per quadric (the rasterizer scales it with the image's pixel
    // count: no frame needs many more triangles than pixels).
    std::size_t max_triangles = 200000;
};

// Sphere: latitude/longitude grid of n × n/2 segments, n from the chord sagitta
// r·(1 − cos(π/n)) ≤ max_error and then grown until the exact distance between each grid quad's
// plane and the sphere is ≤ max_error (at least 8 × 4 segments, at most 1024 × 512). The
// texture seam and the poles repeat positions bit for bit under distinct indices.
TriangleMesh tessellate_sphere(const Sphere& s, double max_error);

// General quadric F(P) = 0 inside its clip box, by marching tetrahedra with exact on-surface
// vertices, welded (closed surfaces are watertight by index). Normals are ∇F / |∇F| at the
// vertices, oriented like the ray tracer's normal. The grid is refined until a certified
// per-triangle bound is ≤ max_error or the mesh reaches 200 000 triangles
// (render/scene/tessellate_quadric.cpp states the bound). A clip box unbounded after cutting it
// to the quadric's own extent (ellipsoids) is cut to the view frustum's box at far_distance;
// there max_error holds at the distance d0 of the surface's point nearest the eye and grows as
// max_error·d/d0 beyond (the same projected size), and when the budget is short the far part
// (beyond 32·d0) is dropped before the near part coarsens.
TriangleMesh tessellate_quadric(const Quadric& q, double max_error, const TessellationView& view);

// Unbounded plane: a grid of quads over its visible part (the plane clipped to the view
// frustum), with cells no larger than what `max_error` allows and, under each light at height h
// above the plane, no larger than h·min(1, spread)/4 near the light's foot point.
// The plane is flat, so its geometric error is 0 for any grid; here `max_error` is the largest
// cell edge per unit of distance from the eye (an angle in radians: a cell at distance d has
// edges ≤ max_error·d, so it spans about max_error × focal length in pixels; 0.05 gives cells of
// ~1/16 of a 45° view). At most 20 000 triangles (render/scene/tessellate_plane.cpp).
TriangleMesh tessellate_plane(const Plane& p, double max_error, const TessellationView& view);

// Axis-aligned box: 12 triangles with face normals, 4 vertices per face.
TriangleMesh tessellate_box(const Box& b);

// Simple planar polygon, convex or concave, triangulated by ear clipping (n − 2 triangles),
// with the polygon's normal on every vertex. Degenerate input (collinear) gives no triangles.
TriangleMesh triangulate_polygon(const Polygon& p);

}  // namespace imgtool::render
