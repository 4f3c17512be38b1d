// CLI tests of `robopack plan --clearance` (the default gap, units, the option's errors) and
// of --tip-acceleration's errors.
#include "cli_runner.hpp"

#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {
const fs::path kSource = ROBOPACK_SOURCE_DIR;

using Result = robopack::test::CliResult;
Result run(const std::vector<std::string>& args) { return robopack::test::run_cli(args); }

using robopack::test::temp_dir;

/// The smallest horizontal gap of the plan: to the walls, and between items side by side
/// (height ranges overlapping).
double smallest_gap(const std::string& order_file, const std::string& plan_file) {
  const robopack::Order order = robopack::io::read_order_file(order_file);
  const robopack::Plan plan = robopack::io::read_plan_file(plan_file, order);
  double g = 1.0;
  const int n = static_cast<int>(order.items.size());
  for (int i = 0; i < n; ++i) {
    if (!plan.placements[static_cast<std::size_t>(i)].packed) continue;
    const robopack::Aabb a = plan.box(order, i);
    for (int k = 0; k < 2; ++k) g = std::min({g, a.min[k], order.container.size[k] - a.max[k]});
    for (int j = i + 1; j < n; ++j) {
      if (!plan.placements[static_cast<std::size_t>(j)].packed) continue;
      const robopack::Aabb b = plan.box(order, j);
      if (std::min(a.max.z(), b.max.z()) - std::max(a.min.z(), b.min.z()) <= 1e-9) continue;
      g = std::min(g, std::max(std::max(b.min.x() - a.max.x(), a.min.x() - b.max.x()),
                               std::max(b.min.y() - a.max.y(), a.min.y() - b.max.y())));
    }
  }
  return g;
}
}  // namespace

TEST(CliPlanClearance, DefaultAndUnits) {
  const fs::path tmp = temp_dir("plan-clearance");
  const std::string order = (kSource / "examples/paper/order.json").string();
  const std::string plan = (tmp / "plan.json").string();
  // Default: 2 mm per side (plan files store positions to 1e-6 m); 1 mm when asked.
  Result r = run({"plan", order, "-o", plan, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GE(smallest_gap(order, plan), 0.002 - 2e-6);
  r = run({"plan", order, "--clearance", "1mm", "-o", plan, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GE(smallest_gap(order, plan), 0.001 - 2e-6);
  EXPECT_LT(smallest_gap(order, plan), 0.002 - 2e-6);  // packed tighter than the default
  r = run({"plan", order, "--clearance", "0.3cm", "-o", plan, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GE(smallest_gap(order, plan), 0.003 - 2e-6);
  r = run({"plan", order, "--clearance", "0", "-o", plan, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GE(smallest_gap(order, plan), -2e-6);
}

TEST(CliPlanClearance, ErrorsNameTheOption) {
  const fs::path tmp = temp_dir("plan-clearance-errors");
  const std::string order = (kSource / "examples/paper/order.json").string();
  const std::string plan = (tmp / "plan.json").string();
  const std::vector<robopack::test::BadOptions> cases{
      {{"--clearance", "abc"}, "--clearance: 'abc' is not a length"},
      {{"--clearance", "-1mm"}, "--clearance: '-1mm' must be >= 0"},
      {{"--clearance", "20cm"}, "--clearance: '20cm' must be below 0.1 m"},
      {{"--clearance", "1mm", "--planner", "pso"}, "--clearance: applies to --planner robopack only"},
      {{"--tip-acceleration", "-1"}, "--tip-acceleration"},
      {{"--tip-acceleration", "3", "--planner", "pso"}, "--tip-acceleration: applies to --planner robopack only"},
  };
  robopack::test::expect_option_errors({"plan", order, "-o", plan, "--quiet"}, cases);
}
