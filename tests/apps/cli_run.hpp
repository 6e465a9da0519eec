// Helpers of the imgtool end-to-end tests: run the built binary with stdout and stderr captured
// separately, a per-test scratch folder, and small file and image utilities.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "color/core/image_io.hpp"

namespace imgtool::clitest {

namespace fs = std::filesystem;

struct RunResult {
    std::string command;  // the command line, for failure messages
    int exit_code = -1;   // the exit status, or 128 + signal number when killed
    bool timed_out = false;
    std::string out, err;  // everything written to stdout / stderr

    // Lines of stdout / stderr (without the newlines).
    std::vector<std::string> out_lines() const;
    std::vector<std::string> err_lines() const;
};

// Prints the command, exit code, stdout and stderr (both truncated) — for `<< result` after an
// assertion.
std::ostream& operator<<(std::ostream& os, const RunResult& r);

// Path of the imgtool binary under test.
std::string imgtool_binary();
// Path of a file in the repository, e.g. repo_path("data/images/kodim01.png").
std::string repo_path(const std::string& relative);
std::string kodim01();
std::string kodim03();

// Single-quotes a word for /bin/sh.
std::string shell_quote(const std::string& word);

// The fixture of every CLI test: a fresh scratch folder named after the test (under
// IMGTOOL_TEST_TMP/cli), in which the binary runs, with TMPDIR pointing at scratch/tmp.
class CliTest : public ::testing::Test {
protected:
    void SetUp() override;

    // Runs imgtool with these arguments; stdin reads `stdin_path` (empty: /dev/null).
    RunResult imgtool(const std::vector<std::string>& args, const std::string& stdin_path = {});
    // Runs `/bin/sh -c script`, with $IMGTOOL set to the binary.
    RunResult shell(const std::string& script);
    // Runs any program (argv[0] is a path).
    RunResult run(const std::vector<std::string>& argv, const std::string& stdin_path = {});

    // A path in the scratch folder.
    std::string path(const std::string& name) const { return (scratch_ / name).string(); }
    const fs::path& scratch() const { return scratch_; }
    const fs::path& tmpdir() const { return tmpdir_; }

    // Parses stdout as one JSON value; records a test failure (and returns null) if it is not.
    static nlohmann::json parse_json(const RunResult& r);

private:
    fs::path scratch_, tmpdir_;
};

// Whole file as bytes in a string; empty when it cannot be read (with a test failure).
std::string read_bytes(const std::string& path);
void write_bytes(const std::string& path, const std::string& bytes);

// Files in `dir` that look like imgtool's temporary files ('.' + name + ".tmp-XXXXXX").
std::vector<std::string> leftover_temporaries(const fs::path& dir);
// Number of entries in a folder.
std::size_t entry_count(const fs::path& dir);

// Writes a deterministic smooth test image (gradients, optional alpha ramp) as a PNG.
void write_test_png(const std::string& path, int width, int height, int channels);

// In-process (no imgtool run, to keep the suite fast): what imgtool::probe_image says of a
// file (a test failure and a default ImageInfo when it cannot), and a re-encode of `src` as
// `dst` (format from the extension) with an optional channel count (0 = keep) and quality.
ImageInfo probe(const std::string& file);
void save_as(const std::string& src, const std::string& dst, int channels = 0, int quality = 95);

// Decodes both files with imgtool::read_image; true when sizes, channels, types and every
// sample agree. Records a test failure with the reason otherwise.
::testing::AssertionResult same_decoded_pixels(const std::string& a, const std::string& b);

}  // namespace imgtool::clitest
