#pragma once
// Test helper: run the robopack CLI in-process and capture what it prints.

#include "commands.hpp"

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace robopack::test {

/// Exit code and the two output streams of one CLI run.
struct CliResult {
  int code;
  std::string out, err;
};

/// Run `robopack <args...>` in-process.
inline CliResult run_cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  robopack::cli::Io io{out, err};
  const int code = robopack::cli::run(args, io);
  return {code, out.str(), err.str()};
}

/// An empty scratch directory `name` under the build tree's test-tmp/.
inline std::filesystem::path temp_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(ROBOPACK_BINARY_DIR) / "test-tmp" / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace robopack::test
