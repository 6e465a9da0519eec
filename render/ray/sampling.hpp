// Anti-aliasing: how the samples of one pixel are placed and combined.
//   center   — one ray through the pixel centre (spp > 1: repeated, for lens samples only);
//   corners  — the course's rays through the four pixel corners, averaged; each corner ray is
//              shared by the (up to) four pixels that meet there;
//   subdivide — the course's adaptive supersampling: corners first; where the four corner
//              colours differ by more than a threshold, the square is split into four and the
//              new corners traced, recursively;
//   adaptive — progressive stratified sampling with a stopping rule from the samples' own
//              noise: 4, 16, 64, … samples (one per stratum of a 2×2, 4×4, 8×8 … grid), more
//              only while the estimated error of the pixel's mean, in a perceptual space and
//              relative to the pixel's value, is above a threshold (render/ray/adaptive.hpp);
//   jitter   — stratified n×n: one random point in each of n×n sub-squares (n = ⌈√spp⌉).
// Depth of field samples the lens for every ray (render/scene/camera.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace imgtool::render {

enum class AaMode { center, corners, subdivide, adaptive, jitter };
const char* to_string(AaMode m);
std::optional<AaMode> parse_aa_mode(std::string_view name);

// Small, fast deterministic generator (PCG32, O'Neill 2014) seeded per pixel.
class Pcg32 {
public:
    Pcg32(std::uint64_t seed, std::uint64_t stream) {
        inc_ = (stream << 1u) | 1u;
        next();
        state_ += seed;
        next();
    }
    std::uint32_t next() {
        std::uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        auto xorshifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
        auto rot = std::uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32 - rot) & 31));
    }
    // Uniform in [0, 1).
    double uniform() { return next() * (1.0 / 4294967296.0); }

private:
    std::uint64_t state_ = 0, inc_ = 0;
};

// The seed of pixel (x, y) in frame f (splitmix64 of the packed coordinates).
std::uint64_t pixel_seed(std::uint64_t seed, int x, int y, int frame);

}  // namespace imgtool::render
