// Behaviour stays the same across restructurings: robopack plan at the CLI defaults gives, to
// the last bit, the plans in tests/data/golden/ for the paper order (seeds 1 and 3) and for a
// generated 19-item order. They are the plans of the last deliberate change of the planner's
// behaviour (25 Dec 2026: the default cell's rack of four cups, each item's orientations those
// some cup holds, and the wall middles tried for side grasps; before that the search on while
// items that fit are left out, deformable items on half their base, and 206efc0). When a
// change means to alter plans, regenerate them with `robopack plan ORDER --seed S -o FILE` and
// say so in the commit; the whole job's files are compared with scripts/pack-identity
// (docs/build.md).
#include "cli_runner.hpp"

#include "robopack/io/order_json.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kSource = ROBOPACK_SOURCE_DIR;

void expect_same_plan(const fs::path& order, const std::string& seed, const fs::path& golden) {
  const fs::path out = robopack::test::temp_dir("golden") / "plan.json";
  const auto r = robopack::test::run_cli({"plan", order.string(), "--seed", seed, "-o", out.string(), "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json now = json::parse(robopack::io::read_text_file(out));
  const json then = json::parse(robopack::io::read_text_file(golden));
  EXPECT_EQ(now.at("items"), then.at("items")) << golden;
  EXPECT_EQ(now.at("sequence"), then.at("sequence")) << golden;
  EXPECT_EQ(now.at("metrics").at("objective_F"), then.at("metrics").at("objective_F")) << golden;
  EXPECT_EQ(now.at("summary").at("evaluations"), then.at("summary").at("evaluations")) << golden;
}

}  // namespace

TEST(Golden, PaperOrderPlansAreUnchanged) {
  expect_same_plan(kSource / "examples/paper/order.json", "1", kSource / "tests/data/golden/paper-plan-seed1.json");
  expect_same_plan(kSource / "examples/paper/order.json", "3", kSource / "tests/data/golden/paper-plan-seed3.json");
}

TEST(Golden, AGeneratedOrdersPlanIsUnchanged) {
  expect_same_plan(kSource / "tests/data/golden/gen2-order.json", "1", kSource / "tests/data/golden/gen2-plan.json");
}
