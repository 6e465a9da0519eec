// OpenColorIO 2.1 wrapper (see ocio.hpp). OCIO reports errors by throwing OCIO::Exception; every
// call into OCIO is wrapped so that imgtool code only ever sees Result / Status.
#include "color/ocio.hpp"

#include <OpenColorIO/OpenColorIO.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace OCIO = OCIO_NAMESPACE;
namespace fs = std::filesystem;

namespace imgtool::color {

std::string_view to_string(OcioConfigOrigin origin) {
    switch (origin) {
        case OcioConfigOrigin::option: return "option";
        case OcioConfigOrigin::environment: return "$OCIO";
        case OcioConfigOrigin::shipped: return "shipped";
    }
    return "?";
}

namespace {

constexpr const char* kShippedRelative = "ocio/config.ocio";

bool is_file(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

fs::path executable_dir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : exe.parent_path();
}

}  // namespace

Result<std::string> shipped_ocio_config_path() {
    std::vector<fs::path> tried;
    if (const char* env = std::getenv("IMGTOOL_DATA_DIR"); env && *env) {
        tried.push_back(fs::path(env) / kShippedRelative);
    }
    fs::path dir = executable_dir();
    for (int up = 0; up <= 4 && !dir.empty(); ++up) {
        tried.push_back(dir / "data" / kShippedRelative);
        tried.push_back(dir / "share" / "imgtool" / kShippedRelative);
        if (dir == dir.parent_path()) break;
        dir = dir.parent_path();
    }
#ifdef IMGTOOL_DATA_DIR
    tried.push_back(fs::path(IMGTOOL_DATA_DIR) / kShippedRelative);
#endif
    for (const fs::path& p : tried)
        if (is_file(p)) return p.lexically_normal().string();
    std::string list;
    for (const fs::path& p : tried) list += (list.empty() ? "" : ", ") + p.string();
    return make_error(ErrorKind::file_not_found,
                      "the shipped OpenColorIO config was not found (set $IMGTOOL_DATA_DIR or "
                      "$OCIO, or pass --ocio-config); tried " + list,
                      kShippedRelative);
}

Result<OcioConfigLocation> resolve_ocio_config(std::string_view option_path) {
    if (!option_path.empty()) return OcioConfigLocation{std::string(option_path), OcioConfigOrigin::option};
    if (const char* env = std::getenv("OCIO"); env && *env)
        return OcioConfigLocation{env, OcioConfigOrigin::environment};
    auto shipped = shipped_ocio_config_path();
    if (!shipped) return shipped.error();
    return OcioConfigLocation{*shipped, OcioConfigOrigin::shipped};
}

// ---- config -------------------------------------------------------------------------------

struct OcioConfig::Impl {
    OCIO::ConstConfigRcPtr config;
};

struct OcioProcessor::Impl {
    OCIO::ConstProcessorRcPtr processor;
    // One CPU processor per input bit depth, all with float32 output.
    OCIO::ConstCPUProcessorRcPtr f32, u8, u16;
};

Result<OcioConfig> OcioConfig::load(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
        return make_error(ErrorKind::file_not_found, "OpenColorIO config does not exist", path);
    }
    if (!is_file(path)) {
        return make_error(ErrorKind::unreadable, "OpenColorIO config is not a regular file", path);
    }
    try {
        OCIO::ConstConfigRcPtr cfg = OCIO::Config::CreateFromFile(path.c_str());
        cfg->validate();
        OcioConfig out;
        out.impl_ = std::make_shared<const Impl>(Impl{cfg});
        out.location_ = {path, OcioConfigOrigin::option};
        return out;
    } catch (const OCIO::Exception& e) {
        return make_error(ErrorKind::corrupt_data,
                          std::string("not a valid OpenColorIO config: ") + e.what(), path);
    }
}

Result<OcioConfig> OcioConfig::load_default(std::string_view option_path) {
    auto where = resolve_ocio_config(option_path);
    if (!where) return where.error();
    auto cfg = load(where->path);
    if (!cfg) return cfg.error();
    cfg->location_ = *where;
    return cfg;
}

std::vector<std::string> OcioConfig::color_space_names() const {
    std::vector<std::string> names;
    const int n = impl_->config->getNumColorSpaces(OCIO::SEARCH_REFERENCE_SPACE_ALL,
                                                   OCIO::COLORSPACE_ALL);
    for (int i = 0; i < n; ++i) {
        names.emplace_back(impl_->config->getColorSpaceNameByIndex(
            OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL, i));
    }
    return names;
}

bool OcioConfig::has_color_space(std::string_view name) const {
    for (const std::string& n : color_space_names())
        if (n == name) return true;
    return false;
}

Result<OcioProcessor> OcioConfig::processor(std::string_view from, std::string_view to,
                                            OcioQuality quality) const {
    for (std::string_view name : {from, to}) {
        if (has_color_space(name)) continue;
        std::string list;
        for (const std::string& n : color_space_names()) list += (list.empty() ? "" : ", ") + n;
        return make_error(ErrorKind::invalid_argument,
                          "unknown colour space '" + std::string(name) +
                              "' in the OpenColorIO config; it has: " + list,
                          location_.path);
    }
    const OCIO::OptimizationFlags flags =
        quality == OcioQuality::exact ? OCIO::OPTIMIZATION_LOSSLESS : OCIO::OPTIMIZATION_DEFAULT;
    try {
        auto impl = std::make_shared<OcioProcessor::Impl>();
        impl->processor =
            impl_->config->getProcessor(std::string(from).c_str(), std::string(to).c_str());
        impl->f32 = impl->processor->getOptimizedCPUProcessor(OCIO::BIT_DEPTH_F32,
                                                              OCIO::BIT_DEPTH_F32, flags);
        impl->u8 = impl->processor->getOptimizedCPUProcessor(OCIO::BIT_DEPTH_UINT8,
                                                             OCIO::BIT_DEPTH_F32, flags);
        impl->u16 = impl->processor->getOptimizedCPUProcessor(OCIO::BIT_DEPTH_UINT16,
                                                              OCIO::BIT_DEPTH_F32, flags);
        OcioProcessor p;
        p.impl_ = std::move(impl);
        return p;
    } catch (const OCIO::Exception& e) {
        return make_error(ErrorKind::invalid_argument,
                          "OpenColorIO cannot convert " + std::string(from) + " to " +
                              std::string(to) + ": " + e.what(),
                          location_.path);
    }
}

// ---- processor ----------------------------------------------------------------------------

namespace {

OCIO::BitDepth bit_depth(SampleType t) {
    switch (t) {
        case SampleType::uint8: return OCIO::BIT_DEPTH_UINT8;
        case SampleType::uint16: return OCIO::BIT_DEPTH_UINT16;
        case SampleType::float32: return OCIO::BIT_DEPTH_F32;
    }
    return OCIO::BIT_DEPTH_F32;
}

// The RGB channels of a view as OCIO sees them: 3 channels, the view's pixel and row strides,
// so a 4th (alpha) channel is skipped and never transformed.
OCIO::PackedImageDesc rgb_desc(const std::byte* data, int width, int height, SampleType type,
                               std::size_t pixel_bytes, std::ptrdiff_t stride) {
    return OCIO::PackedImageDesc(const_cast<std::byte*>(data), width, height, 3,
                                 bit_depth(type), std::ptrdiff_t(sample_bytes(type)),
                                 std::ptrdiff_t(pixel_bytes), stride);
}

Status check_rgb(ConstImageView v, const char* what) {
    if (v.channels() != 3 && v.channels() != 4) {
        return make_error(ErrorKind::invalid_argument,
                          std::string(what) + " has " + std::to_string(v.channels()) +
                              " channels; colour conversion needs RGB or RGBA");
    }
    return {};
}

}  // namespace

Status OcioProcessor::apply(ImageView image) const {
    if (Status st = check_rgb(image, "the image"); !st) return st;
    if (image.type() != SampleType::float32) {
        return make_error(ErrorKind::invalid_argument,
                          "in-place OpenColorIO conversion needs float samples");
    }
    if (image.empty()) return {};
    try {
        auto desc = rgb_desc(image.row(0), image.width(), image.height(), image.type(),
                             image.pixel_bytes(), image.stride_bytes());
        impl_->f32->apply(desc);
    } catch (const OCIO::Exception& e) {
        return make_error(ErrorKind::invalid_argument, std::string("OpenColorIO: ") + e.what());
    }
    return {};
}

Status OcioProcessor::apply(ConstImageView src, ImageView dst) const {
    if (Status st = check_rgb(src, "the source"); !st) return st;
    if (dst.type() != SampleType::float32 || dst.width() != src.width() ||
        dst.height() != src.height() || dst.channels() != src.channels()) {
        return make_error(ErrorKind::size_mismatch,
                          "OpenColorIO destination must be float with the source's size and "
                          "channels");
    }
    if (src.empty()) return {};
    const OCIO::ConstCPUProcessorRcPtr& cpu =
        src.type() == SampleType::uint8 ? impl_->u8
                                        : (src.type() == SampleType::uint16 ? impl_->u16 : impl_->f32);
    try {
        auto in = rgb_desc(src.row(0), src.width(), src.height(), src.type(), src.pixel_bytes(),
                           src.stride_bytes());
        auto out = rgb_desc(dst.row(0), dst.width(), dst.height(), dst.type(), dst.pixel_bytes(),
                            dst.stride_bytes());
        cpu->apply(in, out);
    } catch (const OCIO::Exception& e) {
        return make_error(ErrorKind::invalid_argument, std::string("OpenColorIO: ") + e.what());
    }
    if (src.channels() == 4) {
        // Alpha is copied, scaled to [0, 1] like the colour channels (README sample rules).
        for (int y = 0; y < src.height(); ++y) {
            float* d = dst.row_as<float>(y);
            switch (src.type()) {
                case SampleType::uint8: {
                    const std::uint8_t* s = src.row_as<std::uint8_t>(y);
                    for (int x = 0; x < src.width(); ++x) d[4 * x + 3] = s[4 * x + 3] / 255.0f;
                    break;
                }
                case SampleType::uint16: {
                    const std::uint16_t* s = src.row_as<std::uint16_t>(y);
                    for (int x = 0; x < src.width(); ++x) d[4 * x + 3] = s[4 * x + 3] / 65535.0f;
                    break;
                }
                case SampleType::float32: {
                    const float* s = src.row_as<float>(y);
                    for (int x = 0; x < src.width(); ++x) d[4 * x + 3] = s[4 * x + 3];
                    break;
                }
            }
        }
    }
    return {};
}

bool OcioProcessor::is_noop() const { return impl_->processor->isNoOp(); }

}  // namespace imgtool::color
