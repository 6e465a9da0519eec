// `imgtool bench all [--quick] [--out DIR] [--data DIR] [--areas LIST] [--shard I/N] [--json]`:
// every area's bench in one process on the shipped data (DATA/images, DATA/sequence,
// DATA/scenes, DATA/meshes, DATA/ocio), then into DIR (default out/bench), each file written
// atomically: AREA.csv per area (Report::write_csv), summary.md (one row per capability: ours,
// the reference library's figure, the ratio; the machine, date, mode and run time) and the SVG
// plots rd.svg, aa.svg, quantize.svg, sim.svg and lossless.svg (bench_plots.hpp). An area that
// fails is reported and the others still run; the exit status is then 1.
//
// --quick keeps every area but makes it small: the first image (of the shard), one warm-up run
// (the timed runs stay 5), JPEG at 4:2:0 only (still 5 qualities, for the BD-rates and rd.svg),
// quantization without dithering and libimagequant at speed 4 only, the ray tracer on the
// whitted and bunny scenes at 128×96 and 320×240 primary rays on a 100k-triangle torus, the
// rasterizer without its 2M-triangle mesh, 5 runs of each start-up command: under a minute on
// 2 shared cores (measured 36 s; 53 s with other builds running). Without it, every area runs
// with its own defaults (those of `imgtool bench AREA`) on all the shipped images (measured
// 514 s). The start-up area is skipped (with a note) when none of its reference programs
// (djpeg, convert, oiiotool) is on $PATH.
//
// Sharding (--shard I/N, also on `bench io|codec|color|quantize`): the inputs are expanded as
// usual (files as given, folders sorted by name) and input k is run when k % N == I; so N
// processes with I = 0..N-1 together measure every input once. "mean" rows then average over
// the shard's inputs only. In `bench all` the areas without image inputs (seq, render, raster,
// sim, startup) run in shard 0 only.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "apps/cli.hpp"
#include "color/core/error.hpp"

namespace imgtool::bench {

// ---- Shards ---------------------------------------------------------------------------------
// The project's one shard rule and parser (apps/cli.hpp): of the items k = 0, 1, ... shard I/N
// takes those with k % N == I.
using cli::Shard;
using cli::parse_shard;
// Adds `--shard I/N` (validated while parsing: a bad value is a usage error).
void add_shard_option(CLI::App& sub, std::string& shard_text,
                      const std::string& help = "Run only input k of the expanded inputs with k % N == I "
                                                "(I/N, 0 <= I < N)");
// The files k of `files` with k % count == index.
std::vector<std::string> shard_of(const std::vector<std::string>& files, const Shard& shard);
// Replaces `inputs` by the expanded inputs of the shard (no-op for an empty `shard_text`); warns
// on stderr when the shard holds none of them.
Status apply_shard(std::vector<std::string>& inputs, const std::string& shard_text);

// ---- bench all --------------------------------------------------------------------------------
struct AllOptions {
    bool quick = false;
    std::string out_dir = "out/bench";
    std::string data_dir = "data";
    std::vector<std::string> areas;  // empty: every area
    Shard shard;
    bool json = false;
};

// The area names of --areas, in run order ("codec" also selects both codec areas).
std::vector<std::string> all_area_names();

// Adds the options of `bench all` to `sub`; the returned function runs it (exit status).
std::function<int()> setup_all_command(CLI::App& sub);

int run_all(const AllOptions& options);

}  // namespace imgtool::bench
