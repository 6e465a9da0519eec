// Baseline JPEG encoder; see jpeg_encoder.hpp. Structure of the file written (T.81 Annex B):
// SOI, APP0 "JFIF" 1.01, DQT, SOF0, DHT, [DRI], SOS, entropy-coded data with RSTm markers, EOI.
#include "codec/jpeg/jpeg_encoder.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>

#include <immintrin.h>

#include "codec/entropy/bit_io.hpp"
#include "codec/jpeg/dct.hpp"
#include "codec/jpeg/detail/jpeg_bit_sink.hpp"
#include "codec/jpeg/detail/jpeg_block_mask.hpp"
#include "codec/jpeg/detail/jpeg_color.hpp"
#include "codec/jpeg/detail/jpeg_encoder_parts.hpp"
#include "codec/jpeg/detail/jpeg_huffman.hpp"
#include "codec/jpeg/detail/jpeg_progressive.hpp"
#include "codec/jpeg/jpeg_tables.hpp"
#include "codec/jpeg/detail/jpeg_trellis.hpp"
#include "color/core/parallel.hpp"

namespace imgtool::codec {

using namespace jpeg;

namespace {

// Replicates the image to whole MCUs and converts it to the component planes at full
// resolution (each pw × ph), then downsamples the chroma planes.
void make_planes(ConstImageView img, std::vector<Component>& comps, int hmax, int vmax, int threads) {
    const int w = img.width(), h = img.height();
    const int pw = comps[0].bw * 8 * hmax / comps[0].h, ph = comps[0].bh * 8 * vmax / comps[0].v;
    const bool color = comps.size() == 3;
    std::vector<std::uint8_t> full[3];
    for (std::size_t c = 0; c < comps.size(); ++c) full[c].resize(std::size_t(pw) * ph);
    parallel_for(std::size_t(ph), threads, 64, [&](std::size_t y0, std::size_t y1) {
        for (int y = int(y0); y < int(y1); ++y) {
            const std::size_t o = std::size_t(y) * pw;
            const auto* src = img.row_as<std::uint8_t>(std::min(y, h - 1));
            if (color) {
                rgb_to_ycbcr_row(src, w, &full[0][o], &full[1][o], &full[2][o]);
            } else {
                std::memcpy(&full[0][o], src, std::size_t(w));
            }
            for (std::size_t c = 0; c < comps.size(); ++c) {
                std::fill(full[c].begin() + o + w, full[c].begin() + o + pw, full[c][o + w - 1]);
            }
        }
    });
    for (std::size_t c = 0; c < comps.size(); ++c) {
        Component& k = comps[c];
        const int cw = k.bw * 8, ch = k.bh * 8;
        const int fx = hmax / k.h, fy = vmax / k.v;
        if (fx == 1 && fy == 1) {
            k.plane = std::move(full[c]);
            continue;
        }
        k.plane.resize(std::size_t(cw) * ch);
        parallel_for(std::size_t(ch), threads, 64, [&](std::size_t y0, std::size_t y1) {
            for (int y = int(y0); y < int(y1); ++y) {
                const std::uint8_t* r0 = &full[c][std::size_t(y * fy) * pw];
                std::uint8_t* dst = &k.plane[std::size_t(y) * cw];
                if (fy == 2) {
                    downsample_h2v2(r0, r0 + pw, cw, dst);
                } else {
                    downsample_h2v1(r0, cw, dst);
                }
            }
        });
    }
}

// Bit i set when v[i] != 0, for 64 coefficients: SSE2 (baseline x86-64) compares eight at a
// time, packs the results to bytes and gathers their sign bits.
std::uint64_t nonzero_mask(const std::int16_t* v) {
    const auto* p = reinterpret_cast<const __m128i*>(v);
    const __m128i zero = _mm_setzero_si128();
    std::uint64_t zeros = 0;
    for (int i = 0; i < 4; ++i) {
        const __m128i a = _mm_cmpeq_epi16(_mm_loadu_si128(p + 2 * i), zero);
        const __m128i b = _mm_cmpeq_epi16(_mm_loadu_si128(p + 2 * i + 1), zero);
        zeros |= std::uint64_t(std::uint32_t(_mm_movemask_epi8(_mm_packs_epi16(a, b)))) << (16 * i);
    }
    return ~zeros;
}

// Accurate integer FDCT and quantization (codec/jpeg/dct.hpp fdct_quantize), reordered to zigzag;
// also records per block the mask of nonzero coefficients (bit k = zigzag position k). With
// `raw`, also keeps every block's FDCT output (natural order, 8× the coefficients) for the trellis.
void transform(Component& k, const std::array<std::uint16_t, 64>& quant, int threads,
               std::vector<std::int16_t>* raw) {
    const int cw = k.bw * 8;
    const std::size_t blocks = std::size_t(k.bw) * k.bh;
    k.coef.resize(blocks * 64);
    k.nonzero.resize(blocks);
    if (raw) raw->resize(blocks * 64);
    const QuantDivisors divisors(quant.data());
    parallel_for(std::size_t(k.bh), threads, 8, [&](std::size_t r0, std::size_t r1) {
        std::vector<std::int16_t> natural(std::size_t(k.bw) * 64);
        alignas(32) std::int32_t data[64];
        for (int by = int(r0); by < int(r1); ++by) {
            if (raw) {  // the FDCT kept, then the rounding of fdct_quantize_scalar
                for (int bx = 0; bx < k.bw; ++bx) {
                    const std::uint8_t* src = &k.plane[std::size_t(by * 8) * cw + std::size_t(bx) * 8];
                    for (int y = 0; y < 8; ++y) {
                        for (int x = 0; x < 8; ++x) data[y * 8 + x] = src[y * cw + x] - 128;
                    }
                    fdct_islow(data);
                    std::int16_t* keep = raw->data() + (std::size_t(by) * k.bw + std::size_t(bx)) * 64;
                    std::int16_t* nat = &natural[std::size_t(bx) * 64];
                    for (int i = 0; i < 64; ++i) {
                        keep[i] = static_cast<std::int16_t>(data[i]);
                        const std::int32_t v = data[i];
                        const std::uint32_t a = static_cast<std::uint32_t>(v < 0 ? -v : v) + divisors.half[i];
                        const auto r = static_cast<std::int32_t>((std::uint64_t{a} * divisors.recip[i]) >> 32);
                        nat[i] = static_cast<std::int16_t>(v < 0 ? -r : r);
                    }
                }
            } else {
                fdct_quantize_row(&k.plane[std::size_t(by * 8) * cw], cw, k.bw, divisors, natural.data());
            }
            for (int bx = 0; bx < k.bw; ++bx) {
                const std::size_t b = std::size_t(by) * k.bw + std::size_t(bx);
                std::int16_t* out = &k.coef[b * 64];
                const std::int16_t* nat = &natural[std::size_t(bx) * 64];
                for (int i = 0; i < 64; ++i) out[i] = nat[kZigzag[i]];
                k.nonzero[b] = nonzero_mask(out);
            }
        }
    });
}

struct Counts {
    std::array<std::uint64_t, 256> dc{}, ac{};
};

// The symbols write_block would emit, counted; the nonzero mask lets the loop jump from one
// nonzero coefficient to the next.
void count_ac(const std::int16_t* zz, std::uint64_t nonzero, Counts& c) {
    std::uint64_t m = nonzero & ~std::uint64_t{1};
    int prev = 0;
    while (m != 0) {
        const int k = __builtin_ctzll(m);
        m &= m - 1;
        int run = k - prev - 1;
        prev = k;
        for (; run >= 16; run -= 16) ++c.ac[0xF0];
        ++c.ac[(run << 4) | magnitude_bits(zz[k])];
    }
    if (prev < 63) ++c.ac[0];
}

void count_block(const std::int16_t* zz, std::uint64_t nonzero, int& pred, Counts& c) {
    const int diff = zz[0] - pred;
    pred = zz[0];
    ++c.dc[magnitude_bits(diff)];
    count_ac(zz, nonzero, c);
}

// Luma activity model of --tune ssim (jpeg_trellis.hpp ActivityModel): strength β and variance
// floor ε (sample units²), with the default tables of --rdo and its α (jpeg_encoder.hpp),
// chosen on data/images by BD-rate against libjpeg -optimize in PSNR-RGB, PSNR-Y and SSIM-Y
// (README, JPEG section: β 0.3–0.7, ε 4–1024, α 0.025–0.07 measured).
constexpr double kSsimBeta = 0.5;
constexpr double kSsimEpsilon = 64;
constexpr const char* kRdoDefaultTables = "ms-ssim";

// Per block of the luma plane the λ factor of the activity model (empty: all 1, tune psnr).
std::vector<float> activity_factors(const std::vector<std::int16_t>& raw, JpegTune tune) {
    if (tune != JpegTune::ssim || raw.empty()) return {};
    ActivityModel a;
    a.beta = kSsimBeta;
    a.epsilon = kSsimEpsilon;
    const std::size_t blocks = raw.size() / 64;
    std::vector<float> f(blocks);
    double sum = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
        f[b] = float(block_variance(&raw[b * 64]));
        sum += std::log(f[b] + a.epsilon);
    }
    a.log_mean = sum / double(blocks);
    for (float& v : f) v = float(a.factor(v));
    return f;
}

// Re-quantizes every block by trellis_quantize_rounded with rates from `params` (per table), λ
// scaled per block by the activity model.
// Adds the AC symbols of the result to `counts` (the DC values are left as they were).
void trellis_component(Component& k, const std::vector<std::int16_t>& raw,
                       const std::array<std::uint16_t, 64>& quant, const TrellisParams& params,
                       const std::vector<float>& factors, Counts& counts) {
    const std::size_t blocks = std::size_t(k.bw) * k.bh;
    TrellisParams p = params;
    alignas(32) std::int16_t out[64];
    for (std::size_t b = 0; b < blocks; ++b) {
        std::int16_t* coef = &k.coef[b * 64];
        if ((k.nonzero[b] >> 1) == 0) {  // no AC coefficient to trade
            ++counts.ac[0];
            continue;
        }
        const std::int16_t* fdct8 = &raw[b * 64];
        p.lambda = factors.empty() ? params.lambda : params.lambda * factors[b];
        const std::uint64_t mask = trellis_quantize_rounded(fdct8, quant.data(), p, coef, k.nonzero[b], out);
        std::memcpy(coef, out, sizeof out);
        k.nonzero[b] = mask;
        count_ac(coef, mask, counts);
    }
}

// The streaming baseline encoder: per MCU row, the image rows (the last one repeated below the
// image, the last column to the right: edge replication to whole MCUs) to YCbCr strips of
// 8·vmax rows, chroma downsampled, then each block through fdct_quantize into one MCU row of
// zigzag coefficients, then the Huffman codes of the row's MCUs; every `restart` MCUs the
// interval is closed (padded, stuffed) and RSTm written. The bytes equal those of the
// whole-image path (the tests compare).
// MCUs [m0, m1) (m0 at a restart boundary): the rows they lie in are transformed (a row shared
// with the neighbouring range is transformed by both), the entropy-coded bytes with the RSTm of
// the boundaries inside the range appended to `out`, the last interval closed.
void encode_mcus(ConstImageView img, const std::vector<Component>& comps, int hmax, int vmax, int mcux,
                 const std::array<std::uint16_t, 64> (&quant)[2], const PackedCodes (&dc)[2],
                 const PackedCodes (&ac)[2], int restart, long m0, long m1, std::vector<std::uint8_t>& out,
                 JpegEncodeStageTimes* times) {
    // The clock is read between stages only when times are asked for.
    using Clock = std::chrono::steady_clock;
    Clock::time_point last = times ? Clock::now() : Clock::time_point{};
    auto mark = [&](double JpegEncodeStageTimes::*slot) {
        if (!times) return;
        const Clock::time_point now = Clock::now();
        times->*slot += std::chrono::duration<double>(now - last).count();
        last = now;
    };
    const int width = img.width(), height = img.height();
    const int pw = mcux * 8 * hmax, rows = 8 * vmax;
    const bool color = comps.size() == 3;
    std::vector<std::uint8_t> full[3], strip[3];
    std::vector<std::int16_t> coef[3];
    std::vector<std::uint64_t> mask[3];
    std::vector<std::uint16_t> sym[3];
    for (std::size_t c = 0; c < comps.size(); ++c) {
        const Component& k = comps[c];
        full[c].resize(std::size_t(pw) * rows);
        strip[c].resize(std::size_t(k.bw) * 8 * std::size_t(k.v) * 8);
        coef[c].resize(std::size_t(k.bw) * std::size_t(k.v) * 64);
        mask[c].resize(std::size_t(k.bw) * std::size_t(k.v));
        sym[c].resize(coef[c].size());
    }
    // Symbol data precomputed by SIMD pays off when blocks have many nonzero coefficients
    // (high quality); decided per MCU row from the previous row's count (the bytes do not
    // depend on it).
    bool symbols = false;
    const QuantDivisors divisors[2] = {QuantDivisors(quant[0].data()), QuantDivisors(quant[1].data())};
    BitSink sink;
    int pred[3] = {0, 0, 0};
    const int my0 = int(m0 / mcux), my1 = int((m1 - 1) / mcux) + 1;
    for (int my = my0; my < my1; ++my) {
        for (int r = 0; r < rows; ++r) {
            const int y = std::min(my * rows + r, height - 1);
            const auto* src = img.row_as<std::uint8_t>(y);
            const std::size_t o = std::size_t(r) * pw;
            if (color) {
                rgb_to_ycbcr_row(src, width, &full[0][o], &full[1][o], &full[2][o]);
            } else {
                std::memcpy(&full[0][o], src, std::size_t(width));
            }
            for (std::size_t c = 0; c < comps.size(); ++c) {
                std::fill(full[c].begin() + std::ptrdiff_t(o) + width, full[c].begin() + std::ptrdiff_t(o) + pw,
                          full[c][o + std::size_t(width) - 1]);
            }
        }
        mark(&JpegEncodeStageTimes::color_s);
        for (std::size_t c = 0; c < comps.size(); ++c) {
            const Component& k = comps[c];
            const int cw = k.bw * 8, fx = hmax / k.h, fy = vmax / k.v;
            const std::uint8_t* plane = full[c].data();
            if (fx != 1 || fy != 1) {
                for (int y = 0; y < 8 * k.v; ++y) {
                    const std::uint8_t* r0 = &full[c][std::size_t(y * fy) * pw];
                    std::uint8_t* dst = &strip[c][std::size_t(y) * cw];
                    if (fy == 2) {
                        downsample_h2v2(r0, r0 + pw, cw, dst);
                    } else {
                        downsample_h2v1(r0, cw, dst);
                    }
                }
                plane = strip[c].data();
                mark(&JpegEncodeStageTimes::downsample_s);
            }
            for (int v = 0; v < k.v; ++v) {
                const std::size_t b0 = std::size_t(v) * k.bw;
                fdct_quantize_row(plane + std::size_t(v * 8) * cw, cw, k.bw, divisors[k.tq], &coef[c][b0 * 64]);
                for (int bx = 0; bx < k.bw; ++bx) {
                    const std::size_t b = b0 + std::size_t(bx);
                    mask[c][b] = zigzag_nonzero_mask(&coef[c][b * 64]);  // natural order
                    if (symbols) block_symbols(&coef[c][b * 64], &sym[c][b * 64]);
                }
            }
            mark(&JpegEncodeStageTimes::dct_s);
        }
        const int mx0 = my == my0 ? int(m0 % mcux) : 0;
        const int mx1 = my == my1 - 1 ? int((m1 - 1) % mcux) + 1 : mcux;
        for (int mx = mx0; mx < mx1; ++mx) {
            const long m = long(my) * mcux + mx;
            if (restart > 0 && m > m0 && m % restart == 0) {
                sink.finish(out);
                out.push_back(0xFF);
                out.push_back(static_cast<std::uint8_t>(0xD0 + int(((m / restart) - 1) & 7)));
                pred[0] = pred[1] = pred[2] = 0;
            }
            for (std::size_t c = 0; c < comps.size(); ++c) {
                const Component& k = comps[c];
                for (int v = 0; v < k.v; ++v) {
                    for (int h = 0; h < k.h; ++h) {
                        const std::size_t b = std::size_t(v) * k.bw + std::size_t(mx * k.h + h);
                        sink.block<true>(&coef[c][b * 64], mask[c][b], pred[c], dc[k.tq], ac[k.tq],
                                         symbols ? &sym[c][b * 64] : nullptr);
                    }
                }
            }
        }
        std::uint64_t nonzero = 0, blocks = 0;
        for (std::size_t c = 0; c < comps.size(); ++c) {
            nonzero += count_bits(mask[c].data(), mask[c].size());
            blocks += mask[c].size();
        }
        symbols = nonzero > 10 * blocks;
        mark(&JpegEncodeStageTimes::entropy_s);
    }
    sink.finish(out);
    mark(&JpegEncodeStageTimes::entropy_s);
}

}  // namespace

Result<std::vector<std::uint8_t>> encode_jpeg(ConstImageView image, const JpegEncodeOptions& o) {
    if (image.type() != SampleType::uint8 || (image.channels() != 1 && image.channels() != 3)) {
        return make_error(ErrorKind::invalid_argument,
                          "jpeg: the encoder takes 8-bit grey or RGB images");
    }
    if (image.empty() || image.width() > 65535 || image.height() > 65535) {
        return make_error(ErrorKind::invalid_argument, "jpeg: image size must be 1..65535");
    }
    if (o.quality < 1 || o.quality > 100) {
        return make_error(ErrorKind::invalid_argument, "jpeg: quality must be 1..100");
    }
    if (o.rdo && !(o.rdo_alpha >= 0 && o.rdo_alpha < 100)) {
        return make_error(ErrorKind::invalid_argument, "jpeg: rdo_alpha must be in [0, 100)");
    }
    if (o.restart_interval < 0 || o.restart_interval > 65535) {
        return make_error(ErrorKind::invalid_argument, "jpeg: restart interval must be 0..65535");
    }
    const bool color = image.channels() == 3;
    std::vector<Component> comps(color ? 3 : 1);
    if (color) {
        comps[0].h = o.subsampling == JpegSubsampling::s444 ? 1 : 2;
        comps[0].v = o.subsampling == JpegSubsampling::s420 ? 2 : 1;
        comps[1].tq = comps[2].tq = 1;
    }
    for (std::size_t c = 0; c < comps.size(); ++c) comps[c].id = int(c) + 1;
    const int hmax = comps[0].h, vmax = comps[0].v;
    const int mcux = (image.width() + 8 * hmax - 1) / (8 * hmax);
    const int mcuy = (image.height() + 8 * vmax - 1) / (8 * vmax);
    for (Component& k : comps) {
        k.bw = mcux * k.h;
        k.bh = mcuy * k.v;
        const int cw = (image.width() * k.h + hmax - 1) / hmax;
        const int ch = (image.height() * k.v + vmax - 1) / vmax;
        k.scan_bw = (cw + 7) / 8;
        k.scan_bh = (ch + 7) / 8;
    }
    // Base tables: the caller's, else Annex K, or with --rdo the ms-ssim set (measured best with
    // the trellis on data/images; README, JPEG section).
    const auto base = o.base_tables ? *o.base_tables
                      : o.rdo       ? *find_quant_tables(kRdoDefaultTables)
                                    : std::array<std::array<std::uint16_t, 64>, 2>{kLumaQuant, kChromaQuant};
    const std::array<std::uint16_t, 64> quant[2] = {scaled_quant_table(base[0], o.quality),
                                                    scaled_quant_table(base[1], o.quality)};
    const int threads = resolve_threads(o.threads);
    // One pass per MCU row (colour conversion, downsampling, DCT, quantization and Huffman
    // coding of a row before the next: the working set stays in the caches) when nothing needs
    // the whole image's coefficients first — with restart intervals and threads > 1, bands of
    // intervals streamed in parallel; else the stages over the whole image, each on `threads`
    // threads (the entropy coding by restart interval).
    const bool streaming = !o.optimize && !o.rdo && !o.progressive && (threads == 1 || o.restart_interval > 0);
    std::vector<std::vector<std::int16_t>> raw(o.rdo ? comps.size() : 0);
    if (!streaming) {
        make_planes(image, comps, hmax, vmax, threads);
        for (std::size_t c = 0; c < comps.size(); ++c) {
            transform(comps[c], quant[comps[c].tq], threads, o.rdo ? &raw[c] : nullptr);
        }
    }

    const std::size_t ntables = color ? 2 : 1;
    HuffmanTable dc_t[2], ac_t[2];
    // Optimized tables: fitted to this image's symbols (a counting pass).
    Counts counts[2];
    auto fit_from_counts = [&] {
        for (std::size_t t = 0; t < ntables; ++t) {
            dc_t[t] = optimal_table(counts[t].dc);
            ac_t[t] = optimal_table(counts[t].ac);
        }
    };
    auto fit_tables = [&] {
        counts[0] = counts[1] = Counts{};
        int pred[3] = {0, 0, 0};
        for_each_mcu(
            comps, mcux, mcuy, o.restart_interval,
            [&](std::size_t c, std::size_t b) {
                count_block(&comps[c].coef[b * 64], comps[c].nonzero[b], pred[c], counts[comps[c].tq]);
            },
            [&] { pred[0] = pred[1] = pred[2] = 0; });
        fit_from_counts();
    };
    bool fitted = false;
    if (o.rdo) {
        // Rates from the tables of the plainly rounded coefficients, then trellis.
        fit_tables();
        TrellisParams params[2];
        for (std::size_t t = 0; t < ntables; ++t) {
            auto e = make_encode_table(ac_t[t]);
            if (!e) return e.error();
            params[t].set_code_lengths(e->length);
            // One λ for the whole image in units of RGB squared error: a chroma sample of a
            // subsampled plane covers hmax·vmax pixels, so its error counts that many times.
            params[t].lambda = trellis_lambda(quant[0].data(), o.rdo_alpha) /
                               (t == 0 ? 1.0 : double(hmax * vmax));
        }
        // The trellis keeps the DC values: their counts stay, the AC ones are counted anew.
        for (Counts& c : counts) c.ac = {};
        for (std::size_t c = 0; c < comps.size(); ++c) {
            const std::vector<float> factors = c == 0 ? activity_factors(raw[0], o.tune) : std::vector<float>{};
            trellis_component(comps[c], raw[c], quant[comps[c].tq], params[comps[c].tq], factors,
                              counts[comps[c].tq]);
        }
        raw = {};
        fit_from_counts();
        fitted = true;
    }
    for (Component& k : comps) k.plane = {};

    // Huffman tables: Annex K.3, or fitted to this image's symbols (progressive files fit
    // them per scan).
    if (o.optimize || o.rdo) {
        if (!o.progressive && !fitted) fit_tables();
    } else {
        dc_t[0] = HuffmanTable::from_spec(standard_dc_luma());
        ac_t[0] = HuffmanTable::from_spec(standard_ac_luma());
        dc_t[1] = HuffmanTable::from_spec(standard_dc_chroma());
        ac_t[1] = HuffmanTable::from_spec(standard_ac_chroma());
    }
    HuffmanEncodeTable dc_e[2], ac_e[2];
    for (std::size_t t = 0; t < (o.progressive ? 0 : ntables); ++t) {
        auto d = make_encode_table(dc_t[t]);
        auto a = make_encode_table(ac_t[t]);
        if (!d || !a) return make_error(ErrorKind::invalid_argument, "jpeg: bad Huffman table");
        dc_e[t] = *d;
        ac_e[t] = *a;
    }

    Writer w;
    w.marker(0xD8);  // SOI
    // APP0 JFIF 1.01, aspect ratio 1:1, no thumbnail (JFIF 1.02 §"JFIF APP0 marker").
    w.marker(0xE0);
    w.u16(16);
    for (char ch : {'J', 'F', 'I', 'F', '\0'}) w.u8(ch);
    w.u8(1), w.u8(1), w.u8(0), w.u16(1), w.u16(1), w.u8(0), w.u8(0);
    for (int t = 0; t < (color ? 2 : 1); ++t) {  // DQT, 8-bit entries in zigzag order
        w.marker(0xDB);
        w.u16(67);
        w.u8(t);
        for (int i = 0; i < 64; ++i) w.u8(quant[t][kZigzag[i]]);
    }
    w.marker(o.progressive ? 0xC2 : 0xC0);  // SOF2 / SOF0
    w.u16(8 + 3 * int(comps.size()));
    w.u8(8);
    w.u16(image.height());
    w.u16(image.width());
    w.u8(int(comps.size()));
    for (const Component& k : comps) w.u8(k.id), w.u8(k.h << 4 | k.v), w.u8(k.tq);
    if (o.restart_interval > 0) {
        w.marker(0xDD);
        w.u16(4);
        w.u16(o.restart_interval);
    }
    if (o.progressive) {
        write_progressive(w, {comps, mcux, mcuy, o.restart_interval},
                          o.optimize_scans.value_or(o.rdo));
        w.marker(0xD9);  // EOI
        return std::move(w.out);
    }
    for (int t = 0; t < (color ? 2 : 1); ++t) {
        write_dht(w, 0x00 | t, dc_t[t]);
        write_dht(w, 0x10 | t, ac_t[t]);
    }
    w.marker(0xDA);  // SOS: all components, Ss = 0, Se = 63, Ah = Al = 0
    w.u16(6 + 2 * int(comps.size()));
    w.u8(int(comps.size()));
    for (const Component& k : comps) w.u8(k.id), w.u8(k.tq << 4 | k.tq);
    w.u8(0), w.u8(63), w.u8(0);

    // Entropy coding, restart interval by restart interval (each starts with zero predictions,
    // F.1.2.1.3, and is padded to a byte, F.1.2.3): intervals coded on separate threads give
    // the same bytes, joined in order with RST0..7 between them (B.2.1).
    const PackedCodes dc_p[2] = {PackedCodes(dc_e[0]), PackedCodes(dc_e[1])};
    const PackedCodes ac_p[2] = {PackedCodes(ac_e[0]), PackedCodes(ac_e[1])};
    const long total = long(mcux) * mcuy;
    if (streaming) {
        if (threads == 1 || o.restart_interval == 0) {
            if (o.stage_times) *o.stage_times = {};
            encode_mcus(image, comps, hmax, vmax, mcux, quant, dc_p, ac_p, o.restart_interval, 0, total, w.out,
                        o.stage_times);
        } else {
            // Bands of whole restart intervals, each streamed on its own thread; joined in order
            // with the RSTm of the band boundaries: the bytes of the serial pass.
            const long ri = o.restart_interval;
            const std::size_t intervals = std::size_t((total + ri - 1) / ri);
            const std::size_t per_band = std::max<std::size_t>(1, std::size_t((long(mcux) * 2 + ri - 1) / ri));
            const std::size_t bands = (intervals + per_band - 1) / per_band;
            std::vector<std::vector<std::uint8_t>> parts(bands);
            parallel_for(bands, threads, 1, [&](std::size_t b0, std::size_t b1) {
                for (std::size_t b = b0; b < b1; ++b) {
                    const long m0 = long(b * per_band) * ri, m1 = std::min(total, long((b + 1) * per_band) * ri);
                    encode_mcus(image, comps, hmax, vmax, mcux, quant, dc_p, ac_p, o.restart_interval, m0, m1,
                                parts[b], nullptr);
                }
            });
            for (std::size_t b = 0; b < bands; ++b) {
                if (b > 0) w.marker(0xD0 + int(((b * per_band) - 1) & 7));
                w.out.insert(w.out.end(), parts[b].begin(), parts[b].end());
            }
        }
        w.marker(0xD9);  // EOI
        return std::move(w.out);
    }
    auto code_mcus = [&](long m0, long m1, BitSink& sink) {
        int pred[3] = {0, 0, 0};
        for (long m = m0; m < m1; ++m) {
            const int mx = int(m % mcux), my = int(m / mcux);
            for (std::size_t c = 0; c < comps.size(); ++c) {
                const Component& k = comps[c];
                for (int v = 0; v < k.v; ++v) {
                    for (int h = 0; h < k.h; ++h) {
                        const std::size_t b = std::size_t(my * k.v + v) * k.bw + std::size_t(mx * k.h + h);
                        sink.block(&k.coef[b * 64], k.nonzero[b], pred[c], dc_p[k.tq], ac_p[k.tq]);
                    }
                }
            }
        }
    };
    if (o.restart_interval == 0) {
        BitSink sink;
        code_mcus(0, total, sink);
        sink.finish(w.out);
    } else {
        const long ri = o.restart_interval;
        const std::size_t intervals = std::size_t((total + ri - 1) / ri);
        const std::size_t grain = std::max<std::size_t>(1, std::size_t(4096 / ri + 1));
        std::vector<std::vector<std::uint8_t>> parts(intervals);
        parallel_for(intervals, threads == 1 ? 1 : threads, grain, [&](std::size_t i0, std::size_t i1) {
            BitSink sink;
            for (std::size_t i = i0; i < i1; ++i) {
                code_mcus(long(i) * ri, std::min(total, long(i + 1) * ri), sink);
                sink.finish(parts[i]);
            }
        });
        for (std::size_t i = 0; i < intervals; ++i) {
            if (i > 0) w.marker(0xD0 + int((i - 1) & 7));
            w.out.insert(w.out.end(), parts[i].begin(), parts[i].end());
        }
    }
    w.marker(0xD9);  // EOI
    return std::move(w.out);
}

}  // namespace imgtool::codec
