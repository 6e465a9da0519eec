// Helpers shared by the color tests: synthetic images and a per-test scratch directory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "color/core/image.hpp"

namespace imgtool::test {

// A deterministic image whose samples depend on (x, y, c, seed) and cover the type's range;
// float images hold values in [0, 1].
Image make_pattern(int width, int height, int channels, SampleType type, std::uint32_t seed = 1);

// A zero-filled image (a test failure if it cannot be created).
Image make_image(int width, int height, int channels, SampleType type);

// A fresh, empty directory for the current test under the build tree's test-tmp.
std::filesystem::path scratch_dir();

// Path of a file in the repository, e.g. repo_path("data/images/kodim01.png").
std::filesystem::path repo_path(const std::string& relative);

// Sample c of pixel (x, y) as double, in the units of the type.
double sample_at(ConstImageView v, int x, int y, int c);
void set_sample(ImageView v, int x, int y, int c, double value);

}  // namespace imgtool::test
