// Codecs: encode / decode (the .itc container of `imgtool encode --codec CHAIN`, chains and
// presets of codec/lossless/chain.hpp), jpeg_encode / jpeg_decode (the project's own JPEG codec
// with the options of `imgtool encode --codec jpeg`), and sequence coding (`imgtool seq`).
#include "apps/image_formats.hpp"
#include "apps/python/bindings.hpp"
#include "codec/jpeg/jpeg_decoder.hpp"
#include "codec/jpeg/jpeg_encoder.hpp"
#include "codec/lossless/chain.hpp"
#include "codec/lossless/container.hpp"
#include "codec/lossless/sequence.hpp"

namespace imgtool::python {

namespace {

// `imgtool encode IN OUT.itc --codec CHAIN` (apps/cmd_codec.cpp encode_one): the container bytes.
Result<std::vector<std::uint8_t>> encode_container(ConstImageView view, const std::string& chain,
                                                   codec::ChainEncoding* stages) {
    auto enc = codec::encode_named(view, chain);
    if (!enc) return enc.error();
    const codec::ImageShape shape{view.width(), view.height(), view.channels(), view.type()};
    auto file = codec::write_container(shape, view.color_space(), *enc);
    if (stages) *stages = std::move(*enc);
    return file;
}

py::bytes encode(const py::array& array, const std::string& chain, const std::string& color_space) {
    py::array holder;
    ConstImageView view = image_view(array, holder, "array", tag_for(array, color_space));
    Result<std::vector<std::uint8_t>> r = [&] {
        py::gil_scoped_release nogil;
        return encode_container(view, chain, nullptr);
    }();
    return to_bytes(unwrap(std::move(r)));
}

py::dict encode_stats(const py::array& array, const std::string& chain, const std::string& color_space) {
    py::array holder;
    ConstImageView view = image_view(array, holder, "array", tag_for(array, color_space));
    codec::ChainEncoding stages;
    Result<std::vector<std::uint8_t>> r = [&] {
        py::gil_scoped_release nogil;
        return encode_container(view, chain, &stages);
    }();
    const auto file = unwrap(std::move(r));
    const double pixels = double(view.width()) * view.height();
    const double raw = double(view.row_bytes()) * view.height();
    py::list names;
    for (codec::Stage s : stages.chain.stages) names.append(std::string(codec::to_string(s)));
    return py::dict("chain"_a = stages.chain.to_string(), "stages"_a = names,
                    "stage_input_bytes"_a = stages.stage_input_bytes,
                    "payload_bytes"_a = stages.payload.size(), "file_bytes"_a = file.size(),
                    "raw_bytes"_a = raw, "bits_per_pixel"_a = 8.0 * double(file.size()) / pixels,
                    "ratio"_a = raw / double(file.size()));
}

// The CLI's JPEG decode options from decode()'s and jpeg_decode()'s arguments (checked).
cli::JpegCliOptions decode_options(const std::string& upsampling, int threads) {
    if (upsampling != "fancy" && upsampling != "box") invalid_argument("upsampling must be 'fancy' or 'box'");
    cli::JpegCliOptions j;
    j.upsampling = upsampling;
    j.threads = threads;
    return j;
}

// Any coded image the CLI's `decode` reads from memory: .itc container, frame 0 of a sequence,
// JPEG (own decoder).
py::array decode(const py::object& data, int frame, const std::string& upsampling, int threads) {
    py::buffer_info info;
    auto bytes = byte_span(data, info);
    const cli::JpegCliOptions j = decode_options(upsampling, threads);
    Result<Image> img = [&]() -> Result<Image> {
        py::gil_scoped_release nogil;
        if (codec::is_sequence(bytes)) {
            auto si = codec::read_sequence_info(bytes);
            if (!si) return si.error();
            if (frame < 0 || frame >= int(si->frames.size()))
                return make_error(ErrorKind::invalid_argument,
                                  "frame " + std::to_string(frame) + " does not exist (" +
                                      std::to_string(si->frames.size()) + " frames)");
            return codec::decode_sequence_frame(bytes, *si, frame);
        }
        if (codec::is_container(bytes)) return codec::decode_container(bytes);
        if (codec::is_jpeg(bytes)) return codec::decode_jpeg(bytes, j.decode_options());
        return make_error(ErrorKind::unsupported_format,
                          "decode: neither an .itc container, a sequence nor a JPEG stream");
    }();
    return to_array(unwrap(std::move(img)));
}

py::bytes jpeg_encode(const py::array& array, const JpegArgs& args) {
    py::array holder;
    ConstImageView view = image_view(array, holder, "array");
    const cli::JpegCliOptions cli_opts = args.cli();
    const codec::JpegEncodeOptions o = unwrap(cli_opts.encode_options());
    // apps/cmd_codec.cpp encode_jpeg: jpeg_input (8-bit grey or RGB), then the encoder.
    Result<std::vector<std::uint8_t>> r = [&]() -> Result<std::vector<std::uint8_t>> {
        py::gil_scoped_release nogil;
        auto img = cli::jpeg_input(view, "");
        if (!img) return img.error();
        return codec::encode_jpeg(img->view(), o);
    }();
    return to_bytes(unwrap(std::move(r)));
}

py::array jpeg_decode(const py::object& data, const std::string& upsampling, int threads) {
    py::buffer_info info;
    auto bytes = byte_span(data, info);
    const cli::JpegCliOptions j = decode_options(upsampling, threads);
    Result<Image> img = [&] {
        py::gil_scoped_release nogil;
        return codec::decode_jpeg(bytes, j.decode_options());
    }();
    return to_array(unwrap(std::move(img)));
}

// Frames: a list of H×W×C arrays, or one N×H×W(×C) array.
py::bytes seq_encode(const py::object& frames, int keyframe_interval, bool lossy, bool open_loop,
                     int step, const std::string& coder, const std::string& color_space) {
    std::vector<py::array> arrays;
    if (py::isinstance<py::array>(frames)) {
        py::array a = frames;
        if (a.ndim() != 3 && a.ndim() != 4)
            throw py::value_error("frames: expected a list of images or an N×H×W(×C) array");
        for (py::ssize_t i = 0; i < a.shape(0); ++i) arrays.push_back(a[py::int_(i)]);
    } else {
        for (py::handle h : frames) arrays.push_back(py::array::ensure(h));
    }
    if (arrays.empty()) invalid_argument("seq_encode: no frames");
    if (coder != "fast" && coder != "ctx") invalid_argument("coder must be 'fast' or 'ctx'");
    if (step < 1 || step > 255) invalid_argument("step must be 1..255");
    if (keyframe_interval < 1) invalid_argument("keyframe_interval must be >= 1");
    std::vector<py::array> holders(arrays.size());
    std::vector<ConstImageView> views;
    for (std::size_t i = 0; i < arrays.size(); ++i)
        views.push_back(image_view(arrays[i], holders[i], "frame", tag_for(arrays[i], color_space)));
    // apps/cmd_seq.cpp run_seq_encode's options.
    codec::SequenceOptions o;
    o.keyframe_interval = keyframe_interval;
    o.step = step;
    o.coder = coder == "ctx" ? codec::SequenceCoder::context : codec::SequenceCoder::fast;
    o.mode = !lossy ? codec::TemporalMode::lossless
             : open_loop ? codec::TemporalMode::open_loop
                         : codec::TemporalMode::closed_loop;
    Result<std::vector<std::uint8_t>> r = [&] {
        py::gil_scoped_release nogil;
        return codec::encode_sequence(views, o);
    }();
    return to_bytes(unwrap(std::move(r)));
}

py::array seq_decode(const py::object& data) {
    py::buffer_info info;
    auto bytes = byte_span(data, info);
    Result<std::vector<Image>> r = [&] {
        py::gil_scoped_release nogil;
        return codec::decode_sequence(bytes);
    }();
    std::vector<Image> frames = unwrap(std::move(r));
    if (frames.empty()) invalid_argument("seq_decode: no frames");
    const Image& f0 = frames.front();
    py::array out = py::array(py::dtype(dtype_name(f0.type())),
                              std::vector<py::ssize_t>{py::ssize_t(frames.size()), f0.height(),
                                                       f0.width(), f0.channels()});
    auto* dst = static_cast<std::byte*>(out.mutable_data());
    for (const Image& f : frames) {
        std::memcpy(dst, f.data(), f.size_bytes());
        dst += f.size_bytes();
    }
    return out;
}

}  // namespace

void register_codec(py::module_& m) {
    m.def("encode", &encode, "array"_a, py::kw_only(), "chain"_a = "lossless", "color_space"_a = "",
          R"doc(Code an image losslessly into the .itc container; the bytes are those of
`imgtool encode IN OUT.itc --codec CHAIN`.

chain: a preset ('lossless', 'lossless-ctx', 'lossless-ctx-golomb') or stages joined by '+'
(rle, rle-packbits, diff, ctx, huffman, huffman4, deflate), e.g. 'diff+rle+huffman'.

    >>> data = imgtool.encode(img, chain='diff+huffman')
    >>> 8 * len(data) / (img.shape[0] * img.shape[1])      # bits per pixel
    >>> (imgtool.decode(data) == img).all()
    True)doc");
    m.def("encode_stats", &encode_stats, "array"_a, py::kw_only(), "chain"_a = "lossless",
          "color_space"_a = "",
          R"doc(What encode() did: the chain chosen, the bytes each stage consumed, payload and
file bytes, bits per pixel and ratio.

    >>> imgtool.encode_stats(img, chain='lossless')['bits_per_pixel'])doc");
    m.def("decode", &decode, "data"_a, py::kw_only(), "frame"_a = 0, "upsampling"_a = "fancy",
          "threads"_a = 1,
          R"doc(Decode an .itc container (bit-exactly), a frame of a sequence, or a JPEG stream.

    >>> imgtool.decode(imgtool.encode(img)).shape)doc");
    m.def(
        "jpeg_encode",
        [](const py::array& array, int quality, const std::string& subsampling, bool optimize,
           bool progressive, bool rdo, py::object optimize_scans, int restart,
           const std::string& tune, const std::string& quant_table, const std::string& qtables,
           int threads) {
            JpegArgs a;
            a.quality = quality;
            a.subsampling = subsampling;
            a.optimize = optimize;
            a.progressive = progressive;
            a.rdo = rdo;
            a.optimize_scans = std::move(optimize_scans);
            a.restart = restart;
            a.tune = tune;
            a.quant_table = quant_table;
            a.qtables = qtables;
            a.threads = threads;
            return jpeg_encode(array, a);
        },
        "array"_a, py::kw_only(), "quality"_a = 75, "subsampling"_a = "420", "optimize"_a = false,
        "progressive"_a = false, "rdo"_a = false, "optimize_scans"_a = py::none(), "restart"_a = 0,
        "tune"_a = "", "quant_table"_a = "", "qtables"_a = "", "threads"_a = 1,
        R"doc(Encode a grey or RGB image (uint8; 16-bit and float are rounded to 8 bits) with
imgtool's own JPEG encoder; the bytes are those of `imgtool encode IN OUT.jpg --codec jpeg` with
the same options: quality 1..100, subsampling '444'|'422'|'420', optimize (fitted Huffman
tables), progressive, rdo (trellis quantization), optimize_scans, restart (MCUs), tune
('psnr'|'ssim' for rdo), quant_table (a built-in set by name), qtables (a cjpeg -qtables file).

    >>> data = imgtool.jpeg_encode(img, quality=85, subsampling='444', optimize=True)
    >>> imgtool.psnr(img, imgtool.jpeg_decode(data)))doc");
    m.def("jpeg_decode", &jpeg_decode, "data"_a, py::kw_only(), "upsampling"_a = "fancy",
          "threads"_a = 1,
          R"doc(Decode a JPEG stream with imgtool's own decoder (baseline, progressive,
arithmetic); upsampling 'fancy' (libjpeg's triangle filter) or 'box'.

    >>> imgtool.jpeg_decode(open('photo.jpg', 'rb').read()).shape)doc");
    m.def("seq_encode", &seq_encode, "frames"_a, py::kw_only(), "keyframe_interval"_a = 8,
          "lossy"_a = false, "open_loop"_a = false, "step"_a = 4, "coder"_a = "fast",
          "color_space"_a = "",
          R"doc(Code uint8 frames of one shape (a list, or an N×H×W(×C) array) as a sequence:
differences over time with a keyframe every keyframe_interval frames; lossy=True quantizes the
differences with step Q (closed loop, or open_loop=True for the drifting naive scheme);
coder='ctx' uses the context coder. The bytes are those of `imgtool seq encode`.

    >>> data = imgtool.seq_encode([f0, f1, f2], keyframe_interval=8)
    >>> imgtool.seq_decode(data).shape      # (3, H, W, C))doc");
    m.def("seq_decode", &seq_decode, "data"_a,
          R"doc(Decode every frame of a sequence into one N×H×W×C array.

    >>> frames = imgtool.seq_decode(data))doc");
}

}  // namespace imgtool::python
