// Adaptive sampling that stops where more samples no longer pay: progressive stratified
// samples per pixel and a stopping rule from their own spread and their neighbours'.
//
// Samples (the progressive jittered construction of Christensen, Kensler and Kilpatrick,
// "Progressive Multi-Jittered Sample Sequences", EGSR 2018, §3): one uniform point in the pixel;
// then, level by level, the grid of strata is refined 2×2 and each stratum of the coarser grid,
// which holds exactly one earlier sample in one of its four sub-strata, receives one jittered
// sample in each of the other three. After level l the 4^l samples are one per stratum of the
// 2^l × 2^l grid, so stopping after any level leaves a properly stratified estimate.
//
// Stopping rule, checked after each level from level 1 (4 samples) on: per channel, the samples
// are mapped to a perceptual scale p = √max(c, 0) (a gamma-2 encoding, close to the sRGB
// curve's response), and the standard error of their mean, s/√n with the sample variance s²,
// is taken relative to the pixel's value: e = s/√n / (p̄ + floor). The floor keeps the target
// finite in the dark. A pixel refines while the largest e of its channels is above the
// threshold, up to the cap of 4^levels samples, a whole level at a time (4, 16, 64, … samples).
// Four samples can all miss a thin feature or an edge that only clips the pixel, and stopping
// on them is biased exactly there; so after level 1 the decision also takes the spread of the
// 3×3 neighbourhood's level-1 samples (within the render tile) as a second estimate of s,
// compared with half the threshold: a pixel next to an edge, a highlight or noise refines even
// when its own four samples agree.
// Smooth shading gives a neighbourhood spread of about the gradient over three pixels, which
// stays below the threshold.
//
// Everything derives from the pixel's own generator (seeded by its position) and the fixed
// tiling, so the image does not depend on the thread count or schedule.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "render/ray/sampling.hpp"
#include "render/scene/vec.hpp"

namespace imgtool::render {

struct AdaptiveSampling {
    // Relative error in p at which a pixel stops. 0.08: the knee of the time-against-error
    // curves of `imgtool bench render` on the shipped scenes (README, "Adaptive sampling").
    double threshold = 0.08;
    int levels = 3;           // cap: 4^levels samples per pixel (1 ≤ levels ≤ 6)
    static constexpr double kFloor = 0.1;
    // The neighbourhood estimate refines a pixel at half the threshold (factors 0.5, 1, 2, 4
    // measured on whitted, bunny, polygons and dof: 0.5 gave the lowest time at equal RMSE).
    static constexpr double kRegionFactor = 0.5;
};

// The running state of one pixel: its generator, sums of the colours and of p and p², and the
// cell of each sample on the finest grid (2^levels per side; x | y << 8).
struct AdaptivePixel {
    Pcg32 rng{0, 0};
    Vec3 sum{0}, psum{0}, psq{0};
    int n = 0, level = 0;            // samples; the grid level being filled (complete at 4^level)
    std::uint16_t* cells = nullptr;       // room for 4^levels entries
    std::uint16_t* lens_cells = nullptr;  // the same for lens points (depth of field), or null

    Vec3 mean() const { return sum / double(n); }
    // max over channels of s/√n / (p̄ + floor), with s² from `psum_`, `psq_` of `m` samples.
    static double relative_error(const Vec3& ps, const Vec3& pq, double m, const Vec3& pmean, double n_self) {
        double worst = 0;
        for (int c = 0; c < 3; ++c) {
            const double mu = ps[c] / m;
            const double var = std::max(0.0, (pq[c] - ps[c] * mu) / (m - 1));
            worst = std::max(worst, std::sqrt(var / n_self) / (pmean[c] + AdaptiveSampling::kFloor));
        }
        return worst;
    }
    Vec3 pmean() const { return psum / double(n); }
    // The error of the pixel's current estimate, relative: from level 2 on, from the change
    // of the p-mean since the previous level (a complete stratified set of its own), scaled
    // by kConvergence (with stratified sampling's rates, N^-3/4 at edges and N^-1/2 for noise,
    // level l's error is about 0.35 to 0.5 of level l − 1's); at level 1, s/√n of the four
    // samples.
    double own_error() const {
        if (level < 2) return relative_error(psum, psq, n, pmean(), n);
        const Vec3 now = pmean(), before = psum_prev / double(n_prev);
        double worst = 0;
        for (int c = 0; c < 3; ++c) {
            worst = std::max(worst, kConvergence * std::abs(now[c] - before[c]) / (now[c] + AdaptiveSampling::kFloor));
        }
        return worst;
    }
    static constexpr double kConvergence = 0.5;
    Vec3 psum_prev{0};  // psum and n when the previous level was complete
    int n_prev = 0;

    // Adds one batch: one new sample in each stratum of the grid one level coarser than the
    // level being filled, in a sub-stratum not yet holding a sample (chosen uniformly among
    // them), so each sample is marginally uniform in its coarse stratum and the mean stays
    // unbiased between levels; three batches complete a level (4^level samples, one per
    // stratum). From nothing: the first uniform sample, then level 1 sample by sample.
    // With `lens_cells` set, the lens points (lu, lv) are stratified the same way on the unit
    // square, and the batch's lens points are paired with its image points by a random
    // permutation (padded stratification: each 2-D pair stratified, the pairing random).
    // sample(u, v, lu, lv) traces image point (pixel + (u, v)) through lens point (lu, lv);
    // `scratch` is reused.
    struct Scratch {
        std::vector<std::uint8_t> occupied;
        std::vector<double> image, lens;
        std::vector<int> order;
    };
    template <class Sample>
    void refine(int levels, Scratch& sc, Sample&& sample) {
        const int fine = 1 << levels;
        auto take = [&](double u, double v, double lu, double lv) {
            cells[n] = std::uint16_t(int(u * fine) | int(v * fine) << 8);
            if (lens_cells) lens_cells[n] = std::uint16_t(int(lu * fine) | int(lv * fine) << 8);
            ++n;
            const Vec3 c = sample(u, v, lu, lv);
            sum += c;
            const Vec3 p{std::sqrt(std::max(c.x, 0.0)), std::sqrt(std::max(c.y, 0.0)), std::sqrt(std::max(c.z, 0.0))};
            psum += p;
            psq += p * p;
        };
        if (n == 0) {
            const double u = rng.uniform(), v = rng.uniform();
            const double lu = lens_cells ? rng.uniform() : 0.5, lv = lens_cells ? rng.uniform() : 0.5;
            take(u, v, lu, lv);
            return;
        }
        if (n == 1 << (2 * level)) {  // the level is complete: start the next one
            psum_prev = psum;
            n_prev = n;
            ++level;
        }
        batch(cells, levels, sc.occupied, sc.image);
        if (!lens_cells) {
            for (std::size_t i = 0; i < sc.image.size(); i += 2) take(sc.image[i], sc.image[i + 1], 0.5, 0.5);
            return;
        }
        batch(lens_cells, levels, sc.occupied, sc.lens);
        const int m = int(sc.image.size() / 2);
        sc.order.resize(std::size_t(m));
        for (int i = 0; i < m; ++i) sc.order[std::size_t(i)] = i;
        for (int i = m - 1; i > 0; --i) {  // Fisher–Yates
            const int j = std::min(i, int(rng.uniform() * (i + 1)));
            std::swap(sc.order[std::size_t(i)], sc.order[std::size_t(j)]);
        }
        for (int i = 0; i < m; ++i) {
            const std::size_t k = std::size_t(sc.order[std::size_t(i)]);
            take(sc.image[2 * std::size_t(i)], sc.image[2 * std::size_t(i) + 1], sc.lens[2 * k], sc.lens[2 * k + 1]);
        }
    }

    // The points of one batch over the samples' cells `at` (n of them) on the grid of `level`.
    // Positions are multiples of 2^-32 divided by a power of two, so u·fine is exact and each
    // sample lies in one sub-cell of its coarse stratum.
    void batch(const std::uint16_t* at, int levels, std::vector<std::uint8_t>& occupied, std::vector<double>& out) {
        const int g = 1 << level, shift = levels - level;
        occupied.assign(std::size_t(g) * std::size_t(g), 0);
        for (int i = 0; i < n; ++i) {
            const int x = (at[i] & 0xFF) >> shift, y = (at[i] >> 8) >> shift;
            occupied[std::size_t(y) * std::size_t(g) + std::size_t(x)] = 1;
        }
        out.clear();
        for (int cy = 0; cy < g; cy += 2) {
            for (int cx = 0; cx < g; cx += 2) {
                int free[4], nfree = 0;
                for (int s = 0; s < 4; ++s) {
                    const int sx = cx + (s & 1), sy = cy + (s >> 1);
                    if (!occupied[std::size_t(sy) * std::size_t(g) + std::size_t(sx)]) free[nfree++] = s;
                }
                const int s = free[std::min(nfree - 1, int(rng.uniform() * nfree))];
                out.push_back((cx + (s & 1) + rng.uniform()) / g);
                out.push_back((cy + (s >> 1) + rng.uniform()) / g);
            }
        }
    }
    bool complete(int levels) const { return n >= 1 << (2 * levels); }
};

// Samples a tile of w×h pixels: pixel(i) is the state of pixel i (row-major, its rng seeded and
// cells set), sample(i, u, v) traces a point of pixel i. All pixels get level 1; then each one
// refines while its own error or (after level 1) its neighbourhood's is above the threshold.
// Returns the refinements made (levels added after level 1).
template <class Sample>
std::uint64_t adaptive_tile(const AdaptiveSampling& a, int w, int h, AdaptivePixel* px,
                            AdaptivePixel::Scratch& occupied, Sample&& sample) {
    const int levels = std::clamp(a.levels, 1, 6);
    for (int i = 0; i < w * h; ++i) {
        while (px[i].n < 4) px[i].refine(levels, occupied, [&](double u, double v, double lu, double lv) { return sample(i, u, v, lu, lv); });
    }
    if (levels == 1) return 0;
    // The level-1 neighbourhood estimate, taken before any pixel refines (so the order of the
    // pixels does not matter).
    std::vector<std::uint8_t> region(std::size_t(w) * std::size_t(h), 0);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            Vec3 ps{0}, pq{0};
            double m = 0;
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                    const AdaptivePixel& q = px[ny * w + nx];
                    ps += q.psum;
                    pq += q.psq;
                    m += q.n;
                }
            }
            const AdaptivePixel& p = px[y * w + x];
            region[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
                AdaptivePixel::relative_error(ps, pq, m, p.pmean(), p.n) > a.threshold * AdaptiveSampling::kRegionFactor;
        }
    }
    std::uint64_t refinements = 0;
    for (int i = 0; i < w * h; ++i) {
        AdaptivePixel& p = px[i];
        bool more = region[std::size_t(i)] || p.own_error() > a.threshold;
        while (more && !p.complete(levels)) {
            // A whole level (three batches) before the next check: stopping between batches
            // measured worse (less even strata, and more chances to stop on samples that agree
            // by chance).
            do {
                p.refine(levels, occupied, [&](double u, double v, double lu, double lv) { return sample(i, u, v, lu, lv); });
            } while (p.n < 1 << (2 * p.level));
            ++refinements;
            more = p.own_error() > a.threshold;
        }
    }
    return refinements;
}

}  // namespace imgtool::render
