// The imgtool Python module (issue 18): NumPy arrays in and out of the C++ libraries, one
// register_* per group of functions (bindings.hpp), the typed errors as exceptions (errors.hpp).
#include <pybind11/pybind11.h>

#include "apps/python/bindings.hpp"
#include "codec/jpeg/jpeg_tables.hpp"

namespace imgtool::python {

py::object to_python(const nlohmann::json& value) {
    switch (value.type()) {
        case nlohmann::json::value_t::null: return py::none();
        case nlohmann::json::value_t::boolean: return py::bool_(value.get<bool>());
        case nlohmann::json::value_t::number_integer: return py::int_(value.get<std::int64_t>());
        case nlohmann::json::value_t::number_unsigned: return py::int_(value.get<std::uint64_t>());
        case nlohmann::json::value_t::number_float: return py::float_(value.get<double>());
        case nlohmann::json::value_t::string: return py::str(value.get<std::string>());
        case nlohmann::json::value_t::array: {
            py::list l;
            for (const auto& v : value) l.append(to_python(v));
            return l;
        }
        case nlohmann::json::value_t::object: {
            py::dict d;
            for (auto it = value.begin(); it != value.end(); ++it) d[py::str(it.key())] = to_python(*it);
            return d;
        }
        default: return py::none();
    }
}

cli::JpegCliOptions JpegArgs::cli() const {
    // The CLI's checks (CLI11 ranges and IsMember lists in apps/jpeg_options.cpp).
    if (quality < 1 || quality > 100)
        invalid_argument("quality must be 1..100 (got " + std::to_string(quality) + ")");
    if (subsampling != "444" && subsampling != "422" && subsampling != "420")
        invalid_argument("subsampling must be '444', '422' or '420' (got '" + subsampling + "')");
    if (restart < 0 || restart > 65535)
        invalid_argument("restart must be 0..65535 MCUs (got " + std::to_string(restart) + ")");
    if (!tune.empty() && tune != "psnr" && tune != "ssim")
        invalid_argument("tune must be 'psnr' or 'ssim' (got '" + tune + "')");
    if (!quant_table.empty() && !codec::jpeg::find_quant_tables(quant_table))
        invalid_argument("unknown quantization table set '" + quant_table + "'");
    cli::JpegCliOptions o;
    o.quality = quality;
    o.subsampling = subsampling;
    o.optimize = optimize;
    o.progressive = progressive;
    o.rdo = rdo;
    if (!optimize_scans.is_none()) {
        if (optimize_scans.cast<bool>()) o.optimize_scans = true;
        else o.no_optimize_scans = true;
    }
    o.restart = restart;
    o.tune = tune;
    o.quant_table = quant_table;
    o.qtables = qtables;
    o.threads = threads;
    return o;
}

std::span<const std::uint8_t> byte_span(const py::object& obj, py::buffer_info& info) {
    if (!PyObject_CheckBuffer(obj.ptr()))
        throw py::type_error("expected a bytes-like object (bytes, bytearray, memoryview)");
    info = py::reinterpret_borrow<py::buffer>(obj).request();
    if (info.ndim > 1 && info.size * info.itemsize != info.shape[0] * info.strides[0])
        throw py::value_error("expected contiguous bytes");
    if (info.ndim == 1 && info.strides[0] != info.itemsize)
        throw py::value_error("expected contiguous bytes");
    return {static_cast<const std::uint8_t*>(info.ptr), std::size_t(info.size * info.itemsize)};
}

py::bytes to_bytes(const std::vector<std::uint8_t>& v) {
    return py::bytes(reinterpret_cast<const char*>(v.data()), v.size());
}

}  // namespace imgtool::python

PYBIND11_MODULE(imgtool, m) {
    using namespace imgtool::python;
    m.doc() =
        "imgtool: the colour, codec, quantization and rendering algorithms of a first computer-\n"
        "graphics course, over NumPy arrays (H×W×C, uint8/uint16/float32).\n\n"
        "    >>> import imgtool\n"
        "    >>> img = imgtool.read('data/images/kodim01.png')   # (512, 768, 3) uint8\n"
        "    >>> lab = imgtool.convert(img, 'srgb8', 'lab')       # float32 L*a*b*\n"
        "    >>> len(imgtool.encode(img, chain='lossless'))       # .itc container bytes\n\n"
        "Errors are imgtool.Error subclasses with .kind, .message, .path and .offset.";
    m.attr("__version__") = IMGTOOL_VERSION;
    register_errors(m);
    register_io(m);
    register_color(m);
    register_gamut(m);
    register_metrics(m);
    register_codec(m);
    register_quantize(m);
    register_render(m);
    register_bench(m);
}
