// The OpenImageIO module (imgtool_oiio.so): every format imgtool does not code itself, behind
// the function table of detail/oiio_backend.hpp. Files are decoded from memory with an OIIO
// memory proxy; header limits are checked before any pixel buffer is allocated. Only
// image_io.cpp calls these functions (through oiio_loader.cpp's dlopen).
#include "color/core/detail/oiio_backend.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "color/core/detail/exr_header_guard.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_convert.hpp"

namespace imgtool {

namespace {

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// The name OIIO picks a plugin by: the extension of a path ("png", "exr"), the format itself
// when given. Empty when the path has no extension, and for stdin: the readers with a
// signature are then tried on the content.
// (OIIO 2.4's ImageInput::create("x.png") looks for a file of that name, so bare names are used.)
std::string oiio_name_for(const std::string& path, const std::string& format) {
    if (!format.empty()) return ascii_lower(format);
    if (path == "-") return {};
    return file_extension(path);
}

// Readers tried, in this order, on a file whose extension names no reader: those whose files
// start with a signature. Formats without one (Targa, raw camera files) are never guessed.
constexpr const char* kProbeFormats[] = {"png", "jpeg", "tiff", "openexr", "pnm", "bmp", "hdr",
                                         "gif", "webp", "psd", "sgi", "dpx", "cineon", "fits",
                                         "ico", "iff", "softimage", "dds", "jpeg2000", "heif"};

OIIO::TypeDesc to_oiio(SampleType t) {
    switch (t) {
        case SampleType::uint8: return OIIO::TypeDesc::UINT8;
        case SampleType::uint16: return OIIO::TypeDesc::UINT16;
        case SampleType::float32: return OIIO::TypeDesc::FLOAT;
    }
    return OIIO::TypeDesc::UNKNOWN;
}

// 8-bit types stay 8-bit, 16-bit integer types 16-bit, everything else (half, float, double,
// 32-bit integers) becomes float.
SampleType from_oiio(OIIO::TypeDesc t) {
    if (t.basetype == OIIO::TypeDesc::UINT8 || t.basetype == OIIO::TypeDesc::INT8)
        return SampleType::uint8;
    if (t.basetype == OIIO::TypeDesc::UINT16 || t.basetype == OIIO::TypeDesc::INT16)
        return SampleType::uint16;
    return SampleType::float32;
}

// The channels read_image takes from a file with n channels: all when n ≤ 4, else the leading
// R,G,B(,A) when they are named so. Returns 0 when no such choice exists.
int channels_to_read(const OIIO::ImageSpec& spec) {
    if (spec.nchannels <= kMaxChannels) return spec.nchannels;
    auto named = [&](int c, const char* n) {
        return c < int(spec.channelnames.size()) && spec.channelnames[c] == n;
    };
    if (named(0, "R") && named(1, "G") && named(2, "B")) return named(3, "A") ? 4 : 3;
    return 0;
}

std::string trim_oiio_error(std::string msg) {
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    return msg.empty() ? "the reader gave no detail (truncated or corrupt data?)" : msg;
}

// imgtool's own tag when the file carries it (written by write_image as metadata), else what
// OIIO infers (e.g. "Linear" for every OpenEXR file, whatever its samples hold).
constexpr const char* kTagAttribute = "imgtool:ColorSpace";
ColorSpace color_space_of(const OIIO::ImageSpec& spec) {
    if (auto own = parse_color_space(spec.get_string_attribute(kTagAttribute))) return *own;
    return color_space_from_oiio(spec.get_string_attribute("oiio:ColorSpace"));
}

struct OpenedInput {
    std::unique_ptr<OIIO::ImageInput> in;
    OIIO::ImageSpec spec;
};

Result<OpenedInput> open_input(OIIO::Filesystem::IOProxy& proxy,
                               std::span<const std::uint8_t> bytes, const std::string& path,
                               const ReadOptions& options) {
    const std::string shown = display_name(path);
    if (bytes.empty()) return make_error(ErrorKind::corrupt_data, "file is empty", shown);
    if (Status st = check_exr_header_sizes(bytes, shown); !st) return st.error();
    const std::string name = oiio_name_for(path, options.format);
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // keep straight alpha as stored
    auto create = [](const std::string& format) {
        auto in = OIIO::ImageInput::create(OIIO::string_view(format), false,
                                           static_cast<const OIIO::ImageSpec*>(nullptr),
                                           static_cast<OIIO::Filesystem::IOProxy*>(nullptr));
        OIIO::geterror();  // a failed lookup is not an error of this file
        return in;
    };
    std::unique_ptr<OIIO::ImageInput> in = name.empty() ? nullptr : create(name);
    OIIO::ImageSpec header;
    if (in) {
        in->set_ioproxy(&proxy);
        if (!in->open(shown, header, config)) {
            return make_error(ErrorKind::corrupt_data,
                              std::string("not a valid ") + in->format_name() + " file: " +
                                  trim_oiio_error(in->geterror()),
                              shown);
        }
    } else {
        // No reader for the extension: try the readers whose files carry a signature.
        for (const char* format : kProbeFormats) {
            auto candidate = create(format);
            if (!candidate) continue;
            proxy.seek(0);
            candidate->set_ioproxy(&proxy);
            if (candidate->open(shown, header, config)) {
                in = std::move(candidate);
                break;
            }
            candidate->geterror();
        }
        if (!in) {
            return make_error(ErrorKind::unsupported_format,
                              name.empty() ? "has no extension and its content is no image "
                                             "format OpenImageIO reads"
                                           : "extension ." + name +
                                                 " names no image format OpenImageIO reads, nor "
                                                 "does its content",
                              shown);
        }
    }
    OIIO::ImageSpec spec = in->spec();
    if (spec.deep) {
        return make_error(ErrorKind::unsupported_format, "deep images are not supported", shown);
    }
    if (spec.depth > 1) {
        return make_error(ErrorKind::unsupported_format, "volume images are not supported",
                          shown);
    }
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
        return make_error(ErrorKind::corrupt_data,
                          "header declares an empty image " + std::to_string(spec.width) + "x" +
                              std::to_string(spec.height) + "x" + std::to_string(spec.nchannels),
                          shown);
    }
    return OpenedInput{std::move(in), std::move(spec)};
}

ImageInfo info_from_spec(const OIIO::ImageInput& in, const OIIO::ImageSpec& spec) {
    ImageInfo info;
    info.width = spec.width;
    info.height = spec.height;
    info.file_channels = spec.nchannels;
    info.channels = channels_to_read(spec);
    info.channel_names.assign(spec.channelnames.begin(), spec.channelnames.end());
    info.file_sample_type = spec.format.c_str();
    info.type = from_oiio(spec.format);
    info.bits_per_sample = spec.get_int_attribute("oiio:BitsPerSample", int(spec.format.size() * 8));
    info.color_space = color_space_of(spec);
    info.format = in.format_name();
    return info;
}

Result<FormatCapabilities> capabilities(const std::string& path_or_format) {
    // A bare word is an extension or a format name ("jpg", "openexr"); otherwise a path.
    const bool bare = path_or_format.find_first_of("./") == std::string::npos;
    std::string token = bare ? ascii_lower(path_or_format) : oiio_name_for(path_or_format, "");
    auto out = token.empty() ? nullptr : OIIO::ImageOutput::create("x." + token);
    OIIO::geterror();
    if (!out) {
        return make_error(ErrorKind::unsupported_format,
                          token.empty() ? "has no extension to choose an image writer by"
                                        : "no image writer for ." + token +
                                              " (try .png, .jpg, .tif, .exr, .ppm, .pgm, .bmp, "
                                              ".hdr, .tga)",
                          path_or_format);
    }
    FormatCapabilities caps;
    caps.name = out->format_name();
    caps.extension = token;
    caps.alpha = out->supports("alpha") != 0;
    // What each OIIO 2.4 writer stores without converting; unlisted writers get 8 bits.
    struct Types {
        const char* name;
        bool uint8, uint16, float32;
    };
    static constexpr Types kTypes[] = {
        {"png", true, true, false},     {"tiff", true, true, true}, {"openexr", false, false, true},
        {"pnm", true, true, false},     {"hdr", false, false, true}, {"sgi", true, true, false},
        {"dpx", true, true, false},     {"fits", true, true, true},
    };
    for (const Types& t : kTypes) {
        if (caps.name == t.name) {
            caps.uint8 = t.uint8;
            caps.uint16 = t.uint16;
            caps.float32 = t.float32;
        }
    }
    if (caps.name == "hdr") {
        caps.rgb_only = true;
        caps.gray = false;
    }
    return caps;
}

// Formats whose pixels are stored uncompressed when the header says so: their raster must fit
// in the file, which is checked before allocating (a hostile header cannot make imgtool
// allocate for pixels that are not there).
bool raster_must_fit(const OIIO::ImageSpec& spec, const std::string& format) {
    const std::string c = ascii_lower(spec.get_string_attribute("compression"));
    const bool uncompressed = c.empty() || c == "none";
    return uncompressed && (format == "bmp" || format == "targa" || format == "tiff" ||
                            format == "sgi" || format == "dpx" || format == "fits");
}

Result<ImageInfo> probe(std::span<const std::uint8_t> bytes, const std::string& path,
                        const ReadOptions& options) {
    OIIO::Filesystem::IOMemReader proxy(const_cast<std::uint8_t*>(bytes.data()), bytes.size());
    auto opened = open_input(proxy, bytes, path, options);
    if (!opened) return opened.error();
    ImageInfo info = info_from_spec(*opened->in, opened->spec);
    info.file_bytes = bytes.size();
    info.subimages = 1;
    while (opened->in->seek_subimage(info.subimages, 0)) ++info.subimages;
    opened->in->geterror();
    return info;
}

Result<Image> decode(std::span<const std::uint8_t> bytes, const std::string& path,
                     const ReadOptions& options) {
    const std::string shown = display_name(path);
    OIIO::Filesystem::IOMemReader proxy(const_cast<std::uint8_t*>(bytes.data()), bytes.size());
    auto opened = open_input(proxy, bytes, path, options);
    if (!opened) return opened.error();
    const OIIO::ImageSpec& spec = opened->spec;
    const int channels = channels_to_read(spec);
    if (channels == 0) {
        return make_error(ErrorKind::unsupported_format,
                          "has " + std::to_string(spec.nchannels) +
                              " channels and no leading R,G,B; imgtool images hold 1 to 4",
                          shown);
    }
    const SampleType type = from_oiio(spec.format);
    // Checked before allocation: a header may claim any size.
    auto size = checked_image_bytes(std::uint64_t(spec.width), std::uint64_t(spec.height),
                                    channels, type, options.limits);
    if (!size) {
        Error e = size.error();
        e.message = "header declares " + std::to_string(spec.width) + "x" +
                    std::to_string(spec.height) + " pixels in a " +
                    std::to_string(bytes.size()) + "-byte file: " + e.message;
        e.path = shown;
        return e;
    }
    const std::string format = opened->in->format_name();
    if (raster_must_fit(spec, format)) {
        const std::uint64_t raster = std::uint64_t(spec.width) * std::uint64_t(spec.height) *
                                     std::uint64_t(spec.nchannels) *
                                     std::uint64_t(spec.get_int_attribute(
                                         "oiio:BitsPerSample", int(spec.format.size() * 8))) / 8;
        if (raster > bytes.size()) {
            return make_error(ErrorKind::corrupt_data,
                              "header declares " + std::to_string(spec.width) + "x" +
                                  std::to_string(spec.height) + " uncompressed " + format +
                                  " pixels (" + std::to_string(raster) +
                                  " bytes) but the file holds " + std::to_string(bytes.size()) +
                                  " bytes (truncated?)",
                              shown);
        }
    }
    auto img = Image::create(spec.width, spec.height, channels, type, color_space_of(spec),
                             options.limits);
    if (!img) {
        Error e = img.error();
        e.path = shown;
        return e;
    }
    OIIO::ImageInput& in = *opened->in;
    bool ok = in.read_image(0, 0, 0, channels, to_oiio(type), img->data());
    // Readers such as libjpeg's report truncation as a warning and still "succeed"; any error
    // recorded on the reader means the pixels cannot be trusted.
    std::string err = in.geterror();
    if (!ok || !err.empty()) {
        return make_error(ErrorKind::corrupt_data,
                          std::string("cannot decode ") + in.format_name() + " data: " +
                              trim_oiio_error(err),
                          shown);
    }
    in.close();
    return img;
}

// Writes with OIIO's writer into `file`, a temporary file the caller owns and verifies. (OIIO
// 2.4's in-memory IOVecOutput corrupts TIFF files, whose writer seeks back, so every encode goes
// through a real file.) The caller has already converted the image to a type caps stores.
Status encode_to_file(ConstImageView src, const FormatCapabilities& caps, const std::string& name,
                      const std::string& file, const WriteOptions& options) {
    const int ch = src.channels();
    const SampleType stored = src.type();
    OIIO::ImageSpec spec(src.width(), src.height(), ch, to_oiio(stored));
    for (int c = 0; c < ch; ++c) spec.channelnames[c] = std::string(channel_name(ch, c));
    spec.alpha_channel = has_alpha(ch) ? ch - 1 : -1;
    if (auto cs = color_space_to_oiio(src.color_space()); !cs.empty()) {
        spec.attribute("oiio:ColorSpace", std::string(cs));
    }
    spec.attribute(kTagAttribute, std::string(to_string(src.color_space())));
    spec.attribute("oiio:UnassociatedAlpha", 1);
    if (stored != SampleType::float32) spec.attribute("oiio:BitsPerSample", int(8 * sample_bytes(stored)));
    spec.attribute("CompressionQuality", std::clamp(options.quality, 1, 100));
    if (!options.compression.empty()) spec.attribute("compression", options.compression);
    spec.attribute("Software", "imgtool");

    auto out = OIIO::ImageOutput::create("x." + caps.extension);
    if (!out) {
        return make_error(ErrorKind::unsupported_format,
                          "no writer: " + trim_oiio_error(OIIO::geterror()), name);
    }
    bool ok = out->open(file, spec) &&
              out->write_image(to_oiio(stored), src.row(0), OIIO::AutoStride,
                               src.stride_bytes()) &&
              out->close();
    // Only the return values count: OIIO 2.4's TIFF writer with libtiff 4.5 records a spurious
    // "failed TIFFWriteCustomDirectory() of the Exif data" on every successful write.
    std::string err = out->geterror();
    if (!ok) {
        return make_error(ErrorKind::write_failed,
                          "cannot encode " + caps.name + ": " + trim_oiio_error(err) +
                              " (the existing file, if any, is unchanged)",
                          name);
    }
    return {};
}

Status write_layers(const LayeredImage& image, const std::string& name, const std::string& file) {
    const int nc = int(image.channel_names.size());
    OIIO::ImageSpec spec(image.width, image.height, nc, OIIO::TypeDesc::FLOAT);
    spec.channelnames = image.channel_names;
    spec.channelformats.assign(nc, OIIO::TypeDesc::FLOAT);
    spec.alpha_channel = -1;
    spec.z_channel = -1;
    for (int c = 0; c < nc; ++c) {
        if (c < int(image.half.size()) && image.half[c]) spec.channelformats[c] = OIIO::TypeDesc::HALF;
        if (image.channel_names[c] == "Z") spec.z_channel = c;
        if (image.channel_names[c] == "A") spec.alpha_channel = c;
    }
    spec.attribute("compression", image.compression.empty() ? "zip" : image.compression);
    if (auto cs = color_space_to_oiio(image.color_space); !cs.empty()) {
        spec.attribute("oiio:ColorSpace", std::string(cs));
    }
    spec.attribute(kTagAttribute, std::string(to_string(image.color_space)));
    spec.attribute("Software", image.software.empty() ? "imgtool" : image.software);
    auto out = OIIO::ImageOutput::create("x.exr");
    if (!out) return make_error(ErrorKind::unsupported_format, "no OpenEXR writer", name);
    bool ok = out->open(file, spec) &&
              out->write_image(OIIO::TypeDesc::FLOAT, image.samples.data()) && out->close();
    if (!ok) {
        return make_error(ErrorKind::write_failed,
                          "cannot write EXR: " + trim_oiio_error(out->geterror()) +
                              " (the existing file, if any, is unchanged)",
                          name);
    }
    return {};
}

const detail::OiioBackend kBackend = [] {
    detail::OiioBackend b;
    b.format_capabilities = capabilities;
    b.probe = probe;
    b.decode = decode;
    b.encode_to_file = encode_to_file;
    b.write_layers = write_layers;
    return b;
}();

}  // namespace

}  // namespace imgtool

extern "C" __attribute__((visibility("default"))) const imgtool::detail::OiioBackend*
imgtool_oiio_backend_v1() {
    return &imgtool::kBackend;
}
