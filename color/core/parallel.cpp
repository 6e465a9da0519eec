// The oneTBB side of color/core/parallel.hpp (the guarantees are stated there).
#include "color/core/parallel.hpp"

#include <algorithm>
#include <cstdlib>
#include <new>
#include <map>
#include <memory>
#include <mutex>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

namespace imgtool {

int resolve_threads(int threads) {
    if (threads > 0) return threads;
    return std::max(1, tbb::info::default_concurrency());
}

namespace parallel_detail {

namespace {

// One arena per thread count, made on first use and kept for the life of the process: creating
// and destroying a task_arena per loop cost 100–560 µs per call on the 2-core test machine
// (workers leave and rejoin), a kept one 1.6 µs. Arenas are thread-safe: concurrent loops with the
// same count share one (their threads hold distinct slots, so worker ids stay unique).
//
// At exit the arenas are terminated and oneTBB is finalized (tbb::finalize waits until its worker
// threads have ended): without it the workers outlive main(), so their thread_local objects (the
// rasterizer's span buffers, for one) are never destroyed and a leak checker reports them. The
// table itself is never destroyed, so nothing is torn down twice.
struct ArenaTable {
    std::mutex mutex;
    tbb::task_scheduler_handle scheduler{tbb::attach{}};  // before any arena: finalize needs it
    std::map<int, std::unique_ptr<tbb::task_arena>> arenas;
};

ArenaTable& arena_table() {
    static ArenaTable* const table = [] {
        auto* t = new ArenaTable;
        std::atexit([] {
            ArenaTable& tt = arena_table();
            std::lock_guard<std::mutex> lock(tt.mutex);
            for (auto& [threads, arena] : tt.arenas) arena->terminate();
            tt.arenas.clear();
            (void)tbb::finalize(tt.scheduler, std::nothrow);  // false: a worker still busy; exit anyway
        });
        return t;
    }();
    return *table;
}

tbb::task_arena& arena_for(int threads) {
    ArenaTable& table = arena_table();
    std::lock_guard<std::mutex> lock(table.mutex);
    std::unique_ptr<tbb::task_arena>& a = table.arenas[threads];
    if (!a) a = std::make_unique<tbb::task_arena>(threads);
    return *a;
}

}  // namespace

void run_blocks(std::size_t n, int threads, std::size_t grain, BlockFn fn, const void* body) {
    if (n == 0) return;
    grain = std::max<std::size_t>(1, grain);
    const std::size_t blocks = n / grain + (n % grain != 0);
    auto block = [&](std::size_t k, int worker) {
        const std::size_t begin = k * grain;
        fn(body, begin, std::min(n, begin + grain), worker);
    };
    // More threads than the process may run (global_control::max_allowed_parallelism, by default
    // the cores) would add no parallelism, only a "TBB Warning" on stderr: they are not asked for.
    const std::size_t allowed = std::max<std::size_t>(
        1, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    const std::size_t t = std::min({std::size_t(resolve_threads(threads)), blocks, allowed});
    if (t <= 1) {
        for (std::size_t k = 0; k < blocks; ++k) block(k, 0);
        return;
    }
    // One TBB task per block: grainsize 1 with the simple_partitioner splits the index range
    // down to single indices. The arena has t slots, so current_thread_index() ∈ [0, t); the
    // isolation keeps a thread that waits here (a nested call in the same arena) from running
    // an outer loop's block meanwhile.
    arena_for(static_cast<int>(t)).execute([&] {
        tbb::this_task_arena::isolate([&] {
            tbb::parallel_for(
                tbb::blocked_range<std::size_t>(0, blocks, 1),
                [&](const tbb::blocked_range<std::size_t>& r) {
                    const int worker = tbb::this_task_arena::current_thread_index();
                    for (std::size_t k = r.begin(); k < r.end(); ++k) block(k, worker);
                },
                tbb::simple_partitioner{});
        });
    });
}

}  // namespace parallel_detail

}  // namespace imgtool
