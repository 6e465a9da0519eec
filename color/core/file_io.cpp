// Whole-file reads and atomic writes (temporary file + fsync + rename) on POSIX.
#include "color/core/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace imgtool {

std::string ascii_lower(std::string s) {
    for (char& c : s) {
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    }
    return s;
}

std::string file_extension(const std::string& path) {
    const std::string ext = std::filesystem::path(path).extension().string();
    return ext.empty() ? std::string() : ascii_lower(ext.substr(1));
}

Error open_error(const std::string& path, int err, const char* action) {
    ErrorKind kind = err == ENOENT || err == ENOTDIR ? ErrorKind::file_not_found
                                                     : ErrorKind::unreadable;
    std::string what = err == ENOENT ? "no such file" : std::strerror(err);
    return make_error(kind, std::string("cannot ") + action + ": " + what, path);
}

namespace {

// read() until EOF or error; appends to out. Returns errno, 0 on success.
int read_all(int fd, std::vector<std::uint8_t>& out, std::uint64_t max_bytes, bool& too_big) {
    std::uint8_t buf[1 << 16];
    for (;;) {
        ssize_t n = ::read(fd, buf, sizeof buf);
        if (n == 0) return 0;
        if (n < 0) {
            if (errno == EINTR) continue;
            return errno;
        }
        if (out.size() + std::uint64_t(n) > max_bytes) {
            too_big = true;
            return 0;
        }
        out.insert(out.end(), buf, buf + n);
    }
}

int write_all(int fd, std::span<const std::uint8_t> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            return errno;
        }
        done += std::size_t(n);
    }
    return 0;
}

}  // namespace

Result<std::vector<std::uint8_t>> read_file_bytes(const std::string& path,
                                                  std::uint64_t max_bytes) {
    const bool is_stdin = path == "-";
    int fd = is_stdin ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return open_error(path, errno, "open");
    std::vector<std::uint8_t> out;
    struct stat st {};
    if (!is_stdin && ::fstat(fd, &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            ::close(fd);
            return make_error(ErrorKind::unreadable, "is a directory, not a file", path);
        }
        if (S_ISREG(st.st_mode)) {
            if (std::uint64_t(st.st_size) > max_bytes) {
                ::close(fd);
                return make_error(ErrorKind::limit_exceeded,
                                  "file of " + std::to_string(st.st_size) +
                                      " bytes exceeds the limit of " + std::to_string(max_bytes),
                                  path);
            }
            out.reserve(std::size_t(st.st_size));
        }
    }
    bool too_big = false;
    int err = read_all(fd, out, max_bytes, too_big);
    if (!is_stdin) ::close(fd);
    if (err) return open_error(is_stdin ? "<stdin>" : path, err, "read");
    if (too_big) {
        return make_error(ErrorKind::limit_exceeded,
                          "input exceeds the limit of " + std::to_string(max_bytes) + " bytes",
                          is_stdin ? "<stdin>" : path);
    }
    return out;
}

Result<TempFile> TempFile::create_beside(const std::string& target, const std::string& suffix) {
    namespace fs = std::filesystem;
    const fs::path t(target);
    if (t.filename().empty() || t.filename() == "." || t.filename() == "..") {
        return make_error(ErrorKind::write_failed, "output path names a folder, not a file",
                          target);
    }
    fs::path dir = t.parent_path();
    if (dir.empty()) dir = ".";
    // Built by appending: GCC 12 at -O3 warns falsely (-Wrestrict) on "." + std::string.
    std::string name(".");
    name.append(t.filename().string()).append(".tmp-XXXXXX").append(suffix);
    std::string templ = (dir / name).string();
    int fd = ::mkostemps(templ.data(), int(suffix.size()), O_CLOEXEC);
    if (fd < 0) {
        int err = errno;
        return make_error(ErrorKind::write_failed,
                          std::string("cannot create a temporary file in ") + dir.string() +
                              ": " + std::strerror(err),
                          target);
    }
    return TempFile(std::move(templ), fd);
}

Result<TempFile> TempFile::create_in_tmpdir(const std::string& suffix) {
    std::error_code ec;
    auto dir = std::filesystem::temp_directory_path(ec);
    if (ec) dir = "/tmp";
    return create_beside((dir / "imgtool").string(), suffix);
}

TempFile::TempFile(TempFile&& other) noexcept
    : path_(std::move(other.path_)), fd_(other.fd_), committed_(other.committed_) {
    other.fd_ = -1;
    other.committed_ = true;  // the moved-from object owns nothing
}

TempFile::~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(path_.c_str());
}

Status TempFile::write(std::span<const std::uint8_t> bytes) {
    if (int err = write_all(fd_, bytes)) {
        return make_error(ErrorKind::write_failed, std::string("cannot write: ") +
                                                       std::strerror(err), path_);
    }
    return {};
}

Status TempFile::commit(const std::string& target, const AtomicWriteOptions& options) {
    auto fail = [&](int err, const char* what) -> Status {
        return make_error(ErrorKind::write_failed,
                          std::string(what) + ": " + std::strerror(err) +
                              " (the existing file, if any, is unchanged)",
                          target);
    };
    // mkstemp creates 0600; give the file the usual permissions of a new file (0666 & ~umask).
    mode_t mask = ::umask(0);
    ::umask(mask);
    if (::fchmod(fd_, 0666 & ~mask) != 0) return fail(errno, "cannot set permissions");
    if (options.fsync && ::fsync(fd_) != 0) return fail(errno, "cannot flush");
    int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0) return fail(errno, "cannot close");
    if (::rename(path_.c_str(), target.c_str()) != 0) {
        return fail(errno, "cannot rename the temporary file into place");
    }
    committed_ = true;
    return {};
}

Status write_file_atomic(const std::string& path, std::span<const std::uint8_t> bytes,
                         const AtomicWriteOptions& options) {
    if (path == "-") {
        if (int err = write_all(STDOUT_FILENO, bytes)) {
            return make_error(ErrorKind::write_failed,
                              std::string("cannot write: ") + std::strerror(err), "<stdout>");
        }
        return {};
    }
    auto temp = TempFile::create_beside(path, "");
    if (!temp) return temp.error();
    if (auto st = temp->write(bytes); !st) return st;
    return temp->commit(path, options);
}

}  // namespace imgtool
