// The Image type: width × height pixels of 1–4 interleaved channels of one sample type, with a
// colour-space tag, plus cheap non-owning views of a region.
//
// Channel convention: 1 = Y (grey), 2 = Y,A, 3 = R,G,B, 4 = R,G,B,A. Alpha, when present, is the
// last channel and is straight (not premultiplied) unless a function says otherwise.
// Rows of an Image are packed (stride = width·channels·bytes); a view of a region keeps its
// parent's stride. Storage is 64-byte aligned for SIMD kernels; large images get huge-page
// backed memory (color/core/large_buffer.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "color/core/color_space.hpp"
#include "color/core/error.hpp"
#include "color/core/sample_type.hpp"

namespace imgtool {

inline constexpr int kMaxChannels = 4;

// Limits checked before any allocation, so a hostile header cannot ask for terabytes.
struct ImageLimits {
    std::uint64_t max_pixels = std::uint64_t{1} << 28;  // 268 435 456 pixels (16384²)
};

constexpr bool has_alpha(int channels) { return channels == 2 || channels == 4; }
// Name of channel c of an image with `channels` channels: "Y", "A", "R", "G", "B".
std::string_view channel_name(int channels, int c);
// "gray", "gray-alpha", "rgb", "rgba".
std::string_view layout_name(int channels);

// Checks width, height, channels against the limits and that the byte size fits; returns the
// byte size of a packed image.
Result<std::size_t> checked_image_bytes(std::uint64_t width, std::uint64_t height, int channels,
                                        SampleType type, const ImageLimits& limits = {});

template <class Byte>
class BasicImageView {
public:
    BasicImageView() = default;
    BasicImageView(Byte* data, int width, int height, int channels, SampleType type,
                   std::ptrdiff_t stride_bytes, ColorSpace color_space)
        : data_(data), width_(width), height_(height), channels_(channels), type_(type),
          stride_(stride_bytes), color_space_(color_space) {}

    // A mutable view converts to a const one.
    operator BasicImageView<const std::byte>() const {
        return {data_, width_, height_, channels_, type_, stride_, color_space_};
    }

    int width() const { return width_; }
    int height() const { return height_; }
    int channels() const { return channels_; }
    SampleType type() const { return type_; }
    ColorSpace color_space() const { return color_space_; }
    std::ptrdiff_t stride_bytes() const { return stride_; }
    std::size_t pixel_bytes() const { return channels_ * sample_bytes(type_); }
    std::size_t row_bytes() const { return width_ * pixel_bytes(); }
    std::size_t pixel_count() const { return std::size_t(width_) * height_; }
    bool empty() const { return width_ == 0 || height_ == 0; }

    Byte* row(int y) const { return data_ + y * stride_; }
    template <class T>
    auto row_as(int y) const {
        using Q = std::conditional_t<std::is_const_v<Byte>, const T, T>;
        return reinterpret_cast<Q*>(row(y));
    }

    // The region [x, x+w) × [y, y+h); an invalid-argument error when it leaves the view.
    Result<BasicImageView> region(int x, int y, int w, int h) const {
        if (x < 0 || y < 0 || w < 0 || h < 0 || x > width_ - w || y > height_ - h) {
            return make_error(ErrorKind::invalid_argument,
                              "region " + std::to_string(w) + "x" + std::to_string(h) + "+" +
                                  std::to_string(x) + "+" + std::to_string(y) +
                                  " is outside the " + std::to_string(width_) + "x" +
                                  std::to_string(height_) + " image");
        }
        return BasicImageView(data_ + y * stride_ + x * std::ptrdiff_t(pixel_bytes()), w, h,
                              channels_, type_, stride_, color_space_);
    }

private:
    Byte* data_ = nullptr;
    int width_ = 0, height_ = 0, channels_ = 0;
    SampleType type_ = SampleType::uint8;
    std::ptrdiff_t stride_ = 0;
    ColorSpace color_space_ = ColorSpace::unknown;
};

using ImageView = BasicImageView<std::byte>;
using ConstImageView = BasicImageView<const std::byte>;

// An owning image. Move-only: copies are explicit (clone) because images are large.
class Image {
public:
    Image() = default;
    Image(Image&&) noexcept = default;
    Image& operator=(Image&&) noexcept = default;
    Image(const Image&) = delete;
    Image& operator=(const Image&) = delete;

    // A zero-filled image; errors when the size is invalid or beyond the limits.
    static Result<Image> create(int width, int height, int channels, SampleType type,
                                ColorSpace color_space = ColorSpace::unknown,
                                const ImageLimits& limits = {});
    // A packed copy of any view.
    static Result<Image> copy_of(ConstImageView view, const ImageLimits& limits = {});
    Image clone() const;

    int width() const { return width_; }
    int height() const { return height_; }
    int channels() const { return channels_; }
    SampleType type() const { return type_; }
    ColorSpace color_space() const { return color_space_; }
    void set_color_space(ColorSpace cs) { color_space_ = cs; }
    std::size_t pixel_bytes() const { return channels_ * sample_bytes(type_); }
    std::ptrdiff_t stride_bytes() const { return std::ptrdiff_t(width_) * pixel_bytes(); }
    std::size_t size_bytes() const { return std::size_t(height_) * stride_bytes(); }
    bool empty() const { return width_ == 0 || height_ == 0; }

    std::byte* data() { return data_.get(); }
    const std::byte* data() const { return data_.get(); }
    std::span<std::byte> bytes() { return {data(), size_bytes()}; }
    std::span<const std::byte> bytes() const { return {data(), size_bytes()}; }
    std::byte* row(int y) { return data() + y * stride_bytes(); }
    const std::byte* row(int y) const { return data() + y * stride_bytes(); }
    template <class T>
    T* row_as(int y) { return reinterpret_cast<T*>(row(y)); }
    template <class T>
    const T* row_as(int y) const { return reinterpret_cast<const T*>(row(y)); }

    ImageView view() {
        return {data(), width_, height_, channels_, type_, stride_bytes(), color_space_};
    }
    ConstImageView view() const {
        return {data(), width_, height_, channels_, type_, stride_bytes(), color_space_};
    }

private:
    // Frees storage of large_alloc_zeroed (color/core/large_buffer.hpp) of `bytes` bytes.
    struct AlignedDelete {
        std::size_t bytes;  // value-initialised (0) in an empty Image
        void operator()(std::byte* p) const;
    };
    std::unique_ptr<std::byte[], AlignedDelete> data_;
    int width_ = 0, height_ = 0, channels_ = 0;
    SampleType type_ = SampleType::uint8;
    ColorSpace color_space_ = ColorSpace::unknown;
};

// True when both views have the same size, channels, type and sample bytes (tags ignored).
bool same_pixels(ConstImageView a, ConstImageView b);

}  // namespace imgtool
