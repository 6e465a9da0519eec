#include "color/transfer.hpp"

#include <array>
#include <cmath>

namespace imgtool::color {
namespace {

// Odd extension: f(−x) = −f(x); NaN propagates through the comparisons unchanged.
template <typename T, typename F>
T odd(T x, F f) {
    return x < 0 ? -f(-x) : f(x);
}

}  // namespace

double srgb_encode(double linear) {
    return odd(linear, [](double l) {
        return l <= kSrgbEncodeKnee ? kSrgbSlope * l
                                    : kSrgbScale * std::pow(l, 1.0 / kSrgbExponent) - kSrgbOffset;
    });
}

double srgb_decode(double encoded) {
    return odd(encoded, [](double v) {
        return v <= kSrgbDecodeKnee ? v / kSrgbSlope
                                    : std::pow((v + kSrgbOffset) / kSrgbScale, kSrgbExponent);
    });
}

float srgb_encode(float linear) {
    return odd(linear, [](float l) {
        return l <= float(kSrgbEncodeKnee)
                   ? float(kSrgbSlope) * l
                   : float(kSrgbScale) * std::pow(l, float(1.0 / kSrgbExponent)) -
                         float(kSrgbOffset);
    });
}

float srgb_decode(float encoded) {
    return odd(encoded, [](float v) {
        return v <= float(kSrgbDecodeKnee)
                   ? v / float(kSrgbSlope)
                   : std::pow((v + float(kSrgbOffset)) / float(kSrgbScale), float(kSrgbExponent));
    });
}

double srgb_encode_clamped(double linear) {
    if (!(linear > 0)) return 0;
    if (linear >= 1) return 1;
    return srgb_encode(linear);
}

double srgb_decode_clamped(double encoded) {
    if (!(encoded > 0)) return 0;
    if (encoded >= 1) return 1;
    return srgb_decode(encoded);
}

// BT.709-6 item 1.2 prints α = 1.099, β = 0.018, whose two pieces miss each other by 2.5e-4 at
// the knee. ITU-R BT.2020-2 Table 4 gives the exact constants of the same curve (the straight
// piece of slope 4.5 is tangent to the power piece): α = 1.09929682680944, β = 0.018053968510807.
// These are used, so the curve is continuous and equals OpenColorIO's ExponentWithLinear
// transform with γ = 1/0.45, offset = α − 1.
double rec709_encode(double linear) {
    return odd(linear, [](double l) {
        return l < kRec709Beta ? 4.5 * l : kRec709Alpha * std::pow(l, 0.45) - (kRec709Alpha - 1);
    });
}

double rec709_decode(double encoded) {
    return odd(encoded, [](double v) {
        return v < 4.5 * kRec709Beta ? v / 4.5
                                     : std::pow((v + (kRec709Alpha - 1)) / kRec709Alpha, 1 / 0.45);
    });
}

double decode(const Transfer& t, double encoded) {
    switch (t.kind) {
        case TransferKind::linear: return encoded;
        case TransferKind::srgb: return srgb_decode(encoded);
        case TransferKind::rec709: return rec709_decode(encoded);
        case TransferKind::gamma:
            return odd(encoded, [&](double v) { return std::pow(v, t.gamma); });
    }
    return encoded;
}

double encode(const Transfer& t, double linear) {
    switch (t.kind) {
        case TransferKind::linear: return linear;
        case TransferKind::srgb: return srgb_encode(linear);
        case TransferKind::rec709: return rec709_encode(linear);
        case TransferKind::gamma:
            return odd(linear, [&](double l) { return std::pow(l, 1.0 / t.gamma); });
    }
    return linear;
}

const double* srgb8_to_linear_table_f64() {
    static const std::array<double, 256> table = [] {
        std::array<double, 256> t{};
        for (int i = 0; i < 256; ++i) t[std::size_t(i)] = srgb_decode(i / 255.0);
        return t;
    }();
    return table.data();
}

const float* srgb8_to_linear_table() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        const double* d = srgb8_to_linear_table_f64();
        for (int i = 0; i < 256; ++i) t[std::size_t(i)] = float(d[i]);
        return t;
    }();
    return table.data();
}

std::string_view to_string(TransferKind kind) {
    switch (kind) {
        case TransferKind::linear: return "linear";
        case TransferKind::srgb: return "srgb";
        case TransferKind::rec709: return "rec709";
        case TransferKind::gamma: return "gamma";
    }
    return "?";
}

}  // namespace imgtool::color
