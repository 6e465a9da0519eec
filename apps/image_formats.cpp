// The CLI's format registry (see image_formats.hpp).
#include "apps/image_formats.hpp"

#include "apps/jpeg_options.hpp"
#include "codec/lossless/container.hpp"
#include "codec/lossless/sequence.hpp"
#include "color/core/file_io.hpp"
#include "quantize/paletted_png.hpp"

namespace imgtool::cli {

namespace {

std::string shown(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// A format word (--format, or an extension) in the registry's own names: "jpeg" and "itc",
// else the word as given (image_io maps png, ppm, exr, tif, ...).
std::string canonical(const std::string& word) {
    const std::string w = ascii_lower(word);
    if (w == "jpg" || w == "jpeg" || w == "jpe" || w == "jfif") return kJpeg;
    if (w == "itc") return kItc;
    return w;
}

bool starts_jpeg(std::span<const std::uint8_t> b) {
    return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

// The registry's own formats by content: "jpeg", "itc", "itc-sequence", or "" for image_io.
std::string sniff(std::span<const std::uint8_t> b) {
    if (starts_jpeg(b)) return kJpeg;
    if (codec::is_sequence(b)) return "itc-sequence";
    if (codec::is_container(b)) return kItc;
    return {};
}

Error with_path(Error e, const std::string& path) {
    if (e.path.empty()) e.path = shown(path);
    return e;
}

// The whole input and the format it is read as: --format, else the registry's own formats by
// content, else "" (image_io decides by content and extension).
struct Input {
    std::vector<std::uint8_t> bytes;
    std::string format;
};
Result<Input> open_input(const std::string& path, const ReadRequest& request) {
    auto bytes = read_file_bytes(path);
    if (!bytes) return bytes.error();
    const std::string forced = canonical(request.format);
    std::string format = forced.empty() ? sniff(*bytes) : forced;
    return Input{std::move(*bytes), std::move(format)};
}

}  // namespace

Result<Image> load_image(const std::string& path, const ReadRequest& request) {
    auto in = open_input(path, request);
    if (!in) return in.error();
    const std::vector<std::uint8_t>* bytes = &in->bytes;
    const std::string& format = in->format;
    if (format == kJpeg && request.decoder == "own") {
        auto img = codec::decode_jpeg(*bytes, request.jpeg);
        if (!img) return with_path(img.error(), path);
        return img;
    }
    if (format == kItc || format == "itc-sequence") {
        if (codec::is_sequence(*bytes)) {
            auto info = codec::read_sequence_info(*bytes, request.limits);
            if (!info) return with_path(info.error(), path);
            if (request.frame < 0 || request.frame >= int(info->frames.size())) {
                return make_error(ErrorKind::invalid_argument,
                                  "frame " + std::to_string(request.frame) + " of a " +
                                      std::to_string(info->frames.size()) + "-frame sequence",
                                  shown(path));
            }
            auto img = codec::decode_sequence_frame(*bytes, *info, request.frame, request.limits);
            if (!img) return with_path(img.error(), path);
            return img;
        }
        auto img = codec::decode_container(*bytes, request.limits);
        if (!img) return with_path(img.error(), path);
        return img;
    }
    ReadOptions ro;
    ro.limits = request.limits;
    ro.format = format;
    return decode_image(*bytes, path, ro);
}

Result<ProbedFile> probe_file(const std::string& path, const ReadRequest& request) {
    auto in = open_input(path, request);
    if (!in) return in.error();
    const std::vector<std::uint8_t>* bytes = &in->bytes;
    const std::string& format = in->format;
    ProbedFile p;
    auto fill = [&](int w, int h, int ch, SampleType t, ColorSpace cs, int bits) {
        p.info.width = w;
        p.info.height = h;
        p.info.file_channels = p.info.channels = ch;
        for (int c = 0; c < ch; ++c) p.info.channel_names.emplace_back(channel_name(ch, c));
        p.info.type = t;
        p.info.file_sample_type = std::string(to_string(t));
        p.info.bits_per_sample = bits;
        p.info.color_space = cs;
        p.info.file_bytes = bytes->size();
    };
    if (format == kJpeg && request.decoder == "own") {
        auto img = codec::decode_jpeg(*bytes, request.jpeg);
        if (!img) return with_path(img.error(), path);
        fill(img->width(), img->height(), img->channels(), img->type(), img->color_space(), 8);
        p.format = p.info.format = kJpeg;
        return p;
    }
    if (format == kItc || format == "itc-sequence") {
        if (codec::is_sequence(*bytes)) {
            auto info = codec::read_sequence_info(*bytes, request.limits);
            if (!info) return with_path(info.error(), path);
            const auto& s = info->shape;
            fill(s.width, s.height, s.channels, s.type, info->color_space,
                 int(8 * sample_bytes(s.type)));
            p.frames = int(info->frames.size());
            p.format = p.info.format = "itc-sequence";
            return p;
        }
        auto info = codec::read_container_info(*bytes, request.limits);
        if (!info) return with_path(info.error(), path);
        const auto& s = info->shape;
        fill(s.width, s.height, s.channels, s.type, info->color_space,
             int(8 * sample_bytes(s.type)));
        p.format = p.info.format = kItc;
        return p;
    }
    ReadOptions ro;
    ro.limits = request.limits;
    ro.format = format;
    // stdin is read once, above: probe the bytes held.
    auto info = probe_image_data(*bytes, path, ro);
    if (!info) return info.error();
    p.info = *info;
    p.format = info->format;
    return p;
}

Result<std::string> output_format(const std::string& path, const WriteRequest& request) {
    if (!request.format.empty()) return canonical(request.format);
    if (path == "-") {
        return std::string(request.codec.empty() ? "pnm" : request.codec == kJpeg ? kJpeg : kItc);
    }
    const std::string ext = file_extension(path);
    if (ext.empty()) {
        return make_error(ErrorKind::invalid_argument,
                          "has no extension to choose the output format by; add one (" +
                              write_formats_help() + ") or pass --format",
                          path);
    }
    return canonical(ext);
}

Status check_codec_matches(const std::string& path, const WriteRequest& request) {
    if (request.codec.empty()) return {};
    auto format = output_format(path, request);
    if (!format) return format.error();
    const bool jpeg_codec = request.codec == kJpeg;
    if (jpeg_codec && *format != kJpeg) {
        return make_error(ErrorKind::invalid_argument,
                          "--codec jpeg writes a JPEG file, but the output format is " + *format +
                              " (name it .jpg, or pass --format jpeg)",
                          path);
    }
    if (!jpeg_codec && *format != kItc) {
        return make_error(ErrorKind::invalid_argument,
                          "--codec " + request.codec + " writes the .itc container, but the output "
                          "format is " + *format + " (name it .itc, or pass --format itc)",
                          path);
    }
    return {};
}

Status save_image(const std::string& path, ConstImageView image, const WriteRequest& request) {
    if (auto st = check_codec_matches(path, request); !st) return st;
    auto format = output_format(path, request);
    if (!format) return format.error();
    if (*format == kJpeg && request.encoder == "own") {
        return write_jpeg(path, image, request.jpeg);
    }
    if (*format == kItc) {
        auto enc = codec::encode_named(image, request.chain);
        if (!enc) return with_path(enc.error(), path);
        const codec::ImageShape shape{image.width(), image.height(), image.channels(),
                                      image.type()};
        const auto file = codec::write_container(shape, image.color_space(), *enc);
        return write_file_atomic(path, file);
    }
    WriteOptions wo = request.image;
    if (!request.format.empty() || path == "-") wo.format = *format;
    return write_image(path, image, wo);
}

Status save_indexed_image(const std::string& path, const quantize::IndexedImage& image,
                          const WriteRequest& request) {
    auto format = output_format(path, request);
    if (!format) return format.error();
    if (*format == "png") {
        auto bytes = quantize::encode_paletted_png(image);
        if (!bytes) return with_path(bytes.error(), path);
        return write_file_atomic(path, *bytes);
    }
    auto expanded = quantize::expand(image);
    if (!expanded) return with_path(expanded.error(), path);
    return save_image(path, expanded->view(), request);
}

std::string read_formats_help() {
    return "PNG (libpng), PNM/PPM/PGM/PBM, JPEG (imgtool's own decoder; --decoder oiio for "
           "libjpeg via OpenImageIO), .itc containers and frame sequences, and through "
           "OpenImageIO: TIFF, OpenEXR, BMP, HDR, Targa, WebP, GIF, ...; recognised by content, "
           "'-' reads stdin";
}

std::string write_formats_help() {
    return ".png, .ppm/.pgm, .jpg (imgtool's own encoder), .itc, and through OpenImageIO: .tif, "
           ".exr, .bmp, .hdr, .tga, .webp, ...; '-' writes stdout (PNM unless --format)";
}

}  // namespace imgtool::cli
