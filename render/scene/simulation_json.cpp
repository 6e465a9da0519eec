// The "simulation" block of a scene (render/scene/SCENE.md, "Simulation"): integrator, step,
// gravity, bodies (top-level sphere objects by index or name), springs and collision planes, each
// value checked with its JSON path like the rest of the format (render/scene/scene_json.cpp).
#include "render/scene/simulation_json.hpp"

#include <cmath>
#include <map>

namespace imgtool::render {

namespace {

using namespace scene_fields;

// The ranges of the block's numbers (SCENE.md, "Bounds"): wide enough for any physical scene,
// narrow enough that one step's arithmetic stays finite; a diverging integration is caught when
// the frame is flattened (render/scene/hierarchy.cpp).
constexpr Range kStep{1e-6, 1};             // dt, s
constexpr Range kFps{1e-3, 1e4};            // frames per second
constexpr Range kAcceleration{-1e6, 1e6};   // gravity, m/s²
constexpr Range kVelocity{-1e6, 1e6};       // m/s
constexpr Range kMass{1e-6, 1e9};           // kg
constexpr Range kCoefficient{0, 1e9};       // k (N/m), damping and drag (N·s/m)
constexpr Range kLength{0, range::kMaxCoordinate};
constexpr int kMaxBodies = 4096, kMaxSprings = 65536, kMaxPlanes = 256;
// Pair and force terms over the whole animation (sim::work_per_step × steps): about a second.
constexpr double kMaxWork = 1e9;

std::string object_path(int i) { return "objects[" + std::to_string(i) + "]"; }

// The top-level objects and their names (unique, scene_json.cpp checks).
struct Objects {
    const std::vector<TopLevelObject>& list;
    std::map<std::string, int> by_name;
    explicit Objects(const std::vector<TopLevelObject>& l) : list(l) {
        for (std::size_t i = 0; i < l.size(); ++i)
            if (!l[i].name.empty()) by_name.emplace(l[i].name, int(i));
    }
};

// An object reference: an index into scene.objects or a top-level object's "name".
int object_ref(const json& v, const std::string& path, const Objects& objects) {
    if (v.is_number_integer()) {
        if (objects.list.empty()) fail(path, "scene.objects is empty");
        return integer(v, path, 0, int(objects.list.size()) - 1);
    }
    if (!v.is_string()) fail(path, "expected an index into scene.objects or an object's \"name\"");
    const std::string name = v.get<std::string>();
    auto it = objects.by_name.find(name);
    if (it == objects.by_name.end()) fail(path, "no top-level object is named \"" + name + "\"");
    return it->second;
}

sim::Integrator integrator(const json& j, const std::string& path) {
    const std::string s = string(j, "integrator", path, "symplectic");
    if (s == "euler") return sim::Integrator::euler;
    if (s == "symplectic") return sim::Integrator::symplectic;
    if (s == "rk4") return sim::Integrator::rk4;
    fail(key_path(path, "integrator"), "expected \"euler\", \"symplectic\" or \"rk4\"");
}

// A plane object as a collider in world space (its static transform applied; planes with
// keyframes move, which the contacts do not model).
sim::CollisionPlane plane_of(const SceneDesc& desc, const TopLevelObject& o, int index, const std::string& path) {
    if (o.type != "plane") fail(path, object_path(index) + " is a " + o.type + ", not a plane");
    const Node& node = desc.nodes[std::size_t(o.node)];
    if (!node.keys.empty())
        fail(path, object_path(index) + " has keyframes: a collision plane must stand still");
    const Plane& local = node.shapes[std::size_t(o.shape)].plane;
    sim::CollisionPlane c;
    c.point = node.transform.point(local.point);
    c.normal = normalize(node.transform.inverse_affine().transposed().vector(local.normal));
    return c;
}

}  // namespace

std::shared_ptr<const sim::Simulation> parse_simulation(const json& j, const std::string& path, SceneDesc& desc,
                                                        const std::vector<TopLevelObject>& top_level) {
    const Objects names(top_level);
    const std::vector<TopLevelObject>& objects = top_level;
    check_keys(j, path, {"integrator", "dt", "fps", "gravity", "drag", "restitution", "sphere_collisions",
                         "bodies", "springs", "planes"});
    sim::Params p;
    p.integrator = integrator(j, path);
    p.dt = opt_number(j, "dt", path, 0.005, kStep);
    const double fps = opt_number(j, "fps", path, 24, kFps);
    p.gravity = opt_vec3(j, "gravity", path, Vec3(0, -9.81, 0), kAcceleration);
    p.drag = opt_number(j, "drag", path, 0, kCoefficient);
    const double restitution = opt_number(j, "restitution", path, 0.8, range::unit);
    p.sphere_collisions = boolean(j, "sphere_collisions", path, true);

    // Bodies: top-level spheres without transform or keyframes (their motion is the
    // simulation's; their centre is the position at t = 0).
    const std::string bp = key_path(path, "bodies");
    if (!j.contains("bodies")) fail(bp, "missing");
    const json& bodies = array(j, "bodies", path);
    if (bodies.empty()) fail(bp, "expected a non-empty array of bodies");
    if (bodies.size() > std::size_t(kMaxBodies))
        fail(bp, "more than " + std::to_string(kMaxBodies) + " bodies", ErrorKind::limit_exceeded);
    std::vector<int> body_of_object(objects.size(), -1);
    for (std::size_t i = 0; i < bodies.size(); ++i) {
        const std::string ip = index_path(bp, i);
        const json& b = bodies[i];
        check_keys(b, ip, {"object", "mass", "velocity", "restitution"});
        if (!b.contains("object")) fail(key_path(ip, "object"), "missing");
        const std::string op = key_path(ip, "object");
        const int o = object_ref(b["object"], op, names);
        const TopLevelObject& obj = objects[std::size_t(o)];
        if (obj.type != "sphere") fail(op, object_path(o) + " is a " + obj.type + ", not a sphere");
        if (obj.node != 0)
            fail(op, object_path(o) + " has a transform or keyframes: a simulated sphere moves by the "
                                      "simulation only (give its start as \"center\")");
        if (body_of_object[std::size_t(o)] >= 0)
            fail(op, object_path(o) + " is already bodies[" + std::to_string(body_of_object[std::size_t(o)]) + "]");
        LocalShape& shape = desc.nodes[0].shapes[std::size_t(obj.shape)];
        sim::Body body;
        body.position = shape.sphere.center;
        body.radius = shape.sphere.radius;
        body.velocity = opt_vec3(b, "velocity", ip, Vec3(0), kVelocity);
        body.mass = opt_number(b, "mass", ip, 1, kMass);
        body.restitution = opt_number(b, "restitution", ip, restitution, range::unit);
        body_of_object[std::size_t(o)] = int(p.bodies.size());
        shape.body = int(p.bodies.size());
        p.bodies.push_back(body);
    }

    // Springs: ends are bodies (object references) or fixed points [x, y, z].
    const std::string sp = key_path(path, "springs");
    const json& springs = array(j, "springs", path);
    if (springs.size() > std::size_t(kMaxSprings))
        fail(sp, "more than " + std::to_string(kMaxSprings) + " springs", ErrorKind::limit_exceeded);
    for (std::size_t i = 0; i < springs.size(); ++i) {
        const std::string ip = index_path(sp, i);
        const json& s = springs[i];
        check_keys(s, ip, {"a", "b", "k", "rest_length", "damping"});
        sim::Spring spring;
        for (int e = 0; e < 2; ++e) {
            const char* key = e == 0 ? "a" : "b";
            const std::string ep = key_path(ip, key);
            if (!s.contains(key)) fail(ep, "missing (a body's object, or a fixed point [x, y, z])");
            sim::SpringEnd& end = e == 0 ? spring.a : spring.b;
            if (s[key].is_array()) {
                end.anchor = vec3(s[key], ep);
            } else {
                const int o = object_ref(s[key], ep, names);
                end.body = body_of_object[std::size_t(o)];
                if (end.body < 0) fail(ep, object_path(o) + " is not one of scene.simulation.bodies");
                end.anchor = p.bodies[std::size_t(end.body)].position;
            }
        }
        if (spring.a.body < 0 && spring.b.body < 0) fail(ip, "both ends are fixed points (a spring needs a body)");
        if (spring.a.body >= 0 && spring.a.body == spring.b.body) fail(ip, "both ends are the same body");
        spring.stiffness = req_number(s, "k", ip, kCoefficient);
        spring.rest_length = opt_number(s, "rest_length", ip, length(spring.a.anchor - spring.b.anchor), kLength);
        spring.damping = opt_number(s, "damping", ip, 0, kCoefficient);
        p.springs.push_back(spring);
    }

    // Collision planes: listed (plane objects or {"point", "normal"}), else every top-level plane.
    const std::string pp = key_path(path, "planes");
    std::vector<std::string> plane_paths;  // what the errors below call each plane
    if (j.contains("planes")) {
        const json& planes = array(j, "planes", path);
        if (planes.size() > std::size_t(kMaxPlanes))
            fail(pp, "more than " + std::to_string(kMaxPlanes) + " planes", ErrorKind::limit_exceeded);
        for (std::size_t i = 0; i < planes.size(); ++i) {
            const std::string ip = index_path(pp, i);
            const json& q = planes[i];
            if (q.is_object()) {
                check_keys(q, ip, {"point", "normal"});
                sim::CollisionPlane c;
                c.point = opt_vec3(q, "point", ip, Vec3(0));
                const Vec3 n = req_vec3(q, "normal", ip);
                if (!(length(n) > 0)) fail(key_path(ip, "normal"), "zero vector");
                c.normal = normalize(n);
                p.planes.push_back(c);
                plane_paths.push_back(ip);
            } else {
                if (!q.is_number_integer() && !q.is_string())
                    fail(ip, "expected a plane object (index or name) or {\"point\", \"normal\"}");
                const int o = object_ref(q, ip, names);
                p.planes.push_back(plane_of(desc, objects[std::size_t(o)], o, ip));
                plane_paths.push_back("scene." + object_path(o));
            }
        }
    } else {
        for (std::size_t o = 0; o < objects.size(); ++o) {
            if (objects[o].type != "plane") continue;
            if (!desc.nodes[std::size_t(objects[o].node)].keys.empty())
                fail("scene." + object_path(int(o)),
                     "a plane with keyframes cannot be a collision plane (they stand still): list the "
                     "colliders in scene.simulation.planes");
            if (p.planes.size() >= std::size_t(kMaxPlanes))
                fail(pp, "more than " + std::to_string(kMaxPlanes) + " plane objects collide (list them)",
                     ErrorKind::limit_exceeded);
            p.planes.push_back(plane_of(desc, objects[o], int(o), "scene." + object_path(int(o))));
            plane_paths.push_back("scene." + object_path(int(o)));
        }
    }
    // A body must start on the open side of every plane: behind it, the contact would throw the
    // sphere through to the front in one step.
    for (std::size_t b = 0; b < p.bodies.size(); ++b)
        for (std::size_t k = 0; k < p.planes.size(); ++k)
            if (dot(p.bodies[b].position - p.planes[k].point, p.planes[k].normal) < 0)
                fail(index_path(bp, b), "starts behind the collision plane " + plane_paths[k] +
                                            " (its centre is on the solid side)");

    const double end_time = (desc.frames - 1) / fps;
    auto simulation = std::make_shared<sim::Simulation>(std::move(p), fps, end_time);
    const double work = sim::work_per_step(simulation->params()) * double(simulation->total_steps());
    if (work > kMaxWork)
        fail(path, "too much work: " + std::to_string(simulation->total_steps()) + " steps of dt to the last frame × " +
                       std::to_string(std::int64_t(sim::work_per_step(simulation->params()))) +
                       " force and contact terms each exceeds 1e9 (a larger dt, fewer bodies or frames)",
             ErrorKind::limit_exceeded);
    return simulation;
}

}  // namespace imgtool::render
