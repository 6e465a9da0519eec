// Sample types of an Image and the exact, documented conversions between single samples.
//
// Rounding rules (all conversions clamp first, so nothing wraps around):
//   uint8  -> float : v / 255                      (exact inverse of the rule below)
//   float  -> uint8 : floor(clamp(v, 0, 1) · 255 + 0.5)     round half up; NaN -> 0
//   uint16 -> float : v / 65535
//   float  -> uint16: floor(clamp(v, 0, 1) · 65535 + 0.5)   round half up; NaN -> 0
//   uint8  -> uint16: v · 257                      (= v/255·65535 exactly)
//   uint16 -> uint8 : floor(v · 255 / 65535 + 0.5), computed in integers
// The float products are formed in double, so v·255 is exact for every float v.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace imgtool {

enum class SampleType : std::uint8_t { uint8, uint16, float32 };

constexpr std::size_t sample_bytes(SampleType t) {
    switch (t) {
        case SampleType::uint8: return 1;
        case SampleType::uint16: return 2;
        case SampleType::float32: return 4;
    }
    return 0;
}

// The value that means "full intensity": 255, 65535 or 1.0. PSNR takes its peak from here.
constexpr double sample_peak(SampleType t) {
    switch (t) {
        case SampleType::uint8: return 255.0;
        case SampleType::uint16: return 65535.0;
        case SampleType::float32: return 1.0;
    }
    return 1.0;
}

// "uint8", "uint16", "float".
std::string_view to_string(SampleType t);
// Accepts "uint8"/"u8", "uint16"/"u16", "float"/"float32"/"f32".
std::optional<SampleType> parse_sample_type(std::string_view name);

inline float u8_to_float(std::uint8_t v) { return static_cast<float>(v) / 255.0f; }
inline float u16_to_float(std::uint16_t v) { return static_cast<float>(v) / 65535.0f; }

inline std::uint8_t float_to_u8(float v) {
    if (!(v > 0.0f)) return 0;  // also catches NaN
    if (v >= 1.0f) return 255;
    return static_cast<std::uint8_t>(std::floor(static_cast<double>(v) * 255.0 + 0.5));
}

inline std::uint16_t float_to_u16(float v) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 65535;
    return static_cast<std::uint16_t>(std::floor(static_cast<double>(v) * 65535.0 + 0.5));
}

inline std::uint16_t u8_to_u16(std::uint8_t v) { return static_cast<std::uint16_t>(v * 257u); }

// floor(v·255/65535 + 1/2) = floor((2·255·v + 65535) / (2·65535)).
inline std::uint8_t u16_to_u8(std::uint16_t v) {
    return static_cast<std::uint8_t>((510u * v + 65535u) / 131070u);
}

}  // namespace imgtool
