// Typed reading of JSON values for the scene parser (render/scene/scene_json.cpp): every accessor
// carries the JSON path of the value (e.g. "objects[2].material.kd") and throws SceneError
// with that path on a missing key, a wrong type, a non-finite number or an unknown key.
// Internal to the render library.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "color/core/error.hpp"
#include "render/scene/vec.hpp"

namespace imgtool::render::scene_fields {

using json = nlohmann::json;

// Thrown inside the parser only, turned into an Error at its boundary.
struct SceneError {
    ErrorKind kind;
    std::string message;
};
// Throws SceneError "path: what".
[[noreturn]] void fail(const std::string& path, const std::string& what,
                       ErrorKind kind = ErrorKind::invalid_argument);
// "p.k" and "p[i]".
std::string key_path(const std::string& p, const std::string& k);
std::string index_path(const std::string& p, std::size_t i);
// j must be an object whose keys are all in `allowed`.
void expect_object(const json& j, const std::string& path);
void check_keys(const json& j, const std::string& path, std::initializer_list<const char*> allowed);
// The closed interval a number of one kind must lie in. Every number of a scene is read with
// the range of its kind, chosen so that the renderers' arithmetic stays finite (the budget is
// in render/scene/SCENE.md, "Bounds"); a value outside fails with "path: must be in [lo, hi]".
struct Range {
    double lo, hi;
};
namespace range {
inline constexpr double kMaxCoordinate = 1e12;
// Positions, direction and normal vectors, sizes (radii, radii of tori, aperture, focal
// distance), translations, matrix entries, clip boxes; also every world-space coordinate
// after flattening (render/scene/hierarchy.cpp).
inline constexpr Range coordinate{-kMaxCoordinate, kMaxCoordinate};
inline constexpr Range colour{0, 1e3};      // colour components, ka, kd, ks, texels
inline constexpr Range intensity{0, 1e6};   // light intensity
inline constexpr Range attenuation{0, 1e6};            // linear and quadratic terms
inline constexpr Range attenuation_constant{1e-9, 1e6};  // 1/(c + ...) <= 1e9 at d = 0
inline constexpr Range unit{0, 1};          // kr, kt, min_weight
inline constexpr Range exponent{0, 1e6};    // shininess, spot exponent
inline constexpr Range ior{1e-3, 1e3};
inline constexpr Range degrees{-1e6, 1e6};  // rotation angles (fov and cutoff are narrower)
inline constexpr Range scale{-1e6, 1e6};    // scale factors of transforms and keyframes
inline constexpr Range quadric{-1e12, 1e12};       // coefficients A..J as written
inline constexpr double kMaxWorldQuadric = 1e100;  // after transforms: b² − 4ac stays finite
inline constexpr Range frame{-1e9, 1e9};    // keyframe times
inline constexpr Range checker_scale{1e-6, 1e12};
inline constexpr Range uv_scale{-1e6, 1e6};
inline constexpr std::size_t kMaxLights = 65536;
}  // namespace range
// "[lo, hi]" as the errors print it (1e+12 as 1e12).
std::string describe(const Range& r);
// Fails unless v is in r.
double in_range(double v, const std::string& path, const Range& r);

// Finite numbers in a range (opt_: `def` when the key is absent; req_: the key must exist);
// integers in [lo, hi]; 3-vectors as [x, y, z] with every component in the range; colours as
// [r, g, b] or one grey number, components in range::colour.
double number(const json& j, const std::string& path, const Range& r);
double opt_number(const json& obj, const char* key, const std::string& path, double def, const Range& r);
double req_number(const json& obj, const char* key, const std::string& path, const Range& r);
int integer(const json& j, const std::string& path, int lo, int hi);
Vec3 vec3(const json& j, const std::string& path, const Range& r = range::coordinate);
Vec3 req_vec3(const json& obj, const char* key, const std::string& path, const Range& r = range::coordinate);
Vec3 opt_vec3(const json& obj, const char* key, const std::string& path, Vec3 def,
              const Range& r = range::coordinate);
Vec3 color(const json& obj, const char* key, const std::string& path, Vec3 def);
// Strings (required unless def is given), booleans, and arrays.
std::string string(const json& obj, const char* key, const std::string& path, const char* def = nullptr);
bool boolean(const json& obj, const char* key, const std::string& path, bool def);
const json& array(const json& obj, const char* key, const std::string& path);
// Degrees to radians.
double radians(double deg);

}  // namespace imgtool::render::scene_fields
