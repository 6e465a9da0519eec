// The vocabulary of colour quantization: palettes, indexed images and the options of every
// method (palette generation, colour distance, dithering, threads).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::quantize {

// An 8-bit straight-alpha colour; opaque colours have a = 255.
struct Rgba8 {
    std::uint8_t r = 0, g = 0, b = 0, a = 255;
    friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

// Packs a colour into one 32-bit key, R in the top byte: sorting keys sorts by R, G, B, A.
constexpr std::uint32_t pack_key(Rgba8 c) {
    return std::uint32_t(c.r) << 24 | std::uint32_t(c.g) << 16 | std::uint32_t(c.b) << 8 | c.a;
}
constexpr Rgba8 unpack_key(std::uint32_t k) {
    return {std::uint8_t(k >> 24), std::uint8_t(k >> 16), std::uint8_t(k >> 8), std::uint8_t(k)};
}

// At most 256 entries (what a paletted PNG can hold).
inline constexpr int kMaxPaletteSize = 256;

struct Palette {
    std::vector<Rgba8> entries;
    bool has_alpha = false;  // the image had an alpha channel (entries' a is meaningful)
    int size() const { return int(entries.size()); }
};

// width × height palette indices, row-major, plus the palette they index.
struct IndexedImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> indices;
    Palette palette;
};

enum class Method { popularity, median_cut, octree, kmeans };
// The space in which colour distances are measured and cluster means taken:
//   rgb       sRGB-encoded R, G, B (what PSNR measures)
//   weighted  encoded RGB with weights 2, 4, 3 on ΔR², ΔG², ΔB² (a cheap perceptual weighting)
//   linear    linear-light RGB (IEC 61966-2-1 decoding), scaled to 0..255
//   lab       CIE L*a*b* (D65), through color/lab.hpp
// Alpha, when present, is a fourth coordinate with the range of the colour axes.
enum class Space { rgb, weighted, linear, lab };
enum class Dither { none, floyd_steinberg, bayer4, bayer8 };

struct QuantizeOptions {
    int colors = 256;  // 1..256
    Method method = Method::kmeans;
    Space space = Space::rgb;
    Dither dither = Dither::none;
    int kmeans_max_iterations = 32;
    // k-means stops when an iteration lowers the total squared error by less than this fraction.
    double kmeans_tolerance = 1e-4;
    int threads = 1;  // 0 = all hardware threads; the output is identical for any value
};

// Names used by the CLI and in reports: "popularity", "median-cut", "octree", "kmeans";
// "rgb", "weighted", "linear", "lab"; "none", "fs", "bayer4", "bayer8".
std::string_view to_string(Method m);
std::string_view to_string(Space s);
std::string_view to_string(Dither d);
Result<Method> parse_method(std::string_view name);
Result<Space> parse_space(std::string_view name);
Result<Dither> parse_dither(std::string_view name);

// Checks colours, iterations and threads; invalid-argument naming the option otherwise.
Status validate(const QuantizeOptions& options);

// The input every quantizer works on: uint8 RGB, or RGBA when the image has alpha (grey is
// replicated, 16-bit and float samples are rounded as in color/core/sample_type.hpp).
Result<Image> to_rgb8(ConstImageView src);

// The image an IndexedImage stands for: uint8 RGB, or RGBA when the palette has alpha.
Result<Image> expand(const IndexedImage& indexed);

}  // namespace imgtool::quantize
