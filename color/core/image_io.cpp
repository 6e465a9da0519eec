// File I/O of images through OpenImageIO, always via memory: bytes are read with typed errors
// (color/core/file_io.hpp), decoded with an OIIO memory proxy; writes encode to memory and replace
// the destination atomically. Header limits are checked before any pixel buffer is allocated.
#include "color/core/image_io.hpp"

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

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// The name OIIO picks a plugin by: the extension of a path ("png", "exr"), the format itself
// when given, "pnm" for stdin/stdout. Empty when the path has no extension.
// (OIIO 2.4's ImageInput::create("x.png") looks for a file of that name, so bare names are used.)
std::string oiio_name_for(const std::string& path, const std::string& format) {
    if (!format.empty()) return lower(format);
    if (path == "-") return "pnm";
    std::string ext = lower(std::filesystem::path(path).extension().string());
    return ext.empty() ? std::string() : ext.substr(1);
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

}  // namespace

Result<FormatCapabilities> format_capabilities(const std::string& path_or_format) {
    // A bare word is an extension or a format name ("jpg", "openexr"); otherwise a path.
    const bool bare = path_or_format.find_first_of("./") == std::string::npos;
    std::string token = bare ? lower(path_or_format) : oiio_name_for(path_or_format, "");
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
    // PNM is 8-bit only here: OIIO 2.4.7 writes 16-bit PNM samples wrongly (P5 with maxval
    // 65535, 0x0102 0xfffe becomes bytes ff 01 1e 3f) and reads them off by one (0xfffe ->
    // 0xfffd), so imgtool converts to 8 bits with its own rounding rather than corrupt data.
    struct Types {
        const char* name;
        bool uint8, uint16, float32;
    };
    static constexpr Types kTypes[] = {
        {"png", true, true, false},     {"tiff", true, true, true}, {"openexr", false, false, true},
        {"pnm", true, false, false},    {"hdr", false, false, true}, {"sgi", true, true, false},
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

SampleType storable_type(const FormatCapabilities& caps, SampleType type) {
    auto ok = [&](SampleType t) {
        return (t == SampleType::uint8 && caps.uint8) || (t == SampleType::uint16 && caps.uint16) ||
               (t == SampleType::float32 && caps.float32);
    };
    if (ok(type)) return type;
    // Prefer the deepest supported type that is not deeper than asked, then anything supported.
    for (SampleType t : {SampleType::float32, SampleType::uint16, SampleType::uint8}) {
        if (sample_bytes(t) <= sample_bytes(type) && ok(t)) return t;
    }
    for (SampleType t : {SampleType::uint8, SampleType::uint16, SampleType::float32}) {
        if (ok(t)) return t;
    }
    return type;
}

Result<ImageInfo> probe_image(const std::string& path, const ReadOptions& options) {
    auto bytes = read_file_bytes(path);
    if (!bytes) return bytes.error();
    OIIO::Filesystem::IOMemReader proxy(bytes->data(), bytes->size());
    auto opened = open_input(proxy, *bytes, path, options);
    if (!opened) return opened.error();
    ImageInfo info = info_from_spec(*opened->in, opened->spec);
    info.file_bytes = bytes->size();
    info.subimages = 1;
    while (opened->in->seek_subimage(info.subimages, 0)) ++info.subimages;
    opened->in->geterror();
    return info;
}

Result<Image> decode_image(std::span<const std::uint8_t> bytes, const std::string& path,
                           const ReadOptions& options) {
    const std::string shown = display_name(path);
    OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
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

Result<Image> read_image(const std::string& path, const ReadOptions& options) {
    auto bytes = read_file_bytes(path);
    if (!bytes) return bytes.error();
    return decode_image(*bytes, path, options);
}

namespace {

// Checks that the format can store the image and writes it with OIIO's writer into `file`,
// a temporary file the caller owns. (OIIO 2.4's in-memory IOVecOutput corrupts TIFF files,
// whose writer seeks back, so every encode goes through a real file.)
Status encode_to_file(ConstImageView image, const std::string& name, const std::string& file,
                      const WriteOptions& options) {
    const std::string target = options.format.empty() ? name : options.format;
    auto caps = format_capabilities(target == "-" ? "pnm" : target);
    if (!caps) {
        Error e = caps.error();
        e.path = name;
        return e;
    }
    if (image.empty()) {
        return make_error(ErrorKind::invalid_argument, "cannot write an empty image", name);
    }
    const int ch = image.channels();
    if (has_alpha(ch) && !caps->alpha) {
        return make_error(ErrorKind::invalid_argument,
                          caps->name + " cannot store alpha; drop it first (--channels rgb or "
                                       "gray)",
                          name);
    }
    if (caps->rgb_only && ch != 3) {
        return make_error(ErrorKind::invalid_argument,
                          caps->name + " stores exactly 3 channels (RGB), not " +
                              std::to_string(ch),
                          name);
    }
    // Convert to a type the format stores, with imgtool's documented rounding (not OIIO's).
    const SampleType stored = storable_type(*caps, image.type());
    Image converted;
    ConstImageView src = image;
    if (stored != image.type()) {
        auto c = convert_type(image, stored, ImageLimits{UINT64_MAX});
        if (!c) return c.error();
        converted = std::move(*c);
        src = converted.view();
    }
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

    auto out = OIIO::ImageOutput::create("x." + caps->extension);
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
                          "cannot encode " + caps->name + ": " + trim_oiio_error(err) +
                              " (the existing file, if any, is unchanged)",
                          name);
    }
    return {};
}

}  // namespace

Result<std::vector<std::uint8_t>> encode_image(ConstImageView image, const std::string& name,
                                               const WriteOptions& options) {
    auto caps = format_capabilities(options.format.empty() ? (name == "-" ? "pnm" : name)
                                                           : options.format);
    if (!caps) return Error{caps.error().kind, caps.error().message, name, std::nullopt};
    auto temp = TempFile::create_in_tmpdir("." + caps->extension);
    if (!temp) return temp.error();
    if (auto st = encode_to_file(image, name, temp->path(), options); !st) return st.error();
    return read_file_bytes(temp->path());
}

Status write_image(const std::string& path, ConstImageView image, const WriteOptions& options) {
    if (path == "-") {
        auto bytes = encode_image(image, path, options);
        if (!bytes) return bytes.error();
        return write_file_atomic(path, *bytes);
    }
    auto caps = format_capabilities(options.format.empty() ? path : options.format);
    if (!caps) return Error{caps.error().kind, caps.error().message, path, std::nullopt};
    // The temporary keeps the extension: some writers (PNM) decide details by it.
    auto temp = TempFile::create_beside(path, "." + caps->extension);
    if (!temp) return temp.error();
    if (auto st = encode_to_file(image, path, temp->path(), options); !st) return st;
    return temp->commit(path, AtomicWriteOptions{options.fsync});
}

}  // namespace imgtool
