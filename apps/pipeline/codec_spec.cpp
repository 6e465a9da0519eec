// Parsing the pipeline's codec names (see codec_spec.hpp for the syntax).
#include "apps/pipeline/codec_spec.hpp"

#include <charconv>
#include <set>

namespace imgtool::pipeline {

namespace {

std::vector<std::string_view> split(std::string_view text, char sep) {
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t end = text.find(sep, start);
        parts.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
        if (end == std::string_view::npos) return parts;
        start = end + 1;
    }
}

// A whole decimal integer, or nullopt.
std::optional<int> to_int(std::string_view s) {
    int v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || s.empty()) return std::nullopt;
    return v;
}

Error bad(std::string_view text, const std::string& why) {
    return make_error(ErrorKind::invalid_argument, "codec '" + std::string(text) + "': " + why);
}

Result<CodecSpec> parse_jpeg(std::string_view text, const std::vector<std::string_view>& parts) {
    CodecSpec s;
    s.text = std::string(text);
    s.kind = CodecKind::jpeg;
    bool quality_given = false, sub_given = false;
    for (std::size_t i = 1; i < parts.size(); ++i) {
        const std::string_view p = parts[i];
        if (!p.empty() && p[0] == 'q' && !quality_given) {
            auto q = to_int(p.substr(1));
            if (!q || *q < 1 || *q > 100)
                return bad(text, "quality must be q1..q100, not '" + std::string(p) + "'");
            s.jpeg.quality = *q;
            quality_given = true;
        } else if (p == "rdo" && !s.jpeg.rdo) {
            s.jpeg.rdo = true;
        } else if (p == "progressive" && !s.jpeg.progressive) {
            s.jpeg.progressive = true;
        } else if (p == "optimize" && !s.jpeg.optimize) {
            s.jpeg.optimize = true;
        } else if ((p == "444" || p == "422" || p == "420") && !sub_given) {
            s.jpeg.subsampling = p == "444"   ? codec::JpegSubsampling::s444
                                 : p == "422" ? codec::JpegSubsampling::s422
                                              : codec::JpegSubsampling::s420;
            sub_given = true;
        } else {
            return bad(text, "unknown or repeated JPEG option '" + std::string(p) +
                                 "' (qQ, rdo, progressive, optimize, 444, 422, 420)");
        }
    }
    return s;
}

Result<CodecSpec> parse_quantize(std::string_view text,
                                 const std::vector<std::string_view>& parts) {
    CodecSpec s;
    s.text = std::string(text);
    s.kind = CodecKind::quantize;
    if (parts.size() < 2) return bad(text, "needs the palette size: quantize:N (1..256)");
    auto n = to_int(parts[1]);
    if (!n) return bad(text, "palette size must be a number, not '" + std::string(parts[1]) + "'");
    s.quantize.colors = *n;
    bool method = false, dither = false, space = false;
    for (std::size_t i = 2; i < parts.size(); ++i) {
        // The three name sets are disjoint, so the options may come in any order.
        const std::string_view p = parts[i];
        if (auto m = quantize::parse_method(p); m && !method) {
            s.quantize.method = *m;
            method = true;
        } else if (auto d = quantize::parse_dither(p); d && !dither) {
            s.quantize.dither = *d;
            dither = true;
        } else if (auto sp = quantize::parse_space(p); sp && !space) {
            s.quantize.space = *sp;
            space = true;
        } else {
            return bad(text,
                       "unknown or repeated quantize option '" + std::string(p) +
                           "' (methods kmeans, median-cut, octree, popularity; dithers none, fs, "
                           "bayer4, bayer8; spaces rgb, weighted, linear, lab)");
        }
    }
    // The quantizer's own validation (colours 1..256).
    if (Status st = quantize::validate(s.quantize); !st) return bad(text, st.error().message);
    return s;
}

Result<CodecSpec> parse_depth(std::string_view text, const std::vector<std::string_view>& parts) {
    CodecSpec s;
    s.text = std::string(text);
    s.kind = CodecKind::depth;
    if (parts.size() < 2 || parts.size() > 3) return bad(text, "use depth:BITS[:DITHER]");
    auto f = quantize::parse_depth(parts[1]);
    if (!f) return bad(text, f.error().message);
    s.depth = *f;
    if (parts.size() == 3) {
        auto d = quantize::parse_dither(parts[2]);
        if (!d)
            return bad(text,
                       "unknown dither '" + std::string(parts[2]) + "' (none, fs, bayer4, bayer8)");
        s.dither = *d;
    }
    return s;
}

// turbojpeg[:qQ][:444|422|420]: quality and subsampling in `jpeg`, as the own JPEG's.
Result<CodecSpec> parse_turbojpeg(std::string_view text,
                                  const std::vector<std::string_view>& parts) {
    CodecSpec s;
    s.text = std::string(text);
    s.kind = CodecKind::turbojpeg;
    bool quality_given = false, sub_given = false;
    for (std::size_t i = 1; i < parts.size(); ++i) {
        const std::string_view p = parts[i];
        if (!p.empty() && p[0] == 'q' && !quality_given) {
            auto q = to_int(p.substr(1));
            if (!q || *q < 1 || *q > 100)
                return bad(text, "quality must be q1..q100, not '" + std::string(p) + "'");
            s.jpeg.quality = *q;
            quality_given = true;
        } else if ((p == "444" || p == "422" || p == "420") && !sub_given) {
            s.jpeg.subsampling = p == "444"   ? codec::JpegSubsampling::s444
                                 : p == "422" ? codec::JpegSubsampling::s422
                                              : codec::JpegSubsampling::s420;
            sub_given = true;
        } else {
            return bad(text, "unknown or repeated TurboJPEG option '" + std::string(p) +
                                 "' (qQ, 444, 422, 420)");
        }
    }
    return s;
}

// liq:N[:sS][:fs]
Result<CodecSpec> parse_liq(std::string_view text, const std::vector<std::string_view>& parts) {
    CodecSpec s;
    s.text = std::string(text);
    s.kind = CodecKind::liq;
    if (parts.size() < 2) return bad(text, "needs the palette size: liq:N (1..256)");
    auto n = to_int(parts[1]);
    if (!n || *n < 1 || *n > 256)
        return bad(text, "palette size must be 1..256, not '" + std::string(parts[1]) + "'");
    s.liq_colors = *n;
    bool speed_given = false;
    for (std::size_t i = 2; i < parts.size(); ++i) {
        const std::string_view p = parts[i];
        if (!p.empty() && p[0] == 's' && !speed_given) {
            // libimagequant's liq_set_speed range.
            auto sp = to_int(p.substr(1));
            if (!sp || *sp < 1 || *sp > 10)
                return bad(text, "speed must be s1..s10, not '" + std::string(p) + "'");
            s.liq_speed = *sp;
            speed_given = true;
        } else if (p == "fs" && !s.liq_dither) {
            s.liq_dither = true;
        } else {
            return bad(text, "unknown or repeated libimagequant option '" + std::string(p) +
                                 "' (sS speed 1..10, fs)");
        }
    }
    return s;
}

// seq:lossless, seq:closed:STEP, seq:open:STEP (the TemporalModes of codec/lossless/sequence.hpp).
Result<CodecSpec> parse_sequence(std::string_view text,
                                 const std::vector<std::string_view>& parts) {
    CodecSpec s;
    s.text = std::string(text);
    s.kind = CodecKind::sequence;
    const std::string_view mode = parts.size() > 1 ? parts[1] : std::string_view();
    if (mode == "lossless" && parts.size() == 2) {
        s.sequence.mode = codec::TemporalMode::lossless;
        return s;
    }
    if ((mode == "closed" || mode == "open") && parts.size() == 3) {
        s.sequence.mode =
            mode == "closed" ? codec::TemporalMode::closed_loop : codec::TemporalMode::open_loop;
        auto step = to_int(parts[2]);
        if (!step || *step < 1 || *step > 255)
            return bad(text, "quantizer step must be 1..255, not '" + std::string(parts[2]) + "'");
        s.sequence.step = *step;
        return s;
    }
    return make_error(ErrorKind::invalid_argument,
                      "unknown sequence codec '" + std::string(text) +
                          "' (seq:lossless, seq:closed:STEP, seq:open:STEP with STEP 1-255); "
                          "valid codecs:\n" +
                          codec_syntax());
}

}  // namespace

std::string codec_syntax() {
    return "  jpeg[:qQ][:rdo][:progressive][:optimize][:444|422|420]   own JPEG encoder, Q 1-100 "
           "(75), .jpg\n"
           "  lossless                                  the lossless chain preset, .itc\n"
           "  CHAIN                                     stages rle, rle-packbits, diff, huffman, "
           "deflate, huffman4\n"
           "                                            joined with '+' (diff first), e.g. "
           "diff+huffman, .itc\n"
           "  png[:LEVEL]                               libpng, zlib level 0-9 (6), .png\n"
           "  quantize:N[:METHOD][:DITHER][:SPACE]      N 1-256 colours; "
           "kmeans|median-cut|octree|popularity;\n"
           "                                            none|fs|bayer4|bayer8; "
           "rgb|weighted|linear|lab;\n"
           "                                            paletted PNG, .png\n"
           "  depth:BITS[:DITHER]                       565|555|444|332|4444|5551|n, packed words, "
           ".rgbBITS\n"
           "  turbojpeg[:qQ][:444|422|420]              reference: libjpeg-turbo's TurboJPEG, Q "
           "1-100 (75), .jpg\n"
           "  liq:N[:sS][:fs]                           reference: libimagequant, N 1-256 colours, "
           "speed S\n"
           "                                            1-10 (4), fs: its dithering; paletted "
           "PNG, .png\n"
           "                                            (both from the bench module "
           "imgtool_bench.so)\n"
           "  seq:lossless | seq:closed:STEP | seq:open:STEP\n"
           "                                            with --frames only: the sequence codec "
           "(temporal\n"
           "                                            differences, keyframes), STEP 1-255, "
           ".itc; with\n"
           "                                            --frames every other codec codes each "
           "frame alone\n";
}

Result<CodecSpec> parse_codec_spec(std::string_view text) {
    const std::vector<std::string_view> parts = split(text, ':');
    const std::string_view head = parts[0];
    if (head == "jpeg") return parse_jpeg(text, parts);
    if (head == "quantize") return parse_quantize(text, parts);
    if (head == "depth") return parse_depth(text, parts);
    if (head == "turbojpeg") return parse_turbojpeg(text, parts);
    if (head == "liq") return parse_liq(text, parts);
    if (head == "seq") return parse_sequence(text, parts);
    if (head == "png") {
        CodecSpec s;
        s.text = std::string(text);
        s.kind = CodecKind::png;
        if (parts.size() > 2) return bad(text, "use png[:LEVEL]");
        if (parts.size() == 2) {
            auto level = to_int(parts[1]);
            if (!level || *level < 0 || *level > 9) return bad(text, "zlib level must be 0..9");
            s.png_level = *level;
        }
        return s;
    }
    if (parts.size() == 1) {
        CodecSpec s;
        s.text = std::string(text);
        s.kind = CodecKind::chain;
        if (codec::is_lossless_preset(text)) return s;  // the preset's name stays in s.text
        auto chain = codec::parse_chain(text);
        if (chain) {
            s.chain = *chain;
            return s;
        }
        // A '+' says it was meant as a chain: the chain parser's message is the better one.
        if (text.find('+') != std::string_view::npos) return bad(text, chain.error().message);
    }
    return make_error(ErrorKind::invalid_argument, "unknown codec '" + std::string(text) +
                                                       "'; valid codecs:\n" + codec_syntax());
}

Result<std::vector<CodecSpec>> parse_codec_list(std::string_view list) {
    std::vector<CodecSpec> specs;
    std::set<std::string> stems;
    for (std::string_view entry : split(list, ',')) {
        if (entry.empty())
            return make_error(ErrorKind::invalid_argument,
                              "--codecs has an empty entry ('" + std::string(list) +
                                  "'); valid codecs:\n" + codec_syntax());
        auto s = parse_codec_spec(entry);
        if (!s) return s.error();
        if (!stems.insert(s->file_stem()).second)
            return make_error(ErrorKind::invalid_argument,
                              "codec '" + std::string(entry) + "' is listed twice");
        specs.push_back(std::move(*s));
    }
    return specs;
}

std::string CodecSpec::file_stem() const {
    std::string s = text;
    for (char& c : s)
        if (c == ':') c = '-';
    return s;
}

std::string CodecSpec::extension(int channels) const {
    switch (kind) {
        case CodecKind::jpeg:
        case CodecKind::turbojpeg:
            return ".jpg";
        case CodecKind::chain:
        case CodecKind::sequence:  // the .itc container of kind 1 (cmd_seq.cpp writes .itc too)
            return ".itc";
        case CodecKind::png:
        case CodecKind::quantize:
        case CodecKind::liq:
            return ".png";
        case CodecKind::depth: {
            // The packed fields (pipeline.cpp): alpha only for an image that has it.
            std::string bits =
                std::to_string(depth.r) + std::to_string(depth.g) + std::to_string(depth.b);
            if (channels == 4) return ".rgba" + bits + std::to_string(depth.a);
            return ".rgb" + bits;
        }
    }
    return ".bin";
}

std::string CodecSpec::description() const {
    switch (kind) {
        case CodecKind::jpeg: {
            const char* sub = jpeg.subsampling == codec::JpegSubsampling::s444   ? "4:4:4"
                              : jpeg.subsampling == codec::JpegSubsampling::s422 ? "4:2:2"
                                                                                 : "4:2:0";
            return "JPEG q" + std::to_string(jpeg.quality) + " " + sub +
                   (jpeg.rdo ? ", trellis RDO" : "") + (jpeg.progressive ? ", progressive" : "") +
                   (jpeg.optimize ? ", optimized tables" : "");
        }
        case CodecKind::chain:
            if (chain) return "lossless chain " + chain->to_string() + " (.itc)";
            if (text == "lossless-ctx") return "lossless preset: context modelling, rANS (.itc)";
            if (text == "lossless-ctx-golomb") return "lossless preset: context modelling, Golomb-Rice (.itc)";
            return "lossless preset (the smallest of its diff chains, .itc)";
        case CodecKind::png:
            return "libpng, zlib level " + std::to_string(png_level);
        case CodecKind::quantize:
            return std::to_string(quantize.colors) + " colours, " +
                   std::string(quantize::to_string(quantize.method)) + ", dither " +
                   std::string(quantize::to_string(quantize.dither)) + ", distance " +
                   std::string(quantize::to_string(quantize.space)) + " (paletted PNG)";
        case CodecKind::depth:
            return "depth " + quantize::depth_name(depth) + ", dither " +
                   std::string(quantize::to_string(dither)) + " (packed words)";
        case CodecKind::turbojpeg: {
            const char* sub = jpeg.subsampling == codec::JpegSubsampling::s444   ? "4:4:4"
                              : jpeg.subsampling == codec::JpegSubsampling::s422 ? "4:2:2"
                                                                                 : "4:2:0";
            return "TurboJPEG q" + std::to_string(jpeg.quality) + " " + sub +
                   " (libjpeg-turbo, accurate DCT, standard tables)";
        }
        case CodecKind::liq:
            return "libimagequant " + std::to_string(liq_colors) + " colours, speed " +
                   std::to_string(liq_speed) + (liq_dither ? ", dithered" : ", no dither") +
                   " (paletted PNG)";
        case CodecKind::sequence: {
            std::string d = "sequence codec, " + std::string(codec::to_string(sequence.mode));
            if (sequence.mode != codec::TemporalMode::lossless)
                d += ", step " + std::to_string(sequence.step);
            return d + ", keyframe every " + std::to_string(sequence.keyframe_interval);
        }
    }
    return text;
}

}  // namespace imgtool::pipeline
