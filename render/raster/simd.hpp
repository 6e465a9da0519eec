// Run-time CPU detection for the rasterizer's kernels (the course: the library detects the
// hardware's features and uses them, else software). SSE2 is part of every x86-64; AVX2 (with
// FMA) is used when the CPU has it. Every kernel has a scalar twin that the tests compare with.
#pragma once

namespace imgtool::render::raster {

enum class SimdLevel : unsigned char { scalar, sse2, avx2 };

SimdLevel detected_simd();              // what this CPU supports
SimdLevel chosen_simd(bool allow_simd);  // what the kernels use (scalar when !allow_simd)
const char* simd_name(SimdLevel l);

}  // namespace imgtool::render::raster
