// FFV1 (FFmpeg's lossless intra-frame video codec, RFC 9043) by libavcodec as the reference of
// `imgtool bench seq`: every frame coded to a packet in memory, the packets decoded back into
// frames the coder keeps, one thread; compiled in only when pkg-config found libavcodec
// (IMGTOOL_HAVE_AVCODEC), otherwise ffv1_available() is false and encode() returns an error.
#pragma once

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

bool ffv1_available();
// 8-bit grey frames (AV_PIX_FMT_GRAY8), all of one size; `gop_frames` frames per GOP (the range
// coder's context states restart at each keyframe, as the sequence codec's keyframes do). The
// options and why: reference_ffv1.cpp.
CoderPair ffv1_coder(int gop_frames);

}  // namespace imgtool::bench
