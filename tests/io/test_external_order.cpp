#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"
#include "robopack/core/rule.hpp"
#include "robopack/io/external_order.hpp"
#include "robopack/io/order_json.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

using namespace robopack;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {
const fs::path kExternal = fs::path(ROBOPACK_SOURCE_DIR) / "examples" / "external";

json external() {
  return json::parse(R"({"container": [500, 400, 300], "rules": "paper",
    "items": [
      {"id": "i1", "name": "deodorant stick", "size": [74, 51, 119], "mass_g": 184, "types": []},
      {"id": "i2", "name": "clothing polybag", "size": [288, 215, 70], "mass_g": 561, "types": ["deformable"]},
      {"id": "i3", "name": "wine glass box", "size": [90, 90, 210], "mass_g": 420, "types": ["rigid", "breakable"]}],
    "meta": {"generator": "x", "seed": 2026, "anything": [1, 2]}})");
}

std::string error_of(const json& j) {
  try {
    io::convert_external_order(j, "e.json", "e");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(ExternalOrder, ConvertsToAnOrderInMmAndGWithThePapersRules) {
  const json o = io::convert_external_order(external(), "e.json", "my order");
  EXPECT_EQ(o.at("format"), "robopack.order/1");
  EXPECT_EQ(o.at("units"), "mm");
  EXPECT_EQ(o.at("mass_units"), "g");
  EXPECT_EQ(o.at("name"), "my order");
  EXPECT_FALSE(o.contains("meta"));
  const Order order = io::parse_order(o, "converted");
  EXPECT_EQ(order.name, "my order");
  EXPECT_DOUBLE_EQ(order.container.size.x(), 0.5);
  EXPECT_DOUBLE_EQ(order.container.size.z(), 0.3);
  ASSERT_EQ(order.items.size(), 3u);
  EXPECT_EQ(order.items[0].id, "i1");
  EXPECT_EQ(order.items[0].name, "deodorant stick");
  EXPECT_DOUBLE_EQ(order.items[0].size.z(), 0.119);
  EXPECT_DOUBLE_EQ(order.items[1].mass, 0.561);
  EXPECT_TRUE(order.items[0].types.contains(HandlingType::Other));  // [] is other
  EXPECT_TRUE(order.items[1].types.contains(HandlingType::Deformable));
  EXPECT_TRUE(order.items[2].types.contains(HandlingType::Rigid));
  EXPECT_TRUE(order.items[2].types.contains(HandlingType::Breakable));
  // "paper" is written out, and reads back as the paper's three rules.
  const std::vector<Rule> paper = paper_rules();
  ASSERT_EQ(order.rules.size(), paper.size());
  for (std::size_t k = 0; k < paper.size(); ++k) {
    EXPECT_EQ(order.rules[k].subject.bits, paper[k].subject.bits) << k;
    EXPECT_EQ(order.rules[k].relation, paper[k].relation) << k;
    EXPECT_EQ(order.rules[k].object.bits, paper[k].object.bits) << k;
    EXPECT_DOUBLE_EQ(order.rules[k].penalty, paper[k].penalty) << k;
    EXPECT_DOUBLE_EQ(order.rules[k].margin, paper[k].margin) << k;
    EXPECT_EQ(order.rules[k].hard, paper[k].hard) << k;
  }
}

TEST(ExternalOrder, EveryBadFieldIsNamed) {
  auto with = [](const std::string& pointer, const json& v) {
    json j = external();
    j[json::json_pointer(pointer)] = v;
    return j;
  };
  json no_rules = external();
  no_rules.erase("rules");
  json typo = external();
  typo["items"][1]["mass"] = 3;
  json no_items = external();
  no_items["items"] = json::array();
  const std::vector<std::pair<json, std::string>> cases = {
      {no_rules, "e.json: rules: missing"},
      {with("/rules", "strict"), "e.json: rules: unknown rule set 'strict'"},
      {with("/rules", json::array()), "e.json: rules: must be a string"},
      {with("/container", json::array({500, 400})), "e.json: container: must be an array of 3 lengths in mm"},
      {with("/container/2", -1), "e.json: container[2]: must be > 0"},
      {with("/items/0/size/1", "51"), "e.json: items[0].size[1]: must be a number"},
      {with("/items/1/mass_g", 0), "e.json: items[1].mass_g: must be > 0"},
      {with("/items/2/types/0", "glass"), "e.json: items[2].types[0]: unknown type 'glass'"},
      {with("/items/2/types/1", "rigid"), "e.json: items[2].types[1]: type 'rigid' listed twice"},
      {with("/items/1/id", "i1"), "e.json: items[1].id: duplicate id 'i1'"},
      {with("/items/0/id", ""), "e.json: items[0].id: must not be empty"},
      {typo, "e.json: items[1].mass: unknown field"},
      {with("/units", "mm"), "e.json: units: unknown field"},
      {no_items, "e.json: items: must list at least one item"},
  };
  for (const auto& [j, expect] : cases) {
    const std::string what = error_of(j);
    EXPECT_NE(what.find(expect), std::string::npos) << expect << "\n got: " << what;
  }
}

// Every one of the 100 external orders converts, reads as an order with the index's item count
// and container, and plans (robopack's planner at its library defaults, seed 1) to a plan
// whose metrics are computed for every item.
TEST(ExternalOrder, TheHundredExternalOrdersConvertAndPlan) {
  const json index = io::parse_json_text(io::read_text_file(kExternal / "index.json"), "index.json");
  ASSERT_EQ(index.size(), 100u);
  int packed = 0, total = 0;
  for (const json& entry : index) {
    const fs::path file = kExternal / entry.at("file").get<std::string>();
    SCOPED_TRACE(file.string());
    const json in = io::parse_json_text(io::read_text_file(file), file.string());
    const Order order = io::parse_order(io::convert_external_order(in, file.string(), file.stem().string()), file.string());
    ASSERT_EQ(order.items.size(), entry.at("items").get<std::size_t>());
    for (int k = 0; k < 3; ++k)
      EXPECT_DOUBLE_EQ(order.container.size[k], entry.at("container")[static_cast<std::size_t>(k)].get<double>() * 0.001);
    const Plan plan = arrange::plan_robopack(order, {});
    const arrange::Metrics m = arrange::evaluate(order, plan);
    EXPECT_EQ(m.items_total, static_cast<int>(order.items.size()));
    EXPECT_GT(m.items_packed, 0);
    EXPECT_LE(m.overlap_volume, 1e-9);
    EXPECT_LE(m.outside_volume, 1e-9);
    packed += m.items_packed;
    total += m.items_total;
  }
  std::printf("external orders: %d of %d items packed\n", packed, total);
}
