// Finding and loading imgtool's own plug-in modules (shared objects built with the project:
// imgtool_oiio.so for OpenImageIO, imgtool_bench.so for the benchmarks and their reference
// libraries). Heavy dependencies live in modules so that a process pays their load time only
// when it uses them.
//
// A module FILE is searched, in this order, in:
//   1. $IMGTOOL_MODULE_DIR, when set;
//   2. the folder of the running executable (/proc/self/exe): the build tree and a flat install;
//   3. <that folder>/../lib/imgtool: an install prefix (bin/imgtool, lib/imgtool/FILE);
//   4. the build tree's module folder compiled in (IMGTOOL_MODULE_BUILD_DIR), for test programs.
// The first existing file is loaded with dlopen(RTLD_NOW | RTLD_LOCAL); a failure to load it
// is an error naming that file and dlerror()'s reason, not a silent fallback to another copy.
#pragma once

#include <string>
#include <vector>

#include "color/core/error.hpp"

namespace imgtool {

// The folders searched, in order (existing or not).
std::vector<std::string> module_search_path();

// dlopen()s FILE (once per process; later calls return the same handle) and returns the address
// of `symbol` in it. unsupported-format errors say which folders were searched.
Result<void*> load_module_symbol(const std::string& file, const char* symbol);

}  // namespace imgtool
