// Entropy decoding of JPEG scans (T.81 F.2 sequential, G.2 progressive). The scan's bytes are
// first un-stuffed (FF 00 -> FF) and cut at the RSTm markers into one segment per restart
// interval; each segment is then read with the 64-bit BitReader (codec/entropy/bit_io.hpp),
// which supplies zeros past the end and records the overrun.
#include <algorithm>
#include <cstring>
#include <string>

#include "codec/jpeg/detail/jpeg_block_mask.hpp"
#include "codec/jpeg/detail/jpeg_frame.hpp"
#include "codec/jpeg/jpeg_tables.hpp"
#include "color/core/parallel.hpp"

namespace imgtool::codec::jpeg {

namespace {

Error scan_error(const std::string& what, std::size_t base) {
    Error e = make_error(ErrorKind::corrupt_data, "jpeg: " + what);
    e.offset = base;
    return e;
}

std::int16_t clamp16(int v) { return static_cast<std::int16_t>(std::clamp(v, -32768, 32767)); }

}  // namespace

// B.1.1.5: 0xFF 0x00 is a stuffed 0xFF; 0xFF fill bytes may precede a marker; RST0..7 separate
// restart intervals; any other marker ends the scan.
void ScanData::unstuff(std::span<const std::uint8_t> data, std::size_t base) {
    bytes.resize(data.size());
    ends.clear();
    rst.clear();
    where.clear();
    std::uint8_t* out = bytes.data();
    std::size_t o = 0, i = 0;
    const std::size_t n = data.size();
    while (i < n) {
        const auto* ff = static_cast<const std::uint8_t*>(std::memchr(data.data() + i, 0xFF, n - i));
        const std::size_t j = ff ? std::size_t(ff - data.data()) : n;
        std::memcpy(out + o, data.data() + i, j - i);
        o += j - i;
        i = j;
        if (i >= n) break;
        std::size_t k = i + 1;
        while (k < n && data[k] == 0xFF) ++k;  // fill bytes
        if (k >= n) {
            i = n;
            break;
        }
        if (data[k] == 0x00) {
            out[o++] = 0xFF;
            i = k + 1;
        } else if (data[k] >= 0xD0 && data[k] <= 0xD7) {
            ends.push_back(o);
            rst.push_back(std::uint8_t(data[k] - 0xD0));
            where.push_back(base + i);
            i = k + 1;
        } else {
            break;  // a marker: the scan ends before it
        }
    }
    ends.push_back(o);
    bytes.resize(o);
    consumed = i;
}

Status check_scan(const Frame& f, const Scan& s, const TableSet& t, std::size_t base) {
    if (!f.progressive) {
        if (s.ss != 0 || s.se != 63 || s.ah != 0 || s.al != 0) {
            return scan_error("sequential scan with spectral selection or approximation", base);
        }
    } else {
        const bool dc = s.ss == 0;
        if (s.se > 63 || s.ss > s.se || (dc && s.se != 0) || (!dc && s.comps.size() != 1) ||
            s.al > 13 || (s.ah != 0 && s.ah != s.al + 1)) {
            return scan_error("invalid progressive scan parameters", base);
        }
    }
    for (const ScanComponent& c : s.comps) {
        const bool needs_dc = s.ss == 0 && (s.ah == 0 || !f.progressive);
        const bool needs_ac = s.se > 0;
        if ((needs_dc && !t.dc[c.td]) || (needs_ac && !t.ac[c.ta])) {
            return scan_error("scan uses a Huffman table that was not defined", base);
        }
    }
    return Status::success();
}

Status check_restarts(const ScanData& d, int restart_interval, long mcus, std::size_t base) {
    if (restart_interval <= 0) return Status::success();
    const long need = (mcus + restart_interval - 1) / restart_interval;
    // The markers that end segments 0 .. need-2 must be RST0, RST1, ... modulo 8.
    const long have = long(d.rst.size());
    for (long i = 0; i < std::min(have, need - 1); ++i) {
        if (d.rst[std::size_t(i)] != i % 8) {
            return scan_error("restart marker RST" + std::to_string(d.rst[std::size_t(i)]) +
                                  " out of sequence (RST" + std::to_string(i % 8) + " expected)",
                              d.where[std::size_t(i)]);
        }
    }
    if (have < need - 1) {
        return scan_error("restart marker missing: " + std::to_string(have + 1) + " of " +
                              std::to_string(need) + " restart intervals present",
                          base + d.consumed);
    }
    return Status::success();
}

ScanCursor::ScanCursor(const Frame& f, const Scan& s, const TableSet& t, int restart_interval,
                       const ScanData& data, std::size_t base)
    : frame_(f), scan_(s), data_(data), base_(base), restart_(restart_interval) {
    for (std::size_t i = 0; i < s.comps.size(); ++i) {
        const ScanComponent& c = s.comps[i];
        dc_[i] = t.dc[c.td] ? &*t.dc[c.td] : nullptr;
        ac_[i] = t.ac[c.ta] ? &*t.ac[c.ta] : nullptr;
    }
    const bool single = s.comps.size() == 1;
    const FrameComponent& c0 = f.comps[std::size_t(s.comps[0].index)];
    mcus_x_ = single ? c0.scan_bw : f.mcux;
    total_ = single ? long(c0.scan_bw) * c0.scan_bh : long(f.mcux) * f.mcuy;
}

Error ScanCursor::error(const char* what) const { return scan_error(what, base_); }

Status ScanCursor::start_segment(std::size_t segment) {
    // check_restarts guarantees the segments; without restarts everything is segment 0.
    if (segment >= data_.ends.size()) return error("entropy-coded data truncated");
    segment_ = segment;
    reader_ = BitReader(data_.segment(segment));
    pred_[0] = pred_[1] = pred_[2] = pred_[3] = 0;
    eobrun_ = 0;
    return Status::success();
}

// F.2.2: DC difference, then AC run/size symbols up to EOB.
[[gnu::always_inline]] inline bool ScanCursor::sequential(int ci, std::int16_t* blk) {
    BitReader& r = reader_;
    // DC: a code of at most 16 bits and at most 15 magnitude bits fit one refill.
    r.refill();
    const int ds = dc_[ci]->decode_fast(r);
    if (ds < 0 || ds > 15) return false;
    int diff = 0;
    if (ds != 0) {
        diff = extend(r.peek_fast(ds), ds);
        r.skip_fast(ds);
    }
    pred_[ci] = std::clamp(pred_[ci] + diff, -32768, 32767);
    blk[0] = static_cast<std::int16_t>(pred_[ci]);
    const HuffmanDecodeTable& ac = *ac_[ci];
    constexpr int kPerRefill = 56 / HuffmanDecodeTable::kLookBits;
    int k = 1;
    while (k < 64) {
        // Up to kPerRefill fast symbols (each at most kLookBits bits with its magnitude bits) per
        // refill: the refill stays out of the symbol-to-symbol dependency chain.
        r.refill();
        int n = 0;
        std::uint32_t e;
        for (;;) {
            e = ac.ac_fast(r.peek_fast(HuffmanDecodeTable::kLookBits));
            if (e == 0) break;
            r.skip_fast(int(e & 0xFF));
            const int run = int(e >> 8) & 0xFF;
            if (run == 0xFF) return true;  // EOB
            k += run;
            if (k > 63) return false;
            blk[kZigzag[k]] = static_cast<std::int16_t>(e >> 16);
            if (++k >= 64) return true;
            if (++n == kPerRefill) break;
        }
        if (e != 0) continue;
        // A longer code or magnitude, or ZRL: at most 16 + 15 bits, available after the refill.
        r.refill();
        const int rs = ac.decode(r);
        if (rs < 0) return false;
        const int run = rs >> 4, s = rs & 15;
        if (s == 0) {
            if (run != 15) break;  // EOB
            k += 16;               // ZRL
            continue;
        }
        k += run;
        if (k > 63) return false;
        blk[kZigzag[k]] = static_cast<std::int16_t>(extend(r.peek_fast(s), s));
        r.skip_fast(s);
        ++k;
    }
    return true;
}

Status ScanCursor::decode(long first, long last, std::span<const BlockTarget> targets) {
    last = std::min(last, total_);
    bool fresh = false;
    if (first != next_) {
        const long interval = restart_ > 0 ? first / restart_ : 0;
        if (restart_ > 0 ? first % restart_ != 0 : first != 0) return error("scan cursor misuse");
        if (Status st = start_segment(std::size_t(interval)); !st) return st;
        fresh = true;
    }
    const bool single = scan_.comps.size() == 1;
    // The MCU position advanced without a division per MCU; the next restart boundary likewise.
    int mx = int(first % mcus_x_), my = int(first / mcus_x_);
    long boundary = restart_ > 0 ? (first / restart_ + 1) * restart_ : -1;
    if (restart_ > 0 && first > 0 && first % restart_ == 0 && !fresh) boundary = first;
    Status st = frame_.progressive ? mcu_loop<false>(first, last, targets, single, mx, my, boundary)
                                   : mcu_loop<true>(first, last, targets, single, mx, my, boundary);
    if (!st) return st;
    next_ = last;
    return Status::success();
}

// The MCU loop of decode. Each component's blocks of the current MCU are found from a pointer
// to its MCU row's first block, advanced by h blocks per MCU (no index arithmetic per block).
template <bool Sequential>
Status ScanCursor::mcu_loop(long first, long last, std::span<const BlockTarget> targets, bool single,
                            int mx, int my, long boundary) {
    struct Geometry {
        int h, v;
        std::size_t row_step;  // coefficients from one block row to the next
        std::int16_t* at;      // the current MCU's first block
    };
    const int ncomp = int(scan_.comps.size());
    Geometry geo[4];
    auto locate = [&] {
        for (int ci = 0; ci < ncomp; ++ci) {
            Geometry& g = geo[ci];
            g.at = single ? targets[0].at(mx, my) : targets[std::size_t(ci)].at(mx * g.h, my * g.v);
        }
    };
    for (int ci = 0; ci < ncomp; ++ci) {
        const FrameComponent& k = frame_.comps[std::size_t(scan_.comps[std::size_t(ci)].index)];
        geo[ci] = {single ? 1 : k.h, single ? 1 : k.v, targets[std::size_t(ci)].stride * 64, nullptr};
    }
    if (first < last) locate();
    auto code = [&](int ci, std::int16_t* blk) { return Sequential ? sequential(ci, blk) : block(ci, blk); };
    for (long m = first; m < last; ++m) {
        if (m == boundary) {
            if (reader_.overrun()) return error("entropy-coded data truncated");
            if (Status st = start_segment(segment_ + 1); !st) return st;
            boundary += restart_;
        }
        if (single) {
            if (!code(0, geo[0].at)) return error("invalid Huffman code or coefficient");
        } else {
            for (int ci = 0; ci < ncomp; ++ci) {
                const Geometry& g = geo[ci];
                std::int16_t* row = g.at;
                for (int v = 0; v < g.v; ++v, row += g.row_step) {
                    std::int16_t* blk = row;
                    for (int h = 0; h < g.h; ++h, blk += 64) {
                        if (!code(ci, blk)) return error("invalid Huffman code or coefficient");
                    }
                }
            }
        }
        if (reader_.overrun()) return error("entropy-coded data truncated");
        if (++mx == mcus_x_) {
            mx = 0, ++my;
            if (m + 1 < last) locate();
        } else {
            for (int ci = 0; ci < ncomp; ++ci) geo[ci].at += 64 * std::size_t(geo[ci].h);
        }
    }
    return Status::success();
}

bool ScanCursor::block(int ci, std::int16_t* blk) {
    if (!frame_.progressive) return sequential(ci, blk);
    if (scan_.ss == 0) return scan_.ah == 0 ? dc_first(ci, blk) : dc_refine(blk);
    return scan_.ah == 0 ? ac_first(ci, blk) : ac_refine(ci, blk);
}

// F.2.2.1 DC difference.
bool ScanCursor::dc_diff(int ci, int& diff) {
    BitReader& r = reader_;
    const int s = dc_[ci]->decode(r);
    if (s < 0 || s > 15) return false;
    diff = s ? extend(r.get(s), s) : 0;
    return true;
}

// G.1.2.1: first DC scan, the difference scaled by 2^Al.
bool ScanCursor::dc_first(int ci, std::int16_t* blk) {
    int diff;
    if (!dc_diff(ci, diff)) return false;
    pred_[ci] = std::clamp(pred_[ci] + diff, -32768, 32767);
    blk[0] = clamp16(pred_[ci] * (1 << scan_.al));
    return true;
}

// G.1.2.1: DC refinement, one bit.
bool ScanCursor::dc_refine(std::int16_t* blk) {
    if (reader_.get(1)) blk[0] = static_cast<std::int16_t>(blk[0] | (1 << scan_.al));
    return true;
}

// G.1.2.2: first AC scan of a band with end-of-band runs.
bool ScanCursor::ac_first(int ci, std::int16_t* blk) {
    BitReader& r = reader_;
    if (eobrun_ > 0) {
        --eobrun_;
        return true;
    }
    const HuffmanDecodeTable& ac = *ac_[ci];
    for (int k = scan_.ss; k <= scan_.se; ++k) {
        r.refill();
        const int rs = ac.decode(r);
        if (rs < 0) return false;
        const int run = rs >> 4, s = rs & 15;
        if (s != 0) {
            k += run;
            if (k > scan_.se) return false;
            blk[kZigzag[k]] = clamp16(extend(r.get(s), s) * (1 << scan_.al));
        } else if (run == 15) {
            k += 15;
        } else {
            eobrun_ = (1 << run) - 1;
            if (run) eobrun_ += static_cast<int>(r.get(run));
            break;
        }
    }
    return true;
}

// G.1.2.3: AC refinement. New coefficients are ±2^Al; already nonzero ones receive a
// correction bit each as they are passed; zero runs count only zero-history coefficients. The
// walk goes through masks (zigzag order) of the band's nonzero-history coefficients: the zero
// that ends a run is found by dropping `run` zeros from the zero mask, and the correction bits of
// the nonzero coefficients passed are read together (up to 24 per read) and applied in order.
bool ScanCursor::ac_refine(int ci, std::int16_t* blk) {
    BitReader& r = reader_;
    const int p1 = 1 << scan_.al;
    const int ss = scan_.ss, se = scan_.se;
    const std::uint64_t band = (se == 63 ? ~std::uint64_t{0} : (std::uint64_t{1} << (se + 1)) - 1) &
                               ~((std::uint64_t{1} << ss) - 1);
    std::uint64_t nz = zigzag_nonzero_mask(blk) & band;
    auto from = [](int k) { return k >= 64 ? std::uint64_t{0} : ~std::uint64_t{0} << k; };
    auto correct = [&](std::uint64_t m) {
        while (m != 0) {
            int pos[24], take = 0;
            for (; m != 0 && take < 24; ++take) {
                pos[take] = kZigzag[std::size_t(__builtin_ctzll(m))];
                m &= m - 1;
            }
            const std::uint32_t bits = r.get(take);
            for (int i = 0; i < take; ++i) {
                if ((bits >> (take - 1 - i)) & 1) {
                    std::int16_t& c = blk[pos[i]];
                    if ((c & p1) == 0) c = static_cast<std::int16_t>(c >= 0 ? c + p1 : c - p1);
                }
            }
        }
    };
    int k = ss;
    if (eobrun_ == 0) {
        const HuffmanDecodeTable& ac = *ac_[ci];
        while (k <= se) {
            const int rs = ac.decode(r);
            if (rs < 0) return false;
            const int run = rs >> 4, s = rs & 15;
            int value = 0;
            if (s != 0) {
                if (s != 1) return false;
                value = r.get(1) ? p1 : -p1;
            } else if (run != 15) {
                eobrun_ = 1 << run;
                if (run) eobrun_ += static_cast<int>(r.get(run));
                break;
            }
            // The (run + 1)-th zero-history coefficient at or after k ends the run.
            std::uint64_t z = ~nz & band & from(k);
            for (int i = 0; i < run && z != 0; ++i) z &= z - 1;
            if (z == 0) {  // the run passes the end of the band
                if (value != 0) return false;
                correct(nz & from(k));
                k = se + 1;
                break;
            }
            const int t = __builtin_ctzll(z);
            correct(nz & from(k) & ((std::uint64_t{1} << t) - 1));
            if (value != 0) {
                blk[kZigzag[std::size_t(t)]] = static_cast<std::int16_t>(value);
                nz |= std::uint64_t{1} << t;
            }
            k = t + 1;
        }
    }
    if (eobrun_ > 0) {
        correct(nz & from(k));
        --eobrun_;
    }
    return true;
}

Status decode_scan_to_store(Frame& frame, const Scan& scan, const TableSet& tables,
                            int restart_interval, const ScanData& data, std::size_t base,
                            int threads) {
    std::vector<BlockTarget> targets;
    for (const ScanComponent& sc : scan.comps) {
        FrameComponent& k = frame.comps[std::size_t(sc.index)];
        targets.push_back({k.coef.data(), std::size_t(k.bw), 0});
    }
    const ScanCursor probe(frame, scan, tables, restart_interval, data, base);
    const long total = probe.mcus();
    if (restart_interval <= 0 || threads == 1 || total <= restart_interval) {
        ScanCursor cursor(frame, scan, tables, restart_interval, data, base);
        return cursor.decode(0, total, targets);
    }
    // Restart intervals are independent (E.1.4): one task per group of intervals, each with its
    // own cursor; the first error by interval index is reported, as the serial loop would.
    const std::size_t intervals = std::size_t((total + restart_interval - 1) / restart_interval);
    const std::size_t grain = std::max<std::size_t>(1, std::size_t(8192 / restart_interval + 1));
    std::vector<std::optional<Error>> errors((intervals + grain - 1) / grain);
    parallel_for(intervals, threads, grain, [&](std::size_t b, std::size_t e) {
        ScanCursor cursor(frame, scan, tables, restart_interval, data, base);
        const long first = long(b) * restart_interval;
        const long last = std::min(total, long(e) * restart_interval);
        if (Status st = cursor.decode(first, last, targets); !st) errors[b / grain] = st.error();
    });
    for (auto& e : errors) {
        if (e) return *e;
    }
    return Status::success();
}

}  // namespace imgtool::codec::jpeg
