// CPU detection (see simd.hpp).
#include "render/raster/simd.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace imgtool::render::raster {

SimdLevel detected_simd() {
#if defined(__x86_64__) || defined(__i386__)
    static const SimdLevel level = [] {
        __builtin_cpu_init();
        if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return SimdLevel::avx2;
        if (__builtin_cpu_supports("sse2")) return SimdLevel::sse2;
        return SimdLevel::scalar;
    }();
    return level;
#else
    return SimdLevel::scalar;
#endif
}

SimdLevel chosen_simd(bool allow_simd) {
    // Read once at start-up: IMGTOOL_RASTER_SIMD=scalar (or sse2) caps the level for the process.
    static const SimdLevel cap = [] {
        const char* e = std::getenv("IMGTOOL_RASTER_SIMD");
        if (e && std::strcmp(e, "scalar") == 0) return SimdLevel::scalar;
        if (e && std::strcmp(e, "sse2") == 0) return SimdLevel::sse2;
        return SimdLevel::avx2;
    }();
    if (!allow_simd) return SimdLevel::scalar;
    return std::min(detected_simd(), cap);
}

const char* simd_name(SimdLevel l) {
    switch (l) {
        case SimdLevel::scalar: return "scalar";
        case SimdLevel::sse2: return "sse2";
        case SimdLevel::avx2: return "avx2";
    }
    return "?";
}

}  // namespace imgtool::render::raster
