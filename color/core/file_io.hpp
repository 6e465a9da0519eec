// Whole-file byte I/O with typed errors and atomic replacement.
//
// write_file_atomic writes to a temporary file in the destination's folder (same file system),
// flushes it, then rename(2)s it over the destination: a failed or interrupted write never
// leaves a truncated file and never destroys an existing one. "-" means stdout / stdin.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "color/core/error.hpp"

namespace imgtool {

struct AtomicWriteOptions {
    bool fsync = true;  // flush data to disk before the rename (durable across a crash)
};

// All bytes of a file ("-" reads stdin). Fails with limit-exceeded beyond max_bytes.
Result<std::vector<std::uint8_t>> read_file_bytes(const std::string& path,
                                                  std::uint64_t max_bytes = std::uint64_t{1} << 32);

// Writes bytes to path atomically ("-" writes them to stdout).
Status write_file_atomic(const std::string& path, std::span<const std::uint8_t> bytes,
                         const AtomicWriteOptions& options = {});

// A temporary file that is removed unless committed: the building block of atomic writes.
// It is created next to its target (same folder, so rename(2) is atomic) or in $TMPDIR, with
// a name ending in `suffix` (writers such as OIIO choose the format by the extension).
class TempFile {
public:
    static Result<TempFile> create_beside(const std::string& target, const std::string& suffix);
    static Result<TempFile> create_in_tmpdir(const std::string& suffix);
    TempFile(TempFile&& other) noexcept;
    TempFile& operator=(TempFile&&) = delete;
    ~TempFile();

    const std::string& path() const { return path_; }
    // Writes all bytes to the file (at its current end).
    Status write(std::span<const std::uint8_t> bytes);
    // Flushes (optionally fsyncs) and renames the file onto target; on failure the temporary
    // file is removed and the target untouched. `target` names the file in error messages.
    Status commit(const std::string& target, const AtomicWriteOptions& options);

private:
    explicit TempFile(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
    std::string path_;
    int fd_ = -1;
    bool committed_ = false;
};

// ASCII lower case (format names and extensions).
std::string ascii_lower(std::string s);
// The extension of a path in lower case without the dot ("x.PNG" -> "png"; "" when none).
std::string file_extension(const std::string& path);

// The error for a failed open of `path` with errno `err` (file-not-found, unreadable, ...).
Error open_error(const std::string& path, int err, const char* action);

}  // namespace imgtool
