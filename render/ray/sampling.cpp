// AA mode names and per-pixel seeds (see sampling.hpp).
#include "render/ray/sampling.hpp"

namespace imgtool::render {

const char* to_string(AaMode m) {
    switch (m) {
        case AaMode::center: return "center";
        case AaMode::corners: return "corners";
        case AaMode::subdivide: return "subdivide";
        case AaMode::adaptive: return "adaptive";
        case AaMode::jitter: return "jitter";
    }
    return "?";
}

std::optional<AaMode> parse_aa_mode(std::string_view n) {
    if (n == "center") return AaMode::center;
    if (n == "corners") return AaMode::corners;
    if (n == "subdivide") return AaMode::subdivide;
    if (n == "adaptive") return AaMode::adaptive;
    if (n == "jitter") return AaMode::jitter;
    return std::nullopt;
}

std::uint64_t pixel_seed(std::uint64_t seed, int x, int y, int frame) {
    std::uint64_t z = seed ^ (std::uint64_t(std::uint32_t(x)) << 32) ^ std::uint32_t(y) ^
                      (std::uint64_t(std::uint32_t(frame)) * 0x9E3779B97F4A7C15ULL);
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

}  // namespace imgtool::render
