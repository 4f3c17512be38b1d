// `robopack plan --keep PLAN`: completing a partly packed box from the command line.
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
using robopack::test::run_cli;
using robopack::test::temp_dir;

/// `plan` with only the first `keep` items of its sequence packed.
json first_of(json plan, std::size_t keep) {
  std::vector<std::string> seq = plan["sequence"].get<std::vector<std::string>>();
  seq.resize(keep);
  for (json& it : plan["items"]) {
    if (std::find(seq.begin(), seq.end(), it["id"].get<std::string>()) != seq.end()) continue;
    it = json{{"id", it["id"]}, {"packed", false}};
  }
  plan["sequence"] = seq;
  plan.erase("metrics");
  return plan;
}
}  // namespace

TEST(PlanKeep, TheKeptItemsStayAndTheRestIsPlanned) {
  const fs::path tmp = temp_dir("keep");
  const std::string order = (kSource / "examples/paper/order.json").string();
  const fs::path full = tmp / "full.json", partial = tmp / "partial.json", rest = tmp / "rest.json";
  auto r = run_cli({"plan", order, "-o", full.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  json part = first_of(json::parse(robopack::io::read_text_file(full)), 5);
  // The kept items are not where the full plan has them: all 2 mm along x (as if seen), towards
  // the side of the 320 mm wide box with room for it.
  double lo = 1, hi = 0;
  for (const json& it : part["items"])
    if (it.value("packed", true)) {
      const double x = it["position"][0].get<double>(), half = it["size"][0].get<double>() / 2;
      lo = std::min(lo, x - half);
      hi = std::max(hi, x + half);
    }
  const double shift = hi + 0.002 <= 0.320 + 1e-9 ? 0.002 : -0.002;
  ASSERT_GE(lo + shift, 0.0);
  for (json& it : part["items"])
    if (it.value("packed", true)) it["position"][0] = it["position"][0].get<double>() + shift;
  robopack::io::write_text_file(partial, part.dump(2));
  const std::string before = robopack::io::read_text_file(partial);
  r = run_cli({"plan", order, "--keep", partial.string(), "-o", rest.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("packed 11 of 11 items (5 kept)"), std::string::npos) << r.out;
  const json out = json::parse(robopack::io::read_text_file(rest));
  EXPECT_EQ(out["status"], "ok");
  EXPECT_EQ(out["metrics"]["overlap_volume_m3"].get<double>(), 0.0);
  std::map<std::string, json> kept;
  for (const json& it : part["items"])
    if (it.value("packed", true)) kept[it["id"].get<std::string>()] = it;
  ASSERT_EQ(kept.size(), 5u);
  for (const json& it : out["items"]) {
    const auto k = kept.find(it["id"].get<std::string>());
    if (k == kept.end()) continue;
    EXPECT_EQ(it["position"], k->second["position"]) << it["id"];
    EXPECT_EQ(it["orientation"], k->second["orientation"]) << it["id"];
  }
  for (std::size_t s = 0; s < 5; ++s) EXPECT_EQ(out["sequence"][s], part["sequence"][s]);
  // The plan evaluates as a whole plan of the order.
  r = run_cli({"evaluate", order, rest.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["items_packed"], 11);
  EXPECT_EQ(robopack::io::read_text_file(partial), before);
}

TEST(PlanKeep, RefusesItsInputAsOutputAndAKeptItemOutsideTheBox) {
  const fs::path tmp = temp_dir("keep-bad");
  const std::string order = (kSource / "examples/paper/order.json").string();
  const fs::path full = tmp / "full.json", partial = tmp / "partial.json", rest = tmp / "rest.json";
  ASSERT_EQ(run_cli({"plan", order, "-o", full.string(), "--quiet"}).code, 0);
  json part = first_of(json::parse(robopack::io::read_text_file(full)), 3);
  robopack::io::write_text_file(partial, part.dump(2));
  const std::string before = robopack::io::read_text_file(partial);
  auto r = run_cli({"plan", order, "--keep", partial.string(), "-o", partial.string(), "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("refusing to overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(robopack::io::read_text_file(partial), before);
  // --keep and --boxes do not go together.
  r = run_cli({"plan", order, "--keep", partial.string(), "--boxes", "0.4x0.3x0.3", "-o", rest.string(), "--quiet"});
  EXPECT_NE(r.code, 0);
  EXPECT_FALSE(fs::exists(rest));
  // A kept item 2 cm beyond the wall is refused, naming the option and the item.
  for (json& it : part["items"])
    if (it.value("packed", true)) {
      it["position"][1] = it["position"][1].get<double>() + 0.5;
      break;
    }
  robopack::io::write_text_file(partial, part.dump(2));
  r = run_cli({"plan", order, "--keep", partial.string(), "-o", rest.string(), "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--keep " + partial.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(rest));
  // Only robopack's planner completes a box.
  robopack::io::write_text_file(partial, first_of(json::parse(robopack::io::read_text_file(full)), 3).dump(2));
  r = run_cli({"plan", order, "--keep", partial.string(), "--planner", "pso", "-o", rest.string(), "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("needs robopack's planner"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(rest));
}
