// Panels of tiles with a title bar and captions (see demo_panel.hpp).
#include "apps/demo_panel.hpp"

#include <algorithm>
#include <cmath>

#include "apps/image_formats.hpp"
#include "apps/label_font.hpp"
#include "color/transfer.hpp"

namespace imgtool::cli {
namespace {

// Linear values: a near-black background, a slightly lighter title bar, light text.
constexpr float kBackground = 0.006f, kTitleBar = 0.025f;
constexpr std::array<float, 4> kTitleInk{1.0f, 1.0f, 1.0f, 1.0f};
constexpr std::array<float, 4> kSubtitleInk{0.55f, 0.62f, 0.7f, 1.0f};
constexpr std::array<float, 4> kCaptionInk{0.72f, 0.72f, 0.72f, 1.0f};
constexpr int kTitleScale = 2;

void fill(ImageView img, int x0, int y0, int w, int h, float v) {
    for (int y = std::max(y0, 0); y < std::min(y0 + h, img.height()); ++y) {
        float* row = img.row_as<float>(y);
        for (int x = std::max(x0, 0); x < std::min(x0 + w, img.width()); ++x)
            for (int k = 0; k < 3; ++k) row[3 * x + k] = v;
    }
}

// Copies a tile (float linear or uint8 sRGB, 3 or 4 channels, or grey) into the panel.
void blit(ImageView dst, int x0, int y0, ConstImageView src) {
    const int ch = src.channels();
    for (int y = 0; y < src.height(); ++y) {
        if (y0 + y < 0 || y0 + y >= dst.height()) continue;
        float* out = dst.row_as<float>(y0 + y);
        for (int x = 0; x < src.width(); ++x) {
            if (x0 + x < 0 || x0 + x >= dst.width()) continue;
            float rgb[3];
            for (int k = 0; k < 3; ++k) {
                const int c = ch >= 3 ? k : 0;  // grey (and grey-alpha) replicated
                if (src.type() == SampleType::float32)
                    rgb[k] = src.row_as<float>(y)[std::size_t(x) * ch + c];
                else
                    rgb[k] = color::srgb_decode(float(src.row_as<std::uint8_t>(y)[std::size_t(x) * ch + c]) / 255.0f);
            }
            for (int k = 0; k < 3; ++k) out[3 * (x0 + x) + k] = rgb[k];
        }
    }
}

}  // namespace

Result<Image> compose_panel(const std::vector<PanelTile>& tiles, const PanelOptions& options) {
    if (tiles.empty()) return make_error(ErrorKind::invalid_argument, "a panel needs at least one tile");
    for (const PanelTile& t : tiles)
        if (t.image.empty() || (t.image.type() != SampleType::float32 && t.image.type() != SampleType::uint8))
            return make_error(ErrorKind::invalid_argument, "panel tiles are float32 or uint8 images");
    const int n = int(tiles.size());
    const int cols = options.columns > 0 ? std::min(options.columns, n) : n;
    const int rows = (n + cols - 1) / cols;
    const int gap = std::max(options.gap, 0);
    int cell_w = 0;
    for (const PanelTile& t : tiles) cell_w = std::max(cell_w, t.image.width());
    const int caption_chars = std::max(cell_w / font::kAdvance, 8);

    // Row heights: the highest tile and the longest caption of the row.
    std::vector<std::string> captions;
    for (const PanelTile& t : tiles) captions.push_back(font::wrap_text(t.caption, caption_chars));
    std::vector<int> tile_h(std::size_t(rows), 0), caption_h(std::size_t(rows), 0);
    for (int i = 0; i < n; ++i) {
        const std::size_t r = std::size_t(i / cols);
        tile_h[r] = std::max(tile_h[r], tiles[std::size_t(i)].image.height());
        caption_h[r] = std::max(caption_h[r], font::text_height(captions[std::size_t(i)]));
    }
    const int width = cols * cell_w + (cols + 1) * gap;
    const std::string subtitle = font::wrap_text(options.subtitle, std::max((width - 2 * gap) / font::kAdvance, 8));
    int title_h = gap;
    if (!options.title.empty()) title_h += font::text_height(options.title, kTitleScale);
    if (!subtitle.empty()) title_h += 6 + font::text_height(subtitle);
    title_h += gap;
    int height = title_h + gap;
    for (int r = 0; r < rows; ++r) height += tile_h[std::size_t(r)] + (caption_h[std::size_t(r)] ? 5 + caption_h[std::size_t(r)] : 0) + gap;

    auto made = Image::create(width, height, 3, SampleType::float32, ColorSpace::linear_srgb);
    if (!made) return made.error();
    Image panel = std::move(*made);
    ImageView v = panel.view();
    fill(v, 0, 0, width, height, kBackground);
    fill(v, 0, 0, width, title_h, kTitleBar);
    font::LabelStyle title_style;
    title_style.box = false;
    title_style.scale = kTitleScale;
    title_style.color = kTitleInk;
    int y = gap;
    if (!options.title.empty()) {
        font::draw_label(v, gap, y, options.title, title_style);
        y += font::text_height(options.title, kTitleScale) + 6;
    }
    if (!subtitle.empty()) {
        font::LabelStyle sub = title_style;
        sub.scale = 1;
        sub.color = kSubtitleInk;
        font::draw_label(v, gap, y, subtitle, sub);
    }

    int row_y = title_h + gap;
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const int i = r * cols + c;
            if (i >= n) break;
            const PanelTile& t = tiles[std::size_t(i)];
            const int x = gap + c * (cell_w + gap);
            blit(v, x, row_y, t.image.view());
            if (!t.label.empty()) {
                font::LabelStyle ls;
                ls.scale = 2;
                ls.padding = 3;
                font::draw_label(v, x + 5, row_y + 5, t.label, ls);
            }
            if (!captions[std::size_t(i)].empty()) {
                font::LabelStyle cs;
                cs.box = false;
                cs.color = kCaptionInk;
                font::draw_label(v, x, row_y + tile_h[std::size_t(r)] + 5, captions[std::size_t(i)], cs);
            }
        }
        row_y += tile_h[std::size_t(r)] + (caption_h[std::size_t(r)] ? 5 + caption_h[std::size_t(r)] : 0) + gap;
    }
    return panel;
}

Result<Image> to_srgb8(ConstImageView image) {
    if (image.type() == SampleType::uint8) return Image::copy_of(image);
    if (image.type() != SampleType::float32 || image.channels() < 3)
        return make_error(ErrorKind::invalid_argument, "expected a float32 RGB(A) image");
    auto made = Image::create(image.width(), image.height(), 3, SampleType::uint8, ColorSpace::srgb);
    if (!made) return made.error();
    const int ch = image.channels();
    for (int y = 0; y < image.height(); ++y) {
        const float* src = image.row_as<float>(y);
        std::uint8_t* dst = made->row_as<std::uint8_t>(y);
        for (int x = 0; x < image.width(); ++x)
            for (int k = 0; k < 3; ++k)
                dst[3 * x + k] = std::uint8_t(std::lround(color::srgb_encode_clamped(src[std::size_t(x) * ch + k]) * 255.0));
    }
    return made;
}

Status save_srgb_png(const std::string& path, ConstImageView image) {
    auto srgb = to_srgb8(image);
    if (!srgb) return srgb.error();
    WriteRequest request;
    request.format = "png";
    return save_image(path, srgb->view(), request);
}

Result<Image> solid_image(int width, int height, float r, float g, float b) {
    auto made = Image::create(width, height, 3, SampleType::float32, ColorSpace::linear_srgb);
    if (!made) return made.error();
    for (int y = 0; y < height; ++y) {
        float* row = made->row_as<float>(y);
        for (int x = 0; x < width; ++x) {
            row[3 * x] = r;
            row[3 * x + 1] = g;
            row[3 * x + 2] = b;
        }
    }
    return made;
}

}  // namespace imgtool::cli
