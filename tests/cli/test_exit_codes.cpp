// One exit-code scheme for every command (core/status.hpp, README "Exit codes"): 0 ok, 1 error,
// 2 partial, 3 failed, 130 interrupted; the JSON results carry the same status.
#include "cli_runner.hpp"

#include "robopack/core/status.hpp"
#include "robopack/io/order_json.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using nlohmann::json;
using robopack::test::run_cli;
using robopack::test::temp_dir;

namespace {

const fs::path kSource = ROBOPACK_SOURCE_DIR;
const std::string kPaper = (kSource / "examples/paper/order.json").string();

/// An order of which only one item fits: three 100 x 100 x 60 mm boxes in a 100 mm cube.
fs::path crowded_order(const fs::path& dir) {
  const fs::path p = dir / "crowded.json";
  std::ofstream(p) << R"({"units": "mm", "mass_units": "g", "container": {"size": [104, 104, 104]},
    "items": [{"id": "a", "size": [100, 100, 60], "mass": 300},
              {"id": "b", "size": [100, 100, 60], "mass": 300},
              {"id": "c", "size": [100, 100, 60], "mass": 300}], "rules": []})";
  return p;
}

robopack::Status status_in(const fs::path& file) {
  return robopack::parse_status(json::parse(robopack::io::read_text_file(file)).at("status").get<std::string>());
}

std::size_t option_lines(const std::string& help) {
  std::istringstream in(help);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("  -", 0) == 0) ++n;
  return n;
}

}  // namespace

TEST(ExitCodes, HelpIsZeroAndEveryUsageErrorIsOne) {
  EXPECT_EQ(run_cli({"--help"}).code, 0);
  EXPECT_EQ(run_cli({"--version"}).code, 0);
  EXPECT_EQ(run_cli({}).code, 1);
  EXPECT_EQ(run_cli({"frobnicate"}).code, 1);
  EXPECT_EQ(run_cli({"plan"}).code, 1);
  EXPECT_EQ(run_cli({"plan", kPaper, "-o", "x.json", "--planner", "magic"}).code, 1);
  EXPECT_EQ(run_cli({"pack", kPaper, "--candidates", "0"}).code, 1);
}

TEST(ExitCodes, PackHelpShowsTheProductsOptionsAndHelpAllTheRest) {
  const auto help = run_cli({"pack", "--help"});
  ASSERT_EQ(help.code, 0);
  EXPECT_LE(option_lines(help.out), 18u) << help.out;
  for (const char* group : {"Input and output", "Planner", "Physics-screened candidates", "Stages"})
    EXPECT_NE(help.out.find(group), std::string::npos) << group;
  EXPECT_EQ(help.out.find("--replan-rounds"), std::string::npos) << help.out;
  EXPECT_EQ(help.out.find("--rating-release-gaps"), std::string::npos) << help.out;
  const auto all = run_cli({"pack", "--help-all"});
  ASSERT_EQ(all.code, 0);
  EXPECT_NE(all.out.find("--replan-rounds"), std::string::npos) << all.out;
  EXPECT_NE(all.out.find("--rating-release-gaps"), std::string::npos) << all.out;
  EXPECT_NE(all.out.find("--min-support"), std::string::npos) << all.out;
  EXPECT_GT(option_lines(all.out), option_lines(help.out));
  // The hidden options still parse without --help-all.
  const fs::path tmp = temp_dir("exit-hidden");
  EXPECT_EQ(run_cli({"pack", kPaper, "-o", (tmp / "run").string(), "--no-motion", "--no-verify", "--no-report",
                     "--replan-rounds", "2", "--min-support", "0.8", "-q"})
                .code,
            0);
}

TEST(ExitCodes, APlanThatLeavesItemsOutIsPartial) {
  const fs::path tmp = temp_dir("exit-partial");
  const fs::path order = crowded_order(tmp), plan = tmp / "plan.json";
  const auto r = run_cli({"plan", order.string(), "-o", plan.string(), "-q"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(status_in(plan), robopack::Status::partial);
  const auto e = run_cli({"evaluate", order.string(), plan.string(), "--json"});
  EXPECT_EQ(e.code, 2);
  EXPECT_EQ(json::parse(e.out).at("status"), "partial");
  // The whole job says the same, in its exit code and in pack.json.
  const auto p = run_cli({"pack", order.string(), "-o", (tmp / "run").string(), "--no-motion", "--no-verify",
                          "--no-report", "-q"});
  EXPECT_EQ(p.code, 2) << p.err;
  EXPECT_EQ(status_in(tmp / "run" / "pack.json"), robopack::Status::partial);
}

TEST(ExitCodes, ACompletePlanIsZero) {
  const fs::path tmp = temp_dir("exit-ok");
  const fs::path plan = tmp / "plan.json";
  EXPECT_EQ(run_cli({"plan", kPaper, "-o", plan.string(), "-q"}).code, 0);
  EXPECT_EQ(status_in(plan), robopack::Status::ok);
  EXPECT_EQ(run_cli({"evaluate", kPaper, plan.string()}).code, 0);
}

TEST(ExitCodes, VerifyAndMotionExitWithTheStatusTheyWrite) {
  const fs::path tmp = temp_dir("exit-verify");
  const fs::path plan = tmp / "plan.json", traj = tmp / "traj.json";
  ASSERT_EQ(run_cli({"plan", kPaper, "-o", plan.string(), "-q"}).code, 0);
  const auto v = run_cli({"verify", kPaper, plan.string(), "--json", "-q"});
  ASSERT_NE(v.code, 1) << v.err;
  EXPECT_EQ(v.code, robopack::exit_code(robopack::parse_status(json::parse(v.out).at("status").get<std::string>())));
  const auto m = run_cli({"motion", kPaper, plan.string(), "-o", traj.string(), "-q"});
  ASSERT_NE(m.code, 1) << m.err;
  EXPECT_EQ(m.code, robopack::exit_code(status_in(traj)));
}

TEST(ExitCodes, AnOrderWithoutUnitsIsRefusedWithAFix) {
  const fs::path tmp = temp_dir("exit-units");
  const fs::path order = tmp / "no-units.json";
  std::ofstream(order) << R"({"container": {"size": [350, 250, 200]},
    "items": [{"id": "a", "size": [100, 100, 60], "mass": 300}]})";
  const auto r = run_cli({"plan", order.string(), "-o", (tmp / "plan.json").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("units: missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\"units\": \"mm\""), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "plan.json"));
}

TEST(ExitCodes, LengthsAndPressuresTakeAUnitAndBareNumbersAreSi) {
  const fs::path tmp = temp_dir("exit-cli-units");
  const auto plan = run_cli({"plan", kPaper, "-o", (tmp / "p.json").string(), "--cup-diameter", "40"});
  EXPECT_EQ(plan.code, 1);
  EXPECT_NE(plan.err.find("did you mean 40mm?"), std::string::npos) << plan.err;
  EXPECT_EQ(run_cli({"plan", kPaper, "-o", (tmp / "p.json").string(), "--cup-diameter", "4cm", "-q"}).code, 0);
  const auto motion = run_cli({"motion", kPaper, (tmp / "p.json").string(), "-o", (tmp / "t.json").string(),
                               "--vacuum", "60"});
  EXPECT_EQ(motion.code, 1);
  EXPECT_NE(motion.err.find("did you mean 60kPa?"), std::string::npos) << motion.err;
  EXPECT_FALSE(fs::exists(tmp / "t.json"));
}
