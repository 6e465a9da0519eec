// Uniform depth reduction: the integer rounding formulas against their real-number definition,
// 565 packing round trips over all 65 536 codes, parsing, and whole-image reduction.
#include <gtest/gtest.h>

#include <cmath>

#include "quantize/depth.hpp"
#include "quantize_test_util.hpp"
#include "test_util.hpp"

namespace imgtool::quantize {
namespace {

TEST(Depth, ReduceAndExpandRoundToNearestLevel) {
    for (int bits = 1; bits <= 8; ++bits) {
        const double levels = (1 << bits) - 1;
        for (int v = 0; v < 256; ++v) {
            const int q = reduce_bits(std::uint8_t(v), bits);
            EXPECT_EQ(q, int(std::floor(v * levels / 255 + 0.5))) << bits << " bits, v=" << v;
            const int back = expand_bits(std::uint8_t(q), bits);
            EXPECT_EQ(back, int(std::floor(q * 255 / levels + 0.5))) << bits << " bits, q=" << q;
            // q is the nearest of the levels (in real numbers) to v.
            for (int other = 0; other <= int(levels); ++other) {
                EXPECT_LE(std::abs(q * 255 / levels - v), std::abs(other * 255 / levels - v) + 1e-9)
                    << bits << " bits, v=" << v;
            }
        }
        EXPECT_EQ(expand_bits(reduce_bits(255, bits), bits), 255);
        EXPECT_EQ(expand_bits(reduce_bits(0, bits), bits), 0);
    }
    EXPECT_EQ(reduce_bits(8, 3), 0);   // 8·7/255 = 0.22
    EXPECT_EQ(reduce_bits(19, 3), 1);  // 19·7/255 = 0.52
    EXPECT_EQ(expand_bits(1, 5), 8);   // 255/31 = 8.23
}

TEST(Depth, Rgb565PackingRoundTripsEveryCode) {
    for (int p = 0; p < 65536; ++p) {
        const Rgba8 c = unpack_rgb565(std::uint16_t(p));
        ASSERT_EQ(pack_rgb565(c), p) << "code " << p;
        EXPECT_EQ(reduce_color(c, {5, 6, 5, 8}), c);
    }
    EXPECT_EQ(pack_rgb565({255, 255, 255, 255}), 0xffff);
    EXPECT_EQ(pack_rgb565({255, 0, 0, 255}), 0xf800);
    EXPECT_EQ(pack_rgb565({0, 255, 0, 255}), 0x07e0);
    EXPECT_EQ(pack_rgb565({0, 0, 255, 255}), 0x001f);
}

TEST(Depth, ParsesFormatsAndRefusesOthers) {
    auto f = parse_depth("565");
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f->r, 5);
    EXPECT_EQ(f->g, 6);
    EXPECT_EQ(f->b, 5);
    EXPECT_EQ(f->a, 8);
    EXPECT_EQ(depth_name(*f), "565");
    auto g = parse_depth("4");
    ASSERT_TRUE(g.ok());
    EXPECT_EQ(depth_name(*g), "444");
    EXPECT_EQ(depth_name(parse_depth("4444").value()), "4444");
    for (const char* bad : {"", "56", "0", "9", "56a", "12345", "x"}) {
        auto r = parse_depth(bad);
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_EQ(r.error().kind, ErrorKind::invalid_argument);
    }
}

TEST(Depth, ReduceDepthMapsEveryPixelToItsNearestLevel) {
    const Image img = imgtool::test::make_pattern(37, 23, 4, SampleType::uint8, 3);
    for (const char* name : {"565", "555", "444", "332", "1", "4444"}) {
        const DepthFormat f = parse_depth(name).value();
        auto out = reduce_depth(img.view(), f, Dither::none);
        ASSERT_TRUE(out.ok()) << name;
        ASSERT_EQ(out->channels(), 4);
        for (int y = 0; y < img.height(); ++y) {
            for (int x = 0; x < img.width(); ++x) {
                const auto* p = img.row_as<std::uint8_t>(y) + 4 * x;
                const auto* q = out->row_as<std::uint8_t>(y) + 4 * x;
                const Rgba8 want = reduce_color({p[0], p[1], p[2], p[3]}, f);
                ASSERT_EQ((Rgba8{q[0], q[1], q[2], q[3]}), want) << name << " at " << x << "," << y;
            }
        }
    }
}

TEST(Depth, DitheredOutputUsesOnlyRepresentableColours) {
    const Image img = imgtool::test::make_pattern(40, 30, 3, SampleType::uint8, 5);
    const DepthFormat f = parse_depth("332").value();
    for (Dither d : {Dither::floyd_steinberg, Dither::bayer4, Dither::bayer8}) {
        auto out = reduce_depth(img.view(), f, d);
        ASSERT_TRUE(out.ok());
        for (std::uint32_t k : test::colors_of(out->view())) {
            const Rgba8 c = unpack_key(k);
            EXPECT_EQ(reduce_color(c, f), c) << to_string(d);
        }
    }
}

TEST(Depth, GreyAndSixteenBitInputsBecomeRgb8) {
    const Image grey = imgtool::test::make_pattern(8, 8, 1, SampleType::uint16, 2);
    auto out = reduce_depth(grey.view(), parse_depth("565").value(), Dither::none);
    ASSERT_TRUE(out.ok());
    EXPECT_EQ(out->channels(), 3);
    EXPECT_EQ(out->type(), SampleType::uint8);
}

}  // namespace
}  // namespace imgtool::quantize
