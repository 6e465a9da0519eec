// Mean SSIM (Wang, Bovik, Sheikh, Simoncelli, "Image quality assessment: from error visibility
// to structural similarity", IEEE TIP 2004), following the reference ssim_index.m:
//
//   * computed on luma: Y' = 0.299 R + 0.587 G + 0.114 B of the stored values for 3/4-channel
//     images (alpha ignored), channel 0 for 1/2-channel images; in double, never rounded;
//   * 11×11 Gaussian window, σ = 1.5, weights normalised to sum 1;
//   * K1 = 0.01, K2 = 0.03, L = sample_peak(type), C1 = (K1·L)², C2 = (K2·L)²;
//   * local statistics in "valid" mode: only the (W−10)×(H−10) positions where the whole window
//     fits; SSIM = ((2 μa μb + C1)(2 σab + C2)) / ((μa² + μb² + C1)(σa² + σb² + C2)), with
//     σa² = E[a²] − μa² etc. as in the reference; the result is the mean of that map.
//
// An image narrower (shorter) than 11 pixels uses a window of its own width (height) in that
// direction: the Gaussian of σ = 1.5 sampled at the n pixel centres symmetrically about the
// window's centre, i.e. exp(−(i − (n−1)/2)² / (2σ²)), i = 0..n−1, renormalised to sum 1. For odd n
// these are exactly the centre n taps of the 11-tap window; for even n the samples sit at
// half-integer offsets, so the window stays symmetric. The map then has one position in that
// direction.
//
// The 2-D window is the outer product of two 1-D windows, so it is applied separably: each luma
// row's five fields (a, b, a², b², ab) are filtered horizontally as the row is read, kept in a
// ring of window-height rows, and filtered vertically to produce one row of the SSIM map. Memory
// is O(window height × width); all arithmetic is double.
//
// Errors as for error_stats: empty images or bad channel counts are invalid-argument errors;
// differing width, height, channels or sample type is a size-mismatch error.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "color/core/image_convert.hpp"
#include "color/core/metrics.hpp"

namespace imgtool {

namespace {

constexpr int kWindow = 11;
constexpr double kSigma = 1.5;
constexpr double kK1 = 0.01;
constexpr double kK2 = 0.03;
constexpr double kLumaR = 0.299, kLumaG = 0.587, kLumaB = 0.114;
constexpr int kFields = 5;  // a, b, a², b², ab

// The 1-D window of n ≤ 11 taps, normalised to sum 1.
std::vector<double> gaussian_taps(int n) {
    std::vector<double> g(n);
    const double centre = (n - 1) / 2.0;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const double d = i - centre;
        g[i] = std::exp(-(d * d) / (2 * kSigma * kSigma));
        sum += g[i];
    }
    for (double& v : g) v /= sum;
    return g;
}

// Luma of row y into out[0..width).
void load_luma(ConstImageView v, int y, std::vector<double>& tmp, double* out) {
    load_row_f64(v, y, tmp.data());
    const int ch = v.channels();
    const int w = v.width();
    if (ch >= 3) {
        for (int x = 0; x < w; ++x) {
            const double* p = &tmp[std::size_t(x) * ch];
            out[x] = kLumaR * p[0] + kLumaG * p[1] + kLumaB * p[2];
        }
    } else {
        for (int x = 0; x < w; ++x) out[x] = tmp[std::size_t(x) * ch];
    }
}

}  // namespace

Result<double> ssim(ConstImageView a, ConstImageView b) {
    if (Status s = check_comparable(a, b, "ssim"); !s) return s.error();

    const int w = a.width(), h = a.height();
    const int nx = w < kWindow ? w : kWindow;
    const int ny = h < kWindow ? h : kWindow;
    const std::vector<double> gx = gaussian_taps(nx);
    const std::vector<double> gy = gaussian_taps(ny);
    const int ow = w - nx + 1;  // valid-mode map size
    const int oh = h - ny + 1;

    const double peak = sample_peak(a.type());
    const double c1 = (kK1 * peak) * (kK1 * peak);
    const double c2 = (kK2 * peak) * (kK2 * peak);

    std::vector<double> tmp(std::size_t(w) * a.channels());
    std::vector<double> la(w), lb(w);
    // ring[((slot · kFields) + field) · ow + x]: horizontally filtered fields of one input row.
    std::vector<double> ring(std::size_t(ny) * kFields * ow);
    std::vector<double> vert(std::size_t(kFields) * ow);  // vertically filtered fields
    auto field_row = [&](int slot, int field) {
        return &ring[(std::size_t(slot) * kFields + field) * ow];
    };

    double total = 0, comp = 0;  // Neumaier sum of the map-row sums
    for (int y = 0; y < h; ++y) {
        load_luma(a, y, tmp, la.data());
        load_luma(b, y, tmp, lb.data());

        // Horizontal pass into ring slot y mod ny.
        const int slot = y % ny;
        double* fa = field_row(slot, 0);
        double* fb = field_row(slot, 1);
        double* faa = field_row(slot, 2);
        double* fbb = field_row(slot, 3);
        double* fab = field_row(slot, 4);
        for (int x = 0; x < ow; ++x) {
            double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
            const double* pa = &la[x];
            const double* pb = &lb[x];
            for (int i = 0; i < nx; ++i) {
                const double g = gx[i], va = pa[i], vb = pb[i];
                sa += g * va;
                sb += g * vb;
                saa += g * (va * va);
                sbb += g * (vb * vb);
                sab += g * (va * vb);
            }
            fa[x] = sa;
            fb[x] = sb;
            faa[x] = saa;
            fbb[x] = sbb;
            fab[x] = sab;
        }
        if (y < ny - 1) continue;

        // Vertical pass over input rows y−ny+1 .. y (ring slots in that order): one map row.
        const int first = y - ny + 1;
        std::fill(vert.begin(), vert.end(), 0.0);
        for (int j = 0; j < ny; ++j) {
            const int s = (first + j) % ny;
            const double g = gy[j];
            for (int k = 0; k < kFields; ++k) {
                const double* src = field_row(s, k);
                double* dst = &vert[std::size_t(k) * ow];
                for (int x = 0; x < ow; ++x) dst[x] += g * src[x];
            }
        }
        const double* mu_a = &vert[0];
        const double* mu_b = &vert[std::size_t(1) * ow];
        const double* e_aa = &vert[std::size_t(2) * ow];
        const double* e_bb = &vert[std::size_t(3) * ow];
        const double* e_ab = &vert[std::size_t(4) * ow];
        double row_sum = 0;
        for (int x = 0; x < ow; ++x) {
            const double var_a = e_aa[x] - mu_a[x] * mu_a[x];
            const double var_b = e_bb[x] - mu_b[x] * mu_b[x];
            const double cov = e_ab[x] - mu_a[x] * mu_b[x];
            const double num = (2 * mu_a[x] * mu_b[x] + c1) * (2 * cov + c2);
            const double den = (mu_a[x] * mu_a[x] + mu_b[x] * mu_b[x] + c1) * (var_a + var_b + c2);
            row_sum += num / den;
        }
        const double t = total + row_sum;
        comp +=
            std::fabs(total) >= std::fabs(row_sum) ? (total - t) + row_sum : (row_sum - t) + total;
        total = t;
    }
    return (total + comp) / (double(ow) * double(oh));
}

}  // namespace imgtool
