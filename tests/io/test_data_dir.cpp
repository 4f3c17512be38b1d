#include "robopack/core/error.hpp"
#include "robopack/io/data_dir.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

using namespace robopack;
namespace fs = std::filesystem;

namespace {
const fs::path kSource = ROBOPACK_SOURCE_DIR;

// Sets (or unsets) ROBOPACK_DATA_DIR for one test and puts back what was there.
class DataDirEnv {
 public:
  explicit DataDirEnv(const std::optional<std::string>& value) {
    if (const char* old = std::getenv("ROBOPACK_DATA_DIR")) old_ = old;
    if (value)
      ::setenv("ROBOPACK_DATA_DIR", value->c_str(), 1);
    else
      ::unsetenv("ROBOPACK_DATA_DIR");
  }
  ~DataDirEnv() {
    if (old_)
      ::setenv("ROBOPACK_DATA_DIR", old_->c_str(), 1);
    else
      ::unsetenv("ROBOPACK_DATA_DIR");
  }
  DataDirEnv(const DataDirEnv&) = delete;
  DataDirEnv& operator=(const DataDirEnv&) = delete;

 private:
  std::optional<std::string> old_;
};
}  // namespace

// In a build folder a test finds <build>/share/robopack/data, the link to the source tree's data/.
TEST(DataDir, BuildFolderFindsTheSourceTreesData) {
  const DataDirEnv env(std::nullopt);
  const std::optional<fs::path> d = io::find_data_dir();
  ASSERT_TRUE(d.has_value());
  EXPECT_TRUE(d->is_absolute());
  EXPECT_TRUE(fs::equivalent(*d, kSource / "data")) << *d;
  EXPECT_TRUE(fs::is_regular_file(*d / "cells" / "default.json"));
  EXPECT_EQ(io::data_dir(), *d);
}

// An empty ROBOPACK_DATA_DIR counts as unset.
TEST(DataDir, EmptyVariableIsIgnored) {
  const DataDirEnv env(std::string{});
  ASSERT_TRUE(io::find_data_dir().has_value());
  EXPECT_TRUE(fs::equivalent(io::data_dir(), kSource / "data"));
}

TEST(DataDir, VariableWins) {
  const fs::path dir = fs::temp_directory_path() / ("robopack-data-dir-test-" + std::to_string(::getpid()));
  fs::create_directories(dir / "cells");
  {
    const DataDirEnv env(dir.string());
    EXPECT_EQ(io::data_dir(), fs::canonical(dir));
  }
  fs::remove_all(dir);
}

TEST(DataDir, VariableNamingNoFolderIsRefused) {
  const std::string missing = "/nonexistent/robopack-data";
  const DataDirEnv env(missing);
  try {
    io::data_dir();
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ROBOPACK_DATA_DIR=" + missing), std::string::npos) << what;
    EXPECT_NE(what.find("not a folder"), std::string::npos) << what;
  }
}
