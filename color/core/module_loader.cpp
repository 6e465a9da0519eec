// Module search and dlopen (see module_loader.hpp).
#include "color/core/module_loader.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

namespace imgtool {

namespace {

std::string executable_dir() {
    std::error_code ec;
    auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::string() : exe.parent_path().string();
}

}  // namespace

std::vector<std::string> module_search_path() {
    std::vector<std::string> dirs;
    if (const char* env = std::getenv("IMGTOOL_MODULE_DIR"); env && *env) dirs.emplace_back(env);
    if (std::string exe = executable_dir(); !exe.empty()) {
        dirs.push_back(exe);
        dirs.push_back(exe + "/../lib/imgtool");
    }
#ifdef IMGTOOL_MODULE_BUILD_DIR
    dirs.emplace_back(IMGTOOL_MODULE_BUILD_DIR);
#endif
    return dirs;
}

Result<void*> load_module_symbol(const std::string& file, const char* symbol) {
    static std::mutex mutex;
    static std::map<std::string, void*> handles;
    std::lock_guard lock(mutex);
    void* handle = nullptr;
    if (auto it = handles.find(file); it != handles.end()) {
        handle = it->second;
    } else {
        std::string searched;
        std::string found;
        for (const std::string& dir : module_search_path()) {
            const std::string candidate = dir + "/" + file;
            searched += (searched.empty() ? "" : ", ") + dir;
            if (::access(candidate.c_str(), R_OK) == 0) {
                found = candidate;
                break;
            }
        }
        if (found.empty()) {
            return make_error(ErrorKind::unsupported_format,
                              "module " + file + " not found (searched " + searched +
                                  "; set IMGTOOL_MODULE_DIR to its folder)");
        }
        handle = ::dlopen(found.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* why = ::dlerror();
            return make_error(ErrorKind::unsupported_format,
                              "cannot load module: " + std::string(why ? why : "dlopen failed"),
                              found);
        }
        handles.emplace(file, handle);
    }
    ::dlerror();
    void* address = ::dlsym(handle, symbol);
    if (!address) {
        return make_error(ErrorKind::unsupported_format,
                          "module " + file + " has no symbol " + symbol + " (from another build?)");
    }
    return address;
}

}  // namespace imgtool
