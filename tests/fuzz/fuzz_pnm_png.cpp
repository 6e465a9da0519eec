// Fuzz target: imgtool's own PNM reader (color/core/pnm_io.cpp) and its libpng reader
// (color/core/png_io.cpp), which read PNG and PNM without OpenImageIO.
//
// Input: byte 0 even → the rest is read as PNM, odd → as PNG. Limits: max_pixels = 1 << 18
// (the round trip re-encodes every decoded image, at zlib level 1 for PNG, to keep the rate up).
// Invariants of a successful decode: 1..4 channels, a size within the limit, packed bytes;
// and the image survives its own writer: encode (PNM for grey/RGB, PNG for any) then decode
// gives the same samples and layout.
#include <cstddef>
#include <cstdint>
#include <span>

#include "color/core/detail/png_io.hpp"
#include "color/core/detail/pnm_io.hpp"
#include "fuzz_check.hpp"

namespace {
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 18;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace imgtool;
    if (size < 1) return 0;
    ImageLimits limits;
    limits.max_pixels = kMaxPixels;
    const std::span<const std::uint8_t> bytes(data + 1, size - 1);
    const bool as_png = data[0] & 1;
    auto img = as_png ? detail::png_decode(bytes, "fuzz-input.png", limits)
                      : detail::pnm_decode(bytes, "fuzz-input.ppm", limits);
    if (!img) return 0;
    fuzz_check_decoded_image(*img, kMaxPixels);
    WriteOptions fast;
    fast.compression = "1";
    auto encoded = as_png ? detail::png_encode(img->view(), "re.png", fast)
                          : detail::pnm_encode(img->view(), "re.ppm");
    FUZZ_CHECK(encoded.ok());
    auto back = as_png ? detail::png_decode(*encoded, "re.png", limits)
                       : detail::pnm_decode(*encoded, "re.ppm", limits);
    FUZZ_CHECK(back.ok());
    FUZZ_CHECK(same_pixels(img->view(), back->view()));
    return 0;
}
