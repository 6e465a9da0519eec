// Whole-image colour conversions, imgtool's own (not OpenColorIO): any RGB space of
// color/rgb_space.hpp, 8-bit sRGB, CIE XYZ and CIE L*a*b*, in float.
//
// Names (the project-wide ones): "srgb8" (uint8 samples, sRGB-encoded), every RgbSpace name
// (the registry's RGB spaces in tag order: "srgb", "linear-srgb", "adobe-rgb", "p3", "rec2020",
// "acescg", "cie-rgb", "cie-rgb-course"; encoded with the space's transfer function), "xyz",
// "lab".
//
// Conventions:
//  - "xyz" is CIE 1931 XYZ relative to D65 (white Y = 1): spaces whose white is not D65
//    (ACEScg, CIE RGB) are adapted with Bradford on the way, as the shipped OCIO config does.
//  - "lab" is CIE 1976 L*a*b* with the D65 reference white (color/lab.hpp).
//  - The source's samples are read as [0, 1] values (uint8 v/255, uint16 v/65535, float as is);
//    "srgb8" requires uint8 samples. The result is float32 with the source's channels (RGB or
//    RGBA), or uint8 for "srgb8" (rounded as sample_type.hpp says). Alpha is passed through.
//  - Out-of-range values: the transfer curves are odd functions (transfer.hpp); nothing is
//    clipped except on the way to uint8. NaN stays NaN (0 in uint8).
//
// Speed: rows are processed in blocks of interleaved floats by short loops without per-pixel
// calls or switches (the stage is chosen once per block); the matrix (composed once) and the Lab
// stage compute in double, since float loses up to 3e-7 where matrix terms cancel; 8-bit input
// is decoded by a 256-entry table. Large images are split by rows over threads;
// each pixel is computed by the same code whatever the split, so the output bytes do not depend
// on the thread count.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "color/core/image.hpp"

namespace imgtool::color {

struct ImageColorOptions {
    // Number of threads; 0 = one per hardware core for images of at least 2^16 pixels.
    int threads = 0;
};

// Names convert_image accepts.
std::vector<std::string> image_color_space_names();
bool is_image_color_space(std::string_view name);

// Converts every pixel of `src` from colour space `from` to `to` (names above).
// invalid-argument for unknown names (listing the known ones), grey images, or "srgb8" with
// non-uint8 samples.
Result<Image> convert_image(ConstImageView src, std::string_view from, std::string_view to,
                            const ImageColorOptions& options = {});

// The same into an existing image (what the benchmark times): dst must have src's size and
// channels and float32 samples (uint8 for "srgb8"); size-mismatch otherwise. Its tag is left.
Status convert_image_into(ConstImageView src, ImageView dst, std::string_view from,
                          std::string_view to, const ImageColorOptions& options = {});

// The image tag for a colour-space name (unknown for lab and names without a tag).
ColorSpace color_space_tag(std::string_view name);

}  // namespace imgtool::color
