// The area table of `imgtool bench` (see bench_commands.hpp). Each entry binds the area's
// options struct (apps/bench/bench_*.hpp, whose defaults are the defaults --help shows) to CLI11
// and returns the function that runs the area's bench with them.
#include "apps/bench/bench_commands.hpp"

#include <memory>

#include "apps/bench/bench_all.hpp"
#include "apps/bench/bench_codec.hpp"
#include "apps/bench/bench_color.hpp"
#include "apps/bench/bench_io.hpp"
#include "apps/bench/bench_jpeg.hpp"
#include "apps/bench/bench_quantize.hpp"
#include "apps/bench/bench_raster.hpp"
#include "apps/bench/bench_render.hpp"
#include "apps/bench/bench_seq.hpp"
#include "apps/bench/bench_sim.hpp"
#include "apps/bench/bench_startup.hpp"
#include "apps/bench/inputs.hpp"

namespace imgtool::bench {

namespace {

// Each setup keeps the area's options in a shared_ptr: CLI11 fills them while parsing, the
// returned runner (which owns them) reads them.
using Runner = std::function<Result<Report>(int runs)>;

// DIR_OR_FILES and --shard, for the areas that read images.
void add_inputs(CLI::App& sub, std::vector<std::string>& inputs, std::string& shard) {
    sub.add_option("DIR_OR_FILES", inputs, "Images, or folders of images")->required();
    add_shard_option(sub, shard);
}

Runner io_setup(CLI::App& sub) {
    auto o = std::make_shared<IoBenchOptions>();
    auto shard = std::make_shared<std::string>();
    add_inputs(sub, o->inputs, *shard);
    sub.add_option("--formats", o->formats, "Formats to measure")->delimiter(',')->capture_default_str();
    return [o, shard](int runs) -> Result<Report> {
        if (Status st = apply_shard(o->inputs, *shard); !st) return st.error();
        o->timing.runs = runs;
        return run_io_bench(*o);
    };
}

Runner codec_setup(CLI::App& sub) {
    auto lossless_o = std::make_shared<CodecBenchOptions>();
    auto lossy_o = std::make_shared<LossyBenchOptions>();
    auto lossless = std::make_shared<bool>(false), lossy = std::make_shared<bool>(false);
    auto shard = std::make_shared<std::string>();
    auto* lossless_flag = sub.add_flag("--lossless", *lossless, "Lossless chains (the default)");
    sub.add_flag("--lossy", *lossy, "The JPEG codec against libjpeg-turbo")->excludes(lossless_flag);
    // Optional for --lossless (default: data/images and data/synthetic), required for --lossy.
    sub.add_option("DIR_OR_FILES", lossless_o->inputs,
                   "Images, or folders of images (lossless default: data/images data/synthetic)");
    add_shard_option(sub, *shard);
    sub.add_option("--chains", lossless_o->chains, "Lossless: chains to measure")
        ->delimiter(',')
        ->capture_default_str();
    sub.add_option("--references", lossless_o->references,
                   "Lossless: reference coders (those not built in are left out; none = no reference)")
        ->delimiter(',')
        ->check(CLI::IsMember([] {
            auto names = lossless_reference_names();
            names.push_back("none");
            return names;
        }()))
        ->capture_default_str();
    sub.add_option("--qualities", lossy_o->qualities, "Lossy: JPEG qualities")
        ->delimiter(',')
        ->check(CLI::Range(1, 100))
        ->capture_default_str();
    sub.add_option("--subsampling", lossy_o->subsamplings,
                   "Lossy: chroma subsamplings 444, 422, 420, or gray (the luma alone, one component); the first one is plotted")
        ->delimiter(',')
        ->check(CLI::IsMember({"444", "422", "420", "gray"}))
        ->capture_default_str();
    sub.add_option("--plot", lossy_o->plot,
                   "Write a plot as SVG: lossy, the rate-distortion plot (bpp vs PSNR); lossless, bpp vs encode "
                   "and vs decode MP/s per chain and reference, per kind of input");
    // Every object an option writes into is kept alive by the runner (CLI11 stores references).
    return [lossless_o, lossy_o, lossless, lossy, shard](int runs) -> Result<Report> {
        (void)lossless;  // kept for its flag only: --lossless is the default
        if (lossless_o->inputs.empty()) {
            if (*lossy) return make_error(ErrorKind::invalid_argument, "bench codec --lossy: no DIR_OR_FILES given");
            lossless_o->inputs = default_lossless_inputs();
        }
        if (Status st = apply_shard(lossless_o->inputs, *shard); !st) return st.error();
        if (*lossy) {
            lossy_o->inputs = lossless_o->inputs;
            lossy_o->timing.runs = runs;
            // Sub-millisecond codings: at least 20 ms of timed runs, so that the median of a short
            // one is not that of 5 samples (two invocations agreed to 1 % median, 9 % worst row
            // with 15 runs alone; README, JPEG section).
            lossy_o->timing.min_seconds = 0.02;
            return run_lossy_codec_bench(*lossy_o);
        }
        lossless_o->timing.runs = runs;
        lossless_o->plot = lossy_o->plot;
        std::erase(lossless_o->references, "none");
        return run_lossless_codec_bench(*lossless_o);
    };
}

Runner seq_setup(CLI::App& sub) {
    auto o = std::make_shared<SeqBenchOptions>();
    sub.add_option("DIR_OR_FILES", o->inputs, "Frames in order, or a folder")->required();
    sub.add_option("--step", o->step, "Quantizer step of the lossy modes")
        ->check(CLI::Range(1, 255))
        ->capture_default_str();
    sub.add_option("--keyframe-interval", o->keyframe_interval, "A keyframe every N frames")
        ->check(CLI::Range(1, 65535))
        ->capture_default_str();
    return [o](int runs) {
        o->timing.runs = runs;
        return run_seq_bench(*o);
    };
}

Runner render_setup(CLI::App& sub) {
    auto o = std::make_shared<RenderBenchOptions>();
    sub.add_option("--scene-dir", o->scene_dir, "Folder of the example scenes")->capture_default_str();
    sub.add_option("--scenes", o->scenes, "Scenes (file names without .json)")
        ->delimiter(',')
        ->capture_default_str();
    sub.add_option("--width", o->width, "Image width of the AA measurements")
        ->check(CLI::Range(8, 4096))
        ->capture_default_str();
    sub.add_option("--height", o->height, "Image height of the AA measurements")
        ->check(CLI::Range(8, 4096))
        ->capture_default_str();
    sub.add_option("--ref-spp", o->ref_spp, "Samples per pixel of the reference")
        ->check(CLI::Range(1, 65536))
        ->capture_default_str();
    sub.add_option("--threads", o->threads, "Threads (ours and Embree alike)")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
    sub.add_option("--mesh-triangles", o->mesh_triangles, "Triangles of the generated mesh")
        ->check(CLI::Range(100, 20000000))
        ->capture_default_str();
    sub.add_option("--ray-width", o->ray_width, "Image width of the primary-ray throughput")
        ->check(CLI::Range(8, 8192))
        ->capture_default_str();
    sub.add_option("--ray-height", o->ray_height, "Image height of the primary-ray throughput")
        ->check(CLI::Range(8, 8192))
        ->capture_default_str();
    sub.add_option("--adaptive-thresholds", o->adaptive_thresholds, "Thresholds of the adaptive sampler's curve")
        ->delimiter(',')
        ->capture_default_str();
    sub.add_option("--plot", o->plot, "Write render time vs RMSE per scene and AA mode as SVG (log-log)");
    sub.add_flag("--skip-aa", o->skip_aa, "Only the primary-ray throughput");
    sub.add_flag("--skip-rays", o->skip_rays, "Only the AA measurements");
    return [o](int runs) {
        o->timing.runs = runs;
        return run_render_bench(*o);
    };
}

Runner raster_setup(CLI::App& sub) {
    auto o = std::make_shared<RasterBenchOptions>();
    sub.add_option("--bunny", o->bunny, "OBJ mesh of the first measurement")->capture_default_str();
    sub.add_option("--width", o->width, "Frame width")->check(CLI::Range(8, 8192))->capture_default_str();
    sub.add_option("--height", o->height, "Frame height")->check(CLI::Range(8, 8192))->capture_default_str();
    sub.add_option("--threads", o->threads, "Threads of imgtool and llvmpipe alike (0 = all cores)")
        ->check(CLI::Range(0, 256))
        ->capture_default_str();
    sub.add_option("--mesh-triangles", o->mesh_triangles, "Triangles of the generated mesh")
        ->check(CLI::Range(100, 20000000))
        ->capture_default_str();
    sub.add_flag("--skip-bunny", o->skip_bunny, "No bunny");
    sub.add_flag("--skip-mesh", o->skip_mesh, "No generated mesh");
    sub.add_flag("--skip-fill", o->skip_fill, "No fill-rate rows (textured, blended full-screen quads)");
    sub.add_option("--save", o->save_dir, "Folder to write both renders of each mesh to (PNG)");
    return [o](int runs) {
        o->timing.runs = runs;
        return run_raster_bench(*o);
    };
}

Runner sim_setup(CLI::App& sub) {
    auto o = std::make_shared<SimBenchOptions>();
    sub.add_option("--integrators", o->integrators, "Integrators to measure")
        ->delimiter(',')
        ->check(CLI::IsMember({"euler", "symplectic", "rk4"}))
        ->capture_default_str();
    sub.add_option("--steps", o->steps, "Steps dt in seconds")
        ->delimiter(',')
        ->check(CLI::Range(1e-6, 1.0))
        ->capture_default_str();
    sub.add_option("--energy-steps", o->energy_steps, "Steps of the energy-drift (and timing) run")
        ->check(CLI::Range(1, 10000000))
        ->capture_default_str();
    return [o](int runs) {
        o->timing.runs = runs;
        return run_sim_bench(*o);
    };
}

Runner color_setup(CLI::App& sub) {
    auto o = std::make_shared<ColorBenchOptions>();
    auto shard = std::make_shared<std::string>();
    add_inputs(sub, o->inputs, *shard);
    sub.add_option("--ocio-config", o->ocio_config, "OpenColorIO config (default: $OCIO, else the shipped one)");
    return [o, shard](int runs) -> Result<Report> {
        if (Status st = apply_shard(o->inputs, *shard); !st) return st.error();
        o->timing.runs = runs;
        return run_color_bench(*o);
    };
}

Runner quantize_setup(CLI::App& sub) {
    auto o = std::make_shared<QuantizeBenchOptions>();
    auto shard = std::make_shared<std::string>();
    add_inputs(sub, o->inputs, *shard);
    sub.add_option("--colors", o->colors, "Palette sizes (2-256)")
        ->delimiter(',')
        ->check(CLI::Range(2, 256))
        ->capture_default_str();
    sub.add_option("--methods", o->methods, "Methods to measure")
        ->delimiter(',')
        ->check(CLI::IsMember({"kmeans", "median-cut", "octree", "popularity"}))
        ->capture_default_str();
    sub.add_option("--dithers", o->dithers, "Dither modes to measure")
        ->delimiter(',')
        ->check(CLI::IsMember({"none", "fs", "bayer4", "bayer8"}))
        ->capture_default_str();
    sub.add_option("--liq-speeds", o->liq_speeds, "libimagequant speeds (1-10)")
        ->delimiter(',')
        ->check(CLI::Range(1, 10))
        ->capture_default_str();
    sub.add_option("--threads", o->threads, "imgtool threads (0 = all cores)")
        ->check(CLI::Range(0, 256))
        ->capture_default_str();
    return [o, shard](int runs) -> Result<Report> {
        if (Status st = apply_shard(o->inputs, *shard); !st) return st.error();
        o->timing.runs = runs;
        return run_quantize_bench(*o);
    };
}

Runner startup_setup(CLI::App& sub) {
    auto o = std::make_shared<StartupBenchOptions>();
    sub.add_option("--image", o->image, "8-bit RGB photograph the commands work on")->capture_default_str();
    return [o](int runs) {
        o->runs = runs;
        return run_startup_bench(*o);
    };
}

}  // namespace

std::vector<AreaCommand> area_commands() {
    return {
        {"io",
         "Read/write megapixels per second per file format (PNG by libpng, PNM by imgtool, the rest "
         "through the OpenImageIO module), libpng as reference for PNG",
         {"imgtool bench io data/images", "imgtool bench io data/images/kodim01.png --formats png,exr --json",
          "imgtool bench io data/images --csv io.csv", "imgtool bench io data/images --shard 0/2"},
         5,
         io_setup},
        {"codec",
         "Codec chains: bits per pixel and encode/decode MP/s, with libpng (levels 6, 9), QOI, zlib, "
         "JPEG-LS (CharLS), lossless WebP and JPEG XL in the same run, per image and mean per kind "
         "(photos, synthetic); --lossy: JPEG against libjpeg-turbo (bpp, PSNR, SSIM, MP/s, BD-rate, RD plot)",
         {"imgtool bench codec --lossless", "imgtool bench codec --lossless data/images --plot lossless.svg",
          "imgtool bench codec --lossless data/images --chains lossless,diff+huffman --json",
          "imgtool bench codec --lossy data/images --plot rd.svg",
          "imgtool bench codec --lossy data/images/kodim01.png --qualities 75 --subsampling 420 --csv jpeg.csv"},
         5,
         codec_setup},
        {"seq",
         "Frame sequences: lossless, open- and closed-loop lossy; bits per pixel, MP/s and the "
         "per-frame error (drift)",
         {"imgtool bench seq data/sequence --step 8"},
         5,
         seq_setup},
        {"render",
         "Ray tracer: time and RMSE per AA mode and sample count; primary-ray Mrays/s with Embree in "
         "the same run",
         {"imgtool bench render", "imgtool bench render --scenes whitted --width 320 --height 240",
          "imgtool bench render --skip-aa --mesh-triangles 500000 --json"},
         5,
         render_setup},
        {"raster",
         "Rasterizer: frame time, triangles/s and fragments/s on the bunny and a 2M-triangle mesh "
         "(Gouraud, one light, depth test, culling), with Mesa's llvmpipe (OSMesa) on the same frames "
         "and threads",
         {"imgtool bench raster", "imgtool bench raster --threads 1 --json",
          "imgtool bench raster --skip-mesh --save out"},
         5,
         raster_setup},
        {"sim",
         "Scene simulation: explicit Euler, symplectic Euler and RK4 per step dt — ns per step, "
         "position error of a projectile and of a mass on a spring against their closed forms, energy "
         "drift of the spring over 10^4 steps",
         {"imgtool bench sim", "imgtool bench sim --integrators rk4 --steps 0.01,0.005 --json",
          "imgtool bench sim --csv sim.csv"},
         5,
         sim_setup},
        {"color",
         "Colour conversions of 8-bit sRGB images (linear, XYZ, Lab): MP/s and max error, with "
         "OpenColorIO and lcms2 in the same run",
         {"imgtool bench color data/images", "imgtool bench color data/images/kodim01.png --json",
          "imgtool bench color data/images --runs 11 --csv color.csv"},
         5,
         color_setup},
        {"quantize",
         "Colour quantization: PSNR, mean ΔE00 and time per method, colour count and dithering, with "
         "libimagequant (speeds 1, 4, 10) in the same run",
         {"imgtool bench quantize data/images", "imgtool bench quantize data/images --colors 256,64,16 --json",
          "imgtool bench quantize data/images/kodim01.png --methods kmeans --dithers none --csv q.csv"},
         5,
         quantize_setup},
        {"startup",
         "Whole-process time of one-shot commands (--version, decode JPEG to PPM, convert PNG to PPM) "
         "against djpeg, ImageMagick and oiiotool in the same run",
         {"imgtool bench startup", "imgtool bench startup --json"},
         11,
         startup_setup},
    };
}

}  // namespace imgtool::bench
