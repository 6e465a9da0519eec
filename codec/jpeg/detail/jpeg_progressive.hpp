// Progressive JPEG encoding (ITU-T T.81 Annex G, SOF2): the coefficients already quantized by
// the baseline encoder are sent in scans of spectral selection: DC of all components
// (interleaved), then per component bands of AC coefficients (non-interleaved, with end-of-band
// runs, G.1.2.2). The script is luma 1–5, chroma 1–63, luma 6–63 (libjpeg's simple progression
// without its successive-approximation scans). Every scan gets Huffman tables fitted to its
// own symbols (a counting pass first), written in a DHT segment before its SOS.
#pragma once

#include <vector>

#include "codec/jpeg/detail/jpeg_encoder_parts.hpp"

namespace imgtool::codec::jpeg {

// Appends DHT/SOS/entropy data for every scan of the script (after SOF2 and DRI).
void write_progressive_scans(Writer& w, const std::vector<Component>& comps, int mcux, int mcuy,
                             int restart_interval);

}  // namespace imgtool::codec::jpeg
