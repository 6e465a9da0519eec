// OSMesa reference with raster::Context's method names (see osmesa_reference.hpp). Every method
// is one GL 1.x/2.1 call with raster's enumerations translated; the GLU helpers (perspective,
// look_at) are computed here as the GLU 1.3 specification defines them, not linked from libGLU.
#include "apps/bench/osmesa_reference.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numbers>

#define GL_GLEXT_PROTOTYPES 1  // the GL 1.5 query entry points, which libOSMesa exports
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

namespace imgtool::bench {

namespace raster = render::raster;

namespace {

// Process-wide, because Mesa's llvmpipe screen is: LP_NUM_THREADS is read once, when the first
// context creates the screen, and every later context shares it.
int g_threads = 0;
bool g_context_created = false;

GLenum gl_capability(raster::Capability c) {
    using C = raster::Capability;
    switch (c) {
        case C::depth_test: return GL_DEPTH_TEST;
        case C::cull_face: return GL_CULL_FACE;
        case C::lighting: return GL_LIGHTING;
        case C::color_material: return GL_COLOR_MATERIAL;
        case C::normalize: return GL_NORMALIZE;
        case C::rescale_normal: return GL_RESCALE_NORMAL;
        case C::scissor_test: return GL_SCISSOR_TEST;
        case C::alpha_test: return GL_ALPHA_TEST;
        case C::stencil_test: return GL_STENCIL_TEST;
        case C::blend: return GL_BLEND;
        case C::texture_2d: return GL_TEXTURE_2D;
        case C::texture_gen_s: return GL_TEXTURE_GEN_S;
        case C::texture_gen_t: return GL_TEXTURE_GEN_T;
        case C::count: break;
    }
    return 0;  // not an enum: GL records INVALID_ENUM, as raster::Context does
}

GLenum gl_primitive(raster::Primitive p) {
    using P = raster::Primitive;
    switch (p) {
        case P::points: return GL_POINTS;
        case P::lines: return GL_LINES;
        case P::line_strip: return GL_LINE_STRIP;
        case P::line_loop: return GL_LINE_LOOP;
        case P::triangles: return GL_TRIANGLES;
        case P::triangle_strip: return GL_TRIANGLE_STRIP;
        case P::triangle_fan: return GL_TRIANGLE_FAN;
        case P::quads: return GL_QUADS;
        case P::quad_strip: return GL_QUAD_STRIP;
        case P::polygon: return GL_POLYGON;
    }
    return 0xffff;
}

GLenum gl_compare(raster::CompareFunc f) {
    using F = raster::CompareFunc;
    switch (f) {
        case F::never: return GL_NEVER;
        case F::less: return GL_LESS;
        case F::equal: return GL_EQUAL;
        case F::lequal: return GL_LEQUAL;
        case F::greater: return GL_GREATER;
        case F::notequal: return GL_NOTEQUAL;
        case F::gequal: return GL_GEQUAL;
        case F::always: return GL_ALWAYS;
    }
    return 0;
}

GLenum gl_stencil_op(raster::StencilOp o) {
    using O = raster::StencilOp;
    switch (o) {
        case O::keep: return GL_KEEP;
        case O::zero: return GL_ZERO;
        case O::replace: return GL_REPLACE;
        case O::incr: return GL_INCR;
        case O::decr: return GL_DECR;
        case O::invert: return GL_INVERT;
        case O::incr_wrap: return GL_INCR_WRAP;
        case O::decr_wrap: return GL_DECR_WRAP;
    }
    return 0;
}

GLenum gl_blend_factor(raster::BlendFactor b) {
    using B = raster::BlendFactor;
    switch (b) {
        case B::zero: return GL_ZERO;
        case B::one: return GL_ONE;
        case B::src_color: return GL_SRC_COLOR;
        case B::one_minus_src_color: return GL_ONE_MINUS_SRC_COLOR;
        case B::dst_color: return GL_DST_COLOR;
        case B::one_minus_dst_color: return GL_ONE_MINUS_DST_COLOR;
        case B::src_alpha: return GL_SRC_ALPHA;
        case B::one_minus_src_alpha: return GL_ONE_MINUS_SRC_ALPHA;
        case B::dst_alpha: return GL_DST_ALPHA;
        case B::one_minus_dst_alpha: return GL_ONE_MINUS_DST_ALPHA;
        case B::constant_color: return GL_CONSTANT_COLOR;
        case B::one_minus_constant_color: return GL_ONE_MINUS_CONSTANT_COLOR;
        case B::constant_alpha: return GL_CONSTANT_ALPHA;
        case B::one_minus_constant_alpha: return GL_ONE_MINUS_CONSTANT_ALPHA;
        case B::src_alpha_saturate: return GL_SRC_ALPHA_SATURATE;
    }
    return 0;
}

GLenum gl_face(raster::Face f) {
    switch (f) {
        case raster::Face::front: return GL_FRONT;
        case raster::Face::back: return GL_BACK;
        case raster::Face::front_and_back: return GL_FRONT_AND_BACK;
    }
    return 0;
}

GLenum gl_matrix_mode(raster::MatrixMode m) {
    switch (m) {
        case raster::MatrixMode::modelview: return GL_MODELVIEW;
        case raster::MatrixMode::projection: return GL_PROJECTION;
        case raster::MatrixMode::texture: return GL_TEXTURE;
    }
    return 0;
}

GLenum gl_color_material(raster::ColorMaterialMode m) {
    using M = raster::ColorMaterialMode;
    switch (m) {
        case M::ambient: return GL_AMBIENT;
        case M::diffuse: return GL_DIFFUSE;
        case M::specular: return GL_SPECULAR;
        case M::emission: return GL_EMISSION;
        case M::ambient_and_diffuse: return GL_AMBIENT_AND_DIFFUSE;
    }
    return 0;
}

// GL_LIGHTi for i in [0, 8); otherwise an enum GL rejects with INVALID_ENUM (Mesa has 8 lights).
GLenum gl_light(int i) { return i >= 0 && i < raster::kMaxLights ? GLenum(GL_LIGHT0 + i) : GLenum(GL_LIGHT0 + 64); }

// render::Mat4 is row-major, GL's glLoadMatrix takes column-major (§2.11.2).
void to_column_major(const render::Mat4& m, double out[16]) {
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) out[c * 4 + r] = m(r, c);
}

const GLfloat* fv(const raster::Vec4f& v) { return &v.x; }

// Copies a bottom-up image of `rows` rows of `row_bytes` into top-down order.
void flip_rows(const std::byte* src, std::byte* dst, int rows, std::size_t row_bytes) {
    for (int y = 0; y < rows; ++y)
        std::memcpy(dst + std::size_t(y) * row_bytes, src + std::size_t(rows - 1 - y) * row_bytes, row_bytes);
}

}  // namespace

struct OsMesaGl::Impl {
    OSMesaContext context = nullptr;
    int width = 0, height = 0;
    bool float_color = true;
    std::vector<std::byte> color;  // the buffer OSMesa renders into
    GLuint query = 0;
    Image front;
};

bool OsMesaGl::available() { return true; }

bool OsMesaGl::set_threads(int n) {
    if (n < 1) return false;
    if (g_context_created) return n == g_threads;
    g_threads = n;
    return setenv("LP_NUM_THREADS", std::to_string(n).c_str(), 1) == 0;
}

int OsMesaGl::threads() { return g_threads; }

OsMesaGl::OsMesaGl() : impl_(std::make_unique<Impl>()) {}

OsMesaGl::~OsMesaGl() {
    if (impl_->context) {
        make_current();
        if (impl_->query) glDeleteQueries(1, &impl_->query);
        OSMesaDestroyContext(impl_->context);
    }
}

Result<std::unique_ptr<OsMesaGl>> OsMesaGl::create(int width, int height, const OsMesaOptions& options) {
    constexpr int kMaxSize = 16384;  // Mesa's OSMESA_MAX_WIDTH/HEIGHT (SWRAST_MAX_WIDTH)
    if (width < 1 || height < 1 || width > kMaxSize || height > kMaxSize)
        return make_error(ErrorKind::invalid_argument, "osmesa: buffer size " + std::to_string(width) + "x" +
                                                           std::to_string(height) + " outside 1..16384");
    std::unique_ptr<OsMesaGl> gl(new OsMesaGl());
    Impl& s = *gl->impl_;
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                              OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    s.context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!s.context)
        return make_error(ErrorKind::invalid_argument,
                          "osmesa: OSMesaCreateContextAttribs refused an RGBA compatibility-profile "
                          "context with 24-bit depth and 8-bit stencil (is the gallium driver missing?)");
    g_context_created = true;
    s.width = width;
    s.height = height;
    s.float_color = options.float_color;
    s.color.resize(std::size_t(width) * height * 4 * (s.float_color ? sizeof(float) : 1));
    if (!OSMesaMakeCurrent(s.context, s.color.data(), s.float_color ? GL_FLOAT : GL_UNSIGNED_BYTE, width, height))
        return make_error(ErrorKind::invalid_argument, std::string("osmesa: OSMesaMakeCurrent refused a ") +
                                                      (s.float_color ? "GL_FLOAT" : "GL_UNSIGNED_BYTE") +
                                                      " RGBA buffer of " + std::to_string(width) + "x" +
                                                      std::to_string(height));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glGenQueries(1, &s.query);
    glViewport(0, 0, width, height);
    return gl;
}

void OsMesaGl::make_current() const {
    if (OSMesaGetCurrentContext() != impl_->context)
        OSMesaMakeCurrent(impl_->context, impl_->color.data(), impl_->float_color ? GL_FLOAT : GL_UNSIGNED_BYTE,
                          impl_->width, impl_->height);
}

int OsMesaGl::width() const { return impl_->width; }
int OsMesaGl::height() const { return impl_->height; }

std::string OsMesaGl::renderer() const {
    make_current();
    auto str = [](GLenum e) {
        const GLubyte* p = glGetString(e);
        return p ? std::string(reinterpret_cast<const char*>(p)) : std::string("?");
    };
    return str(GL_RENDERER) + ", OpenGL " + str(GL_VERSION);
}

raster::GlError OsMesaGl::get_error() {
    make_current();
    using E = raster::GlError;
    switch (glGetError()) {
        case GL_NO_ERROR: return E::no_error;
        case GL_INVALID_ENUM: return E::invalid_enum;
        case GL_INVALID_VALUE: return E::invalid_value;
        case GL_INVALID_OPERATION: return E::invalid_operation;
        case GL_STACK_OVERFLOW: return E::stack_overflow;
        case GL_STACK_UNDERFLOW: return E::stack_underflow;
        case GL_OUT_OF_MEMORY: return E::out_of_memory;
        default: return E::invalid_operation;
    }
}

// ---- state ----
void OsMesaGl::enable(Capability c) { make_current(); glEnable(gl_capability(c)); }
void OsMesaGl::disable(Capability c) { make_current(); glDisable(gl_capability(c)); }
bool OsMesaGl::is_enabled(Capability c) const { make_current(); return glIsEnabled(gl_capability(c)) == GL_TRUE; }
void OsMesaGl::enable_light(int i) { make_current(); glEnable(gl_light(i)); }
void OsMesaGl::disable_light(int i) { make_current(); glDisable(gl_light(i)); }
void OsMesaGl::viewport(int x, int y, int w, int h) { make_current(); glViewport(x, y, w, h); }
void OsMesaGl::depth_range(double n, double f) { make_current(); glDepthRange(n, f); }
void OsMesaGl::clear_color(float r, float g, float b, float a) { make_current(); glClearColor(r, g, b, a); }
void OsMesaGl::clear_depth(double d) { make_current(); glClearDepth(d); }
void OsMesaGl::clear_stencil(int s) { make_current(); glClearStencil(s); }
void OsMesaGl::clear(unsigned mask) {
    make_current();
    GLbitfield bits = 0;
    if (mask & raster::color_buffer_bit) bits |= GL_COLOR_BUFFER_BIT;
    if (mask & raster::depth_buffer_bit) bits |= GL_DEPTH_BUFFER_BIT;
    if (mask & raster::stencil_buffer_bit) bits |= GL_STENCIL_BUFFER_BIT;
    if (mask & ~unsigned(raster::color_buffer_bit | raster::depth_buffer_bit | raster::stencil_buffer_bit))
        bits |= 0x80000000u;  // an unknown bit: GL records INVALID_VALUE (§4.2.3)
    glClear(bits);
}
void OsMesaGl::depth_func(CompareFunc f) { make_current(); glDepthFunc(gl_compare(f)); }
void OsMesaGl::depth_mask(bool write) { make_current(); glDepthMask(write ? GL_TRUE : GL_FALSE); }
void OsMesaGl::color_mask(bool r, bool g, bool b, bool a) { make_current(); glColorMask(r, g, b, a); }
void OsMesaGl::scissor(int x, int y, int w, int h) { make_current(); glScissor(x, y, w, h); }
void OsMesaGl::alpha_func(CompareFunc f, float ref) { make_current(); glAlphaFunc(gl_compare(f), ref); }
void OsMesaGl::stencil_func(CompareFunc f, int ref, unsigned mask) {
    make_current();
    glStencilFunc(gl_compare(f), ref, mask);
}
void OsMesaGl::stencil_op(StencilOp sfail, StencilOp dpfail, StencilOp dppass) {
    make_current();
    glStencilOp(gl_stencil_op(sfail), gl_stencil_op(dpfail), gl_stencil_op(dppass));
}
void OsMesaGl::stencil_mask(unsigned mask) { make_current(); glStencilMask(mask); }
void OsMesaGl::blend_func(BlendFactor src, BlendFactor dst) {
    make_current();
    glBlendFunc(gl_blend_factor(src), gl_blend_factor(dst));
}
void OsMesaGl::blend_color(float r, float g, float b, float a) { make_current(); glBlendColor(r, g, b, a); }
unsigned OsMesaGl::gen_texture() {
    make_current();
    GLuint id = 0;
    glGenTextures(1, &id);
    return id;
}
void OsMesaGl::bind_texture(unsigned texture) { make_current(); glBindTexture(GL_TEXTURE_2D, texture); }
void OsMesaGl::tex_image_2d(int width, int height, const float* rgba) {
    make_current();
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_FLOAT, rgba);
    glGenerateMipmap(GL_TEXTURE_2D);
}
void OsMesaGl::tex_filter(render::MinFilter min, render::MagFilter mag) {
    make_current();
    using F = render::MinFilter;
    const GLint m = min == F::nearest                  ? GL_NEAREST
                    : min == F::linear                 ? GL_LINEAR
                    : min == F::nearest_mipmap_nearest ? GL_NEAREST_MIPMAP_NEAREST
                    : min == F::linear_mipmap_nearest  ? GL_LINEAR_MIPMAP_NEAREST
                    : min == F::nearest_mipmap_linear  ? GL_NEAREST_MIPMAP_LINEAR
                                                       : GL_LINEAR_MIPMAP_LINEAR;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, m);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, mag == render::MagFilter::nearest ? GL_NEAREST : GL_LINEAR);
}
void OsMesaGl::tex_wrap(render::TextureWrap ws, render::TextureWrap wt) {
    make_current();
    auto gl_wrap = [](render::TextureWrap w) {
        return w == render::TextureWrap::repeat ? GL_REPEAT
               : w == render::TextureWrap::clamp_to_edge ? GL_CLAMP_TO_EDGE : GL_MIRRORED_REPEAT;
    };
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, gl_wrap(ws));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, gl_wrap(wt));
}
void OsMesaGl::tex_env(render::raster::TexEnvMode mode) {
    make_current();
    using M = render::raster::TexEnvMode;
    const GLint m = mode == M::replace ? GL_REPLACE : mode == M::modulate ? GL_MODULATE : mode == M::decal ? GL_DECAL : GL_BLEND;
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, m);
}
void OsMesaGl::tex_env_color(Vec4f c) { make_current(); glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, fv(c)); }
void OsMesaGl::tex_gen(int coord, render::raster::TexGenMode mode, Vec4f plane) {
    make_current();
    using M = render::raster::TexGenMode;
    const GLenum c = coord == 0 ? GL_S : coord == 1 ? GL_T : 0;  // 0: GL records INVALID_ENUM
    const GLint m = mode == M::object_linear ? GL_OBJECT_LINEAR : mode == M::eye_linear ? GL_EYE_LINEAR : GL_SPHERE_MAP;
    glTexGeni(c, GL_TEXTURE_GEN_MODE, m);
    if (mode == M::object_linear) glTexGenfv(c, GL_OBJECT_PLANE, fv(plane));
    if (mode == M::eye_linear) glTexGenfv(c, GL_EYE_PLANE, fv(plane));
}
void OsMesaGl::tex_image_2d_level(int level, int width, int height, const float* rgba) {
    make_current();
    glTexImage2D(GL_TEXTURE_2D, level, GL_RGBA8, width, height, 0, GL_RGBA, GL_FLOAT, rgba);
}
void OsMesaGl::front_face(FrontFace f) { make_current(); glFrontFace(f == FrontFace::ccw ? GL_CCW : GL_CW); }
void OsMesaGl::cull_face(Face f) { make_current(); glCullFace(gl_face(f)); }
void OsMesaGl::polygon_mode(Face f, PolygonMode m) {
    make_current();
    glPolygonMode(gl_face(f), m == PolygonMode::point ? GL_POINT : m == PolygonMode::line ? GL_LINE : GL_FILL);
}
void OsMesaGl::shade_model(ShadeModel m) { make_current(); glShadeModel(m == ShadeModel::flat ? GL_FLAT : GL_SMOOTH); }
void OsMesaGl::point_size(float size) { make_current(); glPointSize(size); }
void OsMesaGl::line_width(float width) { make_current(); glLineWidth(width); }

// ---- matrices ----
void OsMesaGl::matrix_mode(MatrixMode m) { make_current(); glMatrixMode(gl_matrix_mode(m)); }
void OsMesaGl::load_identity() { make_current(); glLoadIdentity(); }
void OsMesaGl::load_matrix(const render::Mat4& m) {
    make_current();
    double cm[16];
    to_column_major(m, cm);
    glLoadMatrixd(cm);
}
void OsMesaGl::mult_matrix(const render::Mat4& m) {
    make_current();
    double cm[16];
    to_column_major(m, cm);
    glMultMatrixd(cm);
}
void OsMesaGl::push_matrix() { make_current(); glPushMatrix(); }
void OsMesaGl::pop_matrix() { make_current(); glPopMatrix(); }
void OsMesaGl::translate(double x, double y, double z) { make_current(); glTranslated(x, y, z); }
void OsMesaGl::rotate(double degrees, double x, double y, double z) { make_current(); glRotated(degrees, x, y, z); }
void OsMesaGl::scale(double x, double y, double z) { make_current(); glScaled(x, y, z); }
void OsMesaGl::ortho(double l, double r, double b, double t, double n, double f) { make_current(); glOrtho(l, r, b, t, n, f); }
void OsMesaGl::frustum(double l, double r, double b, double t, double n, double f) {
    make_current();
    glFrustum(l, r, b, t, n, f);
}

// GLU 1.3 §4.2 gluPerspective: the symmetric frustum with top = n·tan(fovy/2), right = top·aspect.
void OsMesaGl::perspective(double fovy_deg, double aspect, double n, double f) {
    const double top = n * std::tan(fovy_deg * std::numbers::pi / 360.0), right = top * aspect;
    frustum(-right, right, -top, top, n, f);
}

// GLU 1.3 §4.2 gluLookAt: F = centre − eye, s = F̂ × ÛP normalized, u = s × F̂; the rotation with
// rows s, u, −F̂ times a translation by −eye, multiplied onto the current matrix.
void OsMesaGl::look_at(const render::Vec3& eye, const render::Vec3& center, const render::Vec3& up) {
    const render::Vec3 f = render::normalize(center - eye);
    const render::Vec3 s = render::normalize(render::cross(f, render::normalize(up)));
    const render::Vec3 u = render::cross(s, f);
    render::Mat4 m;
    const render::Vec3 rows[3] = {s, u, -f};
    for (int r = 0; r < 3; ++r) {
        m(r, 0) = rows[r].x;
        m(r, 1) = rows[r].y;
        m(r, 2) = rows[r].z;
        m(r, 3) = -render::dot(rows[r], eye);
    }
    mult_matrix(m);
}

render::Mat4 OsMesaGl::matrix(MatrixMode mode) const {
    make_current();
    const GLenum which = mode == MatrixMode::modelview    ? GL_MODELVIEW_MATRIX
                         : mode == MatrixMode::projection ? GL_PROJECTION_MATRIX
                                                          : GL_TEXTURE_MATRIX;
    double cm[16];
    glGetDoublev(which, cm);
    render::Mat4 m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m(r, c) = cm[c * 4 + r];
    return m;
}

// ---- lighting (§2.14.2) ----
void OsMesaGl::light_ambient(int i, Vec4f c) { make_current(); glLightfv(gl_light(i), GL_AMBIENT, fv(c)); }
void OsMesaGl::light_diffuse(int i, Vec4f c) { make_current(); glLightfv(gl_light(i), GL_DIFFUSE, fv(c)); }
void OsMesaGl::light_specular(int i, Vec4f c) { make_current(); glLightfv(gl_light(i), GL_SPECULAR, fv(c)); }
void OsMesaGl::light_position(int i, Vec4f p) { make_current(); glLightfv(gl_light(i), GL_POSITION, fv(p)); }
void OsMesaGl::light_spot(int i, Vec3f direction, float exponent, float cutoff_deg) {
    make_current();
    glLightfv(gl_light(i), GL_SPOT_DIRECTION, &direction.x);
    glLightf(gl_light(i), GL_SPOT_EXPONENT, exponent);
    glLightf(gl_light(i), GL_SPOT_CUTOFF, cutoff_deg);
}
void OsMesaGl::light_attenuation(int i, float constant, float linear, float quadratic) {
    make_current();
    glLightf(gl_light(i), GL_CONSTANT_ATTENUATION, constant);
    glLightf(gl_light(i), GL_LINEAR_ATTENUATION, linear);
    glLightf(gl_light(i), GL_QUADRATIC_ATTENUATION, quadratic);
}
void OsMesaGl::material_ambient(Face f, Vec4f c) { make_current(); glMaterialfv(gl_face(f), GL_AMBIENT, fv(c)); }
void OsMesaGl::material_diffuse(Face f, Vec4f c) { make_current(); glMaterialfv(gl_face(f), GL_DIFFUSE, fv(c)); }
void OsMesaGl::material_specular(Face f, Vec4f c) { make_current(); glMaterialfv(gl_face(f), GL_SPECULAR, fv(c)); }
void OsMesaGl::material_emission(Face f, Vec4f c) { make_current(); glMaterialfv(gl_face(f), GL_EMISSION, fv(c)); }
void OsMesaGl::material_shininess(Face f, float s) { make_current(); glMaterialf(gl_face(f), GL_SHININESS, s); }
void OsMesaGl::light_model_ambient(Vec4f c) { make_current(); glLightModelfv(GL_LIGHT_MODEL_AMBIENT, fv(c)); }
void OsMesaGl::light_model_local_viewer(bool on) { make_current(); glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, on); }
void OsMesaGl::light_model_two_side(bool on) { make_current(); glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, on); }
void OsMesaGl::color_material(Face f, ColorMaterialMode m) { make_current(); glColorMaterial(gl_face(f), gl_color_material(m)); }
void OsMesaGl::light_model_separate_specular(bool on) {
    make_current();
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, on ? GL_SEPARATE_SPECULAR_COLOR : GL_SINGLE_COLOR);
}

// ---- immediate mode ----
void OsMesaGl::begin(Primitive p) { make_current(); glBegin(gl_primitive(p)); }
void OsMesaGl::end() { glEnd(); }
// vertex() between begin() and end() needs no make_current: begin() made the context current.
void OsMesaGl::vertex(float x, float y, float z, float w) { glVertex4f(x, y, z, w); }
void OsMesaGl::normal(float x, float y, float z) { make_current(); glNormal3f(x, y, z); }
void OsMesaGl::color(float r, float g, float b, float a) { make_current(); glColor4f(r, g, b, a); }
void OsMesaGl::texcoord(float s, float t, float r, float q) { make_current(); glTexCoord4f(s, t, r, q); }

// ---- vertex arrays (§2.8); a null pointer disables the array, as in raster::Context ----
namespace {
void client_array(GLenum array, bool on) {
    if (on) {
        glEnableClientState(array);
    } else {
        glDisableClientState(array);
    }
}
}  // namespace
void OsMesaGl::vertex_pointer(int size, const float* data, int stride_floats) {
    make_current();
    client_array(GL_VERTEX_ARRAY, data != nullptr);
    glVertexPointer(size, GL_FLOAT, stride_floats * GLsizei(sizeof(float)), data);
}
void OsMesaGl::normal_pointer(const float* data, int stride_floats) {
    make_current();
    client_array(GL_NORMAL_ARRAY, data != nullptr);
    glNormalPointer(GL_FLOAT, stride_floats * GLsizei(sizeof(float)), data);
}
void OsMesaGl::color_pointer(int size, const float* data, int stride_floats) {
    make_current();
    client_array(GL_COLOR_ARRAY, data != nullptr);
    glColorPointer(size, GL_FLOAT, stride_floats * GLsizei(sizeof(float)), data);
}
void OsMesaGl::texcoord_pointer(int size, const float* data, int stride_floats) {
    make_current();
    client_array(GL_TEXTURE_COORD_ARRAY, data != nullptr);
    glTexCoordPointer(size, GL_FLOAT, stride_floats * GLsizei(sizeof(float)), data);
}
void OsMesaGl::disable_arrays() {
    make_current();
    for (GLenum a : {GL_VERTEX_ARRAY, GL_NORMAL_ARRAY, GL_COLOR_ARRAY, GL_TEXTURE_COORD_ARRAY})
        glDisableClientState(a);
}
void OsMesaGl::draw_arrays(Primitive p, int first, int count) { make_current(); glDrawArrays(gl_primitive(p), first, count); }
void OsMesaGl::draw_elements(Primitive p, int count, const std::uint32_t* indices) {
    make_current();
    glDrawElements(gl_primitive(p), count, GL_UNSIGNED_INT, indices);
}

// ---- display lists (§5.4) ----
unsigned OsMesaGl::gen_lists(int n) { make_current(); return glGenLists(n); }
void OsMesaGl::new_list(unsigned list, bool execute) { make_current(); glNewList(list, execute ? GL_COMPILE_AND_EXECUTE : GL_COMPILE); }
void OsMesaGl::end_list() { make_current(); glEndList(); }
void OsMesaGl::call_list(unsigned list) { make_current(); glCallList(list); }
void OsMesaGl::delete_lists(unsigned list, int n) { make_current(); glDeleteLists(list, n); }
bool OsMesaGl::is_list(unsigned list) const { make_current(); return glIsList(list) == GL_TRUE; }

// ---- frame ----
void OsMesaGl::finish() { make_current(); glFinish(); }

void OsMesaGl::swap() {
    impl_->front = read_back_rgba();
}

Image OsMesaGl::read_back_rgba() {
    make_current();
    auto image = Image::create(impl_->width, impl_->height, 4, SampleType::float32, ColorSpace::linear_srgb);
    if (!image) return {};
    std::vector<std::byte> bottom_up(image->size_bytes());
    glReadPixels(0, 0, impl_->width, impl_->height, GL_RGBA, GL_FLOAT, bottom_up.data());
    flip_rows(bottom_up.data(), image->data(), impl_->height, std::size_t(image->stride_bytes()));
    return std::move(*image);
}

Image OsMesaGl::read_front_rgba() {
    if (!impl_->front.empty()) return impl_->front.clone();
    auto image = Image::create(impl_->width, impl_->height, 4, SampleType::float32, ColorSpace::linear_srgb);
    return image ? std::move(*image) : Image{};
}

std::vector<float> OsMesaGl::read_depth() {
    make_current();
    const std::size_t n = std::size_t(impl_->width) * impl_->height;
    std::vector<float> bottom_up(n), depth(n);
    glReadPixels(0, 0, impl_->width, impl_->height, GL_DEPTH_COMPONENT, GL_FLOAT, bottom_up.data());
    flip_rows(reinterpret_cast<const std::byte*>(bottom_up.data()), reinterpret_cast<std::byte*>(depth.data()),
              impl_->height, impl_->width * sizeof(float));
    return depth;
}

std::vector<std::uint8_t> OsMesaGl::read_stencil() {
    make_current();
    const std::size_t n = std::size_t(impl_->width) * impl_->height;
    std::vector<std::uint8_t> bottom_up(n), stencil(n);
    glReadPixels(0, 0, impl_->width, impl_->height, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, bottom_up.data());
    flip_rows(reinterpret_cast<const std::byte*>(bottom_up.data()), reinterpret_cast<std::byte*>(stencil.data()),
              impl_->height, std::size_t(impl_->width));
    return stencil;
}

void OsMesaGl::begin_sample_count() { make_current(); glBeginQuery(GL_SAMPLES_PASSED, impl_->query); }

std::uint64_t OsMesaGl::end_sample_count() {
    make_current();
    glEndQuery(GL_SAMPLES_PASSED);
    GLuint samples = 0;
    glGetQueryObjectuiv(impl_->query, GL_QUERY_RESULT, &samples);
    return samples;
}

}  // namespace imgtool::bench
