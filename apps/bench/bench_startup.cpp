// Process-level start-up and one-shot command timings (see bench_startup.hpp).
#include "apps/bench/bench_startup.hpp"

#include "apps/bench/bench_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "codec/jpeg/jpeg_encoder.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_io.hpp"

extern char** environ;

namespace imgtool::bench {

namespace {

namespace fs = std::filesystem;

std::string joined(const std::vector<std::string>& argv) {
    std::string s;
    for (const std::string& a : argv) s += (s.empty() ? "" : " ") + a;
    return s;
}


}  // namespace

std::vector<std::string> startup_reference_programs() { return {"djpeg", "convert", "oiiotool"}; }

Result<Report> run_startup_bench(const StartupBenchOptions& options) {
    std::error_code ec;
    const std::string self = fs::read_symlink("/proc/self/exe", ec).string();
    if (ec) return make_error(ErrorKind::unreadable, "cannot find the imgtool executable", "/proc/self/exe");
    auto photo = read_image(options.image);
    if (!photo) return photo.error();
    if (photo->type() != SampleType::uint8 || photo->channels() != 3) {
        return make_error(ErrorKind::invalid_argument, "the start-up bench needs an 8-bit RGB photo",
                          options.image);
    }

    Scratch scratch;
    std::string templ = (fs::temp_directory_path(ec) / "imgtool-startup-XXXXXX").string();
    if (!::mkdtemp(templ.data())) {
        return make_error(ErrorKind::write_failed, "cannot create a scratch folder", templ);
    }
    scratch.dir = templ;
    const std::string jpg = (scratch.dir / "photo.jpg").string();
    const std::string big_png = (scratch.dir / "big.png").string();
    const std::string tif = (scratch.dir / "photo.tif").string();
    const std::string out = (scratch.dir / "out.ppm").string();

    codec::JpegEncodeOptions jo;
    jo.quality = 90;
    auto jpeg = codec::encode_jpeg(photo->view(), jo);
    if (!jpeg) return jpeg.error();
    if (auto st = write_file_atomic(jpg, *jpeg); !st) return st.error();
    // The photo tiled 4×4 (3072×2048 for a 768×512 Kodak image): real content at 6 MP.
    auto big = Image::create(photo->width() * 4, photo->height() * 4, 3, SampleType::uint8,
                             photo->color_space());
    if (!big) return big.error();
    for (int y = 0; y < big->height(); ++y) {
        const std::byte* src = photo->row(y % photo->height());
        for (int t = 0; t < 4; ++t) {
            std::copy(src, src + photo->stride_bytes(), big->row(y) + t * photo->stride_bytes());
        }
    }
    if (auto st = write_image(big_png, big->view()); !st) return st.error();
    if (auto st = write_image(tif, photo->view()); !st) return st.error();

    struct Case {
        std::string operation, input;
        std::vector<std::string> ours;
        std::string reference_name;
        std::vector<std::string> reference;
        double target;  // the bound: ms for --version, else time ratio ours / reference
    };
    const std::string size = std::to_string(big->width()) + "x" + std::to_string(big->height());
    const std::vector<Case> cases = {
        {"version", "imgtool --version", {self, "--version"}, "", {}, 30},
        {"decode", fs::path(options.image).stem().string() + ".jpg q90 -> ppm",
         {self, "decode", jpg, out}, "djpeg", {"djpeg", "-outfile", out, jpg}, 3},
        {"convert", size + " png -> ppm", {self, "convert", big_png, out}, "ImageMagick convert",
         {"convert", big_png, out}, 1.5},
        {"convert", fs::path(options.image).stem().string() + ".tif -> ppm (OIIO)",
         {self, "convert", tif, out}, "oiiotool", {"oiiotool", tif, "-o", out}, 0},
    };

    Report report;
    for (const Case& c : cases) {
        auto ours = time_command("imgtool", c.ours, options.runs);
        if (!ours) {
            return make_error(ErrorKind::write_failed, "the command failed: " + joined(c.ours));
        }
        Record r;
        r.area = "startup";
        r.input = c.input;
        r.operation = c.operation;
        r.variant = "process";
        r.measured = *ours;
        r.extra["command"] = joined(c.ours);
        r.extra["min_ms"] = 1e3 * ours->timing.min_s;
        if (!c.reference.empty() && program_on_path(c.reference[0])) {
            if (auto ref = time_command(c.reference_name, c.reference, options.runs)) {
                r.reference = *ref;
                r.extra["reference_command"] = joined(c.reference);
                r.extra["reference_min_ms"] = 1e3 * ref->timing.min_s;
            }
        }
        r.extra["ratio_is"] = "time ours / reference (lower is better)";
        if (c.target > 0) {
            r.extra[c.reference.empty() ? "target_ms_max" : "target_ratio_max"] = c.target;
            const double got = c.reference.empty() ? ours->value
                                                   : (r.reference ? *r.ratio() : -1);
            if (got >= 0) r.extra["meets_target"] = got <= c.target;
        }
        report.add(std::move(r));
    }
    return report;
}

}  // namespace imgtool::bench
