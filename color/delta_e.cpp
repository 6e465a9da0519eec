#include "color/delta_e.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "color/core/image_convert.hpp"
#include "color/lab.hpp"
#include "color/core/metrics.hpp"

namespace imgtool::color {
namespace {

constexpr double kPi = std::numbers::pi;
double deg(double rad) { return rad * 180 / kPi; }
double rad(double deg) { return deg * kPi / 180; }

}  // namespace

double delta_e76(const Vec3& a, const Vec3& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
}

double delta_e94(const Vec3& a, const Vec3& b) {
    const double c1 = std::hypot(a[1], a[2]), c2 = std::hypot(b[1], b[2]);
    const double dl = a[0] - b[0], dc = c1 - c2;
    const double da = a[1] - b[1], db = a[2] - b[2];
    const double dh2 = std::max(0.0, da * da + db * db - dc * dc);  // ΔH² = Δa² + Δb² − ΔC²
    const double sc = 1 + 0.045 * c1, sh = 1 + 0.015 * c1;
    return std::sqrt(dl * dl + (dc / sc) * (dc / sc) + dh2 / (sh * sh));
}

// Sharma, Wu & Dalal (2005), "The CIEDE2000 color-difference formula: implementation notes",
// equations (2)–(21); the comments give the equation numbers.
double delta_e2000(const Vec3& lab1, const Vec3& lab2, double kL, double kC, double kH) {
    const double L1 = lab1[0], a1 = lab1[1], b1 = lab1[2];
    const double L2 = lab2[0], a2 = lab2[1], b2 = lab2[2];
    const double C1 = std::hypot(a1, b1), C2 = std::hypot(a2, b2);  // (2)
    const double Cbar = (C1 + C2) / 2;                                // (3)
    const double Cbar7 = std::pow(Cbar, 7);
    const double G = 0.5 * (1 - std::sqrt(Cbar7 / (Cbar7 + std::pow(25.0, 7))));  // (4)
    const double a1p = (1 + G) * a1, a2p = (1 + G) * a2;                          // (5)
    const double C1p = std::hypot(a1p, b1), C2p = std::hypot(a2p, b2);            // (6)
    auto hue = [](double b, double ap) {                                          // (7)
        if (b == 0 && ap == 0) return 0.0;
        double h = deg(std::atan2(b, ap));
        return h < 0 ? h + 360 : h;
    };
    const double h1p = hue(b1, a1p), h2p = hue(b2, a2p);

    const double dLp = L2 - L1;  // (8)
    const double dCp = C2p - C1p;  // (9)
    double dhp = 0;                // (10)
    if (C1p * C2p != 0) {
        dhp = h2p - h1p;
        if (dhp > 180) dhp -= 360;
        else if (dhp < -180) dhp += 360;
    }
    const double dHp = 2 * std::sqrt(C1p * C2p) * std::sin(rad(dhp / 2));  // (11)

    const double Lbarp = (L1 + L2) / 2;     // (12)
    const double Cbarp = (C1p + C2p) / 2;   // (13)
    double hbarp = h1p + h2p;               // (14)
    if (C1p * C2p != 0) {
        if (std::fabs(h1p - h2p) <= 180) hbarp = (h1p + h2p) / 2;
        else if (h1p + h2p < 360) hbarp = (h1p + h2p + 360) / 2;
        else hbarp = (h1p + h2p - 360) / 2;
    }
    const double T = 1 - 0.17 * std::cos(rad(hbarp - 30)) + 0.24 * std::cos(rad(2 * hbarp)) +
                     0.32 * std::cos(rad(3 * hbarp + 6)) -
                     0.20 * std::cos(rad(4 * hbarp - 63));  // (15)
    const double dtheta = 30 * std::exp(-((hbarp - 275) / 25) * ((hbarp - 275) / 25));  // (16)
    const double Cbarp7 = std::pow(Cbarp, 7);
    const double Rc = 2 * std::sqrt(Cbarp7 / (Cbarp7 + std::pow(25.0, 7)));            // (17)
    const double Lm = (Lbarp - 50) * (Lbarp - 50);
    const double Sl = 1 + 0.015 * Lm / std::sqrt(20 + Lm);  // (18)
    const double Sc = 1 + 0.045 * Cbarp;                    // (19)
    const double Sh = 1 + 0.015 * Cbarp * T;                // (20)
    const double Rt = -std::sin(rad(2 * dtheta)) * Rc;      // (21)

    const double tl = dLp / (kL * Sl), tc = dCp / (kC * Sc), th = dHp / (kH * Sh);
    return std::sqrt(tl * tl + tc * tc + th * th + Rt * tc * th);  // (22)
}

Result<DeltaEStats> delta_e2000_stats(ConstImageView a, ConstImageView b) {
    if (Status s = check_comparable(a, b, "delta-e"); !s) return s.error();
    if (a.channels() < 3)
        return make_error(ErrorKind::invalid_argument,
                          "delta-e: CIEDE2000 needs RGB images (3 or 4 channels)");
    DeltaEStats st;
    st.pixels = std::size_t(a.width()) * std::size_t(a.height());
    std::vector<double> de;
    de.reserve(st.pixels);
    std::vector<float> ra(std::size_t(a.width()) * std::size_t(a.channels())), rb(ra.size());
    double sum = 0;
    const bool u8 = a.type() == SampleType::uint8;  // exact table path for 8-bit sRGB
    for (int y = 0; y < a.height(); ++y) {
        if (!u8) {
            load_row_normalized(a, y, ra.data());
            load_row_normalized(b, y, rb.data());
        }
        const auto* pa = reinterpret_cast<const std::uint8_t*>(a.row(y));
        const auto* pb = reinterpret_cast<const std::uint8_t*>(b.row(y));
        for (int x = 0; x < a.width(); ++x) {
            const std::size_t i = std::size_t(x) * std::size_t(a.channels());
            const double d =
                u8 ? delta_e2000(srgb8_to_lab(pa[i], pa[i + 1], pa[i + 2]),
                                 srgb8_to_lab(pb[i], pb[i + 1], pb[i + 2]))
                   : delta_e2000(srgb_to_lab({ra[i], ra[i + 1], ra[i + 2]}),
                                 srgb_to_lab({rb[i], rb[i + 1], rb[i + 2]}));
            de.push_back(d);
            sum += d;
            st.max = std::max(st.max, d);
        }
    }
    if (de.empty()) return st;
    st.mean = sum / double(de.size());
    // 95th percentile: the nearest-rank value ⌈0.95 n⌉ (1-based).
    const std::size_t rank = std::size_t(std::ceil(0.95 * double(de.size())));
    std::nth_element(de.begin(), de.begin() + std::ptrdiff_t(rank - 1), de.end());
    st.p95 = de[rank - 1];
    return st;
}

}  // namespace imgtool::color
