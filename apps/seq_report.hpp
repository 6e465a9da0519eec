// Encoding a frame sequence and measuring what the decoder gets back, frame by frame: the sizes,
// and the error against the original frames (max |error| and PSNR), which shows the drift of
// open-loop coding and the Q/2 bound of closed-loop coding.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <vector>

#include "codec/lossless/sequence.hpp"

namespace imgtool::cli {

struct FrameReport {
    bool keyframe = false;
    std::uint64_t bytes = 0;
    double max_abs_error = 0, psnr_db = 0;
    double mse = 0;  // mean squared error over the frame's samples
};

struct SequenceReport {
    codec::SequenceOptions options;
    std::vector<std::uint8_t> bytes;  // the container
    std::vector<FrameReport> frames;
    double bits_per_pixel = 0;  // over all frames
    double encode_seconds = 0, decode_seconds = 0;
};

// Encodes, decodes the result and compares every decoded frame with its original.
Result<SequenceReport> analyse_sequence(const std::vector<Image>& frames,
                                        const codec::SequenceOptions& options);

nlohmann::json to_json(const SequenceReport& report);
void print_sequence_table(const SequenceReport& report, std::ostream& out);

}  // namespace imgtool::cli
