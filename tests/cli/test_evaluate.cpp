// `robopack evaluate ORDER PLAN [--json]` end to end, in-process, on a hand-built plan with
// hand-computed metrics.
#include "cli_runner.hpp"

#include "robopack/io/order_json.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Result = robopack::test::CliResult;
Result run(const std::vector<std::string>& args) { return robopack::test::run_cli(args); }

/// A temporary folder with an order (3 items, the paper's rules) and a plan: a rigid can
/// standing on a deformable pouch, and a box hovering 0.2 m above the floor. One folder per
/// test: CTest runs the tests of this file in parallel processes, and a shared folder was
/// removed by one while another wrote to it ("cannot remove: Directory not empty", CI 21 Dec).
struct Files {
  fs::path dir, order, plan;

  Files() {
    dir = robopack::test::temp_dir(std::string("evaluate-") +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
    order = dir / "order.json";
    plan = dir / "plan.json";
    const json o = json::parse(R"({
      "format": "robopack.order/1", "name": "evaluate-test", "units": "mm", "mass_units": "g",
      "container": { "size": [320, 270, 360] },
      "items": [
        { "id": "pouch", "size": [100, 100, 100], "mass": 1000, "types": ["deformable"] },
        { "id": "can",   "size": [100, 100, 100], "mass": 1000, "types": ["rigid"] },
        { "id": "box",   "size": [100, 100, 50],  "mass": 2000 }
      ]
    })");
    const json p = json::parse(R"({
      "format": "robopack.plan/1", "units": "m",
      "items": [
        { "id": "pouch", "packed": true, "position": [0.05, 0.05, 0.05], "orientation": "WDH" },
        { "id": "can",   "packed": true, "position": [0.05, 0.05, 0.15], "orientation": "WDH" },
        { "id": "box",   "packed": true, "position": [0.25, 0.2, 0.225], "orientation": "WDH" }
      ],
      "sequence": ["pouch", "can", "box"]
    })");
    robopack::io::write_text_file(order, o.dump(2));
    robopack::io::write_text_file(plan, p.dump(2));
  }
};

TEST(Evaluate, JsonHasTheKeysAndHandComputedValues) {
  const Files f;
  const Result r = run({"evaluate", f.order.string(), f.plan.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"items_total", "items_packed", "overlap_volume_m3", "outside_volume_m3",
                          "unsupported_area_m2", "paper_unsupported_area_m2", "rule_violations",
                          "violations", "cog_height_m", "cog_offset_m", "min_support_ratio",
                          "unstable_items", "utilization", "objective_F", "paper", "items"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["items_total"], 3);
  EXPECT_EQ(j["items_packed"], 3);
  EXPECT_EQ(j["overlap_volume_m3"].get<double>(), 0.0);  // The can stands exactly on the pouch.
  EXPECT_NEAR(j["outside_volume_m3"].get<double>(), 0.0, 1e-15);
  // Only the hovering box is unsupported: its whole 0.1 x 0.1 base.
  EXPECT_NEAR(j["unsupported_area_m2"].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(j["paper_unsupported_area_m2"].get<double>(), 0.01, 1e-12);
  EXPECT_EQ(j["rule_violations"], 2);
  ASSERT_EQ(j["violations"].size(), 2U);
  EXPECT_EQ(j["violations"][0]["rule"], "nothing-under-rigid");
  EXPECT_EQ(j["violations"][0]["item"], "can");
  EXPECT_EQ(j["violations"][0]["other"], "pouch");
  EXPECT_EQ(j["violations"][1]["rule"], "nothing-on-deformable");
  EXPECT_EQ(j["violations"][1]["item"], "pouch");
  EXPECT_EQ(j["violations"][1]["other"], "can");
  // G = (1 kg (0.05, 0.05, 0.05) + 1 kg (0.05, 0.05, 0.15) + 2 kg (0.25, 0.2, 0.225)) / 4 kg.
  EXPECT_NEAR(j["cog_height_m"].get<double>(), 0.1625, 1e-12);
  EXPECT_NEAR(j["cog_offset_m"].get<double>(), std::sqrt(2.0) * 0.01, 1e-12);
  EXPECT_EQ(j["min_support_ratio"], 0.0);
  EXPECT_EQ(j["unstable_items"], 1);
  EXPECT_NEAR(j["utilization"].get<double>(), 0.0025 / (0.32 * 0.27 * 0.36), 1e-12);
  EXPECT_NEAR(j["paper"]["C"].get<double>(), 4.0, 1e-12);
  const double d_cog = std::sqrt(0.01 * 0.01 * 2 + 0.1625 * 0.1625);
  EXPECT_NEAR(j["paper"]["d_COG"].get<double>(), d_cog, 1e-12);
  const double big_f = 1e7 / 1e-6 + 8e5 / (d_cog + 1e-3) + 5e5 / (0.01 + 1e-3) + 3e5 / 5.0;
  EXPECT_NEAR(j["objective_F"].get<double>(), big_f, 1e-6 * big_f);
}

TEST(Evaluate, TableListsFiguresWithUnitsAndViolations) {
  const Files f;
  const Result r = run({"evaluate", f.order.string(), f.plan.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* text :
       {"items packed", "3 of 3", "unsupported area (union) [m^2]", "0.010000", "COG height [m]",
        "0.1625", "S_contact [m^2]", "F_overlap", "nothing-under-rigid: can <- pouch",
        "nothing-on-deformable: pouch <- can", "physically valid", "no: 1 unstable", "nothing"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
}

TEST(Evaluate, BadInputIsRefused) {
  const Files f;
  EXPECT_NE(run({"evaluate", f.order.string()}).code, 0);  // PLAN is required.
  const Result missing = run({"evaluate", f.order.string(), (f.dir / "nope.json").string()});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos) << missing.err;
  // A plan naming an item the order does not have.
  const fs::path bad = f.dir / "bad-plan.json";
  std::string text = robopack::io::read_text_file(f.plan);
  text.replace(text.find("\"box\""), 5, "\"vase\"");
  robopack::io::write_text_file(bad, text);
  const Result r = run({"evaluate", f.order.string(), bad.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("vase"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

}  // namespace
