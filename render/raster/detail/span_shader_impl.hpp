// The span shader's one source (see detail/span_shader.hpp), included twice: by span_shader.cpp
// with IMGTOOL_SPAN_NS = span_portable and by span_shader_avx2.cpp with span_avx2 under the AVX2
// target. Written with the GCC/Clang vector extensions (eight-lane float/int vectors for the
// per-fragment arithmetic, four-lane RGBA vectors for texels and colours), which each build turns
// into its own instructions; every operation is an element-wise IEEE operation, so both builds
// compute the same bits. No include guard: each inclusion defines its own namespace.
//
// Everything here has internal linkage (an anonymous namespace) except the two entry points, so
// no inline function compiled for AVX2 can stand in for a portable one at link time.
#ifndef IMGTOOL_SPAN_NS
#error "define IMGTOOL_SPAN_NS before including span_shader_impl.hpp"
#endif

namespace imgtool::render::raster::detail::IMGTOOL_SPAN_NS {

namespace {

using v8f = float __attribute__((vector_size(32)));
using v8i = std::int32_t __attribute__((vector_size(32)));
using v4f = float __attribute__((vector_size(16)));
using v4i = std::int32_t __attribute__((vector_size(16)));

#define SPAN_INLINE inline __attribute__((always_inline))

SPAN_INLINE v8f splat(float x) { return v8f{} + x; }
SPAN_INLINE v8i splati(std::int32_t x) { return v8i{} + x; }
// Lane-wise m ? a : b for a mask m of all-ones / all-zero lanes.
SPAN_INLINE v8f sel(v8i m, v8f a, v8f b) {
#if IMGTOOL_SPAN_AVX
    return __builtin_ia32_blendvps256(b, a, (v8f)m);  // by the sign bit: the same for full masks
#else
    return (v8f)(((v8i)a & m) | ((v8i)b & ~m));
#endif
}
SPAN_INLINE v8i seli(v8i m, v8i a, v8i b) { return (a & m) | (b & ~m); }
SPAN_INLINE v4f sel4(v4i m, v4f a, v4f b) { return (v4f)(((v4i)a & m) | ((v4i)b & ~m)); }
SPAN_INLINE v8f to_float(v8i x) { return __builtin_convertvector(x, v8f); }
// ⌊x⌋ for finite |x| < 2^30: truncate, then step down where truncation went up.
SPAN_INLINE v8i floor_i(v8f x) {
#if IMGTOOL_SPAN_AVX
    return __builtin_convertvector(__builtin_ia32_roundps256(x, 0x09), v8i);  // round down, then exact
#else
    const v8i i = __builtin_convertvector(x, v8i);
    return i + (v8i)(to_float(i) > x);
#endif
}
SPAN_INLINE v8i finite(v8f x) { return ((v8i)x & 0x7f800000) != 0x7f800000; }

SPAN_INLINE v8f load8(const float* p) {
    v8f v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
SPAN_INLINE v4f load4(const float* p) {
    v4f v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
SPAN_INLINE void store4(float* p, v4f v) { std::memcpy(p, &v, sizeof v); }

// log2 x for normal positive x (and +∞ → 128): x = 2^e·m with m renormalised into [√½, √2),
// log2 m = z·p(z), z = m − 1, with p of degree 6 fitted by least squares on Chebyshev nodes of
// [√½ − 1, √2 − 1] (maximum error 3.4·10⁻⁷; no division: that was the slowest step).
SPAN_INLINE v8f log2_approx(v8f x) {
    const v8i b = (v8i)x;
    v8i e = ((b >> 23) & 255) - 127;
    v8f m = (v8f)((b & 0x007fffff) | 0x3f800000);
    const v8i big = m > 1.41421356f;
    m = sel(big, m * 0.5f, m);
    e = e - big;  // big lanes are −1
    const v8f z = m - 1.0f;
    // p(z) = c0 + c1 z + … + c6 z⁶ by Estrin's scheme (short dependency chains)
    const v8f z2 = z * z, z4 = z2 * z2;
    const v8f p01 = z * -0.7213683925876211f + 1.442701010414043f;
    const v8f p23 = z * -0.35920394768500247f + 0.480402376315231f;
    const v8f p45 = z * -0.27092670697062676f + 0.29826039802982907f;
    const v8f p = (p01 + p23 * z2) + (p45 + z2 * 0.16517534650467458f) * z4;
    return to_float(e) + z * p;
}

// §3.8.7 wrap of integer texel coordinates i (|i| ≤ 2^24 + 1) into [0, size).
SPAN_INLINE v8i mod_positive(v8i i, v8i size) {
    v8i r = i - size * floor_i(to_float(i) / to_float(size));
    r = r + (size & (r < 0));
    r = r - (size & (r >= size));
    return r;
}
SPAN_INLINE v8i wrap(v8i i, v8i size, TextureWrap mode, bool pow2) {
    switch (mode) {
        case TextureWrap::repeat: return pow2 ? (i & (size - 1)) : mod_positive(i, size);
        case TextureWrap::clamp_to_edge: return seli(i < 0, splati(0), seli(i >= size, size - 1, i));
        case TextureWrap::mirrored_repeat: {
            const v8i period = size + size;
            const v8i m = pow2 ? (i & (period - 1)) : mod_positive(i, period);
            return seli(m < size, m, period - 1 - m);
        }
    }
    return i;
}
// The wrap of i + 1 from the wrap r of i: REPEAT r + 1 or 0 past the end; CLAMP_TO_EDGE
// min(r + 1, size − 1) unless i < 0 (then 0); MIRRORED_REPEAT computed afresh.
SPAN_INLINE v8i wrap_next(v8i i, v8i r, v8i size, TextureWrap mode, bool pow2) {
    switch (mode) {
        case TextureWrap::repeat: {
            const v8i n = r + 1;
            return pow2 ? (n & (size - 1)) : n - (size & (n >= size));
        }
        case TextureWrap::clamp_to_edge: return seli(i < -1, splati(0), seli(i + 1 >= size, size - 1, i + 1));
        case TextureWrap::mirrored_repeat: return wrap(i + 1, size, mode, pow2);
    }
    return r;
}

// The texels of one level that a lookup reads, and their weights (§3.8.8): LINEAR
// i0 = ⌊u − ½⌋, α = frac(u − ½) (the same for v), τ = (1−α)(1−β)τ00 + α(1−β)τ10 + (1−α)βτ01 +
// αβτ11; NEAREST i = ⌊u⌋, j = ⌊v⌋ (only idx[0] is read).
struct LevelTexels {
    v8i idx[4];  // float offsets (4 × texel index) of texels 00, 10, 01, 11 within the level
    v8f w[4];
};

SPAN_INLINE void level_texels(const SamplerView& view, v8i level, v8f s, v8f t, v8i linear, LevelTexels& out) {
    v8i W = splati(view.w0), H = splati(view.h0);
    if (view.mip != SamplerView::Mip::none) {  // level i: max(1, w0 >> i) × max(1, h0 >> i)
        W = W >> level;
        H = H >> level;
        W = seli(W < 1, splati(1), W);
        H = seli(H < 1, splati(1), H);
    }
    constexpr float kLimit = 16777216.0f;  // 2^24
    v8f u = s * to_float(W), v = t * to_float(H);
    u = sel(u > kLimit, splat(kLimit), sel(u < -kLimit, splat(-kLimit), u));
    v = sel(v > kLimit, splat(kLimit), sel(v < -kLimit, splat(-kLimit), v));
    const v8f half = sel(linear, splat(0.5f), splat(0.0f));
    const v8f x = u - half, y = v - half;
    const v8i i0 = floor_i(x), j0 = floor_i(y);
    const v8f a = sel(linear, x - to_float(i0), splat(0.0f));
    const v8f b = sel(linear, y - to_float(j0), splat(0.0f));
    const v8i wi0 = wrap(i0, W, view.wrap_s, view.pow2), wi1 = wrap_next(i0, wi0, W, view.wrap_s, view.pow2);
    const v8i rj0 = wrap(j0, H, view.wrap_t, view.pow2);
    const v8i wj0 = rj0 * W, wj1 = wrap_next(j0, rj0, H, view.wrap_t, view.pow2) * W;
    out.idx[0] = (wj0 + wi0) << 2;
    out.idx[1] = (wj0 + wi1) << 2;
    out.idx[2] = (wj1 + wi0) << 2;
    out.idx[3] = (wj1 + wi1) << 2;
    out.w[0] = (1.0f - a) * (1.0f - b);
    out.w[1] = a * (1.0f - b);
    out.w[2] = (1.0f - a) * b;
    out.w[3] = a * b;
}

// Per lane: the levels d1, d2, the weight f of d2, LINEAR or NEAREST (§3.8.8 "Mipmapping",
// §3.8.9), and the texels of both levels.
struct Lookup8 {
    v8i d1, d2, linear;
    v8f f;
    LevelTexels l1, l2;
};

SPAN_INLINE void lookup8(const SamplerView& view, v8f s, v8f t, v8f dsdx, v8f dtdx, v8f dsdy, v8f dtdy,
                         Lookup8& out) {
    // Non-finite coordinates read texel (0, 0).
    const v8i bad = ~(finite(s) & finite(t));
    s = sel(bad, splat(0), s);
    t = sel(bad, splat(0), t);
    v8i magnified = splati(0);
    v8f lambda = splat(0);
    if (view.needs_lod) {
        // λ = ½·log2 ρ² (eq. 3.20 with ρ = max of the two lengths).
        const float w0 = float(view.w0), h0 = float(view.h0);
        const v8f ux = dsdx * w0, vx = dtdx * h0, uy = dsdy * w0, vy = dtdy * h0;
        const v8f rx = ux * ux + vx * vx, ry = uy * uy + vy * vy;
        const v8f rho2 = sel(rx > ry, rx, ry);
        const v8i tiny = rho2 < 1.17549435e-38f;  // 0 or denormal: λ = −∞ (magnified)
        lambda = sel(tiny, splat(-1e30f), log2_approx(sel(tiny, splat(1), rho2)) * 0.5f);
        magnified = ~(lambda > view.threshold) | (rho2 != rho2);  // NaN magnifies too
    }
    const int q = view.levels - 1;
    const float qf = float(q);
    // λ limited for the integer conversions (λ may be +∞; magnified lanes do not use it).
    v8f lc = sel(lambda > qf + 1.0f, splat(qf + 1.0f), lambda);
    lc = sel(magnified, splat(0), lc);
    v8i d1 = splati(0), d2 = splati(0);
    v8f f = splat(0);
    switch (view.mip) {
        case SamplerView::Mip::none: break;
        case SamplerView::Mip::nearest: {
            // d = 0 for λ ≤ ½, ⌈λ + ½⌉ − 1 for ½ < λ ≤ q + ½, else q; ⌈x⌉ = −⌊−x⌋.
            const v8i c = -floor_i(-(lc + 0.5f)) - 1;
            d1 = seli(lc <= 0.5f, splati(0), seli(lc <= qf + 0.5f, c, splati(q)));
            d2 = d1;
            break;
        }
        case SamplerView::Mip::linear: {
            const v8i below = lc < qf;
            const v8i fl = floor_i(lc);
            d1 = seli(below, fl, splati(q));
            d2 = seli(below, fl + 1, splati(q));
            f = sel(below, lc - to_float(fl), splat(0));
            break;
        }
    }
    d1 = seli(magnified, splati(0), d1);
    d2 = seli(magnified, splati(0), d2);
    f = sel(magnified, splat(0), f);
    out.linear = seli(magnified, splati(view.mag_linear ? -1 : 0), splati(view.min_linear ? -1 : 0)) & ~bad;
    out.d1 = d1;
    out.d2 = d2;
    out.f = f;
    level_texels(view, d1, s, t, out.linear, out.l1);
    if (view.mip == SamplerView::Mip::linear) level_texels(view, d2, s, t, out.linear, out.l2);
}

SPAN_INLINE v4f fetch(const float* level, const LevelTexels& l, int k, bool linear) {
    if (!linear) return load4(level + std::size_t(l.idx[0][k]));
    // (τ00·w00 + τ10·w10) + (τ01·w01 + τ11·w11): the rows first (two short chains)
    return (load4(level + std::size_t(l.idx[0][k])) * l.w[0][k] +
            load4(level + std::size_t(l.idx[1][k])) * l.w[1][k]) +
           (load4(level + std::size_t(l.idx[2][k])) * l.w[2][k] +
            load4(level + std::size_t(l.idx[3][k])) * l.w[3][k]);
}

// Lane k's filtered texel: level d1, blended (1 − f)·τ1 + f·τ2 with level d2 when f ≠ 0.
SPAN_INLINE v4f texel(const SamplerView& view, const Lookup8& l, int k) {
    const bool linear = l.linear[k] != 0;
    const v4f a = fetch(view.data[l.d1[k]], l.l1, k, linear);
    const float f = l.f[k];
    if (f == 0) return a;
    const v4f b = fetch(view.data[l.d2[k]], l.l2, k, linear);
    return a * (1.0f - f) + b * f;
}

// Table 3.22, RGBA rows (texture_unit.hpp).
SPAN_INLINE v4f tex_env(TexEnvMode mode, v4f p, v4f s, v4f c) {
    switch (mode) {
        case TexEnvMode::replace: return s;
        case TexEnvMode::modulate: return p * s;
        case TexEnvMode::decal: {
            v4f r = p * (1.0f - s[3]) + s * s[3];
            r[3] = p[3];
            return r;
        }
        case TexEnvMode::blend: {
            v4f r = p * (1.0f - s) + c * s;
            r[3] = p[3] * s[3];
            return r;
        }
    }
    return p;
}

// §4.1.8: one blend factor for source s and destination d (blend_factor of fragment.hpp).
SPAN_INLINE v4f blend_factor4(BlendFactor f, v4f s, v4f d, v4f c) {
    const v4f one{1, 1, 1, 1};
    switch (f) {
        case BlendFactor::zero: return v4f{0, 0, 0, 0};
        case BlendFactor::one: return one;
        case BlendFactor::src_color: return s;
        case BlendFactor::one_minus_src_color: return one - s;
        case BlendFactor::dst_color: return d;
        case BlendFactor::one_minus_dst_color: return one - d;
        case BlendFactor::src_alpha: return v4f{} + s[3];
        case BlendFactor::one_minus_src_alpha: return v4f{} + (1.0f - s[3]);
        case BlendFactor::dst_alpha: return v4f{} + d[3];
        case BlendFactor::one_minus_dst_alpha: return v4f{} + (1.0f - d[3]);
        case BlendFactor::constant_color: return c;
        case BlendFactor::one_minus_constant_color: return one - c;
        case BlendFactor::constant_alpha: return v4f{} + c[3];
        case BlendFactor::one_minus_constant_alpha: return v4f{} + (1.0f - c[3]);
        case BlendFactor::src_alpha_saturate: {
            const float a = s[3], b = 1.0f - d[3];
            const float i = b < a ? b : a;  // std::min(a, b)
            return v4f{i, i, i, 1};
        }
    }
    return one;
}

// std::clamp(c, 0, 1) = c < 0 ? 0 : (1 < c ? 1 : c), NaN kept; that is max(0, min(1, c)) with
// SSE's MINPS/MAXPS (min(a, b) = a < b ? a : b, max(a, b) = a > b ? a : b).
SPAN_INLINE v4f clamp01(v4f c) {
    const v4f zero{0, 0, 0, 0}, one{1, 1, 1, 1};
#if defined(__SSE__)
    return __builtin_ia32_maxps(zero, __builtin_ia32_minps(one, c));
#else
    return sel4(c < zero, zero, sel4(one < c, one, c));
#endif
}

// Blending and the colour mask of one fragment; the commonest blend functions without the
// factor switch (the same operations as the general case).
enum class WriteKind { copy, over, add, general, masked };
SPAN_INLINE WriteKind write_kind(const SpanWrite& w) {
    if (!(w.mask[0] && w.mask[1] && w.mask[2] && w.mask[3])) return WriteKind::masked;
    if (!w.blend) return WriteKind::copy;
    if (w.src == BlendFactor::src_alpha && w.dst == BlendFactor::one_minus_src_alpha) return WriteKind::over;
    if (w.src == BlendFactor::one && w.dst == BlendFactor::one) return WriteKind::add;
    return WriteKind::general;
}

SPAN_INLINE void write_fragment(const SpanWrite& w, WriteKind kind, float* dst, v4f c, v4f constant) {
    switch (kind) {
        case WriteKind::copy: store4(dst, c); return;
        case WriteKind::over: {  // the course's Destination = (1 − Sα)·Destination + Sα·Source
            const v4f d = load4(dst);
            c = c * (v4f{} + c[3]) + d * (v4f{} + (1.0f - c[3]));
            store4(dst, w.clamp ? clamp01(c) : c);
            return;
        }
        case WriteKind::add: {
            const v4f one{1, 1, 1, 1};
            c = c * one + load4(dst) * one;
            store4(dst, w.clamp ? clamp01(c) : c);
            return;
        }
        case WriteKind::general:
        case WriteKind::masked: break;
    }
    if (w.blend) {
        const v4f d = load4(dst);
        c = c * blend_factor4(w.src, c, d, constant) + d * blend_factor4(w.dst, c, d, constant);
        if (w.clamp) c = clamp01(c);
    }
    for (int k = 0; k < 4; ++k)
        if (w.mask[k]) dst[k] = c[k];
}

// ---- two fragments at once: [RGBA of fragment k | RGBA of fragment k + 1] in one eight-lane
// vector (one AVX register; two SSE registers in the portable build), the same element-wise
// operations as the one-fragment code above, so the results are the same bits.
template <int K>
SPAN_INLINE v8f pair_lanes(v8f v) { return __builtin_shufflevector(v, v, K, K, K, K, K + 1, K + 1, K + 1, K + 1); }
SPAN_INLINE v8f cat(v4f a, v4f b) { return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7); }
SPAN_INLINE v4f low(v8f v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3); }
SPAN_INLINE v4f high(v8f v) { return __builtin_shufflevector(v, v, 4, 5, 6, 7); }
SPAN_INLINE v8f pair_alpha(v8f v) { return __builtin_shufflevector(v, v, 3, 3, 3, 3, 7, 7, 7, 7); }
// r with its alpha lanes (3 and 7) taken from a
SPAN_INLINE v8f with_alpha(v8f r, v8f a) { return __builtin_shufflevector(r, a, 0, 1, 2, 11, 4, 5, 6, 15); }

SPAN_INLINE v8f clamp01_pair(v8f c) {
#if IMGTOOL_SPAN_AVX  // (the target pragma does not define __AVX__)
    const v8f zero = splat(0), one = splat(1);
    return __builtin_ia32_maxps256(zero, __builtin_ia32_minps256(one, c));
#else
    return cat(clamp01(low(c)), clamp01(high(c)));
#endif
}

template <int K>
SPAN_INLINE v8f fetch_pair(const float* level0, const float* level1, const LevelTexels& l, bool linear) {
    auto tap = [&](int i) {
        return cat(load4(level0 + std::size_t(l.idx[i][K])), load4(level1 + std::size_t(l.idx[i][K + 1])));
    };
    if (!linear) return tap(0);
    return (tap(0) * pair_lanes<K>(l.w[0]) + tap(1) * pair_lanes<K>(l.w[1])) +
           (tap(2) * pair_lanes<K>(l.w[2]) + tap(3) * pair_lanes<K>(l.w[3]));
}

// texel() of lanes K and K + 1; false where the two filter differently (the caller goes one by one).
template <int K>
SPAN_INLINE bool texel_pair(const SamplerView& view, const Lookup8& l, v8f& out) {
    const bool linear = l.linear[K] != 0;
    if (linear != (l.linear[K + 1] != 0)) return false;
    const v8f a = fetch_pair<K>(view.data[l.d1[K]], view.data[l.d1[K + 1]], l.l1, linear);
    const float f0 = l.f[K], f1 = l.f[K + 1];
    if (f0 == 0 && f1 == 0) {
        out = a;
        return true;
    }
    const v8f b = fetch_pair<K>(view.data[l.d2[K]], view.data[l.d2[K + 1]], l.l2, linear);
    const v8f f = pair_lanes<K>(l.f);
    const v8f r = a * (1.0f - f) + b * f;
    out = cat(f0 == 0 ? low(a) : low(r), f1 == 0 ? high(a) : high(r));
    return true;
}

SPAN_INLINE v8f tex_env_pair(TexEnvMode mode, v8f p, v8f s, v8f c) {
    switch (mode) {
        case TexEnvMode::replace: return s;
        case TexEnvMode::modulate: return p * s;
        case TexEnvMode::decal: {
            const v8f as = pair_alpha(s);
            return with_alpha(p * (1.0f - as) + s * as, p);
        }
        case TexEnvMode::blend: return with_alpha(p * (1.0f - s) + c * s, p * s);
    }
    return p;
}

SPAN_INLINE v8f gather8(const float* p, int stride, int n) {
    if (stride == 1 && n == 8) return load8(p);
    alignas(32) float a[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (int k = 0; k < n; ++k) a[k] = p[k * stride];
    v8f v;
    std::memcpy(&v, a, sizeof v);
    return v;
}

}  // namespace

// One fragment's anisotropic lookup (span_shader.hpp): its K sub-lookups eight at a time.
void sample_anisotropic(const SamplerView& view, float s, float t, const float* d, float* out) {
    const float ux = d[0] * float(view.w0), vx = d[1] * float(view.h0);
    const float uy = d[2] * float(view.w0), vy = d[3] * float(view.h0);
    const float px = std::sqrt(ux * ux + vx * vx), py = std::sqrt(uy * uy + vy * vy);
    const bool major_x = px >= py;
    const float pmax = major_x ? px : py, pmin = major_x ? py : px;
    int k_count = 1;
    if (pmax > 0 && std::isfinite(pmax)) {
        const float ratio = pmin > 0 ? pmax / pmin : float(view.max_anisotropy);
        k_count = ratio >= float(view.max_anisotropy) ? view.max_anisotropy : int(std::ceil(ratio));
        if (k_count < 1) k_count = 1;
    }
    float ds = major_x ? d[0] : d[2], dt = major_x ? d[1] : d[3];
    v4f sum{0, 0, 0, 0};
    for (int k0 = 0; k0 < k_count; k0 += 8) {
        const int m = k_count - k0 < 8 ? k_count - k0 : 8;
        alignas(32) float ss[8] = {}, tt[8] = {};
        for (int k = 0; k < m; ++k) {
            const float f = (float(k0 + k) + 0.5f) / float(k_count) - 0.5f;
            ss[k] = k_count == 1 ? s : s + f * ds;
            tt[k] = k_count == 1 ? t : t + f * dt;
        }
        const float kf = float(k_count);
        const v8f dsx = splat(major_x ? d[0] / kf : d[0]), dtx = splat(major_x ? d[1] / kf : d[1]);
        const v8f dsy = splat(major_x ? d[2] : d[2] / kf), dty = splat(major_x ? d[3] : d[3] / kf);
        Lookup8 l;
        lookup8(view, load8(ss), load8(tt), dsx, dtx, dsy, dty, l);
        for (int k = 0; k < m; ++k) sum = sum + texel(view, l, k);
    }
    store4(out, k_count == 1 ? sum : sum * (1.0f / float(k_count)));
}

void sample_texture_span(const SamplerView& view, int n, const float* s, const float* t, const float* deriv,
                         float* out) {
    if (view.max_anisotropy > 1) {
        for (int k = 0; k < n; ++k) sample_anisotropic(view, s[k], t[k], deriv + 4 * k, out + 4 * k);
        return;
    }
    for (int k0 = 0; k0 < n; k0 += 8) {
        const int m = n - k0 < 8 ? n - k0 : 8;
        Lookup8 l;
        lookup8(view, gather8(s + k0, 1, m), gather8(t + k0, 1, m), gather8(deriv + 4 * k0, 4, m),
                gather8(deriv + 4 * k0 + 1, 4, m), gather8(deriv + 4 * k0 + 2, 4, m),
                gather8(deriv + 4 * k0 + 3, 4, m), l);
        for (int k = 0; k < m; ++k) store4(out + 4 * (k0 + k), texel(view, l, k));
    }
}

void shade_span(const SpanShadeSetup& su, int n, const float* lambda1, const float* lambda2, float* rgba) {
    const VaryingSetup& vs = *su.vs;
    const bool flat = su.flat_primary != nullptr;
    const v4f env_color = load4(su.env_color);
    const v8f env_color2 = cat(env_color, env_color);
    const v4f blend_color = su.write ? load4(su.write->constant) : v4f{0, 0, 0, 0};
    const WriteKind kind = su.write ? write_kind(*su.write) : WriteKind::copy;
    // Two passes per 64 fragments: the vector work of all eight blocks first (weights, levels,
    // texel indices — long dependency chains, independent between blocks), then the texel
    // fetches and the colour per fragment, so that the two overlap in the processor.
    constexpr int kBlocks = 8;
    for (int c0 = 0; c0 < n; c0 += 8 * kBlocks) {
        const int cn = n - c0 < 8 * kBlocks ? n - c0 : 8 * kBlocks;
        v8f bw[kBlocks], cw[kBlocks];
        Lookup8 look[kBlocks];
        for (int j = 0; j * 8 < cn; ++j) {
            const int k0 = c0 + 8 * j, m = n - k0 < 8 ? n - k0 : 8;
            // Perspective-correct weights (rasterizer.cpp, perspective_weights): q_i = λ_i / w_i.
            const v8f l1 = gather8(lambda1 + k0, 1, m), l2 = gather8(lambda2 + k0, 1, m);
            const v8f q0 = ((1.0f - l1) - l2) * su.iw[0], q1 = l1 * su.iw[1], q2 = l2 * su.iw[2];
            const v8f w = 1.0f / ((q0 + q1) + q2);
            const v8f b = q1 * w, c = q2 * w;
            bw[j] = b;
            cw[j] = c;
            if (su.tex) {
                const int tc = su.texcoord;
                v8f s = (vs.a0[tc] + b * vs.d1[tc]) + c * vs.d2[tc];
                v8f t = (vs.a0[tc + 1] + b * vs.d1[tc + 1]) + c * vs.d2[tc + 1];
                v8f wq = w;
                if (su.projective) {  // s/q, t/q and the derivatives' w/q (fragment_color's steps)
                    const v8f rq = 1.0f / ((vs.a0[tc + 2] + b * vs.d1[tc + 2]) + c * vs.d2[tc + 2]);
                    s = s * rq;
                    t = t * rq;
                    wq = w * rq;
                }
                const TexGradients& g = su.grad;
                lookup8(*su.tex, s, t, wq * (g.sw[0] - s * g.iw[0]), wq * (g.tw[0] - t * g.iw[0]),
                        wq * (g.sw[1] - s * g.iw[1]), wq * (g.tw[1] - t * g.iw[1]), look[j]);
            }
        }
        auto one = [&](int i) {
            const int j = i >> 3, k = i & 7, at = c0 + i;
            const float b = bw[j][k], c = cw[j][k];
            v4f col;
            if (flat) {
                col = load4(su.flat_primary);
            } else {
                const int p = su.primary;
                col = (load4(vs.a0 + p) + b * load4(vs.d1 + p)) + c * load4(vs.d2 + p);
            }
            if (su.tex) col = tex_env(su.env, col, texel(*su.tex, look[j], k), env_color);
            // + the separate specular colour (§3.10)
            if (su.secondary >= 0 && su.flat_secondary) {
                for (int q = 0; q < 3; ++q) col[q] += su.flat_secondary[q];
            } else if (su.secondary >= 0) {
                const int p = su.secondary;
                for (int q = 0; q < 3; ++q) col[q] += (vs.a0[p + q] + b * vs.d1[p + q]) + c * vs.d2[p + q];
            }
            if (su.clamp) col = clamp01(col);
            if (su.write) write_fragment(*su.write, kind, su.write->row + 4 * std::size_t(su.write->hits[at]), col, blend_color);
            else store4(rgba + 4 * at, col);
        };
        // Fragments i, i + 1 = lanes K, K + 1 of block j together (no separate specular colour,
        // and copy / SRC_ALPHA-ONE_MINUS_SRC_ALPHA / ONE-ONE writes); false: not taken.
        auto two = [&]<int K>(int j, int at) -> bool {
            v8f col;
            if (flat) {
                col = cat(load4(su.flat_primary), load4(su.flat_primary));
            } else {
                const int p = su.primary;
                col = (cat(load4(vs.a0 + p), load4(vs.a0 + p)) + pair_lanes<K>(bw[j]) * cat(load4(vs.d1 + p), load4(vs.d1 + p))) +
                      pair_lanes<K>(cw[j]) * cat(load4(vs.d2 + p), load4(vs.d2 + p));
            }
            if (su.tex) {
                v8f tx;
                if (!texel_pair<K>(*su.tex, look[j], tx)) return false;
                col = tex_env_pair(su.env, col, tx, env_color2);
            }
            if (su.clamp) col = clamp01_pair(col);
            if (!su.write) {
                std::memcpy(rgba + 4 * at, &col, sizeof col);
                return true;
            }
            const std::uint32_t h0 = su.write->hits[at], h1 = su.write->hits[at + 1];
            float* p0 = su.write->row + 4 * std::size_t(h0);
            float* p1 = su.write->row + 4 * std::size_t(h1);
            const bool adjacent = h1 == h0 + 1;
            if (kind != WriteKind::copy) {
                v8f d;
                if (adjacent) d = load8(p0);
                else d = cat(load4(p0), load4(p1));
                if (kind == WriteKind::over) {
                    const v8f a = pair_alpha(col);
                    col = col * a + d * (1.0f - a);
                } else {
                    col = col * 1.0f + d * 1.0f;
                }
                if (su.write->clamp) col = clamp01_pair(col);
            }
            if (adjacent) {
                std::memcpy(p0, &col, sizeof col);
            } else {
                store4(p0, low(col));
                store4(p1, high(col));
            }
            return true;
        };
        const bool pairs = su.secondary < 0 && (!su.write || kind == WriteKind::copy || kind == WriteKind::over ||
                                                kind == WriteKind::add);
        int i = 0;
        if (pairs) {
            for (; i + 1 < cn; i += 2) {
                const int j = i >> 3, at = c0 + i;
                bool done = false;
                switch (i & 7) {
                    case 0: done = two.template operator()<0>(j, at); break;
                    case 2: done = two.template operator()<2>(j, at); break;
                    case 4: done = two.template operator()<4>(j, at); break;
                    case 6: done = two.template operator()<6>(j, at); break;
                }
                if (!done) {
                    one(i);
                    one(i + 1);
                }
            }
        }
        for (; i < cn; ++i) one(i);
    }
}

#undef SPAN_INLINE

}  // namespace imgtool::render::raster::detail::IMGTOOL_SPAN_NS
