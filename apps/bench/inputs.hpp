// Expanding DIR_OR_FILES arguments of the bench subcommands into a sorted list of image files.
#pragma once

#include <string>
#include <vector>

#include "color/core/error.hpp"

namespace imgtool::bench {

// Files are kept as given; folders contribute their image files (by extension), sorted by name.
Result<std::vector<std::string>> expand_inputs(const std::vector<std::string>& args);

}  // namespace imgtool::bench
