// The rasterizer's GL-like API: an OpenGL 1.x fixed-function pipeline in software.
//
//   raster::Context gl(640, 480);                 // colour, depth, stencil; double buffered
//   gl.viewport(0, 0, 640, 480);
//   gl.clear_color(0.1f, 0.1f, 0.1f, 1);
//   gl.clear(raster::color_buffer_bit | raster::depth_buffer_bit);
//   gl.enable(raster::Capability::depth_test);
//   gl.matrix_mode(raster::MatrixMode::projection);
//   gl.load_identity();
//   gl.perspective(45, 640.0 / 480, 0.1, 100);
//   gl.matrix_mode(raster::MatrixMode::modelview);
//   gl.load_identity();
//   gl.look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
//   gl.enable(raster::Capability::lighting);
//   gl.enable_light(0);
//   gl.begin(raster::Primitive::triangles);
//   gl.normal(0, 0, 1);
//   gl.color(1, 0, 0); gl.vertex(-1, -1, 0);
//   gl.color(0, 1, 0); gl.vertex(1, -1, 0);
//   gl.color(0, 0, 1); gl.vertex(0, 1, 0);
//   gl.end();
//   gl.swap();                                    // back buffer becomes the front buffer
//   Image img = gl.read_front_rgba();             // linear float RGBA, row 0 at the top
//
// Semantics follow the OpenGL 2.1 specification where the course follows OpenGL: errors are
// recorded (get_error) and the offending call ignored; primitives are assembled with GL's
// provoking vertices; front faces are counter-clockwise in window coordinates. Drawing is
// deferred: primitives are transformed, lit, clipped and binned at draw time and rasterized
// in screen tiles on all cores at finish() (called by swap and read_*), in submission order per
// tile, so the image is the same for any thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "color/core/image.hpp"
#include "render/raster/feedback.hpp"
#include "render/raster/gl_types.hpp"
#include "render/raster/lighting.hpp"
#include "render/raster/stats.hpp"
#include "render/raster/texture_unit.hpp"
#include "render/raster/vecf.hpp"
#include "render/scene/vec.hpp"

namespace imgtool::render::raster {

// Beyond GL 1.x: per-pixel Phong shading (the lighting equation per fragment with
// perspective-correctly interpolated eye position and normal) beside flat and smooth.
enum class Shading : unsigned char { flat, gouraud, phong };

// Per-fragment texturing hook (part 2 replaces it by texture units): called for every fragment
// that passed the depth test with the interpolated world position and texture coordinates;
// returns the factor that multiplies the primary colour.
using FragmentTexture = std::function<Vec3f(const Vec3f& world_position, float s, float t)>;

struct ContextOptions {
    int samples = 1;   // multisampling: 1, 2, 4, 8 or 16 sub-samples per pixel (rotated grid)
    int threads = 0;   // 0: all hardware threads
    int tile = 64;     // screen tile edge in pixels (binning)
    bool simd = true;  // false: the scalar kernels (the tests compare both)
};

class Context {
public:
    // Throws std::invalid_argument for sizes outside 1..16384 or a sample count other than
    // 1, 2, 4, 8, 16 (and std::bad_alloc when the framebuffer does not fit in memory).
    Context(int width, int height, const ContextOptions& options = {});
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    int width() const;
    int height() const;
    GlError get_error();  // returns the first recorded error and clears it (§2.5)

    // ---- state ----
    void enable(Capability c);
    void disable(Capability c);
    bool is_enabled(Capability c) const;
    void enable_light(int i);   // glEnable(GL_LIGHTi)
    void disable_light(int i);
    void viewport(int x, int y, int w, int h);
    void depth_range(double n, double f);
    void clear_color(float r, float g, float b, float a);
    void clear_depth(double d);
    void clear_stencil(int s);
    void clear(unsigned mask);  // ClearBits
    void clear_accum(float r, float g, float b, float a);
    // §4.2.4 glAccum on the back colour buffer: ACCUM adds value·colour, LOAD sets it, RETURN
    // writes value·accumulation into the colour buffer (through the colour mask, clamped like
    // fragments), MULT and ADD scale and offset the accumulation buffer. Finishes pending draws.
    void accum(AccumOp op, float value);
    void depth_func(CompareFunc f);
    void depth_mask(bool write);
    void color_mask(bool r, bool g, bool b, bool a);
    // Fragment operations (§4.1), active when their capability is enabled: scissor_test,
    // alpha_test, stencil_test, blend. clear() honours the scissor box and the write masks.
    void scissor(int x, int y, int w, int h);
    void alpha_func(CompareFunc f, float ref);                  // ref clamped to [0, 1]
    void stencil_func(CompareFunc f, int ref, unsigned mask);   // 8-bit stencil
    void stencil_op(StencilOp sfail, StencilOp dpfail, StencilOp dppass);
    void stencil_mask(unsigned mask);
    void blend_func(BlendFactor src, BlendFactor dst);
    void blend_color(float r, float g, float b, float a);
    void front_face(FrontFace f);
    void cull_face(Face f);
    void polygon_mode(Face f, PolygonMode m);
    void shade_model(ShadeModel m);  // flat or smooth (Gouraud)
    void shading(Shading s);         // flat, gouraud or per-pixel phong
    void point_size(float size);
    void line_width(float width);

    // ---- matrices (§2.11.2; stack depths: modelview 32, projection 4, texture 4) ----
    void matrix_mode(MatrixMode m);
    void load_identity();
    void load_matrix(const Mat4& m);
    void mult_matrix(const Mat4& m);
    void push_matrix();
    void pop_matrix();
    void translate(double x, double y, double z);
    void rotate(double degrees, double x, double y, double z);
    void scale(double x, double y, double z);
    void ortho(double l, double r, double b, double t, double n, double f);
    void frustum(double l, double r, double b, double t, double n, double f);
    void perspective(double fovy_deg, double aspect, double n, double f);
    void look_at(const Vec3& eye, const Vec3& center, const Vec3& up);
    const Mat4& matrix(MatrixMode m) const;

    // ---- lighting (§2.14) ----
    void light_ambient(int i, Vec4f c);
    void light_diffuse(int i, Vec4f c);
    void light_specular(int i, Vec4f c);
    void light_position(int i, Vec4f p);  // transformed by the current modelview
    void light_spot(int i, Vec3f direction, float exponent, float cutoff_deg);  // direction by the modelview
    void light_attenuation(int i, float constant, float linear, float quadratic);
    void material_ambient(Face f, Vec4f c);
    void material_diffuse(Face f, Vec4f c);
    void material_specular(Face f, Vec4f c);
    void material_emission(Face f, Vec4f c);
    void material_shininess(Face f, float s);
    void light_model_ambient(Vec4f c);
    void light_model_local_viewer(bool on);
    void light_model_two_side(bool on);
    void light_model_separate_specular(bool on);  // LIGHT_MODEL_COLOR_CONTROL (default: single)
    void color_material(Face f, ColorMaterialMode m);
    void specular_model(SpecularModel m);  // gl (Blinn half vector) or course (Phong mirror)
    const LightingState& lighting() const;

    // ---- immediate mode (§2.6) ----
    void begin(Primitive p);
    void end();
    void vertex(float x, float y, float z, float w = 1);
    void normal(float x, float y, float z);
    void color(float r, float g, float b, float a = 1);
    void texcoord(float s, float t, float r = 0, float q = 1);

    // ---- vertex arrays (§2.8): pointers stay owned by the caller until the draw returns ----
    void vertex_pointer(int size, const float* data, int stride_floats = 0);
    void normal_pointer(const float* data, int stride_floats = 0);
    void color_pointer(int size, const float* data, int stride_floats = 0);
    void texcoord_pointer(int size, const float* data, int stride_floats = 0);
    void disable_arrays();  // all client arrays off
    void draw_arrays(Primitive p, int first, int count);
    void draw_elements(Primitive p, int count, const std::uint32_t* indices);

    // ---- display lists (§5.4): commands are recorded and replayed; arrays are copied ----
    unsigned gen_lists(int n);
    void new_list(unsigned list, bool execute);  // execute: COMPILE_AND_EXECUTE
    void end_list();
    void call_list(unsigned list);
    void delete_lists(unsigned list, int n);
    bool is_list(unsigned list) const;

    // ---- textures (§3.8): texture objects with their image, mip-map pyramid and sampler;
    // one texture unit, on with enable(texture_2d); texgen with enable(texture_gen_s/t) ----
    unsigned gen_texture();
    void bind_texture(unsigned texture);  // 0: the default object
    // RGBA floats (linear), row 0 at t = 0 (the bottom); the pyramid is built at once
    // (render/scene/mipmap.hpp: what glTexImage2D + glGenerateMipmap give).
    void tex_image_2d(int width, int height, const float* rgba);
    void tex_image(std::shared_ptr<const Texture> image);  // an image texture loaded by render/scene
    void tex_filter(MinFilter min, MagFilter mag);
    void tex_wrap(TextureWrap s, TextureWrap t);
    // TEXTURE_MAX_ANISOTROPY_EXT of the bound object: 1 (default) to 16; out of range: invalid_value
    void tex_anisotropy(int max_anisotropy);
    void tex_env(TexEnvMode mode);
    void tex_env_color(Vec4f c);
    // coord 0 = s, 1 = t; the plane of OBJECT_LINEAR as given, of EYE_LINEAR transformed by the
    // inverse of the current modelview (§2.11.4); SPHERE_MAP ignores it.
    void tex_gen(int coord, TexGenMode mode, Vec4f plane = {0, 0, 0, 0});

    // ---- extensions of the scene renderer ----
    void world_position_matrix(const Mat4& object_to_world);  // for world_position varyings
    void fragment_texture(FragmentTexture f);                  // empty: none

    // ---- feedback mode (§5.3): with a sink, draws append their clipped window-space primitives
    // to it in submission order and rasterize nothing; nullptr returns to rendering. Not
    // compiled into display lists (as glRenderMode). ----
    void feedback(std::vector<FeedbackPrimitive>* sink);

    // ---- frame ----
    void finish();  // rasterize everything drawn so far
    void swap();    // finish, then exchange front and back buffers
    Image read_back_rgba();   // float RGBA (multisamples resolved by box filter)
    Image read_front_rgba();
    std::vector<float> read_depth();  // back buffer depth, window depth per pixel (sample 0)
    std::vector<std::uint8_t> read_stencil();
    const RasterStats& stats() const;
    void reset_stats();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace imgtool::render::raster
