// CLI tests of the suction cup's orientation filter in `plan` and `pack` (--cup-diameter, its
// default from the default cell's tool rack, the reason of an item left with no face for the cup).
#include "cli_runner.hpp"
#include "planning.hpp"

#include "robopack/io/cell_json.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/motion/cell.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/pack/plan.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {
using robopack::test::run_cli;
using robopack::test::temp_dir;

/// An upright stick whose top face is 41 mm wide (too narrow for the 40 mm cup with its 1 mm
/// margin per side) and a box with faces of 60 mm and more.
std::string write_order(const fs::path& dir) {
  const std::string path = (dir / "order.json").string();
  std::ofstream(path) << R"({"format": "robopack.order/1", "units": "mm", "mass_units": "g",
    "container": {"size": [200, 200, 200]},
    "items": [
      {"id": "stick", "size": [60, 41, 150], "mass": 200, "this_side_up": true},
      {"id": "box", "size": [100, 80, 60], "mass": 300}
    ]})";
  return path;
}

nlohmann::json item(const std::string& plan_file, const std::string& id) {
  std::ifstream in(plan_file);
  const nlohmann::json plan = nlohmann::json::parse(in);
  for (const auto& it : plan.at("items"))
    if (it.at("id") == id) return it;
  return {};
}
}  // namespace

TEST(CliPlanCup, DefaultsAreTheDefaultCellsCups) {
  const robopack::motion::RobotCell cell =
      robopack::motion::load_robot_cell(robopack::io::read_cell_file(robopack::io::default_cell_path()));
  EXPECT_NEAR(robopack::motion::tool_cup_diameter(cell.model), robopack::pack::kDefaultCupDiameter, 1e-12);
  EXPECT_EQ(robopack::motion::cell_cups(cell), robopack::pack::default_cups());
  EXPECT_EQ(cell.cell.rack.cups, robopack::pack::default_cups());
}

TEST(CliPlanCup, ItemsWithoutAFaceForTheCupAreLeftOutWithAReason) {
  const fs::path tmp = temp_dir("plan-cup");
  const std::string order = write_order(tmp);
  const std::string plan = (tmp / "plan.json").string();
  // The default cups (20, 30, 40, 60 mm): the 30 mm cup holds the stick's 41 mm wide top.
  auto r = run_cli({"plan", order, "-o", plan, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(item(plan, "stick").at("packed").get<bool>());
  EXPECT_NEAR(item(plan, "stick").at("cup").get<double>(), 0.030, 1e-12);
  EXPECT_GE(item(plan, "box").at("cup").get<double>(), 0.040 - 1e-12);
  // The 40 mm cup alone: the stick is left out with the reason.
  r = run_cli({"plan", order, "-o", plan, "--quiet", "--cup-diameter", "40mm"});
  ASSERT_EQ(r.code, 2) << r.err;  // partial: the stick is left out
  const nlohmann::json stick = item(plan, "stick");
  EXPECT_FALSE(stick.at("packed").get<bool>());
  const std::string reason = stick.value("reason", "");
  EXPECT_NE(reason.find("40 mm suction cup"), std::string::npos) << reason;
  EXPECT_NE(reason.find("41 x 60 mm"), std::string::npos) << reason;
  EXPECT_TRUE(item(plan, "box").at("packed").get<bool>());
  EXPECT_NEAR(item(plan, "box").at("cup").get<double>(), 0.040, 1e-12);
  // A smaller cup, or no cup filter: both packed (no filter: no cup named).
  for (const char* d : {"30mm", "0"}) {
    r = run_cli({"plan", order, "-o", plan, "--quiet", "--cup-diameter", d});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(item(plan, "stick").at("packed").get<bool>()) << d;
    EXPECT_TRUE(item(plan, "box").at("packed").get<bool>()) << d;
    EXPECT_EQ(item(plan, "stick").contains("cup"), std::string(d) != "0") << d;
  }
  // pack takes the cell's cups (the default cell's tool rack) and records them.
  const fs::path run = tmp / "run";
  r = run_cli({"pack", order, "-o", run.string(), "--no-motion", "--no-verify", "--no-report", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("faces for the 20, 30, 40 or 60 mm cup (the cell's tool rack)"), std::string::npos) << r.out;
  EXPECT_TRUE(item((run / "plan.json").string(), "stick").at("packed").get<bool>());
  std::ifstream pj(run / "pack.json");
  EXPECT_EQ(nlohmann::json::parse(pj).at("cups_m").get<std::vector<double>>(), robopack::pack::default_cups());
}

TEST(CliPlanCup, ErrorsNameTheOption) {
  const fs::path tmp = temp_dir("plan-cup-errors");
  const std::string order = write_order(tmp);
  const std::string plan = (tmp / "plan.json").string();
  const std::vector<robopack::test::BadOptions> cases{
      {{"--cup-diameter", "-1"}, "--cup-diameter"},
      {{"--cup-diameter", "40mm", "--planner", "pso"}, "--cup-diameter: applies to --planner robopack only"},
      {{"--cup-diameter", "40"}, "did you mean 40mm?"},
      {{"--cup-diameter", "nan"}, "--cup-diameter: 'nan' is not a length"},
  };
  robopack::test::expect_option_errors({"plan", order, "-o", plan, "--quiet"}, cases);
}

// An item not graspable from above, 80 x 80 x 150 mm and 1.75 kg: on every vertical face its
// weight loads the horizontal 40 mm cup 0.91 × its holding force, over the motion planner's
// limit (--max-suction-load, default 0.85): left out with the reason; with 1 it is packed. The
// default cell's rack holds it with its 60 mm cup.
TEST(CliPlanCup, MaxSuctionLoadBoundsTheSideFaces) {
  const fs::path tmp = temp_dir("plan-cup-load");
  const std::string order = (tmp / "order.json").string();
  std::ofstream(order) << R"({"format": "robopack.order/1", "units": "mm", "mass_units": "g",
    "container": {"size": [200, 200, 200]},
    "items": [{"id": "heavy", "size": [80, 80, 150], "mass": 1750, "graspable_from_top": false}]})";
  const std::string plan = (tmp / "plan.json").string();
  auto r = run_cli({"plan", order, "-o", plan, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(item(plan, "heavy").at("cup").get<double>(), 0.060, 1e-12);
  r = run_cli({"plan", order, "-o", plan, "--quiet", "--cup-diameter", "40mm"});
  ASSERT_EQ(r.code, 3) << r.err;  // failed: the order's only item is left out
  EXPECT_FALSE(item(plan, "heavy").at("packed").get<bool>());
  const std::string reason = item(plan, "heavy").value("reason", "");
  EXPECT_NE(reason.find("0.91 x the cup's holding force (a held motion may load it up to 0.85 x)"), std::string::npos)
      << reason;
  r = run_cli({"plan", order, "-o", plan, "--quiet", "--cup-diameter", "40mm", "--max-suction-load", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(item(plan, "heavy").at("packed").get<bool>());
  const std::vector<robopack::test::BadOptions> cases{
      {{"--max-suction-load", "0"}, "--max-suction-load"},
      {{"--max-suction-load", "1.5"}, "--max-suction-load"},
  };
  robopack::test::expect_option_errors({"plan", order, "-o", plan, "--quiet"}, cases);
}
