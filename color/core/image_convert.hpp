// Conversions of whole images between sample types and channel layouts, with the rounding rules
// of sample_type.hpp (clamp, round half up, NaN -> 0; never wraparound).
#pragma once

#include "color/core/image.hpp"

namespace imgtool {

// Row y of a view as doubles in the units of its sample type (0..255, 0..65535, float as is).
void load_row_f64(ConstImageView view, int y, double* out);
// Row y of a view as floats normalised to [0, 1] for integer types (float samples as is).
void load_row_normalized(ConstImageView view, int y, float* out);

// Same pixels in another sample type; colour-space tag kept.
Result<Image> convert_type(ConstImageView src, SampleType to, const ImageLimits& limits = {});

// Same pixels with another channel count:
//   grey -> RGB replicates Y; RGB -> grey is BT.601 luma Y' = 0.299 R + 0.587 G + 0.114 B on the
//   stored values (as JFIF does); dropping alpha discards it (no compositing); adding alpha makes
//   it opaque (the type's peak). Sample type and tag kept.
Result<Image> convert_channels(ConstImageView src, int to_channels,
                               const ImageLimits& limits = {});

// Both at once (channels first, in float when types differ, so luma is rounded once).
Result<Image> convert(ConstImageView src, SampleType to_type, int to_channels,
                      const ImageLimits& limits = {});

}  // namespace imgtool
