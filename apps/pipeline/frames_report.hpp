// The output of `imgtool pipeline SCENE --frames A:B` (apps/pipeline/frames.hpp): one table of
// the codecs (bytes, bpp, PSNR of the run and its per-frame range, mean and max of the per-frame
// max |error|, encode and decode ms, the bytes of every frame alone and what temporal coding
// saves, status), the per-frame rows of every codec (type, bytes, max |error|, PSNR), the
// closed loop's bound check and the open loop's drift; or, with --json, one object:
//
// {"input", "scene": true, "renderer", "source", "width", "height", "channels",
//  "frames": {"first", "last", "count", "files"}, "keyframe_interval", "out", "render_ms",
//  "rows": [{"codec", "description", "kind": "sequence"|"per-frame", "status": "ok",
//            "files", "bytes", "bits_per_pixel", "psnr_db", "psnr_db_min", "psnr_db_max",
//            "max_abs_error_mean", "max_abs_error_max", "encode_ms", "decode_ms",
//            "frames": [{"frame", "keyframe", "bytes", "max_abs_error", "psnr_db"}],
//            sequence codecs: "alone": {"method", "bytes", "saved_bytes", "saved_percent"},
//            lossless and closed loop: "bound": {"bound", "derivation", "held", "worst",
//            "worst_frame", "violations"}, open loop: "drift": {"closed_loop_bound",
//            "frames_above_bound", "max_abs_error": [per frame], "segments": [{"keyframe",
//            "first", "last", "from", "to", "peak", "per_frame", "rising", "steps"}]}}
//           or, failed, {"codec", "description", "kind", "status": "error", "stage",
//           "error": {"kind", "message"}}],
//  "failed": count}
// PSNR values are numbers, or the string "inf" for exact frames (JSON has no infinity).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/pipeline/frames.hpp"

namespace imgtool::pipeline {

struct FramesReport {
    std::string input, out_dir, renderer, source;
    int first = 0, last = 0, width = 0, height = 0, channels = 0, keyframe_interval = 0;
    double render_s = 0;
    std::vector<std::string> frame_files;
    std::vector<FramesRecord> rows;               // coded bytes released once written
    std::vector<std::vector<std::string>> files;  // per row: its coded files (none if failed)

    int failed() const;
};

void print_frames_table(const FramesReport& report);
nlohmann::json frames_to_json(const FramesReport& report);

}  // namespace imgtool::pipeline
