// `imgtool bench codec --lossless`: bits per pixel and encode/decode megapixels per second of
// each codec chain per image and as means over the set (over all images and per kind: photos and
// synthetic images, apps/bench/inputs.hpp), single-threaded, side by side with reference coders
// in the same process: libpng (zlib levels 6 and 9), QOI and raw zlib (reference_codecs.hpp),
// JPEG-LS (CharLS), lossless WebP and lossless JPEG XL at efforts 3 and 7
// (reference_lossless.hpp) when they were found at configure time.
#pragma once

#include <string>
#include <vector>

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

struct CodecBenchOptions {
    std::vector<std::string> inputs;
    std::vector<std::string> chains = {"lossless",     "lossless-ctx", "lossless-ctx-golomb", "diff+huffman", "diff+rle+huffman",
                                       "diff+deflate", "rle",          "rle-packbits",
                                       "huffman",      "deflate"};
    // Reference coders, of lossless_reference_names(); those not compiled in are left out.
    std::vector<std::string> references = {"png-6", "png-9", "qoi",    "zlib-9",
                                           "jpeg-ls", "webp", "jxl-e3", "jxl-e7"};
    std::string plot;  // SVG file: bpp vs encode and vs decode MP/s ("" = none; bench_plots.hpp)
    TimingOptions timing;
};

// Every reference the bench knows, including jpeg-ls-sample (CharLS sample-interleaved, measured
// on request only: line interleave, the jpeg-ls row, is smaller and faster), for --references.
std::vector<std::string> lossless_reference_names();

Result<Report> run_lossless_codec_bench(const CodecBenchOptions& options);

}  // namespace imgtool::bench
