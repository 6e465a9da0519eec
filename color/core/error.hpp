// Typed errors and a Result<T> for library code: it never prints or exits; it returns what went
// wrong, where (file, byte offset) and why. Only apps/ turns an Error into a message and exit code.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace imgtool {

enum class ErrorKind {
    invalid_argument,    // caller passed something that cannot work (sizes, names, options)
    file_not_found,      // the path does not exist
    unreadable,          // exists but cannot be opened or read (permissions, a directory, I/O)
    unsupported_format,  // no reader/writer for this extension or content
    corrupt_data,        // the bytes do not form a valid file (truncated, garbage, bad CRC)
    limit_exceeded,      // dimensions or sizes beyond the configured limits or overflowing
    size_mismatch,       // two images that must agree in size or channels do not
    write_failed,        // the output could not be written (nothing was replaced)
};

// Short stable name of a kind, e.g. "file-not-found"; used in JSON output and tests.
const char* to_string(ErrorKind kind);

struct Error {
    ErrorKind kind;
    std::string message;               // what is wrong, in one line, without the path
    std::string path;                  // the file concerned, if any
    std::optional<std::uint64_t> offset;  // byte offset in that file, if known

    // "<path>: <message> (at byte N)" — the one line the CLI prints.
    std::string describe() const;
};

inline Error make_error(ErrorKind kind, std::string message, std::string path = {}) {
    return Error{kind, std::move(message), std::move(path), std::nullopt};
}

// A value or an Error. Minimal stand-in for C++23 std::expected.
template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : v_(std::move(value)) {}
    Result(Error error) : v_(std::move(error)) {}

    bool ok() const { return v_.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() & { return std::get<0>(v_); }
    const T& value() const& { return std::get<0>(v_); }
    T&& value() && { return std::get<0>(std::move(v_)); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }

    const Error& error() const { return std::get<1>(v_); }

private:
    std::variant<T, Error> v_;
};

// Result for operations that return nothing on success.
class [[nodiscard]] Status {
public:
    Status() = default;
    Status(Error error) : error_(std::move(error)) {}
    static Status success() { return Status(); }

    bool ok() const { return !error_.has_value(); }
    explicit operator bool() const { return ok(); }
    const Error& error() const { return *error_; }

private:
    std::optional<Error> error_;
};

}  // namespace imgtool
