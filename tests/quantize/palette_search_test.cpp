// The k-d tree finds exactly the nearest entry (same distance as a full scan, lowest index on
// ties) for random palettes of every size, and the cached mapper agrees with it.
#include <gtest/gtest.h>

#include <random>

#include "quantize/palette_search.hpp"
#include "quantize_test_util.hpp"

namespace imgtool::quantize {
namespace {

TEST(PaletteSearch, KdTreeEqualsFullScanForRandomPalettes) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0, 255);
    for (int size : {1, 2, 3, 5, 8, 16, 33, 64, 100, 255, 256}) {
        for (bool alpha : {false, true}) {
            std::vector<Point> entries(static_cast<std::size_t>(size));
            for (auto& e : entries) e = {u(rng), u(rng), u(rng), alpha ? u(rng) : 0.0f};
            const PaletteSearch search(entries);
            for (int q = 0; q < 2000; ++q) {
                const Point p{u(rng), u(rng), u(rng), alpha ? u(rng) : 0.0f};
                const int a = search.nearest(p), b = search.nearest_by_scan(p);
                ASSERT_GE(a, 0);
                ASSERT_EQ(distance2(p, entries[std::size_t(a)]), distance2(p, entries[std::size_t(b)]))
                    << "size " << size;
            }
        }
    }
}

TEST(PaletteSearch, TiesGoToTheLowestIndex) {
    // Integer grid entries with duplicates and equidistant queries.
    std::vector<Point> entries;
    for (int i = 0; i < 40; ++i) entries.push_back({float(i % 5 * 10), float(i / 5 % 4 * 10), 0, 0});
    const PaletteSearch search(entries);
    for (int x = 0; x <= 40; ++x) {
        for (int y = 0; y <= 30; ++y) {
            const Point p{float(x), float(y), 0, 0};
            const int got = search.nearest(p);
            const int want = search.nearest_by_scan(p);  // strict < scan keeps the first minimum
            ASSERT_EQ(got, want) << x << "," << y;
        }
    }
}

TEST(PaletteSearch, CachedMapperAgreesWithTheTree) {
    const SpaceMap space(Space::rgb, true);
    std::vector<Point> entries;
    for (const Rgba8& c : test::random_colors(200, true, 3)) entries.push_back(space.to_point(c));
    const PaletteSearch search(entries);
    ColorMapper mapper(search, space);
    for (const Rgba8& c : test::random_colors(20000, true, 4)) {
        // Twice: the second answer comes from the cache.
        const int want = search.nearest(space.to_point(c));
        ASSERT_EQ(mapper.map(c), want);
        ASSERT_EQ(mapper.map(c), want);
    }
}

}  // namespace
}  // namespace imgtool::quantize
