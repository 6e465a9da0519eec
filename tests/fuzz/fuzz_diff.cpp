// Fuzz target: diff_decode (codec/lossless/predict.hpp), difference decoding with per-row predictors,
// zigzag residual planes and the inverse RCT.
//
// Input: byte 0 → width = b0 mod 65 (0..64), byte 1 → height = b1 mod 65, byte 2 → bits 0..1
// channels - 1 (1..4), bit 2 uint16 (else uint8), bit 3 the RCT flag; the rest is the data.
// The data goes to diff_decode as given (which must then be exactly H + W·H·C·S bytes), and when
// its size is not that, once more cut or zero-padded to that size, so that most inputs reach the
// predictors. Limits: ImageLimits{1 << 22}.
// Invariants of a successful decode: the image has the requested shape and type; encoding it
// again decodes to the same pixels; and when every row names the same predictor, encoding with
// that fixed predictor reproduces the data byte for byte (decoding is a bijection given the
// predictor ids).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/lossless/predict.hpp"
#include "fuzz_check.hpp"

namespace {

using namespace imgtool;
using namespace imgtool::codec;

const ImageLimits kLimits{std::uint64_t{1} << 22};

void decode_and_check(std::span<const std::uint8_t> data, int w, int h, int c, SampleType type,
                      bool rct) {
    const DiffOptions options{rct, std::nullopt};
    auto img = diff_decode(data, w, h, c, type, options, kLimits);
    if (!img) return;
    FUZZ_CHECK(img->width() == w);
    FUZZ_CHECK(img->height() == h);
    FUZZ_CHECK(img->channels() == c);
    FUZZ_CHECK(img->type() == type);
    FUZZ_CHECK(img->color_space() == ColorSpace::unknown);
    auto size = diff_encoded_size(w, h, c, type, kLimits);
    FUZZ_CHECK(size.ok());
    FUZZ_CHECK(*size == data.size());
    if (img->empty()) return;

    const std::vector<std::uint8_t> enc = diff_encode(img->view(), options);
    FUZZ_CHECK(enc.size() == data.size());
    auto again = diff_decode(enc, w, h, c, type, options, kLimits);
    FUZZ_CHECK(again.ok());
    FUZZ_CHECK(same_pixels(again->view(), img->view()));

    bool one_predictor = true;
    for (int y = 1; y < h; ++y) one_predictor = one_predictor && data[y] == data[0];
    if (one_predictor) {
        const std::vector<std::uint8_t> fixed =
            diff_encode(img->view(), DiffOptions{rct, Predictor(data[0])});
        FUZZ_CHECK(std::equal(fixed.begin(), fixed.end(), data.begin(), data.end()));
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 3) return 0;
    const auto [w, h, c, type, rct] = fuzz_image_shape(data);
    const std::span<const std::uint8_t> rest(data + 3, size - 3);

    decode_and_check(rest, w, h, c, type, rct);
    auto expected = diff_encoded_size(w, h, c, type, kLimits);
    if (expected && *expected != rest.size()) {
        std::vector<std::uint8_t> fitted(rest.begin(), rest.end());
        fitted.resize(*expected, 0);
        decode_and_check(fitted, w, h, c, type, rct);
    }
    return 0;
}
