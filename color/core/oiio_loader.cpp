// Loads the OpenImageIO module once per process (see detail/oiio_backend.hpp).
#include <atomic>
#include <mutex>

#include "color/core/detail/oiio_backend.hpp"
#include "color/core/module_loader.hpp"

namespace imgtool {

namespace {
std::atomic<bool> g_loaded{false};
}

bool oiio_module_loaded() { return g_loaded.load(); }

namespace detail {

Result<const OiioBackend*> oiio_backend() {
    static std::once_flag once;
    static Result<const OiioBackend*> result = make_error(ErrorKind::unsupported_format, "");
    std::call_once(once, [] {
        auto symbol = load_module_symbol("imgtool_oiio.so", kOiioBackendSymbol);
        if (!symbol) {
            result = symbol.error();
            return;
        }
        const OiioBackend* b = reinterpret_cast<OiioBackendEntry>(*symbol)();
        if (!b || b->abi != kOiioBackendAbi || b->image_size != sizeof(Image) ||
            b->error_size != sizeof(Error)) {
            result = make_error(ErrorKind::unsupported_format,
                                "imgtool_oiio.so is from another build of imgtool (interface "
                                "mismatch); rebuild or set IMGTOOL_MODULE_DIR");
            return;
        }
        result = b;
        g_loaded = true;
    });
    return result;
}

}  // namespace detail
}  // namespace imgtool
