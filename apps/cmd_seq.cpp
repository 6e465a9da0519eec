// imgtool seq encode FRAME... -o OUT and imgtool seq decode IN -o PATTERN: frame sequences coded
// by temporal differences with keyframes; lossy modes quantize the differences (closed loop by
// default, --open-loop for the naive scheme whose errors add up).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/cli.hpp"
#include "apps/image_formats.hpp"
#include "apps/seq_report.hpp"
#include "codec/lossless/sequence.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"

namespace imgtool::cli {

namespace {

struct SeqEncodeArgs {
    std::vector<std::string> frames;
    std::string output;
    int keyframe_interval = 8;
    bool lossy = false, open_loop = false, json = false;
    int step = 4;
    std::string coder = "fast";
};

struct SeqDecodeArgs {
    std::string input, pattern;
    int frame = -1;
};

// PATTERN with one printf-style integer conversion (%d, %03d, ...) and nothing else.
Result<std::string> frame_path(const std::string& pattern, int index) {
    const auto pct = pattern.find('%');
    if (pct == std::string::npos || pattern.find('%', pct + 1) != std::string::npos) {
        return make_error(ErrorKind::invalid_argument,
                          "the output pattern needs exactly one %d-style field, e.g. frame%03d.png");
    }
    std::size_t i = pct + 1;
    while (i < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[i]))) ++i;
    if (i >= pattern.size() || pattern[i] != 'd' || i - pct > 3) {
        return make_error(ErrorKind::invalid_argument,
                          "the output pattern's field must be %d or %0Nd (N < 10)");
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, pattern.substr(pct, i - pct + 1).c_str(), index);
    return pattern.substr(0, pct) + buf + pattern.substr(i + 1);
}

int run_seq_encode(const SeqEncodeArgs& args) {
    std::vector<Image> frames;
    Progress progress("seq encode: reading", args.frames.size());
    for (const std::string& f : args.frames) {
        progress.step(f);
        auto img = load_image(f);
        if (!img) return report(img.error());
        frames.push_back(std::move(*img));
    }
    progress.done();
    codec::SequenceOptions o;
    o.keyframe_interval = args.keyframe_interval;
    o.step = args.step;
    o.coder = args.coder == "ctx" ? codec::SequenceCoder::context : codec::SequenceCoder::fast;
    o.mode = !args.lossy ? codec::TemporalMode::lossless
             : args.open_loop ? codec::TemporalMode::open_loop
                              : codec::TemporalMode::closed_loop;
    auto report_or = analyse_sequence(frames, o);
    if (!report_or) return report(report_or.error());
    if (Status st = write_file_atomic(args.output, report_or->bytes); !st) return report(st.error());
    if (args.json) {
        nlohmann::json j = to_json(*report_or);
        j["output"] = args.output;
        print_json(j);
    } else {
        print_sequence_table(*report_or, std::cout);
    }
    return kExitOk;
}

int run_seq_decode(const SeqDecodeArgs& args) {
    auto bytes = read_file_bytes(args.input);
    if (!bytes) return report(bytes.error());
    auto named = [&](Error e) {
        e.path = args.input;
        return report(e);
    };
    auto info = codec::read_sequence_info(*bytes);
    if (!info) return named(info.error());
    const int count = int(info->frames.size());
    if (args.frame >= count) {
        return report(make_error(ErrorKind::invalid_argument,
                                 "frame " + std::to_string(args.frame) + " does not exist (" +
                                     std::to_string(count) + " frames)",
                                 args.input));
    }
    // Check the pattern before decoding anything.
    if (auto p = frame_path(args.pattern, 0); !p) return report(p.error());
    if (args.frame >= 0) {
        auto img = codec::decode_sequence_frame(*bytes, *info, args.frame);
        if (!img) return named(img.error());
        auto path = frame_path(args.pattern, args.frame);
        if (Status st = save_image(*path, img->view(), {}); !st) return report(st.error());
        return kExitOk;
    }
    // Decode everything first: a damaged frame writes no outputs at all.
    auto frames = codec::decode_sequence(*bytes);
    if (!frames) return named(frames.error());
    Progress progress("seq decode", frames->size());
    for (int i = 0; i < count; ++i) {
        auto path = frame_path(args.pattern, i);
        progress.step(*path);
        if (Status st = save_image(*path, (*frames)[std::size_t(i)].view(), {}); !st) {
            return report(st.error());
        }
    }
    return kExitOk;
}

}  // namespace

Subcommand seq_command() {
    return {"seq", "Frame sequences: temporal difference coding with keyframes",
            [](CLI::App& sub) -> std::function<int()> {
                sub.require_subcommand(1);
                CLI::App* enc = sub.add_subcommand("encode", "Code frames into one .itc sequence");
                auto ea = std::make_shared<SeqEncodeArgs>();
                enc->add_option("FRAME", ea->frames, "Frames in order (uint8, equal size): " + read_formats_help())
                    ->required();
                enc->add_option("-o,--output", ea->output, "Output container")->required();
                enc->add_option("--keyframe-interval", ea->keyframe_interval,
                                "A full frame every N frames")
                    ->check(CLI::Range(1, 65535))
                    ->capture_default_str();
                enc->add_flag("--lossy", ea->lossy, "Quantize the differences with --step");
                enc->add_option("--step", ea->step, "Quantizer step Q (error <= Q/2 per frame "
                                                    "in closed loop)")
                    ->check(CLI::Range(1, 255))
                    ->capture_default_str();
                enc->add_flag("--open-loop", ea->open_loop,
                              "Predict from the original previous frame (errors add up)");
                enc->add_option("--coder", ea->coder,
                                "fast: keyframes by the `lossless` preset, deltas by Huffman; ctx: "
                                "the context coder for keyframes and (lossless) difference frames, "
                                "each frame spatial or temporal by the smaller size")
                    ->check(CLI::IsMember({"fast", "ctx"}))
                    ->capture_default_str();
                enc->add_flag("--json", ea->json, "Print sizes and per-frame errors as JSON");
                set_examples(*enc,
                             {"imgtool seq encode data/sequence/*.png -o seq.itc",
                              "imgtool seq encode data/sequence/*.png -o seq.itc --coder ctx",
                              "imgtool seq encode data/sequence/*.png -o q.itc --lossy --step 8",
                              "imgtool seq encode data/sequence/*.png -o o.itc --lossy --step 8 "
                              "--open-loop --json"});
                CLI::App* dec = sub.add_subcommand("decode", "Decode a sequence into frames");
                auto da = std::make_shared<SeqDecodeArgs>();
                dec->add_option("IN", da->input, "Sequence container")->required();
                dec->add_option("-o,--output", da->pattern,
                                "Output pattern with one %d field, e.g. out/frame%03d.png")
                    ->required();
                dec->add_option("--frame", da->frame,
                                "Decode only this frame (random access from its keyframe)")
                    ->check(CLI::NonNegativeNumber);
                set_examples(*dec, {"imgtool seq decode seq.itc -o out/frame%03d.png",
                                    "imgtool seq decode seq.itc -o f%02d.png --frame 11"});
                set_examples(sub, {"imgtool seq encode data/sequence/*.png -o seq.itc",
                                   "imgtool seq decode seq.itc -o out/frame%03d.png"});
                return [enc, ea, dec, da] {
                    if (enc->parsed()) return run_seq_encode(*ea);
                    if (dec->parsed()) return run_seq_decode(*da);
                    return kExitUsage;
                };
            }};
}

}  // namespace imgtool::cli
