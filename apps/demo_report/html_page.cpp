#include "apps/demo_report/html_page.hpp"

#include "apps/svg_plot.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::cli::demo_page {

std::string html_escape(std::string_view text) { return xml_escape(text); }

std::string base64(std::span<const std::uint8_t> bytes) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    // Three bytes → four 6-bit digits; the last group padded with '=' (RFC 4648 §4).
    for (; i + 3 <= bytes.size(); i += 3) {
        const std::uint32_t v = std::uint32_t(bytes[i]) << 16 | std::uint32_t(bytes[i + 1]) << 8 | bytes[i + 2];
        out += kAlphabet[v >> 18 & 63];
        out += kAlphabet[v >> 12 & 63];
        out += kAlphabet[v >> 6 & 63];
        out += kAlphabet[v & 63];
    }
    if (const std::size_t rest = bytes.size() - i; rest > 0) {
        std::uint32_t v = std::uint32_t(bytes[i]) << 16;
        if (rest == 2) v |= std::uint32_t(bytes[i + 1]) << 8;
        out += kAlphabet[v >> 18 & 63];
        out += kAlphabet[v >> 12 & 63];
        out += rest == 2 ? kAlphabet[v >> 6 & 63] : '=';
        out += '=';
    }
    return out;
}

Result<std::string> png_data_uri(ConstImageView image) {
    auto png = encode_image(image, "png");
    if (!png) return png.error();
    return "data:image/png;base64," + base64(*png);
}

void HtmlPage::section(std::string_view id, std::string_view title, std::string_view course_topic,
                       std::string_view sentence) {
    // A section ends where the next one starts (or at the end of the page, in str()).
    if (!toc_.empty()) body_ += "</section>\n";
    toc_.emplace_back(std::string(id), std::string(title));
    body_ += "<section id=\"" + html_escape(id) + "\">\n<h2>" + html_escape(title) + "</h2>\n";
    if (!course_topic.empty())
        body_ += "<p class=\"topic\">Course topic: " + html_escape(course_topic) + "</p>\n";
    if (!sentence.empty()) body_ += "<p>" + html_escape(sentence) + "</p>\n";
}

void HtmlPage::paragraph(std::string_view text) { body_ += "<p>" + html_escape(text) + "</p>\n"; }

void HtmlPage::html(std::string_view markup) {
    body_ += markup;
    body_ += "\n";
}

void HtmlPage::table(const Table& t) {
    body_ += "<table>\n";
    if (!t.caption.empty()) body_ += "<caption>" + html_escape(t.caption) + "</caption>\n";
    auto numeric = [&](std::size_t c) { return c < t.numeric.size() ? bool(t.numeric[c]) : c > 0; };
    body_ += "<thead><tr>";
    for (std::size_t c = 0; c < t.header.size(); ++c)
        body_ += std::string(numeric(c) ? "<th class=\"n\">" : "<th>") + html_escape(t.header[c]) + "</th>";
    body_ += "</tr></thead>\n<tbody>\n";
    for (const auto& row : t.rows) {
        body_ += "<tr>";
        for (std::size_t c = 0; c < row.size(); ++c)
            body_ += std::string(numeric(c) ? "<td class=\"n\">" : "<td>") + html_escape(row[c]) + "</td>";
        body_ += "</tr>\n";
    }
    body_ += "</tbody></table>\n";
}

namespace {

std::string figure(const Picture& p) {
    std::string s = "<figure>";
    if (!p.svg.empty()) {
        s += p.svg;
    } else {
        s += "<img src=\"" + p.data_uri + "\" alt=\"" + html_escape(p.alt.empty() ? p.caption : p.alt) + "\"";
        if (p.width > 0) s += " width=\"" + std::to_string(p.width) + "\"";
        if (p.pixelated) s += " class=\"px\"";
        s += ">";
    }
    if (!p.caption.empty()) s += "<figcaption>" + html_escape(p.caption) + "</figcaption>";
    return s + "</figure>\n";
}

}  // namespace

void HtmlPage::pictures(const std::vector<Picture>& pictures) {
    body_ += "<div class=\"row\">\n";
    for (const Picture& p : pictures) body_ += figure(p);
    body_ += "</div>\n";
}

void HtmlPage::cards(const std::vector<Card>& cards) {
    body_ += "<div class=\"row\">\n";
    for (const Card& c : cards) {
        body_ += "<div class=\"card\"><h3>" + html_escape(c.title) + "</h3>\n<div class=\"row\">";
        for (const Picture& p : c.pictures) body_ += figure(p);
        body_ += "</div>";
        for (const std::string& line : c.lines) body_ += "<div class=\"line\">" + html_escape(line) + "</div>";
        body_ += "</div>\n";
    }
    body_ += "</div>\n";
}

std::string HtmlPage::str() const {
    std::string doc =
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
        html_escape(title_) +
        "</title>\n<style>\n"
        "body{font-family:sans-serif;max-width:1400px;margin:1em auto;padding:0 1em;color:#222}\n"
        "h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\n"
        "p.topic{color:#666;font-style:italic;margin:.2em 0}\n"
        "table{border-collapse:collapse;margin:.8em 0;font-size:.9em}\n"
        "caption{text-align:left;font-weight:bold;padding:.3em 0}\n"
        "th,td{border:1px solid #ddd;padding:.2em .5em}th{background:#f3f3f3}\n"
        "td.n,th.n{text-align:right;font-variant-numeric:tabular-nums}\n"
        "div.row{display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start}\n"
        "figure{margin:0}figcaption{font-size:.8em;color:#444;max-width:360px}\n"
        "img.px{image-rendering:pixelated}\nnav a{margin-right:1em}\n"
        "div.card{border:1px solid #ddd;border-radius:4px;padding:6px}\n"
        "div.card h3{font-size:.95em;margin:0 0 4px 0}div.card div.line{font-size:.8em;color:#333}\n"
        "</style>\n</head>\n<body>\n<h1>" +
        html_escape(title_) + "</h1>\n<nav>";
    for (const auto& [id, title] : toc_) doc += "<a href=\"#" + html_escape(id) + "\">" + html_escape(title) + "</a>";
    doc += "</nav>\n" + body_;
    if (!toc_.empty()) doc += "</section>\n";
    return doc + "</body>\n</html>\n";
}

}  // namespace imgtool::cli::demo_page
