// Colour transforms and sample planes of the context coder (detail/context_planes.hpp).
#include "codec/lossless/detail/context_planes.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>

#include "codec/lossless/detail/context_model.hpp"

namespace imgtool::codec::ctx {

namespace {

// One pixel's R, G, B (x[0..2]) to the planes' values and back.
inline void forward(CtxTransform t, int r, int g, int b, int out[3]) {
    switch (t) {
        case CtxTransform::none: out[0] = r, out[1] = g, out[2] = b; return;
        case CtxTransform::subtract_green: out[0] = g, out[1] = r - g, out[2] = b - g; return;
        case CtxTransform::ycocg_r: {
            // YCoCg-R by lifting (Malvar & Sullivan, JVT-I014): exactly invertible in integers.
            const int co = r - b, t0 = b + (co >> 1), cg = g - t0;
            out[0] = t0 + (cg >> 1), out[1] = co, out[2] = cg;
            return;
        }
    }
}
inline void inverse(CtxTransform t, int p0, int p1, int p2, int rgb[3]) {
    switch (t) {
        case CtxTransform::none: rgb[0] = p0, rgb[1] = p1, rgb[2] = p2; return;
        case CtxTransform::subtract_green: rgb[1] = p0, rgb[0] = p1 + p0, rgb[2] = p2 + p0; return;
        case CtxTransform::ycocg_r: {
            const int t0 = p0 - (p2 >> 1), g = p2 + t0, b = t0 - (p1 >> 1);
            rgb[0] = b + p1, rgb[1] = g, rgb[2] = b;
            return;
        }
    }
}

int sample(ConstImageView img, int x, int y, int c) {
    return img.type() == SampleType::uint16 ? int(img.row_as<std::uint16_t>(y)[std::size_t(x) * std::size_t(img.channels()) + std::size_t(c)])
                                            : int(img.row_as<std::uint8_t>(y)[std::size_t(x) * std::size_t(img.channels()) + std::size_t(c)]);
}

}  // namespace

Result<Planes> empty_planes(int width, int height, int channels, int bits, CtxTransform transform) {
    Planes p;
    p.width = width, p.height = height, p.channels = channels, p.maxval = (1 << bits) - 1;
    for (int c = 0; c < channels; ++c) {
        const bool difference = transform != CtxTransform::none && (c == 1 || c == 2);
        p.lo[std::size_t(c)] = difference ? -p.maxval : 0;
        p.hi[std::size_t(c)] = p.maxval;
    }
    const std::uint64_t n = std::uint64_t(channels) * std::uint64_t(height + 1) * std::uint64_t(width + 2);
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(std::int32_t) / 2) {
        return make_error(ErrorKind::limit_exceeded, "ctx: image too large for the sample planes");
    }
    p.data.assign(std::size_t(n), 0);
    return p;
}

Result<Planes> to_planes(ConstImageView image, CtxTransform transform) {
    const int C = image.channels();
    auto p = empty_planes(image.width(), image.height(), C, image.type() == SampleType::uint16 ? 16 : 8, transform);
    if (!p) return p;
    for (int y = 0; y < image.height(); ++y) {
        std::int32_t* rows[4] = {};
        for (int c = 0; c < C; ++c) rows[c] = p->row(c, y);
        for (int x = 0; x < image.width(); ++x) {
            if (C >= 3) {
                int v[3] = {};
                forward(transform, sample(image, x, y, 0), sample(image, x, y, 1), sample(image, x, y, 2), v);
                rows[0][x] = v[0], rows[1][x] = v[1], rows[2][x] = v[2];
                if (C == 4) rows[3][x] = sample(image, x, y, 3);
            } else {
                for (int c = 0; c < C; ++c) rows[c][x] = sample(image, x, y, c);
            }
        }
    }
    return p;
}

Result<Image> from_planes(const Planes& p, CtxTransform transform, SampleType type, const ImageLimits& limits) {
    auto img = Image::create(p.width, p.height, p.channels, type, ColorSpace::unknown, limits);
    if (!img) return img;
    const int C = p.channels;
    for (int y = 0; y < p.height; ++y) {
        const std::int32_t* rows[4] = {};
        for (int c = 0; c < C; ++c) rows[c] = p.row(c, y);
        auto put = [&](int x, int c, int v) {
            if (type == SampleType::uint16) {
                img->row_as<std::uint16_t>(y)[std::size_t(x) * std::size_t(C) + std::size_t(c)] = static_cast<std::uint16_t>(v);
            } else {
                img->row_as<std::uint8_t>(y)[std::size_t(x) * std::size_t(C) + std::size_t(c)] = static_cast<std::uint8_t>(v);
            }
        };
        for (int x = 0; x < p.width; ++x) {
            if (C >= 3) {
                int rgb[3] = {};
                inverse(transform, rows[0][x], rows[1][x], rows[2][x], rgb);
                for (int c = 0; c < 3; ++c) {
                    // Planes decoded from a damaged stream can hold combinations that no RGB
                    // triple gives; they must not wrap into valid-looking samples silently.
                    if (rgb[c] < 0 || rgb[c] > p.maxval) {
                        return make_error(ErrorKind::corrupt_data, "ctx: decoded colour outside the sample range at pixel (" +
                                                                       std::to_string(x) + ", " + std::to_string(y) + ")");
                    }
                    put(x, c, rgb[c]);
                }
                if (C == 4) put(x, 3, rows[3][x]);
            } else {
                for (int c = 0; c < C; ++c) put(x, c, rows[c][x]);
            }
        }
    }
    return img;
}

CtxTransform choose_transform(ConstImageView image) {
    CtxTransform best = CtxTransform::subtract_green;
    if (image.channels() < 3 || image.height() < 2) return best;
    std::uint64_t best_cost = std::numeric_limits<std::uint64_t>::max();
    for (CtxTransform t : {CtxTransform::subtract_green, CtxTransform::ycocg_r, CtxTransform::none}) {
        std::uint64_t cost = 0;
        for (int y = 1; y < image.height(); y += 8) {
            int left[3] = {}, upleft[3] = {};
            forward(t, sample(image, 0, y, 0), sample(image, 0, y, 1), sample(image, 0, y, 2), left);
            forward(t, sample(image, 0, y - 1, 0), sample(image, 0, y - 1, 1), sample(image, 0, y - 1, 2), upleft);
            for (int x = 1; x < image.width(); ++x) {
                int cur[3] = {}, up[3] = {};
                forward(t, sample(image, x, y, 0), sample(image, x, y, 1), sample(image, x, y, 2), cur);
                forward(t, sample(image, x, y - 1, 0), sample(image, x, y - 1, 1), sample(image, x, y - 1, 2), up);
                for (int c = 0; c < 3; ++c) cost += std::uint64_t(std::abs(cur[c] - med(left[c], up[c], upleft[c])));
                std::copy(cur, cur + 3, left);
                std::copy(up, up + 3, upleft);
            }
        }
        if (cost < best_cost) best_cost = cost, best = t;
    }
    return best;
}

}  // namespace imgtool::codec::ctx
