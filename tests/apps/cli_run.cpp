// Running the imgtool binary: fork + execve with stdin from a file (or /dev/null) and stdout /
// stderr redirected to files in the test's scratch folder, so both are captured separately and
// a large output cannot dead-lock a pipe.
#include "cli_run.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "color/core/image.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"

extern char** environ;

namespace imgtool::clitest {

namespace {

// A hung binary must not hang the suite.
constexpr auto kTimeout = std::chrono::seconds(120);

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::string truncated(const std::string& s, std::size_t max = 2000) {
    if (s.size() <= max) return s;
    return s.substr(0, max) + "... (" + std::to_string(s.size()) + " bytes in all)";
}

std::string printable(const std::string& s) {
    std::string out;
    for (unsigned char c : s) {
        if (c == '\n' || c == '\t' || (c >= 0x20 && c < 0x7f) || c >= 0x80) {
            out += char(c);
        } else {
            out += "\\x";
            out += "0123456789abcdef"[c >> 4];
            out += "0123456789abcdef"[c & 15];
        }
    }
    return out;
}

}  // namespace

std::vector<std::string> RunResult::out_lines() const { return split_lines(out); }
std::vector<std::string> RunResult::err_lines() const { return split_lines(err); }

std::ostream& operator<<(std::ostream& os, const RunResult& r) {
    os << "\n  command: " << r.command << "\n  exit:    " << r.exit_code
       << (r.timed_out ? " (timed out, killed)" : "") << "\n  stdout:  "
       << printable(truncated(r.out)) << "\n  stderr:  " << printable(truncated(r.err)) << "\n";
    return os;
}

std::string imgtool_binary() { return IMGTOOL_BINARY; }

std::string repo_path(const std::string& relative) {
    return (fs::path(IMGTOOL_SOURCE_DIR) / relative).string();
}
std::string kodim01() { return repo_path("data/images/kodim01.png"); }
std::string kodim03() { return repo_path("data/images/kodim03.png"); }

std::string shell_quote(const std::string& word) {
    std::string q = "'";
    for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

void CliTest::SetUp() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (char& ch : name) {
        if (ch == '/') ch = '_';
    }
    scratch_ = fs::path(IMGTOOL_TEST_TMP) / "cli" / name;
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
    tmpdir_ = scratch_ / "tmp";
    fs::create_directories(tmpdir_);
}

RunResult CliTest::imgtool(const std::vector<std::string>& args, const std::string& stdin_path) {
    std::vector<std::string> argv{imgtool_binary()};
    argv.insert(argv.end(), args.begin(), args.end());
    return run(argv, stdin_path);
}

RunResult CliTest::shell(const std::string& script) { return run({"/bin/sh", "-c", script}); }

RunResult CliTest::run(const std::vector<std::string>& argv, const std::string& stdin_path) {
    RunResult r;
    for (const auto& a : argv) r.command += (r.command.empty() ? "" : " ") + shell_quote(a);

    // Everything the child needs is prepared before fork().
    static int counter = 0;
    const std::string tag = std::to_string(++counter);
    const std::string out_path = (scratch_ / (".stdout-" + tag)).string();
    const std::string err_path = (scratch_ / (".stderr-" + tag)).string();
    const std::string in_path = stdin_path.empty() ? "/dev/null" : stdin_path;
    const std::string cwd = scratch_.string();

    std::vector<std::string> env_strings;
    for (char** e = environ; *e; ++e) {
        if (std::strncmp(*e, "TMPDIR=", 7) != 0 && std::strncmp(*e, "IMGTOOL=", 8) != 0)
            env_strings.emplace_back(*e);
    }
    env_strings.push_back("TMPDIR=" + tmpdir_.string());
    env_strings.push_back("IMGTOOL=" + imgtool_binary());
    std::vector<char*> envp, args;
    for (auto& s : env_strings) envp.push_back(s.data());
    envp.push_back(nullptr);
    std::vector<std::string> argv_copy = argv;
    for (auto& s : argv_copy) args.push_back(s.data());
    args.push_back(nullptr);

    const pid_t pid = ::fork();
    if (pid < 0) {
        ADD_FAILURE() << "fork failed: " << std::strerror(errno);
        return r;
    }
    if (pid == 0) {
        int in = ::open(in_path.c_str(), O_RDONLY);
        int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || out < 0 || err < 0 || ::dup2(in, 0) < 0 || ::dup2(out, 1) < 0 ||
            ::dup2(err, 2) < 0 || ::chdir(cwd.c_str()) != 0) {
            ::_exit(126);
        }
        ::execve(args[0], args.data(), envp.data());
        ::_exit(127);
    }

    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + kTimeout;
    for (;;) {
        pid_t w = ::waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        if (w < 0 && errno != EINTR) {
            ADD_FAILURE() << "waitpid failed: " << std::strerror(errno);
            return r;
        }
        if (std::chrono::steady_clock::now() > deadline) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            r.timed_out = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (WIFEXITED(status)) {
        r.exit_code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
        r.exit_code = 128 + WTERMSIG(status);
    }
    r.out = read_bytes(out_path);
    r.err = read_bytes(err_path);
    std::error_code ec;
    fs::remove(out_path, ec);
    fs::remove(err_path, ec);
    if (r.timed_out) ADD_FAILURE() << "timed out" << r;
    return r;
}

nlohmann::json CliTest::parse_json(const RunResult& r) {
    try {
        return nlohmann::json::parse(r.out);
    } catch (const nlohmann::json::exception& e) {
        ADD_FAILURE() << "stdout is not JSON: " << e.what() << r;
        return nullptr;
    }
}

std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        ADD_FAILURE() << "cannot read " << path;
        return {};
    }
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_bytes(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    ASSERT_TRUE(out.good()) << "cannot write " << path;
}

std::vector<std::string> leftover_temporaries(const fs::path& dir) {
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (!name.empty() && name[0] == '.' && name.find(".tmp-") != std::string::npos)
            found.push_back(name);
    }
    return found;
}

std::size_t entry_count(const fs::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

void write_test_png(const std::string& path, int width, int height, int channels) {
    auto img = Image::create(width, height, channels, SampleType::uint8, ColorSpace::srgb);
    ASSERT_TRUE(img) << img.error().describe();
    for (int y = 0; y < height; ++y) {
        auto* row = img->row_as<std::uint8_t>(y);
        for (int x = 0; x < width; ++x) {
            for (int c = 0; c < channels; ++c) {
                const bool alpha = c == channels - 1 && (channels == 2 || channels == 4);
                const int v = alpha ? 64 + (x * 191) / std::max(1, width - 1)
                                    : (x * 255 / std::max(1, width - 1) + y * 3 + c * 40) % 256;
                row[std::size_t(x) * channels + c] = std::uint8_t(v);
            }
        }
    }
    auto st = write_image(path, img->view());
    ASSERT_TRUE(st) << st.error().describe();
}

ImageInfo probe(const std::string& file) {
    auto info = probe_image(file);
    if (!info) {
        ADD_FAILURE() << info.error().describe();
        return {};
    }
    return *info;
}

void save_as(const std::string& src, const std::string& dst, int channels, int quality) {
    auto img = read_image(src);
    ASSERT_TRUE(img) << img.error().describe();
    if (channels != 0 && channels != img->channels()) {
        auto c = convert_channels(img->view(), channels);
        ASSERT_TRUE(c) << c.error().describe();
        *img = std::move(*c);
    }
    WriteOptions options;
    options.quality = quality;
    options.fsync = false;
    auto st = write_image(dst, img->view(), options);
    ASSERT_TRUE(st) << st.error().describe();
}

::testing::AssertionResult same_decoded_pixels(const std::string& a, const std::string& b) {
    auto ia = read_image(a);
    if (!ia) return ::testing::AssertionFailure() << ia.error().describe();
    auto ib = read_image(b);
    if (!ib) return ::testing::AssertionFailure() << ib.error().describe();
    auto shape = [](const Image& i) {
        return std::to_string(i.width()) + "x" + std::to_string(i.height()) + "x" +
               std::to_string(i.channels()) + " " + std::string(to_string(i.type()));
    };
    if (shape(*ia) != shape(*ib)) {
        return ::testing::AssertionFailure()
               << a << " is " << shape(*ia) << " but " << b << " is " << shape(*ib);
    }
    if (!same_pixels(ia->view(), ib->view())) {
        return ::testing::AssertionFailure() << a << " and " << b << " differ in some sample";
    }
    return ::testing::AssertionSuccess();
}

}  // namespace imgtool::clitest
