// The command-line tool end to end, driven in-process.
#include "cli_runner.hpp"

#include "robopack/core/status.hpp"
#include "robopack/io/order_json.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
const fs::path kSource = ROBOPACK_SOURCE_DIR;

using Result = robopack::test::CliResult;
Result run(const std::vector<std::string>& args) { return robopack::test::run_cli(args); }

using robopack::test::temp_dir;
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

TEST(Cli, PackRefusesABadFallbackClearanceNamingIt) {
  const fs::path tmp = temp_dir("pack-fallback");
  const std::string order = (kSource / "examples/paper/order.json").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--fallback-clearance", "2mm"}, "is the clearance itself"},
      {{"--fallback-clearance", "5furlongs"}, "--fallback-clearance"},
      {{"--fallback-clearance", "0.2"}, "must be below 0.1 m"},
      {{"--fallback-clearance", "1mm", "--planner", "pso"}, "applies to --planner robopack only"}};
  for (const auto& [extra, expect] : cases) {
    std::vector<std::string> a = {"pack", order, "-o", (tmp / "run").string(), "--quiet"};
    a.insert(a.end(), extra.begin(), extra.end());
    const Result r = run(a);
    EXPECT_EQ(r.code, 1) << extra[1];
    EXPECT_NE(r.err.find("--fallback-clearance"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp / "run")) << extra[1];
  }
}

TEST(Cli, PackScreensBracedCandidatesLastWhenItemsStayOffTarget) {
  // Order 37 of the 100-order study (docs/execute.md): the wine glass box and the glass jar,
  // upright only, leave items off target at 2 mm and at the 1.5 mm fallback; then the same
  // seeds are planned braced at 2 mm. --no-brace-fallback stops before them; --brace braces
  // every candidate (and so has no brace fallback). With the 40 mm cup alone (the study's; the
  // default rack's cups give other plans, the 1.5 mm fallback's within tolerance).
  const fs::path tmp = temp_dir("pack-brace-fallback");
  const std::string order = (kSource / "tests/cli/data/order-037.json").string();
  const std::vector<std::string> quick = {"--no-motion", "--no-report", "--no-verify", "--candidates", "2",
                                          "--feedback-rounds", "0", "--rating-release-gaps", "none",
                                          "--cup-diameter", "40mm"};
  const auto pack = [&](const std::string& name, const std::vector<std::string>& extra) {
    std::vector<std::string> a = {"pack", order, "-o", (tmp / name).string()};
    a.insert(a.end(), quick.begin(), quick.end());
    a.insert(a.end(), extra.begin(), extra.end());
    const Result r = run(a);
    const json p = json::parse(robopack::io::read_text_file(tmp / name / "pack.json"));
    EXPECT_EQ(r.code, robopack::exit_code(robopack::parse_status(p["status"].get<std::string>()))) << r.err;
    return std::make_pair(r, p);
  };
  {
    const auto [r, p] = pack("default", {});
    EXPECT_TRUE(p["brace_fallback"].get<bool>());
    const json& c = p["candidate_plans"];
    ASSERT_EQ(c.size(), 6U) << r.out;  // 2 seeds at 2 mm, at 1.5 mm, braced at 2 mm
    for (std::size_t k = 0; k < c.size(); ++k) {
      EXPECT_EQ(c[k]["braced"].get<bool>(), k >= 4) << k;
      EXPECT_DOUBLE_EQ(c[k]["clearance_m"].get<double>(), k == 2 || k == 3 ? 0.0015 : 0.002) << k;
      EXPECT_LT(c[k]["items_within_tolerance"].get<int>(), c[k]["items_checked"].get<int>()) << k;
    }
    const json& kept = c[p["chosen_candidate"].get<std::size_t>()];
    EXPECT_EQ(p["braced"], kept["braced"]);
    EXPECT_NE(r.out.find("2 of them at the fallback clearance 1.5 mm, 2 of them braced"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("then braced if items stay off target"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("candidate 5 (seed 1, braced (the brace fallback))"), std::string::npos) << r.err;
  }
  {
    const auto [r, p] = pack("no-brace", {"--no-brace-fallback"});
    EXPECT_FALSE(p["brace_fallback"].get<bool>());
    EXPECT_FALSE(p["braced"].get<bool>());
    ASSERT_EQ(p["candidate_plans"].size(), 4U) << r.out;
    for (const json& c : p["candidate_plans"]) EXPECT_FALSE(c["braced"].get<bool>());
  }
  {
    const auto [r, p] = pack("braced", {"--brace", "--fallback-clearance", "none"});
    EXPECT_FALSE(p["brace_fallback"].get<bool>());
    EXPECT_TRUE(p["braced"].get<bool>());
    ASSERT_EQ(p["candidate_plans"].size(), 2U) << r.out;
    for (const json& c : p["candidate_plans"]) EXPECT_TRUE(c["braced"].get<bool>());
  }
  const Result pso = run({"pack", order, "-o", (tmp / "pso").string(), "--planner", "pso", "--no-brace-fallback"});
  EXPECT_EQ(pso.code, 1);
  EXPECT_NE(pso.err.find("--no-brace-fallback: applies to --planner robopack only"), std::string::npos) << pso.err;
  EXPECT_FALSE(fs::exists(tmp / "pso"));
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
    ASSERT_TRUE(fs::exists(plan)) << p.err;
    // A short PSO run leaves items overlapping: a failed plan (exit 3), written all the same.
    const std::string status = json::parse(robopack::io::read_text_file(plan))["status"].get<std::string>();
    EXPECT_EQ(p.code, robopack::exit_code(robopack::parse_status(status))) << p.err;
    if (planner == "robopack") {
      EXPECT_EQ(status, "ok");
    }
    const Result e = run({"evaluate", order, plan, "--json"});
    EXPECT_EQ(e.code, p.code) << e.err;
    const json m = json::parse(e.out);
    EXPECT_EQ(m["status"], status);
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
                        run_dir.string(), "--no-execute", "--candidates", "1"});
  ASSERT_NE(r.code, 1) << r.err;
  // The exit code is the run's status: seed 1 unscreened leaves items off target in physics.
  const json pj = json::parse(robopack::io::read_text_file(run_dir / "pack.json"));
  EXPECT_EQ(r.code, robopack::exit_code(robopack::parse_status(pj["status"].get<std::string>())));
  EXPECT_EQ(pj["run"], "complete");
  EXPECT_EQ(pj["stages"]["verify"], json::parse(robopack::io::read_text_file(run_dir / "verify.json"))["status"]);
  for (const char* f : {"plan.json", "metrics.json", "trajectories.json", "verify.json", "report.html", "pack.json"})
    EXPECT_TRUE(fs::exists(run_dir / f)) << f;
  EXPECT_FALSE(fs::exists(run_dir / "execute.json"));
  EXPECT_NE(r.out.find("planner: robopack"), std::string::npos) << r.out;
  // The run folder records the clearance the arrangement kept (the CLI's default, 2 mm per side).
  EXPECT_NE(r.out.find("clearance 2 mm per side"), std::string::npos) << r.out;
  EXPECT_DOUBLE_EQ(json::parse(robopack::io::read_text_file(run_dir / "pack.json"))["clearance_m"].get<double>(), 0.002);
  EXPECT_NE(r.out.find("physics check: "), std::string::npos) << r.out;
  // Stages are announced on stderr, numbered.
  EXPECT_NE(r.err.find("[1/4] planning the arrangement"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[4/4] writing the HTML report"), std::string::npos) << r.err;
  const json plan = json::parse(robopack::io::read_text_file(run_dir / "plan.json"));
  EXPECT_EQ(plan["metrics"]["items_packed"], 11);
  const json verify = json::parse(robopack::io::read_text_file(run_dir / "verify.json"));
  EXPECT_EQ(verify["items_checked"], 11);
}

TEST(Cli, PackChoosesTheBoxAndSplitsAnOrderOneBoxCannotTake) {
  const fs::path tmp = temp_dir("pack-boxes");
  const std::string paper = (kSource / "examples/paper/order.json").string();
  const std::vector<std::string> quick = {"--no-motion", "--no-verify", "--no-report", "-q"};
  const auto pack = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "pack");
    args.insert(args.end(), quick.begin(), quick.end());
    return run(args);
  };
  // --boxes: the smallest offered box that takes every item; the folder holds the order in it.
  const Result chosen = pack({paper, "-o", (tmp / "chosen").string(), "--boxes", "600x400x400mm,400x300x250mm"});
  ASSERT_EQ(chosen.code, 0) << chosen.err;
  EXPECT_NE(chosen.out.find("box: 2 of 2 offered (400 x 300 x 250 mm), the smallest that takes every item"),
            std::string::npos) << chosen.out;
  const Result evaluated = run({"evaluate", (tmp / "chosen/order.json").string(), (tmp / "chosen/plan.json").string()});
  EXPECT_EQ(evaluated.code, 0) << evaluated.err;
  // --boxes with only a box too small, --max-boxes 3: the items are shared out over its size.
  const Result split = pack({paper, "-o", (tmp / "split").string(), "--boxes", "250x250x250mm", "--max-boxes", "3"});
  ASSERT_EQ(split.code, 0) << split.err;
  EXPECT_NE(split.out.find("shared out over 2 boxes"), std::string::npos) << split.out;
  EXPECT_NE(split.out.find("status: ok: 11 of 11 items packed in 2 boxes"), std::string::npos) << split.out;
  const json pj = json::parse(robopack::io::read_text_file(tmp / "split/pack.json"));
  EXPECT_EQ(pj["format"], "robopack.boxes/1");
  EXPECT_EQ(pj["boxes"].size(), 2u);
  for (const char* box : {"box-1", "box-2"}) {
    const Result e = run({"evaluate", (tmp / "split" / box / "order.json").string(),
                          (tmp / "split" / box / "plan.json").string()});
    EXPECT_EQ(e.code, 0) << box << ": " << e.err;
  }
  // Without --max-boxes the small box leaves items out: exit 2 (partial).
  EXPECT_EQ(pack({paper, "-o", (tmp / "one").string(), "--boxes", "250x250x250mm"}).code, 2);
  // Refused before any work, naming the option.
  const Result bad = pack({paper, "-o", (tmp / "bad").string(), "--max-boxes", "2", "--planner", "pso"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("max_boxes"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(tmp / "bad"));
}

TEST(Cli, PackCandidatesKeepsThePlanThePhysicsCheckRatesBest) {
  // --candidates 2: seeds 1 and 2 planned (arrangement only, small order: fast), each checked
  // in physics, then up to one candidate with the physics feedback (--feedback-rounds 1); the
  // kept one has the most items within tolerance (of those, the one with the fewest items
  // off target), and the verify stage of the kept plan agrees with its screening figures (the same
  // simulation, deterministic).
  const fs::path tmp = temp_dir("pack-candidates");
  const fs::path order = tmp / "order.json", run_dir = tmp / "run";
  ASSERT_EQ(run({"generate", "--items", "6", "--seed", "3", "--paper-box", "-o", order.string()}).code, 0);
  // --rating-release-gaps none: the candidates are rated by the plain check alone, the verify
  // stage's (by default also by two more checks, and the verify stage's figures may be better).
  const Result r = run({"pack", order.string(), "-o", run_dir.string(), "--no-motion", "--no-report", "--candidates", "2",
                        "--feedback-rounds", "1", "--rating-release-gaps", "none"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("[1/2] planning 2 candidates (seeds 1 to 2) and up to 1 with the physics feedback"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("candidate 2 of 2 (seed 2): "), std::string::npos) << r.err;
  const json pack = json::parse(robopack::io::read_text_file(run_dir / "pack.json"));
  EXPECT_EQ(pack["candidates"], 2);
  EXPECT_EQ(pack["feedback_rounds"], 1);
  const std::size_t n = pack["candidate_plans"].size();
  ASSERT_GE(n, 2U);
  ASSERT_LE(n, 3U);
  int chosen = -1, best_within = -1;
  for (std::size_t k = 0; k < n; ++k) {
    const json& c = pack["candidate_plans"][k];
    EXPECT_EQ(c["feedback_round"].get<int>(), k < 2 ? 0 : 1);
    if (k < 2) {
      EXPECT_EQ(c["seed"].get<int>(), static_cast<int>(k) + 1);
      EXPECT_TRUE(c["parent"].is_null());
      EXPECT_TRUE(c["stable_orientation_items"].empty());
    } else {
      EXPECT_FALSE(c["stable_orientation_items"].empty());  // a feedback candidate restricts something
      EXPECT_EQ(c["seed"], pack["candidate_plans"][c["parent"].get<std::size_t>()]["seed"]);
    }
    EXPECT_TRUE(c["motions_valid"].is_null());
    EXPECT_EQ(c["items_checked"].get<int>(), c["items_packed"].get<int>());
    EXPECT_EQ(c["items_off_target"].size(),
              static_cast<std::size_t>(c["items_checked"].get<int>() - c["items_within_tolerance"].get<int>()));
    EXPECT_FALSE(c.contains("eligible"));  // every candidate competes (before 21 Dec: only those packing as many as their parent)
    best_within = std::max(best_within, c["items_within_tolerance"].get<int>());
    if (c["chosen"].get<bool>()) {
      EXPECT_EQ(chosen, -1) << "two chosen";
      chosen = static_cast<int>(k);
    }
  }
  ASSERT_GE(chosen, 0);
  const json& kept = pack["candidate_plans"][static_cast<std::size_t>(chosen)];
  EXPECT_EQ(kept["items_within_tolerance"].get<int>(), best_within);
  EXPECT_EQ(pack["chosen_seed"], kept["seed"]);
  // The fallback clearance (default 3/4 of the 2 mm): every candidate records its own, and the
  // run folder the kept one's.
  EXPECT_DOUBLE_EQ(pack["fallback_clearance_m"].get<double>(), 0.0015);
  for (const json& c : pack["candidate_plans"]) {
    const double cl = c["clearance_m"].get<double>();
    EXPECT_TRUE(cl == 0.002 || cl == 0.0015) << cl;
  }
  EXPECT_DOUBLE_EQ(pack["clearance_m"].get<double>(), kept["clearance_m"].get<double>());
  EXPECT_EQ(pack["chosen_candidate"].get<int>(), chosen);
  EXPECT_EQ(json::parse(robopack::io::read_text_file(run_dir / "plan.json"))["summary"]["seed"], kept["seed"]);
  const json verify = json::parse(robopack::io::read_text_file(run_dir / "verify.json"));
  EXPECT_EQ(verify["items_within_tolerance"], kept["items_within_tolerance"]);
  EXPECT_DOUBLE_EQ(verify["max_displacement_m"].get<double>(), kept["max_displacement_m"].get<double>());
  EXPECT_NE(r.out.find("candidates: " + std::to_string(n) + " (seeds 1 to 2, " + std::to_string(n - 2) +
                       " with feedback), kept candidate " + std::to_string(chosen + 1)),
            std::string::npos)
      << r.out;
}

TEST(Cli, PlanMinSupportBoxListAndMultiBox) {
  const fs::path tmp = temp_dir("plan-boxes");
  const std::string order = (kSource / "examples/paper/order.json").string();
  const std::string plan = (tmp / "plan.json").string();
  // --min-support with --deformable-min-support: every item's base fully supported.
  Result r = run({"plan", order, "--min-support", "1", "--deformable-min-support", "1", "-o", plan, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  json p = json::parse(robopack::io::read_text_file(plan));
  EXPECT_GE(p["metrics"]["min_support_ratio"].get<double>(), 1.0 - 1e-9);
  // --boxes: the smallest offered box that takes all 11 items (sizes in mm and m); its order is
  // written next to the plan and the pair evaluates.
  r = run({"plan", order, "--boxes", "600x500x500mm,0.1x0.1x0.1,320x270x360mm", "-o", plan, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("box 3 of 3 offered (320 x 270 x 360 mm)"), std::string::npos) << r.out;
  const std::string chosen = (tmp / "plan.order.json").string();
  ASSERT_TRUE(fs::exists(chosen));
  p = json::parse(robopack::io::read_text_file(plan));
  EXPECT_EQ(p["metrics"]["items_packed"], 11);
  EXPECT_NEAR(p["container"]["size"][0].get<double>(), 0.32, 1e-12);
  r = run({"evaluate", chosen, plan, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["items_packed"], 11);
  // --max-boxes: a 25-item order split over boxes; every item in exactly one box.
  const fs::path big = tmp / "big.json";
  r = run({"generate", "--items", "25", "--seed", "11", "--paper-box", "-o", big.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  r = run({"plan", big.string(), "--max-boxes", "4", "-o", plan, "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("of 25 items"), std::string::npos) << r.out;
  int total = 0;
  for (int k = 1; fs::exists(tmp / ("plan-box" + std::to_string(k) + ".json")); ++k) {
    const fs::path pk = tmp / ("plan-box" + std::to_string(k) + ".json");
    const fs::path ok = tmp / ("plan-box" + std::to_string(k) + ".order.json");
    ASSERT_TRUE(fs::exists(ok));
    r = run({"evaluate", ok.string(), pk.string(), "--json"});
    ASSERT_NE(r.code, 1) << r.err;
    const json m = json::parse(r.out);
    EXPECT_EQ(r.code, robopack::exit_code(robopack::parse_status(m["status"].get<std::string>())));
    total += m["items_packed"].get<int>();
  }
  EXPECT_GE(total, 20);
  EXPECT_LE(total, 25);
}

TEST(Cli, PackRatingReleaseGapsAreValidatedAndRecorded) {
  const fs::path tmp = temp_dir("pack-rating-gaps");
  const fs::path order = tmp / "order.json", run_dir = tmp / "run";
  ASSERT_EQ(run({"generate", "--items", "6", "--seed", "3", "--paper-box", "-o", order.string()}).code, 0);
  const std::vector<robopack::test::BadOptions> cases{
      {{"--rating-release-gaps", "5mm,abc"}, "--rating-release-gaps: 'abc' is not a length"},
      {{"--rating-release-gaps", "-1mm"}, "--rating-release-gaps: '-1mm' must be >= 0"},
  };
  robopack::test::expect_option_errors({"pack", order.string(), "-o", run_dir.string(), "--no-motion", "--no-report"},
                                       cases);
  EXPECT_FALSE(fs::exists(run_dir));
  const Result r = run({"pack", order.string(), "-o", run_dir.string(), "--no-motion", "--no-report", "--candidates",
                        "2", "--feedback-rounds", "0", "--rating-release-gaps", "5mm,1cm"});
  const json pack = json::parse(robopack::io::read_text_file(run_dir / "pack.json"));
  EXPECT_EQ(r.code, robopack::exit_code(robopack::parse_status(pack["status"].get<std::string>()))) << r.err;
  ASSERT_EQ(pack["candidate_plans"].size(), 2U);
  ASSERT_EQ(pack["rating_release_gaps_m"].size(), 2U);
  EXPECT_DOUBLE_EQ(pack["rating_release_gaps_m"][0].get<double>(), 0.005);
  EXPECT_DOUBLE_EQ(pack["rating_release_gaps_m"][1].get<double>(), 0.01);
}

TEST(Cli, TheRemovedExperimentsAreRefusedByName) {
  // Levers measured as not helping are gone from the product (docs/experiments.md).
  const std::string order = (kSource / "examples/paper/order.json").string();
  for (const std::string flag : {"--rating-execution", "--rating-margin", "--rating-size-samples"}) {
    const Result r = run({"pack", order, "-o", (temp_dir("pack-removed") / "run").string(), flag, "1"});
    EXPECT_EQ(r.code, 1) << flag;
    EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
  }
}

TEST(Cli, PlanOptionValuesAreValidated) {
  const std::string order = (kSource / "examples/paper/order.json").string();
  const std::string plan = (temp_dir("plan-bad-options") / "plan.json").string();
  const std::vector<robopack::test::BadOptions> cases{
      {{"--min-support", "1.5"}, "--min-support"},
      {{"--min-support", "0.5", "--planner", "pso"}, "--min-support: applies to --planner robopack only"},
      {{"--boxes", "320x270"}, "--boxes: box 1 '320x270': expected W x D x H"},
      {{"--boxes", "320x270x360mm,0x1x1"}, "--boxes: box 2 '0x1x1': every size must be > 0"},
      {{"--boxes", "axbxc"}, "is not a number"},
      {{"--max-boxes", "0"}, "--max-boxes"},
      {{"--max-boxes", "2", "--boxes", "1x1x1"}, "excludes"},
      {{"--max-boxes", "2", "--planner", "pso"}, "--max-boxes: works with --planner robopack only"},
  };
  robopack::test::expect_option_errors({"plan", order, "-o", plan, "--quiet"}, cases);
}
