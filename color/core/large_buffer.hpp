// Large zero-filled buffers that a one-shot process touches once: images and codec work arrays.
//
// Why: a fresh process pays a page fault for the first touch of every 4 KiB page, and in this
// project's VMs a fault costs ~20 µs (a 768×512 JPEG decode faulted 1 150 times: more time than
// the decoding). Buffers of at least kLargeBufferBytes are allocated in whole 2 MiB pages,
// 2 MiB aligned (operator new with that alignment), and advised as transparent huge pages
// (madvise(MADV_HUGEPAGE); honoured when /sys/kernel/mm/transparent_hugepage/enabled is
// "madvise" or "always"), so one fault maps 2 MiB: 3 MiB first touched in 0.3–0.4 ms instead of
// 8–11 ms (measured here). The cost is up to 2 MiB of rounding per large buffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

namespace imgtool {

inline constexpr std::size_t kLargeBufferBytes = std::size_t{512} << 10;

// `bytes` zeroed bytes, 64-byte aligned; nullptr when out of memory. Free with large_free and
// the same size.
std::byte* large_alloc_zeroed(std::size_t bytes);
void large_free(std::byte* p, std::size_t bytes) noexcept;

// A move-only array of n zero-initialised trivially copyable T, in such memory.
template <class T>
class LargeBuffer {
    static_assert(std::is_trivially_copyable_v<T>);

public:
    LargeBuffer() = default;
    LargeBuffer(LargeBuffer&& o) noexcept : p_(o.p_), n_(o.n_) { o.p_ = nullptr, o.n_ = 0; }
    LargeBuffer& operator=(LargeBuffer&& o) noexcept {
        if (this != &o) {
            release();
            p_ = o.p_, n_ = o.n_;
            o.p_ = nullptr, o.n_ = 0;
        }
        return *this;
    }
    ~LargeBuffer() { release(); }

    // n zeroed elements (the old contents are dropped); false when out of memory.
    bool assign_zero(std::size_t n) {
        release();
        if (n == 0) return true;
        p_ = reinterpret_cast<T*>(large_alloc_zeroed(n * sizeof(T)));
        if (!p_) return false;
        n_ = n;
        return true;
    }
    std::size_t size() const { return n_; }
    bool empty() const { return n_ == 0; }
    T* data() { return p_; }
    const T* data() const { return p_; }
    T& operator[](std::size_t i) { return p_[i]; }
    const T& operator[](std::size_t i) const { return p_[i]; }
    T* begin() { return p_; }
    T* end() { return p_ + n_; }
    const T* begin() const { return p_; }
    const T* end() const { return p_ + n_; }

private:
    void release() noexcept {
        if (p_) large_free(reinterpret_cast<std::byte*>(p_), n_ * sizeof(T));
        p_ = nullptr;
        n_ = 0;
    }
    T* p_ = nullptr;
    std::size_t n_ = 0;
};

}  // namespace imgtool
