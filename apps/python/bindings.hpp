// The parts of the imgtool Python module (module.cpp calls each register_* once), and the
// helpers they share. Each bind_*.cpp binds one group of the course's functions by calling the
// same library and apps/ functions as the matching `imgtool` subcommand, so that results are
// bit-identical to the CLI's for the same options.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>

#include "apps/jpeg_options.hpp"
#include "apps/python/arrays.hpp"
#include "apps/python/errors.hpp"

namespace imgtool::python {

namespace py = pybind11;
using namespace pybind11::literals;

void register_io(py::module_& m);        // bind_io.cpp: read, write, info
void register_color(py::module_& m);     // bind_color.cpp: convert, color, delta_e00, in_gamut
void register_gamut(py::module_& m);     // bind_gamut.cpp: gamut_diagram, gamut_areas
void register_metrics(py::module_& m);   // bind_metrics.cpp: psnr, ssim, compare
void register_codec(py::module_& m);     // bind_codec.cpp: encode, decode, jpeg_*, seq_*
void register_quantize(py::module_& m);  // bind_quantize.cpp: quantize, reduce_depth
void register_render(py::module_& m);    // bind_render.cpp: render
void register_bench(py::module_& m);     // bind_bench.cpp: _time_convert_cpp

// A JSON value as the equal Python object (dict, list, str, int, float, bool, None).
py::object to_python(const nlohmann::json& value);

// The JPEG encoder options of `imgtool encode --codec jpeg`, from keyword arguments; names,
// defaults and checks are the CLI's (apps/jpeg_options.hpp).
struct JpegArgs {
    int quality = 75;
    std::string subsampling = "420";
    bool optimize = false, progressive = false, rdo = false;
    py::object optimize_scans = py::none();  // None: the encoder's default; True / False
    int restart = 0;
    std::string tune, quant_table, qtables;
    int threads = 1;
    cli::JpegCliOptions cli() const;  // checks the ranges and names (InvalidArgumentError)
};

// Bytes-like (bytes, bytearray, memoryview, 1-D uint8 array) as a span, valid while `obj` lives.
std::span<const std::uint8_t> byte_span(const py::object& obj, py::buffer_info& info);

// Python bytes of a byte vector (one copy: Python bytes own their storage).
py::bytes to_bytes(const std::vector<std::uint8_t>& v);

}  // namespace imgtool::python
