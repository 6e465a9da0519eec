// The GL-like API (context.hpp): state, matrix stacks, immediate mode, vertex arrays, display
// lists, and the frame (finish, swap, read). Draws become batches (geometry.cpp) that finish()
// rasterizes tile by tile (rasterizer.cpp).
#include "render/raster/context.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "color/core/parallel.hpp"
#include "render/raster/detail/pipeline.hpp"
#include "render/raster/framebuffer.hpp"
#include "render/raster/transform.hpp"

namespace imgtool::render::raster {

using detail::AttribSource;
using detail::DrawInput;

namespace {
using Command = std::function<void(Context&)>;

// Vertex data a display list owns: the arrays a recorded draw dereferenced (§5.4: client
// state is read when the list is compiled, not when it is executed).
struct OwnedDraw {
    Primitive mode;
    std::vector<float> pos, nrm, col, tex;
    int pos_size = 4, col_size = 4, tex_size = 4;
    std::vector<std::uint32_t> indices;
    int count = 0;
    Vec3f cur_normal;
    Vec4f cur_color, cur_tex;
};
}  // namespace

struct Context::Impl {
    Framebuffer fb;
    ContextOptions opt;
    int threads = 1;
    detail::TileGrid grid;
    GlError error = GlError::no_error;
    bool caps[int(Capability::count)] = {};
    MatrixMode mode = MatrixMode::modelview;
    MatrixStack modelview{32}, projection{4}, texture{4};
    int viewport[4] = {0, 0, 0, 0};
    double depth_near = 0, depth_far = 1;
    float clear_rgba[4] = {0, 0, 0, 0};
    float clear_accum_rgba[4] = {0, 0, 0, 0};
    float clear_z = 1;
    int clear_s = 0;
    CompareFunc depth_func = CompareFunc::less;
    bool depth_write = true;
    bool color_write[4] = {true, true, true, true};
    int scissor_box[4] = {0, 0, 0, 0};
    CompareFunc alpha_func = CompareFunc::always;
    float alpha_ref = 0;
    CompareFunc stencil_func = CompareFunc::always;
    std::uint8_t stencil_ref = 0, stencil_value_mask = 0xff, stencil_write_mask = 0xff;
    StencilOp stencil_ops[3] = {StencilOp::keep, StencilOp::keep, StencilOp::keep};
    BlendFactor blend_src = BlendFactor::one, blend_dst = BlendFactor::zero;
    float blend_rgba[4] = {0, 0, 0, 0};
    FrontFace front = FrontFace::ccw;
    Face cull = Face::back;
    PolygonMode pm_front = PolygonMode::fill, pm_back = PolygonMode::fill;
    Shading shading = Shading::gouraud;
    float point_size = 1, line_width = 1;
    LightingState ls;
    // immediate mode
    bool in_begin = false;
    Primitive prim = Primitive::points;
    std::vector<float> ipos, inrm, icol, itex;
    Vec3f cur_normal{0, 0, 1};
    Vec4f cur_color{1, 1, 1, 1};
    Vec4f cur_tex{0, 0, 0, 1};
    // client arrays
    AttribSource apos, anrm, acol, atex;
    // display lists
    std::map<unsigned, std::vector<Command>> lists;
    unsigned next_list = 1;
    unsigned compiling = 0;
    bool compile_execute = false;
    std::vector<Command> current;
    int replaying = 0;
    // extensions
    Mat4 object_to_world;
    FragmentTexture fragment_texture;
    std::map<unsigned, TextureObject> textures{{0u, TextureObject{}}};
    unsigned bound_texture = 0, next_texture = 1;
    TexEnvMode tex_env = TexEnvMode::modulate;
    Vec4f tex_env_color{0, 0, 0, 0};
    TexGen texgen[2];
    std::vector<FeedbackPrimitive>* feedback = nullptr;
    // deferred work
    std::vector<detail::Batch> batches;  // batches[0, used) are pending; the rest keep memory
    std::size_t used = 0;
    detail::GeometryScratch scratch;
    RasterStats stats;

    Impl(int w, int h, const ContextOptions& o) : fb(w, h, o.samples), opt(o) {
        threads = resolve_threads(o.threads);
        grid.tile = std::clamp(o.tile, 8, 1024);
        grid.tiles_x = (w + grid.tile - 1) / grid.tile;
        grid.tiles_y = (h + grid.tile - 1) / grid.tile;
        viewport[2] = w;
        viewport[3] = h;
        scissor_box[2] = w;
        scissor_box[3] = h;
    }
    void set_error(GlError e) {
        if (error == GlError::no_error) error = e;
    }
    // Records `cmd` into the list being compiled; true when the caller must not execute it
    // (COMPILE mode). Replayed commands are not recorded again.
    bool record(Command cmd) {
        if (compiling == 0 || replaying > 0) return false;
        current.push_back(std::move(cmd));
        return !compile_execute;
    }
    // §2.6.3: most commands are errors between begin and end.
    bool outside_begin() {
        if (in_begin) set_error(GlError::invalid_operation);
        return !in_begin;
    }
    MatrixStack& stack() {
        return mode == MatrixMode::modelview ? modelview : mode == MatrixMode::projection ? projection : texture;
    }
    bool valid_light(int i) {
        if (i < 0 || i >= kMaxLights) {
            set_error(GlError::invalid_enum);
            return false;
        }
        return true;
    }
    void submit(const DrawInput& in);
    void draw_owned(const OwnedDraw& d);
    void draw_client_arrays(Primitive p, int first, int count, const std::uint32_t* indices);
};

void Context::Impl::submit(const DrawInput& in) {
    detail::GeometryState gs;
    gs.modelview = modelview.top();
    gs.projection = projection.top();
    gs.texture = texture.top();
    gs.object_to_world = object_to_world;
    std::copy(viewport, viewport + 4, gs.viewport);
    gs.depth_near = depth_near;
    gs.depth_far = depth_far;
    gs.cull = caps[int(Capability::cull_face)];
    gs.cull_face = cull;
    gs.front_face = front;
    gs.mode_front = pm_front;
    gs.mode_back = pm_back;
    gs.normalize = caps[int(Capability::normalize)];
    gs.rescale_normal = caps[int(Capability::rescale_normal)];
    gs.line_width = line_width;
    detail::FragmentState& fs = gs.fragment;
    fs.depth_test = caps[int(Capability::depth_test)];
    fs.depth_func = depth_func;
    fs.depth_write = depth_write;
    std::copy(color_write, color_write + 4, fs.color_write);
    fs.scissor = caps[int(Capability::scissor_test)];
    std::copy(scissor_box, scissor_box + 4, fs.scissor_box);
    fs.alpha_test = caps[int(Capability::alpha_test)];
    fs.alpha_func = alpha_func;
    fs.alpha_ref = alpha_ref;
    fs.stencil_test = caps[int(Capability::stencil_test)];
    fs.stencil_func = stencil_func;
    fs.stencil_ref = stencil_ref;
    fs.stencil_value_mask = stencil_value_mask;
    fs.stencil_write_mask = stencil_write_mask;
    fs.stencil_fail = stencil_ops[0];
    fs.depth_fail = stencil_ops[1];
    fs.depth_pass = stencil_ops[2];
    fs.blend = caps[int(Capability::blend)];
    fs.blend_src = blend_src;
    fs.blend_dst = blend_dst;
    std::copy(blend_rgba, blend_rgba + 4, fs.blend_color);
    fs.lighting = caps[int(Capability::lighting)];
    fs.shading = shading;
    fs.separate_specular = ls.separate_specular;
    fs.clamp = !(fs.lighting && ls.specular_model == SpecularModel::course);
    fs.texture = fragment_texture;
    {
        const TextureObject& to = textures[bound_texture];
        if (caps[int(Capability::texture_2d)] && to.texture && to.texture->levels) {
            fs.tex.texture = to.texture;
            fs.tex.sampler = to.sampler;
            fs.tex.env = tex_env;
            fs.tex.env_color = tex_env_color;
            fs.tex_view = detail::make_sampler_view(*to.texture, to.sampler);
        }
    }
    for (int k = 0; k < 2; ++k) {
        gs.texgen[k] = texgen[k];
        gs.texgen[k].enabled = caps[int(k == 0 ? Capability::texture_gen_s : Capability::texture_gen_t)];
    }
    fs.point_size = point_size;
    fs.line_width = line_width;
    gs.lighting = ls;
    gs.lighting.color_material = caps[int(Capability::color_material)];
    gs.tile = grid.tile;
    gs.tiles_x = grid.tiles_x;
    gs.tiles_y = grid.tiles_y;
    gs.threads = threads;
    gs.simd = opt.simd;
    gs.feedback = feedback != nullptr;
    if (used == batches.size()) batches.emplace_back();
    detail::Batch& b = batches[used];
    b.is_clear = false;
    detail::build_batch(in, gs, b, scratch, stats);
    if (feedback) {
        for (const detail::Chunk& c : b.chunks) feedback->insert(feedback->end(), c.feedback.begin(), c.feedback.end());
        return;
    }
    bool any = false;
    for (const detail::Chunk& c : b.chunks) any = any || !c.prims.empty();
    if (any) ++used;
}

void Context::Impl::draw_owned(const OwnedDraw& d) {
    DrawInput in;
    in.mode = d.mode;
    in.count = d.count;
    in.indices = d.indices.empty() ? nullptr : d.indices.data();
    in.position = {d.pos.data(), d.pos_size, d.pos_size};
    if (!d.nrm.empty()) in.normal = {d.nrm.data(), 3, 3};
    if (!d.col.empty()) in.color = {d.col.data(), d.col_size, d.col_size};
    if (!d.tex.empty()) in.texcoord = {d.tex.data(), d.tex_size, d.tex_size};
    in.current_normal = d.cur_normal;
    in.current_color = d.cur_color;
    in.current_texcoord = d.cur_tex;
    submit(in);
}

Context::Context(int width, int height, const ContextOptions& options)
    : impl_(std::make_unique<Impl>(width, height, options)) {}
Context::~Context() = default;

int Context::width() const { return impl_->fb.width(); }
int Context::height() const { return impl_->fb.height(); }
GlError Context::get_error() {
    const GlError e = impl_->error;
    impl_->error = GlError::no_error;
    return e;
}

// ---------------------------------------------------------------- state
void Context::enable(Capability c) {
    if (impl_->record([=](Context& g) { g.enable(c); })) return;
    if (!impl_->outside_begin()) return;
    if (c >= Capability::count) return impl_->set_error(GlError::invalid_enum);
    impl_->caps[int(c)] = true;
}
void Context::disable(Capability c) {
    if (impl_->record([=](Context& g) { g.disable(c); })) return;
    if (!impl_->outside_begin()) return;
    if (c >= Capability::count) return impl_->set_error(GlError::invalid_enum);
    impl_->caps[int(c)] = false;
}
bool Context::is_enabled(Capability c) const { return c < Capability::count && impl_->caps[int(c)]; }
void Context::enable_light(int i) {
    if (impl_->record([=](Context& g) { g.enable_light(i); })) return;
    if (!impl_->outside_begin() || !impl_->valid_light(i)) return;
    impl_->ls.enabled[i] = true;
}
void Context::disable_light(int i) {
    if (impl_->record([=](Context& g) { g.disable_light(i); })) return;
    if (!impl_->outside_begin() || !impl_->valid_light(i)) return;
    impl_->ls.enabled[i] = false;
}
void Context::viewport(int x, int y, int w, int h) {
    if (impl_->record([=](Context& g) { g.viewport(x, y, w, h); })) return;
    if (!impl_->outside_begin()) return;
    if (w < 0 || h < 0) return impl_->set_error(GlError::invalid_value);
    // Implementation limit (GL's MAX_VIEWPORT_DIMS): 16384, clamped like GL does.
    impl_->viewport[0] = std::clamp(x, -32768, 32767);
    impl_->viewport[1] = std::clamp(y, -32768, 32767);
    impl_->viewport[2] = std::min(w, 16384);
    impl_->viewport[3] = std::min(h, 16384);
}
void Context::depth_range(double n, double f) {
    if (impl_->record([=](Context& g) { g.depth_range(n, f); })) return;
    if (!impl_->outside_begin()) return;
    impl_->depth_near = std::clamp(n, 0.0, 1.0);
    impl_->depth_far = std::clamp(f, 0.0, 1.0);
}
void Context::clear_color(float r, float g, float b, float a) {
    if (impl_->record([=](Context& c) { c.clear_color(r, g, b, a); })) return;
    if (!impl_->outside_begin()) return;
    const float v[4] = {r, g, b, a};
    std::copy(v, v + 4, impl_->clear_rgba);
}
void Context::clear_depth(double d) {
    if (impl_->record([=](Context& c) { c.clear_depth(d); })) return;
    if (!impl_->outside_begin()) return;
    impl_->clear_z = float(std::clamp(d, 0.0, 1.0));
}
void Context::clear_stencil(int s) {
    if (impl_->record([=](Context& c) { c.clear_stencil(s); })) return;
    if (!impl_->outside_begin()) return;
    impl_->clear_s = s & 0xff;
}
void Context::clear(unsigned mask) {
    if (impl_->record([=](Context& c) { c.clear(mask); })) return;
    if (!impl_->outside_begin()) return;
    if (mask & ~15u) return impl_->set_error(GlError::invalid_value);
    Impl& s = *impl_;
    // §4.2.3: clear honours the scissor box and the colour, depth and stencil write masks.
    int x0 = 0, y0 = 0, x1 = s.fb.width(), y1 = s.fb.height();
    if (s.caps[int(Capability::scissor_test)]) {
        x0 = std::clamp(s.scissor_box[0], 0, x1);
        y0 = std::clamp(s.scissor_box[1], 0, y1);
        x1 = std::clamp(s.scissor_box[0] + s.scissor_box[2], x0, x1);
        y1 = std::clamp(s.scissor_box[1] + s.scissor_box[3], y0, y1);
    }
    if (y1 <= y0 || x1 <= x0) return;
    if (mask & (color_buffer_bit | depth_buffer_bit | stencil_buffer_bit)) {
        // Deferred into the batch stream: the tile pass clears tile by tile, in order with the draws.
        if (s.used == s.batches.size()) s.batches.emplace_back();
        detail::Batch& b = s.batches[s.used++];
        b.is_clear = true;
        for (detail::Chunk& c : b.chunks) c.prims.clear();
        detail::ClearCommand& c = b.clear;
        c = {x0, y0, x1, y1, mask & 7u, {}, {}, s.clear_z, s.depth_write, std::uint8_t(s.clear_s),
             s.stencil_write_mask};
        std::copy(s.clear_rgba, s.clear_rgba + 4, c.rgba);
        std::copy(s.color_write, s.color_write + 4, c.color_mask);
    }
    if (mask & accum_buffer_bit) {
        finish();  // the accumulation buffer is not tiled: earlier work comes first
        float* acc = s.fb.accum();
        for (int y = y0; y < y1; ++y)
            for (std::size_t i = s.fb.index(x0, y); i < s.fb.index(x1 - 1, y, s.fb.samples() - 1) + 1; ++i)
                std::copy(s.clear_accum_rgba, s.clear_accum_rgba + 4, acc + 4 * i);
    }
}
void Context::clear_accum(float r, float g, float b, float a) {
    if (impl_->record([=](Context& c) { c.clear_accum(r, g, b, a); })) return;
    if (!impl_->outside_begin()) return;
    const float v[4] = {r, g, b, a};
    std::copy(v, v + 4, impl_->clear_accum_rgba);
}
void Context::accum(AccumOp op, float value) {
    if (impl_->record([=](Context& c) { c.accum(op, value); })) return;
    if (!impl_->outside_begin()) return;
    if (op > AccumOp::add) return impl_->set_error(GlError::invalid_enum);
    finish();
    Impl& s = *impl_;
    float* acc = s.fb.accum();
    float* col = s.fb.color(s.fb.back());
    const std::size_t n = std::size_t(s.fb.width()) * s.fb.height() * s.fb.samples() * 4;
    const bool clamp = !(s.caps[int(Capability::lighting)] && s.ls.specular_model == SpecularModel::course);
    const int bands = std::max(1, s.threads);
    detail::parallel_for(bands, s.threads, [&](int band, int) {
        const std::size_t a = n / 4 * std::size_t(band) / bands * 4, b = n / 4 * std::size_t(band + 1) / bands * 4;
        switch (op) {
            case AccumOp::accum: for (std::size_t i = a; i < b; ++i) acc[i] += value * col[i]; break;
            case AccumOp::load: for (std::size_t i = a; i < b; ++i) acc[i] = value * col[i]; break;
            case AccumOp::mult: for (std::size_t i = a; i < b; ++i) acc[i] *= value; break;
            case AccumOp::add: for (std::size_t i = a; i < b; ++i) acc[i] += value; break;
            case AccumOp::ret:
                for (std::size_t i = a; i < b; ++i) {
                    if (!s.color_write[i % 4]) continue;
                    const float v = value * acc[i];
                    col[i] = clamp ? std::clamp(v, 0.0f, 1.0f) : v;
                }
                break;
        }
    });
}
void Context::depth_func(CompareFunc f) {
    if (impl_->record([=](Context& c) { c.depth_func(f); })) return;
    if (!impl_->outside_begin()) return;
    if (f > CompareFunc::always) return impl_->set_error(GlError::invalid_enum);
    impl_->depth_func = f;
}
void Context::depth_mask(bool write) {
    if (impl_->record([=](Context& c) { c.depth_mask(write); })) return;
    if (!impl_->outside_begin()) return;
    impl_->depth_write = write;
}
void Context::color_mask(bool r, bool g, bool b, bool a) {
    if (impl_->record([=](Context& c) { c.color_mask(r, g, b, a); })) return;
    if (!impl_->outside_begin()) return;
    const bool m[4] = {r, g, b, a};
    std::copy(m, m + 4, impl_->color_write);
}
void Context::scissor(int x, int y, int w, int h) {
    if (impl_->record([=](Context& c) { c.scissor(x, y, w, h); })) return;
    if (!impl_->outside_begin()) return;
    if (w < 0 || h < 0) return impl_->set_error(GlError::invalid_value);
    const int b[4] = {x, y, w, h};
    std::copy(b, b + 4, impl_->scissor_box);
}
void Context::alpha_func(CompareFunc f, float ref) {
    if (impl_->record([=](Context& c) { c.alpha_func(f, ref); })) return;
    if (!impl_->outside_begin()) return;
    if (f > CompareFunc::always) return impl_->set_error(GlError::invalid_enum);
    impl_->alpha_func = f;
    impl_->alpha_ref = std::clamp(ref, 0.0f, 1.0f);
}
void Context::stencil_func(CompareFunc f, int ref, unsigned mask) {
    if (impl_->record([=](Context& c) { c.stencil_func(f, ref, mask); })) return;
    if (!impl_->outside_begin()) return;
    if (f > CompareFunc::always) return impl_->set_error(GlError::invalid_enum);
    impl_->stencil_func = f;
    impl_->stencil_ref = std::uint8_t(std::clamp(ref, 0, 255));  // §4.1.5: clamped to [0, 2^s − 1]
    impl_->stencil_value_mask = std::uint8_t(mask & 0xff);
}
void Context::stencil_op(StencilOp sfail, StencilOp dpfail, StencilOp dppass) {
    if (impl_->record([=](Context& c) { c.stencil_op(sfail, dpfail, dppass); })) return;
    if (!impl_->outside_begin()) return;
    const StencilOp ops[3] = {sfail, dpfail, dppass};
    for (StencilOp o : ops)
        if (o > StencilOp::decr_wrap) return impl_->set_error(GlError::invalid_enum);
    std::copy(ops, ops + 3, impl_->stencil_ops);
}
void Context::stencil_mask(unsigned mask) {
    if (impl_->record([=](Context& c) { c.stencil_mask(mask); })) return;
    if (!impl_->outside_begin()) return;
    impl_->stencil_write_mask = std::uint8_t(mask & 0xff);
}
void Context::blend_func(BlendFactor src, BlendFactor dst) {
    if (impl_->record([=](Context& c) { c.blend_func(src, dst); })) return;
    if (!impl_->outside_begin()) return;
    if (src > BlendFactor::src_alpha_saturate || dst > BlendFactor::one_minus_constant_alpha)
        return impl_->set_error(GlError::invalid_enum);  // SRC_ALPHA_SATURATE is a source factor only
    impl_->blend_src = src;
    impl_->blend_dst = dst;
}
void Context::blend_color(float r, float g, float b, float a) {
    if (impl_->record([=](Context& c) { c.blend_color(r, g, b, a); })) return;
    if (!impl_->outside_begin()) return;
    const float v[4] = {std::clamp(r, 0.0f, 1.0f), std::clamp(g, 0.0f, 1.0f), std::clamp(b, 0.0f, 1.0f),
                        std::clamp(a, 0.0f, 1.0f)};
    std::copy(v, v + 4, impl_->blend_rgba);
}
void Context::front_face(FrontFace f) {
    if (impl_->record([=](Context& c) { c.front_face(f); })) return;
    if (!impl_->outside_begin()) return;
    impl_->front = f;
}
void Context::cull_face(Face f) {
    if (impl_->record([=](Context& c) { c.cull_face(f); })) return;
    if (!impl_->outside_begin()) return;
    impl_->cull = f;
}
void Context::polygon_mode(Face f, PolygonMode m) {
    if (impl_->record([=](Context& c) { c.polygon_mode(f, m); })) return;
    if (!impl_->outside_begin()) return;
    if (f != Face::back) impl_->pm_front = m;
    if (f != Face::front) impl_->pm_back = m;
}
void Context::shade_model(ShadeModel m) {
    if (impl_->record([=](Context& c) { c.shade_model(m); })) return;
    if (!impl_->outside_begin()) return;
    impl_->shading = m == ShadeModel::flat ? Shading::flat : Shading::gouraud;
}
void Context::shading(Shading s) {
    if (impl_->record([=](Context& c) { c.shading(s); })) return;
    if (!impl_->outside_begin()) return;
    impl_->shading = s;
}
void Context::point_size(float size) {
    if (impl_->record([=](Context& c) { c.point_size(size); })) return;
    if (!impl_->outside_begin()) return;
    if (!(size > 0)) return impl_->set_error(GlError::invalid_value);
    impl_->point_size = std::min(size, 64.0f);
}
void Context::line_width(float width) {
    if (impl_->record([=](Context& c) { c.line_width(width); })) return;
    if (!impl_->outside_begin()) return;
    if (!(width > 0)) return impl_->set_error(GlError::invalid_value);
    impl_->line_width = std::min(width, 64.0f);
}

// ---------------------------------------------------------------- matrices
void Context::matrix_mode(MatrixMode m) {
    if (impl_->record([=](Context& c) { c.matrix_mode(m); })) return;
    if (!impl_->outside_begin()) return;
    impl_->mode = m;
}
void Context::load_identity() {
    if (impl_->record([=](Context& c) { c.load_identity(); })) return;
    if (!impl_->outside_begin()) return;
    impl_->stack().load_identity();
}
void Context::load_matrix(const Mat4& m) {
    if (impl_->record([=](Context& c) { c.load_matrix(m); })) return;
    if (!impl_->outside_begin()) return;
    impl_->stack().load(m);
}
void Context::mult_matrix(const Mat4& m) {
    if (impl_->record([=](Context& c) { c.mult_matrix(m); })) return;
    if (!impl_->outside_begin()) return;
    impl_->stack().multiply(m);
}
void Context::push_matrix() {
    if (impl_->record([=](Context& c) { c.push_matrix(); })) return;
    if (!impl_->outside_begin()) return;
    if (const GlError e = impl_->stack().push(); e != GlError::no_error) impl_->set_error(e);
}
void Context::pop_matrix() {
    if (impl_->record([=](Context& c) { c.pop_matrix(); })) return;
    if (!impl_->outside_begin()) return;
    if (const GlError e = impl_->stack().pop(); e != GlError::no_error) impl_->set_error(e);
}
void Context::translate(double x, double y, double z) { mult_matrix(translation_matrix(x, y, z)); }
void Context::rotate(double degrees, double x, double y, double z) {
    mult_matrix(rotation_matrix(degrees, x, y, z));
}
void Context::scale(double x, double y, double z) { mult_matrix(scaling_matrix(x, y, z)); }
void Context::ortho(double l, double r, double b, double t, double n, double f) {
    Mat4 m;
    if (!ortho_matrix(l, r, b, t, n, f, m)) {
        if (impl_->record([=](Context& c) { c.ortho(l, r, b, t, n, f); })) return;
        return impl_->set_error(GlError::invalid_value);
    }
    mult_matrix(m);
}
void Context::frustum(double l, double r, double b, double t, double n, double f) {
    Mat4 m;
    if (!frustum_matrix(l, r, b, t, n, f, m)) {
        if (impl_->record([=](Context& c) { c.frustum(l, r, b, t, n, f); })) return;
        return impl_->set_error(GlError::invalid_value);
    }
    mult_matrix(m);
}
void Context::perspective(double fovy_deg, double aspect, double n, double f) {
    Mat4 m;
    if (!perspective_matrix(fovy_deg, aspect, n, f, m)) {
        if (impl_->record([=](Context& c) { c.perspective(fovy_deg, aspect, n, f); })) return;
        return impl_->set_error(GlError::invalid_value);
    }
    mult_matrix(m);
}
void Context::look_at(const Vec3& eye, const Vec3& center, const Vec3& up) {
    Mat4 m;
    if (!look_at_matrix(eye, center, up, m)) {
        if (impl_->record([=](Context& c) { c.look_at(eye, center, up); })) return;
        return impl_->set_error(GlError::invalid_value);
    }
    mult_matrix(m);
}
const Mat4& Context::matrix(MatrixMode m) const {
    return m == MatrixMode::modelview ? impl_->modelview.top()
           : m == MatrixMode::projection ? impl_->projection.top()
                                         : impl_->texture.top();
}

// ---------------------------------------------------------------- lighting
#define IMGTOOL_LIGHT_SETTER(name, field)                                          \
    void Context::name(int i, Vec4f c) {                                           \
        if (impl_->record([=](Context& g) { g.name(i, c); })) return;              \
        if (!impl_->outside_begin() || !impl_->valid_light(i)) return;             \
        impl_->ls.lights[i].field = c;                                             \
    }
IMGTOOL_LIGHT_SETTER(light_ambient, ambient)
IMGTOOL_LIGHT_SETTER(light_diffuse, diffuse)
IMGTOOL_LIGHT_SETTER(light_specular, specular)
#undef IMGTOOL_LIGHT_SETTER

void Context::light_position(int i, Vec4f p) {
    if (impl_->record([=](Context& g) { g.light_position(i, p); })) return;
    if (!impl_->outside_begin() || !impl_->valid_light(i)) return;
    // §2.14.2: the position is transformed by the modelview matrix when it is specified.
    const Mat4& m = impl_->modelview.top();
    const double v[4] = {p.x, p.y, p.z, p.w};
    double r[4];
    for (int k = 0; k < 4; ++k) r[k] = m(k, 0) * v[0] + m(k, 1) * v[1] + m(k, 2) * v[2] + m(k, 3) * v[3];
    impl_->ls.lights[i].position = {float(r[0]), float(r[1]), float(r[2]), float(r[3])};
}
void Context::light_spot(int i, Vec3f direction, float exponent, float cutoff_deg) {
    if (impl_->record([=](Context& g) { g.light_spot(i, direction, exponent, cutoff_deg); })) return;
    if (!impl_->outside_begin() || !impl_->valid_light(i)) return;
    if (exponent < 0 || exponent > 128 || !((cutoff_deg >= 0 && cutoff_deg <= 90) || cutoff_deg == 180))
        return impl_->set_error(GlError::invalid_value);
    // The spot direction is transformed by the upper-left 3×3 of the modelview matrix.
    const Vec3 d = impl_->modelview.top().vector({direction.x, direction.y, direction.z});
    LightParams& l = impl_->ls.lights[i];
    l.spot_direction = {float(d.x), float(d.y), float(d.z)};
    l.spot_exponent = exponent;
    l.spot_cutoff = cutoff_deg;
}
void Context::light_attenuation(int i, float constant, float linear, float quadratic) {
    if (impl_->record([=](Context& g) { g.light_attenuation(i, constant, linear, quadratic); })) return;
    if (!impl_->outside_begin() || !impl_->valid_light(i)) return;
    if (constant < 0 || linear < 0 || quadratic < 0) return impl_->set_error(GlError::invalid_value);
    LightParams& l = impl_->ls.lights[i];
    l.constant_attenuation = constant;
    l.linear_attenuation = linear;
    l.quadratic_attenuation = quadratic;
}

// Material changes are not allowed between begin and end here (GL allows them per vertex; use
// colour material for per-vertex colours).
#define IMGTOOL_MATERIAL_SETTER(name, field)                                      \
    void Context::name(Face f, Vec4f c) {                                         \
        if (impl_->record([=](Context& g) { g.name(f, c); })) return;             \
        if (!impl_->outside_begin()) return;                                      \
        if (f != Face::back) impl_->ls.front.field = c;                           \
        if (f != Face::front) impl_->ls.back.field = c;                           \
    }
IMGTOOL_MATERIAL_SETTER(material_ambient, ambient)
IMGTOOL_MATERIAL_SETTER(material_diffuse, diffuse)
IMGTOOL_MATERIAL_SETTER(material_specular, specular)
IMGTOOL_MATERIAL_SETTER(material_emission, emission)
#undef IMGTOOL_MATERIAL_SETTER

void Context::material_shininess(Face f, float s) {
    if (impl_->record([=](Context& g) { g.material_shininess(f, s); })) return;
    if (!impl_->outside_begin()) return;
    // GL accepts [0, 128]; larger exponents are accepted for the course model's scenes.
    if (!(s >= 0) || s > 1e6f) return impl_->set_error(GlError::invalid_value);
    if (f != Face::back) impl_->ls.front.shininess = s;
    if (f != Face::front) impl_->ls.back.shininess = s;
}
void Context::light_model_ambient(Vec4f c) {
    if (impl_->record([=](Context& g) { g.light_model_ambient(c); })) return;
    if (!impl_->outside_begin()) return;
    impl_->ls.model_ambient = c;
}
void Context::light_model_local_viewer(bool on) {
    if (impl_->record([=](Context& g) { g.light_model_local_viewer(on); })) return;
    if (!impl_->outside_begin()) return;
    impl_->ls.local_viewer = on;
}
void Context::light_model_two_side(bool on) {
    if (impl_->record([=](Context& g) { g.light_model_two_side(on); })) return;
    if (!impl_->outside_begin()) return;
    impl_->ls.two_side = on;
}
void Context::light_model_separate_specular(bool on) {
    if (impl_->record([=](Context& g) { g.light_model_separate_specular(on); })) return;
    if (!impl_->outside_begin()) return;
    impl_->ls.separate_specular = on;
}
void Context::color_material(Face f, ColorMaterialMode m) {
    if (impl_->record([=](Context& g) { g.color_material(f, m); })) return;
    if (!impl_->outside_begin()) return;
    impl_->ls.color_material_faces = f == Face::front ? 1 : f == Face::back ? 2 : 3;
    impl_->ls.color_material_mode = m;
}
void Context::specular_model(SpecularModel m) {
    if (impl_->record([=](Context& g) { g.specular_model(m); })) return;
    if (!impl_->outside_begin()) return;
    impl_->ls.specular_model = m;
}
const LightingState& Context::lighting() const { return impl_->ls; }

// ---------------------------------------------------------------- immediate mode
void Context::begin(Primitive p) {
    if (impl_->record([=](Context& g) { g.begin(p); })) return;
    if (impl_->in_begin) return impl_->set_error(GlError::invalid_operation);
    if (p > Primitive::polygon) return impl_->set_error(GlError::invalid_enum);
    impl_->in_begin = true;
    impl_->prim = p;
    impl_->ipos.clear();
    impl_->inrm.clear();
    impl_->icol.clear();
    impl_->itex.clear();
}
void Context::end() {
    if (impl_->record([=](Context& g) { g.end(); })) return;
    Impl& s = *impl_;
    if (!s.in_begin) return s.set_error(GlError::invalid_operation);
    s.in_begin = false;
    DrawInput in;
    in.mode = s.prim;
    in.count = int(s.ipos.size() / 4);
    in.position = {s.ipos.data(), 4, 4};
    in.normal = {s.inrm.data(), 3, 3};
    in.color = {s.icol.data(), 4, 4};
    in.texcoord = {s.itex.data(), 4, 4};
    if (in.count > 0) s.submit(in);
}
void Context::vertex(float x, float y, float z, float w) {
    if (impl_->record([=](Context& g) { g.vertex(x, y, z, w); })) return;
    Impl& s = *impl_;
    if (!s.in_begin) return;  // §2.6: a vertex outside begin/end has no effect
    s.ipos.insert(s.ipos.end(), {x, y, z, w});
    s.inrm.insert(s.inrm.end(), {s.cur_normal.x, s.cur_normal.y, s.cur_normal.z});
    s.icol.insert(s.icol.end(), {s.cur_color.x, s.cur_color.y, s.cur_color.z, s.cur_color.w});
    s.itex.insert(s.itex.end(), {s.cur_tex.x, s.cur_tex.y, s.cur_tex.z, s.cur_tex.w});
}
void Context::normal(float x, float y, float z) {
    if (impl_->record([=](Context& g) { g.normal(x, y, z); })) return;
    impl_->cur_normal = {x, y, z};
}
void Context::color(float r, float g, float b, float a) {
    if (impl_->record([=](Context& c) { c.color(r, g, b, a); })) return;
    impl_->cur_color = {r, g, b, a};
}
void Context::texcoord(float s, float t, float r, float q) {
    if (impl_->record([=](Context& g) { g.texcoord(s, t, r, q); })) return;
    impl_->cur_tex = {s, t, r, q};
}

// ---------------------------------------------------------------- vertex arrays
void Context::vertex_pointer(int size, const float* data, int stride_floats) {
    if (size < 2 || size > 4 || stride_floats < 0) return impl_->set_error(GlError::invalid_value);
    impl_->apos = {data, size, stride_floats};
}
void Context::normal_pointer(const float* data, int stride_floats) {
    if (stride_floats < 0) return impl_->set_error(GlError::invalid_value);
    impl_->anrm = {data, 3, stride_floats};
}
void Context::color_pointer(int size, const float* data, int stride_floats) {
    if (size < 3 || size > 4 || stride_floats < 0) return impl_->set_error(GlError::invalid_value);
    impl_->acol = {data, size, stride_floats};
}
void Context::texcoord_pointer(int size, const float* data, int stride_floats) {
    if (size < 1 || size > 4 || stride_floats < 0) return impl_->set_error(GlError::invalid_value);
    impl_->atex = {data, size, stride_floats};
}
void Context::disable_arrays() { impl_->apos = impl_->anrm = impl_->acol = impl_->atex = {}; }

namespace {
// Copies vertex v of an attribute array (padded with the GL defaults) into `out`.
void gather(const AttribSource& a, std::uint32_t v, int size, std::vector<float>& out) {
    const int stride = a.stride ? a.stride : a.size;
    const float* p = a.data + std::size_t(v) * stride;
    for (int k = 0; k < size; ++k) out.push_back(k < a.size ? p[k] : (k == 3 ? 1.0f : 0.0f));
}
}  // namespace

void Context::draw_arrays(Primitive p, int first, int count) {
    if (count < 0 || first < 0) return impl_->set_error(GlError::invalid_value);
    impl_->draw_client_arrays(p, first, count, nullptr);
}

void Context::draw_elements(Primitive p, int count, const std::uint32_t* indices) {
    if (count < 0) return impl_->set_error(GlError::invalid_value);
    if (!indices) return;
    impl_->draw_client_arrays(p, 0, count, indices);
}

// Both array draws: vertex i of the draw is first + i, or indices[i].
void Context::Impl::draw_client_arrays(Primitive p, int first, int count, const std::uint32_t* indices) {
    if (p > Primitive::polygon) return set_error(GlError::invalid_enum);
    if (!apos.data || count == 0) return;  // no vertex array: nothing is drawn
    if (compiling && !replaying) {
        auto d = std::make_shared<OwnedDraw>();
        d->mode = p;
        d->count = count;
        for (int i = 0; i < count; ++i) {
            const std::uint32_t v = indices ? indices[i] : std::uint32_t(first + i);
            gather(apos, v, 4, d->pos);
            if (anrm.data) gather(anrm, v, 3, d->nrm);
            if (acol.data) gather(acol, v, 4, d->col);
            if (atex.data) gather(atex, v, 4, d->tex);
        }
        d->cur_normal = cur_normal;
        d->cur_color = cur_color;
        d->cur_tex = cur_tex;
        if (record([d](Context& g) { g.impl_->draw_owned(*d); })) return;
    }
    if (!outside_begin()) return;
    DrawInput in;
    in.mode = p;
    in.first = first;
    in.count = count;
    in.indices = indices;
    in.position = apos;
    in.normal = anrm;
    in.color = acol;
    in.texcoord = atex;
    in.current_normal = cur_normal;
    in.current_color = cur_color;
    in.current_texcoord = cur_tex;
    submit(in);
}

// ---------------------------------------------------------------- display lists
unsigned Context::gen_lists(int n) {
    if (n < 0) {
        impl_->set_error(GlError::invalid_value);
        return 0;
    }
    if (n == 0) return 0;
    const unsigned first = impl_->next_list;
    impl_->next_list += unsigned(n);
    for (int i = 0; i < n; ++i) impl_->lists[first + unsigned(i)];  // reserve the names
    return first;
}
void Context::new_list(unsigned list, bool execute) {
    Impl& s = *impl_;
    if (list == 0) return s.set_error(GlError::invalid_value);
    if (s.compiling || s.in_begin) return s.set_error(GlError::invalid_operation);
    s.compiling = list;
    s.compile_execute = execute;
    s.current.clear();
}
void Context::end_list() {
    Impl& s = *impl_;
    if (!s.compiling || s.in_begin) return s.set_error(GlError::invalid_operation);
    s.lists[s.compiling] = std::move(s.current);
    s.current.clear();
    s.compiling = 0;
    s.next_list = std::max(s.next_list, s.lists.rbegin()->first + 1);
}
void Context::call_list(unsigned list) {
    Impl& s = *impl_;
    if (s.record([=](Context& g) { g.call_list(list); })) return;
    auto it = s.lists.find(list);
    if (it == s.lists.end()) return;  // §5.4: calling an undefined list does nothing
    // Nesting limit (GL's MAX_LIST_NESTING = 64) also stops a list that calls itself.
    if (s.replaying >= 64) return;
    ++s.replaying;
    const std::vector<Command> cmds = it->second;  // a list may redefine others while running
    for (const Command& c : cmds) c(*this);
    --s.replaying;
}
void Context::delete_lists(unsigned list, int n) {
    if (n < 0) return impl_->set_error(GlError::invalid_value);
    for (int i = 0; i < n; ++i) impl_->lists.erase(list + unsigned(i));
}
bool Context::is_list(unsigned list) const { return impl_->lists.count(list) > 0; }

// ---------------------------------------------------------------- textures
unsigned Context::gen_texture() {
    const unsigned id = impl_->next_texture++;
    impl_->textures[id];
    return id;
}
void Context::bind_texture(unsigned texture) {
    if (impl_->record([=](Context& g) { g.bind_texture(texture); })) return;
    if (!impl_->outside_begin()) return;
    impl_->textures[texture];  // binding an unused name creates the object (§3.8.12)
    impl_->next_texture = std::max(impl_->next_texture, texture + 1);
    impl_->bound_texture = texture;
}
void Context::tex_image_2d(int width, int height, const float* rgba) {
    if (!impl_->outside_begin()) return;
    if (width < 1 || height < 1 || width > 16384 || height > 16384 || !rgba)
        return impl_->set_error(GlError::invalid_value);
    auto t = texture_from_texels(width, height, std::vector<float>(rgba, rgba + std::size_t(width) * height * 4));
    if (!t) return impl_->set_error(GlError::invalid_value);
    tex_image(std::make_shared<const Texture>(std::move(*t)));
}
void Context::tex_image(std::shared_ptr<const Texture> image) {
    if (impl_->record([=](Context& g) { g.tex_image(image); })) return;
    if (!impl_->outside_begin()) return;
    if (!image || image->kind != TextureKind::image || !image->levels) return impl_->set_error(GlError::invalid_value);
    impl_->textures[impl_->bound_texture].texture = std::move(image);
}
void Context::tex_filter(MinFilter min, MagFilter mag) {
    if (impl_->record([=](Context& g) { g.tex_filter(min, mag); })) return;
    if (!impl_->outside_begin()) return;
    SamplerState& s = impl_->textures[impl_->bound_texture].sampler;
    s.min_filter = min;
    s.mag_filter = mag;
}
void Context::tex_wrap(TextureWrap ws, TextureWrap wt) {
    if (impl_->record([=](Context& g) { g.tex_wrap(ws, wt); })) return;
    if (!impl_->outside_begin()) return;
    SamplerState& s = impl_->textures[impl_->bound_texture].sampler;
    s.wrap_s = ws;
    s.wrap_t = wt;
}
void Context::tex_anisotropy(int n) {
    if (impl_->record([=](Context& g) { g.tex_anisotropy(n); })) return;
    if (!impl_->outside_begin()) return;
    if (n < 1 || n > 16) return impl_->set_error(GlError::invalid_value);
    impl_->textures[impl_->bound_texture].sampler.max_anisotropy = n;
}
void Context::tex_env(TexEnvMode mode) {
    if (impl_->record([=](Context& g) { g.tex_env(mode); })) return;
    if (!impl_->outside_begin()) return;
    impl_->tex_env = mode;
}
void Context::tex_env_color(Vec4f c) {
    if (impl_->record([=](Context& g) { g.tex_env_color(c); })) return;
    if (!impl_->outside_begin()) return;
    impl_->tex_env_color = c;
}
void Context::tex_gen(int coord, TexGenMode mode, Vec4f plane) {
    if (impl_->record([=](Context& g) { g.tex_gen(coord, mode, plane); })) return;
    if (!impl_->outside_begin()) return;
    if (coord < 0 || coord > 1) return impl_->set_error(GlError::invalid_enum);
    TexGen& g = impl_->texgen[coord];
    g.mode = mode;
    if (mode == TexGenMode::object_linear) g.object_plane = plane;
    if (mode == TexGenMode::eye_linear) {
        // §2.11.4: (p1' p2' p3' p4') = (p1 p2 p3 p4)·M⁻¹, M the modelview at this call.
        Mat4 inv;
        if (!invert(impl_->modelview.top(), inv)) return impl_->set_error(GlError::invalid_operation);
        const double p[4] = {plane.x, plane.y, plane.z, plane.w};
        double r[4];
        for (int c = 0; c < 4; ++c) r[c] = p[0] * inv(0, c) + p[1] * inv(1, c) + p[2] * inv(2, c) + p[3] * inv(3, c);
        g.eye_plane = {float(r[0]), float(r[1]), float(r[2]), float(r[3])};
    }
}

// ---------------------------------------------------------------- extensions
void Context::world_position_matrix(const Mat4& m) {
    if (impl_->record([=](Context& g) { g.world_position_matrix(m); })) return;
    impl_->object_to_world = m;
}
void Context::fragment_texture(FragmentTexture f) {
    if (impl_->record([=](Context& g) { g.fragment_texture(f); })) return;
    impl_->fragment_texture = std::move(f);
}

void Context::feedback(std::vector<FeedbackPrimitive>* sink) {
    if (!impl_->outside_begin()) return;
    finish();  // what was drawn before is rasterized
    impl_->feedback = sink;
}

// ---------------------------------------------------------------- frame
void Context::finish() {
    Impl& s = *impl_;
    if (s.used == 0) return;
    const auto t0 = std::chrono::steady_clock::now();
    detail::rasterize_batches(s.batches.data(), s.used, s.fb, s.grid, s.threads, s.opt.simd, s.stats);
    s.stats.raster_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Immediate-mode scenes make thousands of small batches: keep a bounded number for reuse.
    if (s.batches.size() > 64) s.batches.resize(64);
    s.used = 0;
}
void Context::swap() {
    finish();
    impl_->fb.swap();
}
Image Context::read_back_rgba() {
    finish();
    return impl_->fb.read_rgba(impl_->fb.back());
}
Image Context::read_front_rgba() {
    finish();
    return impl_->fb.read_rgba(1 - impl_->fb.back());
}
std::vector<float> Context::read_depth() {
    finish();
    return impl_->fb.read_depth();
}
std::vector<std::uint8_t> Context::read_stencil() {
    finish();
    return impl_->fb.read_stencil();
}
const RasterStats& Context::stats() const { return impl_->stats; }
void Context::reset_stats() { impl_->stats = {}; }

}  // namespace imgtool::render::raster
