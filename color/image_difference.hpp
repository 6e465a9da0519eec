// Comparing two tagged images as colours rather than as raw numbers (what `imgtool compare`
// does): bring an image into a named colour space from its own tag, read an image as CIE
// L*a*b* from its own tag, and CIEDE2000 per pixel between two images whose tags may differ.
//
// Everything here is built on image_color.hpp (convert_image) and lab.hpp / delta_e.hpp; no
// colour formula of its own. Space names are convert_image's ("srgb8", "srgb", "linear-srgb",
// "adobe-rgb", "p3", "rec2020", "acescg", "cie-rgb", "cie-rgb-course", "xyz", "lab").
//
// Untagged images: the functions take the name to read an image with the tag `unknown` as
// (`assume_unknown`); the caller decides (compare reads it as the other image's space, or sRGB).
#pragma once

#include <string>
#include <string_view>

#include "color/core/image.hpp"
#include "color/delta_e.hpp"

namespace imgtool::color {

// The convert_image name of a tag ("srgb", "linear-srgb", "xyz", ...); empty for unknown.
std::string_view space_name_of(ColorSpace tag);

// The name `view` is read as: its tag's name, or `assume_unknown` when it is untagged.
std::string source_space(ConstImageView view, std::string_view assume_unknown);

// `src` (read as source_space(src, assume_unknown)) in the space `to`: float32 samples with
// to's tag (uint8 for "srgb8"), same size and channels; alpha passed through. When the source
// space already is `to` the samples are only changed in type (uint8 v/255, uint16 v/65535),
// never re-encoded. Grey images (1 or 2 channels) go through RGB (Y replicated, so neutral) and
// back (BT.601 luma of R = G = B, i.e. the converted grey value). "lab" is refused as a target
// (use the Lab functions below). invalid-argument for unknown names.
Result<Image> image_in_space(ConstImageView src, std::string_view to,
                             std::string_view assume_unknown = "srgb");

// CIE L*a*b* (D65 white, as color/lab.hpp and image_color.hpp use) of an RGB(A) image read as
// source_space(src, assume_unknown): float32 L, a, b (alpha passed through). invalid-argument
// for grey images.
Result<Image> image_to_lab(ConstImageView src, std::string_view assume_unknown = "srgb");

struct DeltaEComparison {
    DeltaEStats stats;  // mean, 95th percentile (nearest rank) and maximum over all pixels
    Image map;          // 1 channel float32, ΔE00 of each pixel (empty unless asked for)
};

// CIEDE2000 (kL = kC = kH = 1) per pixel between two RGB(A) images of equal width and height,
// each converted to L*a*b* from its own tag (untagged: the given assumption); sample types may
// differ; alpha is ignored. 8-bit images read as sRGB take the exact double path of
// srgb8_to_lab; all others go through image_to_lab (float L*a*b*, about 1e-5 from double).
// size-mismatch when the sizes differ, invalid-argument for grey images.
Result<DeltaEComparison> delta_e2000_compare(ConstImageView a, ConstImageView b,
                                             std::string_view a_assume_unknown = "srgb",
                                             std::string_view b_assume_unknown = "srgb",
                                             bool want_map = false);

}  // namespace imgtool::color
