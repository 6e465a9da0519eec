// The reference rows of `imgtool pipeline` (codec names turbojpeg:... and liq:..., see
// codec_spec.hpp): libjpeg-turbo's TurboJPEG and libimagequant are linked into the bench module
// imgtool_bench.so only (apps/CMakeLists.txt), so that no other subcommand pays their load time.
// The module exports one C symbol, kReferenceModuleSymbol, returning a factory that builds the
// CodecRunner of a reference codec (apps/bench/pipeline_references.cpp); the runner's encode and
// decode run the libraries, and run_codec measures the row like every other one.
//
// make_runner() (pipeline.hpp) builds a reference codec's runner through reference_runner(),
// which loads the module (color/core/module_loader.hpp: dlopen once per process) only when a
// reference codec is asked for. When the module cannot be loaded, or was built without the
// library, the runner's encode returns that error: the row reports it, the others run.
#pragma once

#include "apps/pipeline/codec_spec.hpp"
#include "apps/pipeline/pipeline.hpp"

namespace imgtool::pipeline {

// The factory the module returns: the runner of a reference CodecSpec (turbojpeg, liq); for any
// other kind, a runner whose encode fails.
using ReferenceRunnerFactory = CodecRunner (*)(const CodecSpec&);
// The exported symbol's type: `extern "C" ReferenceRunnerFactory imgtool_pipeline_references_v1()`.
using ReferenceModuleEntry = ReferenceRunnerFactory (*)();
inline constexpr const char* kReferenceModuleFile = "imgtool_bench.so";
inline constexpr const char* kReferenceModuleSymbol = "imgtool_pipeline_references_v1";

// The runner of a reference codec (turbojpeg, liq) from the bench module's factory; without the
// module, a runner whose encode and decode return why it could not be loaded.
CodecRunner reference_runner(const CodecSpec& spec, int channels);

}  // namespace imgtool::pipeline
