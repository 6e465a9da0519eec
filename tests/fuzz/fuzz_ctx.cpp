// Fuzz target: ctx_decode (codec/lossless/context_coder.hpp), the context-modelled decoder in
// both entropy coders (Golomb–Rice and static rANS), spatial and temporal.
//
// Input: byte 0 → width = b0 mod 65 (0..64), byte 1 → height = b1 mod 65, byte 2 → bits 0..1
// channels − 1 (1..4), bit 2 uint16 (else uint8), bit 3 temporal: a reference frame (a fixed
// pattern of the same shape, ctx_reference.hpp) is passed to the decoder; the rest is the ctx stream.
// Limits: ImageLimits{1 << 22}.
// Invariants of a successful decode: the image has the requested shape and type; coding it
// again with the stream's own options (entropy coder, transform, run mode, reference) and
// decoding that gives the same pixels.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/lossless/context_coder.hpp"
#include "ctx_reference.hpp"
#include "fuzz_check.hpp"

namespace {

using namespace imgtool;
using namespace imgtool::codec;

const ImageLimits kLimits{std::uint64_t{1} << 22};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 3) return 0;
    const auto [w, h, c, type, temporal] = fuzz_image_shape(data);
    const std::span<const std::uint8_t> stream(data + 3, size - 3);
    Image ref;
    if (temporal && w > 0 && h > 0) ref = ctx_fuzz_reference(w, h, c, type);
    auto img = ctx_decode(stream, w, h, c, type, kLimits, ref.empty() ? ConstImageView{} : ref.view());
    if (!img) return 0;
    fuzz_check_decoded_image(*img, kLimits.max_pixels);
    FUZZ_CHECK(img->width() == w && img->height() == h && img->channels() == c && img->type() == type);
    CtxOptions o;
    o.entropy = CtxEntropy(stream[1]);
    o.transform = CtxTransform(stream[2]);
    o.run_mode = (stream[3] & 1) != 0;
    const bool used_ref = (stream[3] & 2) != 0;
    auto again = ctx_encode(img->view(), o, used_ref ? ref.view() : ConstImageView{});
    FUZZ_CHECK(again.ok());
    auto back = ctx_decode(*again, w, h, c, type, kLimits, used_ref ? ref.view() : ConstImageView{});
    FUZZ_CHECK(back.ok());
    FUZZ_CHECK(same_pixels(back->view(), img->view()));
    return 0;
}
