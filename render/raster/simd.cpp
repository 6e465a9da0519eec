// CPU detection (see simd.hpp).
#include "render/raster/simd.hpp"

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

SimdLevel chosen_simd(bool allow_simd) { return allow_simd ? detected_simd() : SimdLevel::scalar; }

const char* simd_name(SimdLevel l) {
    switch (l) {
        case SimdLevel::scalar: return "scalar";
        case SimdLevel::sse2: return "sse2";
        case SimdLevel::avx2: return "avx2";
    }
    return "?";
}

}  // namespace imgtool::render::raster
