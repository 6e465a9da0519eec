// imgtool info FILE... [--json]: what each file's header says (size, channels, sample type,
// colour space, format, file size), without decoding pixels where the format allows (JPEG is
// decoded by the project's decoder to be checked).
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/cli.hpp"
#include "apps/image_formats.hpp"

namespace imgtool::cli {

namespace {

struct InfoArgs {
    std::vector<std::string> files;
    bool json = false;
};

nlohmann::json info_json(const std::string& path, const ProbedFile& p) {
    const ImageInfo& i = p.info;
    return {{"path", path},
            {"frames", p.frames},
            {"width", i.width},
            {"height", i.height},
            {"channels", i.channels},
            {"file_channels", i.file_channels},
            {"channel_names", i.channel_names},
            {"layout", std::string(layout_name(i.channels))},
            {"sample_type", std::string(to_string(i.type))},
            {"file_sample_type", i.file_sample_type},
            {"bits_per_sample", i.bits_per_sample},
            {"color_space", std::string(to_string(i.color_space))},
            {"format", i.format},
            {"file_bytes", i.file_bytes},
            {"subimages", i.subimages}};
}

int run_info(const InfoArgs& args) {
    int status = kExitOk;
    nlohmann::json all = nlohmann::json::array();
    for (const std::string& path : args.files) {
        auto probed = probe_file(path);
        if (!probed) {
            Error e = probed.error();
            status = report(e);
            if (args.json) all.push_back({{"path", path}, {"error", to_json(e)}});
            continue;
        }
        if (args.json) {
            all.push_back(info_json(path, *probed));
            continue;
        }
        const ImageInfo* info = &probed->info;
        std::string channels = std::to_string(info->channels) + " (" +
                               std::string(layout_name(info->channels)) + ")";
        if (info->file_channels != info->channels) {
            channels += ", " + std::to_string(info->file_channels) + " in file";
        }
        std::cout << path << "\n"
                  << "  size         " << info->width << " x " << info->height << "\n"
                  << "  channels     " << channels << "\n"
                  << "  sample type  " << to_string(info->type) << " (file: "
                  << info->file_sample_type << ", " << info->bits_per_sample << " bits)\n"
                  << "  colour space " << to_string(info->color_space) << "\n"
                  << "  format       " << info->format
                  << (info->subimages > 1 ? ", " + std::to_string(info->subimages) + " subimages"
                                          : std::string())
                  << (probed->frames > 1 ? ", " + std::to_string(probed->frames) + " frames"
                                         : std::string())
                  << "\n"
                  << "  file size    " << info->file_bytes << " bytes\n";
    }
    if (args.json) print_json(all);
    return status;
}

}  // namespace

Subcommand info_command() {
    return {"info", "Show size, channels, sample type, colour space and format of image files",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<InfoArgs>();
                sub.add_option("FILE", args->files, "Image files to describe: " + read_formats_help())
                    ->required();
                sub.add_flag("--json", args->json, "Print one JSON array of objects");
                set_examples(sub, {"imgtool info data/images/kodim01.png",
                                   "imgtool info data/images/*.png --json"});
                return [args] { return run_info(*args); };
            }};
}

}  // namespace imgtool::cli
