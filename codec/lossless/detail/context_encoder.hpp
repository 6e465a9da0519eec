// Internal to the context coder: the encoder of the spatial ANS mode in passes (see
// context_encoder.cpp). It codes exactly what the shared loop of context_coder.cpp codes (the same
// records, so the same stream), faster: only the context statistics are serial at the encoder.
#pragma once

#include "codec/lossless/detail/context_entropy.hpp"
#include "codec/lossless/detail/context_planes.hpp"

namespace imgtool::codec::ctx {

// Whether the AVX2 versions of the row passes may be used (when the CPU has AVX2); tests switch
// them off to compare with the baseline path. Not thread-safe to change while coding.
extern bool ctx_simd_enabled;
// Whether ctx_encode uses encode_spatial_ans (else the shared loop) for spatial ANS streams; tests
// switch it off to compare the two.
extern bool ctx_pass_encoder_enabled;

// Records every symbol of `p` (spatial prediction, channels 1..4) into `w` in the shared loop's
// order.
void encode_spatial_ans(const Planes& p, bool run_mode, AnsWriter& w);

}  // namespace imgtool::codec::ctx
