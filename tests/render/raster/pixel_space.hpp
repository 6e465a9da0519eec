// What the Context tests share: pixel access in GL window coordinates and an orthographic
// pixel-space set-up (object coordinates = window coordinates).
#pragma once

#include "render/raster/context.hpp"

namespace imgtool::render::raster::test {

// Pixel (x, y) in GL window coordinates (y from the bottom) of an RGBA float image.
inline const float* px(const Image& img, int x, int y) {
    return img.row_as<float>(img.height() - 1 - y) + 4 * x;
}

// glOrtho(0, W, 0, H, −1, 1) over the whole window, identity modelview, colour and depth
// cleared (colour to transparent black).
inline void pixel_space(Context& gl) {
    gl.viewport(0, 0, gl.width(), gl.height());
    gl.matrix_mode(MatrixMode::projection);
    gl.load_identity();
    gl.ortho(0, gl.width(), 0, gl.height(), -1, 1);
    gl.matrix_mode(MatrixMode::modelview);
    gl.load_identity();
    gl.clear_color(0, 0, 0, 0);
    gl.clear(color_buffer_bit | depth_buffer_bit);
}

// Pixels with a non-zero red channel.
inline int count_lit(const Image& img) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) n += px(img, x, y)[0] > 0 ? 1 : 0;
    return n;
}

}  // namespace imgtool::render::raster::test
