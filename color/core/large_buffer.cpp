// Huge-page backed large buffers (see large_buffer.hpp).
#include "color/core/large_buffer.hpp"

#include <sys/mman.h>

#include <cstring>
#include <new>

namespace imgtool {

namespace {
constexpr std::size_t kHuge = std::size_t{2} << 20;
constexpr std::size_t kSmallAlign = 64;

std::size_t mapped_size(std::size_t bytes) { return (bytes + kHuge - 1) / kHuge * kHuge; }
}  // namespace

std::byte* large_alloc_zeroed(std::size_t bytes) {
    if (bytes < kLargeBufferBytes) {
        auto* p = static_cast<std::byte*>(
            ::operator new[](bytes == 0 ? 1 : bytes, std::align_val_t(kSmallAlign), std::nothrow));
        if (p) std::memset(p, 0, bytes);
        return p;
    }
    const std::size_t size = mapped_size(bytes);
    if (size < bytes) return nullptr;  // overflow
    // Whole 2 MiB pages, 2 MiB aligned, through operator new (so that allocation probes and
    // replacements see it); the advice lets the first touch of each 2 MiB map one huge page.
    auto* p = static_cast<std::byte*>(::operator new[](size, std::align_val_t(kHuge), std::nothrow));
    if (!p) return nullptr;
    ::madvise(p, size, MADV_HUGEPAGE);  // advice only; may be ignored
    std::memset(p, 0, bytes);
    return p;
}

void large_free(std::byte* p, std::size_t bytes) noexcept {
    if (!p) return;
    ::operator delete[](p, std::align_val_t(bytes < kLargeBufferBytes ? kSmallAlign : kHuge));
}

}  // namespace imgtool
