// imgtool: entry point. Builds the CLI from the subcommand table and maps outcomes to exit codes
// (0 ok, 1 bad input or failed operation, 2 usage error).
#include <cstring>
#include <iostream>
#include <string_view>

#include "apps/cli.hpp"
#include "apps/pipeline/command.hpp"
#include "color/core/module_loader.hpp"
#include "render/raster/simd.hpp"

#ifndef IMGTOOL_VERSION
#define IMGTOOL_VERSION "unknown"
#endif

namespace {

// `imgtool bench` lives in the module imgtool_bench.so with the reference libraries it links
// (apps/CMakeLists.txt). It is loaded only when the command line asks for the benchmarks or for
// every subcommand's help; otherwise a stand-in with the same name and summary is listed.
imgtool::cli::Subcommand bench_entry(int argc, char** argv) {
    using namespace imgtool::cli;
    bool wanted = argc > 1 && std::string_view(argv[1]) == "bench";
    for (int i = 1; i < argc; ++i) wanted = wanted || std::strcmp(argv[i], "--help-all") == 0;
    if (wanted) {
        auto symbol = imgtool::load_module_symbol("imgtool_bench.so", kBenchModuleSymbol);
        if (symbol) return reinterpret_cast<BenchModuleEntry>(*symbol)()();
        imgtool::Error error = symbol.error();
        return {"bench", kBenchSummary, [error](CLI::App& sub) -> std::function<int()> {
                    sub.allow_extras();
                    return [error] { return report(error); };
                }};
    }
    return {"bench", kBenchSummary, [](CLI::App& sub) -> std::function<int()> {
                sub.allow_extras();
                return [] { return kExitUsage; };
            }};
}

}  // namespace

int main(int argc, char** argv) {
    using namespace imgtool::cli;
    CLI::App app{"imgtool — image work from a first computer-graphics course: colour, coding, "
                 "quantization, rendering.",
                 "imgtool"};
    app.set_version_flag("--version", [] {
        namespace raster = imgtool::render::raster;
        return std::string("imgtool " IMGTOOL_VERSION "\nrasterizer kernels: detected ") +
               raster::simd_name(raster::detected_simd()) + ", using " +
               raster::simd_name(raster::chosen_simd(true)) + " (IMGTOOL_RASTER_SIMD=scalar forces the scalar kernels)";
    });
    app.require_subcommand(1);
    app.set_help_all_flag("--help-all", "Print help for every subcommand");
    set_examples(app, {"imgtool info data/images/kodim01.png",
                       "imgtool convert data/images/kodim01.png out.exr --type float",
                       "imgtool compare a.png b.png --metric all --json",
                       "imgtool bench io data/images --json", "imgtool <subcommand> --help"});

    // One entry per subcommand, in the order --help lists them.
    const Subcommand table[] = {
        info_command(),
        convert_command(),
        compare_command(),
        color_command(),
        gamut_command(),
        encode_command(),
        decode_command(),
        seq_command(),
        quantize_command(),
        render_command(),
        pipeline_command(),
        bench_entry(argc, argv),
        demo_command(),
    };
    std::vector<std::pair<CLI::App*, std::function<int()>>> runners;
    for (const Subcommand& s : table) {
        CLI::App* sub = app.add_subcommand(s.name, s.summary);
        runners.emplace_back(sub, s.setup(*sub));
    }

    // CLI11 answers an unknown first word with "A subcommand is required"; name it instead.
    if (argc > 1 && argv[1][0] != '-') {
        bool known = false;
        for (const Subcommand& s : table) known = known || std::string_view(argv[1]) == s.name;
        if (!known) {
            std::cerr << "imgtool: unknown subcommand '" << argv[1]
                      << "'\nRun with --help for the list of subcommands.\n";
            return kExitUsage;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return kExitUsage;
    }
    for (auto& [sub, run] : runners) {
        if (!sub->parsed()) continue;
        int status;
        try {
            status = run();
        } catch (const std::exception& e) {
            std::cerr << "imgtool: error: " << e.what() << "\n";
            return kExitFailure;
        }
        // Output that could not be written (a full disk, a closed pipe) is a failure too.
        std::cout.flush();
        if (!std::cout) {
            std::cerr << "imgtool: error: <stdout>: cannot write the output\n";
            return kExitFailure;
        }
        return status;
    }
    return kExitUsage;
}
