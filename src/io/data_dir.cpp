#include "robopack/io/data_dir.hpp"

#include "robopack/core/error.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <string>
#include <system_error>
#include <vector>

namespace robopack::io {
namespace fs = std::filesystem;
namespace {

constexpr const char* kEnv = "ROBOPACK_DATA_DIR";
const fs::path kRelative = fs::path("share") / "robopack" / "data";

void anchor() {}

// The folders to search from: the shared object holding this code (dladdr names the main
// program by its argv[0], which may be relative, so only an absolute name is taken), then the
// executable.
std::vector<fs::path> start_folders() {
  std::vector<fs::path> out;
  auto add = [&](const fs::path& binary) {
    std::error_code ec;
    const fs::path real = fs::canonical(binary, ec);
    if (ec || real.parent_path().empty()) return;
    for (const auto& f : out)
      if (f == real.parent_path()) return;
    out.push_back(real.parent_path());
  };
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&anchor), &info) != 0 && info.dli_fname != nullptr &&
      fs::path(info.dli_fname).is_absolute())
    add(info.dli_fname);
  add("/proc/self/exe");
  return out;
}

fs::path resolved(const fs::path& p) {
  std::error_code ec;
  const fs::path r = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? p : r;
}

}  // namespace

std::optional<fs::path> find_data_dir() {
  if (const char* env = std::getenv(kEnv); env != nullptr && *env != '\0') {
    std::error_code ec;
    if (!fs::is_directory(env, ec))
      throw Error(std::string(kEnv) + "=" + env + ": not a folder (it names robopack's data folder, " +
                  "the one holding robots/ and cells/)");
    return resolved(env);
  }
  for (const fs::path& start : start_folders()) {
    for (fs::path d = start;; d = d.parent_path()) {
      std::error_code ec;
      if (fs::is_directory(d / kRelative, ec)) return resolved(d / kRelative);
      if (d == d.root_path() || d.parent_path() == d) break;
    }
  }
  return std::nullopt;
}

fs::path data_dir() {
  if (auto d = find_data_dir()) return *d;
  std::string looked;
  for (const fs::path& start : start_folders()) looked += (looked.empty() ? "" : ", ") + start.string();
  throw Error("robopack's data folder (robots/, cells/) was not found: no " + kRelative.string() +
              " in " + (looked.empty() ? std::string("the running binary's folder") : looked) +
              " or its parents. Set " + kEnv + " to the installed <prefix>/share/robopack/data " +
              "(or the source tree's data/), or pass a cell file explicitly");
}

}  // namespace robopack::io
