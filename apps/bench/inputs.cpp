// Expanding bench inputs.
#include "apps/bench/inputs.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

namespace imgtool::bench {

Result<std::vector<std::string>> expand_inputs(const std::vector<std::string>& args) {
    namespace fs = std::filesystem;
    static const std::set<std::string> kImageExt = {".png", ".jpg", ".jpeg", ".tif", ".tiff",
                                                    ".exr", ".ppm", ".pgm", ".pnm", ".pfm",  // .pfm: read only
                                                    ".bmp", ".hdr", ".tga", ".webp"};
    std::vector<std::string> files;
    for (const std::string& a : args) {
        std::error_code ec;
        if (fs::is_directory(a, ec)) {
            std::vector<std::string> found;
            for (const auto& e : fs::directory_iterator(a, ec)) {
                std::string ext = e.path().extension().string();
                std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
                if (e.is_regular_file() && kImageExt.count(ext)) found.push_back(e.path().string());
            }
            std::sort(found.begin(), found.end());
            if (found.empty())
                return make_error(ErrorKind::invalid_argument, "folder holds no image files", a);
            files.insert(files.end(), found.begin(), found.end());
        } else if (fs::exists(a, ec)) {
            files.push_back(a);
        } else {
            return make_error(ErrorKind::file_not_found, "no such file or folder", a);
        }
    }
    return files;
}

std::vector<std::string> default_lossless_inputs(const std::string& data_dir) {
    namespace fs = std::filesystem;
    std::vector<std::string> all, existing;
    for (const char* sub : {"images", "synthetic"}) {
        const std::string dir = (fs::path(data_dir) / sub).string();
        all.push_back(dir);
        std::error_code ec;
        if (fs::is_directory(dir, ec)) existing.push_back(dir);
    }
    return existing.empty() ? all : existing;
}

std::string input_kind(const std::string& file) {
    namespace fs = std::filesystem;
    return fs::path(file).parent_path().filename() == "synthetic" ? "synthetic" : "photo";
}

}  // namespace imgtool::bench
