// Loading the reference runners from the bench module (see references.hpp).
#include "apps/pipeline/references.hpp"

#include "color/core/module_loader.hpp"

namespace imgtool::pipeline {

namespace {

// The factory, or why there is none; looked up once per process.
const Result<ReferenceRunnerFactory>& reference_factory() {
    static const Result<ReferenceRunnerFactory> factory = []() -> Result<ReferenceRunnerFactory> {
        auto symbol = load_module_symbol(kReferenceModuleFile, kReferenceModuleSymbol);
        if (!symbol) return symbol.error();
        ReferenceRunnerFactory f = reinterpret_cast<ReferenceModuleEntry>(*symbol)();
        if (!f)
            return make_error(ErrorKind::unsupported_format,
                              std::string(kReferenceModuleSymbol) + " returned no factory",
                              kReferenceModuleFile);
        return f;
    }();
    return factory;
}

}  // namespace

CodecRunner reference_runner(const CodecSpec& spec, int channels) {
    const Result<ReferenceRunnerFactory>& factory = reference_factory();
    if (factory) return (*factory)(spec);
    // The module is missing: a runner that reports it in the row.
    CodecRunner r;
    r.name = spec.text;
    r.extension = spec.extension(channels);
    r.description = spec.description();
    const Error e = factory.error();
    r.encode = [e](ConstImageView) -> Result<std::vector<std::uint8_t>> { return e; };
    r.decode = [e](std::span<const std::uint8_t>, const codec::ImageShape&) -> Result<Image> {
        return e;
    };
    return r;
}

}  // namespace imgtool::pipeline
