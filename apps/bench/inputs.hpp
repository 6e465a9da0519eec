// Expanding DIR_OR_FILES arguments of the bench subcommands into a sorted list of image files.
#pragma once

#include <string>
#include <vector>

#include "color/core/error.hpp"

namespace imgtool::bench {

// Files are kept as given; folders contribute their image files (by extension), sorted by name.
Result<std::vector<std::string>> expand_inputs(const std::vector<std::string>& args);

// The default inputs of the lossless benches (`bench codec --lossless` without paths, and
// `bench all`'s codec-lossless area): DATA/images (photographs) and DATA/synthetic (renders and
// graphics), the folders of the two that exist (both when neither does, so that the error names
// them).
std::vector<std::string> default_lossless_inputs(const std::string& data_dir = "data");

// The kind of an input for the per-kind mean rows: "synthetic" for a file in a folder named
// synthetic, otherwise "photo".
std::string input_kind(const std::string& file);

}  // namespace imgtool::bench
