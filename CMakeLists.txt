# imgtool: a C++20 toolkit for the algorithms of a first computer-graphics course.
cmake_minimum_required(VERSION 3.25)
project(imgtool VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries are also linked into the dlopen()ed modules (imgtool_oiio, imgtool_bench).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(IMGTOOL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(IMGTOOL_WERROR "Treat compiler warnings as errors" OFF)
option(IMGTOOL_BUILD_TESTS "Build the GoogleTest suite" ON)

# ccache with paths relative to the source tree (CCACHE_BASEDIR) and without the build folder in
# the hash (CCACHE_NOHASHDIR, which debug builds add otherwise): two clones of the same commit in
# different folders share their cached objects, so CI's fresh clone rebuilds only what changed.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(IMGTOOL_CCACHE_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
      CCACHE_NOHASHDIR=1 ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${IMGTOOL_CCACHE_LAUNCHER})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${IMGTOOL_CCACHE_LAUNCHER})
endif()

# Warnings and sanitizers apply to every target of the project (not to imported ones).
add_library(imgtool_options INTERFACE)
target_compile_options(imgtool_options INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 reports false -Wrestrict overlaps inside std::string concatenation at -O2/-O3
# (GCC bug 105329); the warning is off for that compiler only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(imgtool_options INTERFACE -Wno-restrict)
endif()
if(IMGTOOL_WERROR)
  target_compile_options(imgtool_options INTERFACE -Werror)
endif()
if(IMGTOOL_SANITIZE)
  target_compile_options(imgtool_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(imgtool_options INTERFACE -fsanitize=address,undefined)
endif()

# Debian 12's OpenImageIOConfig.cmake points at /usr/include/opencv4 (absent without OpenCV),
# so OpenImageIO comes from its pkg-config file instead.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# libjpeg-turbo's TurboJPEG API: the reference of the JPEG interop tests and `bench codec --lossy`.
pkg_check_modules(TURBOJPEG IMPORTED_TARGET libturbojpeg)
# OpenColorIO 2.1 (colour conversions through a config) and, optionally, lcms2 (the ICC reference
# the colour tests and `bench color` compare against; skipped with a message when absent).
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET GLOBAL OpenColorIO>=2.1)
pkg_check_modules(LCMS2 IMPORTED_TARGET GLOBAL lcms2)
# Reference coders of the lossless benches, all optional (apps/CMakeLists.txt): JPEG-LS (CharLS),
# lossless WebP, lossless JPEG XL for `bench codec --lossless`; FFV1 (libavcodec) for `bench seq`.
pkg_check_modules(CHARLS IMPORTED_TARGET GLOBAL charls)
pkg_check_modules(WEBP IMPORTED_TARGET GLOBAL libwebp)
pkg_check_modules(JXL IMPORTED_TARGET GLOBAL libjxl)
pkg_check_modules(AVCODEC IMPORTED_TARGET GLOBAL libavcodec libavutil)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Threads REQUIRED)
# oneTBB (Debian libtbb-dev): the one parallel mechanism, behind color/core/parallel.hpp.
find_package(TBB CONFIG REQUIRED)

# The fixed top level: color is the base; codec, quantize and render depend on it only;
# apps joins them.
add_subdirectory(color)
add_subdirectory(codec)
add_subdirectory(quantize)
add_subdirectory(render)
add_subdirectory(apps)

if(IMGTOOL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
