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

}  // namespace imgtool::bench
