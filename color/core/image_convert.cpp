// Sample-type and channel-layout conversion of whole images.
#include "color/core/image_convert.hpp"

#include <cstring>
#include <vector>

namespace imgtool {

namespace {

// BT.601 luma weights (ITU-R BT.601, as used by JFIF for Y').
constexpr double kLumaR = 0.299, kLumaG = 0.587, kLumaB = 0.114;

template <class T, class F>
void load_row(const std::byte* row, std::size_t n, F&& f) {
    const T* p = reinterpret_cast<const T*>(row);
    for (std::size_t i = 0; i < n; ++i) f(i, p[i]);
}

}  // namespace

void load_row_f64(ConstImageView v, int y, double* out) {
    const std::size_t n = std::size_t(v.width()) * v.channels();
    switch (v.type()) {
        case SampleType::uint8:
            load_row<std::uint8_t>(v.row(y), n, [&](std::size_t i, auto s) { out[i] = s; });
            break;
        case SampleType::uint16:
            load_row<std::uint16_t>(v.row(y), n, [&](std::size_t i, auto s) { out[i] = s; });
            break;
        case SampleType::float32:
            load_row<float>(v.row(y), n, [&](std::size_t i, auto s) { out[i] = s; });
            break;
    }
}

void load_row_normalized(ConstImageView v, int y, float* out) {
    const std::size_t n = std::size_t(v.width()) * v.channels();
    switch (v.type()) {
        case SampleType::uint8:
            load_row<std::uint8_t>(v.row(y), n,
                                   [&](std::size_t i, auto s) { out[i] = u8_to_float(s); });
            break;
        case SampleType::uint16:
            load_row<std::uint16_t>(v.row(y), n,
                                    [&](std::size_t i, auto s) { out[i] = u16_to_float(s); });
            break;
        case SampleType::float32:
            std::memcpy(out, v.row(y), n * sizeof(float));
            break;
    }
}

Result<Image> convert_type(ConstImageView src, SampleType to, const ImageLimits& limits) {
    auto dst = Image::create(src.width(), src.height(), src.channels(), to, src.color_space(),
                             limits);
    if (!dst) return dst;
    const std::size_t n = std::size_t(src.width()) * src.channels();
    std::vector<float> tmp(n);
    for (int y = 0; y < src.height(); ++y) {
        const std::byte* s = src.row(y);
        std::byte* d = dst->row(y);
        if (src.type() == to) {
            std::memcpy(d, s, src.row_bytes());
            continue;
        }
        // Integer-to-integer paths are exact in integers; everything else goes through float.
        if (src.type() == SampleType::uint8 && to == SampleType::uint16) {
            auto* sp = reinterpret_cast<const std::uint8_t*>(s);
            auto* dp = reinterpret_cast<std::uint16_t*>(d);
            for (std::size_t i = 0; i < n; ++i) dp[i] = u8_to_u16(sp[i]);
            continue;
        }
        if (src.type() == SampleType::uint16 && to == SampleType::uint8) {
            auto* sp = reinterpret_cast<const std::uint16_t*>(s);
            auto* dp = reinterpret_cast<std::uint8_t*>(d);
            for (std::size_t i = 0; i < n; ++i) dp[i] = u16_to_u8(sp[i]);
            continue;
        }
        load_row_normalized(src, y, tmp.data());
        if (to == SampleType::uint8) {
            auto* dp = reinterpret_cast<std::uint8_t*>(d);
            for (std::size_t i = 0; i < n; ++i) dp[i] = float_to_u8(tmp[i]);
        } else if (to == SampleType::uint16) {
            auto* dp = reinterpret_cast<std::uint16_t*>(d);
            for (std::size_t i = 0; i < n; ++i) dp[i] = float_to_u16(tmp[i]);
        } else {
            std::memcpy(d, tmp.data(), n * sizeof(float));
        }
    }
    return dst;
}

Result<Image> convert_channels(ConstImageView src, int to_channels, const ImageLimits& limits) {
    auto dst = Image::create(src.width(), src.height(), to_channels, src.type(),
                             src.color_space(), limits);
    if (!dst) return dst;
    const int sc = src.channels(), dc = to_channels;
    const int s_color = has_alpha(sc) ? sc - 1 : sc;  // 1 or 3
    const int d_color = has_alpha(dc) ? dc - 1 : dc;
    const double peak = sample_peak(src.type());
    std::vector<double> in(std::size_t(src.width()) * sc);
    std::vector<double> out(std::size_t(src.width()) * dc);
    for (int y = 0; y < src.height(); ++y) {
        if (sc == dc) {
            std::memcpy(dst->row(y), src.row(y), src.row_bytes());
            continue;
        }
        load_row_f64(src, y, in.data());
        for (int x = 0; x < src.width(); ++x) {
            const double* s = &in[std::size_t(x) * sc];
            double* d = &out[std::size_t(x) * dc];
            if (s_color == d_color) {
                for (int c = 0; c < s_color; ++c) d[c] = s[c];
            } else if (s_color == 1) {
                d[0] = d[1] = d[2] = s[0];
            } else {
                d[0] = kLumaR * s[0] + kLumaG * s[1] + kLumaB * s[2];
            }
            if (has_alpha(dc)) d[dc - 1] = has_alpha(sc) ? s[sc - 1] : peak;
        }
        const std::size_t n = out.size();
        switch (src.type()) {
            case SampleType::uint8: {
                auto* p = dst->row_as<std::uint8_t>(y);
                for (std::size_t i = 0; i < n; ++i)
                    p[i] = static_cast<std::uint8_t>(std::floor(out[i] + 0.5));
                break;
            }
            case SampleType::uint16: {
                auto* p = dst->row_as<std::uint16_t>(y);
                for (std::size_t i = 0; i < n; ++i)
                    p[i] = static_cast<std::uint16_t>(std::floor(out[i] + 0.5));
                break;
            }
            case SampleType::float32: {
                auto* p = dst->row_as<float>(y);
                for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<float>(out[i]);
                break;
            }
        }
    }
    return dst;
}

Result<Image> convert(ConstImageView src, SampleType to_type, int to_channels,
                      const ImageLimits& limits) {
    if (src.channels() == to_channels) return convert_type(src, to_type, limits);
    if (src.type() == to_type) return convert_channels(src, to_channels, limits);
    // Luma in float, then one rounding to the target type.
    auto as_float = convert_type(src, SampleType::float32, limits);
    if (!as_float) return as_float;
    auto reshaped = convert_channels(as_float->view(), to_channels, limits);
    if (!reshaped) return reshaped;
    return convert_type(reshaped->view(), to_type, limits);
}

}  // namespace imgtool
