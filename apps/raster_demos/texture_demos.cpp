// Texturing as pictures: mip-mapping (OpenGL 2.1 §3.8.8), the texture environments (§3.8.13,
// table 3.22) and texture-coordinate generation (§2.11.4).
#include <algorithm>
#include <cmath>
#include <memory>

#include "apps/raster_demos/demo_util.hpp"
#include "apps/raster_demos/raster_demos.hpp"
#include "render/scene/mipmap.hpp"
#include "render/scene/texture.hpp"

namespace imgtool::cli::demos {
namespace {

void clear(rr::Context& gl, float r, float g, float b) {
    gl.clear_color(r, g, b, 1);
    gl.clear(rr::color_buffer_bit | rr::depth_buffer_bit);
}

// ================================================================ mipmap
// Minification (§3.8.8): one pixel covers ρ texels, λ = log2 ρ. Without mip-maps a LINEAR lookup
// reads 2 × 2 texels of level 0 however many the pixel covers — the rest are skipped, and the
// checkerboard aliases into moiré towards the horizon. LINEAR_MIPMAP_LINEAR reads the two levels
// around λ (each a box-filtered halving of the one above, render/scene/mipmap.hpp) and blends
// them. The false-colour tiles replace every level by one solid colour, so the picture shows which
// level each pixel reads.

constexpr int kMipSize = 64;  // levels 64, 32, 16, 8, 4, 2, 1
const Vec3f kLevelColors[] = {{0.9f, 0.05f, 0.05f}, {1.0f, 0.4f, 0.0f},  {0.85f, 0.8f, 0.0f}, {0.1f, 0.7f, 0.1f},
                              {0.0f, 0.6f, 0.8f},   {0.15f, 0.2f, 1.0f}, {0.7f, 0.1f, 0.9f},  {0.9f, 0.9f, 0.9f}};

// A texture whose level i is the solid colour kLevelColors[i]: built level by level, as
// glTexImage2D with level = i would (each of the size §3.8.8 requires of the pyramid).
std::shared_ptr<const render::Texture> false_colour_texture() {
    auto levels = std::make_shared<std::vector<render::TextureLevel>>();
    const int n = render::mip_level_count(kMipSize, kMipSize);
    for (int i = 0; i < n; ++i) {
        render::TextureLevel l;
        l.width = std::max(1, kMipSize >> i);
        l.height = std::max(1, kMipSize >> i);
        const Vec3f c = kLevelColors[std::min<std::size_t>(std::size_t(i), std::size(kLevelColors) - 1)];
        for (int k = 0; k < l.width * l.height; ++k) l.rgba.insert(l.rgba.end(), {c.x, c.y, c.z, 1});
        levels->push_back(std::move(l));
    }
    auto t = std::make_shared<render::Texture>();
    t->kind = render::TextureKind::image;
    t->levels = std::move(levels);
    t->width = kMipSize;
    t->height = kMipSize;
    return t;
}

// A floor receding to the horizon, two texture periods per unit.
Image mip_floor(render::MinFilter filter, bool false_colour, int anisotropy = 1) {
    rr::Context gl(kTile, kTile);
    clear(gl, 0.02f, 0.025f, 0.04f);
    look(gl, 50, {0, 0.45, 1}, {0, 0.25, -4}, 0.1, 200);
    gl.bind_texture(gl.gen_texture());
    if (false_colour) {
        gl.tex_image(false_colour_texture());
    } else {
        const auto tex = checker_texels(kMipSize, 8, {0.95f, 0.95f, 0.95f, 1}, {0.03f, 0.03f, 0.03f, 1});
        gl.tex_image_2d(kMipSize, kMipSize, tex.data());
    }
    gl.tex_filter(filter, render::MagFilter::linear);
    gl.tex_anisotropy(anisotropy);
    gl.tex_env(rr::TexEnvMode::replace);
    gl.enable(rr::Capability::texture_2d);
    const float x = 60, z0 = 1, z1 = -120;
    gl.begin(rr::Primitive::quads);
    const float k = 2;  // texture periods per unit
    gl.texcoord(-k * x, -k * z0); gl.vertex(-x, 0, z0);
    gl.texcoord(k * x, -k * z0); gl.vertex(x, 0, z0);
    gl.texcoord(k * x, -k * z1); gl.vertex(x, 0, z1);
    gl.texcoord(-k * x, -k * z1); gl.vertex(-x, 0, z1);
    gl.end();
    return read_tile(gl);
}

// The level colours as a legend in the sky of a tile.
void level_legend(Image& tile) {
    const int n = render::mip_level_count(kMipSize, kMipSize);
    const int w = 30, x0 = (kTile - n * w) / 2;
    label(tile, x0, 26, "level (texels):");
    for (int i = 0; i < n; ++i) {
        fill_rect(tile, x0 + i * w, 40, w - 2, 14, kLevelColors[std::size_t(i)]);
        label_centered(tile, x0 + i * w + w / 2 - 1, 58, std::to_string(i));
        label_centered(tile, x0 + i * w + w / 2 - 1, 70, std::to_string(std::max(1, kMipSize >> i)));
    }
}

// ================================================================ texenv
// Table 3.22 (RGBA rows) with C_p the lit fragment colour, C_s/A_s the texel, C_c the
// environment colour: REPLACE C_s, A_s; MODULATE C_p·C_s, A_p·A_s; DECAL C_p(1 − A_s) + C_s·A_s,
// A_p; BLEND C_p(1 − C_s) + C_c·C_s, A_p·A_s. The result is blended over a grey checkerboard
// (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) so that its alpha shows.

constexpr int kEnvSize = 128;
const Vec4f kEnvColor{0.1f, 0.9f, 0.8f, 1};

// The RGBA texture: an opaque orange disc, a half-transparent violet ring, a white ring at 85 %
// and transparent green outside.
std::vector<float> env_texels(bool alpha_as_grey) {
    std::vector<float> t;
    for (int j = 0; j < kEnvSize; ++j)
        for (int i = 0; i < kEnvSize; ++i) {
            const double u = (i + 0.5) / kEnvSize - 0.5, v = (j + 0.5) / kEnvSize - 0.5, r = std::hypot(u, v);
            Vec4f c = r < 0.2 ? Vec4f{1, 0.5f, 0.02f, 1}
                    : r < 0.33 ? Vec4f{0.35f, 0.15f, 1, 0.5f}
                    : r < 0.44 ? Vec4f{1, 1, 1, 0.85f}
                               : Vec4f{0.1f, 0.9f, 0.15f, 0};
            if (alpha_as_grey) c = {c.w, c.w, c.w, 1};
            t.insert(t.end(), {c.x, c.y, c.z, c.w});
        }
    return t;
}

enum class EnvTile { texture_rgb, texture_alpha, untextured, replace, modulate, decal, blend };

Image texenv_tile(EnvTile what) {
    rr::Context gl(kTile, kTile);
    clear(gl, 0, 0, 0);
    // The background checkerboard, in window pixels.
    pixel_space(gl);
    const unsigned bg = gl.gen_texture();
    gl.bind_texture(bg);
    const auto checker = checker_texels(16, 2, {0.18f, 0.18f, 0.18f, 1}, {0.5f, 0.5f, 0.5f, 1});
    gl.tex_image_2d(16, 16, checker.data());
    gl.tex_filter(render::MinFilter::nearest, render::MagFilter::nearest);
    gl.tex_env(rr::TexEnvMode::replace);
    gl.enable(rr::Capability::texture_2d);
    gl.begin(rr::Primitive::quads);
    gl.texcoord(0, 0); gl.vertex(0, 0, 0);
    gl.texcoord(8, 0); gl.vertex(kTile, 0, 0);
    gl.texcoord(8, 8); gl.vertex(kTile, kTile, 0);
    gl.texcoord(0, 8); gl.vertex(0, kTile, 0);
    gl.end();
    gl.disable(rr::Capability::texture_2d);

    // The quad: lit, its colours from the vertices (glColorMaterial).
    look(gl, 40, {0, 0, 3.3}, {0, 0, 0});
    const bool lit = what != EnvTile::texture_rgb && what != EnvTile::texture_alpha;
    if (lit) {
        white_light(gl, {-1.2f, 1.5f, 2.0f, 1});
        gl.light_attenuation(0, 0.4f, 0.15f, 0);
        gl.enable(rr::Capability::color_material);
        gl.color_material(rr::Face::front_and_back, rr::ColorMaterialMode::ambient_and_diffuse);
    }
    const unsigned tex = gl.gen_texture();
    gl.bind_texture(tex);
    const auto texels = env_texels(what == EnvTile::texture_alpha);
    gl.tex_image_2d(kEnvSize, kEnvSize, texels.data());
    gl.tex_filter(render::MinFilter::linear_mipmap_linear, render::MagFilter::linear);
    gl.tex_wrap(render::TextureWrap::clamp_to_edge, render::TextureWrap::clamp_to_edge);
    gl.tex_env_color(kEnvColor);
    switch (what) {
        case EnvTile::texture_rgb:
        case EnvTile::texture_alpha:
        case EnvTile::replace: gl.tex_env(rr::TexEnvMode::replace); break;
        case EnvTile::modulate: gl.tex_env(rr::TexEnvMode::modulate); break;
        case EnvTile::decal: gl.tex_env(rr::TexEnvMode::decal); break;
        case EnvTile::blend: gl.tex_env(rr::TexEnvMode::blend); break;
        case EnvTile::untextured: break;
    }
    if (what != EnvTile::untextured) gl.enable(rr::Capability::texture_2d);
    if (what != EnvTile::texture_rgb && what != EnvTile::texture_alpha) {
        gl.enable(rr::Capability::blend);
        gl.blend_func(rr::BlendFactor::src_alpha, rr::BlendFactor::one_minus_src_alpha);
    }
    gl.rotate(-18, 1, 0, 0);
    gl.rotate(14, 0, 1, 0);
    gl.begin(rr::Primitive::quads);
    gl.normal(0, 0, 1);
    gl.color(0.2f, 0.35f, 1.0f); gl.texcoord(0, 0); gl.vertex(-1, -1, 0);
    gl.color(0.2f, 1.0f, 0.3f); gl.texcoord(1, 0); gl.vertex(1, -1, 0);
    gl.color(1.0f, 0.25f, 0.2f); gl.texcoord(1, 1); gl.vertex(1, 1, 0);
    gl.color(1.0f, 1.0f, 1.0f); gl.texcoord(0, 1); gl.vertex(-1, 1, 0);
    gl.end();
    return read_tile(gl);
}

// ================================================================ texgen
// §2.11.4: OBJECT_LINEAR s = p · (x_o, y_o, z_o, w_o) follows the object; EYE_LINEAR
// s = p' · (x_e, y_e, z_e, w_e), p' = p·M⁻¹ of the modelview when the plane was given (here the
// identity: the plane is in eye space), stays put while the object turns; SPHERE_MAP looks up
// the eye vector mirrored about the normal in an image of a mirror ball — the course's sphere
// mapping, an environment reflected without rays.

constexpr int kSphereMapSize = 128;

// Stripes along s: four light and dark bands per period.
std::vector<float> stripe_texels() {
    std::vector<float> t;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 32; ++i) {
            const bool a = (i / 4) % 2 == 0;
            const Vec4f c = a ? Vec4f{1, 0.85f, 0.3f, 1} : Vec4f{0.1f, 0.2f, 0.75f, 1};
            t.insert(t.end(), {c.x, c.y, c.z, c.w});
        }
    return t;
}

// The sphere map of a made-up world: sky with a sun above, a checkered ground below, as a mirror
// ball seen along −z shows it. Texel (s, t) sees the normal n = (2s − 1, 2t − 1, √(1 − x² − y²))
// and the reflected direction r = (2 n_z n_x, 2 n_z n_y, 2 n_z² − 1) (then GL's s = r_x / m + ½).
std::vector<float> sphere_map_texels() {
    std::vector<float> t;
    const Vec3f sun = normalize(Vec3f{-0.45f, 0.55f, 0.7f});
    for (int j = 0; j < kSphereMapSize; ++j)
        for (int i = 0; i < kSphereMapSize; ++i) {
            const float x = 2 * (i + 0.5f) / kSphereMapSize - 1, y = 2 * (j + 0.5f) / kSphereMapSize - 1;
            Vec3f c{0, 0, 0};
            const float zz = 1 - x * x - y * y;
            if (zz > 0) {
                const float nz = std::sqrt(zz);
                const Vec3f r{2 * nz * x, 2 * nz * y, 2 * nz * nz - 1};
                if (r.y > 0) {
                    const float h = std::pow(r.y, 0.6f);
                    c = Vec3f{0.75f, 0.8f, 0.9f} * (1 - h) + Vec3f{0.08f, 0.25f, 0.75f} * h;
                    if (dot(r, sun) > 0.985f) c = {1, 0.95f, 0.8f};
                } else {
                    const float gu = r.x / (-r.y + 1e-3f), gw = r.z / (-r.y + 1e-3f);
                    const bool odd = (int(std::floor(gu * 1.5f)) + int(std::floor(gw * 1.5f))) % 2 != 0;
                    c = odd ? Vec3f{0.45f, 0.25f, 0.1f} : Vec3f{0.85f, 0.75f, 0.55f};
                    c = c * (0.5f + 0.5f * std::min(1.0f, -r.y * 4));  // darker towards the horizon
                }
            }
            t.insert(t.end(), {c.x, c.y, c.z, 1});
        }
    return t;
}

enum class Gen { object_linear, eye_linear, sphere_map };

Image texgen_tile(Gen mode, double turn) {
    static const Mesh torus = torus_mesh(0.72f, 0.3f, 48, 24);
    rr::Context gl(kTile, kTile);
    clear(gl, 0.02f, 0.025f, 0.035f);
    gl.matrix_mode(rr::MatrixMode::modelview);
    gl.load_identity();
    gl.bind_texture(gl.gen_texture());
    if (mode == Gen::sphere_map) {
        const auto texels = sphere_map_texels();
        gl.tex_image_2d(kSphereMapSize, kSphereMapSize, texels.data());
        gl.tex_env(rr::TexEnvMode::replace);
        gl.tex_gen(0, rr::TexGenMode::sphere_map);
        gl.tex_gen(1, rr::TexGenMode::sphere_map);
        gl.tex_wrap(render::TextureWrap::clamp_to_edge, render::TextureWrap::clamp_to_edge);
    } else {
        const auto texels = stripe_texels();
        gl.tex_image_2d(32, 4, texels.data());
        gl.tex_env(rr::TexEnvMode::modulate);
        const rr::TexGenMode m = mode == Gen::object_linear ? rr::TexGenMode::object_linear : rr::TexGenMode::eye_linear;
        gl.tex_gen(0, m, {1.1f, 0.35f, 0, 0});  // given with the identity modelview: eye space for EYE_LINEAR
        gl.tex_gen(1, m, {0, 0, 0, 0.5f});
        white_light(gl, {-0.4f, 0.8f, 1, 0});
        material(gl, {1, 1, 1}, 0.4f, 30);
    }
    gl.tex_filter(render::MinFilter::linear_mipmap_linear, render::MagFilter::linear);
    gl.enable(rr::Capability::texture_2d);
    gl.enable(rr::Capability::texture_gen_s);
    gl.enable(rr::Capability::texture_gen_t);
    gl.enable(rr::Capability::depth_test);
    gl.enable(rr::Capability::cull_face);
    gl.matrix_mode(rr::MatrixMode::projection);
    gl.load_identity();
    gl.perspective(38, 1, 0.5, 20);
    gl.matrix_mode(rr::MatrixMode::modelview);
    gl.look_at({0, 1.3, 3.2}, {0, 0, 0}, {0, 1, 0});
    gl.rotate(turn, 0.3, 1, 0.2);
    gl.rotate(62, 1, 0, 0);
    draw_mesh(gl, torus);
    return read_tile(gl);
}

// The sphere map itself, on a square in window pixels.
Image sphere_map_image() {
    rr::Context gl(kTile, kTile);
    clear(gl, 0, 0, 0);
    pixel_space(gl);
    gl.bind_texture(gl.gen_texture());
    const auto texels = sphere_map_texels();
    gl.tex_image_2d(kSphereMapSize, kSphereMapSize, texels.data());
    gl.tex_filter(render::MinFilter::linear, render::MagFilter::linear);
    gl.tex_env(rr::TexEnvMode::replace);
    gl.enable(rr::Capability::texture_2d);
    const float a = 24, b = kTile - 24;
    gl.begin(rr::Primitive::quads);
    gl.texcoord(0, 0); gl.vertex(a, a, 0);
    gl.texcoord(1, 0); gl.vertex(b, a, 0);
    gl.texcoord(1, 1); gl.vertex(b, b, 0);
    gl.texcoord(0, 1); gl.vertex(a, b, 0);
    gl.end();
    return read_tile(gl);
}

}  // namespace

Status demo_mipmap(const DemoEnv&, DemoOutput& out) {
    Image levels = mip_floor(render::MinFilter::nearest_mipmap_nearest, true);
    if (Status st = out.png("mipmap-levels.png", levels.view(),
                            "the level NEAREST_MIPMAP_NEAREST reads per pixel, in false colour (no legend)");
        !st)
        return st;
    Image legend = levels.clone();
    level_legend(legend);
    Image blended = mip_floor(render::MinFilter::linear_mipmap_linear, true);
    level_legend(blended);
    std::vector<PanelTile> tiles;
    tiles.push_back({mip_floor(render::MinFilter::linear, false), "LINEAR",
                     "GL_LINEAR minification, no mip-maps: 2 x 2 texels of level 0 per pixel however many "
                     "it covers. Towards the horizon the checkerboard aliases into moire."});
    tiles.push_back({mip_floor(render::MinFilter::linear_mipmap_linear, false), "trilinear",
                     "LINEAR_MIPMAP_LINEAR: bilinear in the two levels around lambda = log2 rho, blended. "
                     "The far checks average to grey instead of aliasing."});
    tiles.push_back({mip_floor(render::MinFilter::linear_mipmap_linear, false, 8), "anisotropic x8",
                     "EXT_texture_filter_anisotropic, at most 8: up to 8 trilinear lookups along the long "
                     "axis of the footprint, each with lambda of that axis / 8. Sharper far checks."});
    tiles.push_back({std::move(legend), "level chosen",
                     "NEAREST_MIPMAP_NEAREST on a texture whose levels are solid colours: the level each "
                     "pixel reads, d = ceil(lambda + 1/2) - 1. It grows with distance and at grazing angles."});
    tiles.push_back({std::move(blended), "levels blended",
                     "The same with LINEAR_MIPMAP_LINEAR: the weight frac(lambda) of the next level shows "
                     "as the smooth change between the bands."});
    PanelOptions po;
    po.title = "mipmap";
    po.subtitle = "A 64 x 64 checkerboard (8 x 8 texels a check) repeated over a receding floor. Mip-mapping "
                  "(OpenGL 2.1 sec. 3.8.8): lambda from the screen-space derivatives of (s, t), the pyramid "
                  "from render/scene/mipmap.hpp.";
    po.columns = 5;
    return out.panel("mipmap.png", tiles, po, "minification with and without mip-maps, the level in false colour");
}

Status demo_texenv(const DemoEnv&, DemoOutput& out) {
    auto swatch = solid_image(kTile, kTile, kEnvColor.x, kEnvColor.y, kEnvColor.z);
    if (!swatch) return swatch.error();
    std::vector<PanelTile> tiles;
    tiles.push_back({texenv_tile(EnvTile::texture_rgb), "texture RGB",
                     "The texture's colour C_s (alpha ignored here): an orange disc, a violet ring, a "
                     "white ring, green outside."});
    tiles.push_back({texenv_tile(EnvTile::texture_alpha), "texture alpha",
                     "Its alpha A_s as grey: 1 in the disc, 0.5 in the violet ring, 0.85 in the white "
                     "ring, 0 outside."});
    tiles.push_back({texenv_tile(EnvTile::untextured), "fragment",
                     "The fragment colour C_p without texturing: vertex colours through glColorMaterial, lit "
                     "by a point light (upper left)."});
    tiles.push_back({std::move(*swatch), "env colour C_c",
                     "The environment colour C_c (glTexEnv TEXTURE_ENV_COLOR) that BLEND mixes in."});
    tiles.push_back({texenv_tile(EnvTile::replace), "REPLACE",
                     "C = C_s, A = A_s: the lighting is gone, the texture's alpha cuts the quad (blended "
                     "over the checkerboard)."});
    tiles.push_back({texenv_tile(EnvTile::modulate), "MODULATE",
                     "C = C_p C_s, A = A_p A_s: lit and coloured by both; the usual choice for lit "
                     "textures."});
    tiles.push_back({texenv_tile(EnvTile::decal), "DECAL",
                     "C = C_p (1 - A_s) + C_s A_s, A = A_p: the texture painted on by its alpha, the quad "
                     "stays whole."});
    tiles.push_back({texenv_tile(EnvTile::blend), "BLEND",
                     "C = C_p (1 - C_s) + C_c C_s, A = A_p A_s: the texture's colour mixes C_c into the "
                     "fragment."});
    PanelOptions po;
    po.title = "texenv";
    po.subtitle = "The texture functions of OpenGL 2.1 table 3.22 (RGBA rows, sec. 3.8.13) on one RGBA "
                  "texture and one lit quad, blended with SRC_ALPHA, ONE_MINUS_SRC_ALPHA over a checkerboard.";
    po.columns = 4;
    return out.panel("texenv.png", tiles, po, "REPLACE, MODULATE, DECAL and BLEND");
}

Status demo_texgen(const DemoEnv&, DemoOutput& out) {
    std::vector<PanelTile> tiles;
    tiles.push_back({texgen_tile(Gen::object_linear, 0), "object linear",
                     "OBJECT_LINEAR, s = (1.1, 0.35, 0, 0) . (x, y, z, w) in object coordinates: stripes "
                     "painted on the torus."});
    tiles.push_back({texgen_tile(Gen::object_linear, 50), "object, turned",
                     "The torus turned by 50 degrees: the stripes turn with it."});
    tiles.push_back({sphere_map_image(), "the sphere map",
                     "The environment as a mirror ball shows it (computed texel by texel): sky, sun, a "
                     "checkered ground."});
    tiles.push_back({texgen_tile(Gen::eye_linear, 0), "eye linear",
                     "EYE_LINEAR with the same plane given in eye space: s follows the eye's x and y."});
    tiles.push_back({texgen_tile(Gen::eye_linear, 50), "eye, turned",
                     "Turned by 50 degrees: the stripes stay put on the screen, the torus moves under them."});
    tiles.push_back({texgen_tile(Gen::sphere_map, 20), "sphere map",
                     "SPHERE_MAP: s, t = r_x / m + 1/2, r_y / m + 1/2 with r the eye vector mirrored about the "
                     "normal, m = 2 |r + (0, 0, 1)|: a chrome torus, no rays."});
    PanelOptions po;
    po.title = "texgen";
    po.subtitle = "Texture coordinates generated from the vertices (OpenGL 2.1 sec. 2.11.4): planes in object or "
                  "eye space (stripes, MODULATE over lighting), and sphere mapping (REPLACE).";
    po.columns = 3;
    return out.panel("texgen.png", tiles, po, "object-linear, eye-linear and sphere-map texture coordinates");
}

}  // namespace imgtool::cli::demos
