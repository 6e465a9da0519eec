// Image allocation with size and limit checks; channel names; pixel equality.
#include "color/core/image.hpp"

#include <cstring>
#include <new>
#include <string>

#include "color/core/checked_math.hpp"
#include "color/core/large_buffer.hpp"

namespace imgtool {

std::string_view channel_name(int channels, int c) {
    static constexpr std::string_view gray[] = {"Y", "A"};
    static constexpr std::string_view rgb[] = {"R", "G", "B", "A"};
    if (c < 0 || c >= channels) return "?";
    return channels <= 2 ? gray[c] : rgb[c];
}

std::string_view layout_name(int channels) {
    switch (channels) {
        case 1: return "gray";
        case 2: return "gray-alpha";
        case 3: return "rgb";
        case 4: return "rgba";
    }
    return "invalid";
}

Result<std::size_t> checked_image_bytes(std::uint64_t width, std::uint64_t height, int channels,
                                        SampleType type, const ImageLimits& limits) {
    if (channels < 1 || channels > kMaxChannels) {
        return make_error(ErrorKind::invalid_argument,
                          "an image has 1 to 4 channels, not " + std::to_string(channels));
    }
    if (width > std::uint64_t(INT32_MAX) || height > std::uint64_t(INT32_MAX)) {
        return make_error(ErrorKind::limit_exceeded, "dimensions " + std::to_string(width) + "x" +
                                                         std::to_string(height) +
                                                         " exceed the 2^31-1 range");
    }
    // Division, not multiplication, so the test itself cannot overflow.
    if (width != 0 && height > limits.max_pixels / width) {
        return make_error(ErrorKind::limit_exceeded,
                          "image of " + std::to_string(width) + "x" + std::to_string(height) +
                              " pixels exceeds the limit of " + std::to_string(limits.max_pixels) +
                              " pixels");
    }
    auto bytes = checked_product({std::size_t(width), std::size_t(height), std::size_t(channels),
                                  sample_bytes(type)});
    if (!bytes) {
        return make_error(ErrorKind::limit_exceeded, "image byte size overflows");
    }
    return *bytes;
}

void Image::AlignedDelete::operator()(std::byte* p) const { large_free(p, bytes); }

Result<Image> Image::create(int width, int height, int channels, SampleType type,
                            ColorSpace color_space, const ImageLimits& limits) {
    if (width < 0 || height < 0) {
        return make_error(ErrorKind::invalid_argument, "negative image dimensions " +
                                                           std::to_string(width) + "x" +
                                                           std::to_string(height));
    }
    auto bytes = checked_image_bytes(std::uint64_t(width), std::uint64_t(height), channels, type,
                                     limits);
    if (!bytes) return bytes.error();
    Image img;
    std::size_t n = *bytes == 0 ? 1 : *bytes;
    std::byte* p = large_alloc_zeroed(n);
    if (!p) {
        return make_error(ErrorKind::limit_exceeded,
                          "out of memory allocating " + std::to_string(n) + " bytes");
    }
    img.data_ = std::unique_ptr<std::byte[], AlignedDelete>(p, AlignedDelete{n});
    img.width_ = width;
    img.height_ = height;
    img.channels_ = channels;
    img.type_ = type;
    img.color_space_ = color_space;
    return img;
}

Result<Image> Image::copy_of(ConstImageView view, const ImageLimits& limits) {
    auto img = create(view.width(), view.height(), view.channels(), view.type(),
                      view.color_space(), limits);
    if (!img) return img;
    for (int y = 0; y < view.height(); ++y) {
        std::memcpy(img->row(y), view.row(y), view.row_bytes());
    }
    return img;
}

Image Image::clone() const {
    // An existing image passed the limits once; an unlimited copy cannot fail on them.
    auto copy = copy_of(view(), ImageLimits{UINT64_MAX});
    if (!copy) throw std::bad_alloc();
    return std::move(copy).value();
}

bool same_pixels(ConstImageView a, ConstImageView b) {
    if (a.width() != b.width() || a.height() != b.height() || a.channels() != b.channels() ||
        a.type() != b.type())
        return false;
    for (int y = 0; y < a.height(); ++y) {
        if (std::memcmp(a.row(y), b.row(y), a.row_bytes()) != 0) return false;
    }
    return true;
}

}  // namespace imgtool
