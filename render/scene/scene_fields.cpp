// Typed JSON accessors with paths (see scene_fields.hpp).
#include "render/scene/scene_fields.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace imgtool::render::scene_fields {

[[noreturn]] void fail(const std::string& path, const std::string& what,
                       ErrorKind kind) {
    throw SceneError{kind, path + ": " + what};
}

std::string key_path(const std::string& p, const std::string& k) { return p + "." + k; }
std::string index_path(const std::string& p, std::size_t i) { return p + "[" + std::to_string(i) + "]"; }

void expect_object(const json& j, const std::string& path) {
    if (!j.is_object()) fail(path, "expected an object");
}

// Rejects keys outside `allowed`.
void check_keys(const json& j, const std::string& path, std::initializer_list<const char*> allowed) {
    expect_object(j, path);
    for (auto it = j.begin(); it != j.end(); ++it) {
        bool ok = false;
        for (const char* a : allowed) ok = ok || it.key() == a;
        if (!ok) fail(key_path(path, it.key()), "unknown key");
    }
}

namespace {
std::string format_bound(double v) {
    if (v == std::floor(v) && std::abs(v) < 1e6) return std::to_string(static_cast<long long>(v));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    std::string s = buf;  // "1e+12" -> "1e12", "1e-09" -> "1e-9"
    auto e = s.find('e');
    if (e == std::string::npos) return s;
    std::string mant = s.substr(0, e), ex = s.substr(e + 1);
    bool neg = ex[0] == '-';
    if (ex[0] == '+' || ex[0] == '-') ex.erase(0, 1);
    while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
    return mant + "e" + (neg ? "-" : "") + ex;
}
}  // namespace

std::string describe(const Range& r) { return "[" + format_bound(r.lo) + ", " + format_bound(r.hi) + "]"; }

double in_range(double v, const std::string& path, const Range& r) {
    if (!(v >= r.lo && v <= r.hi)) fail(path, "must be in " + describe(r));
    return v;
}

double number(const json& j, const std::string& path, const Range& r) {
    if (!j.is_number()) fail(path, "expected a number");
    double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "expected a finite number");
    return in_range(v, path, r);
}

double opt_number(const json& obj, const char* key, const std::string& path, double def, const Range& r) {
    auto it = obj.find(key);
    return it == obj.end() ? def : number(*it, key_path(path, key), r);
}

double req_number(const json& obj, const char* key, const std::string& path, const Range& r) {
    auto it = obj.find(key);
    if (it == obj.end()) fail(key_path(path, key), "missing");
    return number(*it, key_path(path, key), r);
}

int integer(const json& j, const std::string& path, int lo, int hi) {
    if (!j.is_number_integer()) fail(path, "expected an integer");
    long long v = j.get<long long>();
    if (v < lo || v > hi) fail(path, "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
    return int(v);
}

Vec3 vec3(const json& j, const std::string& path, const Range& r) {
    if (!j.is_array() || j.size() != 3) fail(path, "expected an array of 3 numbers");
    return {number(j[0], index_path(path, 0), r), number(j[1], index_path(path, 1), r),
            number(j[2], index_path(path, 2), r)};
}

Vec3 req_vec3(const json& obj, const char* key, const std::string& path, const Range& r) {
    auto it = obj.find(key);
    if (it == obj.end()) fail(key_path(path, key), "missing");
    return vec3(*it, key_path(path, key), r);
}

Vec3 opt_vec3(const json& obj, const char* key, const std::string& path, Vec3 def, const Range& r) {
    auto it = obj.find(key);
    return it == obj.end() ? def : vec3(*it, key_path(path, key), r);
}

// A colour: [r, g, b] or one number for grey; components in range::colour.
Vec3 color(const json& obj, const char* key, const std::string& path, Vec3 def) {
    auto it = obj.find(key);
    if (it == obj.end()) return def;
    const std::string p = key_path(path, key);
    return it->is_number() ? Vec3(number(*it, p, range::colour)) : vec3(*it, p, range::colour);
}

std::string string(const json& obj, const char* key, const std::string& path, const char* def) {
    auto it = obj.find(key);
    if (it == obj.end()) {
        if (def) return def;
        fail(key_path(path, key), "missing");
    }
    if (!it->is_string()) fail(key_path(path, key), "expected a string");
    return it->get<std::string>();
}

bool boolean(const json& obj, const char* key, const std::string& path, bool def) {
    auto it = obj.find(key);
    if (it == obj.end()) return def;
    if (!it->is_boolean()) fail(key_path(path, key), "expected true or false");
    return it->get<bool>();
}

const json& array(const json& obj, const char* key, const std::string& path) {
    static const json empty = json::array();
    auto it = obj.find(key);
    if (it == obj.end()) return empty;
    if (!it->is_array()) fail(key_path(path, key), "expected an array");
    return *it;
}

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

}  // namespace imgtool::render::scene_fields
