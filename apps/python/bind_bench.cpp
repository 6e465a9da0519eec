// The reference side of the binding-overhead benchmark (apps/python/bench_overhead.py): the same
// C++ call convert() makes (color::convert_image, output allocated per call), timed in C++ with
// no Python in the loop, so that the script can time imgtool.convert() around it and print the
// per-call overhead of the binding (array checks, wrapping the result, GIL release).
#include <chrono>

#include "apps/python/bindings.hpp"
#include "color/image_color.hpp"

namespace imgtool::python {

namespace {

std::vector<double> time_convert_cpp(const py::array& array, const std::string& src,
                                     const std::string& dst, int repeats, int threads) {
    py::array holder;
    ConstImageView view = image_view(array, holder, "array");
    color::ImageColorOptions o;
    o.threads = threads;
    std::vector<double> seconds;
    py::gil_scoped_release nogil;
    for (int i = 0; i < repeats; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        Image out = unwrap(color::convert_image(view, src, dst, o));
        seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return seconds;
}

}  // namespace

void register_bench(py::module_& m) {
    m.def("_time_convert_cpp", &time_convert_cpp, "array"_a, "src"_a, "dst"_a, py::kw_only(),
          "repeats"_a = 20, "threads"_a = 0,
          R"doc(Seconds of each of `repeats` calls of the C++ function behind convert(), timed in
C++ (for the overhead benchmark, apps/python/bench_overhead.py).)doc");
}

}  // namespace imgtool::python
