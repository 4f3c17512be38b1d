#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace robopack;
using nlohmann::json;

namespace {
const std::filesystem::path kSource = ROBOPACK_SOURCE_DIR;

std::string error_of(const json& j) {
  try {
    io::parse_order(j, "o.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

json minimal() {
  return json::parse(R"({"units":"mm","mass_units":"kg","container":{"size":[300,200,100]},
    "items":[{"id":"a","size":[100,50,20],"mass":0.5,"types":["rigid"]}]})");
}
}  // namespace

TEST(OrderJson, UnitsAreNeverGuessed) {
  for (const char* key : {"units", "mass_units"}) {
    json j = minimal();
    j.erase(key);
    try {
      io::parse_order(j, "shop.json");
      ADD_FAILURE() << "accepted an order without " << key;
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(std::string("shop.json: ") + key + ": missing", 0), 0u) << m;
      EXPECT_NE(m.find("never guesses"), std::string::npos) << m;
    }
  }
}

TEST(OrderJson, PaperOrderIsReadInSiUnits) {
  const Order o = io::read_order_file(kSource / "examples/paper/order.json");
  ASSERT_EQ(o.items.size(), 11u);
  EXPECT_DOUBLE_EQ(o.container.size.x(), 0.320);
  EXPECT_DOUBLE_EQ(o.container.size.y(), 0.270);
  EXPECT_DOUBLE_EQ(o.container.size.z(), 0.360);
  EXPECT_EQ(o.items[0].id, "canned-food");
  EXPECT_DOUBLE_EQ(o.items[0].mass, 0.681);
  EXPECT_DOUBLE_EQ(o.items[2].size.y(), 0.080);
  // Snack B has two types; baby wipes lists none and is "other".
  EXPECT_TRUE(o.items[5].types.contains(HandlingType::Breakable));
  EXPECT_TRUE(o.items[5].types.contains(HandlingType::Deformable));
  EXPECT_FALSE(o.items[5].types.contains(HandlingType::Other));
  EXPECT_EQ(o.items[6].types, TypeSet::of(HandlingType::Other));
  ASSERT_EQ(o.rules.size(), 3u);
  EXPECT_EQ(o.rules[2].relation, Relation::Around);
  EXPECT_DOUBLE_EQ(o.rules[2].margin, 0.010);
  EXPECT_DOUBLE_EQ(o.rules[0].penalty, 3.0);
  // The items fill 53.7 % of the container, as the paper says.
  EXPECT_NEAR(o.items_volume() / o.container.volume(), 0.537, 0.0005);
}

TEST(OrderJson, DefaultRulesAreThePapersAndEmptyMeansNone) {
  json j = minimal();
  Order o = io::parse_order(j);
  ASSERT_EQ(o.rules.size(), 3u);
  EXPECT_EQ(o.rules[1].id, paper_rules()[1].id);
  j["rules"] = json::array();
  EXPECT_TRUE(io::parse_order(j).rules.empty());
}

TEST(OrderJson, QuantityIsExpandedWithNumberedIds) {
  json j = minimal();
  j["items"][0]["quantity"] = 3;
  const Order o = io::parse_order(j);
  ASSERT_EQ(o.items.size(), 3u);
  EXPECT_EQ(o.items[0].id, "a#1");
  EXPECT_EQ(o.items[2].id, "a#3");
}

TEST(OrderJson, OrientationsAndThisSideUp) {
  json j = minimal();
  j["items"][0]["orientations"] = {"WHD", "DHW"};
  Order o = io::parse_order(j);
  EXPECT_EQ(o.items[0].orientations.size(), 2);
  EXPECT_TRUE(o.items[0].orientations.contains(Orientation::WHD));
  EXPECT_FALSE(o.items[0].orientations.contains(Orientation::WDH));
  j["items"][0].erase("orientations");
  j["items"][0]["this_side_up"] = true;
  o = io::parse_order(j);
  EXPECT_EQ(o.items[0].orientations, OrientationSet::keeping_vertical(2));
}

TEST(OrderJson, ItemFittingOnlyWhenTurnedIsAccepted) {
  json j = minimal();
  j["items"][0]["size"] = {150, 250, 20};  // 250 > 200 deep, fits turned (DWH).
  EXPECT_NO_THROW(io::parse_order(j));
  j["items"][0]["orientations"] = {"WDH"};
  EXPECT_NE(error_of(j).find("items[0]: item 'a'"), std::string::npos) << error_of(j);
}

TEST(OrderJson, ErrorsNameThePathAndTheProblem) {
  json j = minimal();
  j["items"][0]["size"][2] = -1;
  EXPECT_EQ(error_of(j), "o.json: items[0].size[2]: must be > 0 (got -1)");
  j = minimal();
  j["items"][0]["size"] = {1, 2};
  EXPECT_EQ(error_of(j), "o.json: items[0].size: must hold 3 numbers (W, D, H), got 2");
  j = minimal();
  j["items"][0]["mass"] = "heavy";
  EXPECT_EQ(error_of(j), "o.json: items[0].mass: must be a number (got the string \"heavy\")");
  j = minimal();
  j.erase("container");
  EXPECT_EQ(error_of(j), "o.json: container: missing (required)");
  j = minimal();
  j["rules"] = json::parse(R"([{"id":"r","subject":[],"relation":"above","object":["any"]}])");
  EXPECT_EQ(error_of(j), "o.json: rules[0].subject: must name at least one type (or \"any\")");
  j = minimal();
  j["items"][0]["quantity"] = 0;
  EXPECT_EQ(error_of(j), "o.json: items[0].quantity: must be between 1 and 10000 (got 0)");
  EXPECT_EQ(error_of(json::array()), "o.json: (top level): must be an object (got an array)");
}

TEST(OrderJson, BadOrderFilesGiveTheDocumentedMessages) {
  const auto dir = kSource / "tests/data/bad-orders";
  const json cases = json::parse(io::read_text_file(dir / "cases.json"));
  ASSERT_GE(cases.size(), 8u);
  for (const auto& c : cases) {
    const auto path = dir / c["file"].get<std::string>();
    try {
      io::read_order_file(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path.string() + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(c["expect"].get<std::string>()), std::string::npos) << msg;
    }
  }
}

TEST(OrderJson, ValuesAreCheckedAfterTheUnitConversion) {
  json j = minimal();
  j["mass_units"] = "g";
  j["items"][0]["mass"] = 5e-324;  // > 0, but 0 kg once converted
  EXPECT_EQ(error_of(j), "o.json: items[0].mass: must be between 0.1 g and 2 t (got 4.94066e-324 g)");
  j = minimal();
  j["units"] = "m";
  j["container"]["size"] = {1e308, 1, 1};
  EXPECT_EQ(error_of(j), "o.json: container.size[0]: must be between 1 cm and 20 m (got 1e+308 m)");
  j = minimal();
  j["container"]["max_payload"] = 0.4;  // kg; the item weighs 0.5
  EXPECT_EQ(error_of(j), "o.json: container.max_payload: the items weigh 0.5 kg together, more than the 0.4 kg the "
                         "container may carry");
  j["container"]["max_payload"] = 0.5;
  EXPECT_EQ(error_of(j), "(no error)");
  j = minimal();
  j["items"][0]["quantity"] = 2001;
  EXPECT_EQ(error_of(j), "o.json: items[0]: the order would hold 2001 items with this quantity, more than the 2000 allowed");
  j = minimal();
  j["items"] = json::array();
  for (int k = 0; k < 2001; ++k) j["items"].push_back({{"id", std::to_string(k)}, {"size", {1, 1, 1}}, {"mass", 1}});
  EXPECT_EQ(error_of(j), "o.json: items: lists 2001 items, more than the 2000 allowed");
}

TEST(OrderJson, DuplicateKeysAreRefusedWithTheirPath) {
  const auto error = [](const std::string& text) {
    try {
      io::parse_json_text(text, "d.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error(R"({"items": [], "items": [1]})"), "d.json: items: duplicate key (a JSON object may name each field once)");
  EXPECT_EQ(error(R"({"items": [{"id": "a"}, {"id": "b", "mass": 1, "mass": 2}]})"),
            "d.json: items[1].mass: duplicate key (a JSON object may name each field once)");
  EXPECT_EQ(error(R"({"a": [[1, 2], [3, {"x": 1, "y": {"z": 1, "z": 2}}]]})"),
            "d.json: a[1][1].y.z: duplicate key (a JSON object may name each field once)");
  EXPECT_EQ(error(R"({"a": {"x": 1}, "b": {"x": 1}, "c": [{"x": 1}, {"x": 1}]})"), "(no error)");
}

TEST(OrderJson, JsonLinesKeepTheirLineNumbers) {
  const std::vector<io::NumberedLine> lines = io::jsonl_lines("{}\n\n  \n{\"a\": 1}\r\n\n{}", "b.jsonl");
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_EQ(lines[0].number, 1U);
  EXPECT_EQ(lines[1].number, 4U);
  EXPECT_EQ(lines[2].number, 6U);
  EXPECT_EQ(lines[2].text, "{}");
}

TEST(OrderJson, MissingFileIsAnError) {
  EXPECT_THROW(io::read_order_file("/nonexistent/order.json"), Error);
}

TEST(OrderJson, RoundTripThroughJsonKeepsTheOrder) {
  const Order a = io::read_order_file(kSource / "examples/paper/order.json");
  const Order b = io::parse_order(io::order_to_json(a));
  ASSERT_EQ(a.items.size(), b.items.size());
  for (std::size_t i = 0; i < a.items.size(); ++i) {
    EXPECT_EQ(a.items[i].id, b.items[i].id);
    EXPECT_EQ(a.items[i].name, b.items[i].name);
    EXPECT_TRUE(a.items[i].size.isApprox(b.items[i].size));
    EXPECT_DOUBLE_EQ(a.items[i].mass, b.items[i].mass);
    EXPECT_EQ(a.items[i].types, b.items[i].types);
    EXPECT_EQ(a.items[i].orientations, b.items[i].orientations);
  }
  ASSERT_EQ(a.rules.size(), b.rules.size());
  for (std::size_t k = 0; k < a.rules.size(); ++k) {
    EXPECT_EQ(a.rules[k].id, b.rules[k].id);
    EXPECT_EQ(a.rules[k].subject, b.rules[k].subject);
    EXPECT_EQ(a.rules[k].object, b.rules[k].object);
    EXPECT_EQ(a.rules[k].relation, b.rules[k].relation);
    EXPECT_DOUBLE_EQ(a.rules[k].margin, b.rules[k].margin);
  }
}

TEST(PlanJson, RoundTripAndValidation) {
  const Order order = io::parse_order(json::parse(R"({"units":"m","mass_units":"kg","container":{"size":[0.3,0.2,0.1]},
    "items":[{"id":"a","size":[0.1,0.05,0.02],"mass":0.5},{"id":"b","size":[0.1,0.1,0.1],"mass":1}]})"));
  Plan plan;
  plan.placements.resize(2);
  plan.placements[0] = {true, Vec3(0.05, 0.025, 0.01), Orientation::DWH, ""};
  plan.placements[1] = {false, Vec3::Zero(), Orientation::WDH, "does not fit"};
  plan.sequence = {0};
  plan.summary.planner = "hand";
  plan.summary.seed = 7;
  const json j = io::plan_to_json(order, plan);
  EXPECT_EQ(j["items"][0]["orientation"], "DWH");
  EXPECT_DOUBLE_EQ(j["items"][0]["size"][0].get<double>(), 0.05);  // D along x
  const Plan back = io::parse_plan(j, order, "p.json");
  EXPECT_TRUE(back.placements[0].packed);
  EXPECT_TRUE(back.placements[0].position.isApprox(plan.placements[0].position));
  EXPECT_EQ(back.placements[0].orientation, Orientation::DWH);
  EXPECT_FALSE(back.placements[1].packed);
  EXPECT_EQ(back.placements[1].reason, "does not fit");
  EXPECT_EQ(back.sequence, plan.sequence);
  EXPECT_EQ(back.summary.seed, 7u);

  json bad = j;
  bad["items"][0]["id"] = "zzz";
  try {
    io::parse_plan(bad, order, "p.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "p.json: items[0].id: no item 'zzz' in the order");
  }
  bad = j;
  bad["items"].erase(1);
  EXPECT_THROW(io::parse_plan(bad, order, "p.json"), Error);
  bad = j;
  bad["sequence"] = {"b"};
  try {
    io::parse_plan(bad, order, "p.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "p.json: sequence[0]: item 'b' is not packed");
  }
}
