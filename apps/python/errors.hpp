// The project's typed errors (color/core/error.hpp) as Python exceptions: imgtool.Error and one
// subclass per ErrorKind, each also deriving from the built-in exception a Python user expects
// (ValueError, FileNotFoundError, OSError):
//
//   ErrorKind          exception                  also a
//   invalid_argument   InvalidArgumentError       ValueError
//   file_not_found     NotFoundError              FileNotFoundError
//   unreadable         UnreadableError            OSError
//   unsupported_format UnsupportedFormatError     ValueError
//   corrupt_data       CorruptDataError           ValueError
//   limit_exceeded     LimitExceededError         ValueError
//   size_mismatch      SizeMismatchError          ValueError
//   write_failed       WriteFailedError           OSError
//
// Every instance carries .kind ("corrupt-data", to_string(ErrorKind)), .message, .path (None
// when no file is concerned) and .offset (byte offset in that file, or None); str() is the one
// line the CLI prints (Error::describe()).
#pragma once

#include <pybind11/pybind11.h>

#include <stdexcept>
#include <utility>

#include "color/core/error.hpp"

namespace imgtool::python {

namespace py = pybind11;

// Thrown by the bindings (with or without the GIL); translated into the Python exception.
struct ImgtoolError : std::runtime_error {
    explicit ImgtoolError(Error e) : std::runtime_error(e.describe()), error(std::move(e)) {}
    Error error;
};

// Creates imgtool.Error and its subclasses in `m` and registers the translator.
void register_errors(py::module_& m);

// The value of a Result, or throws its Error (with `path` filled in when the error has none).
template <class T>
T unwrap(Result<T>&& r, const std::string& path = {}) {
    if (!r) {
        Error e = r.error();
        if (e.path.empty()) e.path = path;
        throw ImgtoolError(std::move(e));
    }
    return std::move(r).value();
}

inline void check(const Status& s, const std::string& path = {}) {
    if (!s) {
        Error e = s.error();
        if (e.path.empty()) e.path = path;
        throw ImgtoolError(std::move(e));
    }
}

// An invalid_argument error (raised as InvalidArgumentError).
[[noreturn]] void invalid_argument(const std::string& message);

}  // namespace imgtool::python
