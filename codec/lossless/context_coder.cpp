// The context coder (context_coder.hpp): the shared per-sample loop in regular and run mode,
// spatial and temporal, over the back ends of detail/context_entropy.hpp (the spatial rANS encoder
// uses the row passes of context_encoder.cpp instead: the same symbols), and the stream framing.
#include "codec/lossless/context_coder.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <string>
#include <type_traits>

#include "codec/entropy/rans.hpp"
#include "codec/lossless/detail/context_encoder.hpp"
#include "codec/lossless/detail/context_entropy.hpp"
#include "codec/lossless/detail/context_model.hpp"
#include "codec/lossless/detail/context_planes.hpp"

namespace imgtool::codec {

using namespace ctx;

namespace {

constexpr std::uint8_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 4;

Error stream_error(const std::string& message) {
    return make_error(ErrorKind::corrupt_data, "ctx: " + message);
}

// ---- The shared loop ----------------------------------------------------------------------------

// The terms of one channel's row that depend on the row above u only (u[−1], u[W] the borders;
// eu its |Errval|, eu[−1] = eu[W] = 0): the partial context 81·Q1 + 9·Q2 (A.3.3), the partial
// activity |d − b| + |b − c| + |e_b| + (|e_c| + |e_d|)/2, and flatness (d − b = b − c = 0) ANDed
// into flat_up. The same source built for AVX2 when the CPU has it (ctx_simd_enabled).
[[gnu::always_inline]] inline void up_terms_body(const std::int32_t* __restrict u, const std::int32_t* __restrict eu, int W,
                                                 Thresholds th, std::int32_t* __restrict qp, std::int32_t* __restrict ap,
                                                 std::uint8_t* __restrict flat_up) {
    const int t1 = th.t1, t2 = th.t2, t3 = th.t3;
    auto quantize = [=](int d) {  // quantize_gradient on locals, for the vectoriser
        const int m = d < 0 ? -d : d;
        const int k = int(m > 0) + int(m >= t1) + int(m >= t2) + int(m >= t3);
        return d < 0 ? -k : k;
    };
    for (int x = 0; x < W; ++x) {
        const int b = u[x], cc = u[x - 1], d = u[x + 1];
        const int d1 = d - b, d2 = b - cc;
        qp[x] = 81 * quantize(d1) + 9 * quantize(d2);
        ap[x] = std::abs(d1) + std::abs(d2) + eu[x] + ((eu[x - 1] + eu[x + 1]) >> 1);
        flat_up[std::size_t(x)] &= std::uint8_t(d1 == 0 && d2 == 0);
    }
}
__attribute__((target("avx2"))) void up_terms_avx2(const std::int32_t* u, const std::int32_t* eu, int W, Thresholds th,
                                                   std::int32_t* qp, std::int32_t* ap, std::uint8_t* flat_up) {
    up_terms_body(u, eu, W, th, qp, ap, flat_up);
}
void up_terms_default(const std::int32_t* u, const std::int32_t* eu, int W, Thresholds th, std::int32_t* qp,
                      std::int32_t* ap, std::uint8_t* flat_up) {
    up_terms_body(u, eu, W, th, qp, ap, flat_up);
}

// Codes (Decode = false: reads the planes; true: fills them) every sample in raster order,
// channels interleaved per pixel, in regular and run mode; C channels (1..4). Returns false when
// the back end reported damage. The channels' dependency chains are independent within a pixel,
// so the processor overlaps them; the arithmetic is branch-free where the data decides.
// Wide: planes of more than 8 bits, whose gradients need clamping to the context table.
template <bool Decode, int C, bool Temporal, bool Wide, class Backend>
bool code_planes_loop(Planes& p, Planes* ref, bool run_mode, Backend& be);

template <bool Decode, int C, bool Temporal, class Backend>
bool code_planes_n(Planes& p, Planes* ref, bool run_mode, Backend& be) {
    return p.maxval > 255 ? code_planes_loop<Decode, C, Temporal, true>(p, ref, run_mode, be)
                          : code_planes_loop<Decode, C, Temporal, false>(p, ref, run_mode, be);
}

// Back ends that are trivially copyable (kLocalCopy) are used through a local copy in the loop,
// which the compiler can keep in registers (not through the caller's object, whose members
// every store of the loop might alias); copied back when the loop ends.
template <class Backend>
using LoopBackend = std::conditional_t<requires { Backend::kLocalCopy; }, Backend, Backend&>;

template <bool Decode, int C, bool Temporal, bool Wide, class Backend>
bool code_planes_loop(Planes& p, Planes* ref, bool run_mode, Backend& be_out) {
    LoopBackend<Backend> be = be_out;
    auto done = [&](bool ok) {
        if constexpr (requires { Backend::kLocalCopy; }) be_out = be;
        return ok;
    };
    const int W = p.width, H = p.height;
    const ContextTables contexts(p.maxval);
    int lo[C], hi[C], range[C];
    for (int c = 0; c < C; ++c) {
        lo[c] = p.lo[std::size_t(c)], hi[c] = p.hi[std::size_t(c)], range[c] = hi[c] - lo[c] + 1;
    }
    std::vector<ContextStats> stats(static_cast<std::size_t>(C) * kContexts);
    for (int c = 0; c < C; ++c) {
        for (int q = 0; q < kContexts; ++q) stats[std::size_t(c) * kContexts + std::size_t(q)].a = std::max(2, (range[c] + 32) >> 6);
    }
    // |Errval| of the previous and the current row per channel (index c·(W + 2) + x + 1; 0 at
    // the borders).
    const std::size_t stride = std::size_t(W + 2);
    std::vector<std::int32_t> err_up(static_cast<std::size_t>(C) * stride, 0), err_cur(err_up.size(), 0);
    // Temporal: the errors of the spatial and of the temporal prediction alone, as err_up/err_cur.
    std::vector<std::int32_t> es_up, es_cur, et_up, et_cur;
    if constexpr (Temporal) es_up = es_cur = et_up = et_cur = err_up;
    std::vector<std::int32_t> qpart(static_cast<std::size_t>(C) * std::size_t(W)), apart(qpart.size());
    std::vector<std::uint8_t> flat_up(static_cast<std::size_t>(W));
    const Thresholds th = default_thresholds(p.maxval);
    static const bool has_avx2 = __builtin_cpu_supports("avx2");
    const bool avx2 = has_avx2 && ctx_simd_enabled;
    // Indexed by c − a; 8-bit planes (all in [−255, 255], the decoder checks every sample) have
    // |c − a| ≤ 510 < 1023, so only wider ones need the clamp.
    const std::int16_t* q1 = contexts.q1.data() + 1023;
    std::int32_t* up[C];
    std::int32_t* cur[C];
    std::int32_t* rup[C];
    std::int32_t* rcur[C];
    for (int y = 0; y < H; ++y) {
        for (int c = 0; c < C; ++c) {
            up[c] = p.row(c, y - 1);
            cur[c] = p.row(c, y);
            cur[c][-1] = up[c][0];       // a = b in the first column
            up[c][W] = up[c][W - 1];     // d = b in the last column
            if constexpr (Temporal) {
                rup[c] = ref->row(c, y - 1);
                rcur[c] = ref->row(c, y);
                rcur[c][-1] = rup[c][0];
                rup[c][W] = rup[c][W - 1];
            }
        }
        if constexpr (!Decode) be.reserve_row(W * (C + 1) + 1);  // a run symbol at most per regular pixel, + 1
        // The terms of every sample that depend on the row above only — the partial context
        // 81·Q1 + 9·Q2, the partial activity |d − b| + |b − c| + |e_b| + (|e_c| + |e_d|)/2, and
        // whether the row above is flat around x in every channel — in branch-free loops
        // ahead of the serial pass.
        std::fill(flat_up.begin(), flat_up.end(), std::uint8_t{1});
        for (int c = 0; c < C; ++c) {
            (avx2 ? up_terms_avx2 : up_terms_default)(up[c], &err_up[std::size_t(c) * stride + 1], W, th,
                                                      &qpart[std::size_t(c) * std::size_t(W)],
                                                      &apart[std::size_t(c) * std::size_t(W)], flat_up.data());
        }
        // The serial state of each channel in registers: a (the left sample), c (the upper-left
        // one, the previous b) and |Errval| of the left sample.
        int pa[C], pc[C], pe[C];
        for (int c = 0; c < C; ++c) pa[c] = cur[c][-1], pc[c] = up[c][-1], pe[c] = 0;
        std::int32_t* ecur = err_cur.data() + 1;  // ecur[c·(W + 2) + x]
        bool force_regular = false;
        for (int x = 0; x < W;) {
            if (run_mode && !force_regular && flat_up[std::size_t(x)]) {
                bool flat = true;
                for (int c = 0; c < C; ++c) {
                    const std::int32_t b = up[c][x];
                    flat = flat && pa[c] == b && pc[c] == b && up[c][x + 1] == b;
                }
                if (flat) {
                    int length;
                    if constexpr (Decode) {
                        length = be.run(W - x);
                    } else {
                        length = 0;
                        while (x + length < W) {
                            bool same = true;
                            for (int c = 0; c < C; ++c) same = same && cur[c][x + length] == pa[c];
                            if (!same) break;
                            ++length;
                        }
                        be.run(length, W - x);
                    }
                    for (int c = 0; c < C; ++c) {
                        for (int i = 0; i < length; ++i) {
                            if constexpr (Decode) cur[c][x + i] = pa[c];
                            ecur[std::size_t(c) * stride + std::size_t(x + i)] = 0;
                        }
                        if constexpr (Temporal) {
                            // Spatial prediction is exact in a run; the temporal one's error is
                            // its distance to the reference's own prediction.
                            for (int i = 0; i < length; ++i) {
                                const int xi = x + i;
                                const int r = rcur[c][xi], ra = rcur[c][xi - 1], rb = rup[c][xi], rc = rup[c][xi - 1];
                                const int v = cur[c][xi];
                                es_cur[std::size_t(c) * stride + 1 + std::size_t(xi)] = 0;
                                et_cur[std::size_t(c) * stride + 1 + std::size_t(xi)] =
                                    std::abs(v - (r + med(cur[c][xi - 1] - ra, up[c][xi] - rb, up[c][xi - 1] - rc)));
                            }
                        }
                        if (length > 0) pc[c] = up[c][x + length - 1], pe[c] = 0;  // pa unchanged
                    }
                    x += length;
                    force_regular = true;  // the pixel that ends the run (if any) differs
                    continue;
                }
            }
            force_regular = false;
            // Unrolled: the per-channel state (the rANS states above all) then has constant
            // indices and can live in registers.
#pragma GCC unroll 4
            for (int c = 0; c < C; ++c) {
                const int a = pa[c], b = up[c][x], cc = pc[c];
                const int d3 = cc - a;
                const int qs = qpart[std::size_t(c) * std::size_t(W) + std::size_t(x)] + q1[Wide ? std::clamp(d3, -1023, 1023) : d3];
                const int neg = qs >> 31;              // all ones for a negative context
                const int q = (qs ^ neg) - neg;
                ContextStats& s = stats[std::size_t(c) * kContexts + std::size_t(q)];
                // MED = clamp(a + b − c, min(a, b), max(a, b)), then the bias, then the range.
                const int mn = min_bf(a, b), mx = max_bf(a, b);
                int pred = min_bf(max_bf(a + b - cc, mn), mx);
                int pt = 0;
                std::int32_t* esc = nullptr;
                std::int32_t* etc = nullptr;
                if constexpr (Temporal) {
                    // The temporal prediction: the reference's sample plus MED of the differences
                    // to the reference (MED on the difference image); the two predictions are
                    // mixed with weights inverse to their squared errors at the left, upper and
                    // upper-left neighbours.
                    const int r = rcur[c][x], ra = rcur[c][x - 1], rb = rup[c][x], rc = rup[c][x - 1];
                    pt = r + med(a - ra, b - rb, cc - rc);
                    const std::size_t o = std::size_t(c) * stride + 1;
                    esc = &es_cur[o], etc = &et_cur[o];
                    const std::int32_t* esu = &es_up[o];
                    const std::int32_t* etu = &et_up[o];
                    const int es = esc[x - 1] + esu[x] + esu[x - 1] + 1, et = etc[x - 1] + etu[x] + etu[x - 1] + 1;
                    const std::int64_t ws = std::int64_t(et) * et, wt = std::int64_t(es) * es;
                    pred = int((pred * ws + pt * wt + (ws + wt) / 2) / (ws + wt));
                }
                const int px = std::min(std::max(pred + (Temporal ? 0 : (s.c ^ neg) - neg), lo[c]), hi[c]);
                const int act = apart[std::size_t(c) * std::size_t(W) + std::size_t(x)] + std::abs(d3) + 2 * pe[c];
                int errval, v;
                if constexpr (Decode) {
                    errval = be.residual(c, act, s);
                    v = px + ((errval ^ neg) - neg);
                    v += v < lo[c] ? range[c] : 0;
                    v -= v > hi[c] ? range[c] : 0;
                    if (v < lo[c] || v > hi[c]) return done(false);  // |Errval| beyond RANGE: damage
                    cur[c][x] = v;
                } else {
                    v = cur[c][x];
                    errval = ((v - px) ^ neg) - neg;
                    errval += range[c] & (errval >> 31);  // (masks: the signs are data)
                    errval -= range[c] & -int(errval >= (range[c] + 1) / 2);
                    be.residual(c, act, s, errval);
                }
                if constexpr (requires { Backend::kUsesA; }) {
                    update_stats<Backend::kUsesA>(s, errval);
                } else {
                    update_stats(s, errval);
                }
                const int ae = errval < 0 ? -errval : errval;
                ecur[std::size_t(c) * stride + std::size_t(x)] = ae;
                pe[c] = ae, pa[c] = v, pc[c] = b;
                if constexpr (Temporal) {
                    esc[x] = std::abs(v - std::min(std::max(a + b - cc, mn), mx));
                    etc[x] = std::abs(v - pt);
                }
            }
            ++x;
        }
        err_up.swap(err_cur);
        if constexpr (Temporal) {
            es_up.swap(es_cur);
            et_up.swap(et_cur);
        }
        if constexpr (Decode) {
            if (be.bad) return done(false);
        }
    }
    return done(true);
}

template <bool Decode, bool Temporal, class Backend>
bool code_planes_t(Planes& p, Planes* ref, bool run_mode, Backend& be) {
    switch (p.channels) {
        case 1: return code_planes_n<Decode, 1, Temporal>(p, ref, run_mode, be);
        case 2: return code_planes_n<Decode, 2, Temporal>(p, ref, run_mode, be);
        case 3: return code_planes_n<Decode, 3, Temporal>(p, ref, run_mode, be);
        default: return code_planes_n<Decode, 4, Temporal>(p, ref, run_mode, be);
    }
}

// With a reference (planes of the same shape and transform), the temporal prediction is mixed in.
template <bool Decode, class Backend>
bool code_planes(Planes& p, Planes* ref, bool run_mode, Backend& be) {
    return ref ? code_planes_t<Decode, true>(p, ref, run_mode, be) : code_planes_t<Decode, false>(p, nullptr, run_mode, be);
}

int sample_bits(SampleType t) { return t == SampleType::uint16 ? 16 : 8; }

}  // namespace

namespace {

// The reference's planes, after checking that it matches the image.
Result<std::optional<Planes>> reference_planes(ConstImageView reference, int width, int height, int channels,
                                               SampleType type, CtxTransform transform) {
    if (reference.empty()) return std::optional<Planes>{};
    if (reference.width() != width || reference.height() != height || reference.channels() != channels ||
        reference.type() != type) {
        return make_error(ErrorKind::size_mismatch, "ctx: the reference frame differs from the image in size, channels or type");
    }
    auto p = to_planes(reference, transform);
    if (!p) return p.error();
    return std::optional<Planes>(std::move(*p));
}

}  // namespace

Result<std::vector<std::uint8_t>> ctx_encode(ConstImageView image, const CtxOptions& options, ConstImageView reference) {
    if (image.empty()) return make_error(ErrorKind::invalid_argument, "ctx: cannot code an empty image");
    if (image.type() == SampleType::float32) {
        return make_error(ErrorKind::invalid_argument, "ctx: context coding needs uint8 or uint16 samples, not float");
    }
    if (image.channels() < 1 || image.channels() > 4) {
        return make_error(ErrorKind::invalid_argument, "ctx: 1 to 4 channels");
    }
    CtxTransform transform = CtxTransform::none;
    if (image.channels() >= 3) transform = options.transform ? *options.transform : choose_transform(image);
    auto planes = to_planes(image, transform);
    if (!planes) return planes.error();
    auto ref = reference_planes(reference, image.width(), image.height(), image.channels(), image.type(), transform);
    if (!ref) return ref.error();
    std::optional<Planes>& ref_planes = *ref;
    std::vector<std::uint8_t> out = {kVersion, static_cast<std::uint8_t>(options.entropy),
                                     static_cast<std::uint8_t>(transform),
                                     static_cast<std::uint8_t>((options.run_mode ? 1 : 0) | (ref_planes ? 2 : 0))};
    const int C = image.channels();
    if (options.entropy == CtxEntropy::ans) {
        AnsWriter w(C);
        if (ref_planes || !ctx_pass_encoder_enabled) {
            code_planes<false>(*planes, ref_planes ? &*ref_planes : nullptr, options.run_mode, w);
        } else {
            encode_spatial_ans(*planes, options.run_mode, w);  // the same records, in passes
        }
        return w.finish(std::move(out));
    }
    GolombWriter w;
    for (int c = 0; c < C; ++c) w.params.push_back(golomb_params(planes->hi[std::size_t(c)] - planes->lo[std::size_t(c)] + 1));
    code_planes<false>(*planes, ref_planes ? &*ref_planes : nullptr, options.run_mode, w);
    const std::vector<std::uint8_t> bits = w.w.finish();
    out.insert(out.end(), bits.begin(), bits.end());
    return out;
}

Result<Image> ctx_decode(std::span<const std::uint8_t> data, int width, int height, int channels,
                         SampleType type, const ImageLimits& limits, ConstImageView reference) {
    if (type == SampleType::float32 || channels < 1 || channels > 4 || width <= 0 || height <= 0) {
        return stream_error("unsupported image shape for context coding");
    }
    auto bytes = checked_image_bytes(std::uint64_t(width), std::uint64_t(height), channels, type, limits);
    if (!bytes) return bytes.error();
    if (data.size() < kHeaderBytes) return stream_error("stream shorter than its 4-byte header");
    if (data[0] != kVersion) return stream_error("unknown version " + std::to_string(data[0]) + " at byte 0");
    if (data[1] > 1) return stream_error("unknown entropy coder " + std::to_string(data[1]) + " at byte 1");
    if (data[2] > 2 || (data[2] != 0 && channels < 3)) {
        return stream_error("invalid colour transform " + std::to_string(data[2]) + " at byte 2");
    }
    if ((data[3] & ~3u) != 0) return stream_error("unknown flags at byte 3");
    const auto transform = static_cast<CtxTransform>(data[2]);
    const bool run_mode = (data[3] & 1u) != 0;
    if ((data[3] & 2u) != 0 && reference.empty()) {
        return stream_error("the stream predicts from a reference frame (flags at byte 3), but none was given");
    }
    if ((data[3] & 2u) == 0) reference = ConstImageView{};
    auto ref = reference_planes(reference, width, height, channels, type, transform);
    if (!ref) return ref.error();
    std::optional<Planes>& ref_planes = *ref;
    auto planes = empty_planes(width, height, channels, sample_bits(type), transform);
    if (!planes) return planes.error();
    const std::span<const std::uint8_t> body = data.subspan(kHeaderBytes);
    if (data[1] == std::uint8_t(CtxEntropy::golomb)) {
        GolombReader r{{}, BitReader(body)};
        for (int c = 0; c < channels; ++c) {
            r.params.push_back(golomb_params(planes->hi[std::size_t(c)] - planes->lo[std::size_t(c)] + 1));
        }
        if (!code_planes<true>(*planes, ref_planes ? &*ref_planes : nullptr, run_mode, r) || r.r.overrun()) {
            return stream_error("Golomb-coded residuals damaged or truncated (stream of " + std::to_string(data.size()) + " bytes)");
        }
        if (r.r.byte_position() != body.size()) {
            return stream_error(std::to_string(body.size() - r.r.byte_position()) + " bytes after the coded samples");
        }
    } else {
        BitReader head(body);
        const int contexts = channels * kActivityClasses + 1;
        std::vector<std::uint32_t> table_of(static_cast<std::size_t>(contexts));
        int tables = 0;
        for (int c = 0; c < channels; ++c) {
            const std::uint32_t starts = head.get(kActivityClasses);
            if ((starts >> (kActivityClasses - 1) & 1u) == 0) {
                return stream_error("the first activity class of channel " + std::to_string(c) + " starts no table");
            }
            for (int k = 0; k < kActivityClasses; ++k) {
                tables += int(starts >> (kActivityClasses - 1 - k) & 1u);
                table_of[std::size_t(c * kActivityClasses + k)] = std::uint32_t(tables - 1);
            }
        }
        table_of.back() = std::uint32_t(tables);
        ++tables;
        std::vector<std::uint8_t> symbols(std::size_t(tables) * kRansTotal);
        std::vector<std::uint32_t> freq_cum(std::size_t(tables) * kRansMaxAlphabet);
        for (int k = 0; k < tables; ++k) {
            auto f = read_rans_frequencies(head, kTokens);
            if (!f) return stream_error(f.error().message + " (table " + std::to_string(k) + ")");
            auto t = RansTable::from_frequencies(*f, true);
            if (!t) return stream_error(t.error().message);
            std::copy(t->symbol_of_slot.begin(), t->symbol_of_slot.end(), symbols.begin() + std::ptrdiff_t(std::size_t(k) * kRansTotal));
            std::copy(t->freq_cum.begin(), t->freq_cum.end(), freq_cum.begin() + std::ptrdiff_t(std::size_t(k) * kRansMaxAlphabet));
        }
        const std::size_t at = head.byte_position();
        if (at + 8 > body.size()) return stream_error("stream truncated in the rANS length at byte " + std::to_string(kHeaderBytes + at));
        std::uint64_t n = 0;
        for (int b = 0; b < 8; ++b) n |= std::uint64_t(body[at + std::size_t(b)]) << (8 * b);
        if (n > body.size() - at - 8) {
            return stream_error("rANS stream of " + std::to_string(n) + " bytes exceeds the data at byte " +
                                std::to_string(kHeaderBytes + at));
        }
        std::vector<std::uint8_t> rans_storage, raw_storage;
        auto dec = RansDecoder::open(body.subspan(at + 8, std::size_t(n)), channels, rans_storage);
        if (!dec) return stream_error(dec.error().message);
        const std::span<const std::uint8_t> raw = body.subspan(at + 8 + std::size_t(n));
        int max_errval = 0;
        for (int c = 0; c < channels; ++c) max_errval = std::max(max_errval, (planes->hi[std::size_t(c)] - planes->lo[std::size_t(c)] + 1) / 2);
        // The table of each channel's activities directly (activity class, then its group).
        const ActivityClasses& classes = kActivity;
        std::vector<std::uint16_t> table_of_activity(std::size_t(channels) * 4096);
        for (int c = 0; c < channels; ++c) {
            for (int act = 0; act < 4096; ++act) {
                table_of_activity[std::size_t(c) * 4096 + std::size_t(act)] =
                    static_cast<std::uint16_t>(table_of[std::size_t(c * kActivityClasses + classes(act))]);
            }
        }
        AnsReader r{channels, symbols.data(), freq_cum.data(), table_of_activity.data(), table_of.back(), *dec,
                    PaddedBitReader(raw, raw_storage), max_errval};
        if (!code_planes<true>(*planes, ref_planes ? &*ref_planes : nullptr, run_mode, r) || r.bad) return stream_error("coded residuals damaged");
        if (Status st = r.dec.finish("ctx"); !st) return st.error();
        if (r.raw.overrun() || r.raw.bytes_used() != raw.size()) return stream_error("raw bits damaged or truncated");
    }
    return from_planes(*planes, transform, type, limits);
}

}  // namespace imgtool::codec
