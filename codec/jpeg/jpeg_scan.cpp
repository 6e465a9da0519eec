// Entropy decoding of one JPEG scan (T.81 F.2 sequential, G.2 progressive) into the frame's
// coefficient store. The scan's bytes are first un-stuffed (FF 00 -> FF) and cut at the RSTm
// markers into one segment per restart interval; each segment is then read with the 64-bit
// BitReader (codec/entropy/bit_io.hpp), which supplies zeros past the end and records the overrun.
#include <algorithm>
#include <cstring>
#include <string>

#include "codec/jpeg/detail/jpeg_frame.hpp"
#include "codec/jpeg/jpeg_tables.hpp"

namespace imgtool::codec::jpeg {

namespace {

struct Segments {
    std::vector<std::uint8_t> bytes;   // un-stuffed entropy-coded data
    std::vector<std::size_t> ends;     // end of each restart interval in `bytes`
    std::size_t consumed = 0;          // input bytes up to the marker that ends the scan
};

// B.1.1.5: 0xFF 0x00 is a stuffed 0xFF; 0xFF fill bytes may precede a marker; RST0..7 separate
// restart intervals; any other marker ends the scan.
Segments unstuff(std::span<const std::uint8_t> data) {
    Segments s;
    s.bytes.reserve(data.size());
    std::size_t i = 0;
    const std::size_t n = data.size();
    while (i < n) {
        const auto* ff = static_cast<const std::uint8_t*>(std::memchr(data.data() + i, 0xFF, n - i));
        const std::size_t j = ff ? std::size_t(ff - data.data()) : n;
        s.bytes.insert(s.bytes.end(), data.begin() + i, data.begin() + j);
        i = j;
        if (i >= n) break;
        std::size_t k = i + 1;
        while (k < n && data[k] == 0xFF) ++k;  // fill bytes
        if (k >= n) {
            i = n;
            break;
        }
        if (data[k] == 0x00) {
            s.bytes.push_back(0xFF);
            i = k + 1;
        } else if (data[k] >= 0xD0 && data[k] <= 0xD7) {
            s.ends.push_back(s.bytes.size());
            i = k + 1;
        } else {
            break;  // a marker: the scan ends before it
        }
    }
    s.ends.push_back(s.bytes.size());
    s.consumed = i;
    return s;
}

Error scan_error(const std::string& what, std::size_t base) {
    Error e = make_error(ErrorKind::corrupt_data, "jpeg: " + what);
    e.offset = base;
    return e;
}

struct BlockRef {
    FrameComponent* comp;
    int ci;  // index into the scan's components
};

class ScanDecoder {
public:
    ScanDecoder(const Frame& f, const Scan& s, const TableSet& t) : frame_(f), scan_(s) {
        for (const ScanComponent& c : s.comps) {
            dc_[&c - s.comps.data()] = t.dc[c.td] ? &*t.dc[c.td] : nullptr;
            ac_[&c - s.comps.data()] = t.ac[c.ta] ? &*t.ac[c.ta] : nullptr;
        }
    }

    // Decodes one block of scan component ci; false on an invalid code or position.
    bool block(BitReader& r, int ci, std::int16_t* blk) {
        if (!frame_.progressive) return sequential(r, ci, blk);
        if (scan_.ss == 0) return scan_.ah == 0 ? dc_first(r, ci, blk) : dc_refine(r, blk);
        return scan_.ah == 0 ? ac_first(r, ci, blk) : ac_refine(r, ci, blk);
    }

    void reset() {
        pred_[0] = pred_[1] = pred_[2] = pred_[3] = 0;
        eobrun_ = 0;
    }

private:
    static std::int16_t clamp16(int v) {
        return static_cast<std::int16_t>(std::clamp(v, -32768, 32767));
    }

    // F.2.2.1 DC difference.
    bool dc_diff(BitReader& r, int ci, int& diff) {
        const int s = dc_[ci]->decode(r);
        if (s < 0 || s > 15) return false;
        diff = s ? extend(r.get(s), s) : 0;
        return true;
    }

    // F.2.2: DC difference, then AC run/size symbols up to EOB.
    bool sequential(BitReader& r, int ci, std::int16_t* blk) {
        int diff;
        if (!dc_diff(r, ci, diff)) return false;
        pred_[ci] = std::clamp(pred_[ci] + diff, -32768, 32767);
        blk[0] = static_cast<std::int16_t>(pred_[ci]);
        const HuffmanDecodeTable& ac = *ac_[ci];
        for (int k = 1; k < 64;) {
            r.refill();
            const std::uint32_t e = ac.ac_fast(r.peek_fast(HuffmanDecodeTable::kLookBits));
            if (e != 0) [[likely]] {
                r.skip_fast(int(e & 0xFF));
                const int run = int(e >> 8) & 0xFF;
                if (run == 0xFF) break;  // EOB
                k += run;
                if (k > 63) return false;
                blk[kZigzag[k]] = static_cast<std::int16_t>(e >> 16);
                ++k;
                continue;
            }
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

    // G.1.2.1: first DC scan, the difference scaled by 2^Al.
    bool dc_first(BitReader& r, int ci, std::int16_t* blk) {
        int diff;
        if (!dc_diff(r, ci, diff)) return false;
        pred_[ci] = std::clamp(pred_[ci] + diff, -32768, 32767);
        blk[0] = clamp16(pred_[ci] * (1 << scan_.al));
        return true;
    }

    // G.1.2.1: DC refinement, one bit.
    bool dc_refine(BitReader& r, std::int16_t* blk) {
        if (r.get(1)) blk[0] = static_cast<std::int16_t>(blk[0] | (1 << scan_.al));
        return true;
    }

    // G.1.2.2: first AC scan of a band with end-of-band runs.
    bool ac_first(BitReader& r, int ci, std::int16_t* blk) {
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

    // One correction bit for an already nonzero coefficient (G.1.2.3).
    void refine_nonzero(BitReader& r, std::int16_t& c) {
        const int p1 = 1 << scan_.al;
        if (r.get(1) && (c & p1) == 0) c = static_cast<std::int16_t>(c >= 0 ? c + p1 : c - p1);
    }

    // G.1.2.3: AC refinement. New coefficients are ±2^Al; already nonzero ones receive a
    // correction bit each as they are passed; zero runs count only zero-history coefficients.
    bool ac_refine(BitReader& r, int ci, std::int16_t* blk) {
        const int p1 = 1 << scan_.al;
        int k = scan_.ss;
        if (eobrun_ == 0) {
            const HuffmanDecodeTable& ac = *ac_[ci];
            for (; k <= scan_.se; ++k) {
                const int rs = ac.decode(r);
                if (rs < 0) return false;
                int run = rs >> 4, s = rs & 15, value = 0;
                if (s != 0) {
                    if (s != 1) return false;
                    value = r.get(1) ? p1 : -p1;
                } else if (run != 15) {
                    eobrun_ = 1 << run;
                    if (run) eobrun_ += static_cast<int>(r.get(run));
                    break;
                }
                for (; k <= scan_.se; ++k) {
                    std::int16_t& c = blk[kZigzag[k]];
                    if (c != 0) {
                        refine_nonzero(r, c);
                    } else if (--run < 0) {
                        break;
                    }
                }
                if (value != 0) {
                    if (k > scan_.se) return false;
                    blk[kZigzag[k]] = static_cast<std::int16_t>(value);
                }
            }
        }
        if (eobrun_ > 0) {
            for (; k <= scan_.se; ++k) {
                std::int16_t& c = blk[kZigzag[k]];
                if (c != 0) refine_nonzero(r, c);
            }
            --eobrun_;
        }
        return true;
    }

    const Frame& frame_;
    const Scan& scan_;
    const HuffmanDecodeTable* dc_[4] = {};
    const HuffmanDecodeTable* ac_[4] = {};
    int pred_[4] = {0, 0, 0, 0};
    int eobrun_ = 0;
};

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

}  // namespace

Result<std::size_t> decode_scan(Frame& frame, const Scan& scan, const TableSet& tables,
                                int restart_interval, std::span<const std::uint8_t> data,
                                std::size_t base) {
    if (Status st = check_scan(frame, scan, tables, base); !st) return st.error();
    const Segments seg = unstuff(data);
    ScanDecoder dec(frame, scan, tables);

    // The MCU sequence: interleaved MCUs of all scan components, or the blocks of one
    // component in its own raster (A.2.2, A.2.3).
    const bool single = scan.comps.size() == 1;
    FrameComponent& c0 = frame.comps[scan.comps[0].index];
    const int mcus_x = single ? c0.scan_bw : frame.mcux;
    const long total = single ? long(c0.scan_bw) * c0.scan_bh : long(frame.mcux) * frame.mcuy;

    std::size_t segment = 0, seg_start = 0;
    BitReader r(std::span(seg.bytes).subspan(0, seg.ends[0]));
    for (long m = 0; m < total; ++m) {
        if (restart_interval > 0 && m > 0 && m % restart_interval == 0) {
            if (Status st = r.check("jpeg: entropy-coded data"); !st) return scan_error("entropy-coded data truncated", base);
            seg_start = seg.ends[segment];
            if (segment + 1 < seg.ends.size()) ++segment;
            r = BitReader(std::span(seg.bytes).subspan(seg_start, seg.ends[segment] - seg_start));
            dec.reset();
        }
        const int mx = int(m % mcus_x), my = int(m / mcus_x);
        if (single) {
            std::int16_t* blk = &c0.coef[(std::size_t(my) * c0.bw + mx) * 64];
            if (!dec.block(r, 0, blk)) return scan_error("invalid Huffman code or coefficient", base);
        } else {
            for (std::size_t ci = 0; ci < scan.comps.size(); ++ci) {
                FrameComponent& k = frame.comps[scan.comps[ci].index];
                for (int v = 0; v < k.v; ++v) {
                    for (int h = 0; h < k.h; ++h) {
                        const std::size_t b = std::size_t(my * k.v + v) * k.bw + mx * k.h + h;
                        if (!dec.block(r, int(ci), &k.coef[b * 64])) {
                            return scan_error("invalid Huffman code or coefficient", base);
                        }
                    }
                }
            }
        }
        if (r.overrun()) return scan_error("entropy-coded data truncated", base);
    }
    return seg.consumed;
}

}  // namespace imgtool::codec::jpeg
