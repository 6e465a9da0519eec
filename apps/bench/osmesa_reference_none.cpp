// Build without OSMesa (see osmesa_reference.hpp): the same class, create() says that OSMesa is
// not installed, so no object exists and the other members, no-ops, are never reached. CMake
// compiles this file instead of osmesa_reference.cpp when pkg-config finds no osmesa.
#include "apps/bench/osmesa_reference.hpp"

namespace imgtool::bench {

namespace raster = render::raster;

struct OsMesaGl::Impl {};
bool OsMesaGl::available() { return false; }
bool OsMesaGl::set_threads(int) { return false; }
int OsMesaGl::threads() { return 0; }
OsMesaGl::OsMesaGl() = default;
OsMesaGl::~OsMesaGl() = default;
Result<std::unique_ptr<OsMesaGl>> OsMesaGl::create(int, int, const OsMesaOptions&) {
    return make_error(ErrorKind::invalid_argument,
                      "OSMesa not installed (imgtool was built without it; Debian: libosmesa6-dev)");
}
void OsMesaGl::make_current() const {}
int OsMesaGl::width() const { return 0; }
int OsMesaGl::height() const { return 0; }
std::string OsMesaGl::renderer() const { return "OSMesa not installed"; }
raster::GlError OsMesaGl::get_error() { return GlError::no_error; }
void OsMesaGl::enable(Capability) {}
void OsMesaGl::disable(Capability) {}
bool OsMesaGl::is_enabled(Capability) const { return false; }
void OsMesaGl::enable_light(int) {}
void OsMesaGl::disable_light(int) {}
void OsMesaGl::viewport(int, int, int, int) {}
void OsMesaGl::depth_range(double, double) {}
void OsMesaGl::clear_color(float, float, float, float) {}
void OsMesaGl::clear_depth(double) {}
void OsMesaGl::clear_stencil(int) {}
void OsMesaGl::clear(unsigned) {}
void OsMesaGl::depth_func(CompareFunc) {}
void OsMesaGl::depth_mask(bool) {}
void OsMesaGl::color_mask(bool, bool, bool, bool) {}
unsigned OsMesaGl::gen_texture() { return 0; }
void OsMesaGl::bind_texture(unsigned) {}
void OsMesaGl::tex_image_2d(int, int, const float*) {}
void OsMesaGl::tex_filter(render::MinFilter, render::MagFilter) {}
void OsMesaGl::tex_wrap(render::TextureWrap, render::TextureWrap) {}
void OsMesaGl::tex_env(render::raster::TexEnvMode) {}
void OsMesaGl::tex_env_color(Vec4f) {}
void OsMesaGl::tex_gen(int, render::raster::TexGenMode, Vec4f) {}
void OsMesaGl::tex_image_2d_level(int, int, int, const float*) {}
void OsMesaGl::scissor(int, int, int, int) {}
void OsMesaGl::alpha_func(CompareFunc, float) {}
void OsMesaGl::stencil_func(CompareFunc, int, unsigned) {}
void OsMesaGl::stencil_op(StencilOp, StencilOp, StencilOp) {}
void OsMesaGl::stencil_mask(unsigned) {}
void OsMesaGl::blend_func(BlendFactor, BlendFactor) {}
void OsMesaGl::blend_color(float, float, float, float) {}
void OsMesaGl::front_face(FrontFace) {}
void OsMesaGl::cull_face(Face) {}
void OsMesaGl::polygon_mode(Face, PolygonMode) {}
void OsMesaGl::shade_model(ShadeModel) {}
void OsMesaGl::point_size(float) {}
void OsMesaGl::line_width(float) {}
void OsMesaGl::matrix_mode(MatrixMode) {}
void OsMesaGl::load_identity() {}
void OsMesaGl::load_matrix(const render::Mat4&) {}
void OsMesaGl::mult_matrix(const render::Mat4&) {}
void OsMesaGl::push_matrix() {}
void OsMesaGl::pop_matrix() {}
void OsMesaGl::translate(double, double, double) {}
void OsMesaGl::rotate(double, double, double, double) {}
void OsMesaGl::scale(double, double, double) {}
void OsMesaGl::ortho(double, double, double, double, double, double) {}
void OsMesaGl::frustum(double, double, double, double, double, double) {}
void OsMesaGl::perspective(double, double, double, double) {}
void OsMesaGl::look_at(const render::Vec3&, const render::Vec3&, const render::Vec3&) {}
render::Mat4 OsMesaGl::matrix(MatrixMode) const { return {}; }
void OsMesaGl::light_ambient(int, Vec4f) {}
void OsMesaGl::light_diffuse(int, Vec4f) {}
void OsMesaGl::light_specular(int, Vec4f) {}
void OsMesaGl::light_position(int, Vec4f) {}
void OsMesaGl::light_spot(int, Vec3f, float, float) {}
void OsMesaGl::light_attenuation(int, float, float, float) {}
void OsMesaGl::material_ambient(Face, Vec4f) {}
void OsMesaGl::material_diffuse(Face, Vec4f) {}
void OsMesaGl::material_specular(Face, Vec4f) {}
void OsMesaGl::material_emission(Face, Vec4f) {}
void OsMesaGl::material_shininess(Face, float) {}
void OsMesaGl::light_model_ambient(Vec4f) {}
void OsMesaGl::light_model_local_viewer(bool) {}
void OsMesaGl::light_model_two_side(bool) {}
void OsMesaGl::color_material(Face, ColorMaterialMode) {}
void OsMesaGl::light_model_separate_specular(bool) {}
void OsMesaGl::begin(Primitive) {}
void OsMesaGl::end() {}
void OsMesaGl::vertex(float, float, float, float) {}
void OsMesaGl::normal(float, float, float) {}
void OsMesaGl::color(float, float, float, float) {}
void OsMesaGl::texcoord(float, float, float, float) {}
void OsMesaGl::vertex_pointer(int, const float*, int) {}
void OsMesaGl::normal_pointer(const float*, int) {}
void OsMesaGl::color_pointer(int, const float*, int) {}
void OsMesaGl::texcoord_pointer(int, const float*, int) {}
void OsMesaGl::disable_arrays() {}
void OsMesaGl::draw_arrays(Primitive, int, int) {}
void OsMesaGl::draw_elements(Primitive, int, const std::uint32_t*) {}
unsigned OsMesaGl::gen_lists(int) { return 0; }
void OsMesaGl::new_list(unsigned, bool) {}
void OsMesaGl::end_list() {}
void OsMesaGl::call_list(unsigned) {}
void OsMesaGl::delete_lists(unsigned, int) {}
bool OsMesaGl::is_list(unsigned) const { return false; }
void OsMesaGl::finish() {}
void OsMesaGl::swap() {}
Image OsMesaGl::read_back_rgba() { return {}; }
Image OsMesaGl::read_front_rgba() { return {}; }
std::vector<float> OsMesaGl::read_depth() { return {}; }
std::vector<std::uint8_t> OsMesaGl::read_stencil() { return {}; }
void OsMesaGl::begin_sample_count() {}
std::uint64_t OsMesaGl::end_sample_count() { return 0; }

}  // namespace imgtool::bench
