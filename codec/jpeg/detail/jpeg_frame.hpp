// Internal to the JPEG decoder: the frame and scan parameters read from the markers (T.81
// B.2.2 SOF, B.2.3 SOS), the un-stuffed entropy-coded data of a scan cut at its restart markers,
// and the scan cursor that decodes MCUs from it (jpeg_scan.cpp) into coefficient blocks, either
// one MCU row at a time (the streaming baseline path) or into a whole-frame coefficient store
// (progressive and multi-scan files, and the restart-parallel path).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "codec/jpeg/detail/jpeg_huffman.hpp"
#include "color/core/error.hpp"

namespace imgtool::codec::jpeg {

struct FrameComponent {
    int id = 0, h = 1, v = 1, tq = 0;
    int bw = 0, bh = 0;                // stored blocks (whole MCUs)
    int scan_bw = 0, scan_bh = 0;      // blocks of a non-interleaved scan: ceil(size / 8)
    int width = 0, height = 0;         // downsampled size: ceil(W · h / hmax), ceil(H · v / vmax)
    std::vector<std::int16_t> coef;    // whole-frame store: 64 per block, natural order (kept
                                       // across decodes by JpegDecoder; empty when streaming)
};

struct Frame {
    bool progressive = false;
    bool arithmetic = false;  // SOF9 / SOF10: arithmetic coding (Annex D), decode_arith_scan
    int width = 0, height = 0;
    int hmax = 1, vmax = 1, mcux = 0, mcuy = 0;
    std::vector<FrameComponent> comps;
};

struct ScanComponent {
    int index = 0;  // into Frame::comps
    int td = 0, ta = 0;
};

struct Scan {
    std::vector<ScanComponent> comps;
    int ss = 0, se = 63, ah = 0, al = 0;
};

struct TableSet {
    std::array<std::optional<HuffmanDecodeTable>, 4> dc, ac;
    // B.2.4.3 DAC conditioning of the arithmetic-coding tables, with the defaults of
    // F.1.4.4.1.4 (DC bounds L = 0, U = 1) and F.1.4.4.2.1 (AC Kx = 5).
    std::array<std::uint8_t, 4> dc_l{0, 0, 0, 0}, dc_u{1, 1, 1, 1}, ac_kx{5, 5, 5, 5};
};

// The entropy-coded segment of one scan with the stuffed zero bytes removed (B.1.1.5: FF 00 is a
// data FF; FF fill bytes before a marker are dropped) and cut at the RSTm markers into one
// segment per restart interval (B.2.1, E.1.4). Buffers are reused by the next unstuff().
struct ScanData {
    std::vector<std::uint8_t> bytes;  // un-stuffed data of all segments
    std::vector<std::size_t> ends;    // end of segment i in `bytes`
    std::vector<std::uint8_t> rst;    // rst[i] = m of the RSTm that ends segment i (i < ends-1)
    std::vector<std::size_t> where;   // file offset of that marker
    std::size_t consumed = 0;         // input bytes up to (not including) the marker ending the scan

    // `base` is the file offset of data[0].
    void unstuff(std::span<const std::uint8_t> data, std::size_t base);
    std::span<const std::uint8_t> segment(std::size_t i) const {
        const std::size_t b = i == 0 ? 0 : ends[i - 1];
        return std::span(bytes).subspan(b, ends[i] - b);
    }
};

// Where the decoded blocks of a scan component go: block (bx, by) of the component (in block
// units of the whole component) is at base + ((by - row0) · stride + bx) · 64.
struct BlockTarget {
    std::int16_t* base = nullptr;
    std::size_t stride = 0;  // blocks per row
    int row0 = 0;            // first block row held
    std::int16_t* at(int bx, int by) const {
        return base + ((std::size_t(by - row0)) * stride + std::size_t(bx)) * 64;
    }
};

// Checks a scan header against the frame and the defined tables (T.81 B.2.3, G.1.1.1.1).
Status check_scan(const Frame& frame, const Scan& scan, const TableSet& tables, std::size_t base);

// Checks the restart markers of a scan: with an interval of `restart_interval` MCUs, `mcus` MCUs
// need ceil(mcus / interval) segments, segment i ended by RST(i mod 8) (E.1.4). A missing or
// out-of-sequence marker is corrupt data (djpeg resynchronises with a warning instead; here
// every restart interval is independent, so the threaded decoder needs them exact).
Status check_restarts(const ScanData& data, int restart_interval, long mcus, std::size_t base);

// Decodes the MCUs of one scan in order. The MCU sequence is the interleaved MCUs of all scan
// components, or the blocks of one component in its own raster (A.2.2, A.2.3); every
// `restart_interval` MCUs a new segment starts and the predictions and EOB runs reset (F.2.1.3.1,
// G.1.2.2). A cursor decodes [first, last) of one restart interval per call of decode(), or
// consecutive MCUs across intervals; blocks it visits are written (not cleared: the caller
// zeroes them before a sequential scan).
class ScanCursor {
public:
    ScanCursor(const Frame& frame, const Scan& scan, const TableSet& tables, int restart_interval,
               const ScanData& data, std::size_t base);

    // MCUs in the scan.
    long mcus() const { return total_; }
    // MCUs per row of the scan's MCU raster.
    int mcus_per_row() const { return mcus_x_; }

    // Decodes MCUs [first, last): first must be where the previous call ended, or the start of
    // a restart interval (then the cursor moves to that interval's segment). targets: one per
    // scan component.
    Status decode(long first, long last, std::span<const BlockTarget> targets);

private:
    Status start_segment(std::size_t segment);
    Error error(const char* what) const;

    const Frame& frame_;
    const Scan& scan_;
    const ScanData& data_;
    std::size_t base_;
    int restart_;
    long total_ = 0;
    int mcus_x_ = 0;
    long next_ = -1;            // the MCU the cursor is at (-1: not started)
    std::size_t segment_ = 0;
    BitReader reader_{std::span<const std::uint8_t>{}};
    const HuffmanDecodeTable* dc_[4] = {};
    const HuffmanDecodeTable* ac_[4] = {};
    int pred_[4] = {0, 0, 0, 0};
    int eobrun_ = 0;

    template <bool Sequential>
    Status mcu_loop(long first, long last, std::span<const BlockTarget> targets, bool single, int mx,
                    int my, long boundary);
    bool block(int ci, std::int16_t* blk);
    bool sequential(int ci, std::int16_t* blk);
    bool dc_first(int ci, std::int16_t* blk);
    bool dc_refine(std::int16_t* blk);
    bool ac_first(int ci, std::int16_t* blk);
    bool ac_refine(int ci, std::int16_t* blk);
    bool dc_diff(int ci, int& diff);
};

// Decodes a whole scan into the frame's coefficient stores (which must be allocated and zeroed
// before the first scan), the restart intervals on up to `threads` threads (identical results
// for any count). `data` must have been unstuffed from this scan.
Status decode_scan_to_store(Frame& frame, const Scan& scan, const TableSet& tables,
                            int restart_interval, const ScanData& data, std::size_t base,
                            int threads);

}  // namespace imgtool::codec::jpeg
