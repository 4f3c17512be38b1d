#pragma once
// Test helper: run the robopack CLI in-process and capture what it prints.

#include "commands.hpp"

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

}  // namespace robopack::test
