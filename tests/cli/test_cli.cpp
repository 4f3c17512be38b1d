// The command-line tool end to end, driven in-process.
#include "cli_runner.hpp"

#include "robopack/io/order_json.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
const fs::path kSource = ROBOPACK_SOURCE_DIR;

using Result = robopack::test::CliResult;
Result run(const std::vector<std::string>& args) { return robopack::test::run_cli(args); }

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(ROBOPACK_BINARY_DIR) / "test-tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(Cli, HelpAndVersionExitZero) {
  const Result h = run({"--help"});
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("plan"), std::string::npos);
  EXPECT_NE(h.out.find("evaluate"), std::string::npos);
  EXPECT_EQ(run({"--version"}).code, 0);
}

TEST(Cli, UsageErrorsExitNonZero) {
  EXPECT_NE(run({}).code, 0);
  EXPECT_NE(run({"plan"}).code, 0);  // ORDER and -o are required
  EXPECT_NE(run({"frobnicate"}).code, 0);
  const Result r = run({"plan", (kSource / "examples/paper/order.json").string(), "-o", "x.json",
                        "--planner", "magic"});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--planner"), std::string::npos) << r.err;
}

TEST(Cli, EveryKindOfBadOrderIsRefusedAndNothingIsWritten) {
  const fs::path dir = kSource / "tests/data/bad-orders";
  const json cases = json::parse(robopack::io::read_text_file(dir / "cases.json"));
  const fs::path tmp = temp_dir("bad-orders");
  for (const auto& c : cases) {
    const fs::path order = dir / c["file"].get<std::string>();
    for (const std::string cmd : {"plan", "pack"}) {
      const fs::path out = tmp / (cmd == "plan" ? "plan.json" : "run");
      const Result r = run({cmd, order.string(), "-o", out.string(), "--quiet"});
      EXPECT_EQ(r.code, 1) << cmd << " " << order;
      EXPECT_NE(r.err.find("robopack: error: " + order.string() + ": "), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(c["expect"].get<std::string>()), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(out)) << cmd << " wrote " << out << " for " << order;
    }
  }
}

TEST(Cli, MissingOrderFileIsNamed) {
  const Result r = run({"plan", "/nonexistent/order.json", "-o", "/tmp/x.json", "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/nonexistent/order.json: cannot open file"), std::string::npos) << r.err;
}

TEST(Cli, PlanThenEvaluatePrintsTheKeysScriptsRelyOn) {
  const fs::path tmp = temp_dir("plan-evaluate");
  const std::string order = (kSource / "examples/paper/order.json").string();
  const std::string plan = (tmp / "plan.json").string();
  for (const std::string planner : {"pso", "robopack"}) {
    const Result p = run({"plan", order, "--planner", planner, "--seed", "1", "--particles", "20",
                          "--iterations", "50", "-o", plan, "--quiet"});
    ASSERT_EQ(p.code, 0) << p.err;
    ASSERT_TRUE(fs::exists(plan));
    const Result e = run({"evaluate", order, plan, "--json"});
    ASSERT_EQ(e.code, 0) << e.err;
    const json m = json::parse(e.out);
    for (const char* key :
         {"items_total", "items_packed", "overlap_volume_m3", "outside_volume_m3",
          "unsupported_area_m2", "paper_unsupported_area_m2", "rule_violations", "violations",
          "cog_height_m", "cog_offset_m", "min_support_ratio", "unstable_items", "utilization",
          "objective_F"})
      EXPECT_TRUE(m.contains(key)) << planner << ": missing " << key;
    EXPECT_EQ(m["items_total"], 11);
    // The count is of distinct (rule, item) pairs; the list has one entry per offending pair.
    EXPECT_LE(m["rule_violations"].get<std::size_t>(), m["violations"].size());
    EXPECT_EQ(m["rule_violations"].get<int>() == 0, m["violations"].empty());
  }
}

TEST(Cli, PackWritesTheRunFolderAndPrintsTheMetricsTable) {
  // The whole job but the (slow) simulated execution, which tests/sim covers.
  const fs::path tmp = temp_dir("pack");
  const fs::path run_dir = tmp / "run";
  const Result r = run({"pack", (kSource / "examples/paper/order.json").string(), "-o",
                        run_dir.string(), "--no-execute"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"plan.json", "metrics.json", "trajectories.json", "verify.json", "report.html"})
    EXPECT_TRUE(fs::exists(run_dir / f)) << f;
  EXPECT_FALSE(fs::exists(run_dir / "execute.json"));
  EXPECT_NE(r.out.find("planner: robopack"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("physics check: "), std::string::npos) << r.out;
  // Stages are announced on stderr, numbered.
  EXPECT_NE(r.err.find("[1/4] planning the arrangement"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[4/4] writing the HTML report"), std::string::npos) << r.err;
  const json plan = json::parse(robopack::io::read_text_file(run_dir / "plan.json"));
  EXPECT_EQ(plan["metrics"]["items_packed"], 11);
  const json verify = json::parse(robopack::io::read_text_file(run_dir / "verify.json"));
  EXPECT_EQ(verify["items_checked"], 11);
}
