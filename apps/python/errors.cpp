// imgtool.Error and its subclasses; see errors.hpp.
#include "apps/python/errors.hpp"

#include <Python.h>

#include <array>

namespace imgtool::python {

namespace {

struct KindException {
    ErrorKind kind;
    const char* name;
    PyObject* builtin;  // the second base
    const char* doc;
};

// Filled by register_errors (the module lives as long as the interpreter).
PyObject* g_base = nullptr;
std::array<PyObject*, 8> g_kinds{};

std::array<KindException, 8> kind_table() {
    return {{
        {ErrorKind::invalid_argument, "InvalidArgumentError", PyExc_ValueError,
         "The caller passed something that cannot work (sizes, names, options)."},
        {ErrorKind::file_not_found, "NotFoundError", PyExc_FileNotFoundError,
         "The path does not exist."},
        {ErrorKind::unreadable, "UnreadableError", PyExc_OSError,
         "The file exists but cannot be opened or read."},
        {ErrorKind::unsupported_format, "UnsupportedFormatError", PyExc_ValueError,
         "No reader or writer for this extension or content."},
        {ErrorKind::corrupt_data, "CorruptDataError", PyExc_ValueError,
         "The bytes do not form a valid file (truncated, garbage, bad CRC); .offset says where."},
        {ErrorKind::limit_exceeded, "LimitExceededError", PyExc_ValueError,
         "Dimensions or sizes beyond the configured limits."},
        {ErrorKind::size_mismatch, "SizeMismatchError", PyExc_ValueError,
         "Two images that must agree in size or channels do not."},
        {ErrorKind::write_failed, "WriteFailedError", PyExc_OSError,
         "The output could not be written (nothing was replaced)."},
    }};
}

void raise(const Error& e) {
    PyObject* type = g_kinds[std::size_t(e.kind)] ? g_kinds[std::size_t(e.kind)] : g_base;
    py::object cls = py::reinterpret_borrow<py::object>(type);
    py::object exc = cls(e.describe());
    exc.attr("kind") = to_string(e.kind);
    exc.attr("message") = e.message;
    exc.attr("path") = e.path.empty() ? py::none() : py::object(py::str(e.path));
    exc.attr("offset") = e.offset ? py::object(py::int_(*e.offset)) : py::none();
    PyErr_SetObject(type, exc.ptr());
}

}  // namespace

void invalid_argument(const std::string& message) {
    throw ImgtoolError(make_error(ErrorKind::invalid_argument, message));
}

void register_errors(py::module_& m) {
    py::dict base_dict;
    base_dict["kind"] = py::none();
    base_dict["message"] = py::none();
    base_dict["path"] = py::none();
    base_dict["offset"] = py::none();
    g_base = PyErr_NewExceptionWithDoc(
        "imgtool.Error",
        "Base of every error imgtool reports: .kind (e.g. 'corrupt-data'), .message, .path (the\n"
        "file concerned or None) and .offset (byte offset in that file or None).",
        PyExc_Exception, base_dict.ptr());
    if (!g_base) throw py::error_already_set();
    m.attr("Error") = py::reinterpret_borrow<py::object>(g_base);
    for (const KindException& k : kind_table()) {
        py::tuple bases = py::make_tuple(py::reinterpret_borrow<py::object>(g_base),
                                         py::reinterpret_borrow<py::object>(k.builtin));
        const std::string qualified = std::string("imgtool.") + k.name;
        PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), k.doc, bases.ptr(), nullptr);
        if (!cls) throw py::error_already_set();
        g_kinds[std::size_t(k.kind)] = cls;
        m.attr(k.name) = py::reinterpret_borrow<py::object>(cls);
    }
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const ImgtoolError& e) {
            raise(e.error);
        }
    });
}

}  // namespace imgtool::python
