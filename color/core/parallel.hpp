// The one parallel loop of imgtool, on oneTBB (work stealing in a task_arena of the requested
// size). Every module that runs work on several threads goes through it.
//
// What it guarantees — the blocks are a function of n and grain only:
//
//     parallel_for(n, threads, grain, body) calls body(begin, end) exactly once for each block
//         [k·grain, min(n, (k+1)·grain)),   k = 0, 1, ..., ceil(n / grain) − 1
//     and for nothing else (n = 0: no call; grain 0 counts as 1).
//
// The thread count changes only which thread runs a block and when, never the blocks: a caller
// that writes per-item outputs, or reduces into one slot per block (index begin / grain) and
// combines the slots in block order afterwards, gets byte-identical results for every thread
// count. The blocks are cut here, explicitly, rather than left to TBB's range splitting:
// tbb::parallel_for runs over the block *indices* with a simple_partitioner and grainsize 1,
// so each TBB task is one block. (TBB's own splitting would also be deterministic with a
// simple_partitioner — blocked_range::is_divisible() is size() > grainsize and split() cuts at
// begin + size/2, oneTBB 2021.8 blocked_range.h/partitioner.h — but its blocks are neither
// aligned nor of equal size; static/auto/affinity partitioners split in proportions that
// depend on the number of threads.)
//
// Threads: threads ≤ 0 means all cores (tbb::info::default_concurrency(), which honours the
// process's affinity mask); 1, or a single block, runs the blocks in order on the calling thread
// with no TBB involvement. Otherwise the blocks run as one TBB task each, load-balanced by work
// stealing, in a tbb::task_arena of min(threads, blocks, cores) slots — cores: oneTBB's
// global_control::max_allowed_parallelism, by default all cores (asking for more adds no
// parallelism, only a "TBB Warning" on stderr) — with the calling thread taking part. There is
// one arena per slot count, made on first use and kept (a new arena per loop cost 100–560 µs).
// The loop runs inside this_task_arena::isolate, so a thread waiting here never picks up
// unrelated outer work; calls may nest (a body may call parallel_for) and may come from several
// threads at once.
//
// Worker ids: parallel_for_workers passes body a third argument, worker ∈
// [0, max_workers(threads)) (the thread's slot in the arena); two blocks running at the same time
// never share an id, so per-worker scratch or counters need no locks (the same thread may get
// different ids in different calls). What is reduced per worker depends on the schedule: use it
// only for order-independent sums (integer counters).
//
// Exceptions: an exception thrown by body is rethrown by parallel_for on the calling thread,
// with its type (oneTBB captures it as std::exception_ptr). When several blocks throw, one of the
// exceptions is rethrown; blocks not yet started when the first one was thrown may be skipped
// (the loop is cancelled), blocks already running finish. Serially (1 thread) the blocks after
// the throwing one are not run.
//
// The header needs no TBB headers: the body is passed type-erased (a function pointer plus a
// pointer to the callable, no allocation) to parallel.cpp, the one file that includes TBB.
#pragma once

#include <cstddef>
#include <memory>

namespace imgtool {

// threads ≤ 0 → the number of cores available to the process; otherwise threads.
int resolve_threads(int threads);

// The number of distinct worker ids parallel_for_workers(…, threads, …) may pass: resolve_threads.
inline int max_workers(int threads) { return resolve_threads(threads); }

namespace parallel_detail {
using BlockFn = void (*)(const void* body, std::size_t begin, std::size_t end, int worker);
void run_blocks(std::size_t n, int threads, std::size_t grain, BlockFn fn, const void* body);
}  // namespace parallel_detail

// body(std::size_t begin, std::size_t end) for every block of [0, n) (see the top of the file).
template <class Body>
void parallel_for(std::size_t n, int threads, std::size_t grain, const Body& body) {
    parallel_detail::run_blocks(
        n, threads, grain,
        [](const void* b, std::size_t begin, std::size_t end, int) { (*static_cast<const Body*>(b))(begin, end); },
        std::addressof(body));
}

// body(std::size_t begin, std::size_t end, int worker), worker ∈ [0, max_workers(threads)).
template <class Body>
void parallel_for_workers(std::size_t n, int threads, std::size_t grain, const Body& body) {
    parallel_detail::run_blocks(
        n, threads, grain,
        [](const void* b, std::size_t begin, std::size_t end, int worker) {
            (*static_cast<const Body*>(b))(begin, end, worker);
        },
        std::addressof(body));
}

}  // namespace imgtool
