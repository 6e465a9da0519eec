// Names of error kinds and the one-line description of an Error.
#include "color/core/error.hpp"

namespace imgtool {

const char* to_string(ErrorKind kind) {
    switch (kind) {
        case ErrorKind::invalid_argument: return "invalid-argument";
        case ErrorKind::file_not_found: return "file-not-found";
        case ErrorKind::unreadable: return "unreadable";
        case ErrorKind::unsupported_format: return "unsupported-format";
        case ErrorKind::corrupt_data: return "corrupt-data";
        case ErrorKind::limit_exceeded: return "limit-exceeded";
        case ErrorKind::size_mismatch: return "size-mismatch";
        case ErrorKind::write_failed: return "write-failed";
    }
    return "unknown";
}

std::string Error::describe() const {
    std::string s;
    if (!path.empty()) s = path + ": ";
    s += message;
    if (offset) s += " (at byte " + std::to_string(*offset) + ")";
    return s;
}

}  // namespace imgtool
