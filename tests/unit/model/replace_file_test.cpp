#include "runtime/model/replace_file.h"

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/file_size_limit.h"

namespace anguilla::model {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class ReplaceFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("anguilla_replace_file_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t entries() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}));
  }
  fs::path dir_;
};

// Every result written in one piece (gait files, JUnit reports, plots) goes through it: a
// write that fails part way (the file size limit, as a full disk) keeps the earlier file and
// leaves no temporary behind; a successful one replaces it whole with its mode kept.
TEST_F(ReplaceFile, AFailedWriteKeepsTheEarlierFile) {
  const fs::path path = dir_ / "report.xml";
  std::ofstream(path) << "earlier";
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  std::string why;
  testing::with_file_size_limit(
      100, [&] { why = try_replace_file(path.string(), std::string(1000, 'x')); });
  EXPECT_EQ(why, "File too large (the file is as it was)");
  EXPECT_EQ(read(path), "earlier");
  EXPECT_EQ(entries(), 1u) << "no temporary file left";

  replace_file(path.string(), "new");
  EXPECT_EQ(read(path), "new");
  EXPECT_EQ(fs::status(path).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(entries(), 1u);
}

TEST_F(ReplaceFile, NewFilesDevicesAndFolders) {
  const fs::path fresh = dir_ / "fresh.png";
  replace_file(fresh.string(), std::string("\0png", 4));
  EXPECT_EQ(read(fresh), std::string("\0png", 4));
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(static_cast<mode_t>(fs::status(fresh).permissions()), 0666 & ~mask);
  EXPECT_EQ(try_replace_file("/dev/full", "x"), "No space left on device");
  EXPECT_EQ(try_replace_file("/dev/null", "x"), "");
  try {
    replace_file((dir_ / "no_such_folder" / "f").string(), "x");
    FAIL() << "a missing folder must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "no_such_folder" / "f").string() +
                                         ": write failed: No such file or directory");
  }
}

}  // namespace
}  // namespace anguilla::model
