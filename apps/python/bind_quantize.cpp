// Quantize: quantize(array, colors=, method=, dither=, space=) -> (indices, palette) and
// reduce_depth(array, "565") — quantize/quantizer.hpp and quantize/depth.hpp on the 8-bit RGB(A)
// input of `imgtool quantize` (apps/cmd_quantize.cpp quantize_one: to_rgb8 first).
#include <cstring>

#include "apps/python/bindings.hpp"
#include "quantize/depth.hpp"
#include "quantize/palette.hpp"
#include "quantize/quantizer.hpp"

namespace imgtool::python {

namespace {

namespace q = quantize;

template <class T>
T parsed(Result<T> r) {
    if (!r) invalid_argument(r.error().message);
    return *r;
}

py::tuple quantize_array(const py::array& array, int colors, const std::string& method,
                         const std::string& dither, const std::string& space, int threads,
                         bool with_info) {
    py::array holder;
    ConstImageView view = image_view(array, holder, "array");
    q::QuantizeOptions opts;
    opts.colors = colors;
    opts.method = parsed(q::parse_method(method));
    opts.dither = parsed(q::parse_dither(dither));
    opts.space = parsed(q::parse_space(space));
    opts.threads = threads;
    if (Status st = q::validate(opts); !st) invalid_argument(st.error().message);
    q::QuantizeInfo info;
    Result<q::IndexedImage> r = [&]() -> Result<q::IndexedImage> {
        py::gil_scoped_release nogil;
        auto rgb = q::to_rgb8(view);
        if (!rgb) return rgb.error();
        rgb->set_color_space(ColorSpace::srgb);
        return q::quantize_image(rgb->view(), opts, &info);
    }();
    q::IndexedImage indexed = unwrap(std::move(r));
    py::array_t<std::uint8_t> indices({indexed.height, indexed.width});
    std::memcpy(indices.mutable_data(), indexed.indices.data(), indexed.indices.size());
    const int pc = indexed.palette.has_alpha ? 4 : 3;
    py::array_t<std::uint8_t> palette({indexed.palette.size(), pc});
    auto p = palette.mutable_unchecked<2>();
    for (int i = 0; i < indexed.palette.size(); ++i) {
        const q::Rgba8& c = indexed.palette.entries[std::size_t(i)];
        p(i, 0) = c.r;
        p(i, 1) = c.g;
        p(i, 2) = c.b;
        if (pc == 4) p(i, 3) = c.a;
    }
    if (!with_info) return py::make_tuple(indices, palette);
    py::dict d("distinct_colors"_a = info.distinct_colors, "exact"_a = info.exact,
               "kmeans_iterations"_a = info.kmeans_iterations);
    return py::make_tuple(indices, palette, d);
}

py::array reduce_depth(const py::array& array, const std::string& bits, const std::string& dither,
                       int threads) {
    py::array holder;
    ConstImageView view = image_view(array, holder, "array");
    const q::DepthFormat f = parsed(q::parse_depth(bits));
    const q::Dither d = parsed(q::parse_dither(dither));
    Result<Image> r = [&]() -> Result<Image> {
        py::gil_scoped_release nogil;
        auto rgb = q::to_rgb8(view);
        if (!rgb) return rgb.error();
        rgb->set_color_space(ColorSpace::srgb);
        return q::reduce_depth(rgb->view(), f, d, threads);
    }();
    return to_array(unwrap(std::move(r)));
}

}  // namespace

void register_quantize(py::module_& m) {
    m.def("quantize", &quantize_array, "array"_a, py::kw_only(), "colors"_a = 256,
          "method"_a = "kmeans", "dither"_a = "none", "space"_a = "rgb", "threads"_a = 0,
          "with_info"_a = false,
          R"doc(Colour quantization to a palette of at most `colors` (1..256) entries, as
`imgtool quantize`: method 'popularity' | 'median-cut' | 'octree' | 'kmeans', dither 'none' |
'fs' (Floyd–Steinberg) | 'bayer4' | 'bayer8', distances in space 'rgb' | 'weighted' | 'linear' |
'lab'. Returns (indices H×W uint8, palette K×3 (K×4 with alpha) uint8); with_info=True adds a
dict (distinct_colors, exact, kmeans_iterations). The image is palette[indices].

    >>> idx, pal = imgtool.quantize(img, colors=16, dither='fs')
    >>> out = pal[idx]                     # H×W×3 uint8)doc");
    m.def("reduce_depth", &reduce_depth, "array"_a, "bits"_a, py::kw_only(), "dither"_a = "none",
          "threads"_a = 0,
          R"doc(Uniform depth reduction, as `imgtool quantize --bits`: '565', '555', '444',
'332', '4444', '5551', or one digit N (bits per channel); the result is uint8 RGB(A) with each channel expanded back to 8
bits.

    >>> imgtool.reduce_depth(img, '565', dither='bayer4'))doc");
}

}  // namespace imgtool::python
