// Error statistics between two images: MSE, PSNR and maximum absolute error, overall and per
// channel, in the units of the sample type (peak 255, 65535 or 1.0).
//
// Accuracy: squared differences are formed in double; each row is summed per channel in double
// and the row sums are added to the totals with compensated (Neumaier) summation, so the result
// stays accurate on images of hundreds of megapixels. For integer types every row sum is exact
// (each term is an integer < 2^32) up to rows of 2^21 pixels.
//
// Non-finite float samples: a NaN in either image makes the MSE and PSNR of its channel and the
// overall MSE and PSNR NaN, and makes max_abs_error NaN; nothing is skipped. An infinity facing a
// finite value gives an infinite MSE (PSNR −inf); an infinity facing the same infinity gives NaN
// (inf − inf).
//
// Error rules (shared with ssim): an empty view (0 width or height) in either argument is an
// invalid-argument error; so is a channel count outside 1..4. Views that differ in width, height,
// channels or sample type are a size-mismatch error naming both.
#include "color/core/metrics.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "color/core/image_convert.hpp"

namespace imgtool {

namespace {
std::string describe_view(ConstImageView v) {
    return std::to_string(v.width()) + "x" + std::to_string(v.height()) + " " +
           std::string(layout_name(v.channels())) + " (" + std::to_string(v.channels()) +
           (v.channels() == 1 ? " channel) " : " channels) ") + std::string(to_string(v.type()));
}
}  // namespace

Status check_comparable(ConstImageView a, ConstImageView b, const char* what) {
    for (const ConstImageView* v : {&a, &b}) {
        if (v->empty()) {
            return make_error(ErrorKind::invalid_argument, std::string(what) +
                                                               ": cannot compare an empty image (" +
                                                               std::to_string(v->width()) + "x" +
                                                               std::to_string(v->height()) + ")");
        }
        if (v->channels() < 1 || v->channels() > kMaxChannels) {
            return make_error(
                ErrorKind::invalid_argument,
                std::string(what) + ": unsupported channel count " + std::to_string(v->channels()));
        }
    }
    if (a.width() != b.width() || a.height() != b.height() || a.channels() != b.channels() ||
        a.type() != b.type()) {
        return make_error(
            ErrorKind::size_mismatch,
            std::string(what) + ": images differ: " + describe_view(a) + " vs " + describe_view(b));
    }
    return Status::success();
}


namespace {

// Neumaier's compensated sum.
struct CompensatedSum {
    double sum = 0, comp = 0;
    void add(double x) {
        double t = sum + x;
        if (std::fabs(sum) >= std::fabs(x)) {
            comp += (sum - t) + x;
        } else {
            comp += (x - t) + sum;
        }
        sum = t;
    }
    double value() const { return sum + comp; }
};

}  // namespace

double psnr_from_mse(double mse, double peak) {
    if (mse == 0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(peak * peak / mse);
}

Result<ErrorStats> error_stats(ConstImageView a, ConstImageView b) {
    if (Status s = check_comparable(a, b, "error_stats"); !s) return s.error();

    const int w = a.width(), h = a.height(), ch = a.channels();
    const std::size_t n = std::size_t(w) * ch;
    std::vector<double> ra(n), rb(n);
    std::vector<CompensatedSum> total(ch);
    double row_sum[kMaxChannels];
    double max_abs = 0;
    bool saw_nan = false;

    for (int y = 0; y < h; ++y) {
        load_row_f64(a, y, ra.data());
        load_row_f64(b, y, rb.data());
        for (int c = 0; c < ch; ++c) row_sum[c] = 0;
        for (std::size_t i = 0; i < n; i += ch) {
            for (int c = 0; c < ch; ++c) {
                const double d = ra[i + c] - rb[i + c];
                row_sum[c] += d * d;
                const double ad = std::fabs(d);
                if (ad > max_abs) max_abs = ad;
                if (std::isnan(d)) saw_nan = true;
            }
        }
        for (int c = 0; c < ch; ++c) total[c].add(row_sum[c]);
    }

    ErrorStats st;
    st.peak = sample_peak(a.type());
    const double pixels = double(w) * double(h);
    double all = 0;
    st.channel_mse.resize(ch);
    st.channel_psnr_db.resize(ch);
    for (int c = 0; c < ch; ++c) {
        const double s = total[c].value();
        all += s;
        st.channel_mse[c] = s / pixels;
        st.channel_psnr_db[c] = psnr_from_mse(st.channel_mse[c], st.peak);
    }
    st.mse = all / (pixels * ch);
    st.psnr_db = psnr_from_mse(st.mse, st.peak);
    st.max_abs_error = saw_nan ? std::numeric_limits<double>::quiet_NaN() : max_abs;
    return st;
}

}  // namespace imgtool
