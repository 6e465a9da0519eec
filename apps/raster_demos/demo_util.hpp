// What the rasterizer demos share (private to apps/raster_demos/): meshes with normals and
// texture coordinates drawn through vertex arrays, camera and light set-up, textures made of
// texels, labels drawn into tiles, and GL error checks.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"
#include "render/raster/context.hpp"

namespace imgtool::cli::demos {

namespace rr = render::raster;
using render::Vec3;
using rr::Vec3f;
using rr::Vec4f;

inline constexpr int kTile = 256;  // tile edge in pixels
inline constexpr double kPi = 3.14159265358979323846;

struct Mesh {
    std::vector<float> pos, nrm, tex;   // 3, 3 and 2 floats per vertex
    std::vector<std::uint32_t> idx;     // triangles, counter-clockwise seen from outside
};

// A latitude/longitude sphere about the origin: `slices` around the y axis, `stacks` from
// pole to pole; s = slice / slices, t = stack / stacks (t = 0 at the south pole).
Mesh sphere_mesh(int slices, int stacks, float radius);
// A torus about the y axis: ring radius R, tube radius r, nu steps around the ring, nv around
// the tube; s runs around the ring, t around the tube.
Mesh torus_mesh(float R, float r, int nu, int nv);
// A horizontal grid y = height over [-half, half]² in x and z, nx × nz cells, normals up,
// texture coordinates 0..repeat across it.
Mesh grid_mesh(int nx, int nz, float half, float height, float repeat);
// An axis-aligned box with flat normals per face.
Mesh box_mesh(Vec3f lo, Vec3f hi);

// Vertex arrays and one draw_elements of triangles (arrays are turned off afterwards).
void draw_mesh(rr::Context& gl, const Mesh& m);

// Projection gluPerspective(fovy, width/height, n, f) and modelview gluLookAt(eye, center, y up).
void look(rr::Context& gl, double fovy, const Vec3& eye, const Vec3& center, double n = 0.5, double f = 50);
// Projection glOrtho(0, width, 0, height, -1, 1), modelview identity: vertices in window pixels.
void pixel_space(rr::Context& gl);
// Light 0 at `position` (eye coordinates after the current modelview, w = 0: directional),
// white diffuse and specular, a small ambient; lighting on.
void white_light(rr::Context& gl, Vec4f position);
// Material: diffuse and ambient `rgb`, white specular of `specular` with `shininess`.
void material(rr::Context& gl, Vec3f rgb, float specular = 0.0f, float shininess = 32);

// size × size RGBA texels, `cells` × `cells` squares alternating a and b.
std::vector<float> checker_texels(int size, int cells, Vec4f a, Vec4f b);

// The back buffer as linear float RGBA, top row first.
Image read_tile(rr::Context& gl);

// A label drawn into a float tile (apps/label_font.hpp) with a dark box; colour linear.
void label(Image& tile, int x, int y, std::string_view text, int scale = 1,
           std::array<float, 4> color = {1, 1, 1, 1});
// The same, centred horizontally on x.
void label_centered(Image& tile, int x, int y, std::string_view text, int scale = 1,
                    std::array<float, 4> color = {1, 1, 1, 1});

// A filled rectangle (linear RGB) in a float tile, clipped to it.
void fill_rect(Image& tile, int x, int y, int w, int h, Vec3f rgb);
// An image from the scene renderer's linear RGB floats (row 0 at the top).
Result<Image> rgb_image(int width, int height, const std::vector<float>& rgb);

// An error naming the demo when the context recorded a GL error (a demo bug, never expected).
Status check_gl(rr::Context& gl, const char* demo);

// "12 345" (thousands separated by spaces, as the README writes numbers).
std::string grouped(std::uintmax_t n);

}  // namespace imgtool::cli::demos
