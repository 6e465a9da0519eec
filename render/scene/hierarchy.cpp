// Flattening the scene hierarchy for one frame: the node DAG is walked from the root with the
// accumulated matrix M = M_parent · K(frame) · T_static, and every shape is transformed into
// world space. Spheres stay spheres under similarity transforms and become quadrics
// (Q' = M⁻ᵀ Q M⁻¹) otherwise; boxes stay boxes under axis-aligned scale + translation and
// become six polygons otherwise; planes transform their normal by M⁻ᵀ.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_map>

#include "render/scene/compact_mesh.hpp"
#include "render/scene/scene_fields.hpp"
#include "render/scene/scene_json.hpp"
#include "render/scene/polygon.hpp"
#include "render/scene/simulation.hpp"

namespace imgtool::render {

namespace {

struct SceneFail {
    std::string message;
};

constexpr std::size_t kMaxFlatPrimitives = std::size_t(1) << 23;

// The parser bounds every number as written (scene_fields::range); transforms multiply them,
// so world-space geometry is bounded again: coordinates in range::coordinate, quadric
// coefficients within kMaxWorldQuadric (render/scene/SCENE.md, "Bounds").
void check_world(const Vec3& p, const std::string& path) {
    const double m = scene_fields::range::kMaxCoordinate;
    for (int k = 0; k < 3; ++k)
        if (!(std::abs(p[k]) <= m))
            throw SceneFail{path + ": world-space coordinate outside " +
                            scene_fields::describe(scene_fields::range::coordinate) + " after transforms"};
}
void check_world(const Aabb& b, const std::string& path) {
    if (b.lo == Vec3(-INFINITY) && b.hi == Vec3(INFINITY)) return;  // unclipped quadric
    check_world(b.lo, path);
    check_world(b.hi, path);
}
void check_unit(const Vec3& n, const std::string& path) {
    if (!(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z)))
        throw SceneFail{path + ": normal is not finite after transforms"};
}

// Keyframe matrix T·R·S at `frame`, interpolating the neighbours linearly (clamped outside).
Mat4 key_matrix(const std::vector<TransformKey>& keys, double frame) {
    if (keys.empty()) return {};
    TransformKey k = keys.front();
    if (frame >= keys.back().frame) {
        k = keys.back();
    } else if (frame > keys.front().frame) {
        for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
            const TransformKey& a = keys[i];
            const TransformKey& b = keys[i + 1];
            if (frame >= a.frame && frame <= b.frame) {
                const double t = (frame - a.frame) / (b.frame - a.frame);
                k.translate = lerp(a.translate, b.translate, t);
                k.scale = lerp(a.scale, b.scale, t);
                k.rotate_axis = normalize(lerp(a.rotate_axis, b.rotate_axis, t));
                k.rotate_deg = a.rotate_deg + (b.rotate_deg - a.rotate_deg) * t;
                break;
            }
        }
    }
    return Mat4::translate(k.translate) * Mat4::rotate(k.rotate_axis, k.rotate_deg * std::numbers::pi / 180) *
           Mat4::scale(k.scale);
}

// The symmetric 4×4 matrix of the quadric's ten coefficients, and back.
Mat4 quadric_matrix(const double* q) {
    Mat4 m;
    m.m = {q[0], q[3] / 2, q[5] / 2, q[6] / 2, q[3] / 2, q[1], q[4] / 2, q[7] / 2,
           q[5] / 2, q[4] / 2, q[2], q[8] / 2, q[6] / 2, q[7] / 2, q[8] / 2, q[9]};
    return m;
}
void quadric_coefficients(const Mat4& m, double* q) {
    q[0] = m(0, 0); q[1] = m(1, 1); q[2] = m(2, 2);
    q[3] = m(0, 1) + m(1, 0); q[4] = m(1, 2) + m(2, 1); q[5] = m(0, 2) + m(2, 0);
    q[6] = m(0, 3) + m(3, 0); q[7] = m(1, 3) + m(3, 1); q[8] = m(2, 3) + m(3, 2);
    q[9] = m(3, 3);
}

Aabb transform_box(const Aabb& b, const Mat4& m) {
    if (!b.finite()) return b;
    Aabb r;
    for (int c = 0; c < 8; ++c)
        r.extend(m.point({c & 1 ? b.hi.x : b.lo.x, c & 2 ? b.hi.y : b.lo.y, c & 4 ? b.hi.z : b.lo.z}));
    return r;
}

// Is M = (uniform scale)·(rotation) + translation? Then spheres stay spheres; returns the scale.
bool similarity(const Mat4& m, double& scale) {
    Vec3 c0{m(0, 0), m(1, 0), m(2, 0)}, c1{m(0, 1), m(1, 1), m(2, 1)}, c2{m(0, 2), m(1, 2), m(2, 2)};
    double l0 = length(c0), l1 = length(c1), l2 = length(c2);
    scale = l0;
    const double tol = 1e-12 * l0;
    return std::abs(l0 - l1) <= tol && std::abs(l0 - l2) <= tol && std::abs(dot(c0, c1)) <= tol * l0 &&
           std::abs(dot(c0, c2)) <= tol * l0 && std::abs(dot(c1, c2)) <= tol * l0;
}

bool axis_aligned(const Mat4& m) {
    return m(0, 1) == 0 && m(0, 2) == 0 && m(1, 0) == 0 && m(1, 2) == 0 && m(2, 0) == 0 && m(2, 1) == 0;
}

void push_quadric(Scene& s, const Quadric& q, const std::string& path) {
    for (double c : q.q)
        if (!(std::abs(c) <= scene_fields::range::kMaxWorldQuadric))
            throw SceneFail{path + ": quadric coefficient beyond 1e100 after transforms"};
    check_world(q.clip, path);
    s.quadrics.push_back(q);
}

void add_quadric(Scene& s, const double* q, const Aabb& clip, const Mat4& m, int material,
                 const std::string& path) {
    // F'(P) = F(M⁻¹P): Q' = M⁻ᵀ Q M⁻¹.
    Mat4 inv = m.inverse_affine();
    Mat4 qm = inv.transposed() * quadric_matrix(q) * inv;
    Quadric out;
    quadric_coefficients(qm, out.q);
    out.clip = transform_box(clip, m);
    out.material = material;
    push_quadric(s, out, path);
}

void add_polygon(Scene& s, Polygon p, const std::string& path) {
    for (const Vec3& v : p.vertices) check_world(v, path);
    if (!prepare_polygon(p)) throw SceneFail{path + ": polygon is degenerate after its transform"};
    s.polygons.push_back(std::move(p));
}

// A billboard at this frame (SCENE.md, "Billboards"): the quad's bottom-edge centre P = M·position,
// its width and height scaled by the lengths of M's x and y columns (the transform's scale along
// x and y; rotations of enclosing groups do not turn it, it always faces the eye). Cylindrical:
// up u = world y, the facing direction f = (eye − P) without its y part; spherical: f = eye − P,
// u = the camera's up made orthogonal to f. Right r = u × f, corners P ∓ r·w/2 and those + u·h,
// uv (0,0) bottom-left .. (1,1) top-right, normal r × u = f towards the eye.
void add_billboard(Scene& s, const LocalShape& sh, const Mat4& m) {
    const LocalShape::Billboard& b = sh.billboard;
    const Vec3 p = m.point(b.position);
    const double w = b.width * length(Vec3{m(0, 0), m(1, 0), m(2, 0)});
    const double h = b.height * length(Vec3{m(0, 1), m(1, 1), m(2, 1)});
    const Camera& cam = s.camera;
    Vec3 to_eye = cam.eye - p;
    Vec3 up{0, 1, 0}, f;
    if (b.spherical) {
        f = length(to_eye) > 0 ? normalize(to_eye) : normalize(cam.eye - cam.look_at);
        Vec3 u = cam.up - f * dot(cam.up, f);
        if (!(length(u) > 1e-9 * length(cam.up))) u = std::abs(f.y) < 0.9 ? Vec3{0, 1, 0} - f * f.y : Vec3{0, 0, 1} - f * f.z;
        up = normalize(u);
    } else {
        f = Vec3{to_eye.x, 0, to_eye.z};
        // Eye straight above or below: face against the viewing direction instead.
        if (!(length(f) > 1e-12 * (1 + length(to_eye)))) {
            const Vec3 back = cam.eye - cam.look_at;
            f = Vec3{back.x, 0, back.z};
            if (!(length(f) > 0)) f = Vec3{0, 0, 1};
        }
        f = normalize(f);
    }
    const Vec3 r = cross(up, f);
    const Vec3 a = p - r * (w / 2), bb = p + r * (w / 2), c = bb + up * h, d = a + up * h;
    for (const Vec3& q : {a, bb, c, d}) check_world(q, sh.path);
    Triangle t1, t2;
    t1.p[0] = a; t1.p[1] = bb; t1.p[2] = c;
    t1.uv[0][0] = 0; t1.uv[0][1] = 0; t1.uv[1][0] = 1; t1.uv[1][1] = 0; t1.uv[2][0] = 1; t1.uv[2][1] = 1;
    t2.p[0] = a; t2.p[1] = c; t2.p[2] = d;
    t2.uv[0][0] = 0; t2.uv[0][1] = 0; t2.uv[1][0] = 1; t2.uv[1][1] = 1; t2.uv[2][0] = 0; t2.uv[2][1] = 1;
    for (Triangle* t : {&t1, &t2}) {
        for (Vec3& n : t->n) n = f;
        t->has_normals = false;
        t->material = b.material;
        s.triangles.push_back(*t);
    }
}

// `bodies`: the simulated spheres' centres at this frame (SCENE.md, "Simulation"), or null.
bool instanced(const LocalShape& sh, const FlattenOptions& o) {
    return o.instance_meshes && !sh.is_billboard && sh.kind == PrimKind::triangle && sh.mesh &&
           sh.mesh->size() >= FlattenOptions::kMinInstanceTriangles;
}

// The mesh placed by m, its world box from the transformed vertices (the box of the transformed
// object box would be looser).
// Object-space boxes of the meshes met while flattening one frame (a mesh instanced many times
// is bounded once).
using MeshBoxes = std::unordered_map<const CompactMesh*, Aabb>;

void add_instance(Scene& s, const LocalShape& sh, const Mat4& m, MeshBoxes& boxes) {
    auto it = boxes.find(sh.mesh.get());
    if (it == boxes.end()) it = boxes.emplace(sh.mesh.get(), mesh_bounds(*sh.mesh)).first;
    MeshInstance in = make_instance(sh.mesh, m, it->second);
    check_world(in.bounds.lo, sh.path);
    check_world(in.bounds.hi, sh.path);
    s.instances.push_back(std::move(in));
}

void add_shape(Scene& s, const LocalShape& sh, const Mat4& m, const std::vector<Vec3>* bodies,
               const FlattenOptions& o, MeshBoxes& boxes) {
    if (sh.is_billboard) {
        add_billboard(s, sh, m);
        return;
    }
    if (instanced(sh, o) && std::isnormal(m.det3())) {  // a singular transform is flattened
        add_instance(s, sh, m, boxes);
        return;
    }
    const bool identity = m.m == Mat4{}.m;
    switch (sh.kind) {
        case PrimKind::sphere: {
            double k;
            if (sh.body >= 0 && bodies) {
                // A body is a top-level sphere without transform (simulation_json.cpp): its
                // centre is the simulation's, in world space.
                Sphere w{(*bodies)[std::size_t(sh.body)], sh.sphere.radius, sh.sphere.material};
                const double lim = scene_fields::range::kMaxCoordinate;
                if (!(std::abs(w.center.x) <= lim && std::abs(w.center.y) <= lim && std::abs(w.center.z) <= lim))
                    throw SceneFail{sh.path + ": simulated centre left " +
                                    scene_fields::describe(scene_fields::range::coordinate) +
                                    " (the integration diverged: a smaller dt or another integrator)"};
                s.spheres.push_back(w);
            } else if (similarity(m, k)) {
                Sphere w{m.point(sh.sphere.center), sh.sphere.radius * k, sh.sphere.material};
                check_world(w.center, sh.path);
                check_world(Vec3(w.radius), sh.path);
                s.spheres.push_back(w);
            } else {
                // (P − C)² − r² as a quadric, then transformed.
                const Vec3 c = sh.sphere.center;
                const double r = sh.sphere.radius;
                double q[10] = {1, 1, 1, 0, 0, 0, -2 * c.x, -2 * c.y, -2 * c.z, dot(c, c) - r * r};
                Aabb clip{c - Vec3(r * 1.0001), c + Vec3(r * 1.0001)};
                add_quadric(s, q, clip, m, sh.sphere.material, sh.path);
            }
            break;
        }
        case PrimKind::plane: {
            Vec3 n = normalize(m.inverse_affine().transposed().vector(sh.plane.normal));
            Plane w{m.point(sh.plane.point), n, sh.plane.material};
            check_world(w.point, sh.path);
            check_unit(w.normal, sh.path);
            s.planes.push_back(w);
            break;
        }
        case PrimKind::box: {
            if (identity || axis_aligned(m)) {
                Aabb b;
                b.extend(m.point(sh.box.box.lo));
                b.extend(m.point(sh.box.box.hi));
                check_world(b, sh.path);
                s.boxes.push_back({b, sh.box.material});
            } else {
                // Six faces, counter-clockwise seen from outside.
                const Aabb& b = sh.box.box;
                auto P = [&](int x, int y, int z) {
                    return m.point({x ? b.hi.x : b.lo.x, y ? b.hi.y : b.lo.y, z ? b.hi.z : b.lo.z});
                };
                const int faces[6][4][3] = {{{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}},
                                            {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}},
                                            {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}},
                                            {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},
                                            {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}},
                                            {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
                for (const auto& f : faces) {
                    Polygon p;
                    for (const auto& v : f) p.vertices.push_back(P(v[0], v[1], v[2]));
                    p.material = sh.box.material;
                    add_polygon(s, std::move(p), sh.path);
                }
            }
            break;
        }
        case PrimKind::quadric:
            if (identity) push_quadric(s, sh.quadric, sh.path);
            else add_quadric(s, sh.quadric.q, sh.quadric.clip, m, sh.quadric.material, sh.path);
            break;
        case PrimKind::polygon: {
            Polygon p = sh.polygon;
            for (Vec3& v : p.vertices) v = m.point(v);
            add_polygon(s, std::move(p), sh.path);
            break;
        }
        case PrimKind::triangle: {
            const Mat4 nm = m.inverse_affine().transposed();
            for (std::size_t i = 0; i < sh.mesh->size(); ++i) {
                Triangle t = sh.mesh->triangle(i);
                if (!identity) {
                    for (int k = 0; k < 3; ++k) {
                        t.p[k] = m.point(t.p[k]);
                        t.n[k] = normalize(nm.vector(t.n[k]));
                    }
                }
                for (const Vec3& p : t.p) check_world(p, sh.path);
                s.triangles.push_back(t);
            }
            break;
        }
        case PrimKind::instance: break;  // not a local shape kind (instances come from meshes)
    }
}

// Primitives node `i` expands to (at most; a box may become 6 polygons), saturating at
// kMaxFlatPrimitives + 1; memoized, so a DAG is counted in linear time.
std::size_t flat_count(const SceneDesc& d, int i, std::vector<std::size_t>& memo, const FlattenOptions& o) {
    if (memo[i] != SIZE_MAX) return memo[i];
    std::size_t n = 0;
    for (const LocalShape& sh : d.nodes[i].shapes) {
        n += sh.is_billboard ? 2 : instanced(sh, o) ? 1 : sh.kind == PrimKind::triangle ? sh.mesh->size() : 6;
    }
    for (int c : d.nodes[i].children) n = std::min(n + flat_count(d, c, memo, o), kMaxFlatPrimitives + 1);
    return memo[i] = std::min(n, kMaxFlatPrimitives + 1);
}

void walk(const SceneDesc& d, int node, const Mat4& parent, double frame, Scene& s, int depth,
          const std::vector<Vec3>* bodies, const FlattenOptions& o, MeshBoxes& boxes) {
    if (depth > 64) throw SceneFail{"scene: hierarchy nested deeper than 64 levels"};
    const Node& n = d.nodes[node];
    const Mat4 m = parent * key_matrix(n.keys, frame) * n.transform;
    for (const LocalShape& sh : n.shapes) add_shape(s, sh, m, bodies, o, boxes);
    for (int c : n.children) walk(d, c, m, frame, s, depth + 1, bodies, o, boxes);
}

}  // namespace

MeshInstance make_instance(std::shared_ptr<const CompactMesh> mesh, const Mat4& m, const Aabb& box) {
    MeshInstance in;
    in.to_world = m;
    in.to_object = m.inverse_affine();
    in.normal_to_world = in.to_object.transposed();
    in.det_sign = m.det3() < 0 ? -1 : 1;
    {
        // MᵀM against s²·I, s² its mean diagonal, relative tolerance 1e-12.
        double g[3][3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) g[i][j] = m(0, i) * m(0, j) + m(1, i) * m(1, j) + m(2, i) * m(2, j);
        const double s2 = (g[0][0] + g[1][1] + g[2][2]) / 3;
        bool sim = s2 > 0;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) sim = sim && std::abs(g[i][j] - (i == j ? s2 : 0.0)) <= 1e-12 * s2;
        in.similarity = sim;
    }
    for (int c = 0; c < 8; ++c) {
        in.bounds.extend(m.point({(c & 1) ? box.hi.x : box.lo.x, (c & 2) ? box.hi.y : box.lo.y, (c & 4) ? box.hi.z : box.lo.z}));
    }
    in.mesh = std::move(mesh);
    return in;
}

Scene without_instances(const Scene& scene) {
    Scene s = scene;
    s.instances.clear();
    for (const MeshInstance& in : scene.instances) {
        for (std::size_t i = 0; i < in.mesh->size(); ++i) {
            Triangle t = in.mesh->triangle(i);
            for (int k = 0; k < 3; ++k) {
                t.p[k] = in.to_world.point(t.p[k]);
                t.n[k] = normalize(in.normal_to_world.vector(t.n[k]));
            }
            s.triangles.push_back(t);
        }
    }
    return s;
}

Result<Scene> scene_at_frame(const SceneDesc& d, double frame, const FlattenOptions& options) {
    Scene s = d.base;
    if (!d.camera_keys.empty()) {
        const auto& k = d.camera_keys;
        CameraKey c = k.front();
        if (frame >= k.back().frame) {
            c = k.back();
        } else if (frame > k.front().frame) {
            for (std::size_t i = 0; i + 1 < k.size(); ++i) {
                if (frame >= k[i].frame && frame <= k[i + 1].frame) {
                    const double t = (frame - k[i].frame) / (k[i + 1].frame - k[i].frame);
                    c.eye = lerp(k[i].eye, k[i + 1].eye, t);
                    c.look_at = lerp(k[i].look_at, k[i + 1].look_at, t);
                    break;
                }
            }
        }
        s.camera.eye = c.eye;
        s.camera.look_at = c.look_at;
    }
    if (!d.nodes.empty()) {
        // Instancing multiplies geometry (k levels of two instances each make 2^k copies):
        // refuse before memory runs out.
        std::vector<std::size_t> memo(d.nodes.size(), SIZE_MAX);
        if (flat_count(d, 0, memo, options) > kMaxFlatPrimitives)
            return make_error(ErrorKind::limit_exceeded, "scene: more than " + std::to_string(kMaxFlatPrimitives) +
                                                             " primitives after instancing");
    }
    // Simulated spheres: the state at t = frame / fps, integrated from t = 0 (cached).
    std::vector<Vec3> bodies;
    if (d.simulation) bodies = d.simulation->positions_at_frame(frame);
    try {
        MeshBoxes boxes;
        if (!d.nodes.empty()) walk(d, 0, Mat4{}, frame, s, 0, d.simulation ? &bodies : nullptr, options, boxes);
    } catch (const SceneFail& e) {
        return make_error(ErrorKind::invalid_argument, e.message);
    }
    return s;
}

}  // namespace imgtool::render
