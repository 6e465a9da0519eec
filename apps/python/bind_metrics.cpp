// Metrics: psnr(a, b), ssim(a, b) and compare(a, b) — the numbers of `imgtool compare`
// (apps/cmd_compare.cpp): error_stats and ssim of color/core/metrics.hpp in the comparison space
// of apps/compare_space.hpp, ΔE00 of color/image_difference.hpp.
#include <cmath>

#include "apps/compare_space.hpp"
#include "apps/python/bindings.hpp"
#include "color/core/metrics.hpp"
#include "color/image_difference.hpp"

namespace imgtool::python {

namespace {

// Copies of both arrays as Images tagged `a_space` / `b_space` ("" = untagged).
std::pair<Image, Image> images(const py::array& a, const py::array& b, const std::string& a_space,
                               const std::string& b_space) {
    py::array ha, hb;
    ConstImageView va = image_view(a, ha, "a", a_space.empty() ? ColorSpace::unknown : tag_for(a, a_space));
    ConstImageView vb = image_view(b, hb, "b", b_space.empty() ? ColorSpace::unknown : tag_for(b, b_space));
    if (va.width() != vb.width() || va.height() != vb.height() || va.channels() != vb.channels())
        throw ImgtoolError(make_error(
            ErrorKind::size_mismatch,
            "cannot compare " + std::to_string(va.height()) + "x" + std::to_string(va.width()) + "x" +
                std::to_string(va.channels()) + " (a) with " + std::to_string(vb.height()) + "x" +
                std::to_string(vb.width()) + "x" + std::to_string(vb.channels()) + " (b)"));
    py::gil_scoped_release nogil;
    return {unwrap(Image::copy_of(va)), unwrap(Image::copy_of(vb))};
}

// Finite numbers as they are; +inf (identical images) as inf, which JSON lacks (the CLI: "inf").
py::object number(double v) { return py::float_(v); }

double psnr(const py::array& a, const py::array& b) {
    py::array ha, hb;
    ConstImageView va = image_view(a, ha, "a"), vb = image_view(b, hb, "b");
    py::gil_scoped_release nogil;
    return unwrap(error_stats(va, vb)).psnr_db;
}

double ssim_of(const py::array& a, const py::array& b) {
    py::array ha, hb;
    ConstImageView va = image_view(a, ha, "a"), vb = image_view(b, hb, "b");
    py::gil_scoped_release nogil;
    return unwrap(ssim(va, vb));
}

// run_compare's JSON without the file names (apps/cmd_compare.cpp), in the same order of work:
// ΔE00 first from each image's own space, then both brought to one space for the rest.
py::dict compare(const py::array& pa, const py::array& pb, const std::string& metric,
                 const std::string& space, const std::string& a_space, const std::string& b_space) {
    static const char* kMetrics[] = {"psnr", "ssim", "mse", "maxerr", "de2000", "all"};
    if (std::find(std::begin(kMetrics), std::end(kMetrics), metric) == std::end(kMetrics))
        invalid_argument("metric must be psnr, ssim, mse, maxerr, de2000 or all (got '" + metric + "')");
    auto [a, b] = images(pa, pb, a_space, b_space);
    const ColorSpace ta = a.color_space(), tb = b.color_space();
    const std::string na(color::space_name_of(ta)), nb(color::space_name_of(tb));
    const std::string a_read_as = !na.empty() ? na : !nb.empty() ? nb : "srgb";
    const std::string b_read_as = !nb.empty() ? nb : !na.empty() ? na : "srgb";
    const bool all = metric == "all";
    const bool want_err = all || (metric != "ssim" && metric != "de2000");
    const bool want_ssim = all || metric == "ssim";
    const bool want_de = metric == "de2000" || (all && a.channels() >= 3);
    py::dict j;
    j["width"] = a.width();
    j["height"] = a.height();
    j["channels"] = a.channels();
    j["a_color_space"] = std::string(to_string(ta));
    j["b_color_space"] = std::string(to_string(tb));
    std::optional<color::DeltaEComparison> de;
    if (want_de) {
        py::gil_scoped_release nogil;
        de = unwrap(color::delta_e2000_compare(a.view(), b.view(), a_read_as, b_read_as, false));
    }
    if (want_err || want_ssim) {
        cli::ComparisonSpace cs;
        {
            py::gil_scoped_release nogil;
            cs = unwrap(cli::bring_to_one_space(a, b, a_read_as, b_read_as, space));
        }
        py::list converted;
        if (cs.converted_a) converted.append("a");
        if (cs.converted_b) converted.append("b");
        j["space"] = cs.name;
        j["space_from"] = cs.from;
        j["converted"] = converted;
        j["sample_type"] = std::string(to_string(a.type()));
    }
    if (want_err) {
        ErrorStats st;
        {
            py::gil_scoped_release nogil;
            st = unwrap(error_stats(a.view(), b.view()));
        }
        py::dict per;
        for (int c = 0; c < a.channels(); ++c)
            per[py::str(std::string(channel_name(a.channels(), c)))] =
                py::dict("mse"_a = st.channel_mse[std::size_t(c)],
                         "psnr_db"_a = number(st.channel_psnr_db[std::size_t(c)]));
        if (all || metric == "mse") j["mse"] = st.mse;
        if (all || metric == "psnr") j["psnr_db"] = number(st.psnr_db);
        if (all || metric == "maxerr") j["max_abs_error"] = st.max_abs_error;
        if (all || metric == "psnr" || metric == "mse") j["channels_detail"] = per;
        j["peak"] = st.peak;
    }
    if (want_ssim) {
        py::gil_scoped_release nogil;
        const double s = unwrap(ssim(a.view(), b.view()));
        py::gil_scoped_acquire gil;
        j["ssim"] = s;
    }
    if (de)
        j["de2000"] = py::dict("mean"_a = de->stats.mean, "p95"_a = de->stats.p95,
                               "max"_a = de->stats.max, "a_read_as"_a = a_read_as,
                               "b_read_as"_a = b_read_as);
    return j;
}

}  // namespace

void register_metrics(py::module_& m) {
    m.def("psnr", &psnr, "a"_a, "b"_a,
          R"doc(Peak signal-to-noise ratio in dB over all samples, peak 255 / 65535 / 1.0 by the
sample type (inf for identical images); both arrays of one shape and dtype.

    >>> img = imgtool.read('data/images/kodim01.png')
    >>> imgtool.psnr(img, imgtool.jpeg_decode(imgtool.jpeg_encode(img, quality=75)))
    32.39769184413784)doc");
    m.def("ssim", &ssim_of, "a"_a, "b"_a,
          R"doc(Mean SSIM on luma (Wang et al. 2004: 11×11 Gaussian window, σ = 1.5).

    >>> imgtool.ssim(img, img)
    1.0)doc");
    m.def("compare", &compare, "a"_a, "b"_a, py::kw_only(), "metric"_a = "all", "space"_a = "",
          "a_space"_a = "", "b_space"_a = "",
          R"doc(Everything `imgtool compare A B --json` reports, as a dict: mse, psnr_db,
max_abs_error, channels_detail, ssim, de2000 {mean, p95, max}, and the comparison space.

Arrays carry no colour-space tag: a_space / b_space say what they hold ('srgb', 'linear-srgb',
...; default untagged: compared as stored, read as sRGB for ΔE00); space= computes PSNR/MSE/SSIM
in another space, as --space does.

    >>> r = imgtool.compare(img, decoded)
    >>> r['psnr_db'], r['ssim'], r['de2000']['mean'])doc");
}

}  // namespace imgtool::python
