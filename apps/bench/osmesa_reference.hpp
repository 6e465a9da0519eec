// Mesa's OpenGL (OSMesa, gallium llvmpipe) behind the method names of raster::Context
// (render/raster/context.hpp), so that a scene written once as a template over the GL-like type
//
//   template <class GL> void scene(GL& gl) { gl.clear(raster::color_buffer_bit); ... }
//
// draws identically on the rasterizer and on the reference: the bench (`imgtool bench raster`)
// times both, the tests (tests/render/raster/gl_compare_test.cpp) compare their pixels.
//
// The context renders off screen into a W×H RGBA buffer (float by default, so colours compare
// without 8-bit quantization; RGBA8 on request) with a 24-bit depth and an 8-bit stencil buffer,
// in the compatibility profile (the fixed-function pipeline of OpenGL 2.1). Enumerations are
// raster's, translated to GLenums; matrices are render::Mat4 (row-major), transposed for GL.
// read_*() return row 0 at the TOP like raster::Context (glReadPixels' row 0 is the bottom row).
//
// osmesa_reference.cpp implements it with OSMesa; a build without OSMesa compiles
// osmesa_reference_none.cpp instead, whose create() returns "OSMesa not installed".
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"
#include "render/raster/gl_types.hpp"
#include "render/raster/lighting.hpp"
#include "render/raster/texture_unit.hpp"
#include "render/raster/vecf.hpp"
#include "render/scene/vec.hpp"

namespace imgtool::bench {

struct OsMesaOptions {
    bool float_color = true;  // GL_FLOAT colour buffer; false: GL_UNSIGNED_BYTE (RGBA8)
};

class OsMesaGl {
public:
    using BlendFactor = render::raster::BlendFactor;
    using Capability = render::raster::Capability;
    using ColorMaterialMode = render::raster::ColorMaterialMode;
    using CompareFunc = render::raster::CompareFunc;
    using Face = render::raster::Face;
    using FrontFace = render::raster::FrontFace;
    using GlError = render::raster::GlError;
    using MatrixMode = render::raster::MatrixMode;
    using PolygonMode = render::raster::PolygonMode;
    using Primitive = render::raster::Primitive;
    using StencilOp = render::raster::StencilOp;
    using ShadeModel = render::raster::ShadeModel;
    using Vec3f = render::raster::Vec3f;
    using Vec4f = render::raster::Vec4f;

    // True when the build has OSMesa.
    static bool available();
    // Sets llvmpipe's thread count (the environment variable LP_NUM_THREADS, which Mesa reads
    // once, when the process creates its first context). False when n < 1, when OSMesa is not
    // built in, or when a context was already created with a different count.
    static bool set_threads(int n);
    // The thread count the contexts of this process use (0: Mesa's default, all cores).
    static int threads();

    // A context of width × height pixels. Errors: OSMesa not built in, sizes outside
    // [1, OSMESA_MAX_WIDTH/HEIGHT], context creation or MakeCurrent refused (with the reason).
    static Result<std::unique_ptr<OsMesaGl>> create(int width, int height, const OsMesaOptions& options = {});
    ~OsMesaGl();
    OsMesaGl(const OsMesaGl&) = delete;
    OsMesaGl& operator=(const OsMesaGl&) = delete;

    int width() const;
    int height() const;
    std::string renderer() const;  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) 4.5 ..."
    GlError get_error();           // glGetError translated (raster's GlError)

    // ---- state ----
    void enable(Capability c);
    void disable(Capability c);
    bool is_enabled(Capability c) const;
    void enable_light(int i);
    void disable_light(int i);
    void viewport(int x, int y, int w, int h);
    void depth_range(double n, double f);
    void clear_color(float r, float g, float b, float a);
    void clear_depth(double d);
    void clear_stencil(int s);
    void clear(unsigned mask);  // raster::ClearBits
    void depth_func(CompareFunc f);
    void depth_mask(bool write);
    void color_mask(bool r, bool g, bool b, bool a);
    void scissor(int x, int y, int w, int h);
    void alpha_func(CompareFunc f, float ref);
    void stencil_func(CompareFunc f, int ref, unsigned mask);
    void stencil_op(StencilOp sfail, StencilOp dpfail, StencilOp dppass);
    void stencil_mask(unsigned mask);
    void blend_func(BlendFactor src, BlendFactor dst);
    void blend_color(float r, float g, float b, float a);
    void front_face(FrontFace f);
    void cull_face(Face f);
    void polygon_mode(Face f, PolygonMode m);
    void shade_model(ShadeModel m);
    void point_size(float size);
    void line_width(float width);

    // ---- matrices ----
    void matrix_mode(MatrixMode m);
    void load_identity();
    void load_matrix(const render::Mat4& m);
    void mult_matrix(const render::Mat4& m);
    void push_matrix();
    void pop_matrix();
    void translate(double x, double y, double z);
    void rotate(double degrees, double x, double y, double z);
    void scale(double x, double y, double z);
    void ortho(double l, double r, double b, double t, double n, double f);
    void frustum(double l, double r, double b, double t, double n, double f);
    void perspective(double fovy_deg, double aspect, double n, double f);  // gluPerspective
    void look_at(const render::Vec3& eye, const render::Vec3& center, const render::Vec3& up);  // gluLookAt
    render::Mat4 matrix(MatrixMode m) const;  // the top of a stack, read back from GL (row-major)

    // ---- lighting ----
    void light_ambient(int i, Vec4f c);
    void light_diffuse(int i, Vec4f c);
    void light_specular(int i, Vec4f c);
    void light_position(int i, Vec4f p);
    void light_spot(int i, Vec3f direction, float exponent, float cutoff_deg);
    void light_attenuation(int i, float constant, float linear, float quadratic);
    void material_ambient(Face f, Vec4f c);
    void material_diffuse(Face f, Vec4f c);
    void material_specular(Face f, Vec4f c);
    void material_emission(Face f, Vec4f c);
    void material_shininess(Face f, float s);
    void light_model_ambient(Vec4f c);
    void light_model_local_viewer(bool on);
    void light_model_two_side(bool on);
    void color_material(Face f, ColorMaterialMode m);
    // Not in raster::Context: GL_LIGHT_MODEL_COLOR_CONTROL (GL 1.2, §2.14.1): true =
    // SEPARATE_SPECULAR_COLOR (the specular sum interpolated apart and added per fragment).
    void light_model_separate_specular(bool on);

    // ---- textures (one unit): RGBA floats stored as RGBA8, mip-maps by glGenerateMipmap ----
    unsigned gen_texture();
    void bind_texture(unsigned texture);
    void tex_image_2d(int width, int height, const float* rgba);
    void tex_filter(render::MinFilter min, render::MagFilter mag);
    void tex_wrap(render::TextureWrap s, render::TextureWrap t);
    void tex_env(render::raster::TexEnvMode mode);
    void tex_env_color(Vec4f c);  // GL_TEXTURE_ENV_COLOR (the C_c of BLEND)
    // glTexGen for coord 0 = s, 1 = t (other values: INVALID_ENUM): the mode, and the plane of
    // OBJECT_LINEAR (OBJECT_PLANE) or EYE_LINEAR (EYE_PLANE, which GL multiplies by the inverse of
    // the current modelview); SPHERE_MAP sets the mode only — as raster::Context::tex_gen.
    void tex_gen(int coord, render::raster::TexGenMode mode, Vec4f plane = {0, 0, 0, 0});
    // Not in raster::Context: one mip-map level of the bound texture as given (RGBA floats stored
    // as RGBA8, no glGenerateMipmap), so that a test can upload the very pyramid raster::Context
    // built (render/scene/mipmap.hpp) instead of Mesa's own. Levels 0 .. down to 1 × 1 must all be
    // given for a mip-mapped filter (texture completeness, §3.8.10).
    void tex_image_2d_level(int level, int width, int height, const float* rgba);

    // ---- immediate mode ----
    void begin(Primitive p);
    void end();
    void vertex(float x, float y, float z, float w = 1);
    void normal(float x, float y, float z);
    void color(float r, float g, float b, float a = 1);
    void texcoord(float s, float t, float r = 0, float q = 1);

    // ---- vertex arrays (client memory; GL reads it during the draw call) ----
    void vertex_pointer(int size, const float* data, int stride_floats = 0);
    void normal_pointer(const float* data, int stride_floats = 0);
    void color_pointer(int size, const float* data, int stride_floats = 0);
    void texcoord_pointer(int size, const float* data, int stride_floats = 0);
    void disable_arrays();
    void draw_arrays(Primitive p, int first, int count);
    void draw_elements(Primitive p, int count, const std::uint32_t* indices);

    // ---- display lists ----
    unsigned gen_lists(int n);
    void new_list(unsigned list, bool execute);
    void end_list();
    void call_list(unsigned list);
    void delete_lists(unsigned list, int n);
    bool is_list(unsigned list) const;

    // ---- frame ----
    void finish();  // glFinish: llvmpipe has rasterized everything when it returns
    void swap();    // finish, then keep a copy of the buffer as the "front buffer"
    Image read_back_rgba();   // float RGBA, row 0 at the top
    Image read_front_rgba();  // the copy of the last swap() (black before the first)
    std::vector<float> read_depth();  // window depth in [0, 1], row 0 at the top
    std::vector<std::uint8_t> read_stencil();

    // Not in raster::Context: an occlusion query (GL 1.5 SAMPLES_PASSED, §4.1.7) around the
    // commands issued between begin_sample_count() and end_sample_count(), which returns the
    // number of fragments that passed the depth and stencil tests (with the depth test off:
    // every fragment rasterized).
    void begin_sample_count();
    std::uint64_t end_sample_count();

private:
    OsMesaGl();
    void make_current() const;  // cheap when it already is
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace imgtool::bench
