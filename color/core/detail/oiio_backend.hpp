// The interface between color/core/image_io.cpp and the OpenImageIO module (imgtool_oiio.so,
// built from color/core/oiio_backend.cpp). Linking Debian's OpenImageIO loads its whole
// dependency stack (OpenCV, GDAL, OpenVDB, FFmpeg, ...) at process start, about 0.4 s; the module
// is dlopen()ed on the first use of a format that imgtool does not code itself, so a process
// that reads and writes only PNG, PNM, JPEG or .itc never loads it.
//
// Both sides are compiled from the same headers in the same build: the function table passes
// C++ types (Image, Result, std::string) directly. kOiioBackendAbi and the size checks in
// oiio_loader.cpp refuse a module from another build.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "color/core/image.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::detail {

inline constexpr int kOiioBackendAbi = 1;

struct OiioBackend {
    int abi = kOiioBackendAbi;
    std::size_t image_size = sizeof(Image);
    std::size_t error_size = sizeof(Error);
    // See the functions of the same name in image_io.hpp; `bytes` is the whole file.
    Result<FormatCapabilities> (*format_capabilities)(const std::string& path_or_format);
    Result<ImageInfo> (*probe)(std::span<const std::uint8_t> bytes, const std::string& path,
                               const ReadOptions& options);
    Result<Image> (*decode)(std::span<const std::uint8_t> bytes, const std::string& path,
                            const ReadOptions& options);
    // Writes `image` with the OIIO writer for caps into `file` (a temporary file the caller
    // owns); `name` is the target shown in errors.
    Status (*encode_to_file)(ConstImageView image, const FormatCapabilities& caps,
                             const std::string& name, const std::string& file,
                             const WriteOptions& options);
    Status (*write_layers)(const LayeredImage& image, const std::string& name,
                           const std::string& file);
};

// The module's one exported symbol.
using OiioBackendEntry = const OiioBackend* (*)();
inline constexpr const char* kOiioBackendSymbol = "imgtool_oiio_backend_v1";

// The module, loaded on first call (thread-safe); an error names the places searched.
Result<const OiioBackend*> oiio_backend();

}  // namespace imgtool::detail
