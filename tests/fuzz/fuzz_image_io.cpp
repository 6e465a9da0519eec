// Fuzz target: decode_image (color/core/image_io.hpp), imgtool's in-memory reader on top of
// OpenImageIO's readers (and libpng, libjpeg-turbo, libtiff, OpenEXR behind them).
//
// Input: byte 0 mod 8 picks the format, in the order png, jpeg, tiff, openexr, pnm, bmp, hdr,
// targa (passed as ReadOptions::format, so no content probing); the rest is the file.
// Limits: ReadOptions::limits.max_pixels = 1 << 22.
// Note: OpenImageIO and the format libraries are Debian's uninstrumented builds, so libFuzzer
// sees coverage only of imgtool's own code, and ASan checks only accesses made from
// instrumented code (and the heap allocations the runtime intercepts).
//
// Invariants of a successful decode: 1..4 channels, a size within the limit and
// width·height·channels·bytes bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "color/core/image_io.hpp"
#include "fuzz_check.hpp"

namespace {
constexpr std::array<const char*, 8> kFormats = {"png", "jpeg",    "tiff", "openexr",
                                                 "pnm", "bmp",     "hdr",  "targa"};
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 22;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace imgtool;
    if (size < 1) return 0;
    ReadOptions options;
    options.limits.max_pixels = kMaxPixels;
    options.format = kFormats[data[0] % kFormats.size()];
    auto img = decode_image(std::span<const std::uint8_t>(data + 1, size - 1),
                            "fuzz-input." + options.format, options);
    if (!img) return 0;
    fuzz_check_decoded_image(*img, kMaxPixels);
    return 0;
}
