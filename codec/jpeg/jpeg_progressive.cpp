// Progressive (spectral selection) scans; see jpeg_progressive.hpp.
#include "codec/jpeg/detail/jpeg_progressive.hpp"

#include <array>

namespace imgtool::codec::jpeg {

namespace {

struct Scan {
    std::vector<int> comps;  // indices into the component list
    int ss = 0, se = 0;
};

// Receives the symbols of a scan: counts them (first pass) or writes them with their codes.
struct Sink {
    bool counting = true;
    std::array<std::array<std::uint64_t, 256>, 2> counts{};  // per table slot
    std::array<HuffmanEncodeTable, 2> tables{};
    BitWriter bits;

    void put(int slot, int symbol, std::uint32_t extra, int nextra) {
        if (counting) {
            ++counts[slot][symbol];
            return;
        }
        const HuffmanEncodeTable& t = tables[slot];
        bits.put((std::uint64_t{t.code[symbol]} << nextra) | (extra & ((1u << nextra) - 1)),
                 t.length[symbol] + nextra);
    }
};

inline std::uint32_t magnitude_value(int v) { return std::uint32_t(v < 0 ? v - 1 : v); }

// G.1.2.2: EOBn symbol n << 4 (n = floor(log2 run)), then n low bits of the run.
void flush_eobrun(Sink& sink, int slot, int& eobrun) {
    if (eobrun == 0) return;
    const int n = 31 - __builtin_clz(unsigned(eobrun));
    sink.put(slot, n << 4, std::uint32_t(eobrun), n);
    eobrun = 0;
}

// One scan through the sink; interval_end() is called between restart intervals.
template <class IntervalEnd>
void code_scan(const std::vector<Component>& comps, const Scan& scan, int mcux, int mcuy,
               int restart, Sink& sink, IntervalEnd interval_end) {
    if (scan.ss == 0) {
        // DC scan: the components interleaved (or one component in its own raster).
        int pred[3] = {0, 0, 0};
        auto dc = [&](std::size_t c, std::size_t b) {
            const int v = comps[c].coef[b * 64];
            const int diff = v - pred[c];
            pred[c] = v;
            const int s = magnitude_bits(diff);
            sink.put(comps[c].tq, s, magnitude_value(diff), s);
        };
        auto end = [&] {
            interval_end();
            pred[0] = pred[1] = pred[2] = 0;
        };
        for_each_mcu(comps, mcux, mcuy, restart, dc, end);
        return;
    }
    const Component& k = comps[std::size_t(scan.comps[0])];
    const int slot = k.tq;
    int eobrun = 0;
    const long total = long(k.scan_bw) * k.scan_bh;
    for (long m = 0; m < total; ++m) {
        if (restart > 0 && m > 0 && m % restart == 0) {
            flush_eobrun(sink, slot, eobrun);
            interval_end();
        }
        const std::size_t b = std::size_t(m / k.scan_bw) * std::size_t(k.bw) + std::size_t(m % k.scan_bw);
        const std::int16_t* zz = &k.coef[b * 64];
        int run = 0;
        for (int i = scan.ss; i <= scan.se; ++i) {
            const int v = zz[i];
            if (v == 0) {
                ++run;
                continue;
            }
            flush_eobrun(sink, slot, eobrun);
            for (; run >= 16; run -= 16) sink.put(slot, 0xF0, 0, 0);
            const int s = magnitude_bits(v);
            sink.put(slot, (run << 4) | s, magnitude_value(v), s);
            run = 0;
        }
        if (run > 0 && ++eobrun == 0x7FFF) flush_eobrun(sink, slot, eobrun);
    }
    flush_eobrun(sink, slot, eobrun);
}

}  // namespace

void write_progressive_scans(Writer& w, const std::vector<Component>& comps, int mcux, int mcuy,
                             int restart) {
    std::vector<Scan> script;
    std::vector<int> all;
    for (std::size_t c = 0; c < comps.size(); ++c) all.push_back(int(c));
    script.push_back({all, 0, 0});
    script.push_back({{0}, 1, 5});
    for (std::size_t c = 1; c < comps.size(); ++c) script.push_back({{int(c)}, 1, 63});
    script.push_back({{0}, 6, 63});

    for (const Scan& scan : script) {
        const bool dc = scan.ss == 0;
        Sink sink;
        code_scan(comps, scan, mcux, mcuy, restart, sink, [] {});
        sink.counting = false;
        bool used[2] = {false, false};
        for (int c : scan.comps) used[comps[std::size_t(c)].tq] = true;
        for (int t = 0; t < 2; ++t) {
            if (!used[t]) continue;
            const HuffmanTable table = optimal_table(sink.counts[t]);
            write_dht(w, (dc ? 0x00 : 0x10) | t, table);
            sink.tables[t] = *make_encode_table(table);
        }
        w.marker(0xDA);
        w.u16(6 + 2 * int(scan.comps.size()));
        w.u8(int(scan.comps.size()));
        for (int c : scan.comps) {
            const Component& k = comps[std::size_t(c)];
            w.u8(k.id);
            w.u8(dc ? k.tq << 4 : k.tq);
        }
        w.u8(scan.ss), w.u8(scan.se), w.u8(0);
        int rst = 0;
        code_scan(comps, scan, mcux, mcuy, restart, sink, [&] {
            flush_stuffed(sink.bits, w.out);
            w.marker(0xD0 + rst);
            rst = (rst + 1) & 7;
        });
        flush_stuffed(sink.bits, w.out);
    }
}

}  // namespace imgtool::codec::jpeg
