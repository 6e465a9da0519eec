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

#include "color/error.hpp"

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

// The error for a failed open of `path` with errno `err` (file-not-found, unreadable, ...).
Error open_error(const std::string& path, int err, const char* action);

}  // namespace imgtool
