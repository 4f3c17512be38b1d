// The HTML report: its data blob, the escaping that keeps the page well formed, the
// embedded viewer, and `robopack report` end to end (in-process).
#include "../cli/cli_runner.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/io/report.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace robopack;

namespace {

/// Two items: a rigid can on the floor at the corner, and a box left out.
Order small_order(const std::string& can_name = "Can") {
  Order o;
  o.name = "small";
  o.container.size = {0.3, 0.2, 0.25};
  Item can;
  can.id = "can";
  can.name = can_name;
  can.size = {0.1, 0.08, 0.12};
  can.mass = 0.5;
  can.types = TypeSet::of(HandlingType::Rigid);
  Item box;
  box.id = "box";
  box.name = "Box";
  box.size = {0.4, 0.1, 0.1};
  box.mass = 1.0;
  o.items = {can, box};
  o.rules = paper_rules();
  return o;
}

Plan small_plan() {
  Plan p;
  p.placements.resize(2);
  p.placements[0].packed = true;
  p.placements[0].position = {0.04, 0.05, 0.06};  // turned DWH: 0.08 x 0.1 x 0.12
  p.placements[0].orientation = Orientation::DWH;
  p.placements[1].reason = "does not fit";
  p.sequence = {0};
  p.summary.planner = "test";
  p.summary.seed = 7;
  return p;
}

/// Occurrences of `needle` in `hay`, ignoring ASCII case.
int count_nocase(std::string hay, std::string needle) {
  auto lower = [](std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
  };
  hay = lower(hay);
  needle = lower(needle);
  int n = 0;
  for (std::size_t i = hay.find(needle); i != std::string::npos; i = hay.find(needle, i + 1)) ++n;
  return n;
}

using Result = robopack::test::CliResult;
Result run(const std::vector<std::string>& args) { return robopack::test::run_cli(args); }

fs::path temp_dir(const std::string& name) { return robopack::test::temp_dir("report/" + name); }

}  // namespace

TEST(ReportData, HoldsOrderPlanAndMetrics) {
  const Order order = small_order();
  const Plan plan = small_plan();
  const arrange::Metrics m = arrange::evaluate(order, plan);
  const json d = io::report_data(order, plan, m);
  EXPECT_EQ(d["format"], "robopack.report/1");
  EXPECT_EQ(d["title"], "robopack report: small");
  EXPECT_EQ(d["order"]["items"].size(), 2U);
  EXPECT_EQ(d["order"]["units"], "m");
  EXPECT_EQ(d["plan"]["sequence"], json::array({"can"}));
  // The can turned DWH: its placed size is (D, W, H) = (0.08, 0.1, 0.12).
  const json& can = d["plan"]["items"][0];
  EXPECT_EQ(can["orientation"], "DWH");
  EXPECT_DOUBLE_EQ(can["size"][0].get<double>(), 0.08);
  EXPECT_DOUBLE_EQ(can["size"][1].get<double>(), 0.1);
  EXPECT_EQ(d["plan"]["items"][1]["packed"], false);
  EXPECT_EQ(d["plan"]["items"][1]["reason"], "does not fit");
  EXPECT_EQ(d["metrics"]["items_packed"], 1);
  EXPECT_EQ(d["metrics"]["items_total"], 2);
  // Utilisation: 0.08 * 0.1 * 0.12 / (0.3 * 0.2 * 0.25).
  EXPECT_NEAR(d["metrics"]["utilization"].get<double>(), 0.00096 / 0.015, 1e-12);
  EXPECT_EQ(d["metrics"], d["plan"]["metrics"]);
  EXPECT_FALSE(d.contains("verify"));
  EXPECT_FALSE(d.contains("trajectories"));
}

TEST(ReportData, CopiesTrajectoriesAndVerifyAndTitle) {
  const Order order = small_order();
  const Plan plan = small_plan();
  io::ReportOptions opt;
  opt.title = "My title";
  opt.verify = json{{"stable", true}, {"items", json::array()}};
  opt.trajectories = json{{"trajectories", json::array()}};
  const json d = io::report_data(order, plan, arrange::evaluate(order, plan), opt);
  EXPECT_EQ(d["title"], "My title");
  EXPECT_EQ(d["verify"], *opt.verify);
  EXPECT_EQ(d["trajectories"], *opt.trajectories);
}

TEST(ReportData, RejectsAPlanOfAnotherOrder) {
  const Order order = small_order();
  Plan plan = small_plan();
  plan.placements.pop_back();
  EXPECT_THROW(io::report_data(order, plan, arrange::Metrics{}), Error);
}

TEST(ReportHtml, RoundTripsTheDataAndEscapesScriptEnds) {
  // A name that would close the data element and open a script if written as is.
  const std::string evil = "Can </script><script>alert(1)</script> & \"co\" <!-- x";
  const Order order = small_order(evil);
  const Plan plan = small_plan();
  const json d = io::report_data(order, plan, arrange::evaluate(order, plan));
  const std::string js = "var s = '</SCRIPT>'; window.x = 1;";
  const std::string html = io::report_html(d, js);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0U);
  // Exactly two script ends: the data element's and the viewer's.
  EXPECT_EQ(count_nocase(html, "</script"), 2);
  EXPECT_EQ(html.find("alert(1)</script>"), std::string::npos);
  EXPECT_NE(html.find("var s = '<\\/SCRIPT>'; window.x = 1;"), std::string::npos);
  EXPECT_NE(html.find("<title>robopack report: small</title>"), std::string::npos);
  const json back = io::report_data_from_html(html);
  EXPECT_EQ(back, d);
  EXPECT_EQ(back["order"]["items"][0]["name"], evil);
}

TEST(ReportHtml, EscapesTheTitle) {
  const json d = {{"title", "a <b> & c"}};
  const std::string html = io::report_html(d, "1");
  EXPECT_NE(html.find("<title>a &lt;b&gt; &amp; c</title>"), std::string::npos);
}

TEST(ReportHtml, RefusesAnEmptyViewer) {
  EXPECT_THROW(io::report_html(json::object(), ""), Error);
  try {
    io::report_data_from_html("<html></html>", "page.html");
    FAIL() << "no data element, but no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("page.html"), std::string::npos);
  }
}

TEST(ReportViewer, IsEmbeddedWhenBuilt) {
  const std::string_view js = io::embedded_viewer_js();
#if ROBOPACK_HAS_VIEWER
  EXPECT_GT(js.size(), 100'000U);  // three.js is in it
  EXPECT_LT(js.size(), 1'500'000U);
  EXPECT_NE(js.find("__robopack"), std::string_view::npos);
  EXPECT_NE(js.find("robopack-data"), std::string_view::npos);
#else
  EXPECT_TRUE(js.empty());
#endif
}

TEST(WriteReport, PaperOrderIsSmallAndHoldsThePlan) {
  const fs::path src = ROBOPACK_SOURCE_DIR;
  const Order order = io::read_order_file(src / "examples/paper/order.json");
  const Plan plan = io::read_plan_file(src / "viewer/tests/fixtures/paper-plan.json", order);
  const fs::path out = temp_dir("paper") / "sub" / "report.html";
  // An explicit viewer script works whether or not the viewer was built.
  io::write_report(out, order, plan, {}, "window.__test = 1;");
  const std::string html = io::read_text_file(out);
  EXPECT_LT(html.size(), 100'000U);
  const json d = io::report_data_from_html(html, out.string());
  EXPECT_EQ(d["metrics"]["items_total"], 11);
  EXPECT_EQ(d["metrics"]["items_packed"], 10);
  EXPECT_EQ(d["metrics"]["rule_violations"], 0);
  EXPECT_EQ(d["plan"]["sequence"].size(), 10U);
  EXPECT_EQ(d["plan"]["sequence"][0], "snack-a");
}

TEST(CliReport, WritesTheReport) {
  const fs::path src = ROBOPACK_SOURCE_DIR;
  const fs::path dir = temp_dir("cli");
  const fs::path viewer = dir / "viewer.js";
  io::write_text_file(viewer, "window.__test = 2;");
  const fs::path out = dir / "report.html";
  const Result r = run({"report", (src / "examples/paper/order.json").string(),
                        (src / "viewer/tests/fixtures/violation-plan.json").string(), "--verify",
                        (src / "viewer/tests/fixtures/paper-verify.json").string(), "--viewer-js",
                        viewer.string(), "--title", "violation", "-o", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + out.string()), std::string::npos);
  const json d = io::report_data_from_html(io::read_text_file(out));
  EXPECT_EQ(d["title"], "violation");
  EXPECT_EQ(d["metrics"]["rule_violations"], 3);
  EXPECT_EQ(d["verify"]["items"].size(), 10U);
  EXPECT_NE(io::read_text_file(out).find("window.__test = 2;"), std::string::npos);
}

TEST(CliReport, NamesTheBadFile) {
  const fs::path src = ROBOPACK_SOURCE_DIR;
  const fs::path dir = temp_dir("cli-bad");
  io::write_text_file(dir / "bad.json", "{ not json");
  const Result r = run({"report", (src / "examples/paper/order.json").string(),
                        (src / "viewer/tests/fixtures/paper-plan.json").string(), "--verify",
                        (dir / "bad.json").string(), "-o", (dir / "r.html").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "r.html"));
  const Result missing = run({"report", (src / "examples/paper/order.json").string(),
                              (dir / "nope.json").string(), "-o", (dir / "r.html").string()});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos) << missing.err;
}
