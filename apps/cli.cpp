// Shared CLI helpers: error and warning lines, JSON printing, terminal progress.
#include "apps/cli.hpp"

#include <unistd.h>

#include <iostream>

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

void Progress::done() {
    if (active_ && count_ > 0) std::cerr << "\r\033[K" << std::flush;
    active_ = false;
}

void set_examples(CLI::App& sub, const std::vector<std::string>& examples) {
    std::string text = "\nExamples:\n";
    for (const auto& e : examples) text += "  " + e + "\n";
    sub.footer(text);
}

}  // namespace imgtool::cli
