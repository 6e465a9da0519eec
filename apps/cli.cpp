// Shared CLI helpers: error and warning lines, JSON printing, terminal progress, --shard and the
// batch form of encode/convert/quantize.
#include "apps/cli.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <map>

#include "apps/bench/inputs.hpp"

namespace imgtool::cli {

int report(const Error& error) {
    std::cerr << "imgtool: error: " << error.describe() << "\n";
    return kExitFailure;
}

void warn(const std::string& message) { std::cerr << "imgtool: warning: " << message << "\n"; }

nlohmann::json to_json(const Error& error) {
    nlohmann::json j{{"kind", to_string(error.kind)}, {"message", error.message}};
    if (!error.path.empty()) j["path"] = error.path;
    if (error.offset) j["offset"] = *error.offset;
    return j;
}

void print_json(const nlohmann::json& value) {
    // Non-finite numbers (PSNR of identical images) are not JSON; they print as null, and
    // callers add an explicit flag where it matters.
    std::cout << value.dump(2) << "\n";
}

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), active_(::isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() { done(); }

void Progress::step(const std::string& item) {
    ++count_;
    if (!active_) return;
    std::cerr << "\r\033[K" << label_ << "  " << count_ << "/" << total_ << "  " << item
              << std::flush;
}

void Progress::clear() {
    if (active_ && count_ > 0) std::cerr << "\r\033[K" << std::flush;
}

void Progress::done() {
    if (active_ && count_ > 0) std::cerr << "\r\033[K" << std::flush;
    active_ = false;
}

void set_examples(CLI::App& sub, const std::vector<std::string>& examples) {
    std::string text = "\nExamples:\n";
    for (const auto& e : examples) text += "  " + e + "\n";
    sub.footer(text);
}

Result<Shard> parse_shard(const std::string& text) {
    auto number = [](const std::string& digits, int& out) {
        if (digits.empty() || digits.size() > 9) return false;
        out = 0;
        for (char c : digits) {
            if (c < '0' || c > '9') return false;
            out = out * 10 + (c - '0');
        }
        return true;
    };
    const auto slash = text.find('/');
    Shard s;
    if (slash == std::string::npos || !number(text.substr(0, slash), s.index) ||
        !number(text.substr(slash + 1), s.count) || s.count < 1 || s.index >= s.count) {
        return make_error(ErrorKind::invalid_argument,
                          "--shard expects I/N with 0 <= I < N (got '" + text + "')");
    }
    return s;
}

void add_batch_options(CLI::App& sub, BatchArgs& args, const std::string& files_help,
                       const std::string& ext_help) {
    sub.add_option("FILES", args.files, files_help)->required();
    sub.add_option("--out-dir", args.out_dir,
                   "Batch form: every FILE is an input (a folder: its image files, sorted by "
                   "name); output DIR/<input stem>.<ext>, created when missing");
    sub.add_option("--ext", args.ext, "Batch form: " + ext_help);
    sub.add_option("--shard", args.shard,
                   "Batch form: only shard I of N (I/N, 0 <= I < N): the inputs k (in "
                   "command-line order, folders expanded) with k % N == I");
}

namespace {

int usage(const std::string& command, const std::string& message) {
    std::cerr << "imgtool: " << command << ": " << message << "\nRun with --help for more information.\n";
    return kExitUsage;
}

}  // namespace

int plan_batch(const std::string& command, const BatchArgs& args, const std::string& default_ext,
               BatchPlan& plan) {
    namespace fs = std::filesystem;
    plan = BatchPlan{};
    if (args.out_dir.empty()) {
        if (!args.ext.empty()) return usage(command, "--ext names the outputs of --out-dir (the batch form)");
        if (!args.shard.empty()) return usage(command, "--shard selects inputs of --out-dir (the batch form)");
        if (args.files.size() < 2)
            return usage(command, "OUT is required: IN OUT, or IN... --out-dir DIR for several inputs");
        if (args.files.size() > 2)
            return usage(command, "expects IN OUT; give several inputs with --out-dir DIR");
        plan.jobs.push_back({args.files[0], args.files[1]});
        return kExitOk;
    }
    plan.batch = true;
    if (!args.shard.empty()) {
        auto shard = parse_shard(args.shard);
        if (!shard) return usage(command, shard.error().message);
        plan.shard = *shard;
    }
    std::string ext = args.ext.empty() ? default_ext : args.ext;
    if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
    if (ext.empty()) return usage(command, "--out-dir needs --ext (the outputs' extension, e.g. --ext png)");
    if (ext.find('/') != std::string::npos) return usage(command, "--ext '" + args.ext + "' is not an extension");
    std::vector<std::string> inputs;
    for (const std::string& f : args.files) {
        if (f == "-") return usage(command, "'-' (stdin) cannot be an input of --out-dir");
        std::error_code ec;
        if (fs::is_directory(f, ec)) {
            auto found = bench::expand_inputs({f});
            if (!found) return report(found.error());
            inputs.insert(inputs.end(), found->begin(), found->end());
        } else {
            inputs.push_back(f);  // a missing file fails on its own, like any bad input
        }
    }
    // Names are checked over the whole list, so every shard of a run agrees on them.
    std::map<std::string, std::string> taken;  // output -> input
    std::vector<BatchJob> all;
    for (const std::string& in : inputs) {
        const fs::path out = fs::path(args.out_dir) / (fs::path(in).stem().string() + "." + ext);
        std::error_code ec;
        const fs::path canonical = fs::weakly_canonical(out, ec);
        const std::string key = ec ? out.lexically_normal().string() : canonical.string();
        if (auto [it, fresh] = taken.emplace(key, in); !fresh)
            return usage(command, it->second + " and " + in + " would both write " + out.string());
        if (fs::exists(in, ec) && fs::weakly_canonical(in, ec).string() == key)
            return usage(command, "the output " + out.string() + " would replace its input");
        all.push_back({in, out.string()});
    }
    plan.out_dir = args.out_dir;
    plan.inputs = all.size();
    for (std::size_t k = 0; k < all.size(); ++k)
        if (plan.shard.selects(k)) plan.jobs.push_back(std::move(all[k]));
    return kExitOk;
}

int run_batch(const std::string& command, const BatchPlan& plan, bool json, const BatchOne& one,
              const std::function<void(const nlohmann::json&)>& text) {
    if (!plan.batch) {
        auto r = one(plan.jobs.front());
        if (!r) return report(r.error());
        if (json) {
            print_json(*r);
        } else {
            text(*r);
        }
        return kExitOk;
    }
    if (!plan.jobs.empty()) {  // after every check of the options, before the first input
        std::error_code ec;
        std::filesystem::create_directories(plan.out_dir, ec);
        if (ec || !std::filesystem::is_directory(plan.out_dir)) {
            return report(make_error(ErrorKind::write_failed, "cannot create the folder" +
                                     (ec ? ": " + ec.message() : std::string()), plan.out_dir));
        }
    }
    Progress progress(command, plan.jobs.size());
    nlohmann::json all = nlohmann::json::array();
    std::size_t failed = 0;
    for (const BatchJob& job : plan.jobs) {
        progress.step(job.input);
        auto r = one(job);
        if (!r) {
            Error e = r.error();
            if (e.path.empty()) e.path = job.input;
            progress.clear();  // the error line starts at the left margin
            report(e);
            ++failed;
            all.push_back({{"input", job.input}, {"output", job.output}, {"error", to_json(e)}});
            continue;
        }
        if (json) {
            all.push_back(std::move(*r));
        } else {
            progress.clear();
            text(*r);
        }
    }
    progress.done();
    if (json) print_json(all);
    if (failed) {
        std::cerr << "imgtool: " << command << ": " << failed << " of " << plan.jobs.size()
                  << " inputs failed\n";
        return kExitFailure;
    }
    return kExitOk;
}

}  // namespace imgtool::cli
