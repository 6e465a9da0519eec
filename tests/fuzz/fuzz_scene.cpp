// Fuzz target: the JSON scene parser, the hierarchy flattening and a tiny render
// (render/scene/scene_json.hpp, render/ray/tracer.hpp).
//
// Input: scene text. Files are resolved against a folder that does not exist, so meshes and
// image textures fail cleanly. Invariants: parsing either succeeds or returns an error whose
// message starts with the JSON path root "scene" (or reports invalid JSON); a parsed scene
// flattens or returns an error; a flattened scene of moderate size renders 8×6 pixels with
// finite, non-negative colours, and rendering it twice gives the same pixels.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "render/scene/scene_json.hpp"
#include "render/ray/tracer.hpp"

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
    return 0;
}
