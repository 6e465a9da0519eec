// Image quality metrics between two images of equal size and channel count: MSE, PSNR (overall
// and per channel, peak from the sample type), maximum absolute error, and SSIM on luma
// (Wang, Bovik, Sheikh, Simoncelli 2004: 11×11 Gaussian window, σ = 1.5, K1 = 0.01, K2 = 0.03).
#pragma once

#include <vector>

#include "color/core/image.hpp"

namespace imgtool {

struct ErrorStats {
    // A NaN sample makes its channel's and the overall MSE/PSNR and max_abs_error NaN.
    double mse = 0;                      // mean over all samples, in units of the sample type
    double psnr_db = 0;                  // 10·log10(peak² / mse); +inf when mse == 0
    double max_abs_error = 0;            // largest |a − b| over all samples
    std::vector<double> channel_mse;     // per channel
    std::vector<double> channel_psnr_db; // per channel
    double peak = 0;                     // 255, 65535 or 1.0
};

// The precondition of every two-image metric: both views non-empty with 1..4 channels
// (invalid-argument otherwise) and equal in width, height, channels and sample type
// (size-mismatch naming both otherwise). `what` prefixes the message.
Status check_comparable(ConstImageView a, ConstImageView b, const char* what);

// PSNR in dB for a given MSE and peak; +inf for mse == 0.
double psnr_from_mse(double mse, double peak);

// MSE, PSNR and max error. Both views must agree in width, height, channels and sample type
// (size-mismatch error otherwise).
Result<ErrorStats> error_stats(ConstImageView a, ConstImageView b);

// Mean SSIM over the luma of both images (BT.601 Y' of RGB, the single channel of grey; alpha
// ignored), with the dynamic range L = the sample type's peak. The window is applied in "valid"
// mode as in Wang's reference ssim_index.m; an image smaller than 11 pixels in a direction uses
// a window truncated to its size (weights renormalised).
Result<double> ssim(ConstImageView a, ConstImageView b);

}  // namespace imgtool
