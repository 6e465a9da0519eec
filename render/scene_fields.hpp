// Typed reading of JSON values for the scene parser (render/scene_json.cpp): every accessor
// carries the JSON path of the value (e.g. "objects[2].material.kd") and throws SceneError
// with that path on a missing key, a wrong type, a non-finite number or an unknown key.
// Internal to the render library.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "color/core/error.hpp"
#include "render/vec.hpp"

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
// Finite numbers (opt_: `def` when the key is absent; req_: the key must exist); integers in
// [lo, hi]; 3-vectors as [x, y, z]; colours as [r, g, b] or one grey number.
double number(const json& j, const std::string& path);
double opt_number(const json& obj, const char* key, const std::string& path, double def);
double req_number(const json& obj, const char* key, const std::string& path);
int integer(const json& j, const std::string& path, int lo, int hi);
Vec3 vec3(const json& j, const std::string& path);
Vec3 req_vec3(const json& obj, const char* key, const std::string& path);
Vec3 opt_vec3(const json& obj, const char* key, const std::string& path, Vec3 def);
Vec3 color(const json& obj, const char* key, const std::string& path, Vec3 def);
// Strings (required unless def is given), booleans, and arrays.
std::string string(const json& obj, const char* key, const std::string& path, const char* def = nullptr);
bool boolean(const json& obj, const char* key, const std::string& path, bool def);
const json& array(const json& obj, const char* key, const std::string& path);
// Degrees to radians.
double radians(double deg);

}  // namespace imgtool::render::scene_fields
