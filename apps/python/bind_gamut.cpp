// Gamut: gamut_diagram(...) -> image and gamut_summary(...) -> dict, the work of `imgtool gamut`
// (apps/cmd_gamut.cpp gamut_analysis) on an array instead of a file.
#include "apps/gamut_job.hpp"
#include "apps/python/bindings.hpp"

namespace imgtool::python {

namespace {

cli::GamutResult analyse(const std::vector<std::string>& spaces, const py::object& image,
                         const std::string& image_space, int size, std::size_t max_points,
                         bool draw) {
    if (size < 200 || size > 4000) invalid_argument("size must be 200..4000 pixels (as imgtool gamut --size)");
    cli::GamutJob job;
    job.spaces = spaces;
    job.image_space = image_space;
    job.size = size;
    job.max_points = std::max<std::size_t>(1, max_points);
    py::array holder;
    ConstImageView view;
    if (!image.is_none()) {
        job.image = "<array>";
        view = image_view(py::array(image), holder, "image");
    }
    Result<cli::GamutResult> r = [&] {
        py::gil_scoped_release nogil;
        return cli::gamut_analysis(job, image.is_none() ? nullptr : &view, draw);
    }();
    return unwrap(std::move(r));
}

py::array gamut_diagram(const std::vector<std::string>& spaces, const py::object& image,
                        const std::string& image_space, int size, std::size_t max_points) {
    return to_array(std::move(analyse(spaces, image, image_space, size, max_points, true).diagram));
}

py::object gamut_summary(const std::vector<std::string>& spaces, const py::object& image,
                         const std::string& image_space) {
    return to_python(analyse(spaces, image, image_space, 900, 1, false).summary);
}

const std::vector<std::string> kDefaultSpaces{"srgb", "p3", "rec2020", "cie-rgb"};

}  // namespace

void register_gamut(py::module_& m) {
    m.def("gamut_diagram", &gamut_diagram, py::kw_only(), "spaces"_a = kDefaultSpaces,
          "image"_a = py::none(), "image_space"_a = "", "size"_a = 900,
          "max_points"_a = std::size_t(200000),
          R"doc(The CIE 1931 xy chromaticity diagram of `imgtool gamut -o`, as a size×size×3
uint8 image: the spectral locus, one triangle per RGB space of `spaces` ('printer' adds the
Neugebauer printer model's outline), and the chromaticities of `image` (RGB samples in
image_space, default sRGB) with those outside the first gamut highlighted.

    >>> d = imgtool.gamut_diagram(spaces=['srgb', 'rec2020', 'printer'], image=img)
    >>> plt.imshow(d))doc");
    m.def("gamut_summary", &gamut_summary, py::kw_only(), "spaces"_a = kDefaultSpaces,
          "image"_a = py::none(), "image_space"_a = "",
          R"doc(The numbers of `imgtool gamut --json`: per space its area in xy and u'v' and, with
an image, how many of its pixels lie outside.

    >>> imgtool.gamut_summary(spaces=['srgb', 'p3'])['spaces'][1]['area_xy'])doc");
}

}  // namespace imgtool::python
