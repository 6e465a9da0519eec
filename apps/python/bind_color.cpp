// Colour: convert(array, src, dst) over every space name of `imgtool color`, color(value, src,
// dst), delta_e00(a, b), in_gamut(array, space).
//
// convert() takes the whole-image path of color/image_color.hpp (srgb8, the RGB spaces, xyz, lab:
// blocked float kernels, split over threads) when both names are among its spaces, and otherwise
// converts pixel by pixel through the model registry of `imgtool color`
// (color/model_registry.hpp: xyy, lch, cmy, cmyk, hls, hsv, ycbcr601/709, rgb565, rgb555), so
// every name of `imgtool color` works on arrays. engine='ocio' runs OpenColorIO with the shipped
// config exactly as `imgtool convert --from --to` does (apps/cmd_convert.cpp).
#include <cmath>

#include "apps/python/bindings.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/parallel.hpp"
#include "color/delta_e.hpp"
#include "color/gamut.hpp"
#include "color/image_color.hpp"
#include "color/image_difference.hpp"
#include "color/lab.hpp"
#include "color/model_registry.hpp"
#include "color/ocio.hpp"

namespace imgtool::python {

namespace {

color::ColorModel model_or_raise(const std::string& name, const char* what) {
    auto m = color::parse_color_model(name);
    if (!m)
        invalid_argument(std::string(what) + ": unknown colour space '" + name +
                         "'; known: " + color::model_name_list());
    return *m;
}

// Models whose components are integers stored as such (srgb8 0..255, packed 16-bit words).
bool integer_model(color::ColorModel m) {
    return m == color::ColorModel::srgb8 || m == color::ColorModel::rgb565 ||
           m == color::ColorModel::rgb555;
}

// Pixel by pixel through XYZ with the registry's conversions (those of `imgtool color`).
// Inputs: srgb8 / rgb565 / rgb555 as raw integers, every other model as [0, 1]-normalised
// samples (uint8 v/255, uint16 v/65535, float as is). Output: uint8 for srgb8, uint16 for the
// packed models, float32 otherwise; out-of-gamut values are those the registry returns.
Image convert_by_model(ConstImageView src, color::ColorModel from, color::ColorModel to,
                       const color::ModelOptions& opt, int threads) {
    const auto& fi = color::model_info(from);
    const auto& ti = color::model_info(to);
    if (src.channels() != fi.components)
        invalid_argument("convert: '" + std::string(fi.name) + "' has " +
                         std::to_string(fi.components) + " components; the array has " +
                         std::to_string(src.channels()) + " channels");
    if (integer_model(from) && src.type() == SampleType::float32)
        invalid_argument("convert: '" + std::string(fi.name) + "' takes integer samples");
    const SampleType out_type = to == color::ColorModel::srgb8 ? SampleType::uint8
                                : integer_model(to)          ? SampleType::uint16
                                                             : SampleType::float32;
    Image out = unwrap(Image::create(src.width(), src.height(), ti.components, out_type));
    const double scale = integer_model(from) ? 1.0 : 1.0 / sample_peak(src.type());
    std::vector<std::string> errors(std::size_t(src.height()));
    {
        py::gil_scoped_release nogil;
        parallel_for(std::size_t(src.height()), threads, 16, [&](std::size_t y0, std::size_t y1) {
            std::vector<float> row(std::size_t(src.width()) * std::size_t(src.channels()));
            for (std::size_t y = y0; y < y1; ++y) {
                const int yi = int(y);
                for (int x = 0; x < src.width(); ++x) {
                    color::ColorValue v;
                    v.n = fi.components;
                    for (int c = 0; c < v.n; ++c) {
                        const std::size_t i = std::size_t(x) * std::size_t(v.n) + std::size_t(c);
                        double s = 0;
                        switch (src.type()) {
                            case SampleType::uint8: s = src.row_as<std::uint8_t>(yi)[i]; break;
                            case SampleType::uint16: s = src.row_as<std::uint16_t>(yi)[i]; break;
                            case SampleType::float32: s = src.row_as<float>(yi)[i]; break;
                        }
                        v.v[std::size_t(c)] = s * scale;
                    }
                    auto xyz = color::to_xyz(v, from, opt);
                    if (!xyz) {
                        if (errors[y].empty())
                            errors[y] = "pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                        "): " + xyz.error().message;
                        continue;
                    }
                    const color::ConvertedColor c = color::from_xyz(*xyz, to, opt);
                    for (int k = 0; k < ti.components; ++k) {
                        const std::size_t i = std::size_t(x) * std::size_t(ti.components) + std::size_t(k);
                        const double r = c.value.v[std::size_t(k)];
                        if (out_type == SampleType::uint8)
                            out.row_as<std::uint8_t>(yi)[i] = std::uint8_t(std::lround(std::clamp(r, 0.0, 255.0)));
                        else if (out_type == SampleType::uint16)
                            out.row_as<std::uint16_t>(yi)[i] = std::uint16_t(std::lround(std::clamp(r, 0.0, 65535.0)));
                        else
                            out.row_as<float>(yi)[i] = float(r);
                    }
                }
            }
        });
    }
    for (const std::string& e : errors)
        if (!e.empty()) invalid_argument("convert: " + e);
    return out;
}

// `imgtool convert --from --to` (apps/cmd_convert.cpp convert_colors, then --type uint8 for
// srgb8): OpenColorIO with the shipped config (or ocio_config / $OCIO).
Image convert_by_ocio(ConstImageView src, const std::string& from, const std::string& to,
                      const std::string& ocio_config) {
    auto ocio_name = [](const std::string& n) { return n == "srgb8" ? std::string("srgb") : n; };
    if (from == "srgb8" && src.type() != SampleType::uint8)
        invalid_argument("convert: 'srgb8' needs uint8 samples; this array holds " +
                         std::string(dtype_name(src.type())) + " (use 'srgb')");
    py::gil_scoped_release nogil;
    auto cfg = color::OcioConfig::load_default(ocio_config);
    if (!cfg) throw ImgtoolError(cfg.error());
    auto proc = cfg->processor(ocio_name(from), ocio_name(to));
    if (!proc) throw ImgtoolError(proc.error());
    const int channels = src.channels() < 3 ? src.channels() + 2 : src.channels();
    Image work = unwrap(convert(src, SampleType::float32, channels));
    check(proc->apply(work.view()));
    if (to == "srgb8") return unwrap(convert_type(work.view(), SampleType::uint8));
    return work;
}

py::array convert_array(const py::array& array, const std::string& src, const std::string& dst,
                        int threads, const std::string& engine, const std::string& ocio_config,
                        double ucr) {
    py::array holder;
    ConstImageView view = image_view(array, holder, "array");
    if (engine == "ocio") return to_array(convert_by_ocio(view, src, dst, ocio_config));
    if (engine != "imgtool") invalid_argument("engine must be 'imgtool' or 'ocio'");
    if (color::is_image_color_space(src) && color::is_image_color_space(dst) && view.channels() >= 3) {
        color::ImageColorOptions o;
        o.threads = threads;
        Result<Image> r = [&] {
            py::gil_scoped_release nogil;
            return color::convert_image(view, src, dst, o);
        }();
        return to_array(unwrap(std::move(r)));
    }
    color::ModelOptions opt;
    opt.ucr = ucr;
    Image out = convert_by_model(view, model_or_raise(src, "src"), model_or_raise(dst, "dst"), opt,
                                 threads);
    return to_array(std::move(out));
}

py::object color_value(const std::vector<double>& value, const std::string& src,
                       const std::string& dst, double ucr, bool with_gamut) {
    if (value.empty() || value.size() > 4) invalid_argument("color: 1 to 4 components");
    color::ColorValue v;
    v.n = int(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) v.v[i] = value[i];
    color::ModelOptions opt;
    opt.ucr = ucr;
    // `imgtool color`: to XYZ, then from XYZ (apps/cmd_color.cpp run_color).
    auto xyz = unwrap(color::to_xyz(v, model_or_raise(src, "src"), opt));
    const color::ConvertedColor c = color::from_xyz(xyz, model_or_raise(dst, "dst"), opt);
    py::tuple t(std::size_t(c.value.n));
    for (int i = 0; i < c.value.n; ++i) t[std::size_t(i)] = c.value.v[std::size_t(i)];
    if (with_gamut) return py::make_tuple(t, c.in_gamut);
    return t;
}

// Sequences (lists, tuples) as arrays, as NumPy functions take them.
py::array as_array(const py::object& obj) {
    if (py::isinstance<py::array>(obj)) return py::reinterpret_borrow<py::array>(obj);
    return py::module_::import("numpy").attr("asarray")(obj);
}

py::object delta_e00(const py::object& ao, const py::object& bo, const std::string& a_space,
                     const std::string& b_space) {
    const py::array a = as_array(ao), b = as_array(bo);
    if (a.ndim() == 1) {  // two L*a*b* triples
        auto fa = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
        auto fb = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(b);
        if (!fa || !fb || fa.size() != 3 || fb.size() != 3)
            throw py::value_error("delta_e00: expected two L*a*b* triples or two images");
        return py::float_(color::delta_e2000({fa.at(0), fa.at(1), fa.at(2)}, {fb.at(0), fb.at(1), fb.at(2)}));
    }
    py::array ha, hb;
    ConstImageView va = image_view(a, ha, "a"), vb = image_view(b, hb, "b");
    // `imgtool compare`'s ΔE00 (color/image_difference.hpp): each image read in its own space.
    Result<color::DeltaEComparison> r = [&] {
        py::gil_scoped_release nogil;
        return color::delta_e2000_compare(va, vb, a_space, b_space, true);
    }();
    return to_array(std::move(unwrap(std::move(r)).map), true);
}

py::object in_gamut(const py::object& array_like, const std::string& space, const std::string& src,
                   double tolerance, int threads) {
    const color::RgbSpace* rgb = color::find_rgb_space(std::string_view(space));
    if (!rgb) invalid_argument("in_gamut: '" + space + "' is not an RGB space");
    const py::array array = as_array(array_like);
    // One colour given as a list: uint8 for srgb8, float32 for every other space.
    const char* one = src == "srgb8" ? "uint8" : "float32";
    if (array.ndim() == 1 && !array.dtype().is(py::dtype(one)))
        return in_gamut(array.attr("astype")(one), space, src, tolerance, threads);
    py::array holder;
    const py::array shaped =
        array.ndim() == 1 ? py::array(array).reshape(std::vector<py::ssize_t>{1, 1, array.size()}) : array;
    ConstImageView view = image_view(shaped, holder, "array");
    if (view.channels() < 3) invalid_argument("in_gamut: expected 3 (or 4) components per pixel");
    // The pixels as XYZ (D65): as given for src='xyz', else through convert_image.
    Image xyz;
    if (src != "xyz" || view.type() != SampleType::float32) {
        color::ImageColorOptions o;
        o.threads = threads;
        py::gil_scoped_release nogil;
        xyz = unwrap(color::convert_image(view, src, "xyz", o));
    }
    ConstImageView x = xyz.empty() ? view : ConstImageView(xyz.view());
    Image mask = unwrap(Image::create(x.width(), x.height(), 1, SampleType::uint8));
    {
        py::gil_scoped_release nogil;
        parallel_for(std::size_t(x.height()), threads, 64, [&](std::size_t y0, std::size_t y1) {
            for (std::size_t y = y0; y < y1; ++y) {
                const float* p = x.row_as<float>(int(y));
                std::uint8_t* m = mask.row_as<std::uint8_t>(int(y));
                for (int i = 0; i < x.width(); ++i, p += x.channels())
                    m[i] = color::in_gamut({p[0], p[1], p[2]}, *rgb, tolerance) ? 1 : 0;
            }
        });
    }
    if (array.ndim() == 1) return py::bool_(mask.row_as<std::uint8_t>(0)[0] != 0);
    return to_array(std::move(mask), true).attr("astype")("bool");
}

}  // namespace

void register_color(py::module_& m) {
    m.def("convert", &convert_array, "array"_a, "src"_a, "dst"_a, py::kw_only(), "threads"_a = 0,
          "engine"_a = "imgtool", "ocio_config"_a = "", "ucr"_a = 1.0,
          R"doc(Convert every pixel of an image from colour space src to dst.

Names: every space of `imgtool color` — srgb8 (uint8), srgb, linear-srgb, adobe-rgb, p3, rec2020,
acescg, cie-rgb, cie-rgb-course, xyz, xyy, lab, lch, cmy, cmyk, hls, hsv, ycbcr601, ycbcr709,
rgb565, rgb555 (uint16, one channel). Between srgb8, the RGB spaces, xyz and lab the whole-image
kernels of color/image_color.hpp run (alpha passed through, over `threads` threads, 0 = all
cores); other pairs go pixel by pixel through the model registry. engine='ocio' runs
OpenColorIO exactly as `imgtool convert --from src --to dst` does. Result: float32, uint8 for
srgb8, uint16 for rgb565/rgb555.

    >>> lab = imgtool.convert(img, 'srgb8', 'lab')        # (H, W, 3) float32
    >>> hsv = imgtool.convert(img, 'srgb8', 'hsv')
    >>> back = imgtool.convert(lab, 'lab', 'srgb8')       # uint8 again)doc");
    m.def("color", &color_value, "value"_a, "src"_a, "dst"_a, py::kw_only(), "ucr"_a = 1.0,
          "with_gamut"_a = false,
          R"doc(One colour from space src to dst, as `imgtool color VALUE --from src --to dst`.

    >>> imgtool.color((255, 128, 0), 'srgb8', 'hsv')              # hue in degrees, s, v
    (30.117647058823522, 0.9999999999999998, 0.9999999999999999)
    >>> imgtool.color((0, 1, 0), 'p3', 'srgb', with_gamut=True)   # P3 green is outside sRGB
    ((-0.5116049825853448, 1.0182656579378029, -0.3106746212905826), False)

with_gamut=True returns (value, in_gamut).)doc");
    m.def("delta_e00", &delta_e00, "a"_a, "b"_a, py::kw_only(), "a_space"_a = "srgb",
          "b_space"_a = "srgb",
          R"doc(CIEDE2000 colour difference (CIE 142-2001, Sharma et al. 2005).

Two L*a*b* triples give a float; two images of equal size give the H×W float32 map of ΔE00 per
pixel, each image read as L*a*b* (D65) from its space (a_space, b_space; default sRGB-encoded),
as `imgtool compare --delta-e-map` computes it.

    >>> imgtool.delta_e00([50, 2.6772, -79.7751], [50, 0, -82.7485])   # Sharma's pair 1
    2.042459680156577
    >>> imgtool.delta_e00(img, decoded).mean())doc");
    m.def("in_gamut", &in_gamut, "array"_a, "space"_a, py::kw_only(), "src"_a = "xyz",
          "tolerance"_a = 1e-9, "threads"_a = 0,
          R"doc(Whether colours lie inside the gamut of an RGB space (linear RGB in [0, 1]³).

array: H×W×3 colours in space src (default CIE XYZ, D65, white Y = 1), or one triple (a list
is fine). Returns an H×W bool mask (a bool for one triple).

    >>> imgtool.in_gamut((0, 1, 0), 'srgb', src='p3')
    False

    >>> mask = imgtool.in_gamut(wide, 'srgb', src='rec2020')
    >>> 100 * (1 - mask.mean())      # percent of pixels outside sRGB)doc");
}

}  // namespace imgtool::python
