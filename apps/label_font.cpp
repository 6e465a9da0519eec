// The 5×7 font of label_font.hpp and the label drawing.
#include "apps/label_font.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace imgtool::cli::font {
namespace {

using Pattern = std::array<const char*, 7>;

// Printable ASCII 32..126 in order, each row five columns, '#' set. Capitals and digits are the
// glyphs the gamut diagram drew before they moved here; the rest follow the HD44780 character
// ROM's 5×7 shapes; g, p, q and y are drawn two rows lower (glyph_drop), their tails in the
// line's two blank rows.
constexpr Pattern kPatterns[95] = {
    {".....", ".....", ".....", ".....", ".....", ".....", "....."},  // space
    {"..#..", "..#..", "..#..", "..#..", "..#..", ".....", "..#.."},  // !
    {".#.#.", ".#.#.", ".#.#.", ".....", ".....", ".....", "....."},  // "
    {".#.#.", ".#.#.", "#####", ".#.#.", "#####", ".#.#.", ".#.#."},  // #
    {"..#..", ".####", "#.#..", ".###.", "..#.#", "####.", "..#.."},  // $
    {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"},  // %
    {".##..", "#..#.", "#.#..", ".#...", "#.#.#", "#..#.", ".##.#"},  // &
    {"..#..", "..#..", ".#...", ".....", ".....", ".....", "....."},  // '
    {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."},  // (
    {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."},  // )
    {".....", "..#..", "#.#.#", ".###.", "#.#.#", "..#..", "....."},  // *
    {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."},  // +
    {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."},  // ,
    {".....", ".....", ".....", "#####", ".....", ".....", "....."},  // -
    {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."},  // .
    {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."},  // /
    {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."},  // 0
    {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."},  // 1
    {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"},  // 2
    {"####.", "....#", "....#", ".###.", "....#", "....#", "####."},  // 3
    {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."},  // 4
    {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."},  // 5
    {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."},  // 6
    {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."},  // 7
    {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."},  // 8
    {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."},  // 9
    {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."},  // :
    {".....", ".##..", ".##..", ".....", ".##..", "..#..", ".#..."},  // ;
    {"...#.", "..#..", ".#...", "#....", ".#...", "..#..", "...#."},  // <
    {".....", ".....", "#####", ".....", "#####", ".....", "....."},  // =
    {".#...", "..#..", "...#.", "....#", "...#.", "..#..", ".#..."},  // >
    {".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#.."},  // ?
    {".###.", "#...#", "....#", ".##.#", "#.#.#", "#.#.#", ".###."},  // @
    {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"},  // A
    {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."},  // B
    {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."},  // C
    {"####.", "#...#", "#...#", "#...#", "#...#", "#...#", "####."},  // D
    {"#####", "#....", "#....", "####.", "#....", "#....", "#####"},  // E
    {"#####", "#....", "#....", "####.", "#....", "#....", "#...."},  // F
    {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"},  // G
    {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"},  // H
    {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."},  // I
    {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."},  // J
    {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"},  // K
    {"#....", "#....", "#....", "#....", "#....", "#....", "#####"},  // L
    {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"},  // M
    {"#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#", "#...#"},  // N
    {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."},  // O
    {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."},  // P
    {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"},  // Q
    {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"},  // R
    {".####", "#....", "#....", ".###.", "....#", "....#", "####."},  // S
    {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."},  // T
    {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."},  // U
    {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."},  // V
    {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."},  // W
    {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"},  // X
    {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."},  // Y
    {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"},  // Z
    {".###.", ".#...", ".#...", ".#...", ".#...", ".#...", ".###."},  // [
    {".....", "#....", ".#...", "..#..", "...#.", "....#", "....."},  // backslash
    {".###.", "...#.", "...#.", "...#.", "...#.", "...#.", ".###."},  // ]
    {"..#..", ".#.#.", "#...#", ".....", ".....", ".....", "....."},  // ^
    {".....", ".....", ".....", ".....", ".....", ".....", "#####"},  // _
    {".#...", "..#..", "...#.", ".....", ".....", ".....", "....."},  // `
    {".....", ".....", ".###.", "....#", ".####", "#...#", ".####"},  // a
    {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "####."},  // b
    {".....", ".....", ".###.", "#....", "#....", "#...#", ".###."},  // c
    {"....#", "....#", ".##.#", "#..##", "#...#", "#...#", ".####"},  // d
    {".....", ".....", ".###.", "#...#", "#####", "#....", ".###."},  // e
    {"..##.", ".#..#", ".#...", "###..", ".#...", ".#...", ".#..."},  // f
    {".####", "#...#", "#...#", "#..##", ".##.#", "....#", ".###."},  // g (drawn 2 rows lower: a descender)
    {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "#...#"},  // h
    {"..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###."},  // i
    {"...#.", ".....", "..##.", "...#.", "...#.", "#..#.", ".##.."},  // j
    {"#....", "#....", "#..#.", "#.#..", "##...", "#.#..", "#..#."},  // k
    {".##..", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."},  // l
    {".....", ".....", "##.#.", "#.#.#", "#.#.#", "#...#", "#...#"},  // m
    {".....", ".....", "#.##.", "##..#", "#...#", "#...#", "#...#"},  // n
    {".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###."},  // o
    {"####.", "#...#", "#...#", "#...#", "####.", "#....", "#...."},  // p (drawn 2 rows lower: a descender)
    {".####", "#...#", "#...#", "#...#", ".####", "....#", "....#"},  // q (drawn 2 rows lower: a descender)
    {".....", ".....", "#.##.", "##..#", "#....", "#....", "#...."},  // r
    {".....", ".....", ".###.", "#....", ".###.", "....#", "####."},  // s
    {".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."},  // t
    {".....", ".....", "#...#", "#...#", "#...#", "#..##", ".##.#"},  // u
    {".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#.."},  // v
    {".....", ".....", "#...#", "#...#", "#.#.#", "#.#.#", ".#.#."},  // w
    {".....", ".....", "#...#", ".#.#.", "..#..", ".#.#.", "#...#"},  // x
    {"#...#", "#...#", "#...#", "#..##", ".##.#", "....#", ".###."},  // y (drawn 2 rows lower: a descender)
    {".....", ".....", "#####", "...#.", "..#..", ".#...", "#####"},  // z
    {"...#.", "..#..", "..#..", ".#...", "..#..", "..#..", "...#."},  // {
    {"..#..", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."},  // |
    {".#...", "..#..", "..#..", "...#.", "..#..", "..#..", ".#..."},  // }
    {".....", ".....", ".#...", "#.#.#", "...#.", ".....", "....."},  // ~
};

constexpr std::array<std::uint8_t, 7> bits(const Pattern& p) {
    std::array<std::uint8_t, 7> rows{};
    for (std::size_t r = 0; r < 7; ++r) {
        unsigned v = 0;
        for (int c = 0; c < 5; ++c) v = (v << 1) | (p[r][c] == '#' ? 1u : 0u);
        rows[r] = std::uint8_t(v);
    }
    return rows;
}

constexpr std::array<std::array<std::uint8_t, 7>, 95> make_font() {
    std::array<std::array<std::uint8_t, 7>, 95> f{};
    for (std::size_t i = 0; i < 95; ++i) f[i] = bits(kPatterns[i]);
    return f;
}

constexpr auto kFont = make_font();
static_assert(kFont['A' - 32][0] == 14 && kFont['A' - 32][3] == 31, "A: .###. / #####");

}  // namespace

const std::array<std::uint8_t, 7>& glyph(char c) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 32 || u > 126) return kFont['?' - 32];
    return kFont[u - 32];
}

int glyph_drop(char c) { return c == 'g' || c == 'p' || c == 'q' || c == 'y' ? 2 : 0; }

std::string printable(std::string_view text, bool uppercase) {
    std::string s;
    s.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        const auto u = static_cast<unsigned char>(text[i]);
        if (u == '\n') {
            s += '\n';
        } else if (u >= 0x80) {
            // One '?' per UTF-8 character: skip its continuation bytes (10xxxxxx).
            s += '?';
            while (i + 1 < text.size() && (static_cast<unsigned char>(text[i + 1]) & 0xC0) == 0x80) ++i;
        } else if (u < 32 || u > 126) {
            s += '?';
        } else {
            s += uppercase && u >= 'a' && u <= 'z' ? char(u - 'a' + 'A') : char(u);
        }
    }
    return s;
}

namespace {

// Lines, the length of the longest in drawn characters, and the deepest descender of the last.
struct Extent {
    int lines = 1, longest = 0, last_drop = 0;
};
Extent extent(std::string_view text) {
    const std::string s = printable(text);
    Extent e;
    int current = 0;
    for (char c : s) {
        if (c == '\n') {
            ++e.lines;
            current = 0;
            e.last_drop = 0;
        } else {
            e.longest = std::max(e.longest, ++current);
            e.last_drop = std::max(e.last_drop, glyph_drop(c));
        }
    }
    return e;
}

}  // namespace

int text_width(std::string_view text, int scale) {
    const int n = extent(text).longest;
    return n == 0 ? 0 : (n * kAdvance - 1) * scale;
}

int text_height(std::string_view text, int scale) {
    if (text.empty()) return 0;
    const Extent e = extent(text);
    return ((e.lines - 1) * kLinePitch + kGlyphHeight + e.last_drop) * scale;
}

std::string wrap_text(std::string_view text, int max_chars) {
    max_chars = std::max(max_chars, 1);
    std::string out;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t nl = text.find('\n', start);
        const std::string_view para = text.substr(start, nl == std::string_view::npos ? text.npos : nl - start);
        std::string line;
        std::size_t i = 0;
        while (i < para.size()) {
            while (i < para.size() && para[i] == ' ') ++i;
            std::size_t j = i;
            while (j < para.size() && para[j] != ' ') ++j;
            std::string_view word = para.substr(i, j - i);
            i = j;
            if (word.empty()) break;
            while (!word.empty()) {
                const std::size_t need = line.empty() ? word.size() : line.size() + 1 + word.size();
                if (need <= std::size_t(max_chars)) {
                    if (!line.empty()) line += ' ';
                    line += word;
                    word = {};
                } else if (line.empty()) {  // a word longer than a line: cut it
                    line = std::string(word.substr(0, std::size_t(max_chars)));
                    word.remove_prefix(std::size_t(max_chars));
                    out += line + '\n';
                    line.clear();
                } else {
                    out += line + '\n';
                    line.clear();
                }
            }
        }
        out += line;
        if (nl == std::string_view::npos) break;
        out += '\n';
        start = nl + 1;
    }
    return out;
}

LabelRect label_rect(int x, int y, std::string_view text, const LabelStyle& style) {
    const int scale = std::max(style.scale, 1);
    LabelRect r{x, y, text_width(text, scale), text_height(text, scale)};
    if (style.box) {
        r.x -= style.padding;
        r.y -= style.padding;
        r.width += 2 * style.padding;
        r.height += 2 * style.padding;
    }
    return r;
}

namespace {

template <class T>
void blend_pixel(ImageView image, int x, int y, const std::array<float, 4>& c) {
    if (x < 0 || y < 0 || x >= image.width() || y >= image.height()) return;
    const float a = std::clamp(c[3], 0.0f, 1.0f);
    if (a <= 0) return;
    T* p = image.row_as<T>(y) + std::size_t(x) * std::size_t(image.channels());
    for (int k = 0; k < 3; ++k) {
        if constexpr (std::is_same_v<T, float>) {
            p[k] += (c[std::size_t(k)] - p[k]) * a;
        } else {
            const float v = float(p[k]) / 255.0f;
            const float out = v + (std::clamp(c[std::size_t(k)], 0.0f, 1.0f) - v) * a;
            p[k] = T(std::lround(std::clamp(out, 0.0f, 1.0f) * 255.0f));
        }
    }
    if (image.channels() == 4) {
        if constexpr (std::is_same_v<T, float>) {
            p[3] += (1.0f - p[3]) * a;
        } else {
            const float v = float(p[3]) / 255.0f;
            p[3] = T(std::lround(std::clamp(v + (1.0f - v) * a, 0.0f, 1.0f) * 255.0f));
        }
    }
}

template <class T>
void draw(ImageView image, int x, int y, std::string_view text, const LabelStyle& style) {
    const int scale = std::max(style.scale, 1);
    if (style.box) {
        const LabelRect r = label_rect(x, y, text, style);
        for (int yy = std::max(r.y, 0); yy < std::min(r.y + r.height, image.height()); ++yy)
            for (int xx = std::max(r.x, 0); xx < std::min(r.x + r.width, image.width()); ++xx)
                blend_pixel<T>(image, xx, yy, style.box_color);
    }
    for_each_text_pixel(text, scale, style.uppercase,
                        [&](int dx, int dy) { blend_pixel<T>(image, x + dx, y + dy, style.color); });
}

}  // namespace

bool draw_label(ImageView image, int x, int y, std::string_view text, const LabelStyle& style) {
    if (image.channels() != 3 && image.channels() != 4) return false;
    if (image.type() == SampleType::float32) {
        draw<float>(image, x, y, text, style);
        return true;
    }
    if (image.type() == SampleType::uint8) {
        draw<std::uint8_t>(image, x, y, text, style);
        return true;
    }
    return false;
}

}  // namespace imgtool::cli::font
