// The rasterizer's renderer of the shared JSON scenes (render/scene/SCENE.md): a flattened frame
// is linearised (render/scene/tessellate.hpp: spheres, quadrics and planes adaptively by
// projected size, boxes and polygons into triangles) and drawn through the GL-like Context with
// the camera as gluPerspective + gluLookAt, the scene's lights as GL lights and its materials as
// GL materials. No shadows and no recursive rays: `kr`/`kt` surfaces get their local shading
// only (reported once in `notes`).
//
// Lighting: SpecularModel::course (the default) is the ray tracer's local Phong model, unclamped;
// SpecularModel::gl is the OpenGL 1.x equation with the scene mapped exactly onto GL state —
// ambient → light-model ambient, ka/kd/ks/shininess → material, a light's colour × intensity →
// its diffuse and specular (ambient 0), point/directional/spot/attenuation → the GL light
// parameters, local viewer and two-sided lighting on (the ray tracer's viewer is a point and it
// lights both sides of a surface), separate specular colour (its textures multiply kd and ka,
// not ks) — so that a frame can be checked against Mesa's OpenGL with the same state.
#pragma once

#include <string>
#include <vector>

#include "color/core/error.hpp"
#include "render/raster/context.hpp"
#include "render/raster/stats.hpp"
#include "render/scene/scene.hpp"

namespace imgtool::render::raster {

struct SceneRasterOptions {
    int width = 0, height = 0;  // 0: the scene camera's
    Shading shading = Shading::gouraud;
    SpecularModel lighting = SpecularModel::course;
    int msaa = 1;               // 1, 2, 4, 8, 16
    int threads = 0;            // 0: all cores
    bool simd = true;
    double pixel_error = 0.5;   // tessellation tolerance in pixels at the object's distance
    // Feedback mode (render/raster/feedback.hpp): when set, the draws append their clipped
    // window-space primitives here and nothing is rasterized; the result has no pixels (rgb
    // empty) and its stats count the geometry stages only.
    std::vector<FeedbackPrimitive>* feedback = nullptr;
};

struct TessellatedObject {
    std::string kind;  // sphere, quadric, plane, box, polygon, triangles
    int index = 0;     // index in its kind's array of the flattened scene
    std::size_t triangles = 0;
    double max_error = 0;  // world units (0: exact)
};

struct SceneRasterResult {
    int width = 0, height = 0;
    std::vector<float> rgb;  // linear RGB, width·height·3, row 0 at the top
    RasterStats stats;
    std::vector<TessellatedObject> objects;
    std::vector<std::string> notes;  // what was drawn differently from the ray tracer, once each
    double tessellate_s = 0, draw_s = 0;
    int threads = 1;
    double near_plane = 0, far_plane = 0;
    int passes = 1;  // accumulation passes
};

Result<SceneRasterResult> render_scene_raster(const Scene& scene, const SceneRasterOptions& options);

// The accumulation buffer (§4.2.4) over `passes` renders of the frame, averaged with ACCUM 1/N
// and RETURN: every pass jitters the projection by a sub-pixel offset (anti-aliasing), moves the
// eye on the camera's lens disc with the focal plane kept fixed (depth of field, when the
// camera has an aperture), and, when the shutter interval is not empty, renders the scene at a
// time in [shutter_open, shutter_close] (motion blur of keyframed scenes); otherwise at `frame`.
struct AccumOptions {
    int passes = 1;
    double shutter_open = 0, shutter_close = 0;  // frames; empty interval: no motion blur
};
Result<SceneRasterResult> render_scene_raster_accum(const SceneDesc& desc, double frame,
                                                    const SceneRasterOptions& options,
                                                    const AccumOptions& accum);

}  // namespace imgtool::render::raster
