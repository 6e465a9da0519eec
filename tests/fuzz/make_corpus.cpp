// Writes the seed corpora of the fuzz targets: small valid inputs made by imgtool's own encoders,
// so the fuzzers start from the formats' interesting paths instead of random bytes.
//
// Usage: make_corpus OUTDIR   (the repository's corpus: make_corpus tests/fuzz/corpus)
// Writes OUTDIR/<target>/<seed> for the targets container, huffman, rle, diff, ctx, deflate, jpeg
// and image_io, each seed in its harness's input layout (selector bytes first, see fuzz_*.cpp).
// Everything is deterministic (fixed pseudo-random generator), so rerunning rewrites the same
// bytes; existing files of other names are left alone. The whole corpus stays well below 200 KB.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "codec/lossless/chain.hpp"
#include "codec/lossless/container.hpp"
#include "codec/lossless/context_coder.hpp"
#include "codec/lossless/deflate.hpp"
#include "codec/entropy/huffman.hpp"
#include "codec/entropy/huffman4.hpp"
#include "codec/jpeg/jpeg_encoder.hpp"
#include "codec/lossless/predict.hpp"
#include "codec/lossless/rle.hpp"
#include "ctx_reference.hpp"
#include "color/core/image_io.hpp"

namespace {

using namespace imgtool;
using namespace imgtool::codec;
namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

fs::path g_out;
int g_files = 0;
std::uintmax_t g_bytes = 0;

[[noreturn]] void die(const std::string& what) {
    std::fprintf(stderr, "make_corpus: %s\n", what.c_str());
    std::exit(1);
}

void put(const std::string& target, const std::string& name, const Bytes& bytes) {
    const fs::path dir = g_out / target;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) die("cannot create " + dir.string() + ": " + ec.message());
    std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!out) die("cannot write " + (dir / name).string());
    ++g_files;
    g_bytes += bytes.size();
}

Bytes prefixed(std::initializer_list<std::uint8_t> prefix, const Bytes& rest) {
    Bytes out(prefix);
    out.insert(out.end(), rest.begin(), rest.end());
    return out;
}

// xorshift32: deterministic noise.
struct Rng {
    std::uint32_t s = 2463534242u;
    std::uint32_t next() {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        return s;
    }
};

// A test picture: a diagonal gradient, a flat block (runs for RLE) and a little noise.
Image picture(int w, int h, int c, SampleType type, ColorSpace cs, std::uint32_t seed) {
    auto img = Image::create(w, h, c, type, cs);
    if (!img) die("cannot create an image: " + img.error().describe());
    Rng rng{seed | 1u};
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const bool flat = x >= w / 2 && y >= h / 2;
            for (int k = 0; k < c; ++k) {
                const double v = flat ? 0.25 * (k + 1) / c
                                      : (double(x) / w * 0.6 + double(y) / h * 0.3 + 0.03 * k +
                                         double(rng.next() % 16) / 400.0);
                const std::size_t i = std::size_t(x) * c + k;
                switch (type) {
                    case SampleType::uint8: img->row_as<std::uint8_t>(y)[i] = float_to_u8(float(v)); break;
                    case SampleType::uint16: img->row_as<std::uint16_t>(y)[i] = float_to_u16(float(v)); break;
                    case SampleType::float32: img->row_as<float>(y)[i] = float(v); break;
                }
            }
        }
    }
    return std::move(*img);
}

Bytes text_bytes(const std::string& s) { return Bytes(s.begin(), s.end()); }

// Bytes with runs of several lengths, literals and repeated multi-byte elements.
Bytes runs(std::size_t element_bytes, std::size_t elements, std::uint32_t seed) {
    Rng rng{seed | 1u};
    Bytes out;
    while (out.size() < elements * element_bytes) {
        Bytes e(element_bytes);
        for (auto& b : e) b = std::uint8_t(rng.next() % 5 == 0 ? rng.next() : rng.next() % 4);
        const std::uint32_t r = rng.next() % 16;
        const std::size_t n = r == 0 ? 100 + rng.next() % 200 : r < 6 ? 2 + rng.next() % 10 : 1;
        for (std::size_t i = 0; i < n && out.size() < elements * element_bytes; ++i) {
            out.insert(out.end(), e.begin(), e.end());
        }
    }
    return out;
}

void container_seeds() {
    struct Case {
        const char* name;
        int w, h, c;
        SampleType type;
        ColorSpace cs;
        const char* chain;  // nullptr: the lossless preset
        bool rct;
    };
    const Case cases[] = {
        {"rgb8-diff-huffman.itc", 8, 8, 3, SampleType::uint8, ColorSpace::srgb, "diff+huffman", true},
        {"gray8-diff-rle-huffman.itc", 16, 4, 1, SampleType::uint8, ColorSpace::unknown,
         "diff+rle+huffman", true},
        {"rgba16-diff-packbits.itc", 5, 3, 4, SampleType::uint16, ColorSpace::linear_srgb,
         "diff+rle-packbits", true},
        {"rgb16-diff-deflate-norct.itc", 6, 6, 3, SampleType::uint16, ColorSpace::srgb,
         "diff+deflate", false},
        {"rgbf-deflate.itc", 4, 4, 3, SampleType::float32, ColorSpace::linear_srgb, "deflate", true},
        {"grayalpha8-rle.itc", 7, 5, 2, SampleType::uint8, ColorSpace::unknown, "rle", true},
        {"rgb8-packbits-huffman.itc", 9, 2, 3, SampleType::uint8, ColorSpace::xyz,
         "rle-packbits+huffman", true},
        {"gray16-huffman-rle.itc", 3, 7, 1, SampleType::uint16, ColorSpace::unknown,
         "huffman+rle", true},
        {"rgba8-diff.itc", 4, 4, 4, SampleType::uint8, ColorSpace::srgb, "diff", false},
        {"rgb8-lossless.itc", 24, 16, 3, SampleType::uint8, ColorSpace::srgb, nullptr, true},
        {"gray8-1x1-diff-huffman.itc", 1, 1, 1, SampleType::uint8, ColorSpace::unknown,
         "diff+huffman", true},
        {"rgb8-diff-huffman4.itc", 13, 9, 3, SampleType::uint8, ColorSpace::srgb, "diff+huffman4",
         true},
        {"rgba16-diff-rle-huffman4.itc", 7, 5, 4, SampleType::uint16, ColorSpace::unknown,
         "diff+rle+huffman4", true},        {"rgb8-ctx.itc", 12, 10, 3, SampleType::uint8, ColorSpace::srgb, "ctx", false},
        {"gray16-ctx-deflate.itc", 9, 7, 1, SampleType::uint16, ColorSpace::unknown, "ctx+deflate", false},
    };
    std::uint32_t seed = 1;
    for (const Case& c : cases) {
        const Image img = picture(c.w, c.h, c.c, c.type, c.cs, seed++);
        Result<ChainEncoding> enc = make_error(ErrorKind::invalid_argument, "");
        if (c.chain) {
            auto chain = parse_chain(c.chain);
            if (!chain) die(chain.error().describe());
            chain->rct = c.rct;
            enc = encode_chain(img.view(), *chain);
        } else {
            enc = encode_lossless(img.view());
        }
        if (!enc) die(std::string(c.name) + ": " + enc.error().describe());
        const ImageShape shape{c.w, c.h, c.c, c.type};
        put("container", c.name, write_container(shape, c.cs, *enc));
    }
}

void huffman_seeds() {
    put("huffman", "empty", huffman_encode_bytes({}));
    put("huffman", "one-value", huffman_encode_bytes(Bytes(100, 'x')));
    put("huffman", "two-values", huffman_encode_bytes(text_bytes("abababbbbbbbbbbbbbbbbbba")));
    put("huffman", "text",
        huffman_encode_bytes(text_bytes("the quick brown fox jumps over the lazy dog; "
                                        "canonical Huffman codes, length-limited by package-merge")));
    Bytes skewed;
    Rng rng{7};
    for (int i = 0; i < 3000; ++i) {
        const std::uint32_t r = rng.next();
        skewed.push_back(std::uint8_t(r % 100 < 70 ? r % 3 : r % 100 < 95 ? r % 40 : r));
    }
    put("huffman", "skewed-3000", huffman_encode_bytes(skewed));
    Bytes all(256 * 3);
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = std::uint8_t(i * 7);
    put("huffman", "all-256", huffman_encode_bytes(all));
    // Two blocks: a single-value block (no codes) and a short coded one.
    Bytes two(kHuffmanBlockSize, 0);
    for (int i = 0; i < 500; ++i) two.push_back(std::uint8_t(rng.next() % 6));
    put("huffman", "two-blocks", huffman_encode_bytes(two));
    // Residuals of a picture, as in the diff+huffman chain.
    const Image img = picture(16, 16, 3, SampleType::uint8, ColorSpace::srgb, 11);
    put("huffman", "residuals", huffman_encode_bytes(diff_encode(img.view(), DiffOptions{})));
    // huffman4 streams (the same target decodes them): default blocks, chosen block lengths,
    // a single-value block next to coded ones, and residual planes as the preset codes them.
    put("huffman", "h4-empty", huffman4_encode_bytes({}));
    put("huffman", "h4-skewed-3000", huffman4_encode_bytes(skewed));
    const std::size_t blocks[] = {100, 1000, 1900};
    put("huffman", "h4-three-blocks", huffman4_encode_bytes(skewed, blocks));
    Bytes mixed(400, 9);
    mixed.insert(mixed.end(), all.begin(), all.end());
    const std::size_t mixed_blocks[] = {400};
    put("huffman", "h4-single-and-coded", huffman4_encode_bytes(mixed, mixed_blocks));
    const Bytes residuals = diff_encode(img.view(), DiffOptions{});
    const std::size_t planes[] = {16 + 256, 256, 256};
    put("huffman", "h4-residual-planes", huffman4_encode_bytes(residuals, planes));
}

void rle_seeds() {
    for (std::size_t k : {1, 2, 3, 4, 6, 8}) {
        const Bytes data = runs(k, 600 / k + 3, std::uint32_t(k * 31));
        const std::uint8_t esc = std::uint8_t((k - 1) << 1), pb = std::uint8_t(esc | 1);
        const std::string suffix = "-k" + std::to_string(k);
        put("rle", "escape" + suffix, prefixed({esc}, rle_escape_encode(data, k)));
        put("rle", "packbits" + suffix, prefixed({pb}, packbits_encode(data, k)));
    }
    // Escape byte that occurs in the data; PackBits' own TN1023 example.
    put("rle", "escape-k1-esc-in-data",
        prefixed({0}, rle_escape_encode(text_bytes("aaaa\x01\x01\x01\x01\x01xyz"), 1, 0x01)));
    const Bytes tn1023 = {0xAA, 0xAA, 0xAA, 0x80, 0x00, 0x2A, 0xAA, 0xAA, 0xAA, 0xAA, 0x80,
                          0x00, 0x2A, 0x22, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA,
                          0xAA, 0xAA};
    put("rle", "packbits-k1-tn1023", prefixed({1}, packbits_encode(tn1023, 1)));
    put("rle", "escape-empty", prefixed({0}, rle_escape_encode({}, 1)));
}

void diff_seeds() {
    struct Case {
        int w, h, c;
        SampleType type;
        bool rct;
        int fixed;  // -1: per-row choice
    };
    const Case cases[] = {
        {8, 8, 3, SampleType::uint8, true, -1},   {8, 8, 3, SampleType::uint8, false, -1},
        {5, 9, 1, SampleType::uint8, false, 4},   {6, 4, 4, SampleType::uint16, true, -1},
        {3, 3, 2, SampleType::uint16, false, 5},  {16, 2, 4, SampleType::uint8, true, 3},
        {1, 1, 1, SampleType::uint8, false, -1},  {7, 7, 3, SampleType::uint16, true, 1},
        {64, 1, 3, SampleType::uint8, true, -1},  {2, 12, 1, SampleType::uint16, false, 2},
    };
    std::uint32_t seed = 100;
    for (const Case& c : cases) {
        const Image img = picture(c.w, c.h, c.c, c.type, ColorSpace::unknown, seed++);
        DiffOptions options{c.rct, std::nullopt};
        if (c.fixed >= 0) options.fixed = Predictor(c.fixed);
        const std::uint8_t flags = std::uint8_t((c.c - 1) | (c.type == SampleType::uint16 ? 4 : 0) |
                                                (c.rct ? 8 : 0));
        const std::string name = std::to_string(c.w) + "x" + std::to_string(c.h) + "x" +
                                 std::to_string(c.c) + "-" + std::string(to_string(c.type)) +
                                 (c.rct ? "-rct" : "") +
                                 (c.fixed >= 0 ? "-" + std::string(to_string(*options.fixed)) : "");
        put("diff", name,
            prefixed({std::uint8_t(c.w), std::uint8_t(c.h), flags}, diff_encode(img.view(), options)));
    }
}

void ctx_seeds() {
    struct Case {
        int w, h, c;
        SampleType type;
        CtxEntropy entropy;
        bool run, temporal;
    };
    const Case cases[] = {
        {8, 8, 3, SampleType::uint8, CtxEntropy::ans, true, false},
        {8, 8, 3, SampleType::uint8, CtxEntropy::golomb, true, false},
        {5, 9, 1, SampleType::uint8, CtxEntropy::ans, false, false},
        {6, 4, 4, SampleType::uint16, CtxEntropy::ans, true, false},
        {3, 3, 2, SampleType::uint16, CtxEntropy::golomb, true, false},
        {16, 2, 3, SampleType::uint8, CtxEntropy::ans, true, true},
        {1, 1, 1, SampleType::uint8, CtxEntropy::golomb, false, false},
        {12, 7, 1, SampleType::uint8, CtxEntropy::golomb, true, true},
        {64, 1, 3, SampleType::uint8, CtxEntropy::ans, true, false},
    };
    std::uint32_t seed = 300;
    for (const Case& c : cases) {
        const Image img = picture(c.w, c.h, c.c, c.type, ColorSpace::unknown, seed++);
        CtxOptions o;
        o.entropy = c.entropy;
        o.run_mode = c.run;
        const Image ref = ctx_fuzz_reference(c.w, c.h, c.c, c.type);
        auto enc = ctx_encode(img.view(), o, c.temporal ? ref.view() : ConstImageView{});
        if (!enc) die("ctx seed: " + enc.error().message);
        const std::uint8_t flags = std::uint8_t((c.c - 1) | (c.type == SampleType::uint16 ? 4 : 0) | (c.temporal ? 8 : 0));
        const std::string name = std::to_string(c.w) + "x" + std::to_string(c.h) + "x" + std::to_string(c.c) + "-" +
                                 std::string(to_string(c.type)) + (c.entropy == CtxEntropy::ans ? "-ans" : "-golomb") +
                                 (c.run ? "-run" : "") + (c.temporal ? "-temporal" : "");
        Bytes seed_bytes(3 + enc->size());
        seed_bytes[0] = std::uint8_t(c.w), seed_bytes[1] = std::uint8_t(c.h), seed_bytes[2] = flags;
        std::copy(enc->begin(), enc->end(), seed_bytes.begin() + 3);
        put("ctx", name, seed_bytes);
    }
}

void deflate_seeds() {
    auto seed = [](const std::string& name, const Bytes& data, int level) {
        const std::size_t n = data.size();
        put("deflate", name,
            prefixed({std::uint8_t(n), std::uint8_t(n >> 8)}, deflate_encode(data, level)));
    };
    seed("text-l9", text_bytes("deflate: zlib at a chosen level, the reference stage"), 9);
    seed("runs-l1", runs(1, 2000, 5), 1);
    seed("stored-l0", runs(3, 100, 6), 0);
    seed("one-byte", Bytes{42}, 6);
}

void image_io_seeds() {
    struct Case {
        const char* name;
        const char* ext;
        std::uint8_t format;  // index in fuzz_image_io.cpp's kFormats
        int w, h, c;
        SampleType type;
        int quality;
        const char* compression;
    };
    const Case cases[] = {
        {"png-rgb8", "png", 0, 12, 10, 3, SampleType::uint8, 95, ""},
        {"png-ya16", "png", 0, 6, 5, 2, SampleType::uint16, 95, ""},
        {"png-rgba8", "png", 0, 4, 4, 4, SampleType::uint8, 95, ""},
        {"jpeg-rgb-q90", "jpg", 1, 16, 16, 3, SampleType::uint8, 90, ""},
        {"jpeg-gray-q50", "jpg", 1, 9, 8, 1, SampleType::uint8, 50, ""},
        {"tiff-rgb8", "tif", 2, 8, 6, 3, SampleType::uint8, 95, ""},
        {"tiff-rgba16-lzw", "tif", 2, 5, 4, 4, SampleType::uint16, 95, "lzw"},
        {"tiff-grayf", "tif", 2, 4, 4, 1, SampleType::float32, 95, ""},
        {"exr-rgbf-zip", "exr", 3, 8, 8, 3, SampleType::float32, 95, "zip"},
        {"exr-ya-piz", "exr", 3, 6, 4, 2, SampleType::float32, 95, "piz"},
        {"exr-rgba-none", "exr", 3, 3, 3, 4, SampleType::float32, 95, "none"},
        {"pnm-ppm", "ppm", 4, 7, 5, 3, SampleType::uint8, 95, ""},
        {"pnm-pgm", "pgm", 4, 6, 6, 1, SampleType::uint8, 95, ""},
        {"bmp-rgb", "bmp", 5, 7, 3, 3, SampleType::uint8, 95, ""},
        {"bmp-rgba", "bmp", 5, 4, 4, 4, SampleType::uint8, 95, ""},
        {"hdr-rgb", "hdr", 6, 10, 4, 3, SampleType::float32, 95, ""},
        {"targa-rgb", "tga", 7, 6, 4, 3, SampleType::uint8, 95, ""},
        {"targa-rgba-rle", "tga", 7, 5, 5, 4, SampleType::uint8, 95, "rle"},
    };
    std::uint32_t seed = 200;
    for (const Case& c : cases) {
        const Image img = picture(c.w, c.h, c.c, c.type, ColorSpace::srgb, seed++);
        WriteOptions options;
        options.quality = c.quality;
        options.compression = c.compression;
        auto bytes = encode_image(img.view(), c.ext, options);
        if (!bytes) die(std::string(c.name) + ": " + bytes.error().describe());
        put("image_io", c.name, prefixed({c.format}, *bytes));
    }
}

// PNM (P1..P6, odd maxvals, comments) and PNG seeds of fuzz_pnm_png (byte 0: 0 = PNM, 1 = PNG).
void pnm_png_seeds() {
    auto text = [](const std::string& s) { return Bytes(s.begin(), s.end()); };
    put("pnm_png", "p1-ascii-bitmap", prefixed({0}, text("P1\n# a comment\n3 2\n0 1 0\n101\n")));
    put("pnm_png", "p2-maxval-1000", prefixed({0}, text("P2\n2 2\n1000\n0 1000\n500 999\n")));
    put("pnm_png", "p3-maxval-15", prefixed({0}, text("P3 1 2 15 15 0 7 0 15 3\n")));
    put("pnm_png", "p4-bitmap", prefixed({0}, Bytes{'P', '4', '\n', '9', ' ', '2', '\n', 0xA5, 0x80, 0x0F, 0x00}));
    Bytes p6 = text("P6\n2 1\n65535\n");
    for (std::uint8_t b : {0x12, 0x34, 0xFF, 0xFF, 0x00, 0x01, 0x80, 0x00, 0x00, 0x00, 0x7F, 0xFE}) p6.push_back(b);
    put("pnm_png", "p6-16bit", prefixed({0}, p6));
    std::uint32_t seed = 400;
    for (auto [name, c, type] : {std::tuple{"pnm-pgm8", 1, SampleType::uint8},
                                 std::tuple{"pnm-ppm16", 3, SampleType::uint16}}) {
        const Image img = picture(5, 4, c, type, ColorSpace::unknown, seed++);
        auto bytes = encode_image(img.view(), "ppm");
        if (!bytes) die(std::string(name) + ": " + bytes.error().describe());
        put("pnm_png", name, prefixed({0}, *bytes));
    }
    for (auto [name, c, type] : {std::tuple{"png-gray8", 1, SampleType::uint8},
                                 std::tuple{"png-ya16", 2, SampleType::uint16},
                                 std::tuple{"png-rgba8", 4, SampleType::uint8}}) {
        const Image img = picture(6, 5, c, type, ColorSpace::srgb, seed++);
        auto bytes = encode_image(img.view(), "png");
        if (!bytes) die(std::string(name) + ": " + bytes.error().describe());
        put("pnm_png", name, prefixed({1}, *bytes));
    }
}

// JPEGs from the project's encoder. The committed cjpeg-*.jpg seeds beside them come from
// libjpeg-turbo's cjpeg on a 16×12 RGB gradient (progressive 4:2:0 q80, progressive 4:4:4 q95,
// progressive grey, progressive 4:2:2 -restart 1, -optimize -restart 2, -sample 1x2 q20), so
// that the fuzzer starts from progressive scans and libjpeg's table layouts too; the
// cjpeg-arith-*.jpg ones from cjpeg -arithmetic on a 64×48 crop of kodim01 (x 400, y 200):
// 4:2:0 -restart 1, -progressive -sample 1x1, -progressive -grayscale -restart 1 (SOF9 / SOF10
// with DAC, the arithmetic decoder). The codec tests damage them too (jpeg_test.cpp).
void jpeg_seeds() {
    struct Case {
        const char* name;
        int w, h, c, quality;
        JpegSubsampling sub;
        bool optimize;
        int restart;
    };
    const Case cases[] = {
        {"ours-rgb-420-q75.jpg", 20, 18, 3, 75, JpegSubsampling::s420, false, 0},
        {"ours-rgb-444-q95-rst.jpg", 17, 9, 3, 95, JpegSubsampling::s444, false, 2},
        {"ours-rgb-422-opt.jpg", 24, 8, 3, 50, JpegSubsampling::s422, true, 1},
        {"ours-gray-q30-opt-rst.jpg", 13, 11, 1, 30, JpegSubsampling::s420, true, 1},
        {"ours-1x1.jpg", 1, 1, 3, 90, JpegSubsampling::s420, false, 0},
    };
    std::uint32_t seed = 300;
    for (const Case& c : cases) {
        const Image img = picture(c.w, c.h, c.c, SampleType::uint8, ColorSpace::srgb, seed++);
        JpegEncodeOptions o;
        o.quality = c.quality;
        o.subsampling = c.sub;
        o.optimize = c.optimize;
        o.restart_interval = c.restart;
        auto bytes = encode_jpeg(img.view(), o);
        if (!bytes) die(std::string(c.name) + ": " + bytes.error().describe());
        put("jpeg", c.name, *bytes);
    }
    // A progressive file of the project's encoder (libjpeg's script: successive approximation),
    // with restart intervals.
    const Image img = picture(19, 14, 3, SampleType::uint8, ColorSpace::srgb, seed);
    JpegEncodeOptions o;
    o.progressive = true;
    o.restart_interval = 2;
    auto bytes = encode_jpeg(img.view(), o);
    if (!bytes) die("ours-progressive-rst.jpg: " + bytes.error().describe());
    put("jpeg", "ours-progressive-rst.jpg", *bytes);
    // The same with the scan script chosen by size (spectral splits, other approximation depths).
    o.optimize_scans = true;
    bytes = encode_jpeg(img.view(), o);
    if (!bytes) die("ours-progressive-optscans.jpg: " + bytes.error().describe());
    put("jpeg", "ours-progressive-optscans.jpg", *bytes);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_corpus OUTDIR\n");
        return 2;
    }
    g_out = argv[1];
    container_seeds();
    huffman_seeds();
    rle_seeds();
    diff_seeds();
    ctx_seeds();
    deflate_seeds();
    jpeg_seeds();
    image_io_seeds();
    pnm_png_seeds();
    std::printf("make_corpus: %d files, %ju bytes in %s\n", g_files, g_bytes, g_out.string().c_str());
    return 0;
}
