// The planning pass: before tracing, decide per scene which work can be skipped because the
// scene cannot need it, and record why (reported by --stats, asserted on by tests):
//   no material with kr > 0                    -> no reflection rays
//   no material with kt > 0                    -> no refraction rays
//   no light                                   -> no shadow rays (and no direct light)
//   nothing can occlude (a single convex primitive: a sphere or a box; its own surface
//   never blocks a light it faces)             -> no shadow rays
//   at most kSmallScene bounded primitives     -> no acceleration structure (a list)
// Adaptive anti-aliasing skips extra samples in flat regions per pixel while tracing.
#pragma once

#include <string>
#include <vector>

#include "render/ray/intersect.hpp"
#include "render/scene/scene.hpp"

namespace imgtool::render {

inline constexpr std::size_t kSmallScene = 8;

enum class AccelChoice { automatic, none, bvh, octree };

struct RenderPlan {
    bool reflection = true, refraction = true, shadows = true;
    AccelKind accel = AccelKind::bvh;
    std::vector<std::string> skipped;  // one sentence per skipped kind of work
};

RenderPlan make_plan(const Scene& scene, AccelChoice accel);

}  // namespace imgtool::render
