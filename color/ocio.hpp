// OpenColorIO 2.1 behind imgtool's types: load a config, look up colour spaces by name, and
// apply a CPU processor to whole images. OCIO's headers stay inside ocio.cpp (pimpl), so the
// rest of the project sees only Result/Status and ImageView.
//
// Which config (resolve_ocio_config):
//   1. the path given by the caller (`imgtool convert --ocio-config FILE`),
//   2. else the environment variable $OCIO (OCIO's own convention),
//   3. else the shipped data/ocio/config.ocio, found by shipped_ocio_config_path().
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::color {

// Where the config came from, for messages and `--json`.
enum class OcioConfigOrigin : std::uint8_t { option, environment, shipped };
std::string_view to_string(OcioConfigOrigin origin);

struct OcioConfigLocation {
    std::string path;
    OcioConfigOrigin origin;
};

// The shipped config, searched in this order (the first file that exists wins):
//   $IMGTOOL_DATA_DIR/ocio/config.ocio;
//   next to the executable and up to four folders above it: <dir>/data/ocio/config.ocio
//     (the build tree: build/release/apps/imgtool finds the repository's data/), and
//     <dir>/share/imgtool/ocio/config.ocio (an installed tree: bin/../share/imgtool);
//   the source tree's data/ocio/config.ocio compiled in at build time (IMGTOOL_DATA_DIR).
// file-not-found (listing the places tried) when none exists.
Result<std::string> shipped_ocio_config_path();

// The option if non-empty, else $OCIO if set and non-empty, else the shipped config.
// An option or $OCIO naming a missing file is an error (never silently replaced).
Result<OcioConfigLocation> resolve_ocio_config(std::string_view option_path = {});

// How the CPU processor is optimised. `exact` is OCIO's OPTIMIZATION_LOSSLESS (no LUT or fast
// pow approximations; what the agreement tests use and `convert` applies); `fast` is OCIO's
// OPTIMIZATION_DEFAULT (SSE fast pow, 1-D LUTs for integer inputs), shown by `bench color`.
enum class OcioQuality : std::uint8_t { exact, fast };

class OcioProcessor;

class OcioConfig {
public:
    // Loads and validates a config file: file-not-found when it does not exist, corrupt-data
    // (with OCIO's message) when OCIO cannot parse or validate it.
    static Result<OcioConfig> load(const std::string& path);
    // load(resolve_ocio_config(option_path)).
    static Result<OcioConfig> load_default(std::string_view option_path = {});

    const OcioConfigLocation& location() const { return location_; }
    std::vector<std::string> color_space_names() const;
    bool has_color_space(std::string_view name) const;

    // A processor from one colour space to another; invalid-argument naming the unknown space
    // and listing the config's spaces when a name is not in the config.
    Result<OcioProcessor> processor(std::string_view from, std::string_view to,
                                    OcioQuality quality = OcioQuality::exact) const;

private:
    struct Impl;
    std::shared_ptr<const Impl> impl_;
    OcioConfigLocation location_;
};

// A CPU processor for one conversion. Thread-compatible: `apply` may run concurrently on
// different images (OCIO's CPUProcessor::apply is const and thread-safe).
class OcioProcessor {
public:
    // In place on an RGB or RGBA float32 image (any stride); alpha is never touched (OCIO sees
    // the pixels as RGB with a 16-byte pixel stride). invalid-argument for other layouts.
    Status apply(ImageView image) const;
    // src (uint8, uint16 or float32; RGB or RGBA) → dst (float32, same size and channels).
    // Integer inputs are scaled to [0, 1] by OCIO (v/255, v/65535) before the transform; alpha
    // is copied (scaled) unchanged.
    Status apply(ConstImageView src, ImageView dst) const;
    // True when the processor changes nothing (from == to).
    bool is_noop() const;

private:
    friend class OcioConfig;
    struct Impl;
    std::shared_ptr<const Impl> impl_;
};

}  // namespace imgtool::color
