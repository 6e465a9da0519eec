// k-means palette refinement: Lloyd's iterations on the weighted distinct colours with
// Hamerly's bounds ("Making k-means even faster", SDM 2010). For point x assigned to centre a:
// u ≥ d(x, c_a) and l ≤ d(x, c_j) for every j ≠ a; after the centres move by δ_j, u grows by
// δ_a and l shrinks by max δ. If u ≤ max(l, s_a), with s_a half the distance from c_a to its
// nearest other centre, c_a is still the nearest centre and the point is skipped.
#include <cmath>
#include <limits>

#include "quantize/palette_methods.hpp"
#include "color/core/parallel.hpp"

namespace imgtool::quantize {

namespace {

// Structure of arrays of the centres, so the distance loop vectorizes.
struct Centres {
    int k = 0;
    std::vector<float> c[4];
    explicit Centres(const std::vector<Point>& pts) : k(int(pts.size())) {
        for (int d = 0; d < 4; ++d) {
            c[d].resize(pts.size());
            for (int j = 0; j < k; ++j) c[d][std::size_t(j)] = pts[std::size_t(j)][d];
        }
    }
};

// Nearest and second-nearest squared distances to all centres; `scratch` holds k floats.
void scan(const Centres& cs, const Point& x, float* scratch, int& best, float& d1, float& d2) {
    const float* c0 = cs.c[0].data();
    const float* c1 = cs.c[1].data();
    const float* c2 = cs.c[2].data();
    const float* c3 = cs.c[3].data();
    const float x0 = x[0], x1 = x[1], x2 = x[2], x3 = x[3];
    for (int j = 0; j < cs.k; ++j) {
        const float a = x0 - c0[j], b = x1 - c1[j], c = x2 - c2[j], d = x3 - c3[j];
        scratch[j] = a * a + b * b + c * c + d * d;
    }
    best = 0;
    d1 = std::numeric_limits<float>::infinity();
    d2 = d1;
    for (int j = 0; j < cs.k; ++j) {
        const float v = scratch[j];
        if (v < d1) {
            d2 = d1;
            d1 = v;
            best = j;
        } else if (v < d2) {
            d2 = v;
        }
    }
}

}  // namespace

std::vector<Point> kmeans_centres(const WeightedPoints& pts, std::vector<Point> centres,
                                  const KMeansOptions& options, KMeansStats* stats) {
    const std::size_t n = pts.size();
    const int k = int(centres.size());
    if (n == 0 || k == 0) return centres;
    std::vector<int> assign(n, 0);
    std::vector<float> upper(n, 0), lower(n, 0);
    bool full = true;  // next assignment pass scans every point (start, or after a reseed)
    double total_sq = 0;
    for (std::size_t i = 0; i < n; ++i)
        for (int d = 0; d < 4; ++d) total_sq += double(pts.weights[i]) * pts.points[i][d] * pts.points[i][d];

    std::vector<float> half_gap(std::size_t(k), 0), shift(std::size_t(k), 0);
    double prev_sse = std::numeric_limits<double>::infinity();
    int iter = 0;
    for (;; ++iter) {
        // Assignment step.
        const Centres cs(centres);
        if (!full) {
            for (int j = 0; j < k; ++j) {
                float g = std::numeric_limits<float>::infinity();
                for (int m = 0; m < k; ++m)
                    if (m != j) g = std::min(g, distance2(centres[std::size_t(j)], centres[std::size_t(m)]));
                half_gap[std::size_t(j)] = 0.5f * std::sqrt(g);
            }
        }
        parallel_for(n, options.threads, 4096, [&](std::size_t b, std::size_t e) {
            std::vector<float> scratch(static_cast<std::size_t>(k), 0.0f);
            for (std::size_t i = b; i < e; ++i) {
                int best;
                float d1, d2;
                if (!full) {
                    const float m = std::max(half_gap[std::size_t(assign[i])], lower[i]);
                    if (upper[i] <= m) continue;
                    upper[i] = std::sqrt(distance2(pts.points[i], centres[std::size_t(assign[i])]));
                    if (upper[i] <= m) continue;
                }
                scan(cs, pts.points[i], scratch.data(), best, d1, d2);
                assign[i] = best;
                upper[i] = std::sqrt(d1);
                lower[i] = std::sqrt(d2);
            }
        });
        full = false;

        // Update step: weighted means, summed in point order (deterministic).
        std::vector<double> sum(std::size_t(k) * 4, 0.0), weight(std::size_t(k), 0.0);
        for (std::size_t i = 0; i < n; ++i) {
            const auto j = std::size_t(assign[i]);
            const double w = pts.weights[i];
            weight[j] += w;
            for (int d = 0; d < 4; ++d) sum[j * 4 + std::size_t(d)] += w * pts.points[i][d];
        }
        // SSE of this assignment with the centres at the means: Σ w|x|² − Σ_j W_j |mean_j|².
        double sse = total_sq;
        bool empty = false;
        float max_shift = 0;
        for (int j = 0; j < k; ++j) {
            const auto js = std::size_t(j);
            if (weight[js] == 0) {
                empty = true;
                shift[js] = 0;
                continue;
            }
            Point m;
            double m2 = 0;
            for (int d = 0; d < 4; ++d) {
                const double v = sum[js * 4 + std::size_t(d)] / weight[js];
                m[d] = float(v);
                m2 += v * v;
            }
            sse -= weight[js] * m2;
            shift[js] = std::sqrt(distance2(m, centres[js]));
            max_shift = std::max(max_shift, shift[js]);
            centres[js] = m;
        }
        sse = std::max(0.0, sse);
        if (iter == 0 && stats) stats->initial_sse = sse;
        if (empty) {
            // Each empty centre takes the point with the largest weighted error (then that
            // point's own cluster loses it in the next, full, assignment pass).
            for (int j = 0; j < k; ++j) {
                if (weight[std::size_t(j)] != 0) continue;
                std::size_t worst = 0;
                double worst_err = -1;
                for (std::size_t i = 0; i < n; ++i) {
                    const double err = double(pts.weights[i]) *
                                       distance2(pts.points[i], centres[std::size_t(assign[i])]);
                    if (err > worst_err) {
                        worst_err = err;
                        worst = i;
                    }
                }
                centres[std::size_t(j)] = pts.points[worst];
                assign[worst] = j;
            }
            full = true;
        }
        const bool converged = !empty && (max_shift == 0 || (std::isfinite(prev_sse) &&
                                                            prev_sse - sse <= options.tolerance * prev_sse));
        prev_sse = sse;
        if (converged || iter + 1 >= options.max_iterations) {
            if (stats) {
                stats->iterations = iter + 1;
                stats->final_sse = sse;
            }
            break;
        }
        // Bounds after the move (Hamerly): u += δ_a, l −= max δ (second max for the mover).
        int arg_max = 0;
        float m1 = -1, m2 = 0;
        for (int j = 0; j < k; ++j) {
            const float s = shift[std::size_t(j)];
            if (s > m1) {
                m2 = std::max(m1, 0.0f);
                m1 = s;
                arg_max = j;
            } else if (s > m2) {
                m2 = s;
            }
        }
        for (std::size_t i = 0; i < n; ++i) {
            upper[i] += shift[std::size_t(assign[i])];
            lower[i] -= assign[i] == arg_max ? m2 : m1;
        }
    }
    return centres;
}

}  // namespace imgtool::quantize
