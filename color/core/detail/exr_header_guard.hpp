// A pre-check of OpenEXR headers before OpenImageIO sees them. OpenEXR 3.1 allocates every
// header attribute at the size the file declares before reading it, so a 370-byte file that
// declares a 2 GB string attribute costs a 2 GB allocation (found by fuzz_image_io; kept in
// tests/fuzz/regressions/image_io/). This walks the attribute list (name, type name, int32
// size; OpenEXR file layout, "Header" section) and refuses sizes beyond the bytes that follow.
// It decodes nothing; OpenImageIO still does all the reading.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "color/core/error.hpp"

namespace imgtool {

// Success for non-EXR data and for EXR headers whose attribute sizes fit in the file;
// corrupt_data naming the attribute and its offset otherwise.
Status check_exr_header_sizes(std::span<const std::uint8_t> bytes, const std::string& path);

}  // namespace imgtool
