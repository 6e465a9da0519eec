// Read/write throughput per format. Each timed run does the operation alone: `read` is
// read_image() of a file already on disk (page cache warm after the warm-up run), `write` is
// write_image() with the atomic temporary-file + rename but without fsync (so the disk's flush
// latency does not swamp the encoder). The libpng reference reads and writes the same PNG
// through png_image_* (simplified API), in the same process.
#include "apps/bench/bench_io.hpp"

#include <png.h>

#include <filesystem>
#include <iostream>

#include "apps/bench/inputs.hpp"
#include "apps/cli.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::bench {

namespace {

namespace fs = std::filesystem;

// The pixels each format gets: its storable type, RGB (alpha dropped) where it has no alpha.
Result<Image> prepare_for(ConstImageView src, const FormatCapabilities& caps) {
    int ch = src.channels();
    if (has_alpha(ch) && !caps.alpha) ch -= 1;
    if (caps.rgb_only) ch = 3;
    if (!caps.gray && ch < 3) ch = 3;
    return convert(src, storable_type(caps, src.type()), ch);
}

// libpng reference: read an 8-bit PNG into the given channel layout. Returns false on error.
bool libpng_read(const std::string& path, int channels, std::vector<std::uint8_t>& buffer) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, path.c_str())) return false;
    image.format = channels == 4 ? PNG_FORMAT_RGBA
                   : channels == 3 ? PNG_FORMAT_RGB
                   : channels == 2 ? PNG_FORMAT_GA
                                   : PNG_FORMAT_GRAY;
    buffer.resize(PNG_IMAGE_SIZE(image));
    bool ok = png_image_finish_read(&image, nullptr, buffer.data(), 0, nullptr) != 0;
    png_image_free(&image);
    return ok;
}

bool libpng_write(const std::string& path, ConstImageView v) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(v.width());
    image.height = png_uint_32(v.height());
    image.format = v.channels() == 4 ? PNG_FORMAT_RGBA
                   : v.channels() == 3 ? PNG_FORMAT_RGB
                   : v.channels() == 2 ? PNG_FORMAT_GA
                                       : PNG_FORMAT_GRAY;
    bool ok = png_image_write_to_file(&image, path.c_str(), 0, v.row(0),
                                      png_int_32(v.stride_bytes()), nullptr) != 0;
    png_image_free(&image);
    return ok;
}

Measurement throughput(const std::string& name, double megapixels, const Timing& t) {
    return {name, "MP/s", megapixels / t.median_s, t};
}

}  // namespace

Result<Report> run_io_bench(const IoBenchOptions& options) {
    auto files = expand_inputs(options.inputs);
    if (!files) return files.error();
    fs::path dir = options.scratch_dir.empty()
                       ? fs::temp_directory_path() / ("imgtool-bench-io-" +
                                                      std::to_string(::getpid()))
                       : fs::path(options.scratch_dir);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
        return make_error(ErrorKind::write_failed, "cannot create scratch folder: " + ec.message(),
                          dir.string());
    }
    Report report;
    cli::Progress progress("bench io", files->size() * options.formats.size());
    Status failure;
    for (const std::string& file : *files) {
        auto src = read_image(file);
        if (!src) {
            failure = src.error();
            break;
        }
        const double mp = double(src->width()) * src->height() / 1e6;
        for (const std::string& format : options.formats) {
            progress.step(fs::path(file).filename().string() + " " + format);
            auto caps = format_capabilities(format);
            if (!caps) {
                failure = caps.error();
                break;
            }
            auto img = prepare_for(src->view(), *caps);
            if (!img) {
                failure = img.error();
                break;
            }
            const std::string path =
                (dir / ("bench." + (format == "jpeg" ? std::string("jpg") : format))).string();
            WriteOptions wopt;
            wopt.fsync = false;
            Status st = write_image(path, img->view(), wopt);
            if (!st) {
                failure = st;
                break;
            }
            const auto file_bytes = fs::file_size(path, ec);
            Record base;
            base.area = "io";
            base.input = file;
            base.variant = caps->name;
            base.extra = {{"width", img->width()},
                          {"height", img->height()},
                          {"channels", img->channels()},
                          {"sample_type", std::string(to_string(img->type()))},
                          {"file_bytes", file_bytes},
                          {"bits_per_pixel", 8.0 * double(file_bytes) / (mp * 1e6)}};

            Record read = base;
            read.operation = "read";
            Status op_error;
            Timing tr = time_operation(
                [&] {
                    auto r = read_image(path);
                    if (!r) op_error = r.error();
                },
                options.timing);
            if (!op_error) {
                failure = op_error;
                break;
            }
            read.measured = throughput("imgtool", mp, tr);

            Record write = base;
            write.operation = "write";
            const std::string out_path = (dir / ("out-" + fs::path(path).filename().string())).string();
            Timing tw = time_operation(
                [&] {
                    Status s = write_image(out_path, img->view(), wopt);
                    if (!s) op_error = s;
                },
                options.timing);
            if (!op_error) {
                failure = op_error;
                break;
            }
            write.measured = throughput("imgtool", mp, tw);

            if (caps->name == "png" && img->type() == SampleType::uint8) {
                std::vector<std::uint8_t> buffer;
                bool ok = true;
                Timing rr = time_operation([&] { ok = ok && libpng_read(path, img->channels(), buffer); },
                                           options.timing);
                const std::string ref_path = (dir / "ref.png").string();
                Timing rw = time_operation([&] { ok = ok && libpng_write(ref_path, img->view()); },
                                           options.timing);
                if (ok) {
                    read.reference = throughput("libpng", mp, rr);
                    write.reference = throughput("libpng", mp, rw);
                    write.extra["reference_file_bytes"] = fs::file_size(ref_path, ec);
                }
            }
            report.add(std::move(read));
            report.add(std::move(write));
        }
        if (!failure) break;
    }
    progress.done();
    if (options.scratch_dir.empty()) fs::remove_all(dir, ec);
    if (!failure) return failure.error();
    return report;
}

}  // namespace imgtool::bench
