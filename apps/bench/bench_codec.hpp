// `imgtool bench codec --lossless`: bits per pixel and encode/decode megapixels per second of
// each codec chain per image and as a mean over the set, single-threaded, side by side with
// libpng (zlib levels 6 and 9), QOI and raw zlib in the same process.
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
    TimingOptions timing;
};

Result<Report> run_lossless_codec_bench(const CodecBenchOptions& options);

}  // namespace imgtool::bench
