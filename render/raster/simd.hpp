// Run-time CPU detection for the rasterizer's kernels (the course: the library detects the
// hardware's features and uses them, else software). SSE2 is part of every x86-64; AVX2 (with
// FMA) is used when the CPU has it. Every kernel has a scalar twin that the tests compare with.
#pragma once

namespace imgtool::render::raster {

enum class SimdLevel : unsigned char { scalar, sse2, avx2 };

SimdLevel detected_simd();              // what this CPU supports
// What the kernels use: the detected level, capped by the environment variable
// IMGTOOL_RASTER_SIMD=scalar|sse2 (read once), scalar when !allow_simd.
SimdLevel chosen_simd(bool allow_simd);
const char* simd_name(SimdLevel l);

}  // namespace imgtool::render::raster
