// The rasterizer's teaching pictures of `imgtool demo NAME` (issue 14): one annotated panel per
// stage of the OpenGL-1.x pipeline (apps/demo_panel.hpp), drawn with render::raster::Context or
// the scene renderer. The registry below lists them in the order `demo --list` and `demo all`
// use; the demos themselves live in
//   geometry_demos.cpp  clipping, shading, perspective
//   texture_demos.cpp   mipmap, texenv, texgen
//   fragment_demos.cpp  stencil, blend, billboard, accum
//   vector_demo.cpp     vector
// with the helpers they share in demo_util.hpp (raster_demos.cpp).
// Each writes its files into its own folder (DemoOutput): NAME.png, the panel, and where it
// helps a raw tile or another format (mipmap-levels.png, stencil-buffer.png, drawing.svg, …).
// Sizes are small (256-pixel tiles) so that every demo runs in well under a second in Release.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "apps/demo_panel.hpp"
#include "color/core/error.hpp"

namespace imgtool::cli::demos {

struct WrittenFile {
    std::string path;
    std::string what;        // one line: what the file shows
    std::uintmax_t bytes = 0;
    int width = 0, height = 0;  // images only
};

// Where a demo writes (its own folder, created on the first write) and what it wrote. Every
// write is atomic: images through save_srgb_png (image_formats' verified writes), text through
// write_file_atomic (color/core/file_io.hpp).
class DemoOutput {
public:
    explicit DemoOutput(std::string dir) : dir_(std::move(dir)) {}
    const std::string& dir() const { return dir_; }
    std::string path(const std::string& file) const;

    // A float32 linear image as 8-bit sRGB PNG (uint8 images, e.g. grey, as they are).
    Status png(const std::string& file, ConstImageView image, const std::string& what);
    // compose_panel, then png.
    Status panel(const std::string& file, const std::vector<PanelTile>& tiles, const PanelOptions& options,
                 const std::string& what);
    Status text(const std::string& file, std::string_view content, const std::string& what);

    const std::vector<WrittenFile>& files() const { return files_; }

private:
    Status ensure_dir();
    std::string dir_;
    std::vector<WrittenFile> files_;
};

struct DemoEnv {
    std::string data_dir = "data";  // the shipped scenes: DATA/scenes/*.json
};

struct Demo {
    const char* name;
    const char* explanation;  // one line, for --list
    Status (*run)(const DemoEnv& env, DemoOutput& out);
};

// All demos in order.
std::span<const Demo> raster_demos();
const Demo* find_demo(std::string_view name);  // nullptr when there is none of that name

// The demos (one function each).
Status demo_clipping(const DemoEnv&, DemoOutput&);
Status demo_shading(const DemoEnv&, DemoOutput&);
Status demo_perspective(const DemoEnv&, DemoOutput&);
Status demo_mipmap(const DemoEnv&, DemoOutput&);
Status demo_texenv(const DemoEnv&, DemoOutput&);
Status demo_texgen(const DemoEnv&, DemoOutput&);
Status demo_stencil(const DemoEnv&, DemoOutput&);
Status demo_blend(const DemoEnv&, DemoOutput&);
Status demo_billboard(const DemoEnv&, DemoOutput&);
Status demo_accum(const DemoEnv&, DemoOutput&);
Status demo_vector(const DemoEnv&, DemoOutput&);

}  // namespace imgtool::cli::demos
