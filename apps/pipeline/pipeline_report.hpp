// The output of `imgtool pipeline`: one table (codec, bytes, bits per pixel, PSNR, SSIM, mean
// and max ΔE00, encode and decode ms, status) or, with --json, one object with the rows.
//
// JSON: {"input", "source", "scene", "renderer" (scenes), "width", "height", "channels", "out",
// "render_exr"/"render_png"/"render_ms" (scenes), "error_map": {"metric", "ramp", "legend"},
// "rows": [{"codec", "description", "status": "ok"|"error", "file", "bytes", "bits_per_pixel",
// "psnr_db" (a number, or the string "inf" for identical images: JSON has no infinity),
// "ssim", "delta_e00_mean", "delta_e00_p95", "delta_e00_max", "exact", "encode_ms",
// "decode_ms", "decoded", "error_map"} or, failed, {"codec", "description", "status": "error",
// "stage", "error": {"kind", "message"}}], "failed": count}.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/pipeline/pipeline.hpp"

namespace imgtool::pipeline {

struct RowFiles {
    std::string coded, decoded, error_map;
};

struct PipelineReport {
    std::string input, out_dir;
    bool scene = false;
    std::string renderer, source;
    int width = 0, height = 0, channels = 0;
    std::string render_exr, render_png, legend;
    double render_s = 0;
    std::vector<CodecRecord> rows;  // images released once written
    std::vector<RowFiles> files;    // per row (empty for a failed row)

    int failed() const;
};

void print_table(const PipelineReport& report);
nlohmann::json to_json(const PipelineReport& report);

// Shared by the tables of pipeline and frames (frames_report.hpp):
// v with `digits` decimals; "inf"/"-inf"/"nan" for the non-finite.
std::string format_fixed(double v, int digits);
// A finite number as it is; +inf as "inf" (JSON has none), NaN as null.
nlohmann::json json_number(double v);
// Columns two spaces apart, widths by the widest cell (UTF-8 characters counted once), the first
// column left-aligned, the others right-aligned, the last one unpadded; one line per row.
std::string format_columns(const std::vector<std::string>& head,
                           const std::vector<std::vector<std::string>>& rows);

}  // namespace imgtool::pipeline
