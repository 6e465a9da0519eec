// A minimal fork-join loop: [0, n) split into contiguous blocks, one std::thread per block.
// Callers write only to per-item outputs, so results never depend on the thread count.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace imgtool::quantize {

// 0 = all hardware threads.
inline int resolve_threads(int threads) {
    if (threads > 0) return threads;
    return int(std::max(1u, std::thread::hardware_concurrency()));
}

// Calls body(begin, end) on disjoint blocks covering [0, n); blocks smaller than `grain` items
// are not split further.
template <class Body>
void parallel_for(std::size_t n, int threads, std::size_t grain, const Body& body) {
    const std::size_t t = std::min<std::size_t>(std::size_t(resolve_threads(threads)),
                                                std::max<std::size_t>(1, n / std::max<std::size_t>(1, grain)));
    if (t <= 1) {
        if (n) body(std::size_t(0), n);
        return;
    }
    std::vector<std::thread> pool;
    pool.reserve(t - 1);
    const std::size_t step = (n + t - 1) / t;
    for (std::size_t i = 1; i < t; ++i) {
        const std::size_t b = i * step, e = std::min(n, b + step);
        if (b < e) pool.emplace_back([&body, b, e] { body(b, e); });
    }
    body(0, std::min(n, step));
    for (auto& th : pool) th.join();
}

}  // namespace imgtool::quantize
