// pack::run and its stages, the product's defaults, and the run folder.
#include "robopack/robopack.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace robopack {
namespace {

namespace fs = std::filesystem;

Order paper_order() { return read_order(fs::path(ROBOPACK_SOURCE_DIR) / "examples/paper/order.json"); }

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(ROBOPACK_BINARY_DIR) / "test-tmp" / "pack" / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

/// The arrangement alone: no robot, no physics.
PackOptions arrange_only() {
  PackOptions o;
  o.motion = o.verify = o.execute = o.report = false;
  o.candidates = 1;
  o.feedback_rounds = 0;
  return o;
}

TEST(PackOptions, DefaultsAreTheProductsNotPlainContainerLoadings) {
  const PlanOptions p;
  EXPECT_EQ(p.planner, Planner::robopack);
  EXPECT_DOUBLE_EQ(p.clearance, 0.002);
  EXPECT_DOUBLE_EQ(p.tip_acceleration, 3.0);
  EXPECT_DOUBLE_EQ(p.min_support, 0.75);
  EXPECT_DOUBLE_EQ(p.max_suction_load, 0.85);
  // The algorithm's own options keep plain container loading's; the product's map onto them.
  const arrange::PlannerOptions algorithm;
  EXPECT_DOUBLE_EQ(algorithm.clearance, 0.0);
  const arrange::PlannerOptions mapped = pack::planner_options(p);
  EXPECT_DOUBLE_EQ(mapped.clearance, 0.002);
  EXPECT_DOUBLE_EQ(mapped.tip_acceleration, 3.0);
  EXPECT_TRUE(mapped.side_grasp_access);
  // A work budget, not a wall-time cap: the same seed, the same plan on a loaded machine.
  EXPECT_GT(algorithm.time_limit_s, 0.0);
  EXPECT_DOUBLE_EQ(mapped.time_limit_s, 0.0);
  EXPECT_GT(mapped.max_generations, 0);
  // Searches on while items that fit are left out; deformable items rest on half their base.
  EXPECT_EQ(algorithm.unpacked_generations, 0);
  EXPECT_EQ(mapped.unpacked_generations, pack::kUnpackedGenerations);
  EXPECT_LT(algorithm.deformable_min_support, 0.0);
  EXPECT_DOUBLE_EQ(p.deformable_min_support, 0.5);
  EXPECT_DOUBLE_EQ(mapped.deformable_min_support, 0.5);
  const PackOptions o;
  EXPECT_TRUE(o.motion && o.verify && o.execute && o.report);
  EXPECT_EQ(o.candidates, 3);
  EXPECT_EQ(o.feedback_rounds, 8);
  EXPECT_TRUE(o.screening());
}

TEST(PackOptions, BadOptionsThrowNamingTheField) {
  const auto expect_naming = [](const PackOptions& o, const std::string& field) {
    try {
      o.validate();
      ADD_FAILURE() << "no error for " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  PackOptions no_motion;
  no_motion.motion = false;  // execute stays on
  expect_naming(no_motion, "execute");
  PackOptions none;
  none.candidates = 0;
  expect_naming(none, "candidates");
  PackOptions negative;
  negative.plan.clearance = -0.001;
  expect_naming(negative, "clearance");
  PackOptions same;
  same.fallback_clearance = same.plan.clearance;
  expect_naming(same, "fallback_clearance");
}

TEST(PackRun, TheArrangementAlonePacksThePaperOrder) {
  const Order order = paper_order();
  const PackResult r = pack::run(order, arrange_only());
  EXPECT_EQ(r.status, Status::ok) << r.summary();
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(r.metrics.items_packed, 11);
  EXPECT_EQ(r.metrics.items_total, 11);
  EXPECT_NEAR(r.metrics.overlap_volume, 0.0, 1e-9);
  ASSERT_EQ(r.stage_status.size(), 1u);
  EXPECT_EQ(r.stage_status[0].first, pack::Stage::arrange);
  EXPECT_FALSE(r.motions.has_value());
  EXPECT_FALSE(r.verify.has_value());
  EXPECT_EQ(r.summary().rfind("ok: 11 of 11 items packed", 0), 0u) << r.summary();
  // The same plan as the plain planning call with the same options.
  const Plan p = robopack::plan(order);
  ASSERT_EQ(p.placements.size(), r.plan.placements.size());
  for (std::size_t i = 0; i < p.placements.size(); ++i)
    EXPECT_EQ(p.placements[i].position, r.plan.placements[i].position) << i;
}

TEST(Complete, ThePublicCallKeepsThePartialPlanAndCompletesIt) {
  const Order order = paper_order();
  const Plan full = robopack::plan(order);
  Plan partial = full;
  // The robot has placed the first four; the rest is still to plan.
  partial.sequence.resize(4);
  for (std::size_t i = 0; i < partial.placements.size(); ++i)
    if (std::find(partial.sequence.begin(), partial.sequence.end(), static_cast<int>(i)) == partial.sequence.end())
      partial.placements[i] = Placement{};
  const Plan done = robopack::complete(order, partial, {}, 0.001);
  const Metrics m = robopack::evaluate(order, done);
  EXPECT_EQ(m.items_packed, 11);
  EXPECT_EQ(m.overlap_volume, 0.0);
  EXPECT_EQ(arrange::status_of(m), Status::ok);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(done.sequence[k], partial.sequence[k]);
    EXPECT_EQ(done.placements[partial.sequence[k]].position, partial.placements[partial.sequence[k]].position);
  }
  PlanOptions pso;
  pso.planner = Planner::pso;
  EXPECT_THROW((void)robopack::complete(order, partial, pso), Error);
}

TEST(PackRun, ScreenedCandidatesAreCheckedInPhysicsAndTheBestKept) {
  PackOptions o = arrange_only();
  o.verify = true;
  o.candidates = 2;
  o.clearance_fallback = false;  // no further variants when items stay off target
  o.brace_fallback = false;
  std::vector<std::string> lines;
  pack::Callbacks cb;
  cb.progress = [&](const pack::Event& e) { lines.push_back(e.text); };
  const PackResult r = pack::run(paper_order(), o, cb);
  EXPECT_TRUE(r.screened);
  ASSERT_EQ(r.screening.candidates.size(), 2u);
  ASSERT_EQ(r.candidate_names.size(), 2u);
  EXPECT_EQ(r.candidate_names[1], "candidate 2 of 2 (seed 2)");
  const auto& best = r.screening.candidates[r.screening.chosen];
  for (const auto& c : r.screening.candidates) EXPECT_FALSE(sim::better(c, best));
  ASSERT_TRUE(r.verify.has_value());
  EXPECT_EQ(r.verify->items_checked, 11);
  EXPECT_FALSE(r.pictures.empty());  // the verify stage renders its final views
  EXPECT_EQ(r.stage_status.size(), 2u);
  EXPECT_FALSE(lines.empty());
}

TEST(PackRun, ACancelledJobStopsAndSaysSo) {
  pack::Callbacks cb;
  cb.cancelled = [] { return true; };
  const PackResult r = pack::run(paper_order(), arrange_only(), cb);
  EXPECT_TRUE(r.interrupted);
  EXPECT_TRUE(r.stage_status.empty());
  EXPECT_EQ(r.status, Status::failed);
}

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) names.insert(fs::relative(e.path(), dir).string());
  return names;
}

TEST(RunFolder, IsWrittenWholeAndReplacesAnEarlierRunAsAWhole) {
  const Order order = paper_order();
  const PackOptions o = arrange_only();
  const PackResult r = pack::run(order, o);
  const fs::path dir = scratch("whole");
  const std::vector<std::string> files = pack::write_run_folder(dir, order, o, r, "order.json");
  EXPECT_EQ(files_in(dir), std::set<std::string>(files.begin(), files.end()));
  EXPECT_EQ(files_in(dir), (std::set<std::string>{"metrics.json", "pack.json", "plan.json"}));
  const nlohmann::json pj = nlohmann::json::parse(io::read_text_file(dir / "pack.json"));
  EXPECT_EQ(pj.at("status"), "ok");
  EXPECT_EQ(pj.at("run"), "complete");
  EXPECT_EQ(pj.at("files").size(), 3u);
  // An earlier run's file that this run does not write is gone afterwards: runs never mix.
  std::ofstream(dir / "verify.json") << "{}";
  pack::write_run_folder(dir, order, o, r, "order.json");
  EXPECT_FALSE(fs::exists(dir / "verify.json"));
  EXPECT_EQ(files_in(dir).size(), 3u);
  // Nothing of the temporary or old folders is left beside it.
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".whole."), std::string::npos) << e.path();
}

TEST(RunFolder, AFolderOfOtherFilesIsRefusedAndLeftAlone) {
  const Order order = paper_order();
  const PackOptions o = arrange_only();
  const PackResult r = pack::run(order, o);
  const fs::path dir = scratch("theirs");
  fs::create_directories(dir);
  std::ofstream(dir / "notes.txt") << "mine";
  EXPECT_THROW(pack::write_run_folder(dir, order, o, r, "order.json"), Error);
  EXPECT_EQ(files_in(dir), std::set<std::string>{"notes.txt"});
  EXPECT_EQ(io::read_text_file(dir / "notes.txt"), "mine");
}

TEST(StageStatus, EachResultSaysOkPartialOrFailed) {
  sim::VerifyResult v;
  v.items_checked = 4;
  v.items_within_tolerance = 4;
  v.stable = true;
  EXPECT_EQ(sim::status_of(v), Status::ok);
  v.stable = false;  // within tolerance but still moving, say
  EXPECT_EQ(sim::status_of(v), Status::partial);
  v.items_within_tolerance = 3;
  EXPECT_EQ(sim::status_of(v), Status::partial);
  v.simulation_ok = false;
  EXPECT_EQ(sim::status_of(v), Status::failed);
  EXPECT_EQ(sim::status_of(sim::VerifyResult{}), Status::failed);  // nothing checked

  sim::ExecutionResult e;
  e.items_total = 5;
  e.items_placed_ok = 5;
  EXPECT_EQ(sim::status_of(e), Status::ok);
  e.items_placed_ok = 2;
  EXPECT_EQ(sim::status_of(e), Status::partial);
  e.items_placed_ok = 0;
  EXPECT_EQ(sim::status_of(e), Status::failed);

  motion::MotionResult m;
  m.attempted = 6;
  m.succeeded = 6;
  EXPECT_EQ(motion::status_of(m), Status::ok);
  m.succeeded = 4;
  EXPECT_EQ(motion::status_of(m), Status::partial);
  m.succeeded = 0;  // e.g. no item reachable
  EXPECT_EQ(motion::status_of(m), Status::failed);

  arrange::Metrics a;
  a.items_total = 3;
  a.items_packed = 3;
  EXPECT_EQ(status_of(a), Status::ok);
  a.items_packed = 1;
  EXPECT_EQ(status_of(a), Status::partial);
  a.overlap_volume = 1e-6;  // a cubic centimetre of overlap: not a valid plan
  EXPECT_EQ(status_of(a), Status::failed);
}

}  // namespace
}  // namespace robopack
