// imgtool encode IN OUT --codec CHAIN and imgtool decode IN OUT: lossless coding of an image
// into the .itc container (codec/lossless/FORMAT.md) and back, bit-exact; `--codec jpeg` writes a JFIF
// file with the project's own JPEG encoder, and decode reads JPEG files with its own decoder.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/cli.hpp"
#include "apps/image_formats.hpp"
#include "apps/jpeg_options.hpp"
#include "codec/lossless/container.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::cli {

namespace {

struct EncodeArgs {
    std::string input, output, codec;  // not given: by the output's extension
    bool codec_given = false;
    std::string format;
    bool json = false;
    JpegCliOptions jpeg;
};

struct DecodeArgs {
    std::string input, output, format, decoder = "own";
    JpegCliOptions jpeg;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Prints the encode summary: one line, or one JSON object.
void print_encode_summary(const EncodeArgs& args, const Image& img, std::size_t file_bytes,
                          const std::string& chain, double seconds, bool json) {
    const double pixels = double(img.width()) * img.height();
    const double raw = double(img.size_bytes());
    const double bpp = 8.0 * double(file_bytes) / pixels;
    if (json) {
        print_json({{"input", args.input},
                    {"output", args.output},
                    {"codec", args.codec},
                    {"chain", chain},
                    {"width", img.width()},
                    {"height", img.height()},
                    {"channels", img.channels()},
                    {"sample_type", std::string(to_string(img.type()))},
                    {"raw_bytes", raw},
                    {"file_bytes", file_bytes},
                    {"bits_per_pixel", bpp},
                    {"ratio", raw / double(file_bytes)},
                    {"encode_seconds", seconds}});
    } else if (args.output != "-") {
        std::cout << args.output << ": " << chain << ", " << file_bytes << " bytes, " << std::fixed
                  << std::setprecision(3) << bpp << " bits/pixel, ratio " << std::setprecision(2)
                  << raw / double(file_bytes) << ":1, " << std::setprecision(1) << seconds * 1e3
                  << " ms\n";
    }
}

int run_encode_jpeg(const EncodeArgs& args, const Image& src) {
    auto img = jpeg_input(src.view(), args.input);
    if (!img) return report(img.error());
    auto opts = args.jpeg.encode_options();
    if (!opts) return report(opts.error());
    const codec::JpegEncodeOptions& o = *opts;
    auto t0 = std::chrono::steady_clock::now();
    auto bytes = codec::encode_jpeg(img->view(), o);
    if (!bytes) return report(Error{bytes.error().kind, bytes.error().message, args.input, {}});
    const double seconds = seconds_since(t0);
    if (Status st = write_file_atomic(args.output, *bytes); !st) return report(st.error());
    std::string desc = "jpeg q" + std::to_string(o.quality) +
                       (img->channels() == 1 ? " gray" : " " + args.jpeg.subsampling) +
                       (o.progressive ? " progressive" : "") + (o.optimize ? " optimized" : "") +
                       (o.rdo ? " rdo" : "") + (o.base_tables ? " user tables" : "") +
                       (o.restart_interval ? " restart " + std::to_string(o.restart_interval) : "");
    print_encode_summary(args, *img, bytes->size(), desc, seconds, args.json);
    return kExitOk;
}

// The codec of `encode`: --codec, else the output's format (.jpg → jpeg, .itc or '-' → the
// lossless chain); a contradiction between both, or an output that is neither, is an error.
Result<std::string> encode_codec(const EncodeArgs& args) {
    WriteRequest w;
    w.format = args.format;
    w.codec = args.codec;
    if (args.codec_given) {
        if (args.codec.empty()) {
            return make_error(ErrorKind::invalid_argument,
                              "--codec is empty: name a chain (e.g. diff+huffman), lossless or jpeg");
        }
        if (auto st = check_codec_matches(args.output, w); !st) return st.error();
        return args.codec;
    }
    auto format = output_format(args.output, w);
    if (!format) return format.error();
    if (*format == kJpeg) return std::string("jpeg");
    if (*format == kItc || (args.output == "-" && args.format.empty())) return std::string("lossless");
    return make_error(ErrorKind::invalid_argument,
                      "encode writes the .itc container or JPEG (.jpg), not ." + *format +
                          "; use `imgtool convert` for other formats",
                      args.output);
}

int run_encode(EncodeArgs args, bool jpeg_options_given) {
    auto codec = encode_codec(args);
    if (!codec) return report(codec.error());
    args.codec = *codec;
    if (args.codec != "jpeg" && jpeg_options_given) {
        std::cerr << "imgtool: --quality, --subsampling, --optimize, --progressive, --rdo and "
                     "--restart need --codec jpeg (or a .jpg output)\n";
        return kExitUsage;
    }
    auto img = load_image(args.input);
    if (!img) return report(img.error());
    if (args.codec == "jpeg") return run_encode_jpeg(args, *img);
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
    print_encode_summary(args, *img, file.size(), enc->chain.to_string(), seconds, args.json);
    return kExitOk;
}

int run_decode(const DecodeArgs& args) {
    ReadRequest r;
    r.decoder = args.decoder;
    r.jpeg = args.jpeg.decode_options();
    auto img = load_image(args.input, r);
    if (!img) return report(img.error());
    WriteRequest w;
    w.format = args.format;
    if (Status st = save_image(args.output, img->view(), w); !st) return report(st.error());
    return kExitOk;
}

}  // namespace

Subcommand encode_command() {
    return {"encode", "Code an image losslessly into the imgtool container (.itc), or as JPEG",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<EncodeArgs>();
                sub.add_option("IN", args->input, "Input image: " + read_formats_help())
                    ->required();
                sub.add_option("OUT", args->output,
                               "Output: .itc container or .jpg ('-' for stdout: the container "
                               "unless --codec jpeg or --format jpeg)")
                    ->required();
                CLI::Option* codec_opt = sub.add_option("--codec", args->codec,
                               "Chain of stages joined with '+' (rle, rle-packbits, diff, "
                               "huffman, deflate) or 'lossless' for the best chain (an .itc "
                               "output), or 'jpeg' (the project's own baseline JPEG encoder, a "
                               "JFIF file); default: by OUT's extension (.itc: lossless)");
                sub.add_option("--format", args->format, "Output format for '-': itc or jpeg")
                    ->check(CLI::IsMember({"itc", "jpeg", "jpg"}));
                add_jpeg_encode_options(sub, args->jpeg);
                sub.add_flag("--json", args->json, "Print one JSON object");
                set_examples(sub, {"imgtool encode kodim01.png k1.itc",
                                   "imgtool encode kodim01.png k1.itc --codec diff+rle+huffman",
                                   "imgtool encode frame.png f.itc --codec rle-packbits --json",
                                   "imgtool encode kodim01.png k1.jpg --codec jpeg --quality 85",
                                   "imgtool encode kodim01.png k1.jpg --codec jpeg --subsampling "
                                   "444 --optimize --restart 8",
                                   "imgtool encode kodim01.png k1.jpg --codec jpeg --rdo",
                                   "imgtool encode kodim01.png k1.jpg --codec jpeg --progressive"});
                CLI::App* app = &sub;
                return [args, app, codec_opt] {
                    args->codec_given = codec_opt->count() > 0;
                    return run_encode(*args, jpeg_encode_options_given(*app));
                };
            }};
}

Subcommand decode_command() {
    return {"decode", "Decode an imgtool container (bit-exactly) or a JPEG file to an image file",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<DecodeArgs>();
                sub.add_option("IN", args->input,
                               "Container, sequence (frame 0), JPEG or any image: " +
                                   read_formats_help())
                    ->required();
                sub.add_option("OUT", args->output,
                               "Output image, format from the extension or --format: " +
                                   write_formats_help())
                    ->required();
                sub.add_option("--format", args->format, "Output format (needed for '-' unless PNM)");
                sub.add_option("--decoder", args->decoder,
                               "JPEG input: imgtool's own decoder or OpenImageIO's libjpeg")
                    ->check(CLI::IsMember({"own", "oiio"}))
                    ->capture_default_str();
                add_jpeg_decode_options(sub, args->jpeg);
                set_examples(sub, {"imgtool decode k1.itc k1.png",
                                   "imgtool decode photo.jpg photo.png",
                                   "imgtool decode photo.jpg photo.png --upsampling box"});
                return [args] { return run_decode(*args); };
            }};
}

}  // namespace imgtool::cli
