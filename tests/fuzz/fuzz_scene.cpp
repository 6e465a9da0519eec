// Fuzz target: the JSON scene parser, the hierarchy flattening and a tiny render by both
// renderers (render/scene/scene_json.hpp, render/ray/tracer.hpp, render/raster/scene_renderer.hpp:
// tessellation, clipping and rasterization of whatever geometry the scene holds).
//
// Input: scene text. Files are resolved against a folder that does not exist, so meshes and
// image textures fail cleanly. Invariants: parsing either succeeds or returns an error whose
// message starts with the JSON path root "scene" (or reports invalid JSON); a parsed scene
// flattens or returns an error (at the last frame too, where a simulation is cheap enough to
// integrate); a flattened scene of moderate size renders 8×6 pixels with
// finite, non-negative colours, and rendering it twice gives the same pixels (also with meshes
// instanced: render/ray/intersect.cpp's two-level BVH); the rasterizer
// either renders (same invariants) or returns an error for what it cannot draw.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "render/scene/scene_json.hpp"
#include "render/raster/scene_renderer.hpp"
#include "render/ray/tracer.hpp"
#include "render/scene/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace imgtool::render;
    if (size > (1u << 20)) return 0;
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto desc = parse_scene(text, "fuzz.json", "/nonexistent-fuzz-dir");
    if (!desc) {
        const std::string& m = desc.error().message;
        FUZZ_CHECK(m.rfind("scene", 0) == 0 || m.rfind("invalid JSON", 0) == 0);
        return 0;
    }
    // The simulation (render/scene/SCENE.md, "Simulation"), integrated to the last frame where
    // that is cheap (the parser allows up to 1e9 terms, seconds per input): it flattens, or a
    // diverging integration is an error naming the sphere; simulated centres are finite.
    if (desc->simulation &&
        sim::work_per_step(desc->simulation->params()) * double(desc->simulation->total_steps()) <= 1e6) {
        auto last = scene_at_frame(*desc, desc->frames - 1);
        if (last) {
            for (const Sphere& s : last->spheres)
                FUZZ_CHECK(std::isfinite(s.center.x) && std::isfinite(s.center.y) && std::isfinite(s.center.z));
        } else {
            FUZZ_CHECK(last.error().message.rfind("scene", 0) == 0);
        }
    }
    auto scene = scene_at_frame(*desc, 0);
    if (!scene) return 0;
    if (scene->primitive_count() > 20000) return 0;
    RenderOptions o;
    o.width = 8;
    o.height = 6;
    o.threads = 1;
    o.max_depth = std::min(scene->max_depth, 4);
    auto a = render(*scene, o);
    FUZZ_CHECK(a.ok());
    for (float v : a->rgb) FUZZ_CHECK(!(v < 0) && !std::isinf(v));
    auto b = render(*scene, o);
    FUZZ_CHECK(b.ok());
    FUZZ_CHECK(a->rgb.size() == b->rgb.size());
    for (std::size_t i = 0; i < a->rgb.size(); ++i)
        FUZZ_CHECK(a->rgb[i] == b->rgb[i] || (std::isnan(a->rgb[i]) && std::isnan(b->rgb[i])));
    // The ray tracer's flattening with instanced meshes (two-level BVH): it flattens whenever the
    // full flattening did, and renders under the same invariants.
    FlattenOptions inst;
    inst.instance_meshes = true;
    auto iscene = scene_at_frame(*desc, 0, inst);
    FUZZ_CHECK(iscene.ok());
    if (!iscene->instances.empty()) {
        auto c = render(*iscene, o);
        FUZZ_CHECK(c.ok());
        FUZZ_CHECK(c->rgb.size() == a->rgb.size());
        for (float v : c->rgb) FUZZ_CHECK(!(v < 0) && !std::isinf(v));
    }

    // Unbounded quadrics (no finite clip box) are cut to the view and tessellated on a graded
    // grid that can take about a second in a release build (an unbounded cone, README "Rasterizer",
    // known issue) — ten under the sanitizers: beyond the per-input time budget. The ray tracer
    // above has drawn them; the rasterizer is fuzzed on every other scene.
    for (const auto& q : scene->quadrics)
        if (!q.clip.finite()) return 0;
    raster::SceneRasterOptions ro;
    ro.width = 8;
    ro.height = 6;
    ro.threads = 1;
    ro.shading = data[0] % 3 == 0 ? raster::Shading::flat : data[0] % 3 == 1 ? raster::Shading::gouraud
                                                                           : raster::Shading::phong;
    ro.lighting = data[size - 1] % 2 ? raster::SpecularModel::gl : raster::SpecularModel::course;
    auto ra = raster::render_scene_raster(*scene, ro);
    if (!ra) {
        FUZZ_CHECK(!ra.error().message.empty());
        return 0;
    }
    FUZZ_CHECK(ra->rgb.size() == 8u * 6u * 3u);
    for (float v : ra->rgb) FUZZ_CHECK(!(v < 0) && !std::isinf(v));
    auto rb = raster::render_scene_raster(*scene, ro);
    FUZZ_CHECK(rb.ok());
    for (std::size_t i = 0; i < ra->rgb.size(); ++i)
        FUZZ_CHECK(ra->rgb[i] == rb->rgb[i] || (std::isnan(ra->rgb[i]) && std::isnan(rb->rgb[i])));
    return 0;
}
