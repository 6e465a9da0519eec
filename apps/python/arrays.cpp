// NumPy arrays <-> images; see arrays.hpp.
#include "apps/python/arrays.hpp"

#include <memory>

namespace imgtool::python {

namespace {

std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

SampleType sample_type_of(const py::array& a, const char* name) {
    const py::dtype dt = a.dtype();
    if (dt.is(py::dtype::of<std::uint8_t>()) || (dt.kind() == 'u' && dt.itemsize() == 1))
        return SampleType::uint8;
    if (dt.kind() == 'u' && dt.itemsize() == 2) return SampleType::uint16;
    if (dt.kind() == 'f' && dt.itemsize() == 4) return SampleType::float32;
    throw py::value_error(std::string(name) + ": expected uint8, uint16 or float32 samples, got " +
                          dt.attr("name").cast<std::string>());
}

// Byte order: the buffer must be native (NumPy's '>' arrays would be read wrong).
void check_native(const py::array& a, const char* name) {
    const char order = a.dtype().attr("byteorder").cast<std::string>()[0];
    if (order == '>')
        throw py::value_error(std::string(name) + ": big-endian samples; use array.astype(native)");
}

}  // namespace

const char* dtype_name(SampleType type) {
    switch (type) {
        case SampleType::uint8: return "uint8";
        case SampleType::uint16: return "uint16";
        case SampleType::float32: return "float32";
    }
    return "uint8";
}

ConstImageView image_view(const py::array& array, py::array& holder, const char* name,
                          ColorSpace tag) {
    if (array.ndim() != 2 && array.ndim() != 3)
        throw py::value_error(std::string(name) + ": expected an H×W or H×W×C image array, got shape " +
                              shape_text(array));
    const SampleType type = sample_type_of(array, name);
    check_native(array, name);
    const py::ssize_t h = array.shape(0), w = array.shape(1);
    const py::ssize_t c = array.ndim() == 3 ? array.shape(2) : 1;
    if (c < 1 || c > kMaxChannels)
        throw py::value_error(std::string(name) + ": expected 1 to 4 channels (H×W×C), got shape " +
                              shape_text(array));
    if (h <= 0 || w <= 0)
        throw py::value_error(std::string(name) + ": empty image, shape " + shape_text(array));
    if (h > (1 << 30) || w > (1 << 30))
        throw py::value_error(std::string(name) + ": image too large, shape " + shape_text(array));
    const py::ssize_t item = py::ssize_t(sample_bytes(type));
    const py::ssize_t sc = array.ndim() == 3 ? array.strides(2) : item;
    const py::ssize_t sx = array.strides(1), sy = array.strides(0);
    // Packed pixels with rows at any forward stride: the layout an ImageView describes.
    const bool packed = sc == item && sx == c * item && sy >= w * c * item &&
                        (reinterpret_cast<std::uintptr_t>(array.data()) % std::uintptr_t(item)) == 0;
    const py::array* src = &array;
    if (!packed) {
        holder = py::array::ensure(array, py::array::c_style | py::array::forcecast);
        src = &holder;
    }
    const py::ssize_t stride = packed ? sy : w * c * item;
    return ConstImageView(static_cast<const std::byte*>(src->data()), int(w), int(h), int(c), type,
                          stride, tag);
}

ColorSpace tag_for(const py::array& array, const std::string& color_space) {
    if (!color_space.empty()) {
        auto cs = parse_color_space(color_space);
        if (!cs) throw py::value_error("color_space: unknown colour space '" + color_space + "'");
        return *cs;
    }
    const py::dtype dt = array.dtype();
    return dt.kind() == 'f' ? ColorSpace::linear_srgb : ColorSpace::srgb;
}

py::array to_array(Image image, bool squeeze) {
    const int h = image.height(), w = image.width(), c = image.channels();
    const SampleType type = image.type();
    auto* owned = new Image(std::move(image));
    py::capsule base(owned, [](void* p) { delete static_cast<Image*>(p); });
    const py::ssize_t item = py::ssize_t(sample_bytes(type));
    std::vector<py::ssize_t> shape{h, w}, strides{py::ssize_t(w) * c * item, c * item};
    if (!(squeeze && c == 1)) {
        shape.push_back(c);
        strides.push_back(item);
    }
    return py::array(py::dtype(dtype_name(type)), shape, strides, owned->data(), base);
}

py::array empty_array(int height, int width, int channels, SampleType type) {
    return py::array(py::dtype(dtype_name(type)),
                     std::vector<py::ssize_t>{height, width, channels});
}

}  // namespace imgtool::python
