// imgtool convert IN OUT [--type T] [--channels L] [--from SPACE --to SPACE [--ocio-config F]]
// [--format F] [--decoder own|oiio] [--encoder own|oiio]: change file format (by extension or
// --format), sample type and channel layout, and optionally the colour space through
// OpenColorIO (config from --ocio-config, else $OCIO, else the shipped data/ocio/config.ocio;
// color/ocio.hpp). Float -> integer clamps to [0, 1] and rounds half up. Files are read and
// written through the CLI's format registry (apps/image_formats.hpp): JPEG by the project's own
// codec unless --decoder/--encoder oiio, .itc by the container. `convert IN... --out-dir DIR
// --ext E [--shard I/N]` converts several inputs (the batch form, apps/cli.hpp).
#include <chrono>
#include <iostream>
#include <memory>

#include "apps/cli.hpp"
#include "apps/image_formats.hpp"
#include "apps/jpeg_options.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/ocio.hpp"

namespace imgtool::cli {

namespace {

struct ConvertArgs {
    std::string input, output;
    std::string type, channels;
    int quality = 95;
    std::string compression;
    std::string codec;  // "" or "jpeg" (must agree with the output's format)
    std::string format, input_format, decoder = "own", encoder = "own";
    std::string from, to, ocio_config;  // colour conversion (both spaces or neither)
    bool json = false;
    BatchArgs batch;  // IN OUT, or IN... --out-dir DIR
};

// "srgb8" is the project's name for 8-bit sRGB; in the OCIO config the space is "srgb" (the
// sample type is the image's business).
std::string ocio_name(const std::string& name) { return name == "srgb8" ? "srgb" : name; }

// Applies the OCIO processor --from -> --to to `img` (made float RGB/RGBA first); the result is
// tagged with --to when imgtool knows the name.
Result<Image> convert_colors(const ConvertArgs& args, const Image& img) {
    auto cfg = color::OcioConfig::load_default(args.ocio_config);
    if (!cfg) return cfg.error();
    auto proc = cfg->processor(ocio_name(args.from), ocio_name(args.to));
    if (!proc) return proc.error();
    if (args.from == "srgb8" && img.type() != SampleType::uint8) {
        return make_error(ErrorKind::invalid_argument,
                          "--from srgb8 needs 8-bit samples; this image holds " +
                              std::string(to_string(img.type())) + " (use --from srgb)",
                          args.input);
    }
    const ColorSpace tag = img.color_space();
    const auto from_tag = parse_color_space(ocio_name(args.from));
    if (tag != ColorSpace::unknown && from_tag && *from_tag != tag) {
        warn(args.input + " is tagged " + std::string(to_string(tag)) + "; converting it as " +
             args.from + " (--from)");
    }
    const int channels = img.channels() < 3 ? img.channels() + 2 : img.channels();
    auto work = convert(img.view(), SampleType::float32, channels);
    if (!work) return work.error();
    if (Status st = proc->apply(work->view()); !st) return st.error();
    work->set_color_space(parse_color_space(ocio_name(args.to)).value_or(ColorSpace::unknown));
    return std::move(*work);
}

int channels_from_layout(const std::string& layout) {
    if (layout == "gray") return 1;
    if (layout == "gray-alpha") return 2;
    if (layout == "rgb") return 3;
    if (layout == "rgba") return 4;
    return 0;
}

// The write request of the options (the same for every output).
Result<WriteRequest> write_request(const ConvertArgs& args) {
    WriteRequest out;
    out.format = args.format;
    out.codec = args.codec;
    out.encoder = args.encoder;
    out.image.quality = args.quality;
    out.image.compression = args.compression;
    JpegCliOptions jpeg;
    jpeg.quality = args.quality;
    auto jopts = jpeg.encode_options();
    if (!jopts) return jopts.error();
    out.jpeg = *jopts;
    return out;
}

// One input to one output in `format` (checked against --codec already).
Result<nlohmann::json> convert_one(const ConvertArgs& args, const WriteRequest& out,
                                   const std::string& format) {
    const auto t0 = std::chrono::steady_clock::now();
    ReadRequest in;
    in.format = args.input_format;
    in.decoder = args.decoder;
    auto img = load_image(args.input, in);
    if (!img) return img.error();
    SampleType type = img->type();
    if (!args.to.empty()) {
        auto colored = convert_colors(args, *img);
        if (!colored) return colored.error();
        if (args.to == "srgb8") type = SampleType::uint8;
        img = std::move(*colored);
    }
    if (!args.type.empty()) type = *parse_sample_type(args.type);
    int channels = img->channels();
    if (!args.channels.empty()) channels = channels_from_layout(args.channels);

    Image converted;
    ConstImageView out_view = img->view();
    if (type != img->type() || channels != img->channels()) {
        auto c = convert(img->view(), type, channels);
        if (!c) return c.error();
        converted = std::move(*c);
        out_view = converted.view();
    }
    SampleType stored = out_view.type();
    if (format != kJpeg && format != kItc) {
        if (auto caps = format_capabilities(format); caps) {
            stored = storable_type(*caps, out_view.type());
            if (stored != out_view.type()) {
                warn(caps->name + " stores no " + std::string(to_string(out_view.type())) +
                     " samples; writing " + std::string(to_string(stored)) +
                     (out_view.type() == SampleType::float32 ? " (clamped to [0, 1])" : ""));
            }
        }
    }
    if (auto st = save_image(args.output, out_view, out); !st) return st.error();
    return nlohmann::json{{"input", args.input},
                          {"output", args.output},
                          {"format", format},
                          {"width", out_view.width()},
                          {"height", out_view.height()},
                          {"channels", out_view.channels()},
                          {"sample_type", std::string(to_string(stored))},
                          {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
}

int run_convert(const ConvertArgs& args) {
    // Batch outputs: DIR/<stem>.<--ext>, the extension defaulting to --format's name.
    BatchPlan plan;
    if (int rc = plan_batch("convert", args.batch, args.format, plan); rc != kExitOk) return rc;
    auto out = write_request(args);
    if (!out) return report(out.error());
    // A contradiction between --codec and the output is found before any work is done; the
    // format is the same for every output of a batch (one extension).
    const std::string probe = plan.jobs.empty() ? "x." + (args.batch.ext.empty() ? args.format : args.batch.ext)
                                                : plan.jobs.front().output;
    if (auto st = check_codec_matches(probe, *out); !st) return report(st.error());
    auto format = output_format(probe, *out);
    if (!format) return report(format.error());
    return run_batch(
        "convert", plan, args.json,
        [&](const BatchJob& job) {
            ConvertArgs one = args;
            one.input = job.input;
            one.output = job.output;
            return convert_one(one, *out, *format);
        },
        [](const nlohmann::json&) {});  // the text form prints nothing
}

}  // namespace

Subcommand convert_command() {
    return {"convert", "Convert an image between file formats, sample types and channel layouts",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<ConvertArgs>();
                add_batch_options(sub, args->batch,
                                  "IN OUT: the input image (" + read_formats_help() +
                                      ") and the output image, format from the extension or --format (" +
                                      write_formats_help() + "); with --out-dir: the inputs IN...",
                                  "the outputs' extension, which chooses their format like OUT's "
                                  "would (default: --format's name; one of both is needed)");
                sub.add_flag("--json", args->json,
                             "Print one JSON object per output (with --out-dir: an array)");
                sub.add_option("--format", args->format,
                               "Output format, overriding the extension (png, jpeg, itc, pnm, "
                               "exr, tiff, ...); needed to write anything but PNM to '-'");
                sub.add_option("--input-format", args->input_format,
                               "Input format instead of recognising it by content");
                sub.add_option("--decoder", args->decoder,
                               "JPEG input: imgtool's own decoder, or OpenImageIO's libjpeg")
                    ->check(CLI::IsMember({"own", "oiio"}))
                    ->capture_default_str();
                sub.add_option("--encoder", args->encoder,
                               "JPEG output: imgtool's own encoder (baseline 4:2:0), or "
                               "OpenImageIO's libjpeg")
                    ->check(CLI::IsMember({"own", "oiio"}))
                    ->capture_default_str();
                sub.add_option("--type", args->type, "Sample type of the output")
                    ->check(CLI::IsMember({"uint8", "uint16", "float"}));
                sub.add_option("--channels", args->channels,
                               "Channel layout of the output (RGB -> gray is BT.601 luma; "
                               "dropping alpha discards it)")
                    ->check(CLI::IsMember({"gray", "gray-alpha", "rgb", "rgba"}));
                sub.add_option("--quality", args->quality, "JPEG/WebP quality 1-100")
                    ->check(CLI::Range(1, 100))
                    ->capture_default_str();
                sub.add_option("--compression", args->compression,
                               "Compression of the writer (e.g. zip, piz for EXR; lzw for TIFF)");
                sub.add_option("--codec", args->codec,
                               "'jpeg': the output is a JPEG file (an error when its extension "
                               "or --format says otherwise)")
                    ->check(CLI::IsMember({"jpeg"}));
                auto* from = sub.add_option(
                    "--from", args->from,
                    "Colour space of the input (a name of the OCIO config: srgb, linear-srgb, "
                    "acescg, xyz, p3, rec2020, adobe-rgb, cie-rgb, cie-rgb-course; srgb8 = srgb "
                    "with 8-bit samples)");
                auto* to = sub.add_option("--to", args->to,
                                          "Colour space of the output, through OpenColorIO (the "
                                          "sample type stays the input's unless --type; srgb8 "
                                          "writes uint8)");
                auto* cfg = sub.add_option("--ocio-config", args->ocio_config,
                                           "OpenColorIO config (default: $OCIO, else the shipped "
                                           "data/ocio/config.ocio)");
                from->needs(to);
                to->needs(from);
                cfg->needs(to);
                set_examples(sub, {"imgtool convert kodim01.png kodim01.exr --type float",
                                   "imgtool convert render.exr render.png --type uint8",
                                   "imgtool convert photo.png gray.pgm --channels gray",
                                   "imgtool convert photo.png - | imgtool info -",
                                   "cat photo.png | imgtool convert - out.exr --type float",
                                   "imgtool convert photo.png - --format png > copy.png",
                                   "imgtool convert k1.itc k1.tif",
                                   "imgtool convert photo.png photo.jpg --codec jpeg --quality 80",
                                   "imgtool convert kodim01.png k1-acescg.exr --from srgb --to "
                                   "acescg --type float",
                                   "imgtool convert k1-acescg.exr k1.png --from acescg --to srgb8",
                                   "OCIO=/path/studio.ocio imgtool convert a.exr b.exr --from "
                                   "ACEScg --to 'Linear Rec.709 (sRGB)'",
                                   "imgtool convert data/images --out-dir out/exr --ext exr --type float",
                                   "imgtool convert a.png b.png c.png --out-dir out --format jpeg "
                                   "--quality 80 --shard 1/2 --json"});
                return [args] { return run_convert(*args); };
            }};
}

}  // namespace imgtool::cli
