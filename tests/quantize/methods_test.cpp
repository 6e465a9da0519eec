// Palette methods end to end (quantize_image): palette size bound, exact reproduction of
// few-colour images, edge-case images, determinism for any thread count, alpha, and that
// k-means lowers the error of its median-cut seed.
#include <gtest/gtest.h>

#include <set>

#include "color/core/metrics.hpp"
#include "quantize/palette_methods.hpp"
#include "quantize/quantizer.hpp"
#include "quantize_test_util.hpp"
#include "test_util.hpp"

namespace imgtool::quantize {
namespace {

constexpr Method kMethods[] = {Method::popularity, Method::median_cut, Method::octree,
                               Method::kmeans};
constexpr Space kSpaces[] = {Space::rgb, Space::weighted, Space::linear, Space::lab};

QuantizeOptions opts(Method m, int colors, Space s = Space::rgb, Dither d = Dither::none) {
    QuantizeOptions o;
    o.method = m;
    o.colors = colors;
    o.space = s;
    o.dither = d;
    return o;
}

Image expanded(const IndexedImage& ix) { return std::move(expand(ix).value()); }

TEST(Methods, PaletteNeverExceedsTheRequestedSize) {
    const Image photo = test::kodak_crop("kodim03.png", 96, 64);
    const Image noise = imgtool::test::make_pattern(64, 64, 4, SampleType::uint8, 9);
    for (Method m : kMethods) {
        for (int n : {1, 2, 3, 16, 64, 256}) {
            for (const Image* img : {&photo, &noise}) {
                auto q = quantize_image(img->view(), opts(m, n));
                ASSERT_TRUE(q.ok()) << to_string(m) << " " << n;
                EXPECT_GE(q->palette.size(), 1);
                EXPECT_LE(q->palette.size(), n) << to_string(m);
                for (std::uint8_t i : q->indices) ASSERT_LT(i, q->palette.size());
                // Every entry is distinct.
                std::set<std::uint32_t> keys;
                for (const Rgba8& c : q->palette.entries) keys.insert(pack_key(c));
                EXPECT_EQ(int(keys.size()), q->palette.size());
            }
        }
    }
}

TEST(Methods, FewColourImagesAreReproducedExactly) {
    for (int channels : {3, 4}) {
        for (int k : {1, 2, 7, 16, 200, 256}) {
            const Image img = test::image_of_colors(40, 40, channels, test::random_colors(k, channels == 4));
            for (Method m : kMethods) {
                for (Dither d : {Dither::none, Dither::floyd_steinberg, Dither::bayer8}) {
                    QuantizeInfo info;
                    auto q = quantize_image(img.view(), opts(m, std::max(k, 16), Space::rgb, d), &info);
                    ASSERT_TRUE(q.ok());
                    EXPECT_TRUE(info.exact);
                    EXPECT_EQ(info.distinct_colors, std::size_t(k));
                    const Image out = expanded(*q);
                    EXPECT_TRUE(same_pixels(img.view(), out.view()))
                        << to_string(m) << " " << to_string(d) << " k=" << k << " ch=" << channels;
                }
            }
        }
    }
}

TEST(Methods, OnePixelSingleColourAndAllDistinctImages) {
    const Image one = test::image_of_colors(1, 1, 3, {{1, 2, 3, 255}});
    const Image flat = test::image_of_colors(33, 17, 4, {{200, 100, 50, 128}});
    // 16×16 pixels, 256 distinct colours; with 256 entries exact, with 16 not.
    const Image distinct = test::image_of_colors(16, 16, 3, test::random_colors(256, false, 5));
    for (Method m : kMethods) {
        for (Space s : kSpaces) {
            auto a = quantize_image(one.view(), opts(m, 1, s));
            ASSERT_TRUE(a.ok());
            EXPECT_TRUE(same_pixels(one.view(), expanded(*a).view()));
            auto b = quantize_image(flat.view(), opts(m, 4, s, Dither::floyd_steinberg));
            ASSERT_TRUE(b.ok());
            EXPECT_EQ(b->palette.size(), 1);
            EXPECT_TRUE(same_pixels(flat.view(), expanded(*b).view()));
            auto c = quantize_image(distinct.view(), opts(m, 256, s));
            ASSERT_TRUE(c.ok());
            EXPECT_TRUE(same_pixels(distinct.view(), expanded(*c).view()));
            auto d = quantize_image(distinct.view(), opts(m, 16, s));
            ASSERT_TRUE(d.ok());
            EXPECT_LE(d->palette.size(), 16);
            EXPECT_GT(d->palette.size(), 1) << to_string(m) << " " << to_string(s);
        }
    }
}

TEST(Methods, OutputIsIdenticalForAnyThreadCount) {
    const Image photo = test::kodak_crop("kodim01.png", 256, 192);
    for (Method m : kMethods) {
        for (Dither d : {Dither::none, Dither::floyd_steinberg, Dither::bayer4}) {
            QuantizeOptions o = opts(m, 64, Space::rgb, d);
            o.threads = 1;
            auto ref = quantize_image(photo.view(), o);
            ASSERT_TRUE(ref.ok());
            for (int t : {2, 3, 8, 0}) {
                o.threads = t;
                auto q = quantize_image(photo.view(), o);
                ASSERT_TRUE(q.ok());
                EXPECT_EQ(q->palette.entries, ref->palette.entries) << to_string(m) << " t=" << t;
                EXPECT_EQ(q->indices, ref->indices) << to_string(m) << " t=" << t;
            }
        }
    }
}

double mse_of(const Image& a, const IndexedImage& q) {
    return error_stats(a.view(), expanded(q).view()).value().mse;
}

TEST(Methods, KMeansLowersTheErrorOfItsMedianCutSeed) {
    const Image photo = test::kodak_crop("kodim05.png", 192, 128);
    for (int n : {16, 64, 256}) {
        auto mc = quantize_image(photo.view(), opts(Method::median_cut, n));
        QuantizeInfo info;
        auto km = quantize_image(photo.view(), opts(Method::kmeans, n), &info);
        ASSERT_TRUE(mc.ok() && km.ok());
        EXPECT_GE(info.kmeans_iterations, 2);
        EXPECT_LT(mse_of(photo, *km), mse_of(photo, *mc)) << n << " colours";
    }
}

TEST(Methods, KMeansStatsShowTheErrorFalling) {
    const Image photo = test::kodak_crop("kodim01.png", 128, 128);
    const ColorHistogram h = build_histogram(photo.view());
    const SpaceMap space(Space::rgb, false);
    const WeightedPoints pts = to_points(h, space);
    KMeansStats stats;
    const auto centres = kmeans_centres(pts, median_cut_centres(pts, 32), {50, 0.0, 1}, &stats);
    EXPECT_EQ(centres.size(), 32u);
    EXPECT_LT(stats.final_sse, stats.initial_sse);
    EXPECT_GT(stats.iterations, 1);
}

TEST(Methods, MoreColoursNeverHurtMuch) {
    // Sanity of every method: 64 colours beat 8 colours on a photograph.
    const Image photo = test::kodak_crop("kodim03.png", 128, 96);
    for (Method m : kMethods) {
        auto a = quantize_image(photo.view(), opts(m, 8));
        auto b = quantize_image(photo.view(), opts(m, 64));
        ASSERT_TRUE(a.ok() && b.ok());
        EXPECT_LT(mse_of(photo, *b), mse_of(photo, *a)) << to_string(m);
    }
}

TEST(Methods, AlphaIsQuantizedToo) {
    // Two colours × many alpha levels: the palette has translucent entries and the mapped alpha
    // stays close.
    std::vector<Rgba8> colors;
    for (int a = 0; a < 256; a += 4) {
        colors.push_back({255, 0, 0, std::uint8_t(a)});
        colors.push_back({0, 0, 255, std::uint8_t(a)});
    }
    const Image img = test::image_of_colors(64, 32, 4, colors);
    for (Method m : kMethods) {
        auto q = quantize_image(img.view(), opts(m, 32));
        ASSERT_TRUE(q.ok());
        EXPECT_TRUE(q->palette.has_alpha);
        int translucent = 0;
        for (const Rgba8& c : q->palette.entries) translucent += c.a < 255;
        EXPECT_GT(translucent, 8) << to_string(m);
        const auto stats = error_stats(img.view(), expanded(*q).view()).value();
        EXPECT_LT(stats.channel_mse[3], 200) << to_string(m);
    }
}

TEST(Methods, RefusesBadOptions) {
    const Image img = test::image_of_colors(4, 4, 3, {{1, 2, 3, 255}});
    for (int n : {0, -1, 257}) {
        auto q = quantize_image(img.view(), opts(Method::kmeans, n));
        ASSERT_FALSE(q.ok());
        EXPECT_EQ(q.error().kind, ErrorKind::invalid_argument);
    }
    auto e = quantize_image(ConstImageView{}, opts(Method::kmeans, 4));
    ASSERT_FALSE(e.ok());
    EXPECT_FALSE(parse_method("wu").ok());
    EXPECT_FALSE(parse_dither("atkinson").ok());
    EXPECT_FALSE(parse_space("hsv").ok());
    EXPECT_EQ(parse_method("median-cut").value(), Method::median_cut);
    EXPECT_EQ(parse_dither("fs").value(), Dither::floyd_steinberg);
}

}  // namespace
}  // namespace imgtool::quantize
