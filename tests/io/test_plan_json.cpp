// The plan reader checks a plan against its order: orientations, sizes, the container.
#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"

#include <gtest/gtest.h>

using namespace robopack;
using nlohmann::json;

namespace {

Order order() {
  return io::parse_order(json::parse(R"({"units": "mm", "mass_units": "kg", "container": {"size": [300, 200, 100]},
    "items": [{"id": "up", "size": [100, 50, 20], "mass": 0.5, "this_side_up": true},
              {"id": "any", "size": [60, 40, 30], "mass": 0.2}]})"));
}

json plan() {
  return json::parse(R"({"format": "robopack.plan/1", "units": "m", "container": {"size": [0.3, 0.2, 0.1]},
    "items": [{"id": "up", "packed": true, "position": [0, 0, 0], "orientation": "WDH", "size": [0.1, 0.05, 0.02]},
              {"id": "any", "packed": true, "position": [0.1, 0, 0], "orientation": "HDW", "size": [0.03, 0.04, 0.06]}]})");
}

std::string error_of(const json& j) {
  try {
    io::parse_plan(j, order(), "p.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(PlanJson, AValidPlanIsRead) { EXPECT_EQ(error_of(plan()), "(no error)"); }

TEST(PlanJson, AnOrientationTheOrderForbidsIsRefusedNamingTheItem) {
  json j = plan();
  j["items"][0]["orientation"] = "WHD";  // this_side_up laid on its side
  j["items"][0]["size"] = {0.1, 0.02, 0.05};
  EXPECT_EQ(error_of(j), "p.json: items[0].orientation: item 'up' may not stand WHD: its order allows WDH, DWH (this_side_up)");
}

TEST(PlanJson, ContainerAndSizesMustBeTheOrders) {
  json j = plan();
  j["container"]["size"] = {0.4, 0.2, 0.1};
  EXPECT_EQ(error_of(j), "p.json: container.size: the plan is for a container of 400 x 200 x 100 mm, the order's is 300 x "
                         "200 x 100 mm");
  j = plan();
  j["items"][1]["size"] = {0.06, 0.04, 0.03};
  EXPECT_EQ(error_of(j), "p.json: items[1].size: item 'any' stands 30 x 40 x 60 mm in HDW by its order, the plan says 60 "
                         "x 40 x 30 mm");
  j = plan();
  j["items"][1]["position"] = {1e308, 0, 0};
  EXPECT_EQ(error_of(j), "p.json: items[1].position[0]: must be between -100 m and 100 m (got 1e+308 m)");
}

TEST(PlanJson, TheDigestChangesWithThePlan) {
  const Order o = order();
  const Plan a = io::parse_plan(plan(), o);
  json j = plan();
  j["items"][1]["position"][0] = 0.1001;
  const Plan b = io::parse_plan(j, o);
  EXPECT_EQ(io::plan_digest(o, a), io::plan_digest(o, io::parse_plan(io::plan_to_json(o, a), o)));
  EXPECT_NE(io::plan_digest(o, a), io::plan_digest(o, b));
  EXPECT_EQ(io::plan_digest(o, a).rfind("fnv1a64:", 0), 0U);
}
