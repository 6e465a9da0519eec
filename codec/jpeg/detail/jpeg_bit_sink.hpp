// Internal to the JPEG encoder: the Huffman coding of sequential blocks (T.81 F.1.2.1 DC
// differences, F.1.2.2 AC run/size symbols with ZRL and EOB) into a bit sink tuned for it, and
// the byte stuffing of the finished segment (B.1.1.5).
//
// The sink keeps a left-aligned 64-bit accumulator with at most 7 pending bits between codes:
// put(bits, n) ORs n ≤ 32 bits in and moves the whole bytes out with one unaligned 8-byte store,
// every time (branch-free; the capacity is reserved per block: a block's codes take at most
// 27 + 63·(16 + 10) bits < 256 bytes). Codes and their magnitude bits are put as one integer;
// each symbol's code and length come from one packed table entry.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "codec/entropy/bit_io.hpp"
#include "codec/jpeg/detail/jpeg_encoder_parts.hpp"
#include "codec/jpeg/detail/jpeg_huffman.hpp"
#include "codec/jpeg/jpeg_tables.hpp"

namespace imgtool::codec::jpeg {

// code << 8 | length per symbol (length 0: no code).
struct PackedCodes {
    std::array<std::uint32_t, 256> entry{};
    explicit PackedCodes(const HuffmanEncodeTable& t) {
        for (int s = 0; s < 256; ++s) entry[std::size_t(s)] = std::uint32_t(t.code[std::size_t(s)]) << 8 | t.length[std::size_t(s)];
    }
    PackedCodes() = default;
};

// Per coefficient of a natural-order block (|v| < 2^11): (bits << 4) | SSSS, SSSS the magnitude
// category (F.1.2.1) and bits its low SSSS bits of v (v − 1 when negative), as block() codes them;
// AVX2 by runtime detection (byte-shuffle tables for the bit count and the masks), else scalar.
void block_symbols(const std::int16_t* coef, std::uint16_t* sym);
void block_symbols_scalar(const std::int16_t* coef, std::uint16_t* sym);

class BitSink {
public:
    // The bytes go to a buffer the thread keeps from one sink to the next (the first sink of a
    // thread at a time takes it; a second one alive at once gets its own): a fresh buffer per
    // encode grew by doubling, zero-filling and page-faulting its way to the output's size, some
    // 5 % of a q95 encode. A kept buffer above 64 MiB is released when its sink ends.
    BitSink() {
        Scratch& s = scratch();
        if (!s.in_use) {
            s.in_use = true;
            buf_ = &s.bytes;
            shared_ = true;
        } else {
            buf_ = &own_;
        }
    }
    ~BitSink() {
        if (!shared_) return;
        Scratch& s = scratch();
        s.in_use = false;
        if (s.bytes.size() > (std::size_t{64} << 20)) std::vector<std::uint8_t>().swap(s.bytes);
    }
    BitSink(const BitSink&) = delete;
    BitSink& operator=(const BitSink&) = delete;

    // Room for one more block's codes.
    void reserve_block() {
        if (buf_->size() < pos_ + 512) buf_->resize(std::max<std::size_t>(2 * buf_->size(), pos_ + 4096));
    }

    // n ≤ 32 bits (bits < 2^n), then the whole pending bytes out: an unconditional 8-byte store
    // and shift instead of a data-dependent branch per code (at most 7 bits stay pending).
    void put(std::uint64_t bits, int n) {
        acc_ |= (bits << (63 - used_ - n)) << 1;  // two shifts: n = 0 puts nothing
        used_ += n;
        detail::store_be64(buf_->data() + pos_, acc_);
        pos_ += std::size_t(used_ >> 3);
        acc_ <<= (used_ & ~7);
        used_ &= 7;
    }

    // One block in zigzag order: nonzero has bit k set when zz[k] != 0. The sink's state lives
    // in locals for the block (the byte stores could alias members otherwise, and the compiler
    // would reload them after every code).
    // With Natural = true the block is in natural order (coefficient k of the zigzag sequence is
    // zz[kZigzag[k]]) and `nonzero` still in zigzag order.
    // With `sym` (natural order, from block_symbols), each AC coefficient's magnitude category
    // and bits are read from it instead of being computed here.
    template <bool Natural = false>
    void block(const std::int16_t* zz, std::uint64_t nonzero, int& pred, const PackedCodes& dc,
               const PackedCodes& ac, const std::uint16_t* sym = nullptr) {
        reserve_block();
        std::uint8_t* out = buf_->data() + pos_;
        std::uint64_t acc = acc_;
        int used = used_;
        // add: OR n ≤ 27 bits in (at most 7 + 2·27 = 61 pending between flushes); flush: the
        // whole pending bytes out.
        auto add = [&](std::uint64_t bits, int n) {
            acc |= (bits << (63 - used - n)) << 1;
            used += n;
        };
        auto flush = [&] {
            detail::store_be64(out, acc);
            out += used >> 3;
            acc <<= (used & ~7);
            used &= 7;
        };
        const int diff = zz[0] - pred;
        pred = zz[0];
        int s = magnitude_bits(diff);
        std::uint32_t e = dc.entry[std::size_t(s)];
        add((std::uint64_t{e >> 8} << s) | (std::uint32_t(diff < 0 ? diff - 1 : diff) & ((1u << s) - 1)),
            int(e & 0xFF) + s);
        flush();
        std::uint64_t m = nonzero & ~std::uint64_t{1};
        int prev = 0;
        const std::uint32_t zrl = ac.entry[0xF0];
        // One AC code with its magnitude bits; ZRLs (runs of 16 zeros) flushed one by one.
        auto coefficient = [&](int k) {
            int run = k - prev - 1;
            prev = k;
            if (run >= 16) [[unlikely]] {
                flush();
                for (; run >= 16; run -= 16) {
                    add(zrl >> 8, int(zrl & 0xFF));
                    flush();
                }
            }
            if (Natural && sym != nullptr) {
                const std::uint32_t t = sym[kZigzag[std::size_t(k)]];
                const int sz = int(t & 15);
                const std::uint32_t en = ac.entry[std::size_t((run << 4) | sz)];
                add((std::uint64_t{en >> 8} << sz) | (t >> 4), int(en & 0xFF) + sz);
                return;
            }
            const int v = Natural ? zz[kZigzag[std::size_t(k)]] : zz[k];
            const int sz = magnitude_bits(v);
            const std::uint32_t en = ac.entry[std::size_t((run << 4) | sz)];
            add((std::uint64_t{en >> 8} << sz) | (std::uint32_t(v < 0 ? v - 1 : v) & ((1u << sz) - 1)),
                int(en & 0xFF) + sz);
        };
        while (m != 0) {
            coefficient(__builtin_ctzll(m));
            m &= m - 1;
            if (m != 0) {
                coefficient(__builtin_ctzll(m));
                m &= m - 1;
            }
            flush();
        }
        if (prev < 63) {
            add(ac.entry[0] >> 8, int(ac.entry[0] & 0xFF));
            flush();
        }
        pos_ = std::size_t(out - buf_->data());
        acc_ = acc;
        used_ = used;
    }

    // Pads with 1 bits to a byte (F.1.2.3) and appends the bytes to `out` with a 0x00 stuffed
    // after every 0xFF (B.1.1.5); the sink is empty afterwards.
    void finish(std::vector<std::uint8_t>& out) {
        const int pad = (8 - used_ % 8) % 8;
        if (buf_->size() < pos_ + 16) buf_->resize(pos_ + 16);
        put((1u << pad) - 1, pad);
        append_stuffed(buf_->data(), pos_, out);
        pos_ = 0;
        acc_ = 0;
        used_ = 0;
    }

private:
    struct Scratch {
        std::vector<std::uint8_t> bytes;
        bool in_use = false;
    };
    static Scratch& scratch() {
        thread_local Scratch s;
        return s;
    }

    std::vector<std::uint8_t>* buf_ = nullptr;  // the thread's scratch or own_
    std::vector<std::uint8_t> own_;
    bool shared_ = false;
    std::size_t pos_ = 0;
    std::uint64_t acc_ = 0;  // pending bits, left-aligned (bit 63 first)
    int used_ = 0;
};

}  // namespace imgtool::codec::jpeg
