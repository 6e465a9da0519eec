// JPEG decoder: marker parsing (T.81 Annex B), then the output stage: accurate integer IDCT of
// every block, chroma upsampling and YCbCr -> RGB. Entropy decoding is in jpeg_scan.cpp
// (Huffman) and jpeg_arith_scan.cpp (arithmetic).
#include "codec/jpeg/jpeg_decoder.hpp"

#include <algorithm>
#include <cstring>
#include <array>
#include <chrono>
#include <optional>
#include <string>

#include "codec/jpeg/detail/jpeg_arith.hpp"
#include "codec/jpeg/detail/jpeg_frame.hpp"
#include "codec/jpeg/detail/jpeg_output.hpp"
#include "codec/jpeg/jpeg_tables.hpp"
#include "color/core/byte_reader.hpp"
#include "color/core/parallel.hpp"

namespace imgtool::codec {

using namespace jpeg;

namespace {

Error corrupt(const std::string& what, std::size_t offset) {
    Error e = make_error(ErrorKind::corrupt_data, "jpeg: " + what);
    e.offset = offset;
    return e;
}

struct Parser {
    Frame frame;
    bool have_frame = false;
    TableSet tables;
    std::array<std::optional<std::array<std::uint16_t, 64>>, 4> quant;
    int restart_interval = 0;
    int scans = 0;
    ImageLimits limits;
    std::size_t file_size = 0;
    bool jfif = false;       // APP0 "JFIF" seen
    int adobe_transform = -1;  // APP14 "Adobe" transform flag, -1 when absent

    // A new file; buffers (the components' coefficient stores) are kept.
    void reset(const ImageLimits& l, std::size_t size) {
        frame.progressive = false;
        frame.arithmetic = false;
        frame.width = frame.height = 0;
        frame.hmax = frame.vmax = 1;
        frame.mcux = frame.mcuy = 0;
        have_frame = false;
        tables = {};
        quant = {};
        restart_interval = 0;
        scans = 0;
        limits = l;
        file_size = size;
        jfif = false;
        adobe_transform = -1;
    }

    // JFIF 1.02 APP0 and Adobe's APP14 (as libjpeg's jdmarker.c examine_app0/app14 read them).
    void app(int m, std::span<const std::uint8_t> seg) {
        if (m == 0xE0 && seg.size() >= 14 && std::memcmp(seg.data(), "JFIF", 5) == 0) jfif = true;
        if (m == 0xEE && seg.size() >= 12 && std::memcmp(seg.data(), "Adobe", 5) == 0) adobe_transform = seg[11];
    }

    // libjpeg's default_decompress_parms (jdapimin.c): the colour transform of the components.
    Result<ColorTransform> color() const {
        const auto& c = frame.comps;
        switch (c.size()) {
            case 1: return ColorTransform::grey;
            case 3:
                if (jfif) return ColorTransform::ycbcr;
                if (adobe_transform >= 0) return adobe_transform == 0 ? ColorTransform::rgb : ColorTransform::ycbcr;
                if (c[0].id == 'R' && c[1].id == 'G' && c[2].id == 'B') return ColorTransform::rgb;
                return ColorTransform::ycbcr;
            case 4:
                if (adobe_transform >= 0) return adobe_transform == 0 ? ColorTransform::cmyk : ColorTransform::ycck;
                return ColorTransform::cmyk;
            default:
                return make_error(ErrorKind::unsupported_format,
                                  "jpeg: " + std::to_string(c.size()) + " components (1, 3 or 4 supported)");
        }
    }

    // B.2.2 frame header.
    Status sof(std::span<const std::uint8_t> seg, int marker, std::size_t at) {
        if (have_frame) return corrupt("more than one frame header", at);
        ByteReader r(seg);
        const int p = r.u8();
        const int h = r.u16be(), w = r.u16be(), nf = r.u8();
        if (r.failed()) return corrupt("frame header truncated", at);
        if (p != 8) {
            return make_error(ErrorKind::unsupported_format,
                              "jpeg: " + std::to_string(p) + "-bit samples are not supported");
        }
        if (w == 0 || h == 0) return corrupt("frame of size 0 (DNL is not supported)", at);
        if (nf != 1 && nf != 3 && nf != 4) {
            return make_error(ErrorKind::unsupported_format,
                              "jpeg: " + std::to_string(nf) + " components (1, 3 or 4 supported)");
        }
        auto bytes = checked_image_bytes(std::uint64_t(w), std::uint64_t(h), nf, SampleType::uint8, limits);
        if (!bytes) return bytes.error();
        frame.progressive = marker == 0xC2 || marker == 0xCA;
        frame.arithmetic = marker == 0xC9 || marker == 0xCA;
        frame.width = w;
        frame.height = h;
        frame.comps.resize(std::size_t(nf));  // keeps the elements' coefficient buffers
        for (int i = 0; i < nf; ++i) {
            FrameComponent& c = frame.comps[std::size_t(i)];
            c.id = r.u8();
            const int hv = r.u8();
            c.h = hv >> 4;
            c.v = hv & 15;
            c.tq = r.u8();
            if (r.failed()) return corrupt("frame header truncated", at);
            // B.2.2: H, V in 1..4, Tq in 0..3.
            if (c.h < 1 || c.h > 4 || c.v < 1 || c.v > 4 || c.tq > 3) {
                return corrupt("sampling factors or table index out of range", at);
            }
            for (int j = 0; j < i; ++j) {
                if (frame.comps[std::size_t(j)].id == c.id) return corrupt("duplicate component id", at);
            }
            if (nf == 1) c.h = c.v = 1;  // a single component is never interleaved (A.2.2)
        }
        for (const FrameComponent& c : frame.comps) {
            frame.hmax = std::max(frame.hmax, c.h);
            frame.vmax = std::max(frame.vmax, c.v);
        }
        for (const FrameComponent& c : frame.comps) {
            if (frame.hmax % c.h || frame.vmax % c.v) return corrupt("sampling factors", at);
        }
        frame.mcux = (w + 8 * frame.hmax - 1) / (8 * frame.hmax);
        frame.mcuy = (h + 8 * frame.vmax - 1) / (8 * frame.vmax);
        std::uint64_t blocks = 0;
        for (FrameComponent& c : frame.comps) {
            c.width = int((std::int64_t(w) * c.h + frame.hmax - 1) / frame.hmax);
            c.height = int((std::int64_t(h) * c.v + frame.vmax - 1) / frame.vmax);
            c.scan_bw = (c.width + 7) / 8;
            c.scan_bh = (c.height + 7) / 8;
            c.bw = frame.mcux * c.h;
            c.bh = frame.mcuy * c.v;
            blocks += std::uint64_t(c.scan_bw) * std::uint64_t(c.scan_bh);
        }
        // Every block costs at least one bit (its first DC code), so a file of N bytes holds at
        // most 8·N blocks: a tiny file declaring a huge frame is refused before allocating.
        // Not so with arithmetic coding, where a block can cost far less than a bit (a flat
        // 2048×2048 grey image is 6 bytes of entropy-coded data): only the limits bound it.
        if (!frame.arithmetic && blocks > 8 * std::uint64_t(file_size)) {
            return corrupt("file too small for the frame size it declares", at);
        }
        have_frame = true;
        return Status::success();
    }

    // B.2.4.2 Huffman tables (several per segment).
    Status dht(std::span<const std::uint8_t> seg, std::size_t at) {
        ByteReader r(seg);
        while (r.remaining() > 0) {
            const int tcth = r.u8();
            HuffmanTable t;
            int total = 0;
            for (auto& b : t.bits) total += (b = r.u8());
            auto vals = r.bytes(std::size_t(total));
            if (r.failed()) return corrupt("Huffman table truncated", at);
            const int tc = tcth >> 4, th = tcth & 15;
            if (tc > 1 || th > 3) return corrupt("Huffman table class or index out of range", at);
            t.values.assign(vals.begin(), vals.end());
            auto d = HuffmanDecodeTable::build(t);
            if (!d) return corrupt(d.error().message.substr(6), at);
            (tc == 0 ? tables.dc : tables.ac)[th] = std::move(*d);
        }
        return Status::success();
    }

    // B.2.4.3 arithmetic-coding conditioning (several per segment): Tc = 0 sets a DC table's
    // bounds L (low nibble) and U (high nibble), 0 <= L <= U <= 15 (F.1.4.4.1.2); Tc = 1 an AC
    // table's Kx, 1..63 (F.1.4.4.2). Tb beyond 3 cannot be referenced by a scan and is ignored.
    Status dac(std::span<const std::uint8_t> seg, std::size_t at) {
        if (seg.size() % 2 != 0) return corrupt("DAC length", at);
        for (std::size_t i = 0; i < seg.size(); i += 2) {
            const int tc = seg[i] >> 4, tb = seg[i] & 15, cs = seg[i + 1];
            if (tc > 1) return corrupt("DAC table class", at);
            if (tc == 0 && (cs & 15) > (cs >> 4)) return corrupt("DAC DC bounds L > U", at);
            if (tc == 1 && (cs < 1 || cs > 63)) return corrupt("DAC AC Kx out of range", at);
            if (tb > 3) continue;
            if (tc == 0) {
                tables.dc_l[tb] = static_cast<std::uint8_t>(cs & 15);
                tables.dc_u[tb] = static_cast<std::uint8_t>(cs >> 4);
            } else {
                tables.ac_kx[tb] = static_cast<std::uint8_t>(cs);
            }
        }
        return Status::success();
    }

    // B.2.4.1 quantization tables, stored in zigzag order.
    Status dqt(std::span<const std::uint8_t> seg, std::size_t at) {
        ByteReader r(seg);
        while (r.remaining() > 0) {
            const int pqtq = r.u8();
            const int pq = pqtq >> 4, tq = pqtq & 15;
            if (pq > 1 || tq > 3) return corrupt("quantization table precision or index", at);
            std::array<std::uint16_t, 64> q{};
            for (int i = 0; i < 64; ++i) q[kZigzag[i]] = pq ? r.u16be() : r.u8();
            if (r.failed()) return corrupt("quantization table truncated", at);
            quant[tq] = q;
        }
        return Status::success();
    }

    // B.2.3 scan header; returns the parsed scan.
    Result<Scan> sos(std::span<const std::uint8_t> seg, std::size_t at) {
        if (!have_frame) return corrupt("scan before the frame header", at);
        ByteReader r(seg);
        const int ns = r.u8();
        if (ns < 1 || ns > int(frame.comps.size())) return corrupt("scan component count", at);
        Scan s;
        int blocks_per_mcu = 0;
        for (int i = 0; i < ns; ++i) {
            const int id = r.u8(), t = r.u8();
            ScanComponent sc;
            sc.index = -1;
            for (std::size_t k = 0; k < frame.comps.size(); ++k) {
                if (frame.comps[k].id == id) sc.index = int(k);
            }
            for (const ScanComponent& o : s.comps) {
                if (o.index == sc.index) sc.index = -1;
            }
            if (sc.index < 0) return corrupt("scan names an unknown or repeated component", at);
            sc.td = t >> 4;
            sc.ta = t & 15;
            if (sc.td > 3 || sc.ta > 3) return corrupt("scan table index out of range", at);
            blocks_per_mcu += frame.comps[sc.index].h * frame.comps[sc.index].v;
            s.comps.push_back(sc);
        }
        s.ss = r.u8();
        s.se = r.u8();
        const int a = r.u8();
        s.ah = a >> 4;
        s.al = a & 15;
        if (r.failed() || r.remaining() != 0) return corrupt("scan header length", at);
        if (ns > 1 && blocks_per_mcu > 10) return corrupt("more than 10 blocks per MCU", at);
        return s;
    }
};

}  // namespace

bool is_jpeg(std::span<const std::uint8_t> b) {
    return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

namespace {

// The MCU rows [r0, r1) from the coefficient stores through the output stage; the strips are
// primed with the row above r0 (the fancy upsampling's context), so bands can run on their own.
void output_band(const Frame& f, std::span<const std::uint16_t* const> quant, ColorTransform color,
                 JpegUpsampling mode, Image& out, int r0, int r1) {
    RowOutput stage(f, quant, color, mode, out);
    std::vector<BlockTarget> blocks;
    for (const FrameComponent& c : f.comps) {
        blocks.push_back({const_cast<std::int16_t*>(c.coef.data()), std::size_t(c.bw), 0});
    }
    if (r0 > 0) stage.idct_row(r0 - 1, blocks);
    stage.idct_row(r0, blocks);
    for (int r = r0; r < r1; ++r) {
        if (r + 1 < f.mcuy) stage.idct_row(r + 1, blocks);
        stage.emit_row(r);
    }
}

}  // namespace

struct JpegDecoder::State {
    Parser p;
    ScanData data;
    std::vector<std::int16_t> rows[4];  // streaming: one MCU row of blocks per component
    bool streamed = false;              // the frame was decoded by the streaming path
    bool store = false;                 // the coefficient stores are allocated for this frame

    Status decode(std::span<const std::uint8_t> bytes, Image& out, const JpegDecodeOptions& o);
    Status prepare_output(Image& out, const JpegDecodeOptions& o, ColorTransform& color);
    Status quant_tables(std::array<const std::uint16_t*, 4>& q, std::size_t at) const;
    Status stream_scan(const Scan& scan, std::size_t base, Image& out, const JpegDecodeOptions& o);
};

Status JpegDecoder::State::quant_tables(std::array<const std::uint16_t*, 4>& q, std::size_t at) const {
    for (std::size_t c = 0; c < p.frame.comps.size(); ++c) {
        const auto& t = p.quant[std::size_t(p.frame.comps[c].tq)];
        if (!t) return corrupt("component uses an undefined quantization table", at);
        q[c] = t->data();
    }
    return Status::success();
}

Status JpegDecoder::State::prepare_output(Image& out, const JpegDecodeOptions& o, ColorTransform& color) {
    auto ct = p.color();
    if (!ct) return ct.error();
    color = *ct;
    const bool four = color == ColorTransform::cmyk || color == ColorTransform::ycck;
    const int channels = color == ColorTransform::grey ? 1 : four && o.cmyk == JpegCmykOutput::cmyk ? 4 : 3;
    const ColorSpace cs = channels == 4 ? ColorSpace::unknown : ColorSpace::srgb;
    const Frame& f = p.frame;
    if (out.width() == f.width && out.height() == f.height && out.channels() == channels &&
        out.type() == SampleType::uint8) {
        out.set_color_space(cs);
        return Status::success();
    }
    auto img = Image::create(f.width, f.height, channels, SampleType::uint8, cs, o.limits);
    if (!img) return img.error();
    out = std::move(*img);
    return Status::success();
}

// A sequential scan of all components, decoded and output one MCU row at a time.
Status JpegDecoder::State::stream_scan(const Scan& scan, std::size_t base, Image& out,
                                       const JpegDecodeOptions& o) {
    const Frame& f = p.frame;
    std::array<const std::uint16_t*, 4> q{};
    if (Status st = quant_tables(q, base); !st) return st;
    ColorTransform color{};
    if (Status st = prepare_output(out, o, color); !st) return st;
    std::vector<BlockTarget> by_frame(f.comps.size()), by_scan;
    for (std::size_t c = 0; c < f.comps.size(); ++c) {
        const FrameComponent& k = f.comps[c];
        rows[c].resize(std::size_t(k.bw) * std::size_t(k.v) * 64);
        by_frame[c] = {rows[c].data(), std::size_t(k.bw), 0};
    }
    for (const ScanComponent& sc : scan.comps) by_scan.push_back(by_frame[std::size_t(sc.index)]);
    RowOutput stage(f, std::span(q.data(), f.comps.size()), color, o.upsampling, out);
    ScanCursor cursor(f, scan, p.tables, p.restart_interval, data, base);
    const long per_row = cursor.mcus_per_row();
    // The clock is read between stages only when times are asked for.
    using Clock = std::chrono::steady_clock;
    JpegDecodeStageTimes* times = o.stage_times;
    if (times) *times = {};
    Clock::time_point last = times ? Clock::now() : Clock::time_point{};
    auto mark = [&](double JpegDecodeStageTimes::*slot) {
        if (!times) return;
        const Clock::time_point now = Clock::now();
        times->*slot += std::chrono::duration<double>(now - last).count();
        last = now;
    };
    // The entropy decoder writes only nonzero coefficients: the rows start all zero, and the
    // IDCT clears each block after its transform (an earlier decode may have stopped mid-row).
    for (std::size_t c = 0; c < f.comps.size(); ++c) std::fill(rows[c].begin(), rows[c].end(), std::int16_t{0});
    for (int r = 0; r < f.mcuy; ++r) {
        for (std::size_t c = 0; c < f.comps.size(); ++c) by_frame[c].row0 = r * f.comps[c].v;
        for (std::size_t i = 0; i < scan.comps.size(); ++i) by_scan[i].row0 = by_frame[std::size_t(scan.comps[i].index)].row0;
        if (Status st = cursor.decode(r * per_row, (r + 1) * per_row, by_scan); !st) return st;
        mark(&JpegDecodeStageTimes::entropy_s);
        stage.idct_row(r, by_frame, true);
        mark(&JpegDecodeStageTimes::idct_s);
        if (r > 0) stage.emit_row(r - 1);
        mark(&JpegDecodeStageTimes::output_s);
    }
    stage.emit_row(f.mcuy - 1);
    mark(&JpegDecodeStageTimes::output_s);
    return Status::success();
}

Status JpegDecoder::State::decode(std::span<const std::uint8_t> bytes, Image& out, const JpegDecodeOptions& o) {
    if (bytes.size() < 2 || bytes[0] != 0xFF || bytes[1] != 0xD8) {
        return corrupt("not a JPEG file (no SOI marker)", 0);
    }
    p.reset(o.limits, bytes.size());
    streamed = store = false;
    const int threads = resolve_threads(o.threads);
    std::size_t pos = 2;
    while (true) {
        // B.1.1.2: a marker is 0xFF (any number of fill 0xFF) and a code that is not 0 or 0xFF.
        if (pos >= bytes.size()) {
            if (p.scans > 0) break;  // no EOI: keep what the scans gave
            return corrupt("file ends before the first scan", pos);
        }
        if (bytes[pos] != 0xFF) return corrupt("expected a marker", pos);
        while (pos < bytes.size() && bytes[pos] == 0xFF) ++pos;
        if (pos >= bytes.size()) continue;
        const int m = bytes[pos++];
        const std::size_t at = pos - 2;
        if (m == 0xD9) break;                        // EOI
        if (m >= 0xD0 && m <= 0xD7) continue;        // stray RSTm
        if (m == 0x01 || m == 0x00 || m == 0xD8) return corrupt("unexpected marker", at);
        if (pos + 2 > bytes.size()) return corrupt("marker segment truncated", at);
        const std::size_t len = std::size_t(bytes[pos]) << 8 | bytes[pos + 1];
        if (len < 2 || pos + len > bytes.size()) return corrupt("marker segment length", at);
        const auto seg = bytes.subspan(pos + 2, len - 2);
        pos += len;
        Status st;
        switch (m) {
            case 0xC0: case 0xC1: case 0xC2: case 0xC9: case 0xCA: st = p.sof(seg, m, at); break;
            case 0xC4: st = p.dht(seg, at); break;
            case 0xCC: st = p.dac(seg, at); break;
            case 0xDB: st = p.dqt(seg, at); break;
            case 0xDD:
                if (seg.size() != 2) return corrupt("DRI length", at);
                p.restart_interval = seg[0] << 8 | seg[1];
                break;
            case 0xE0: case 0xEE: p.app(m, seg); break;
            case 0xDA: {
                auto scan = p.sos(seg, at);
                if (!scan) return scan.error();
                if (streamed) return corrupt("scan after the sequential scan of all components", at);
                if (p.frame.arithmetic) {
                    // Annex D: the arithmetic decoder reads the stuffed bytes itself.
                    if (!store) {
                        for (FrameComponent& c : p.frame.comps) {
                            c.coef.assign(std::size_t(c.bw) * std::size_t(c.bh) * 64, 0);
                        }
                        store = true;
                    }
                    auto used = decode_arith_scan(p.frame, *scan, p.tables, p.restart_interval,
                                                  bytes.subspan(pos), pos);
                    if (!used) return used.error();
                    pos += *used;
                    ++p.scans;
                    break;
                }
                if (Status c = check_scan(p.frame, *scan, p.tables, pos); !c) return c;
                data.unstuff(bytes.subspan(pos), pos);
                const ScanCursor probe(p.frame, *scan, p.tables, p.restart_interval, data, pos);
                if (Status c = check_restarts(data, p.restart_interval, probe.mcus(), pos); !c) return c;
                const bool whole = !p.frame.progressive && scan->comps.size() == p.frame.comps.size();
                if (p.scans == 0 && whole && (threads == 1 || p.restart_interval == 0)) {
                    if (Status s2 = stream_scan(*scan, pos, out, o); !s2) return s2;
                    streamed = true;
                } else {
                    if (!store) {
                        for (FrameComponent& c : p.frame.comps) {
                            c.coef.assign(std::size_t(c.bw) * std::size_t(c.bh) * 64, 0);
                        }
                        store = true;
                    }
                    if (Status s2 = decode_scan_to_store(p.frame, *scan, p.tables, p.restart_interval,
                                                         data, pos, threads);
                        !s2) {
                        return s2;
                    }
                }
                pos += data.consumed;
                ++p.scans;
                break;
            }
            case 0xC3: case 0xC5: case 0xC6: case 0xC7: case 0xCB: case 0xCD: case 0xCE: case 0xCF:
                return make_error(ErrorKind::unsupported_format,
                                  "jpeg: lossless or hierarchical JPEG is not supported");
            case 0xDC: return make_error(ErrorKind::unsupported_format, "jpeg: DNL is not supported");
            default: break;  // other APPn, COM and other segments are skipped
        }
        if (!st) return st.error();
    }
    if (!p.have_frame || p.scans == 0) return corrupt("no frame or no scan", pos);
    if (streamed) return Status::success();

    // From the coefficient stores: bands of MCU rows, each on its own (identical for any count).
    const Frame& f = p.frame;
    std::array<const std::uint16_t*, 4> q{};
    if (Status st = quant_tables(q, 0); !st) return st;
    ColorTransform color{};
    if (Status st = prepare_output(out, o, color); !st) return st;
    const auto quant = std::span<const std::uint16_t* const>(q.data(), f.comps.size());
    const std::size_t band = std::max<std::size_t>(2, std::size_t(f.mcuy) / std::size_t(4 * threads) + 1);
    parallel_for(std::size_t(f.mcuy), threads, band, [&](std::size_t b, std::size_t e) {
        output_band(f, quant, color, o.upsampling, out, int(b), int(e));
    });
    return Status::success();
}

JpegDecoder::JpegDecoder() : state_(std::make_unique<State>()) {}
JpegDecoder::~JpegDecoder() = default;
JpegDecoder::JpegDecoder(JpegDecoder&&) noexcept = default;
JpegDecoder& JpegDecoder::operator=(JpegDecoder&&) noexcept = default;

Status JpegDecoder::decode(std::span<const std::uint8_t> bytes, Image& out, const JpegDecodeOptions& o) {
    Status st = state_->decode(bytes, out, o);
    if (!st) out = Image{};
    return st;
}

Result<Image> decode_jpeg(std::span<const std::uint8_t> bytes, const JpegDecodeOptions& o) {
    JpegDecoder decoder;
    Image out;
    if (Status st = decoder.decode(bytes, out, o); !st) return st.error();
    return out;
}

}  // namespace imgtool::codec
