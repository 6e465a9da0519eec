// NumPy arrays <-> imgtool images (color/core/image.hpp) through the buffer protocol.
//
// An image is an H×W×C array (C = 1..4: Y, YA, RGB, RGBA; an H×W array is one channel) of
// uint8, uint16 or float32. In: a view of the array's own memory whenever its pixels are packed
// (channel stride = itemsize, pixel stride = C·itemsize; rows may be padded, as an Image view's
// are), else one C-contiguous copy. Out: the Image is moved into a capsule that the array keeps
// alive, so nothing is copied. Everything else is a ValueError naming the argument and what it
// got ("image: expected uint8, uint16 or float32, got float64").
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "color/core/image.hpp"

namespace imgtool::python {

namespace py = pybind11;

// A view of `array` (which must outlive it; `holder` receives the copy when one is needed).
// `tag` is the view's colour-space tag; `name` appears in errors.
ConstImageView image_view(const py::array& array, py::array& holder, const char* name,
                          ColorSpace tag = ColorSpace::unknown);

// The colour-space tag the project gives an untagged array when a file or container needs one:
// `color_space` by name when given ("srgb", "linear-srgb", ...; ValueError otherwise), else
// sRGB for integer samples and linear sRGB for float (what PNG and EXR files are read as).
ColorSpace tag_for(const py::array& array, const std::string& color_space);

// The image as an H×W×C array owning it (no copy). `squeeze` drops C when it is 1.
py::array to_array(Image image, bool squeeze = false);

// An H×W×C array of `type` with the image's memory layout, for results computed in place.
py::array empty_array(int height, int width, int channels, SampleType type);

// The NumPy dtype name of a sample type ("uint8", "uint16", "float32").
const char* dtype_name(SampleType type);

}  // namespace imgtool::python
