#include "quantize/paletted_png.hpp"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstring>
#include <numeric>

#include "color/core/file_io.hpp"

namespace imgtool::quantize {

int png_bit_depth(int n) { return n <= 2 ? 1 : n <= 4 ? 2 : n <= 16 ? 4 : 8; }

namespace {

// Everything libpng's callbacks touch lives here, in the caller's frame, so nothing local to
// the function that calls setjmp changes between setjmp and a longjmp (C11 7.13.2.1).
struct PngJob {
    std::vector<std::uint8_t> out;
    char message[256] = {};
    int width = 0, height = 0, depth = 8;
    std::vector<png_color> plte;
    std::vector<png_byte> trns;
    std::vector<png_bytep> rows;  // one byte per pixel; libpng packs them (png_set_packing)
};

void on_error(png_structp png, png_const_charp msg) {
    auto* job = static_cast<PngJob*>(png_get_error_ptr(png));
    std::snprintf(job->message, sizeof job->message, "%s", msg ? msg : "libpng error");
    png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}  // library code never prints
void on_write(png_structp png, png_bytep data, png_size_t length) {
    auto* job = static_cast<PngJob*>(png_get_io_ptr(png));
    job->out.insert(job->out.end(), data, data + length);
}
void on_flush(png_structp) {}

// Only C objects and PODs here: a longjmp back into this frame skips no destructor.
bool run_libpng(PngJob* job) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, job, on_error, on_warning);
    if (!png) {
        std::snprintf(job->message, sizeof job->message, "cannot create the libpng writer");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        std::snprintf(job->message, sizeof job->message, "cannot create the libpng info");
        return false;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_set_write_fn(png, job, on_write, on_flush);
    png_set_IHDR(png, info, png_uint_32(job->width), png_uint_32(job->height), job->depth,
                 PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_PLTE(png, info, job->plte.data(), int(job->plte.size()));
    if (!job->trns.empty())
        png_set_tRNS(png, info, job->trns.data(), int(job->trns.size()), nullptr);
    png_write_info(png, info);
    if (job->depth < 8) png_set_packing(png);
    png_write_image(png, job->rows.data());
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

Result<std::vector<std::uint8_t>> encode_paletted_png(const IndexedImage& image) {
    const int n = image.palette.size();
    if (n < 1 || n > kMaxPaletteSize)
        return make_error(ErrorKind::invalid_argument,
                          "a PNG palette holds 1 to 256 entries, not " + std::to_string(n));
    if (image.width < 1 || image.height < 1 ||
        image.indices.size() != std::size_t(image.width) * std::size_t(image.height))
        return make_error(ErrorKind::invalid_argument, "indexed image of inconsistent size");
    // Translucent entries first (stable), so tRNS ends at the last translucent entry.
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    const auto& e = image.palette.entries;
    if (image.palette.has_alpha)
        std::stable_partition(order.begin(), order.end(), [&](int i) { return e[std::size_t(i)].a < 255; });
    std::vector<std::uint8_t> renumber(static_cast<std::size_t>(n));
    PngJob job;
    job.width = image.width;
    job.height = image.height;
    job.depth = png_bit_depth(n);
    for (int i = 0; i < n; ++i) {
        const Rgba8 c = e[std::size_t(order[std::size_t(i)])];
        renumber[std::size_t(order[std::size_t(i)])] = std::uint8_t(i);
        job.plte.push_back({c.r, c.g, c.b});
        if (image.palette.has_alpha && c.a < 255) job.trns.push_back(c.a);
    }
    std::vector<std::uint8_t> pixels(image.indices.size());
    for (std::size_t i = 0; i < pixels.size(); ++i) {
        if (image.indices[i] >= n)
            return make_error(ErrorKind::invalid_argument, "index beyond the palette");
        pixels[i] = renumber[image.indices[i]];
    }
    for (int y = 0; y < image.height; ++y)
        job.rows.push_back(pixels.data() + std::size_t(y) * std::size_t(image.width));
    if (!run_libpng(&job))
        return make_error(ErrorKind::write_failed, std::string("libpng: ") + job.message);
    return std::move(job.out);
}

Status write_paletted_png(const std::string& path, const IndexedImage& image) {
    auto bytes = encode_paletted_png(image);
    if (!bytes) {
        Error e = bytes.error();
        e.path = path;
        return e;
    }
    return write_file_atomic(path, *bytes);
}

}  // namespace imgtool::quantize
