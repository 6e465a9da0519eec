#include "apps/demo_report/demo_report.hpp"

#include <cmath>
#include <filesystem>

#include "apps/demo_report/report_images.hpp"
#include "apps/image_formats.hpp"
#include "apps/pipeline/error_map.hpp"
#include "apps/pipeline/pipeline_report.hpp"
#include "apps/svg_plot.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"

namespace imgtool::cli::demo_page {

namespace {

namespace fs = std::filesystem;

// As the pipeline's table writes numbers ("inf" for identical images); "–" for none.
std::string fmt(double v, int digits) { return std::isnan(v) ? "–" : pipeline::format_fixed(v, digits); }

std::string json_num(const nlohmann::json& j, const char* key, int digits) {
    if (!j.contains(key)) return "–";
    const auto& v = j[key];
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number()) return fmt(v.get<double>(), digits);
    return "–";
}

const pipeline::CodecRecord* find_row(const PipelineRun& run, std::string_view prefix) {
    for (const pipeline::CodecRecord& r : run.rows)
        if (r.ok() && r.codec.rfind(prefix, 0) == 0) return &r;
    return nullptr;
}

// The codec families of the time-against-error plot, by the name's first field.
std::string family(const std::string& codec) {
    const std::string head = codec.substr(0, codec.find(':'));
    if (head == "jpeg") return "imgtool JPEG";
    if (head == "turbojpeg") return "libjpeg-turbo";
    if (head == "quantize") return "quantization";
    if (head == "liq") return "libimagequant";
    if (head == "depth") return "depth reduction";
    if (head == "png") return "libpng";
    return "lossless chains";
}

Result<Picture> image_picture(ConstImageView image, std::string caption, int width = 0,
                              bool pixelated = false) {
    auto uri = png_data_uri(image);
    if (!uri) return uri.error();
    Picture p;
    p.caption = std::move(caption);
    p.data_uri = std::move(*uri);
    p.width = width;
    p.pixelated = pixelated;
    return p;
}

Table codec_table(const PipelineRun& run) {
    Table t;
    t.header = {"codec", "what runs", "bytes", "bpp", "PSNR dB", "SSIM", "ΔE00 mean", "ΔE00 max",
                "encode ms", "decode ms"};
    t.numeric = {false, false, true, true, true, true, true, true, true, true};
    for (const pipeline::CodecRecord& r : run.rows) {
        if (!r.ok()) {
            t.rows.push_back({r.codec, "failed at " + r.failed_stage + ": " + r.error->describe(), "", "", "", "",
                              "", "", "", ""});
            continue;
        }
        t.rows.push_back({r.codec, r.description, std::to_string(r.coded.size()), fmt(r.bits_per_pixel, 3),
                          fmt(r.psnr_db, 2), fmt(r.ssim, 4), fmt(r.delta_e_mean, 3), fmt(r.delta_e_max, 2),
                          fmt(r.encode_s * 1e3, 2), fmt(r.decode_s * 1e3, 2)});
    }
    t.caption = run.title + " — " + std::to_string(run.input.reference.width()) + "×" +
                std::to_string(run.input.reference.height()) + ", every codec against the 8-bit sRGB input";
    return t;
}

std::string rd_plot(const PipelineRun& run) {
    Plot plot;
    plot.title = "Rate against distortion: " + run.title;
    plot.x.title = "bits per pixel";
    plot.y.title = "PSNR (dB)";
    PlotSeries sweep{"imgtool JPEG q10–q95", {}, true};
    for (std::size_t i = 0; i < run.sweep.size(); ++i)
        if (run.sweep[i].ok())
            sweep.points.push_back({run.sweep[i].bits_per_pixel, run.sweep[i].psnr_db,
                                    "q" + std::to_string(run.sweep_qualities[i])});
    plot.series.push_back(sweep);
    PlotSeries others{"the pipeline's lossy codecs", {}, false};
    for (const pipeline::CodecRecord& r : run.rows)
        if (r.ok() && std::isfinite(r.psnr_db)) others.points.push_back({r.bits_per_pixel, r.psnr_db, r.codec});
    plot.series.push_back(others);
    return plot_svg(plot);
}

std::string time_error_plot(const PipelineRun& run) {
    Plot plot;
    plot.title = "Time against error: " + run.title;
    plot.x.title = "encode + decode ms";
    plot.x.log = true;
    plot.y.title = "mean ΔE00";
    std::vector<std::string> families;
    for (const pipeline::CodecRecord& r : run.rows) {
        if (!r.ok()) continue;
        const std::string f = family(r.codec);
        auto it = std::find(families.begin(), families.end(), f);
        if (it == families.end()) {
            families.push_back(f);
            plot.series.push_back({f, {}, false});
            it = families.end() - 1;
        }
        plot.series[std::size_t(it - families.begin())].points.push_back(
            {(r.encode_s + r.decode_s) * 1e3, r.delta_e_mean, r.codec});
    }
    return plot_svg(plot);
}

Status pipeline_section(HtmlPage& page, const PipelineRun& run) {
    const bool scene = run.input.scene;
    page.section(run.id, "Coding: " + run.title,
                 "lossless vs lossy compression; run-length, difference and Huffman coding; the DCT of JPEG; "
                 "quantization and HighColor",
                 scene ? "The render, converted from linear light to 8-bit sRGB by the colour module, is coded by "
                         "every codec and decoded again; the table says what each costs in bits and time and what "
                         "it loses, the cards show where."
                       : "The photograph is coded by every codec and decoded again; photographs have noise and "
                         "texture everywhere, so the lossless codecs save less than on renders and the lossy "
                         "ones hide their error in the detail.");
    page.table(codec_table(run));

    // The crop of every card shows the same region: the window of the largest error of the first
    // lossy row (JPEG q75 in the default list), where the codecs differ most.
    const pipeline::CodecRecord* lossy = nullptr;
    for (const pipeline::CodecRecord& r : run.rows)
        if (r.ok() && !r.exact && !r.delta_e_map.empty()) {
            lossy = &r;
            break;
        }
    constexpr int kCrop = 128;
    const auto [cx, cy] = lossy ? worst_window_centre(lossy->delta_e_map.view(), kCrop, kCrop)
                                : std::pair{run.input.reference.width() / 2, run.input.reference.height() / 2};
    std::vector<Picture> head;
    auto input_pic = image_picture(run.input.reference.view(),
                                   std::string(scene ? "the render (" : "the photograph (") + run.input.source + ")",
                                   std::min(run.input.reference.width(), 480));
    if (!input_pic) return input_pic.error();
    head.push_back(std::move(*input_pic));
    auto crop_in = crop(run.input.reference.view(), cx, cy, kCrop, kCrop);
    if (!crop_in) return crop_in.error();
    auto crop_pic = image_picture(crop_in->view(),
                                  "the input's crop at (" + std::to_string(cx) + ", " + std::to_string(cy) +
                                      "), 2× enlarged: the cards below show the same region",
                                  2 * crop_in->width(), true);
    if (!crop_pic) return crop_pic.error();
    head.push_back(std::move(*crop_pic));
    auto legend = pipeline::error_ramp_legend();
    if (!legend) return legend.error();
    auto legend_pic = image_picture(legend->view(),
                                    "error-map colours: ΔE00 per pixel, 1 ≈ just noticeable, 2–4 visible side "
                                    "by side, 8+ obvious (maps reduced by the maximum over blocks)");
    if (!legend_pic) return legend_pic.error();
    head.push_back(std::move(*legend_pic));
    page.pictures(head);

    std::vector<HtmlPage::Card> cards;
    for (const pipeline::CodecRecord& r : run.rows) {
        HtmlPage::Card card;
        card.title = r.codec;
        if (!r.ok()) {
            card.lines.push_back("failed: " + r.error->describe());
            cards.push_back(std::move(card));
            continue;
        }
        auto c = crop(r.decoded.view(), cx, cy, kCrop, kCrop);
        if (!c) return c.error();
        auto pic = image_picture(c->view(), "decoded (crop, 2×)", 2 * c->width(), true);
        if (!pic) return pic.error();
        card.pictures.push_back(std::move(*pic));
        auto map = reduced_error_map(r.delta_e_map.view(), 256);
        if (!map) return map.error();
        auto mpic = image_picture(map->view(), "ΔE00 map (whole image)", 0, true);
        if (!mpic) return mpic.error();
        card.pictures.push_back(std::move(*mpic));
        card.lines.push_back(fmt(r.bits_per_pixel, 3) + " bpp, " + std::to_string(r.coded.size()) + " bytes");
        card.lines.push_back(r.exact ? "exact: every sample equal"
                                     : "PSNR " + fmt(r.psnr_db, 2) + " dB, SSIM " + fmt(r.ssim, 4) + ", ΔE00 mean " +
                                           fmt(r.delta_e_mean, 2) + " / max " + fmt(r.delta_e_max, 1));
        cards.push_back(std::move(card));
    }
    page.cards(cards);
    Picture rd, te;
    rd.svg = rd_plot(run);
    rd.caption = "Bits per pixel against PSNR: the JPEG curve over quality, the other lossy codecs as points "
                 "(lossless rows, PSNR = ∞, are in the table only). Up and to the left is better.";
    te.svg = time_error_plot(run);
    te.caption = "Encode + decode time (one run each, in memory) against the mean ΔE00 the codec leaves; down "
                 "and to the left is better. Lossless rows lie at 0.";
    page.pictures(std::vector<Picture>{rd, te});
    return Status::success();
}

Status render_section(HtmlPage& page, const ReportInputs& in) {
    std::vector<const PipelineRun*> renders;
    for (const PipelineRun& r : in.pipelines)
        if (r.input.scene) renders.push_back(&r);
    if (renders.empty()) return Status::success();
    page.section("renders", "Rendering: one scene, two renderers",
                 "scene description → renderer → image; recursive ray tracing (Whitted); raster graphics (OpenGL "
                 "1.x pipeline)",
                 "The same scene description through the recursive ray tracer (shadows, mirror reflection and "
                 "refraction by secondary rays) and through the rasterizer (projected triangles, Gouraud shading "
                 "of the course's Phong model, no indirect effects) — the difference is what ray tracing adds.");
    std::vector<Picture> pics;
    for (const PipelineRun* r : renders) {
        std::string caption = r->title + ": " + fmt(r->input.render_s * 1e3, 1) + " ms";
        for (const std::string& n : r->input.notes) caption += "; " + n;
        auto p = image_picture(r->input.reference.view(), caption, std::min(r->input.reference.width(), 480));
        if (!p) return p.error();
        pics.push_back(std::move(*p));
    }
    page.pictures(pics);
    if (renders.size() >= 2) {
        auto st = error_stats(renders[0]->input.reference.view(), renders[1]->input.reference.view());
        if (st)
            page.paragraph("The two renders differ by PSNR " + fmt(st->psnr_db, 2) +
                           " dB (8-bit sRGB): shadows, reflections and refraction exist only in the ray-traced one.");
    }
    return Status::success();
}

Status animation_section(HtmlPage& page, const AnimationRun& a) {
    page.section("animation", "Animation: difference coding over time",
                 "difference coding — store differences of frames; errors add up, so store a full frame every few "
                 "frames",
                 "Frames " + std::to_string(a.first) + "–" + std::to_string(a.last) + " of " +
                     fs::path(a.scene).filename().string() +
                     " ray traced and coded as differences to the previous frame: "
                     "losslessly, and quantized with step Q = " +
                     std::to_string(a.step) +
                     " in the open loop (differences to the original frames: the decoder's error drifts) and the "
                     "closed loop (differences to the decoder's own frames: every error stays within Q/2).");
    std::vector<Picture> strip;
    for (std::size_t i : {std::size_t(0), a.frames.size() / 2, a.frames.size() - 1}) {
        auto p = image_picture(a.frames[i].view(), "frame " + std::to_string(a.first + int(i)), 240);
        if (!p) return p.error();
        strip.push_back(std::move(*p));
    }
    page.pictures(strip);
    const double bound = a.step / 2.0;
    Table t;
    t.header = {"mode", "bytes", "bpp", "vs every frame alone", "max |error|", "bound", "bound held"};
    t.caption = std::to_string(a.frames.size()) + " frames " + std::to_string(a.width) + "×" +
                std::to_string(a.height) + ", keyframe every " + std::to_string(a.keyframe_interval) +
                "; every frame coded alone by the lossless preset: " + std::to_string(a.intra_lossless_bytes) +
                " bytes";
    Plot plot;
    plot.title = "Error per frame (keyframe every " + std::to_string(a.keyframe_interval) + ")";
    plot.x.title = "frame";
    plot.y.title = "max |error| (8-bit levels)";
    for (const SequenceReport& m : a.modes) {
        double worst = 0;
        bool held = true;
        PlotSeries s{std::string(codec::to_string(m.options.mode)), {}, true};
        for (std::size_t i = 0; i < m.frames.size(); ++i) {
            worst = std::max(worst, m.frames[i].max_abs_error);
            held = held && m.frames[i].max_abs_error <= bound;
            s.points.push_back({double(a.first + int(i)), m.frames[i].max_abs_error, ""});
        }
        const bool lossless = m.options.mode == codec::TemporalMode::lossless;
        const bool closed = m.options.mode == codec::TemporalMode::closed_loop;
        t.rows.push_back({std::string(codec::to_string(m.options.mode)), std::to_string(m.bytes.size()),
                          fmt(m.bits_per_pixel, 3),
                          fmt(100.0 * double(m.bytes.size()) / double(std::max<std::uint64_t>(1, a.intra_lossless_bytes)), 1) + " %",
                          fmt(worst, 0), lossless ? "0" : closed ? "Q/2 = " + fmt(bound, 1) : "none",
                          lossless ? (worst == 0 ? "yes" : "NO") : closed ? (held ? "yes" : "NO") : "–"});
        if (!lossless) plot.series.push_back(std::move(s));
    }
    plot.series.push_back({"closed-loop bound Q/2",
                           {{double(a.first), bound, ""}, {double(a.last), bound, ""}},
                           true});
    page.table(t);
    Picture p;
    p.svg = plot_svg(plot);
    p.caption = "The open loop's error grows from keyframe to keyframe; the closed loop's stays under Q/2.";
    page.pictures(std::vector<Picture>{p});
    return Status::success();
}

Status colour_section(HtmlPage& page, const ReportInputs& in) {
    if (!in.extras.contains("gamut")) return Status::success();
    const auto& g = in.extras["gamut"];
    page.section("gamut", "Colour: gamuts on the chromaticity diagram",
                 "additive RGB and CIE XYZ; gamut — the range of colours a medium can produce",
                 "The photograph's pixels on the CIE 1931 xy diagram with the gamut triangles of sRGB, Display P3, "
                 "Rec. 2020 and a printer; the table counts the pixels each gamut cannot show.");
    auto img = load_image(g.value("output", ""));
    if (!img) return img.error();
    auto pic = image_picture(img->view(), "chromaticities of " + fs::path(g.value("image", "")).filename().string(),
                             std::min(img->width(), 560));
    if (!pic) return pic.error();
    page.pictures(std::vector<Picture>{*pic});
    Table t;
    t.header = {"gamut", "area in xy", "pixels outside %"};
    for (const auto& s : g["spaces"])
        t.rows.push_back({s.value("name", ""), json_num(s, "area_xy", 4), json_num(s, "outside_percent", 3)});
    page.table(t);
    return Status::success();
}

void formats_section(HtmlPage& page, const ReportInputs& in) {
    page.section("formats", "Files: formats, sample types and the own codecs",
                 "vector vs raster formats; lossless vs lossy compression; HighColor / TrueColor",
                 "Each shipped photograph written in several formats and sample types through OpenImageIO and "
                 "libpng, read back and compared — lossless formats must give PSNR ∞ — and coded by imgtool's own "
                 "JPEG and its k-means quantizer.");
    Table t;
    t.header = {"image", "step", "bytes", "bpp", "PSNR dB", "SSIM", "max error", "ms"};
    t.numeric = {false, false, true, true, true, true, true, true};
    for (const auto& r : in.formats)
        t.rows.push_back({fs::path(r.value("image", "")).stem().string(), r.value("step", ""),
                          std::to_string(r.value("file_bytes", std::uint64_t{0})), json_num(r, "bits_per_pixel", 2),
                          json_num(r, "psnr_db", 2), json_num(r, "ssim", 4), json_num(r, "max_abs_error", 0),
                          json_num(r, "milliseconds", 1)});
    t.caption = "write, read back, compare";
    page.table(t);
    if (in.extras.contains("images")) {
        Table e;
        e.header = {"image", "step", "bytes", "bpp", "PSNR dB", "ΔE00 mean", "ms"};
        e.numeric = {false, false, true, true, true, true, true};
        for (const auto& r : in.extras["images"])
            e.rows.push_back({fs::path(r.value("image", "")).stem().string(), r.value("step", ""),
                              std::to_string(r.value("file_bytes", std::uint64_t{0})),
                              json_num(r, "bits_per_pixel", 2), json_num(r, "psnr_db", 2),
                              json_num(r, "de2000_mean", 3), json_num(r, "milliseconds", 1)});
        e.caption = "imgtool's JPEG (q75, 4:2:0, optimized tables) and 256 colours by k-means per photograph";
        page.table(e);
    }
    if (!in.sequences.empty()) {
        Table s;
        s.header = {"mode", "step", "bytes", "bpp", "max |error|"};
        for (const auto& r : in.sequences)
            s.rows.push_back({r.value("mode", ""), std::to_string(r.value("step", 0)),
                              std::to_string(r.value("file_bytes", std::uint64_t{0})),
                              json_num(r, "bits_per_pixel", 3), json_num(r, "max_abs_error", 0)});
        s.caption = "the shipped video sequence (" + in.data_dir + "/sequence) in the three temporal modes";
        page.table(s);
    }
}

}  // namespace

Table summary_table(const ReportInputs& in) {
    Table t;
    t.header = {"input", "size", "lossless bpp", "PNG bpp", "JPEG q75 bpp", "JPEG q75 PSNR", "256 colours ΔE00"};
    for (const PipelineRun& run : in.pipelines) {
        auto cell = [&](std::string_view codec, auto get, int digits) {
            const pipeline::CodecRecord* r = find_row(run, codec);
            return r ? fmt(get(*r), digits) : std::string("–");
        };
        t.rows.push_back({run.title,
                          std::to_string(run.input.reference.width()) + "×" + std::to_string(run.input.reference.height()),
                          cell("lossless", [](const auto& r) { return r.bits_per_pixel; }, 3),
                          cell("png", [](const auto& r) { return r.bits_per_pixel; }, 3),
                          cell("jpeg:q75", [](const auto& r) { return r.bits_per_pixel; }, 3),
                          cell("jpeg:q75", [](const auto& r) { return r.psnr_db; }, 2),
                          cell("quantize:256", [](const auto& r) { return r.delta_e_mean; }, 3)});
    }
    if (in.animation && !in.animation->modes.empty()) {
        const AnimationRun& a = *in.animation;
        t.rows.push_back({"animation, " + std::to_string(a.frames.size()) + " frames (seq:lossless)",
                          std::to_string(a.width) + "×" + std::to_string(a.height),
                          fmt(a.modes.front().bits_per_pixel, 3), "–", "–", "–", "–"});
    }
    return t;
}

Result<std::string> report_html(const ReportInputs& in) {
    HtmlPage page("imgtool demo report");
    page.section("summary", "Summary", "image → image, image → description, description → image",
                 "One run of the main job on the shipped data: synthesis (two renderers), processing (coding, "
                 "quantization, colour conversion) and analysis (every result measured against its input).");
    page.table(summary_table(in));
    page.paragraph("Made by `" + in.command + "` in " + fmt(in.seconds, 1) + " s from " + in.data_dir +
                   "; every picture on this page is embedded, the page needs no other file.");
    if (Status st = render_section(page, in); !st) return st.error();
    for (const PipelineRun& run : in.pipelines)
        if (Status st = pipeline_section(page, run); !st) return st.error();
    if (in.animation)
        if (Status st = animation_section(page, *in.animation); !st) return st.error();
    if (Status st = colour_section(page, in); !st) return st.error();
    formats_section(page, in);
    return page.str();
}

}  // namespace imgtool::cli::demo_page
