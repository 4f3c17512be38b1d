#pragma once
// Test helper: run the robopack CLI in-process and capture what it prints.

#include "commands.hpp"

#include <gtest/gtest.h>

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

/// An empty scratch directory `name` under the build tree's test-tmp/, inside a folder named
/// after the running test: CTest runs tests in parallel, and two tests sharing a helper that asks
/// for the same name must not remove each other's files.
inline std::filesystem::path temp_dir(const std::string& name) {
  std::string test = "no-test";
  if (const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info()) {
    test = std::string(t->test_suite_name()) + "." + t->name();
    for (char& c : test)
      if (c == '/') c = '_';
  }
  const std::filesystem::path d = std::filesystem::path(ROBOPACK_BINARY_DIR) / "test-tmp" / test / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// Options appended to a command line, and the text its error message must contain.
struct BadOptions {
  std::vector<std::string> args;
  std::string expect;
};

/// For each case, `robopack <base...> <case.args...>` must fail with case.expect on stderr.
inline void expect_option_errors(const std::vector<std::string>& base, const std::vector<BadOptions>& cases) {
  for (const BadOptions& c : cases) {
    std::vector<std::string> args = base;
    args.insert(args.end(), c.args.begin(), c.args.end());
    const CliResult r = run_cli(args);
    EXPECT_NE(r.code, 0) << c.expect;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.expect << "\n" << r.err;
  }
}

}  // namespace robopack::test
