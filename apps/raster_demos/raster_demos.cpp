// The registry of `imgtool demo NAME`, the demos' output folder, and the helpers they share
// (raster_demos.hpp, demo_util.hpp).
#include "apps/raster_demos/raster_demos.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "apps/label_font.hpp"
#include "apps/raster_demos/demo_util.hpp"
#include "color/core/file_io.hpp"

namespace imgtool::cli::demos {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- the registry

namespace {

constexpr Demo kDemos[] = {
    {"clipping", "2D Cohen-Sutherland line and Sutherland-Hodgman polygon clipping; 3D clipping to the view frustum (feedback mode)", demo_clipping},
    {"shading", "flat vs Gouraud vs per-pixel Phong shading of the same lit sphere", demo_shading},
    {"perspective", "a checkerboard at a grazing angle: affine (screen-linear) vs perspective-correct interpolation", demo_perspective},
    {"mipmap", "a receding checkerboard: LINEAR without mip-maps (moire), trilinear, the chosen mip level in false colour", demo_mipmap},
    {"texenv", "the texture functions REPLACE, MODULATE, DECAL and BLEND of an RGBA texture on a lit quad", demo_texenv},
    {"texgen", "generated texture coordinates: object-linear and eye-linear stripes, sphere-mapped environment", demo_texgen},
    {"stencil", "a planar mirror drawn through a stencil mask, and the stencil buffer itself", demo_stencil},
    {"blend", "transparency: translucent quads back to front vs front to back, alpha vs additive blending", demo_blend},
    {"billboard", "camera-facing textured quads (data/scenes/billboards.json) from the camera and from aside", demo_billboard},
    {"accum", "the accumulation buffer: jittered anti-aliasing, motion blur, depth of field", demo_accum},
    {"vector", "the same drawing as SVG (painter's order, flat fill) and as PNG, side by side with their sizes", demo_vector},
};

}  // namespace

std::span<const Demo> raster_demos() { return kDemos; }

const Demo* find_demo(std::string_view name) {
    for (const Demo& d : kDemos)
        if (name == d.name) return &d;
    return nullptr;
}

// ---------------------------------------------------------------- DemoOutput

std::string DemoOutput::path(const std::string& file) const { return (fs::path(dir_) / file).string(); }

Status DemoOutput::ensure_dir() {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) return make_error(ErrorKind::write_failed, ec.message(), dir_);
    return {};
}

Status DemoOutput::png(const std::string& file, ConstImageView image, const std::string& what) {
    if (Status st = ensure_dir(); !st) return st;
    const std::string p = path(file);
    if (Status st = save_srgb_png(p, image); !st) return st;
    std::error_code ec;
    files_.push_back({p, what, fs::file_size(p, ec), image.width(), image.height()});
    return {};
}

Status DemoOutput::panel(const std::string& file, const std::vector<PanelTile>& tiles, const PanelOptions& options,
                         const std::string& what) {
    auto img = compose_panel(tiles, options);
    if (!img) return img.error();
    return png(file, img->view(), what);
}

Status DemoOutput::text(const std::string& file, std::string_view content, const std::string& what) {
    if (Status st = ensure_dir(); !st) return st;
    const std::string p = path(file);
    if (Status st = write_file_atomic(p, {reinterpret_cast<const std::uint8_t*>(content.data()), content.size()}); !st)
        return st;
    files_.push_back({p, what, content.size(), 0, 0});
    return {};
}

// ---------------------------------------------------------------- meshes

Mesh sphere_mesh(int slices, int stacks, float radius) {
    Mesh m;
    for (int j = 0; j <= stacks; ++j) {
        const double phi = kPi * j / stacks - kPi / 2;  // latitude, south pole first
        for (int i = 0; i <= slices; ++i) {
            const double theta = 2 * kPi * i / slices;
            const float nx = float(std::cos(phi) * std::sin(theta)), ny = float(std::sin(phi)),
                        nz = float(std::cos(phi) * std::cos(theta));
            m.pos.insert(m.pos.end(), {radius * nx, radius * ny, radius * nz});
            m.nrm.insert(m.nrm.end(), {nx, ny, nz});
            m.tex.insert(m.tex.end(), {float(i) / slices, float(j) / stacks});
        }
    }
    const auto at = [&](int i, int j) { return std::uint32_t(j * (slices + 1) + i); };
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i) {
            // Counter-clockwise seen from outside: theta grows towards +x from +z.
            if (j > 0) m.idx.insert(m.idx.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            if (j < stacks - 1) m.idx.insert(m.idx.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

Mesh torus_mesh(float R, float r, int nu, int nv) {
    Mesh m;
    for (int j = 0; j <= nv; ++j) {
        const double v = 2 * kPi * j / nv;
        for (int i = 0; i <= nu; ++i) {
            const double u = 2 * kPi * i / nu;
            const double cx = std::cos(u), cz = -std::sin(u);
            const float nx = float(std::cos(v) * cx), ny = float(std::sin(v)), nz = float(std::cos(v) * cz);
            m.pos.insert(m.pos.end(), {float(R * cx) + r * nx, r * ny, float(R * cz) + r * nz});
            m.nrm.insert(m.nrm.end(), {nx, ny, nz});
            m.tex.insert(m.tex.end(), {float(i) / nu, float(j) / nv});
        }
    }
    const auto at = [&](int i, int j) { return std::uint32_t(j * (nu + 1) + i); };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i)
            m.idx.insert(m.idx.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    return m;
}

Mesh grid_mesh(int nx, int nz, float half, float height, float repeat) {
    Mesh m;
    for (int j = 0; j <= nz; ++j)
        for (int i = 0; i <= nx; ++i) {
            const float u = float(i) / nx, w = float(j) / nz;
            m.pos.insert(m.pos.end(), {-half + 2 * half * u, height, half - 2 * half * w});
            m.nrm.insert(m.nrm.end(), {0, 1, 0});
            m.tex.insert(m.tex.end(), {u * repeat, w * repeat});
        }
    const auto at = [&](int i, int j) { return std::uint32_t(j * (nx + 1) + i); };
    for (int j = 0; j < nz; ++j)
        for (int i = 0; i < nx; ++i)
            m.idx.insert(m.idx.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    return m;
}

Mesh box_mesh(Vec3f lo, Vec3f hi) {
    Mesh m;
    // Each face: normal, then four corners counter-clockwise seen from outside.
    const auto face = [&](Vec3f n, std::array<Vec3f, 4> c) {
        const auto base = std::uint32_t(m.pos.size() / 3);
        const float st[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (int k = 0; k < 4; ++k) {
            m.pos.insert(m.pos.end(), {c[std::size_t(k)].x, c[std::size_t(k)].y, c[std::size_t(k)].z});
            m.nrm.insert(m.nrm.end(), {n.x, n.y, n.z});
            m.tex.insert(m.tex.end(), {st[k][0], st[k][1]});
        }
        m.idx.insert(m.idx.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    };
    const float x0 = lo.x, y0 = lo.y, z0 = lo.z, x1 = hi.x, y1 = hi.y, z1 = hi.z;
    face({0, 0, 1}, {Vec3f{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}});
    face({0, 0, -1}, {Vec3f{x1, y0, z0}, {x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}});
    face({1, 0, 0}, {Vec3f{x1, y0, z1}, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}});
    face({-1, 0, 0}, {Vec3f{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}});
    face({0, 1, 0}, {Vec3f{x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}, {x0, y1, z0}});
    face({0, -1, 0}, {Vec3f{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}});
    return m;
}

void draw_mesh(rr::Context& gl, const Mesh& m) {
    gl.vertex_pointer(3, m.pos.data());
    gl.normal_pointer(m.nrm.data());
    gl.texcoord_pointer(2, m.tex.data());
    gl.draw_elements(rr::Primitive::triangles, int(m.idx.size()), m.idx.data());
    gl.disable_arrays();
}

// ---------------------------------------------------------------- state

void look(rr::Context& gl, double fovy, const Vec3& eye, const Vec3& center, double n, double f) {
    gl.matrix_mode(rr::MatrixMode::projection);
    gl.load_identity();
    gl.perspective(fovy, double(gl.width()) / gl.height(), n, f);
    gl.matrix_mode(rr::MatrixMode::modelview);
    gl.load_identity();
    gl.look_at(eye, center, {0, 1, 0});
}

void pixel_space(rr::Context& gl) {
    gl.matrix_mode(rr::MatrixMode::projection);
    gl.load_identity();
    gl.ortho(0, gl.width(), 0, gl.height(), -1, 1);
    gl.matrix_mode(rr::MatrixMode::modelview);
    gl.load_identity();
}

void white_light(rr::Context& gl, Vec4f position) {
    gl.enable(rr::Capability::lighting);
    gl.enable_light(0);
    gl.light_position(0, position);
    gl.light_diffuse(0, {1, 1, 1, 1});
    gl.light_specular(0, {1, 1, 1, 1});
    gl.light_model_ambient({0.12f, 0.12f, 0.12f, 1});
}

void material(rr::Context& gl, Vec3f rgb, float specular, float shininess) {
    gl.material_diffuse(rr::Face::front_and_back, {rgb.x, rgb.y, rgb.z, 1});
    gl.material_ambient(rr::Face::front_and_back, {rgb.x, rgb.y, rgb.z, 1});
    gl.material_specular(rr::Face::front_and_back, {specular, specular, specular, 1});
    gl.material_shininess(rr::Face::front_and_back, shininess);
}

std::vector<float> checker_texels(int size, int cells, Vec4f a, Vec4f b) {
    std::vector<float> t;
    t.reserve(std::size_t(size) * size * 4);
    const int cell = std::max(size / cells, 1);
    for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
            const Vec4f& c = ((i / cell + j / cell) % 2) ? b : a;
            t.insert(t.end(), {c.x, c.y, c.z, c.w});
        }
    return t;
}

Image read_tile(rr::Context& gl) { return gl.read_back_rgba(); }

void label(Image& tile, int x, int y, std::string_view text, int scale, std::array<float, 4> color) {
    font::LabelStyle s;
    s.scale = scale;
    s.color = color;
    font::draw_label(tile.view(), x, y, text, s);
}

void label_centered(Image& tile, int x, int y, std::string_view text, int scale, std::array<float, 4> color) {
    label(tile, x - font::text_width(text, scale) / 2, y, text, scale, color);
}

void fill_rect(Image& tile, int x, int y, int w, int h, Vec3f rgb) {
    const int ch = tile.channels();
    for (int yy = std::max(y, 0); yy < std::min(y + h, tile.height()); ++yy) {
        float* row = tile.row_as<float>(yy);
        for (int xx = std::max(x, 0); xx < std::min(x + w, tile.width()); ++xx) {
            row[xx * ch] = rgb.x;
            row[xx * ch + 1] = rgb.y;
            row[xx * ch + 2] = rgb.z;
            if (ch == 4) row[xx * ch + 3] = 1;
        }
    }
}

Result<Image> rgb_image(int width, int height, const std::vector<float>& rgb) {
    if (rgb.size() != std::size_t(width) * std::size_t(height) * 3)
        return make_error(ErrorKind::size_mismatch, "the render has " + std::to_string(rgb.size()) + " samples");
    auto made = Image::create(width, height, 3, SampleType::float32, ColorSpace::linear_srgb);
    if (!made) return made.error();
    for (int y = 0; y < height; ++y)
        std::copy_n(rgb.data() + std::size_t(y) * std::size_t(width) * 3, std::size_t(width) * 3, made->row_as<float>(y));
    return made;
}

Status check_gl(rr::Context& gl, const char* demo) {
    const rr::GlError e = gl.get_error();
    if (e == rr::GlError::no_error) return {};
    return make_error(ErrorKind::invalid_argument, std::string("GL error ") + rr::gl_error_name(e) + " (a bug of the " + demo + " demo)");
}

std::string grouped(std::uintmax_t n) {
    std::string s = std::to_string(n);
    for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), " ");
    return s;
}

}  // namespace imgtool::cli::demos
