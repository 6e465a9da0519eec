// The scene's "simulation" block (render/scene/SCENE.md, "Simulation"), read by
// render/scene/scene_json.cpp once the objects are parsed. Internal to the render library:
// errors are thrown as scene_fields::SceneError with the JSON path of the value.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/scene/scene.hpp"
#include "render/scene/scene_fields.hpp"
#include "render/scene/simulation.hpp"

namespace imgtool::render {

// One entry of scene.objects, as the simulation refers to it (by index or by "name").
struct TopLevelObject {
    std::string type;  // "sphere", "plane", ...
    std::string name;  // "" when unnamed
    int node = -1;     // desc.nodes[node].shapes[shape] is its shape (shape < 0: none, e.g. a group)
    int shape = -1;
};

// Validates `j` (at `path`, "scene.simulation"), marks the bodies' shapes (LocalShape::body) and
// returns the simulation of desc.frames frames.
std::shared_ptr<const sim::Simulation> parse_simulation(const scene_fields::json& j, const std::string& path,
                                                        SceneDesc& desc,
                                                        const std::vector<TopLevelObject>& objects);

}  // namespace imgtool::render
