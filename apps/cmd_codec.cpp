// imgtool encode IN OUT --codec CHAIN and imgtool decode IN OUT: lossless coding of an image
// into the .itc container (codec/FORMAT.md) and back, bit-exact.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/cli.hpp"
#include "codec/container.hpp"
#include "color/file_io.hpp"
#include "color/image_io.hpp"

namespace imgtool::cli {

namespace {

struct EncodeArgs {
    std::string input, output, codec = "lossless";
    bool json = false;
};

struct DecodeArgs {
    std::string input, output;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run_encode(const EncodeArgs& args) {
    auto img = read_image(args.input);
    if (!img) return report(img.error());
    auto t0 = std::chrono::steady_clock::now();
    Result<codec::ChainEncoding> enc = make_error(ErrorKind::invalid_argument, "");
    if (args.codec == "lossless") {
        enc = codec::encode_lossless(img->view());
    } else {
        auto chain = codec::parse_chain(args.codec);
        if (!chain) return report(chain.error());
        enc = codec::encode_chain(img->view(), *chain);
    }
    if (!enc) return report(Error{enc.error().kind, enc.error().message, args.input, {}});
    const double seconds = seconds_since(t0);
    const codec::ImageShape shape{img->width(), img->height(), img->channels(), img->type()};
    const auto file = codec::write_container(shape, img->color_space(), *enc);
    if (Status st = write_file_atomic(args.output, file); !st) return report(st.error());

    const double pixels = double(img->width()) * img->height();
    const double raw = double(img->size_bytes());
    const double bpp = 8.0 * double(file.size()) / pixels;
    if (args.json) {
        print_json({{"input", args.input},
                    {"output", args.output},
                    {"codec", args.codec},
                    {"chain", enc->chain.to_string()},
                    {"width", img->width()},
                    {"height", img->height()},
                    {"channels", img->channels()},
                    {"sample_type", std::string(to_string(img->type()))},
                    {"raw_bytes", raw},
                    {"file_bytes", file.size()},
                    {"bits_per_pixel", bpp},
                    {"ratio", raw / double(file.size())},
                    {"encode_seconds", seconds}});
    } else if (args.output != "-") {
        std::cout << args.output << ": " << enc->chain.to_string() << ", " << file.size()
                  << " bytes, " << std::fixed << std::setprecision(3) << bpp
                  << " bits/pixel, ratio " << std::setprecision(2) << raw / double(file.size())
                  << ":1, " << std::setprecision(1) << seconds * 1e3 << " ms\n";
    }
    return kExitOk;
}

int run_decode(const DecodeArgs& args) {
    auto bytes = read_file_bytes(args.input);
    if (!bytes) return report(bytes.error());
    if (!codec::is_container(*bytes)) {
        return report(make_error(ErrorKind::unsupported_format,
                                 "not an imgtool container (.itc); use convert for other formats",
                                 args.input));
    }
    auto img = codec::decode_container(*bytes);
    if (!img) {
        Error e = img.error();
        e.path = args.input == "-" ? "<stdin>" : args.input;
        return report(e);
    }
    if (Status st = write_image(args.output, img->view()); !st) return report(st.error());
    return kExitOk;
}

}  // namespace

Subcommand encode_command() {
    return {"encode", "Code an image losslessly into the imgtool container (.itc)",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<EncodeArgs>();
                sub.add_option("IN", args->input, "Input image (any format imgtool reads)")
                    ->required();
                sub.add_option("OUT", args->output, "Output container ('-' for stdout)")
                    ->required();
                sub.add_option("--codec", args->codec,
                               "Chain of stages joined with '+' (rle, rle-packbits, diff, "
                               "huffman, deflate), or 'lossless' for the best chain")
                    ->capture_default_str();
                sub.add_flag("--json", args->json, "Print one JSON object");
                set_examples(sub, {"imgtool encode kodim01.png k1.itc",
                                   "imgtool encode kodim01.png k1.itc --codec diff+rle+huffman",
                                   "imgtool encode frame.png f.itc --codec rle-packbits --json"});
                return [args] { return run_encode(*args); };
            }};
}

Subcommand decode_command() {
    return {"decode", "Decode an imgtool container back to an image file, bit-exactly",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<DecodeArgs>();
                sub.add_option("IN", args->input, "Container file ('-' for stdin)")->required();
                sub.add_option("OUT", args->output, "Output image, format from the extension")
                    ->required();
                set_examples(sub, {"imgtool decode k1.itc k1.png"});
                return [args] { return run_decode(*args); };
            }};
}

}  // namespace imgtool::cli
