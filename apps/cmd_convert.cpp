// imgtool convert IN OUT [--type T] [--channels L]: change file format (by extension), sample
// type and channel layout. Float -> integer clamps to [0, 1] and rounds half up. With
// --codec jpeg, .jpg files are read and written by the project's own JPEG codec instead of
// OpenImageIO (libjpeg-turbo).
#include <iostream>
#include <memory>

#include "apps/cli.hpp"
#include "apps/jpeg_options.hpp"
#include "color/image_convert.hpp"
#include "color/image_io.hpp"

namespace imgtool::cli {

namespace {

struct ConvertArgs {
    std::string input, output;
    std::string type, channels;
    int quality = 95;
    std::string compression;
    std::string codec;  // "" = OpenImageIO for every format; "jpeg" = own codec for .jpg
};

int channels_from_layout(const std::string& layout) {
    if (layout == "gray") return 1;
    if (layout == "gray-alpha") return 2;
    if (layout == "rgb") return 3;
    if (layout == "rgba") return 4;
    return 0;
}

int run_convert(const ConvertArgs& args) {
    const bool own_jpeg = args.codec == "jpeg";
    auto img = own_jpeg && has_jpeg_extension(args.input) ? read_jpeg(args.input, {})
                                                          : read_image(args.input);
    if (!img) return report(img.error());
    SampleType type = img->type();
    if (!args.type.empty()) type = *parse_sample_type(args.type);
    int channels = img->channels();
    if (!args.channels.empty()) channels = channels_from_layout(args.channels);

    Image converted;
    ConstImageView out_view = img->view();
    if (type != img->type() || channels != img->channels()) {
        auto c = convert(img->view(), type, channels);
        if (!c) return report(c.error());
        converted = std::move(*c);
        out_view = converted.view();
    }
    if (own_jpeg && has_jpeg_extension(args.output)) {
        JpegCliOptions jpeg;
        jpeg.quality = args.quality;
        if (auto st = write_jpeg(args.output, out_view, jpeg.encode_options()); !st) {
            return report(st.error());
        }
        return kExitOk;
    }
    WriteOptions options;
    options.quality = args.quality;
    options.compression = args.compression;
    if (auto caps = format_capabilities(args.output); caps) {
        SampleType stored = storable_type(*caps, out_view.type());
        if (stored != out_view.type()) {
            warn(caps->name + " stores no " + std::string(to_string(out_view.type())) +
                 " samples; writing " + std::string(to_string(stored)) +
                 (out_view.type() == SampleType::float32 ? " (clamped to [0, 1])" : ""));
        }
    }
    if (auto st = write_image(args.output, out_view, options); !st) return report(st.error());
    return kExitOk;
}

}  // namespace

Subcommand convert_command() {
    return {"convert", "Convert an image between file formats, sample types and channel layouts",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<ConvertArgs>();
                sub.add_option("IN", args->input, "Input image ('-' reads PNM from stdin)")
                    ->required();
                sub.add_option("OUT", args->output,
                               "Output image, format from the extension ('-' writes PNM to "
                               "stdout)")
                    ->required();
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
                               "'jpeg': read and write .jpg files with imgtool's own JPEG codec "
                               "(baseline, 4:2:0) instead of OpenImageIO")
                    ->check(CLI::IsMember({"jpeg"}));
                set_examples(sub, {"imgtool convert kodim01.png kodim01.exr --type float",
                                   "imgtool convert render.exr render.png --type uint8",
                                   "imgtool convert photo.png gray.pgm --channels gray",
                                   "imgtool convert photo.png - | imgtool info -",
                                   "imgtool convert photo.png photo.jpg --codec jpeg --quality 80"});
                return [args] { return run_convert(*args); };
            }};
}

}  // namespace imgtool::cli
