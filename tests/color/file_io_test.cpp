// Whole-file reads and atomic writes: typed errors, limits, no leftovers, old file kept.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "color/core/file_io.hpp"
#include "test_util.hpp"

namespace imgtool {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
}

// Files in dir whose names mark them as imgtool temporaries.
int leftover_temporaries(const fs::path& dir) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().filename().string().find(".tmp-") != std::string::npos) ++n;
    }
    return n;
}

TEST(FileIo, WriteThenReadRoundTrips) {
    auto dir = test::scratch_dir();
    const std::string path = (dir / "a.bin").string();
    ASSERT_TRUE(write_file_atomic(path, bytes_of("hello\0world")).ok());
    auto back = read_file_bytes(path);
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(*back, bytes_of("hello\0world"));
    EXPECT_EQ(leftover_temporaries(dir), 0);
}

TEST(FileIo, ReplacesAnExistingFileWithNormalPermissions) {
    auto dir = test::scratch_dir();
    const fs::path path = dir / "a.txt";
    ASSERT_TRUE(write_file_atomic(path.string(), bytes_of("old")).ok());
    ASSERT_TRUE(write_file_atomic(path.string(), bytes_of("new contents")).ok());
    EXPECT_EQ(slurp(path), "new contents");
    auto perms = fs::status(path).permissions();
    EXPECT_NE(perms & fs::perms::owner_read, fs::perms::none);
    EXPECT_NE(perms & fs::perms::group_read, fs::perms::none);  // not mkstemp's 0600
}

TEST(FileIo, MissingFileAndDirectoryAreTypedErrors) {
    auto dir = test::scratch_dir();
    auto missing = read_file_bytes((dir / "nope.png").string());
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().kind, ErrorKind::file_not_found);
    EXPECT_NE(missing.error().describe().find("nope.png"), std::string::npos);
    auto folder = read_file_bytes(dir.string());
    ASSERT_FALSE(folder.ok());
    EXPECT_EQ(folder.error().kind, ErrorKind::unreadable);
}

TEST(FileIo, SizeLimitIsEnforced) {
    auto dir = test::scratch_dir();
    const std::string path = (dir / "big.bin").string();
    ASSERT_TRUE(write_file_atomic(path, std::vector<std::uint8_t>(1000, 7)).ok());
    auto r = read_file_bytes(path, 999);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::limit_exceeded);
    EXPECT_TRUE(read_file_bytes(path, 1000).ok());
}

TEST(FileIo, FailedWriteLeavesTheOldFileAndNoTemporary) {
    auto dir = test::scratch_dir();
    // The target is a non-empty folder: the final rename must fail, and nothing may change.
    fs::create_directories(dir / "target" / "inside");
    Status st = write_file_atomic((dir / "target").string(), bytes_of("x"));
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().kind, ErrorKind::write_failed);
    EXPECT_TRUE(fs::is_directory(dir / "target" / "inside"));
    EXPECT_EQ(leftover_temporaries(dir), 0);
    // A folder that does not exist: error, nothing created.
    Status st2 = write_file_atomic((dir / "no" / "such" / "f.bin").string(), bytes_of("x"));
    ASSERT_FALSE(st2.ok());
    EXPECT_FALSE(fs::exists(dir / "no"));
}

TEST(FileIo, TempFileIsRemovedUnlessCommitted) {
    auto dir = test::scratch_dir();
    std::string temp_path;
    {
        auto t = TempFile::create_beside((dir / "out.png").string(), ".png");
        ASSERT_TRUE(t.ok());
        temp_path = t->path();
        EXPECT_TRUE(fs::exists(temp_path));
        EXPECT_EQ(fs::path(temp_path).extension(), ".png");
        EXPECT_EQ(fs::path(temp_path).parent_path(), dir);
    }
    EXPECT_FALSE(fs::exists(temp_path));
    EXPECT_FALSE(fs::exists(dir / "out.png"));
    auto t = TempFile::create_beside((dir / "out.png").string(), "");
    ASSERT_TRUE(t.ok());
    ASSERT_TRUE(t->write(bytes_of("abc")).ok());
    ASSERT_TRUE(t->commit((dir / "out.png").string(), {}).ok());
    EXPECT_EQ(slurp(dir / "out.png"), "abc");
    EXPECT_EQ(leftover_temporaries(dir), 0);
}

}  // namespace
}  // namespace imgtool
