// The bad-input corpus (docs/validation.md): every case of tests/data/bad-* is refused with its
// expected message and exit code, and no file is written or changed.
#include "cli_runner.hpp"

#include "robopack/io/order_json.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kSource = ROBOPACK_SOURCE_DIR;
const fs::path kData = kSource / "tests/data";

/// Every file under `dir` (and the files named in `args`) with its contents.
std::map<std::string, std::string> snapshot(const fs::path& dir, const std::vector<std::string>& args) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    files[e.path().string()] = e.is_regular_file() ? robopack::io::read_text_file(e.path()) : std::string("(folder)");
  for (const std::string& a : args)
    if (fs::is_regular_file(a)) files[a] = robopack::io::read_text_file(a);
  return files;
}

/// `text` with {src}, {data}, {tmp}, {order}, {plan}, {traj} replaced.
std::string expand(std::string text, const fs::path& tmp) {
  const std::vector<std::pair<std::string, std::string>> vars = {
      {"{src}", kSource.string()},
      {"{data}", kData.string()},
      {"{tmp}", tmp.string()},
      {"{order}", (kData / "bad-trajectories/order.json").string()},
      {"{plan}", (kData / "bad-trajectories/plan.json").string()},
      {"{traj}", (kData / "bad-trajectories/trajectory.json").string()}};
  for (const auto& [k, v] : vars)
    for (std::size_t p = text.find(k); p != std::string::npos; p = text.find(k, p + v.size())) text.replace(p, k.size(), v);
  return text;
}

/// Run `args`: exit code `code` (1 for every case: bad input), `expect` on stderr, and every file as it was.
void expect_refused(const std::vector<std::string>& args, const std::string& expect, int code, const fs::path& tmp,
                    const std::string& label) {
  const auto before = snapshot(tmp, args);
  const robopack::test::CliResult r = robopack::test::run_cli(args);
  EXPECT_EQ(r.code, code) << label << "\n" << r.err << r.out;
  EXPECT_NE(r.err.find(expect), std::string::npos) << label << ": expected '" << expect << "' in\n" << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << label << "\n" << r.err;
  const auto after = snapshot(tmp, args);
  for (const auto& [path, text] : after) {
    const auto b = before.find(path);
    if (b == before.end()) ADD_FAILURE() << label << " wrote " << path;
    else if (b->second != text) ADD_FAILURE() << label << " changed " << path;
  }
  for (const auto& [path, text] : before)
    if (!after.count(path)) ADD_FAILURE() << label << " removed " << path;
}

json cases(const std::string& dir) { return json::parse(robopack::io::read_text_file(kData / dir / "cases.json")); }

std::vector<std::string> strings(const json& a, const fs::path& tmp) {
  std::vector<std::string> out;
  for (const json& s : a) out.push_back(expand(s.get<std::string>(), tmp));
  return out;
}

}  // namespace

TEST(BadInputs, PlansBreakingTheirOrderAreRefusedByEveryCommandThatReadsThem) {
  const fs::path tmp = robopack::test::temp_dir("bad-plans");
  for (const json& c : cases("bad-plans")) {
    const std::string plan = (kData / "bad-plans" / c["file"].get<std::string>()).string();
    const std::string order = (kData / "bad-plans/order.json").string();
    const std::string traj = (kData / "bad-trajectories/trajectory.json").string();
    const std::vector<std::vector<std::string>> commands = {
        {"evaluate", order, plan},
        {"verify", order, plan, "-q"},
        {"motion", order, plan, "-o", (tmp / "t.json").string(), "--no-reachability", "-q"},
        {"execute", order, plan, traj, "-q"},
        {"report", order, plan, "-o", (tmp / "r.html").string()}};
    for (const auto& args : commands)
      expect_refused(args, plan + ": " + c["expect"].get<std::string>(), 1, tmp, args[0] + " " + plan);
  }
}

TEST(BadInputs, CellsWithUnknownOrImplausibleFieldsAreRefused) {
  const fs::path tmp = robopack::test::temp_dir("bad-cells");
  for (const json& c : cases("bad-cells")) {
    const std::string cell = (kData / "bad-cells" / c["file"].get<std::string>()).string();
    const std::vector<std::vector<std::string>> commands = {
        {"motion", expand("{order}", tmp), expand("{plan}", tmp), "--cell", cell, "-o", (tmp / "t.json").string(), "-q"},
        {"execute", expand("{order}", tmp), expand("{plan}", tmp), expand("{traj}", tmp), "--cell", cell, "-q"}};
    for (const auto& args : commands)
      expect_refused(args, cell + ": " + c["expect"].get<std::string>(), 1, tmp, args[0] + " " + cell);
  }
}

TEST(BadInputs, TrajectoriesTheRobotCannotFollowOrOfAnotherPlanAreRefusedBeforeExecution) {
  const fs::path tmp = robopack::test::temp_dir("bad-trajectories");
  const json good = json::parse(robopack::io::read_text_file(kData / "bad-trajectories/trajectory.json"));
  for (const json& c : cases("bad-trajectories")) {
    json j = good;
    const std::string kind = c["mutation"].get<std::string>();
    if (kind == "scale_time") {
      for (json& it : j["items"])
        if (it.contains("trajectory"))
          for (json& t : it["trajectory"]["t"]) t = t.get<double>() * c["factor"].get<double>();
    } else if (kind == "set") {
      j[json::json_pointer(c["pointer"].get<std::string>())] = c["value"];
    } else if (kind == "text") {
      // A raw edit of the file's text (duplicate keys, which a JSON value cannot hold).
    } else {
      FAIL() << "unknown mutation " << kind;
    }
    std::string text = j.dump(1);
    if (kind == "text") text.insert(text.find('{') + 1, c["insert"].get<std::string>());
    const fs::path file = tmp / (c["name"].get<std::string>() + ".json");
    robopack::io::write_text_file(file, text);
    std::vector<std::string> args = {"execute", expand("{order}", tmp), expand("{plan}", tmp), file.string(), "-q"};
    if (c.contains("args"))
      for (const std::string& a : strings(c["args"], tmp)) args.push_back(a);
    expect_refused(args, c["expect"].get<std::string>(), 1, tmp, c["name"].get<std::string>());
  }
}

TEST(BadInputs, OptionsOutOfTheirRangeAreRefusedNamingThem) {
  const fs::path tmp = robopack::test::temp_dir("bad-options");
  for (const json& c : cases("bad-options"))
    expect_refused(strings(c["args"], tmp), expand(c["expect"].get<std::string>(), tmp), 1, tmp,
                   c["args"].dump());
}

TEST(BadInputs, OutputsThatWouldDestroyAnInputAreRefused) {
  for (const json& c : cases("bad-paths")) {
    const fs::path tmp = robopack::test::temp_dir("bad-paths");
    for (const json& s : c.value("setup", json::array())) {
      const std::string op = s[0].get<std::string>();
      const fs::path a = expand(s[1].get<std::string>(), tmp), b = s.size() > 2 ? fs::path(expand(s[2].get<std::string>(), tmp)) : fs::path();
      if (op == "copy") fs::copy_file(a, b);
      else if (op == "hardlink") fs::create_hard_link(a, b);
      else if (op == "symlink") fs::create_symlink(a, b);
      else if (op == "write") robopack::io::write_text_file(a, s[2].get<std::string>());
      else FAIL() << "unknown setup " << op;
    }
    expect_refused(strings(c["args"], tmp), expand(c["expect"].get<std::string>(), tmp), 1, tmp,
                   c["args"].dump());
  }
}

TEST(BadInputs, BatchNamesTheLinesOfTheFileCountingBlankLines) {
  const fs::path tmp = robopack::test::temp_dir("bad-batch");
  const robopack::test::CliResult r =
      robopack::test::run_cli({"batch", (kData / "bad-batch/orders.jsonl").string(), "-o", (tmp / "out.jsonl").string(),
                               "-j", "1", "--time-limit", "1"});
  std::vector<json> out;
  for (const robopack::io::NumberedLine& l : robopack::io::jsonl_lines(robopack::io::read_text_file(tmp / "out.jsonl"), "out"))
    out.push_back(json::parse(l.text));
  ASSERT_EQ(out.size(), 3U) << r.err;
  EXPECT_TRUE(out[0].contains("items")) << out[0].dump();
  EXPECT_EQ(out[1]["line"], 3) << out[1].dump();  // blank line 2 counted
  EXPECT_NE(out[1]["error"].get<std::string>().find("orders.jsonl:3: items[0].mass: must be > 0"), std::string::npos);
  EXPECT_EQ(out[2]["line"], 6) << out[2].dump();
  EXPECT_NE(out[2]["error"].get<std::string>().find("orders.jsonl:6: malformed JSON"), std::string::npos);
}
