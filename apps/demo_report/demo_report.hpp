// The demo's HTML report (out/demo/index.html) and its short summary table: every result of the
// main job on one self-contained page — the renders of both renderers, the pipeline over them
// and over a photograph (tables, pictures beside their ΔE00 error maps, a rate-distortion plot
// and a time-against-error plot as inline SVG), the rendered animation under the sequence codec
// (open loop's drift against closed loop's bound, plotted per frame), the gamut diagram, the
// quantizer and file-format tables — each section with the course topic it belongs to and one
// sentence on what it shows.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "apps/demo_report/demo_runs.hpp"
#include "apps/demo_report/html_page.hpp"

namespace imgtool::cli::demo_page {

struct ReportInputs {
    std::vector<PipelineRun> pipelines;  // renders first, then photographs
    std::optional<AnimationRun> animation;
    nlohmann::json formats = nlohmann::json::array();    // the demo's file-format rows
    nlohmann::json sequences = nlohmann::json::array();  // the video sequence's three modes
    nlohmann::json extras = nlohmann::json::object();    // run_demo_extras' result
    std::string data_dir, command;
    double seconds = 0;  // of the whole demo, before the page is written
};

// One row per pipeline input and one for the animation: the figures a reader looks at first.
Table summary_table(const ReportInputs& in);

// The page; errors only from encoding its pictures.
Result<std::string> report_html(const ReportInputs& in);

}  // namespace imgtool::cli::demo_page
