// Skip rules (see plan.hpp).
#include "render/ray/plan.hpp"

namespace imgtool::render {

RenderPlan make_plan(const Scene& scene, AccelChoice accel) {
    RenderPlan plan;
    bool any_kr = false, any_kt = false;
    for (const Material& m : scene.materials) {
        any_kr = any_kr || m.kr > 0;
        any_kt = any_kt || m.kt > 0;
    }
    if (!any_kr) {
        plan.reflection = false;
        plan.skipped.push_back("reflection rays: no material has kr > 0");
    }
    if (!any_kt) {
        plan.refraction = false;
        plan.skipped.push_back("refraction rays: no material has kt > 0");
    }
    if (scene.lights.empty()) {
        plan.shadows = false;
        plan.skipped.push_back("shadow rays: the scene has no light");
    } else if (scene.primitive_count() == 1 && (scene.spheres.size() == 1 || scene.boxes.size() == 1)) {
        plan.shadows = false;
        plan.skipped.push_back("shadow rays: a single convex object cannot occlude a light it faces");
    }
    std::size_t bounded = 0;
    for (const Quadric& q : scene.quadrics) bounded += q.clip.finite();
    bounded += scene.spheres.size() + scene.boxes.size() + scene.polygons.size() + scene.triangles.size();
    // An instance stands for a whole mesh: any scene with one gets the BVH.
    bounded += scene.instances.size();
    switch (accel) {
        case AccelChoice::automatic:
            if (bounded <= kSmallScene && scene.instances.empty()) {
                plan.accel = AccelKind::none;
                plan.skipped.push_back("acceleration structure: only " + std::to_string(bounded) +
                                       " bounded primitives (<= " + std::to_string(kSmallScene) +
                                       "), tested in a list");
            } else {
                plan.accel = AccelKind::bvh;
            }
            break;
        case AccelChoice::none: plan.accel = AccelKind::none; break;
        case AccelChoice::bvh: plan.accel = AccelKind::bvh; break;
        case AccelChoice::octree: plan.accel = AccelKind::octree; break;
    }
    return plan;
}

}  // namespace imgtool::render
