// Run-length coding: the course's escape-symbol scheme and PackBits (Apple TN1023; TIFF 6.0
// section 9), both on elements of 1..8 bytes. Formats and their grammar: codec/lossless/rle.hpp.
//
// Every loop is instantiated per element size K, so element loads, compares and copies are
// fixed-size moves the compiler inlines; literal spans are copied with one memcpy, the escape
// byte is searched with memchr, and stretches without runs are skipped eight bytes at a time.
#include "codec/lossless/rle.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <string>
#include <type_traits>

namespace imgtool::codec {

namespace {

// ---------------------------------------------------------------------------------------------
// Output buffer for the encoders: grows geometrically, checked once per token, not per byte.
class Writer {
public:
    explicit Writer(std::size_t initial) : buf_(initial) {}

    // A pointer to at least `need` writable bytes at the current position.
    std::uint8_t* reserve(std::size_t need) {
        if (buf_.size() - pos_ < need) grow(need);
        return buf_.data() + pos_;
    }
    void advance(std::size_t n) { pos_ += n; }

    std::vector<std::uint8_t> finish() && {
        buf_.resize(pos_);
        if (buf_.capacity() > 2 * pos_ + 4096) buf_.shrink_to_fit();
        return std::move(buf_);
    }

private:
    [[gnu::noinline]] void grow(std::size_t need) {
        buf_.resize(std::max(buf_.size() * 2, pos_ + need));
    }

    std::vector<std::uint8_t> buf_;
    std::size_t pos_ = 0;
};

// The K-byte element at p as an integer in the low K bytes, for equality tests. Odd sizes
// are put together from whole loads: a memcpy of 3 bytes into a zeroed uint64 goes through the
// stack and stalls on store forwarding.
template <std::size_t K>
inline std::uint64_t load(const std::uint8_t* p) {
    if constexpr (K == 1) {
        return p[0];
    } else if constexpr (K == 2 || K == 4 || K == 8) {
        std::conditional_t<K == 2, std::uint16_t,
                           std::conditional_t<K == 4, std::uint32_t, std::uint64_t>> v;
        std::memcpy(&v, p, K);
        return v;
    } else if constexpr (K == 3) {
        return load<2>(p) | load<1>(p + 2) << 16;
    } else if constexpr (K == 5) {
        return load<4>(p) | load<1>(p + 4) << 32;
    } else if constexpr (K == 6) {
        return load<4>(p) | load<2>(p + 4) << 32;
    } else {
        static_assert(K == 7);
        return load<4>(p) | load<4>(p + 3) << 24;  // byte 3 read twice, same value
    }
}

// The number of elements equal to the one at element index i, starting there.
template <std::size_t K>
inline std::size_t run_length(const std::uint8_t* d, std::size_t i, std::size_t n) {
    const std::uint64_t v = load<K>(d + i * K);
    std::size_t j = i + 1;
    while (j < n && load<K>(d + j * K) == v) ++j;
    return j - i;
}

// For bytes: the first index j >= i with d[j] == d[j + 1], or n - 1 when there is none. Every
// byte before j is a run of one, which both encoders write as a literal; the search compares
// eight byte pairs per step (the zero-byte test on the xor of the words at i and i + 1).
inline std::size_t next_pair(const std::uint8_t* d, std::size_t i, std::size_t n) {
    if constexpr (std::endian::native == std::endian::little) {
        for (; i + 9 <= n; i += 8) {
            std::uint64_t w0, w1;
            std::memcpy(&w0, d + i, 8);
            std::memcpy(&w1, d + i + 1, 8);
            const std::uint64_t x = w0 ^ w1;  // byte b is zero iff d[i+b] == d[i+b+1]
            const std::uint64_t z = (x - 0x0101010101010101u) & ~x & 0x8080808080808080u;
            if (z != 0) return i + std::size_t(std::countr_zero(z) >> 3);
        }
    }
    while (i + 1 < n && d[i] != d[i + 1]) ++i;
    return i;
}

// For elements of K >= 2 bytes: the first index j >= i where element j equals element j + 1,
// or (StopAtEscape) element j holds the byte esc; n - 1 when there is none. Elements skipped
// are runs of one that cannot be worth a token, so they stay literal.
template <std::size_t K, bool StopAtEscape>
inline std::size_t next_candidate(const std::uint8_t* d, std::size_t i, std::size_t n,
                                  std::uint8_t esc) {
    constexpr std::uint64_t low = K == 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (8 * K)) - 1;
    const std::uint64_t esc_word = (0x0101010101010101u * esc) & low;
    for (; i + 1 < n; ++i) {
        const std::uint64_t v = load<K>(d + i * K);
        if (v == load<K>(d + (i + 1) * K)) break;
        if constexpr (StopAtEscape) {
            const std::uint64_t x = v ^ esc_word;  // a zero byte where the element holds esc
            if ((x - 0x0101010101010101u) & ~x & 0x8080808080808080u & low) break;
        }
    }
    return i;
}

bool valid_element_bytes(std::size_t k) { return k >= 1 && k <= kRleMaxElementBytes; }

// Calls f.template operator()<K>() for the runtime element size k in 1..8.
template <class F>
decltype(auto) dispatch(std::size_t k, F&& f) {
    switch (k) {
        case 1: return f.template operator()<1>();
        case 2: return f.template operator()<2>();
        case 3: return f.template operator()<3>();
        case 4: return f.template operator()<4>();
        case 5: return f.template operator()<5>();
        case 6: return f.template operator()<6>();
        case 7: return f.template operator()<7>();
        default: return f.template operator()<8>();
    }
}

// ---------------------------------------------------------------------------------------------
// Decoder errors (cold, out of line).

[[gnu::cold]] Error bad_element_bytes(std::size_t k) {
    return make_error(ErrorKind::invalid_argument,
                      "element_bytes must be 1 to 8, not " + std::to_string(k));
}

[[gnu::cold]] Error truncated(std::size_t end, std::size_t token, const std::string& what) {
    Error e = make_error(ErrorKind::corrupt_data, "truncated at byte " + std::to_string(end) +
                                                      ": " + what + " at byte " +
                                                      std::to_string(token));
    e.offset = end;
    return e;
}

[[gnu::cold]] Error corrupt(std::size_t at, const std::string& what) {
    Error e = make_error(ErrorKind::corrupt_data, what + " at byte " + std::to_string(at));
    e.offset = at;
    return e;
}

// The output would grow beyond `cap` at the token at byte `at`.
[[gnu::cold]] Error too_long(std::size_t at, std::size_t cap, bool exact) {
    Error e = exact ? make_error(ErrorKind::corrupt_data,
                                 "data decodes to more than the expected " + std::to_string(cap) +
                                     " bytes at byte " + std::to_string(at))
                    : make_error(ErrorKind::limit_exceeded,
                                 "decoded data exceeds max_output_bytes = " + std::to_string(cap) +
                                     " at byte " + std::to_string(at));
    e.offset = at;
    return e;
}

[[gnu::cold]] Error too_short(std::size_t end, std::size_t got, std::size_t expected) {
    Error e = make_error(ErrorKind::corrupt_data,
                         "truncated at byte " + std::to_string(end) + ": decoded " +
                             std::to_string(got) + " of the expected " +
                             std::to_string(expected) + " bytes");
    e.offset = end;
    return e;
}

// Fills n copies of the K-byte element at src into dst.
template <std::size_t K>
inline void fill(std::uint8_t* dst, const std::uint8_t* src, std::size_t n) {
    if constexpr (K == 1) {
        std::memset(dst, src[0], n);
    } else {
        std::uint8_t e[K];
        std::memcpy(e, src, K);
        for (std::size_t i = 0; i < n; ++i) std::memcpy(dst + i * K, e, K);
    }
}

// Runs a decoder pass twice: sizing and validating (Write = false, into nothing), then filling
// an output of exactly that size (Write = true). Both passes are the same code.
template <class Pass>
Result<std::vector<std::uint8_t>> two_pass(Pass&& pass, std::size_t cap) {
    std::size_t size = 0;
    if (auto s = pass.template operator()<false>(nullptr, cap, size); !s.ok()) return s.error();
    std::vector<std::uint8_t> out(size);
    std::size_t written = 0;
    if (auto s = pass.template operator()<true>(out.data(), size, written); !s.ok()) {
        return s.error();  // unreachable: the first pass validated the same bytes
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Escape-symbol RLE.

template <std::size_t K>
std::vector<std::uint8_t> escape_encode(const std::uint8_t* d, std::size_t size,
                                        std::uint8_t esc) {
    constexpr std::size_t B = K <= 2 ? 2 : 1;       // the shortest run a count can say
    constexpr std::size_t M = 255 + B - 1;          // the longest
    const std::size_t n = size / K;
    Writer w(size + size / 64 + 16);
    *w.reserve(1) = esc;
    w.advance(1);

    // Literal bytes [a, b) with every ESC written as ESC 0.
    auto literals = [&](std::size_t a, std::size_t b) {
        while (a < b) {
            const void* q = std::memchr(d + a, esc, b - a);
            const std::size_t span =
                q ? std::size_t(static_cast<const std::uint8_t*>(q) - (d + a)) : b - a;
            std::uint8_t* p = w.reserve(span + 2);
            std::memcpy(p, d + a, span);
            a += span;
            if (q) {
                p[span] = esc;
                p[span + 1] = 0;
                w.advance(span + 2);
                ++a;
            } else {
                w.advance(span);
            }
        }
    };
    auto token = [&](const std::uint8_t* elem, std::size_t count) {
        std::uint8_t* p = w.reserve(2 + K);
        p[0] = esc;
        p[1] = static_cast<std::uint8_t>(count - B + 1);
        std::memcpy(p + 2, elem, K);
        w.advance(2 + K);
    };

    std::size_t lit = 0;  // first element not yet written
    for (std::size_t i = 0; i < n;) {
        // Skip runs of one that cannot become tokens (for K >= 3 a single element holding three
        // escape bytes can, so the skip stops at elements containing the escape byte).
        if constexpr (K == 1) {
            i = next_pair(d, i, n);
        } else {
            i = next_candidate<K, (K >= 3)>(d, i, n, esc);
        }
        const std::size_t run = run_length<K>(d, i, n);
        const std::uint8_t* elem = d + i * K;
        std::size_t e = 0;
        for (std::size_t b = 0; b < K; ++b) e += elem[b] == esc;
        // Tokens exactly when they are shorter than literals: run·(K + e) > K + 2.
        const std::size_t per = K + e;
        if (run * per > K + 2) {
            literals(lit * K, i * K);
            std::size_t r = run;
            for (; r >= M; r -= M) token(elem, M);
            if (r > 0 && r * per > K + 2) {
                token(elem, r);
                r = 0;
            }
            lit = i + run - r;  // a short remainder stays literal
        }
        i += run;
    }
    literals(lit * K, n * K);
    return std::move(w).finish();
}

// One decoder pass over an escape stream; see two_pass.
template <bool Write, std::size_t K>
Status escape_pass(std::span<const std::uint8_t> in, std::uint8_t* out, std::size_t cap,
                   std::size_t& out_size, bool exact) {
    constexpr std::size_t B = K <= 2 ? 2 : 1;
    const std::uint8_t* d = in.data();
    const std::size_t size = in.size();
    const std::uint8_t esc = d[0];
    std::size_t p = 1, o = 0;
    while (p < size) {
        // A literal span up to the next escape byte.
        const void* q = std::memchr(d + p, esc, size - p);
        const std::size_t span =
            q ? std::size_t(static_cast<const std::uint8_t*>(q) - (d + p)) : size - p;
        if (span > cap - o) return too_long(p + (cap - o), cap, exact);
        if constexpr (Write) {
            if (span != 0) std::memcpy(out + o, d + p, span);
        }
        o += span;
        p += span;
        if (!q) break;
        // An escape token at p.
        if (size - p < 2) return truncated(size, p, "escape token without its count byte");
        const std::size_t c = d[p + 1];
        if (c == 0) {
            if (o == cap) return too_long(p, cap, exact);
            if constexpr (Write) out[o] = esc;
            ++o;
            p += 2;
            continue;
        }
        if (size - p < 2 + K) {
            return truncated(size, p,
                             "run token without its " + std::to_string(K) + "-byte element");
        }
        if (o % K != 0) {
            return corrupt(p, "run token at output byte " + std::to_string(o) +
                                  ", not on a " + std::to_string(K) + "-byte element boundary");
        }
        const std::size_t bytes = (c + B - 1) * K;
        if (bytes > cap - o) return too_long(p, cap, exact);
        if constexpr (Write) fill<K>(out + o, d + p + 2, c + B - 1);
        o += bytes;
        p += 2 + K;
    }
    if (o % K != 0) {
        return corrupt(size, "decoded size " + std::to_string(o) +
                                 " is not a multiple of the element size " + std::to_string(K));
    }
    out_size = o;
    return Status::success();
}

Result<std::vector<std::uint8_t>> escape_decode(std::span<const std::uint8_t> encoded,
                                                std::size_t k, std::size_t cap, bool exact) {
    if (!valid_element_bytes(k)) return bad_element_bytes(k);
    if (encoded.empty()) {
        Error e = make_error(ErrorKind::corrupt_data,
                             "truncated at byte 0: the escape header byte is missing");
        e.offset = 0;
        return e;
    }
    auto result = dispatch(k, [&]<std::size_t K>() {
        return two_pass(
            [&]<bool Write>(std::uint8_t* out, std::size_t c, std::size_t& size) {
                return escape_pass<Write, K>(encoded, out, c, size, exact);
            },
            cap);
    });
    if (exact && result.ok() && result->size() != cap) {
        return too_short(encoded.size(), result->size(), cap);
    }
    return result;
}

// ---------------------------------------------------------------------------------------------
// PackBits.

template <std::size_t K>
std::vector<std::uint8_t> packbits_encode_impl(const std::uint8_t* d, std::size_t size) {
    constexpr std::size_t T = K == 1 ? 3 : 2;  // shortest run written as a repeat packet
    const std::size_t n = size / K;
    Writer w(size + size / (128 * K) + 16);

    auto literals = [&](std::size_t a, std::size_t b) {  // elements [a, b)
        while (a < b) {
            const std::size_t m = std::min<std::size_t>(128, b - a);
            std::uint8_t* p = w.reserve(1 + m * K);
            p[0] = static_cast<std::uint8_t>(m - 1);
            std::memcpy(p + 1, d + a * K, m * K);
            w.advance(1 + m * K);
            a += m;
        }
    };
    auto repeat = [&](const std::uint8_t* elem, std::size_t count) {  // count in 2..128
        std::uint8_t* p = w.reserve(1 + K);
        p[0] = static_cast<std::uint8_t>(257 - count);  // 1 - count as int8
        std::memcpy(p + 1, elem, K);
        w.advance(1 + K);
    };

    std::size_t lit = 0;
    for (std::size_t i = 0; i < n;) {
        if constexpr (K == 1) {
            i = next_pair(d, i, n);
        } else {
            i = next_candidate<K, false>(d, i, n, 0);
        }
        const std::size_t run = run_length<K>(d, i, n);
        if (run >= T) {
            literals(lit, i);
            const std::uint8_t* elem = d + i * K;
            std::size_t r = run;
            for (; r >= 128; r -= 128) repeat(elem, 128);
            if (r >= T) {
                repeat(elem, r);
                r = 0;
            }
            lit = i + run - r;
        }
        i += run;
    }
    literals(lit, n);
    return std::move(w).finish();
}

template <bool Write, std::size_t K>
Status packbits_pass(std::span<const std::uint8_t> in, std::uint8_t* out, std::size_t cap,
                     std::size_t& out_size, bool exact) {
    const std::uint8_t* d = in.data();
    const std::size_t size = in.size();
    std::size_t p = 0, o = 0;
    while (p < size) {
        const std::size_t h = d[p];
        if (h < 128) {  // h + 1 literal elements
            const std::size_t bytes = (h + 1) * K;
            if (size - p - 1 < bytes) {
                return truncated(size, p,
                                 "literal packet of " + std::to_string(h + 1) +
                                     " elements (" + std::to_string(bytes) + " bytes)");
            }
            if (bytes > cap - o) return too_long(p, cap, exact);
            if constexpr (Write) std::memcpy(out + o, d + p + 1, bytes);
            o += bytes;
            p += 1 + bytes;
        } else if (h == 128) {  // no-op
            ++p;
        } else {  // 257 - h = 1 - int8(h) copies of one element
            const std::size_t count = 257 - h;
            if (size - p - 1 < K) {
                return truncated(size, p,
                                 "repeat packet without its " + std::to_string(K) +
                                     "-byte element");
            }
            if (count * K > cap - o) return too_long(p, cap, exact);
            if constexpr (Write) fill<K>(out + o, d + p + 1, count);
            o += count * K;
            p += 1 + K;
        }
    }
    out_size = o;
    return Status::success();
}

Result<std::vector<std::uint8_t>> packbits_decode_impl(std::span<const std::uint8_t> encoded,
                                                       std::size_t k, std::size_t cap,
                                                       bool exact) {
    if (!valid_element_bytes(k)) return bad_element_bytes(k);
    auto result = dispatch(k, [&]<std::size_t K>() {
        return two_pass(
            [&]<bool Write>(std::uint8_t* out, std::size_t c, std::size_t& size) {
                return packbits_pass<Write, K>(encoded, out, c, size, exact);
            },
            cap);
    });
    if (exact && result.ok() && result->size() != cap) {
        return too_short(encoded.size(), result->size(), cap);
    }
    return result;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::uint8_t rle_choose_escape(std::span<const std::uint8_t> data) {
    // Four interleaved histograms, so consecutive equal bytes do not serialise on one counter.
    std::array<std::array<std::size_t, 256>, 4> h{};
    const std::uint8_t* d = data.data();
    const std::size_t n = data.size();
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        ++h[0][d[i]];
        ++h[1][d[i + 1]];
        ++h[2][d[i + 2]];
        ++h[3][d[i + 3]];
    }
    for (; i < n; ++i) ++h[0][d[i]];
    std::size_t best = 0, best_count = SIZE_MAX;
    for (std::size_t v = 0; v < 256; ++v) {
        const std::size_t c = h[0][v] + h[1][v] + h[2][v] + h[3][v];
        if (c < best_count) {
            best = v;
            best_count = c;
        }
    }
    return static_cast<std::uint8_t>(best);
}

std::vector<std::uint8_t> rle_escape_encode(std::span<const std::uint8_t> data,
                                            std::size_t element_bytes, std::uint8_t escape) {
    if (!valid_element_bytes(element_bytes) || data.size() % element_bytes != 0) return {};
    return dispatch(element_bytes, [&]<std::size_t K>() {
        return escape_encode<K>(data.data(), data.size(), escape);
    });
}

std::vector<std::uint8_t> rle_escape_encode(std::span<const std::uint8_t> data,
                                            std::size_t element_bytes) {
    return rle_escape_encode(data, element_bytes, rle_choose_escape(data));
}

Result<std::vector<std::uint8_t>> rle_escape_decode(std::span<const std::uint8_t> encoded,
                                                    std::size_t element_bytes,
                                                    std::size_t max_output_bytes) {
    return escape_decode(encoded, element_bytes, max_output_bytes, false);
}

Result<std::vector<std::uint8_t>> rle_escape_decode_exact(std::span<const std::uint8_t> encoded,
                                                          std::size_t element_bytes,
                                                          std::size_t expected_bytes) {
    return escape_decode(encoded, element_bytes, expected_bytes, true);
}

std::vector<std::uint8_t> packbits_encode(std::span<const std::uint8_t> data,
                                          std::size_t element_bytes) {
    if (!valid_element_bytes(element_bytes) || data.size() % element_bytes != 0) return {};
    return dispatch(element_bytes, [&]<std::size_t K>() {
        return packbits_encode_impl<K>(data.data(), data.size());
    });
}

Result<std::vector<std::uint8_t>> packbits_decode(std::span<const std::uint8_t> encoded,
                                                  std::size_t element_bytes,
                                                  std::size_t max_output_bytes) {
    return packbits_decode_impl(encoded, element_bytes, max_output_bytes, false);
}

Result<std::vector<std::uint8_t>> packbits_decode_exact(std::span<const std::uint8_t> encoded,
                                                        std::size_t element_bytes,
                                                        std::size_t expected_bytes) {
    return packbits_decode_impl(encoded, element_bytes, expected_bytes, true);
}

}  // namespace imgtool::codec
