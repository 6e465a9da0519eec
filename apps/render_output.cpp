// Render statistics JSON and the multi-channel EXR writer (see render_output.hpp).
#include "apps/render_output.hpp"

#include <charconv>
#include <cmath>

#include "color/core/image_io.hpp"
#include "render/raster/simd.hpp"

namespace imgtool::cli {

nlohmann::json render_stats_json(const render::RenderResult& r) {
    const render::Stats& s = r.stats;
    nlohmann::json skipped = nlohmann::json::array();
    for (const std::string& k : r.plan.skipped) skipped.push_back(k);
    return {
        {"width", r.width},
        {"height", r.height},
        {"threads", r.threads},
        {"rays",
         {{"primary", s.primary_rays},
          {"shadow", s.shadow_rays},
          {"reflection", s.reflection_rays},
          {"refraction", s.refraction_rays},
          {"total", s.primary_rays + s.shadow_rays + s.reflection_rays + s.refraction_rays}}},
        {"samples", s.samples},
        {"pixels", s.pixels},
        {"intersection_tests", s.intersection_tests},
        {"nodes_visited", s.node_visits},
        {"total_internal_reflections", s.total_internal_reflections},
        {"cutoffs", {{"weight", s.weight_cutoffs}, {"depth", s.depth_cutoffs}}},
        {"adaptive_subdivisions", s.adaptive_subdivisions},
        {"packets",
         {{"packets", s.packets}, {"rays", s.packet_rays}, {"fallback_rays", s.packet_fallback_rays},
          {"shadow_packets", s.shadow_packets}, {"shadow_packet_rays", s.shadow_packet_rays}}},
        {"acceleration", render::to_string(r.plan.accel)},
        {"acceleration_nodes", r.accel_nodes},
        {"memory_bytes",
         {{"triangle_records", r.memory.triangle_records},
          {"leaf_triangles", r.memory.leaf_triangles},
          {"prim_refs", r.memory.prim_refs},
          {"bvh_nodes", r.memory.bvh_nodes},
          {"bvh4_nodes", r.memory.bvh4_nodes},
          {"mesh_storage", r.memory.mesh_storage},
          {"mesh_accel", r.memory.mesh_accel},
          {"instance_records", r.memory.instance_records},
          {"total", r.memory.total()},
          // World-space triangles (flattened): their records and the scene BVH per triangle.
          {"per_triangle",
           r.triangles == 0 ? 0.0
                            : double(r.memory.total() - r.memory.mesh_storage - r.memory.mesh_accel -
                                     r.memory.instance_records) /
                                  double(r.triangles)},
          // Instanced meshes: storage and their BVHs per mesh triangle (each mesh once).
          {"mesh_triangles", r.memory.mesh_triangles},
          {"per_mesh_triangle", r.memory.per_mesh_triangle()}}},
        {"plan",
         {{"reflection", r.plan.reflection},
          {"refraction", r.plan.refraction},
          {"shadows", r.plan.shadows},
          {"skipped", skipped}}},
        {"time_s",
         {{"load", r.times.load_s}, {"build", r.times.build_s}, {"trace", r.times.trace_s},
          {"write", r.times.write_s}}},
    };
}

nlohmann::json raster_stats_json(const render::raster::SceneRasterResult& r) {
    const render::raster::RasterStats& s = r.stats;
    nlohmann::json objects = nlohmann::json::array();
    for (const auto& o : r.objects)
        objects.push_back({{"kind", o.kind}, {"index", o.index}, {"triangles", o.triangles},
                           {"max_error", o.max_error}});
    return {{"renderer", "raster"},
            {"width", r.width},
            {"height", r.height},
            {"threads", r.threads},
            {"simd", render::raster::simd_name(render::raster::detected_simd())},
            {"near", r.near_plane},
            {"far", r.far_plane},
            {"vertices_in", s.vertices_in},
            {"vertices_lit", s.vertices_lit},
            {"triangles_in", s.triangles_in},
            {"triangles_trivially_rejected", s.triangles_trivially_rejected},
            {"triangles_culled", s.triangles_culled},
            {"triangles_clipped", s.triangles_clipped},
            {"triangles_rasterized", s.triangles_rasterized},
            {"fragments_shaded", s.fragments_shaded},
            {"fragments_depth_rejected", s.fragments_depth_rejected},
            {"samples_covered", s.samples_covered},
            {"tessellated", objects},
            {"notes", r.notes},
            {"times_s",
             {{"tessellate", r.tessellate_s},
              {"transform", s.transform_s},
              {"lighting", s.lighting_s},
              {"setup_and_clip", s.setup_s},
              {"raster", s.raster_s},
              {"draw_total", r.draw_s}}}};
}

Result<std::pair<int, int>> parse_frame_span(const std::string& text) {
    auto whole = [](std::string_view s, int& v) {
        auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        return !s.empty() && ec == std::errc() && p == s.data() + s.size();
    };
    const auto colon = text.find(':');
    int a = 0, b = 0;
    if (colon == std::string::npos || !whole(std::string_view(text).substr(0, colon), a) ||
        !whole(std::string_view(text).substr(colon + 1), b))
        return make_error(ErrorKind::invalid_argument,
                          "--frames expects A:B, two integer frames with A <= B (got '" + text +
                              "')");
    if (a < 0 || b < a)
        return make_error(ErrorKind::invalid_argument,
                          "--frames expects A:B with 0 <= A <= B (got '" + text + "')");
    return std::pair<int, int>(a, b);
}

Status write_exr_with_aovs(const std::string& path, const render::RenderResult& r,
                           const AovSelection& aovs) {
    std::vector<std::string> names = {"R", "G", "B"};
    if (aovs.depth) names.push_back("Z");
    if (aovs.normal) names.insert(names.end(), {"N.x", "N.y", "N.z"});
    if (aovs.albedo) names.insert(names.end(), {"albedo.R", "albedo.G", "albedo.B"});
    const int nc = int(names.size());
    const std::size_t np = std::size_t(r.width) * r.height;
    std::vector<float> px(np * nc);
    for (std::size_t i = 0; i < np; ++i) {
        float* o = &px[i * nc];
        int c = 0;
        for (int k = 0; k < 3; ++k) o[c++] = r.rgb[3 * i + k];
        if (aovs.depth) o[c++] = std::isfinite(r.depth[i]) ? r.depth[i] : 1e30f;  // background: far
        if (aovs.normal)
            for (int k = 0; k < 3; ++k) o[c++] = r.normal[3 * i + k];
        if (aovs.albedo)
            for (int k = 0; k < 3; ++k) o[c++] = r.albedo[3 * i + k];
    }
    LayeredImage layered;
    layered.width = r.width;
    layered.height = r.height;
    layered.channel_names = names;
    layered.half.assign(nc, false);
    for (int c = 0; c < 3; ++c) layered.half[c] = true;
    layered.samples = std::move(px);
    layered.color_space = ColorSpace::linear_srgb;
    layered.software = "imgtool render";
    return write_layered_exr(path, layered);
}

}  // namespace imgtool::cli
