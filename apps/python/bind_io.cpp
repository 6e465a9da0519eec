// I/O: read(path), write(path, array, **format options), info(path) — through the CLI's format
// registry (apps/image_formats.hpp), so a file reads and writes as `imgtool convert` does it:
// JPEG by the project's own codec, .itc by the container, every write atomic and verified.
#include "apps/image_formats.hpp"
#include "apps/python/bindings.hpp"

namespace imgtool::python {

namespace {

py::array read(const std::string& path, int frame, const std::string& format,
               const std::string& decoder, const std::string& upsampling, int threads) {
    if (decoder != "own" && decoder != "oiio") invalid_argument("decoder must be 'own' or 'oiio'");
    if (upsampling != "fancy" && upsampling != "box")
        invalid_argument("upsampling must be 'fancy' or 'box'");
    cli::ReadRequest r;
    r.format = format;
    r.decoder = decoder;
    r.frame = frame;
    cli::JpegCliOptions j;
    j.upsampling = upsampling;
    j.threads = threads;
    r.jpeg = j.decode_options();
    Result<Image> img = [&] {
        py::gil_scoped_release nogil;
        return cli::load_image(path, r);
    }();
    return to_array(unwrap(std::move(img), path));
}

void write(const std::string& path, const py::array& array, const std::string& format,
           const std::string& color_space, int quality, const std::string& compression,
           const std::string& encoder, const std::string& chain, const std::string& subsampling,
           bool optimize, bool progressive) {
    py::array holder;
    ConstImageView view = image_view(array, holder, "array", tag_for(array, color_space));
    if (encoder != "own" && encoder != "oiio") invalid_argument("encoder must be 'own' or 'oiio'");
    // The write request of `imgtool convert` (apps/cmd_convert.cpp write_request), plus the
    // JPEG and container options of `imgtool encode`.
    cli::WriteRequest out;
    out.format = format;
    out.encoder = encoder;
    out.chain = chain;
    out.image.quality = quality;
    out.image.compression = compression;
    JpegArgs ja;
    ja.quality = quality;
    ja.subsampling = subsampling;
    ja.optimize = optimize;
    ja.progressive = progressive;
    out.jpeg = unwrap(ja.cli().encode_options());
    Status st = [&] {
        py::gil_scoped_release nogil;
        return cli::save_image(path, view, out);
    }();
    check(st, path);
}

// The fields of `imgtool info --json` (apps/cmd_info.cpp).
py::dict info(const std::string& path) {
    Result<cli::ProbedFile> probed = [&] {
        py::gil_scoped_release nogil;
        return cli::probe_file(path);
    }();
    const cli::ProbedFile p = unwrap(std::move(probed), path);
    const ImageInfo& i = p.info;
    py::dict d;
    d["path"] = path;
    d["frames"] = p.frames;
    d["width"] = i.width;
    d["height"] = i.height;
    d["channels"] = i.channels;
    d["file_channels"] = i.file_channels;
    d["channel_names"] = i.channel_names;
    d["layout"] = std::string(layout_name(i.channels));
    d["sample_type"] = std::string(to_string(i.type));
    d["file_sample_type"] = i.file_sample_type;
    d["bits_per_sample"] = i.bits_per_sample;
    d["color_space"] = std::string(to_string(i.color_space));
    d["format"] = i.format;
    d["file_bytes"] = i.file_bytes;
    d["subimages"] = i.subimages;
    return d;
}

}  // namespace

void register_io(py::module_& m) {
    m.def("read", &read, "path"_a, py::kw_only(), "frame"_a = 0, "format"_a = "",
          "decoder"_a = "own", "upsampling"_a = "fancy", "threads"_a = 1,
          R"doc(Read an image file into an H×W×C NumPy array (uint8, uint16 or float32).

Formats as `imgtool convert` reads them: PNG, PNM, JPEG (imgtool's own decoder, or
decoder='oiio'), .itc containers and sequences (frame=N), TIFF, OpenEXR, ... through
OpenImageIO; recognised by content, then extension (format= overrides).

    >>> img = imgtool.read('data/images/kodim01.png')
    >>> img.shape, img.dtype
    ((512, 768, 3), dtype('uint8'))

Raises NotFoundError, CorruptDataError (with .offset), UnsupportedFormatError, ...)doc");
    m.def("write", &write, "path"_a, "array"_a, py::kw_only(), "format"_a = "",
          "color_space"_a = "", "quality"_a = 95, "compression"_a = "", "encoder"_a = "own",
          "chain"_a = "lossless", "subsampling"_a = "420", "optimize"_a = false,
          "progressive"_a = false,
          R"doc(Write an array to an image file, atomically (a failed write replaces nothing).

The format comes from the extension (or format=): .png, .jpg (imgtool's JPEG encoder, quality=,
subsampling=, optimize=, progressive=), .itc (the lossless container, chain=), .exr (compression=),
.tif, .ppm, ... The colour-space tag written is color_space= ('srgb', 'linear-srgb', ...), by
default sRGB for integer samples and linear sRGB for float32.

    >>> imgtool.write('out/k1.jpg', img, quality=85)
    >>> imgtool.write('out/k1.exr', imgtool.convert(img, 'srgb8', 'linear-srgb')))doc");
    m.def("info", &info, "path"_a,
          R"doc(What a file's header says, as `imgtool info --json` prints it: width, height,
channels, sample_type, color_space, format, frames, file_bytes, ...

    >>> imgtool.info('data/images/kodim01.png')['width']
    768)doc");
}

}  // namespace imgtool::python
