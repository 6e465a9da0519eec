// Whole-image colour conversions (image_color.hpp). A conversion is planned once (which decode
// curve, one 3×3 float matrix, which encode curve) and then applied to blocks of kBlock pixels
// held as interleaved float RGB: load → decode → matrix → encode → store. Each stage is a plain
// loop over the block; the stage kind is switched on once per block, never per pixel. Samples are
// stored as float; the matrix and Lab stages compute in double (see apply_matrix).
#include "color/image_color.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <optional>

#include "color/lab.hpp"
#include "color/rgb_space.hpp"
#include "color/core/parallel.hpp"
#include "color/core/sample_type.hpp"
#include "color/transfer.hpp"

namespace imgtool::color {
namespace {

constexpr int kBlock = 256;
constexpr std::uint64_t kThreadMinPixels = std::uint64_t{1} << 16;

enum class Stage : std::uint8_t { none, srgb, rec709, gamma, lab };

struct Endpoint {
    enum Kind : std::uint8_t { rgb, xyz, lab } kind = rgb;
    const RgbSpace* space = nullptr;
    bool u8 = false;  // "srgb8"
};

std::optional<Endpoint> parse(std::string_view name) {
    if (name == "srgb8") return Endpoint{Endpoint::rgb, &rgb_space(ColorSpace::srgb), true};
    if (name == "xyz") return Endpoint{Endpoint::xyz, nullptr, false};
    if (name == "lab") return Endpoint{Endpoint::lab, nullptr, false};
    if (const RgbSpace* s = find_rgb_space(name)) return Endpoint{Endpoint::rgb, s, false};
    return std::nullopt;
}

bool same_xy(Chromaticity a, Chromaticity b) {
    return std::fabs(a.x - b.x) < 1e-9 && std::fabs(a.y - b.y) < 1e-9;
}

bool same_primaries(const RgbPrimaries& a, const RgbPrimaries& b) {
    return same_xy(a.red, b.red) && same_xy(a.green, b.green) &&
           same_xy(a.blue, b.blue) && same_xy(a.white, b.white);
}

// Linear RGB → XYZ relative to D65 (Bradford from the space's own white when it differs).
Mat3 to_xyz_d65(const RgbSpace& s) {
    if (same_xy(s.primaries.white, kWhiteD65)) return s.to_xyz;
    return bradford(s.primaries.white, kWhiteD65) * s.to_xyz;
}

Stage stage_of(const Transfer& t) {
    switch (t.kind) {
        case TransferKind::linear: return Stage::none;
        case TransferKind::srgb: return Stage::srgb;
        case TransferKind::rec709: return Stage::rec709;
        case TransferKind::gamma: return Stage::gamma;
    }
    return Stage::none;
}

struct Plan {
    Stage decode = Stage::none, encode = Stage::none;
    float decode_gamma = 1, encode_inv_gamma = 1;
    bool u8_in = false, u8_out = false;
    std::array<float, 256> u8_table{};  // code → linear value, used for uint8 input
    bool has_matrix = false;
    double m[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double white[3] = {1, 1, 1};  // Lab reference white (D65) XYZ
};

// ---- decode stages (encoded → linear), in place on n values --------------------------------

void decode_srgb(float* v, int n) {
    for (int i = 0; i < n; ++i) {
        const float a = std::fabs(v[i]);
        const float r = a <= float(kSrgbDecodeKnee)
                            ? a * float(1 / kSrgbSlope)
                            : std::pow((a + float(kSrgbOffset)) * float(1 / kSrgbScale),
                                       float(kSrgbExponent));
        v[i] = std::copysign(r, v[i]);
    }
}

void decode_rec709(float* v, int n) {
    constexpr float knee = float(4.5 * kRec709Beta), off = float(kRec709Alpha - 1);
    for (int i = 0; i < n; ++i) {
        const float a = std::fabs(v[i]);
        const float r = a < knee ? a * float(1 / 4.5)
                                 : std::pow((a + off) * float(1 / kRec709Alpha), float(1 / 0.45));
        v[i] = std::copysign(r, v[i]);
    }
}

void decode_gamma(float* v, int n, float g) {
    for (int i = 0; i < n; ++i) v[i] = std::copysign(std::pow(std::fabs(v[i]), g), v[i]);
}

// L*a*b* → XYZ (CIE 15:2004 8.2.1, inverse), on n pixels, computed in double.
void lab_to_xyz_block(float* v, int n, const double* w) {
    constexpr double d = 6.0 / 29.0, k = 3 * (6.0 / 29.0) * (6.0 / 29.0), c = 4.0 / 29.0;
    for (int i = 0; i < n; ++i) {
        const double fy = (double(v[3 * i]) + 16) * (1.0 / 116);
        const double fx = fy + double(v[3 * i + 1]) * (1.0 / 500);
        const double fz = fy - double(v[3 * i + 2]) * (1.0 / 200);
        v[3 * i] = float(w[0] * (fx > d ? fx * fx * fx : k * (fx - c)));
        v[3 * i + 1] = float(w[1] * (fy > d ? fy * fy * fy : k * (fy - c)));
        v[3 * i + 2] = float(w[2] * (fz > d ? fz * fz * fz : k * (fz - c)));
    }
}

// ---- encode stages (linear → encoded) ------------------------------------------------------

void encode_srgb(float* v, int n) {
    for (int i = 0; i < n; ++i) {
        const float a = std::fabs(v[i]);
        const float r = a <= float(kSrgbEncodeKnee)
                            ? a * float(kSrgbSlope)
                            : float(kSrgbScale) * std::pow(a, float(1 / kSrgbExponent)) -
                                  float(kSrgbOffset);
        v[i] = std::copysign(r, v[i]);
    }
}

void encode_rec709(float* v, int n) {
    for (int i = 0; i < n; ++i) {
        const float a = std::fabs(v[i]);
        const float r = a < float(kRec709Beta)
                            ? a * 4.5f
                            : float(kRec709Alpha) * std::pow(a, 0.45f) - float(kRec709Alpha - 1);
        v[i] = std::copysign(r, v[i]);
    }
}

// f(t) of CIE L*a*b*: t^(1/3) above (6/29)³, else t / (3 (6/29)²) + 4/29.
// The cube root without division or library call, so the loop vectorises: r ≈ t^(−1/3) from the
// float exponent bits (bits(r) = 0x54a2fa8c − bits(t)/3, error < 4 %), four Newton steps
// r ← r (4 − t r³) / 3 (each squares the error: 4e-2 → 3e-3 → 2e-5 → 1e-9 → double rounding),
// then t^(1/3) = t r². The root is taken of max(t, (6/29)³), whose result is only used above
// the knee (tiny t would make r³ overflow); t ≤ 0 and NaN take the linear side (NaN stays NaN),
// +Inf is passed through.
inline double lab_f(double t) {
    constexpr double d3 = (6.0 / 29) * (6.0 / 29) * (6.0 / 29);
    constexpr double k = 1.0 / (3 * (6.0 / 29) * (6.0 / 29)), c = 4.0 / 29;
    const double tc = t > d3 ? t : d3;
    const float tf = float(tc);
    std::int32_t bits;
    std::memcpy(&bits, &tf, 4);
    bits = 0x54a2fa8c - std::int32_t(float(bits) * (1.0f / 3));
    float rf;
    std::memcpy(&rf, &bits, 4);
    double r = rf;
    for (int step = 0; step < 4; ++step) r = r * (4 - tc * r * r * r) * (1.0 / 3);
    double y = tc * r * r;
    y = tc == double(INFINITY) ? tc : y;
    return t > d3 ? y : t * k + c;
}

// XYZ → L*a*b*, in double: a* = 500 (f(X) − f(Y)) cancels, and float would lose 1e-4 there.
// Three flat passes (scale, f, combine) so that the f pass vectorises.
void xyz_to_lab_block(float* v, int n, const double* w) {
    alignas(64) double f[3 * kBlock];
    const double ix = 1 / w[0], iy = 1 / w[1], iz = 1 / w[2];
    for (int i = 0; i < n; ++i) {
        f[3 * i] = v[3 * i] * ix;
        f[3 * i + 1] = v[3 * i + 1] * iy;
        f[3 * i + 2] = v[3 * i + 2] * iz;
    }
    for (int i = 0; i < 3 * n; ++i) f[i] = lab_f(f[i]);
    for (int i = 0; i < n; ++i) {
        const double fx = f[3 * i], fy = f[3 * i + 1], fz = f[3 * i + 2];
        v[3 * i] = float(116 * fy - 16);
        v[3 * i + 1] = float(500 * (fx - fy));
        v[3 * i + 2] = float(200 * (fy - fz));
    }
}

// The matrix in double: colour matrices have entries up to 3.2 of both signs, and a float
// product loses up to 3e-7 absolute where the terms cancel (then ×12.92 by the sRGB curve).
void apply_matrix(float* v, int n, const double* m) {
    for (int i = 0; i < n; ++i) {
        const double r = v[3 * i], g = v[3 * i + 1], b = v[3 * i + 2];
        v[3 * i] = float(m[0] * r + m[1] * g + m[2] * b);
        v[3 * i + 1] = float(m[3] * r + m[4] * g + m[5] * b);
        v[3 * i + 2] = float(m[6] * r + m[7] * g + m[8] * b);
    }
}

// ---- one row -------------------------------------------------------------------------------

void convert_row(const Plan& p, ConstImageView src, ImageView dst, int y) {
    alignas(64) float v[3 * kBlock];
    alignas(64) float alpha[kBlock];
    const int ch = src.channels();
    const bool a = ch == 4;
    for (int x0 = 0; x0 < src.width(); x0 += kBlock) {
        const int n = std::min(kBlock, src.width() - x0);
        // load: samples → [0, 1] floats; uint8 → linear through the table
        bool decoded = false;
        switch (src.type()) {
            case SampleType::uint8: {
                const std::uint8_t* s = src.row_as<std::uint8_t>(y) + std::size_t(x0) * ch;
                for (int i = 0; i < n; ++i)
                    for (int c = 0; c < 3; ++c) v[3 * i + c] = p.u8_table[s[ch * i + c]];
                if (a)
                    for (int i = 0; i < n; ++i) alpha[i] = u8_to_float(s[4 * i + 3]);
                decoded = true;
                break;
            }
            case SampleType::uint16: {
                const std::uint16_t* s = src.row_as<std::uint16_t>(y) + std::size_t(x0) * ch;
                for (int i = 0; i < n; ++i)
                    for (int c = 0; c < 3; ++c) v[3 * i + c] = u16_to_float(s[ch * i + c]);
                if (a)
                    for (int i = 0; i < n; ++i) alpha[i] = u16_to_float(s[4 * i + 3]);
                break;
            }
            case SampleType::float32: {
                const float* s = src.row_as<float>(y) + std::size_t(x0) * ch;
                for (int i = 0; i < n; ++i)
                    for (int c = 0; c < 3; ++c) v[3 * i + c] = s[ch * i + c];
                if (a)
                    for (int i = 0; i < n; ++i) alpha[i] = s[4 * i + 3];
                break;
            }
        }
        if (!decoded) {
            switch (p.decode) {
                case Stage::none: break;
                case Stage::srgb: decode_srgb(v, 3 * n); break;
                case Stage::rec709: decode_rec709(v, 3 * n); break;
                case Stage::gamma: decode_gamma(v, 3 * n, p.decode_gamma); break;
                case Stage::lab: lab_to_xyz_block(v, n, p.white); break;
            }
        }
        if (p.has_matrix) apply_matrix(v, n, p.m);
        switch (p.encode) {
            case Stage::none: break;
            case Stage::srgb: encode_srgb(v, 3 * n); break;
            case Stage::rec709: encode_rec709(v, 3 * n); break;
            case Stage::gamma: decode_gamma(v, 3 * n, p.encode_inv_gamma); break;
            case Stage::lab: xyz_to_lab_block(v, n, p.white); break;
        }
        if (p.u8_out) {
            std::uint8_t* d = dst.row_as<std::uint8_t>(y) + std::size_t(x0) * ch;
            for (int i = 0; i < n; ++i)
                for (int c = 0; c < 3; ++c) d[ch * i + c] = float_to_u8(v[3 * i + c]);
            if (a)
                for (int i = 0; i < n; ++i) d[4 * i + 3] = float_to_u8(alpha[i]);
        } else {
            float* d = dst.row_as<float>(y) + std::size_t(x0) * ch;
            for (int i = 0; i < n; ++i)
                for (int c = 0; c < 3; ++c) d[ch * i + c] = v[3 * i + c];
            if (a)
                for (int i = 0; i < n; ++i) d[4 * i + 3] = alpha[i];
        }
    }
}

std::string known_names() {
    std::string list;
    for (const std::string& n : image_color_space_names()) list += (list.empty() ? "" : ", ") + n;
    return list;
}

}  // namespace

std::vector<std::string> image_color_space_names() {
    std::vector<std::string> names{"srgb8"};
    for (const RgbSpace& s : rgb_spaces()) names.emplace_back(s.name);
    names.emplace_back("xyz");
    names.emplace_back("lab");
    return names;
}

bool is_image_color_space(std::string_view name) { return parse(name).has_value(); }

ColorSpace color_space_tag(std::string_view name) {
    if (name == "srgb8") return ColorSpace::srgb;
    return parse_color_space(name).value_or(ColorSpace::unknown);
}

namespace {

Result<Plan> make_plan(ConstImageView src, std::string_view from, std::string_view to) {
    const auto f = parse(from), t = parse(to);
    for (auto [e, name] : {std::pair{f, from}, std::pair{t, to}}) {
        if (!e) {
            return make_error(ErrorKind::invalid_argument,
                              "unknown colour space '" + std::string(name) + "' (known: " +
                                  known_names() + ")");
        }
    }
    if (src.channels() != 3 && src.channels() != 4) {
        return make_error(ErrorKind::invalid_argument,
                          "colour conversion needs an RGB or RGBA image, not " +
                              std::to_string(src.channels()) + " channel(s)");
    }
    if (f->u8 && src.type() != SampleType::uint8) {
        return make_error(ErrorKind::invalid_argument,
                          "srgb8 needs 8-bit samples; this image holds " +
                              std::string(to_string(src.type())) + " (use --from srgb)");
    }
    if (f->kind == Endpoint::lab && src.type() != SampleType::float32) {
        return make_error(ErrorKind::invalid_argument, "lab input needs float samples");
    }

    Plan p;
    const Vec3 w = xy_to_xyz(kWhiteD65);
    for (int c = 0; c < 3; ++c) p.white[c] = w[std::size_t(c)];
    if (f->kind == Endpoint::rgb) {
        p.decode = stage_of(f->space->transfer);
        p.decode_gamma = float(f->space->transfer.gamma);
    } else if (f->kind == Endpoint::lab) {
        p.decode = Stage::lab;
    }
    if (t->kind == Endpoint::rgb) {
        p.encode = stage_of(t->space->transfer);
        p.encode_inv_gamma = float(1 / t->space->transfer.gamma);
    } else if (t->kind == Endpoint::lab) {
        p.encode = Stage::lab;
    }
    p.u8_out = t->u8;
    for (int i = 0; i < 256; ++i) {
        const double code = i / 255.0;
        p.u8_table[std::size_t(i)] =
            f->kind == Endpoint::rgb ? float(decode(f->space->transfer, code)) : float(code);
    }

    // The one matrix, composed in double and rounded to float once.
    Mat3 m = Mat3::identity();
    if (f->kind == Endpoint::rgb && t->kind == Endpoint::rgb) {
        if (!same_primaries(f->space->primaries, t->space->primaries)) {
            m = rgb_to_rgb_matrix(*f->space, *t->space);
        }
    } else if (f->kind == Endpoint::rgb) {
        m = to_xyz_d65(*f->space);
    } else if (t->kind == Endpoint::rgb) {
        m = inverse(to_xyz_d65(*t->space));
    }
    p.has_matrix = max_abs_difference(m, Mat3::identity()) != 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) p.m[3 * i + j] = m[i][j];
    return p;
}

// Rows in blocks of about kThreadMinPixels / 4 pixels (color/core/parallel.hpp); every row is
// converted on its own, so the output does not depend on the thread count.
void run(const Plan& p, ConstImageView src, ImageView dst, const ImageColorOptions& options) {
    int threads = options.threads;
    if (threads <= 0 && src.pixel_count() < kThreadMinPixels) threads = 1;
    const std::size_t rows_per_block =
        std::max<std::size_t>(1, std::size_t(kThreadMinPixels / 4) / std::size_t(std::max(1, src.width())));
    parallel_for(std::size_t(src.height()), threads, rows_per_block, [&](std::size_t y0, std::size_t y1) {
        for (std::size_t y = y0; y < y1; ++y) convert_row(p, src, dst, int(y));
    });
}

}  // namespace

Status convert_image_into(ConstImageView src, ImageView dst, std::string_view from,
                          std::string_view to, const ImageColorOptions& options) {
    auto plan = make_plan(src, from, to);
    if (!plan) return plan.error();
    const SampleType type = plan->u8_out ? SampleType::uint8 : SampleType::float32;
    if (dst.width() != src.width() || dst.height() != src.height() ||
        dst.channels() != src.channels() || dst.type() != type) {
        return make_error(ErrorKind::size_mismatch,
                          "the destination must have the source's size and channels and " +
                              std::string(to_string(type)) + " samples");
    }
    run(*plan, src, dst, options);
    return {};
}

Result<Image> convert_image(ConstImageView src, std::string_view from, std::string_view to,
                            const ImageColorOptions& options) {
    auto plan = make_plan(src, from, to);
    if (!plan) return plan.error();
    auto out = Image::create(src.width(), src.height(), src.channels(),
                             plan->u8_out ? SampleType::uint8 : SampleType::float32,
                             color_space_tag(to), ImageLimits{UINT64_MAX});
    if (!out) return out.error();
    run(*plan, src, out->view(), options);
    return out;
}

}  // namespace imgtool::color
