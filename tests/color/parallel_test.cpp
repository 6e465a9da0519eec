// Tests of color/core/parallel.hpp: every index exactly once, the blocks exactly
// [k·grain, min(n, (k+1)·grain)) whatever the thread count (n = 0, n < grain, threads > n, grain 0
// included), worker ids in range and never shared by two running blocks, real concurrency with
// two threads, no oneTBB warning for more threads than cores, nested loops, and exceptions
// rethrown on the calling thread.
#include "color/core/parallel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace imgtool {
namespace {

using Block = std::pair<std::size_t, std::size_t>;

std::vector<Block> expected_blocks(std::size_t n, std::size_t grain) {
    grain = std::max<std::size_t>(1, grain);
    std::vector<Block> b;
    for (std::size_t k = 0; k * grain < n; ++k) b.emplace_back(k * grain, std::min(n, (k + 1) * grain));
    return b;
}

// The blocks body was called with (sorted), checking that every index is covered exactly once.
std::vector<Block> run_and_collect(std::size_t n, int threads, std::size_t grain) {
    std::vector<std::atomic<int>> hits(n);
    std::mutex m;
    std::vector<Block> blocks;
    parallel_for(n, threads, grain, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) hits[i].fetch_add(1);
        std::lock_guard<std::mutex> lock(m);
        blocks.emplace_back(b, e);
    });
    for (std::size_t i = 0; i < n; ++i)
        EXPECT_EQ(hits[i].load(), 1) << "index " << i << " n=" << n << " threads=" << threads << " grain=" << grain;
    std::sort(blocks.begin(), blocks.end());
    return blocks;
}

TEST(Parallel, ResolveThreads) {
    EXPECT_GE(resolve_threads(0), 1);
    EXPECT_EQ(resolve_threads(-3), resolve_threads(0));
    EXPECT_EQ(resolve_threads(1), 1);
    EXPECT_EQ(resolve_threads(7), 7);
    EXPECT_EQ(max_workers(5), 5);
}

TEST(Parallel, EveryIndexOnceAndBlocksDependOnNAndGrainOnly) {
    const std::size_t sizes[] = {0, 1, 2, 3, 7, 15, 16, 17, 63, 100, 1000, 4095, 4096, 4097, 20011};
    const std::size_t grains[] = {0, 1, 2, 3, 16, 1000, 4096, 50000};
    const int thread_counts[] = {0, 1, 2, 3, 4, 8, 64};
    for (std::size_t n : sizes)
        for (std::size_t g : grains) {
            const std::vector<Block> want = expected_blocks(n, g);
            for (int t : thread_counts) {
                if (g <= 1 && n > 5000 && t > 4) continue;  // ~20 000 one-item tasks: enough below
                EXPECT_EQ(run_and_collect(n, t, g), want) << "n=" << n << " grain=" << g << " threads=" << t;
            }
        }
}

TEST(Parallel, EmptyRangeNeverCallsBody) {
    for (int t : {0, 1, 4}) {
        int calls = 0;
        parallel_for(0, t, 16, [&](std::size_t, std::size_t) { ++calls; });
        parallel_for_workers(0, t, 0, [&](std::size_t, std::size_t, int) { ++calls; });
        EXPECT_EQ(calls, 0);
    }
}

TEST(Parallel, SerialRunsBlocksInOrderOnTheCallingThread) {
    const auto caller = std::this_thread::get_id();
    std::vector<std::size_t> begins;
    parallel_for(10, 1, 3, [&](std::size_t b, std::size_t) {
        EXPECT_EQ(std::this_thread::get_id(), caller);
        begins.push_back(b);
    });
    EXPECT_EQ(begins, (std::vector<std::size_t>{0, 3, 6, 9}));
}

// Per-block reduction: slot begin / grain, combined in block order, is the same for all counts.
TEST(Parallel, PerBlockReductionIsIndependentOfThreads) {
    const std::size_t n = 100003, grain = 777;
    auto sum = [&](int threads) {
        std::vector<double> slot((n + grain - 1) / grain, 0.0);
        parallel_for(n, threads, grain, [&](std::size_t b, std::size_t e) {
            double s = 0;
            for (std::size_t i = b; i < e; ++i) s += 1.0 / double(i + 1);
            slot[b / grain] = s;
        });
        double total = 0;
        for (double s : slot) total += s;
        return total;
    };
    const double one = sum(1);
    for (int t : {0, 2, 3, 8}) EXPECT_EQ(sum(t), one) << t;  // bitwise equal, not near
}

TEST(Parallel, WorkerIdsInRangeAndNeverSharedByRunningBlocks) {
    for (int t : {1, 2, 3, 8}) {
        const int workers = max_workers(t);
        std::vector<std::atomic<int>> busy(static_cast<std::size_t>(workers));
        std::atomic<int> bad{0}, shared{0}, total{0};
        parallel_for_workers(5000, t, 3, [&](std::size_t b, std::size_t e, int w) {
            if (w < 0 || w >= workers) {
                bad.fetch_add(1);
                return;
            }
            if (busy[std::size_t(w)].exchange(1) != 0) shared.fetch_add(1);
            volatile double x = 0;
            for (std::size_t i = b; i < e; ++i)
                for (int k = 0; k < 200; ++k) x = x + double(k);
            total.fetch_add(int(e - b));
            busy[std::size_t(w)].store(0);
        });
        EXPECT_EQ(bad.load(), 0) << t;
        EXPECT_EQ(shared.load(), 0) << t;
        EXPECT_EQ(total.load(), 5000) << t;
    }
}

// With two threads on a machine with two cores, two blocks do run at the same time.
TEST(Parallel, TwoThreadsRunConcurrently) {
    if (resolve_threads(0) < 2) GTEST_SKIP() << "one core";
    std::atomic<int> inside{0};
    std::atomic<bool> met{false};
    parallel_for(2, 2, 1, [&](std::size_t, std::size_t) {
        inside.fetch_add(1);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (inside.load() < 2 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
        if (inside.load() == 2) met = true;
    });
    EXPECT_TRUE(met.load());
}

// More threads than cores: no "TBB Warning" about ignored worker requests on stderr.
TEST(Parallel, MoreThreadsThanCoresPrintNothing) {
    testing::internal::CaptureStderr();
    std::atomic<int> sum{0};
    for (int t : {resolve_threads(0) + 1, 64, 256})
        parallel_for(1000, t, 1, [&](std::size_t b, std::size_t e) { sum.fetch_add(int(e - b)); });
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    EXPECT_EQ(sum.load(), 3000);
}

TEST(Parallel, NestedLoopsCoverEverything) {
    const std::size_t outer = 13, inner = 301;
    std::vector<std::atomic<int>> hits(outer * inner);
    parallel_for(outer, 0, 1, [&](std::size_t b, std::size_t e) {
        for (std::size_t o = b; o < e; ++o)
            parallel_for(inner, 3, 17, [&](std::size_t ib, std::size_t ie) {
                for (std::size_t i = ib; i < ie; ++i) hits[o * inner + i].fetch_add(1);
            });
    });
    for (std::size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i].load(), 1) << i;
}

struct Custom {
    int code;
};

TEST(Parallel, ExceptionsPropagateToTheCaller) {
    for (int t : {1, 2, 4}) {
        std::atomic<int> ran{0};
        try {
            parallel_for(1000, t, 10, [&](std::size_t b, std::size_t) {
                ran.fetch_add(1);
                if (b == 370) throw std::runtime_error("block 370");
            });
            ADD_FAILURE() << "no exception, threads " << t;
        } catch (const std::runtime_error& e) {
            EXPECT_EQ(std::string(e.what()), "block 370");
        }
        EXPECT_GE(ran.load(), 1);
        if (t == 1) {
            EXPECT_EQ(ran.load(), 38);  // serially: blocks 0..37, none after the throw
        }
        // Any type, not only std::exception.
        EXPECT_THROW(parallel_for_workers(100, t, 1, [](std::size_t b, std::size_t, int) {
                         if (b == 99) throw Custom{7};
                     }),
                     Custom);
        // The loop works again afterwards.
        EXPECT_EQ(run_and_collect(100, t, 7), expected_blocks(100, 7));
    }
}

}  // namespace
}  // namespace imgtool
