// Overflow-checked size arithmetic: products are tested by division before they are formed,
// so a hostile header can never make a size wrap around (cf. qoi.h, stb).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

namespace imgtool {

// a·b, or nullopt when it does not fit in std::size_t.
constexpr std::optional<std::size_t> checked_mul(std::size_t a, std::size_t b) {
    if (a != 0 && b > std::numeric_limits<std::size_t>::max() / a) return std::nullopt;
    return a * b;
}

// a + b, or nullopt when it does not fit in std::size_t.
constexpr std::optional<std::size_t> checked_add(std::size_t a, std::size_t b) {
    if (b > std::numeric_limits<std::size_t>::max() - a) return std::nullopt;
    return a + b;
}

// Product of all factors, or nullopt on overflow.
constexpr std::optional<std::size_t> checked_product(std::initializer_list<std::size_t> factors) {
    std::size_t p = 1;
    for (std::size_t f : factors) {
        auto q = checked_mul(p, f);
        if (!q) return std::nullopt;
        p = *q;
    }
    return p;
}

}  // namespace imgtool
