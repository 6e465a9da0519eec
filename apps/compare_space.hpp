// The colour space in which `imgtool compare` computes PSNR, MSE, max error and SSIM, and the
// conversion of both images into it (apps/cmd_compare.cpp; the rules are its opening comment).
// Shared with the Python module's compare() so that both give the same numbers.
#pragma once

#include <string>

#include "color/core/image.hpp"

namespace imgtool::cli {

// Where PSNR, MSE, max error and SSIM are computed, and the images brought there.
struct ComparisonSpace {
    std::string name;   // the space name, or "unknown" (two untagged images as stored)
    std::string from;   // "a" (A's tag), "b" (B's tag, A untagged), "option" (--space), "tags"
                        // (both tagged alike), "untagged" (neither tagged)
    bool converted_a = false, converted_b = false;
};

// A and B are replaced by their versions in the comparison space: a_read_as / b_read_as are the
// spaces each image is read as, option the --space name ("" = A's).
Result<ComparisonSpace> bring_to_one_space(Image& a, Image& b, const std::string& a_read_as,
                                           const std::string& b_read_as,
                                           const std::string& option);

}  // namespace imgtool::cli
