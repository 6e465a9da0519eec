// The encoder of the context coder's spatial ANS mode (detail/context_encoder.hpp) in passes per
// row. At the encoder every sample is known, so of the per-sample work of T.87 Annex A only the
// bias correction is serial: C[Q] (A.4.2) depends on the earlier samples of the same context.
// Per row:
//  1. the terms of the row above (partial context 81·Q1 + 9·Q2, partial activity, flatness);
//  2. per channel, branch-free over the row: the context 81·Q1 + 9·Q2 + Q3 with its sign (A.3.3,
//     A.3.4), the MED prediction (A.4.1) and the activity without the left residual;
//  3. serially, in the shared loop's order (pixels left to right, channels interleaved, run mode
//     of A.7 where every channel's gradients are 0): the bias-corrected prediction, the residual
//     reduced modulo the range (A.4.5) and the statistics B, C, N (A.6); runs are found from the
//     samples alone;
//  4. the symbols in coding order (AnsWriter's TokenSink: token, context, counts, raw bits), with
//     the activity class from the left residual of step 3.
#include "codec/lossless/detail/context_encoder.hpp"

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "codec/lossless/detail/context_model.hpp"

namespace imgtool::codec::ctx {

namespace {

struct Run {
    int x, length;
};

// Step 2 for one channel and row: u the row above (u[−1], u[W] the borders), v the row (v[−1]
// = a in the first column), eu the row above's |Errval| (eu[−1], eu[W] = 0).
[[gnu::always_inline]] inline void row_terms_body(const std::int32_t* __restrict u, const std::int32_t* __restrict v,
                                                  const std::int32_t* __restrict eu, int W, Thresholds th,
                                                  std::int32_t* __restrict q, std::int32_t* __restrict pr,
                                                  std::int32_t* __restrict ac, std::uint8_t* __restrict flat_up) {
    const int t1 = th.t1, t2 = th.t2, t3 = th.t3;
    auto quantize = [=](int d) {  // quantize_gradient (A.3.3) on locals, for the vectoriser
        const int m = d < 0 ? -d : d;
        const int k = int(m > 0) + int(m >= t1) + int(m >= t2) + int(m >= t3);
        return d < 0 ? -k : k;
    };
    for (int x = 0; x < W; ++x) {
        const int a = v[x - 1], b = u[x], cc = u[x - 1], d = u[x + 1];
        const int d1 = d - b, d2 = b - cc, d3 = cc - a;
        q[x] = 81 * quantize(d1) + 9 * quantize(d2) + quantize(d3);
        pr[x] = std::min(std::max(a + b - cc, std::min(a, b)), std::max(a, b));  // MED (A.4.1)
        ac[x] = std::abs(d1) + std::abs(d2) + std::abs(d3) + eu[x] + ((eu[x - 1] + eu[x + 1]) >> 1);
        flat_up[std::size_t(x)] &= std::uint8_t(d1 == 0 && d2 == 0);
    }
}

// The same source compiled for AVX2 (8 lanes, with the 32-bit min, max and abs that SSE2 lacks),
// chosen at run time; integer arithmetic, so both give the same values (tested).
__attribute__((target("avx2"))) void row_terms_avx2(const std::int32_t* u, const std::int32_t* v, const std::int32_t* eu,
                                                    int W, Thresholds th, std::int32_t* q, std::int32_t* pr,
                                                    std::int32_t* ac, std::uint8_t* flat_up) {
    row_terms_body(u, v, eu, W, th, q, pr, ac, flat_up);
}
void row_terms_default(const std::int32_t* u, const std::int32_t* v, const std::int32_t* eu, int W, Thresholds th,
                       std::int32_t* q, std::int32_t* pr, std::int32_t* ac, std::uint8_t* flat_up) {
    row_terms_body(u, v, eu, W, th, q, pr, ac, flat_up);
}

template <int C>
void encode_rows(const Planes& p, bool run_mode, AnsWriter& w, bool avx2) {
    const int W = p.width, H = p.height;
    const Thresholds th = default_thresholds(p.maxval);
    int lo[C], hi[C], range[C], half[C];  // half: the least Errval reduced by RANGE (A.4.5)
    for (int c = 0; c < C; ++c) {
        lo[c] = p.lo[std::size_t(c)], hi[c] = p.hi[std::size_t(c)], range[c] = hi[c] - lo[c] + 1;
        half[c] = (range[c] + 1) / 2;
    }
    std::vector<ContextStats> stats(static_cast<std::size_t>(C) * kContexts);
    for (int c = 0; c < C; ++c) {
        for (int q = 0; q < kContexts; ++q) stats[std::size_t(c) * kContexts + std::size_t(q)].a = std::max(2, (range[c] + 32) >> 6);
    }
    const std::size_t stride = std::size_t(W + 2), w_ = std::size_t(W);
    // |Errval| of the row above per channel (index c·(W + 2) + x + 1; 0 at the borders).
    std::vector<std::int32_t> err_up(static_cast<std::size_t>(C) * stride, 0);
    // Per channel and x: the signed context, the prediction, the activity without 2|e_a|, Errval.
    std::vector<std::int32_t> qs(static_cast<std::size_t>(C) * w_), pred(qs.size()), act(qs.size()), err(static_cast<std::size_t>(C) * (w_ + 1));
    std::vector<std::uint8_t> flat_up(w_);
    std::vector<Run> runs;
    // The planes are only read; the border samples of T.87 A.2.1 are taken into local rows.
    std::vector<std::int32_t> up_row(static_cast<std::size_t>(C) * stride), cur_row(static_cast<std::size_t>(C) * stride);
    for (int y = 0; y < H; ++y) {
        const std::int32_t* up[C];
        const std::int32_t* cur[C];
        for (int c = 0; c < C; ++c) {
            std::int32_t* u = &up_row[std::size_t(c) * stride + 1];
            std::int32_t* v = &cur_row[std::size_t(c) * stride + 1];
            const std::int32_t* pu = p.row(c, y - 1);
            const std::int32_t* pv = p.row(c, y);
            std::copy(pu - 1, pu + W, u - 1);
            std::copy(pv, pv + W, v);
            v[-1] = u[0];      // a = b in the first column
            u[W] = u[W - 1];   // d = b in the last column
            if (y > 0) u[-1] = p.row(c, y - 2)[0];  // c = the first sample two rows up
            else u[-1] = 0;
            up[c] = u, cur[c] = v;
        }
        // 1 and 2.
        std::fill(flat_up.begin(), flat_up.end(), std::uint8_t{1});
        for (int c = 0; c < C; ++c) {
            (avx2 ? row_terms_avx2 : row_terms_default)(up[c], cur[c], &err_up[std::size_t(c) * stride + 1], W, th,
                                                        &qs[std::size_t(c) * w_], &pred[std::size_t(c) * w_],
                                                        &act[std::size_t(c) * w_], flat_up.data());
        }
        // 3.
        runs.clear();
        bool force_regular = false;
        for (int x = 0; x < W;) {
            if (run_mode && !force_regular && flat_up[std::size_t(x)]) {
                bool flat = true;
                for (int c = 0; c < C; ++c) {
                    const std::int32_t b = up[c][x];
                    flat = flat && cur[c][x - 1] == b && up[c][x - 1] == b && up[c][x + 1] == b;
                }
                if (flat) {
                    int length = 0;
                    while (x + length < W) {
                        bool same = true;
                        for (int c = 0; c < C; ++c) same = same && cur[c][x + length] == cur[c][x - 1];
                        if (!same) break;
                        ++length;
                    }
                    runs.push_back({x, length});
                    for (int c = 0; c < C; ++c) std::fill_n(&err[std::size_t(c) * (w_ + 1) + 1 + std::size_t(x)], length, 0);
                    x += length;
                    force_regular = true;  // the pixel that ends the run (if any) differs
                    continue;
                }
            }
            force_regular = false;
#pragma GCC unroll 4
            for (int c = 0; c < C; ++c) {
                const std::size_t i = std::size_t(c) * w_ + std::size_t(x);
                const int qsi = qs[i];
                const int neg = qsi >> 31;  // all ones for a negative context
                ContextStats& s = stats[std::size_t(c) * kContexts + std::size_t((qsi ^ neg) - neg)];
                const int px = std::min(std::max(pred[i] + ((s.c ^ neg) - neg), lo[c]), hi[c]);
                int errval = ((cur[c][x] - px) ^ neg) - neg;
                errval += range[c] & (errval >> 31);
                errval -= range[c] & -int(errval >= half[c]);
                update_stats<false>(s, errval);
                err[std::size_t(c) * (w_ + 1) + 1 + std::size_t(x)] = errval;
            }
            ++x;
        }
        // 4.
        w.reserve_symbols(std::size_t(W) * (C + 1) + 1);  // a run symbol at most per regular pixel, + 1
        TokenSink sink = w.sink;
        const std::uint32_t run_context = std::uint32_t(w.run_context());
        std::size_t next_run = 0;
        for (int x = 0; x < W;) {
            if (next_run < runs.size() && runs[next_run].x == x) {
                sink.put(run_context, std::uint32_t(runs[next_run].length));
                x += runs[next_run].length;
                ++next_run;
                continue;
            }
            for (int c = 0; c < C; ++c) {
                const std::int32_t* e = &err[std::size_t(c) * (w_ + 1) + 1];
                const int ea = std::abs(e[x - 1]);
                const int cls = kActivity(act[std::size_t(c) * w_ + std::size_t(x)] + 2 * ea);
                sink.put(std::uint32_t(c * kActivityClasses + cls), fold(e[x]));
            }
            ++x;
        }
        w.sink = sink;
        for (int c = 0; c < C; ++c) {
            const std::int32_t* e = &err[std::size_t(c) * (w_ + 1) + 1];
            std::int32_t* eu = &err_up[std::size_t(c) * stride + 1];
            for (int x = 0; x < W; ++x) eu[x] = std::abs(e[x]);
        }
    }
}

}  // namespace

bool ctx_simd_enabled = true;
bool ctx_pass_encoder_enabled = true;

void encode_spatial_ans(const Planes& p, bool run_mode, AnsWriter& w) {
    static const bool has_avx2 = __builtin_cpu_supports("avx2");
    const bool avx2 = has_avx2 && ctx_simd_enabled;
    switch (p.channels) {
        case 1: return encode_rows<1>(p, run_mode, w, avx2);
        case 2: return encode_rows<2>(p, run_mode, w, avx2);
        case 3: return encode_rows<3>(p, run_mode, w, avx2);
        default: return encode_rows<4>(p, run_mode, w, avx2);
    }
}

}  // namespace imgtool::codec::ctx
