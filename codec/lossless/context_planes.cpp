// Colour transforms and sample planes of the context coder (detail/context_planes.hpp).
#include "codec/lossless/detail/context_planes.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <string>

#include "codec/lossless/detail/context_model.hpp"

namespace imgtool::codec::ctx {

namespace {

// One pixel's R, G, B (x[0..2]) to the planes' values and back.
[[gnu::always_inline]] inline void forward(CtxTransform t, int r, int g, int b, int out[3]) {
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
[[gnu::always_inline]] inline void inverse(CtxTransform t, int p0, int p1, int p2, int rgb[3]) {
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

namespace {

// Row loops specialised on the sample type and the transform (the per-pixel switch and type test
// cost a tenth of the decoding time otherwise).
template <class T, CtxTransform Tr>
void image_to_planes(ConstImageView image, Planes& p) {
    const int C = image.channels(), W = image.width();
    for (int y = 0; y < image.height(); ++y) {
        const T* src = image.row_as<T>(y);
        std::int32_t* rows[4] = {};
        for (int c = 0; c < C; ++c) rows[c] = p.row(c, y);
        if (C >= 3) {
            for (int x = 0; x < W; ++x) {
                const T* px = src + std::size_t(x) * std::size_t(C);
                int v[3];
                forward(Tr, px[0], px[1], px[2], v);
                rows[0][x] = v[0], rows[1][x] = v[1], rows[2][x] = v[2];
                if (C == 4) rows[3][x] = px[3];
            }
        } else {
            for (int x = 0; x < W; ++x) {
                for (int c = 0; c < C; ++c) rows[c][x] = src[std::size_t(x) * std::size_t(C) + std::size_t(c)];
            }
        }
    }
}

// Returns the first row with a colour outside the sample range (damaged planes), or −1.
template <class T, CtxTransform Tr>
int planes_to_image(const Planes& p, Image& img, int& bad_x) {
    const int C = p.channels, W = p.width;
    for (int y = 0; y < p.height; ++y) {
        T* dst = img.row_as<T>(y);
        const std::int32_t* rows[4] = {};
        for (int c = 0; c < C; ++c) rows[c] = p.row(c, y);
        if (C >= 3) {
            unsigned outside = 0;
            for (int x = 0; x < W; ++x) {
                int rgb[3];
                inverse(Tr, rows[0][x], rows[1][x], rows[2][x], rgb);
                // Planes decoded from a damaged stream can hold combinations that no RGB triple
                // gives; they must not wrap into valid-looking samples silently.
                outside |= unsigned(rgb[0] | rgb[1] | rgb[2]) > unsigned(p.maxval) ? 1u : 0u;
                T* px = dst + std::size_t(x) * std::size_t(C);
                px[0] = static_cast<T>(rgb[0]), px[1] = static_cast<T>(rgb[1]), px[2] = static_cast<T>(rgb[2]);
                if (C == 4) px[3] = static_cast<T>(rows[3][x]);
            }
            if (outside) {
                for (int x = 0; x < W; ++x) {
                    int rgb[3];
                    inverse(Tr, rows[0][x], rows[1][x], rows[2][x], rgb);
                    if (unsigned(rgb[0] | rgb[1] | rgb[2]) > unsigned(p.maxval)) {
                        bad_x = x;
                        return y;
                    }
                }
            }
        } else {
            for (int x = 0; x < W; ++x) {
                for (int c = 0; c < C; ++c) dst[std::size_t(x) * std::size_t(C) + std::size_t(c)] = static_cast<T>(rows[c][x]);
            }
        }
    }
    return -1;
}

template <class T>
int planes_to_image_t(const Planes& p, CtxTransform t, Image& img, int& bad_x) {
    switch (t) {
        case CtxTransform::subtract_green: return planes_to_image<T, CtxTransform::subtract_green>(p, img, bad_x);
        case CtxTransform::ycocg_r: return planes_to_image<T, CtxTransform::ycocg_r>(p, img, bad_x);
        default: return planes_to_image<T, CtxTransform::none>(p, img, bad_x);
    }
}

template <class T>
void image_to_planes_t(ConstImageView image, CtxTransform t, Planes& p) {
    switch (t) {
        case CtxTransform::subtract_green: return image_to_planes<T, CtxTransform::subtract_green>(image, p);
        case CtxTransform::ycocg_r: return image_to_planes<T, CtxTransform::ycocg_r>(image, p);
        default: return image_to_planes<T, CtxTransform::none>(image, p);
    }
}

}  // namespace

Result<Planes> to_planes(ConstImageView image, CtxTransform transform) {
    const int C = image.channels();
    auto p = empty_planes(image.width(), image.height(), C, image.type() == SampleType::uint16 ? 16 : 8, transform);
    if (!p) return p;
    if (image.type() == SampleType::uint16) {
        image_to_planes_t<std::uint16_t>(image, transform, *p);
    } else {
        image_to_planes_t<std::uint8_t>(image, transform, *p);
    }
    return p;
}

Result<Image> from_planes(const Planes& p, CtxTransform transform, SampleType type, const ImageLimits& limits) {
    auto img = Image::create(p.width, p.height, p.channels, type, ColorSpace::unknown, limits);
    if (!img) return img;
    int bad_x = 0;
    const int bad_y = type == SampleType::uint16 ? planes_to_image_t<std::uint16_t>(p, transform, *img, bad_x)
                                                 : planes_to_image_t<std::uint8_t>(p, transform, *img, bad_x);
    if (bad_y >= 0) {
        return make_error(ErrorKind::corrupt_data, "ctx: decoded colour outside the sample range at pixel (" +
                                                       std::to_string(bad_x) + ", " + std::to_string(bad_y) + ")");
    }
    return img;
}

namespace {

// The sum of |MED residual| of transform Tr over one row (from x = 1) against the row above.
template <class T, CtxTransform Tr>
std::uint64_t row_cost(const T* cur, const T* up, int W, int C) {
    int left[3] = {}, upleft[3] = {};
    forward(Tr, cur[0], cur[1], cur[2], left);
    forward(Tr, up[0], up[1], up[2], upleft);
    std::uint64_t sum = 0;
    for (int x = 1; x < W; ++x) {
        const T* pc = cur + std::size_t(x) * std::size_t(C);
        const T* pu = up + std::size_t(x) * std::size_t(C);
        int v[3] = {}, u[3] = {};
        forward(Tr, pc[0], pc[1], pc[2], v);
        forward(Tr, pu[0], pu[1], pu[2], u);
        for (int c = 0; c < 3; ++c) {
            // MED (A.4.1) as clamp(a + b − c, min(a, b), max(a, b)), without a branch.
            const int a = left[c], b = u[c], cc = upleft[c];
            sum += std::uint64_t(std::abs(v[c] - min_bf(max_bf(a + b - cc, min_bf(a, b)), max_bf(a, b))));
            left[c] = v[c], upleft[c] = u[c];
        }
    }
    return sum;
}

// The costs of subtract-green, YCoCg-R and none over every eighth row.
template <class T>
void transform_costs(ConstImageView image, std::uint64_t cost[3]) {
    const int C = image.channels(), W = image.width();
    for (int y = 1; y < image.height(); y += 8) {
        const T* cur = image.row_as<T>(y);
        const T* up = image.row_as<T>(y - 1);
        cost[0] += row_cost<T, CtxTransform::subtract_green>(cur, up, W, C);
        cost[1] += row_cost<T, CtxTransform::ycocg_r>(cur, up, W, C);
        cost[2] += row_cost<T, CtxTransform::none>(cur, up, W, C);
    }
}

}  // namespace

CtxTransform choose_transform(ConstImageView image) {
    CtxTransform best = CtxTransform::subtract_green;
    if (image.channels() < 3 || image.height() < 2) return best;
    std::uint64_t cost[3] = {};
    if (image.type() == SampleType::uint16) {
        transform_costs<std::uint16_t>(image, cost);
    } else {
        transform_costs<std::uint8_t>(image, cost);
    }
    // The first of subtract-green, YCoCg-R, none with the least cost.
    constexpr CtxTransform kOrder[3] = {CtxTransform::subtract_green, CtxTransform::ycocg_r, CtxTransform::none};
    std::uint64_t best_cost = cost[0];
    for (int t = 1; t < 3; ++t) {
        if (cost[t] < best_cost) best_cost = cost[t], best = kOrder[t];
    }
    return best;
}

}  // namespace imgtool::codec::ctx
