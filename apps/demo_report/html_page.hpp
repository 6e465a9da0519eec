// A self-contained HTML page for the demo's report (out/demo/index.html): sections with a title,
// the course topic they belong to and one sentence of explanation, tables, and figures whose
// pictures are embedded as data: URIs (RFC 2397; PNG encoded by libpng through
// color/core/image_io.hpp, Base64 of RFC 4648 §4) and whose plots are inline SVG
// (apps/svg_plot.hpp) — so the page needs no other file, no script and no network, and can be
// mailed or moved as one file. Every text is HTML-escaped.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::cli::demo_page {

// Base64 (RFC 4648 §4, with padding) of bytes.
std::string base64(std::span<const std::uint8_t> bytes);

// "data:image/png;base64,..." of an 8-bit image (1–4 channels).
Result<std::string> png_data_uri(ConstImageView image);

struct Picture {
    std::string caption;   // under the picture (escaped)
    std::string data_uri;  // an <img> source, or
    std::string svg;       // an inline SVG element (trusted: made by plot_svg)
    int width = 0;         // display width in CSS pixels (0: natural)
    bool pixelated = false;  // nearest-neighbour scaling, to show single pixels when enlarged
    std::string alt;         // alternative text (default: the caption)
};

struct Table {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;  // cells as text (escaped)
    std::string caption;
    std::vector<bool> numeric;  // per column: right-aligned (default: all but the first)
};

class HtmlPage {
public:
    explicit HtmlPage(std::string title) : title_(std::move(title)) {}

    // A new section: <h2>title</h2>, a line naming the course topic, the sentence.
    void section(std::string_view id, std::string_view title, std::string_view course_topic,
                 std::string_view sentence);
    void paragraph(std::string_view text);
    // A paragraph of trusted markup (the caller escaped what needs it).
    void html(std::string_view markup);
    void table(const Table& table);
    // Pictures side by side (wrapping on narrow screens).
    void pictures(const std::vector<Picture>& pictures);
    // Cards side by side: each a heading, its pictures one above the other, and lines of text.
    struct Card {
        std::string title;
        std::vector<Picture> pictures;
        std::vector<std::string> lines;
    };
    void cards(const std::vector<Card>& cards);

    // The whole document.
    std::string str() const;

private:
    std::string title_;
    std::string body_;
    std::vector<std::pair<std::string, std::string>> toc_;  // id, title
};

// `text` escaped for HTML text and attribute values.
std::string html_escape(std::string_view text);

}  // namespace imgtool::cli::demo_page
