// Image file I/O: the choice of format, the checks every writer shares, atomic verified writes;
// PNG and PNM coded here (png_io.cpp, pnm_io.cpp), everything else through the OpenImageIO
// module (oiio_backend.cpp, loaded by oiio_loader.cpp on first use).
#include "color/core/image_io.hpp"

#include "color/core/detail/oiio_backend.hpp"
#include "color/core/detail/png_io.hpp"
#include "color/core/detail/pnm_io.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_convert.hpp"

namespace imgtool {

namespace {

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// "png" or "pnm" when the token (an extension or format name) names a format coded here.
std::string native_format(const std::string& token) {
    const std::string t = ascii_lower(token);
    if (t == "png") return "png";
    if (t == "pnm" || t == "ppm" || t == "pgm" || t == "pbm") return "pnm";
    return {};
}

// The extension of a path or a bare format word, lower case, without the dot.
std::string token_of(const std::string& path_or_format) {
    if (path_or_format.find_first_of("./") == std::string::npos) return ascii_lower(path_or_format);
    return file_extension(path_or_format);
}

// The native format the content starts with, or "".
std::string sniff(std::span<const std::uint8_t> bytes) {
    if (detail::looks_like_png(bytes)) return "png";
    if (detail::looks_like_pnm(bytes)) return "pnm";
    return {};
}

Result<const detail::OiioBackend*> backend_for(const std::string& name) {
    auto b = detail::oiio_backend();
    if (!b) {
        Error e = b.error();
        e.message = "this format needs OpenImageIO: " + e.message;
        if (e.path.empty()) e.path = name;
        return e;
    }
    return b;
}

FormatCapabilities native_capabilities(const std::string& format, const std::string& token) {
    FormatCapabilities caps;
    caps.name = format;
    caps.extension = token;
    caps.uint8 = caps.uint16 = true;
    caps.float32 = false;
    caps.gray = true;
    caps.alpha = format == "png";
    return caps;
}

// The checks and the sample-type conversion every writer shares: an image the format can
// store, in a type it stores.
Result<ConstImageView> prepare(ConstImageView image, const FormatCapabilities& caps,
                               const std::string& name, Image& converted) {
    if (image.empty()) {
        return make_error(ErrorKind::invalid_argument, "cannot write an empty image", name);
    }
    const int ch = image.channels();
    if (has_alpha(ch) && !caps.alpha) {
        return make_error(ErrorKind::invalid_argument,
                          caps.name + " cannot store alpha; drop it first (--channels rgb or "
                                      "gray)",
                          name);
    }
    if (caps.rgb_only && ch != 3) {
        return make_error(ErrorKind::invalid_argument,
                          caps.name + " stores exactly 3 channels (RGB), not " +
                              std::to_string(ch),
                          name);
    }
    // Convert to a type the format stores, with imgtool's documented rounding.
    const SampleType stored = storable_type(caps, image.type());
    if (stored == image.type()) return image;
    auto c = convert_type(image, stored, ImageLimits{UINT64_MAX});
    if (!c) return c.error();
    converted = std::move(*c);
    return ConstImageView(converted.view());
}

// Encodes a native format into memory.
Result<std::vector<std::uint8_t>> encode_native(ConstImageView image, const std::string& format,
                                                const std::string& name,
                                                const WriteOptions& options) {
    if (format == "png") return detail::png_encode(image, name, options);
    return detail::pnm_encode(image, name);
}

// Writes through the OIIO module into `temp`, then decodes the file again: OIIO's writers do
// not all report failed writes (its PNG writer ignored a full disk), so a file counts only when
// it reads back with the size and channels written.
Status encode_oiio_verified(ConstImageView image, const FormatCapabilities& caps,
                            const std::string& name, TempFile& temp,
                            const WriteOptions& options) {
    auto backend = backend_for(name);
    if (!backend) return backend.error();
    if (auto st = (*backend)->encode_to_file(image, caps, name, temp.path(), options); !st) {
        return st;
    }
    auto bytes = read_file_bytes(temp.path());
    if (!bytes) return bytes.error();
    ReadOptions ro;
    ro.format = caps.extension;
    ro.limits.max_pixels = UINT64_MAX;
    auto back = (*backend)->decode(*bytes, temp.path(), ro);
    if (!back || back->width() != image.width() || back->height() != image.height() ||
        back->channels() != image.channels()) {
        return make_error(ErrorKind::write_failed,
                          "the " + caps.name + " file written does not read back (" +
                              (back ? std::string("other size") : back.error().message) +
                              "; disk full or a file size limit?); the existing file, if any, "
                              "is unchanged",
                          name);
    }
    return {};
}

}  // namespace

bool is_native_format(const std::string& format_name) {
    return !native_format(format_name).empty();
}

Result<FormatCapabilities> format_capabilities(const std::string& path_or_format) {
    const std::string token = token_of(path_or_format == "-" ? "pnm" : path_or_format);
    if (std::string native = native_format(token); !native.empty()) {
        return native_capabilities(native, token);
    }
    if (token.empty()) {
        return make_error(ErrorKind::unsupported_format,
                          "has no extension to choose an image writer by", path_or_format);
    }
    auto backend = backend_for(path_or_format);
    if (!backend) return backend.error();
    return (*backend)->format_capabilities(path_or_format);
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

Result<ImageInfo> probe_image_data(std::span<const std::uint8_t> bytes, const std::string& path,
                                   const ReadOptions& options) {
    const std::string shown = display_name(path);
    if (bytes.empty()) return make_error(ErrorKind::corrupt_data, "file is empty", shown);
    const std::string native = sniff(bytes);
    if (native == "png") return detail::png_probe(bytes, shown, options.limits);
    if (native == "pnm") return detail::pnm_probe(bytes, shown, options.limits);
    auto backend = backend_for(shown);
    if (!backend) return backend.error();
    return (*backend)->probe(bytes, path, options);
}

Result<ImageInfo> probe_image(const std::string& path, const ReadOptions& options) {
    auto bytes = read_file_bytes(path);
    if (!bytes) return bytes.error();
    return probe_image_data(*bytes, path, options);
}

Result<Image> decode_image(std::span<const std::uint8_t> bytes, const std::string& path,
                           const ReadOptions& options) {
    const std::string shown = display_name(path);
    if (bytes.empty()) return make_error(ErrorKind::corrupt_data, "file is empty", shown);
    // PNG and PNM are recognised by their signatures whatever the name says.
    const std::string native = sniff(bytes);
    if (native == "png") return detail::png_decode(bytes, shown, options.limits);
    if (native == "pnm") return detail::pnm_decode(bytes, shown, options.limits);
    auto backend = backend_for(shown);
    if (!backend) return backend.error();
    return (*backend)->decode(bytes, path, options);
}

Result<Image> read_image(const std::string& path, const ReadOptions& options) {
    auto bytes = read_file_bytes(path);
    if (!bytes) return bytes.error();
    return decode_image(*bytes, path, options);
}

Result<std::vector<std::uint8_t>> encode_image(ConstImageView image, const std::string& name,
                                               const WriteOptions& options) {
    auto caps = format_capabilities(options.format.empty() ? (name == "-" ? "pnm" : name)
                                                           : options.format);
    if (!caps) return Error{caps.error().kind, caps.error().message, name, std::nullopt};
    Image converted;
    auto src = prepare(image, *caps, name, converted);
    if (!src) return src.error();
    if (is_native_format(caps->name)) return encode_native(*src, caps->name, name, options);
    auto temp = TempFile::create_in_tmpdir("." + caps->extension);
    if (!temp) return temp.error();
    if (auto st = encode_oiio_verified(*src, *caps, name, *temp, options); !st) return st.error();
    return read_file_bytes(temp->path());
}

Status write_image(const std::string& path, ConstImageView image, const WriteOptions& options) {
    auto caps = format_capabilities(options.format.empty() ? path : options.format);
    if (!caps) return Error{caps.error().kind, caps.error().message, path, std::nullopt};
    const bool native = is_native_format(caps->name);
    if (native && caps->name == "pnm" && path != "-") {
        // PNM goes from the image's rows to the file, without a second raster in memory.
        Image converted;
        auto src = prepare(image, *caps, path, converted);
        if (!src) return src.error();
        auto temp = TempFile::create_beside(path, "");
        if (!temp) return temp.error();
        if (auto st = detail::pnm_write(*src, path, *temp); !st) {
            Error e = st.error();
            e.path = path;
            return e;
        }
        return temp->commit(path, AtomicWriteOptions{options.fsync});
    }
    if (path == "-" || native) {
        auto bytes = encode_image(image, path, options);
        if (!bytes) return bytes.error();
        return write_file_atomic(path, *bytes, AtomicWriteOptions{options.fsync});
    }
    Image converted;
    auto src = prepare(image, *caps, path, converted);
    if (!src) return src.error();
    // The temporary keeps the extension: some writers decide details by it.
    auto temp = TempFile::create_beside(path, "." + caps->extension);
    if (!temp) return temp.error();
    if (auto st = encode_oiio_verified(*src, *caps, path, *temp, options); !st) return st;
    return temp->commit(path, AtomicWriteOptions{options.fsync});
}

Status write_layered_exr(const std::string& path, const LayeredImage& image) {
    const std::size_t nc = image.channel_names.size();
    if (image.width <= 0 || image.height <= 0 || nc == 0 ||
        image.samples.size() != std::size_t(image.width) * image.height * nc) {
        return make_error(ErrorKind::invalid_argument,
                          "layered image: samples do not match width x height x channels", path);
    }
    if (token_of(path) != "exr") {
        return make_error(ErrorKind::invalid_argument,
                          "images with more than 4 channels are written as OpenEXR (.exr)", path);
    }
    auto backend = backend_for(path);
    if (!backend) return backend.error();
    auto temp = TempFile::create_beside(path, ".exr");
    if (!temp) return temp.error();
    if (auto st = (*backend)->write_layers(image, path, temp->path()); !st) return st;
    auto bytes = read_file_bytes(temp->path());
    if (!bytes) return bytes.error();
    ReadOptions ro;
    ro.limits.max_pixels = UINT64_MAX;
    auto back = (*backend)->probe(*bytes, temp->path(), ro);
    auto pixels = back ? (*backend)->decode(*bytes, temp->path(), ro) : Result<Image>(back.error());
    if (!back || !pixels || back->file_channels != int(nc) || back->width != image.width ||
        back->height != image.height) {
        return make_error(ErrorKind::write_failed,
                          "the OpenEXR file written does not read back (disk full or a file size "
                          "limit?); the existing file, if any, is unchanged",
                          path);
    }
    return temp->commit(path, AtomicWriteOptions{});
}

}  // namespace imgtool
