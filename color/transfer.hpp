// Transfer functions (opto-electronic encodings) between linear light and encoded values.
//   sRGB (IEC 61966-2-1:1999, 5.2): V = 12.92 L for L ≤ 0.0031308, else 1.055 L^(1/2.4) − 0.055;
//     decode: L = V / 12.92 for V ≤ 0.04045, else ((V + 0.055) / 1.055)^2.4.
//   Rec.709 OETF (ITU-R BT.709-6, 1.2): V = 4.5 L for L < β, else α L^0.45 − (α − 1), with the
//     exact α, β of BT.2020-2 Table 4 (BT.709 prints them rounded to 1.099 / 0.018).
//   Pure gamma: V = L^(1/γ).
// Behaviour outside [0, 1] (documented, tested): the curves are extended as odd functions,
// f(−x) = −f(x), so negative (out-of-gamut) values survive a round trip; values above 1 follow
// the same formula. NaN stays NaN; +Inf stays +Inf and −Inf stays −Inf.
#pragma once

#include <cstdint>
#include <string_view>

namespace imgtool::color {

enum class TransferKind : std::uint8_t { linear, srgb, rec709, gamma };

struct Transfer {
    TransferKind kind = TransferKind::linear;
    double gamma = 1.0;  // used by TransferKind::gamma only

    static constexpr Transfer linear() { return {TransferKind::linear, 1.0}; }
    static constexpr Transfer srgb() { return {TransferKind::srgb, 1.0}; }
    static constexpr Transfer rec709() { return {TransferKind::rec709, 1.0}; }
    static constexpr Transfer pure_gamma(double g) { return {TransferKind::gamma, g}; }
};

// sRGB constants, exactly as the standard gives them.
inline constexpr double kSrgbDecodeKnee = 0.04045;
inline constexpr double kSrgbEncodeKnee = 0.0031308;
inline constexpr double kSrgbSlope = 12.92;
inline constexpr double kSrgbExponent = 2.4;
inline constexpr double kSrgbScale = 1.055;
inline constexpr double kSrgbOffset = 0.055;
inline constexpr double kRec709Alpha = 1.09929682680944;
inline constexpr double kRec709Beta = 0.018053968510807;

double srgb_encode(double linear);
double srgb_decode(double encoded);
float srgb_encode(float linear);
float srgb_decode(float encoded);
// The same curve limited to [0, 1]: values ≤ 0 and NaN give 0, values ≥ 1 give exactly 1 (for
// renderers writing display values and decoders of integer texels, which want no extension).
double srgb_encode_clamped(double linear);
double srgb_decode_clamped(double encoded);
double rec709_encode(double linear);
double rec709_decode(double encoded);

// Encoded → linear and back for any Transfer.
double decode(const Transfer& t, double encoded);
double encode(const Transfer& t, double linear);

// The exact linear value of each 8-bit sRGB code, (code/255) decoded, as float and double.
const float* srgb8_to_linear_table();
const double* srgb8_to_linear_table_f64();

std::string_view to_string(TransferKind kind);

}  // namespace imgtool::color
