// Annotated panels of `imgtool demo NAME`: rendered tiles side by side in a grid, a title bar
// on top and a caption under every tile, in the 5×7 font of apps/label_font.hpp, written as an
// 8-bit sRGB PNG from the linear float renders (IEC 61966-2-1 encoding of color/transfer.hpp,
// as `imgtool render` writes its PNGs), atomically and verified (apps/image_formats.hpp).
//
// Layout: every grid cell is as wide as the widest tile and as high as the highest tile of its
// row; a tile sits at the top-left of its cell, its caption (wrapped to the cell's width at 6
// pixels a character) below it; `gap` pixels between cells and around the grid.
#pragma once

#include <string>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::cli {

struct PanelTile {
    Image image;          // linear RGB or RGBA, float32 (alpha is ignored) or uint8 sRGB
    std::string label;    // drawn into the tile's top-left corner at 2×, on a dark box ("" none)
    std::string caption;  // under the tile, wrapped; '\n' starts a new line
};

struct PanelOptions {
    std::string title;     // the title bar, at 2×
    std::string subtitle;  // under the title at 1×, wrapped to the panel's width
    int columns = 0;       // tiles per row; 0: all in one row
    int gap = 8;
};

// The panel as linear float RGB. Errors for no tiles or a tile that is not RGB(A) uint8/float.
Result<Image> compose_panel(const std::vector<PanelTile>& tiles, const PanelOptions& options);

// A float32 linear RGB(A) image as 8-bit sRGB RGB; uint8 images are copied as they are (their
// samples taken as already encoded; grey is kept grey).
Result<Image> to_srgb8(ConstImageView image);

// to_srgb8, then a PNG written atomically (temporary file, fsync, rename) and read back.
Status save_srgb_png(const std::string& path, ConstImageView image);

// A width × height float32 linear RGB image filled with one colour.
Result<Image> solid_image(int width, int height, float r, float g, float b);

}  // namespace imgtool::cli
