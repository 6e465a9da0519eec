// A 5×7 bitmap font for the labels that imgtool draws into its pictures (the chromaticity
// diagram of `imgtool gamut`, the annotated panels of `imgtool demo NAME`): printable ASCII
// (32..126), one glyph per byte, a 6-pixel advance (one blank column) and a 9-pixel line pitch
// at scale 1; every integer scale multiplies both. Bytes outside printable ASCII (the pieces of
// a UTF-8 character) draw as one '?' per character.
//
// Two levels: for_each_text_pixel() calls back with the set pixels of a text (so a canvas with
// its own blending, such as gamut_diagram.cpp's, draws them itself), and draw_label() writes a
// text with an optional background box into an RGB or RGBA image (uint8 or float samples; the
// colours are given as the image stores them: float as is, uint8 scaled by 255).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "color/core/image.hpp"

namespace imgtool::cli::font {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7;
inline constexpr int kAdvance = 6;     // glyph width + one blank column
inline constexpr int kLinePitch = 9;   // glyph height + two blank rows

// The 7 rows of a glyph, top to bottom, bit 4 = the leftmost column; '?' for a character the
// font does not have. glyph_drop: rows the glyph is drawn below the line's top (2 for the
// descenders g, p, q, y, whose tails use the line's blank rows; else 0).
const std::array<std::uint8_t, 7>& glyph(char c);
int glyph_drop(char c);

// The characters drawn for `text`: a UTF-8 sequence becomes one '?', other bytes below 32 or
// above 126 (except '\n') too; with `uppercase`, letters are drawn as capitals.
std::string printable(std::string_view text, bool uppercase = false);

// Size in pixels of the (multi-line, '\n'-separated) text at `scale`: the widest line times the
// advance minus the trailing blank column; lines · pitch minus the trailing blank rows (those a
// descender of the last line uses count).
int text_width(std::string_view text, int scale = 1);
int text_height(std::string_view text, int scale = 1);

// Calls f(x, y) for every set pixel of `text` drawn with its top-left corner at (0, 0), each
// font pixel a scale × scale block. Lines are separated by '\n'.
template <class F>
void for_each_text_pixel(std::string_view text, int scale, bool uppercase, F&& f) {
    const std::string s = printable(text, uppercase);
    int x = 0, y = 0;
    for (char ch : s) {
        if (ch == '\n') {
            x = 0;
            y += kLinePitch * scale;
            continue;
        }
        const auto& rows = glyph(ch);
        const int drop = glyph_drop(ch);
        for (int r = 0; r < kGlyphHeight; ++r)
            for (int c = 0; c < kGlyphWidth; ++c)
                if (rows[std::size_t(r)] >> (4 - c) & 1)
                    for (int sy = 0; sy < scale; ++sy)
                        for (int sx = 0; sx < scale; ++sx) f(x + c * scale + sx, y + (r + drop) * scale + sy);
        x += kAdvance * scale;
    }
}

// Splits `text` into lines of at most `max_chars` characters at spaces (a longer word is cut);
// existing '\n' are kept. The result joins the lines with '\n'.
std::string wrap_text(std::string_view text, int max_chars);

struct LabelStyle {
    std::array<float, 4> color{1, 1, 1, 1};      // text (alpha: its opacity)
    int scale = 1;
    bool box = true;                               // a background box behind the text
    std::array<float, 4> box_color{0, 0, 0, 0.65f};  // its colour and opacity
    int padding = 2;                               // box margin around the text, in pixels
    bool uppercase = false;
};

// The rectangle a label covers (the box, or the text alone without a box), in image pixels
// before clipping to the image.
struct LabelRect {
    int x = 0, y = 0, width = 0, height = 0;
};

// The rectangle draw_label(…, x, y, text, style) covers: the text's top-left at (x, y), the box
// `padding` pixels larger on every side.
LabelRect label_rect(int x, int y, std::string_view text, const LabelStyle& style);

// Draws `text` (top-left of its first glyph at (x, y), y down from the image's top row) into
// an RGB or RGBA image of uint8 or float samples, blending the box and then the glyph pixels
// over what is there (alpha channel: set to the blend of its value towards 1). Pixels outside
// the image are skipped. Other layouts (grey, uint16) are left untouched; returns false then.
bool draw_label(ImageView image, int x, int y, std::string_view text, const LabelStyle& style = {});

}  // namespace imgtool::cli::font
