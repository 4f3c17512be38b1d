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
  PackOptions huge;
  huge.boxes = {{0.3, 0.2, 0.2}, {30, 0.2, 0.2}};
  expect_naming(huge, "boxes[1]");
  PackOptions pso;
  pso.plan.planner = Planner::pso;
  pso.boxes = {{0.3, 0.2, 0.2}};
  expect_naming(pso, "boxes");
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

/// Boxes offered largest first, so that the choice must sort them: 600 x 400 x 400 mm takes the
/// paper order, 400 x 300 x 250 mm (smaller) too; a 250 mm cube (0.0156 m^3) and 12 x 12 x 50 cm
/// hold less than the items' 0.0167 m^3.
std::vector<Vec3> offered_boxes() { return {{0.6, 0.4, 0.4}, {0.25, 0.25, 0.25}, {0.4, 0.3, 0.25}, {0.12, 0.12, 0.5}}; }

TEST(PackRun, OfferedBoxesPackIntoTheSmallestThatTakesEveryItem) {
  Order order = paper_order();
  // An item no face of which holds a cup of the cell's can go in no box; it must not make every box
  // look too small (it did: the largest was then taken).
  Item tiny = order.items.front();
  tiny.id = "tiny";
  tiny.size = {0.015, 0.015, 0.015};  // no face of it holds a cup of the cell's (the 20 mm one needs 22 mm)
  order.items.push_back(tiny);
  PackOptions o = arrange_only();
  o.boxes = offered_boxes();
  const PackResult r = pack::run(order, o);
  ASSERT_TRUE(r.box.has_value());
  EXPECT_EQ(r.box->index, 2);
  EXPECT_EQ(r.box->size, Vec3(0.4, 0.3, 0.25));
  EXPECT_EQ(r.order.container.size, Vec3(0.4, 0.3, 0.25));
  EXPECT_EQ(r.metrics.items_packed, 11) << r.summary();
  EXPECT_EQ(r.status, Status::partial);  // the tiny item is left out, with the cup's reason
  EXPECT_FALSE(r.plan.placements.back().packed);
  EXPECT_NE(r.plan.placements.back().reason.find("cup"), std::string::npos) << r.plan.placements.back().reason;
  // Measured in the chosen box, the plan is valid: nothing outside it.
  const Metrics m = evaluate(r.order, r.plan);
  EXPECT_NEAR(m.outside_volume, 0.0, 1e-12);
  EXPECT_NEAR(m.overlap_volume, 0.0, 1e-12);
  // Without boxes the result says so and keeps the order's container.
  const PackResult plain = pack::run(order, arrange_only());
  EXPECT_FALSE(plain.box.has_value());
  EXPECT_EQ(plain.order.container.size, order.container.size);
}

TEST(PackRun, WhenNoOfferedBoxTakesEveryItemTheLargestIsUsed) {
  const Order order = paper_order();
  PackOptions o = arrange_only();
  o.boxes = {{0.25, 0.25, 0.25}, {0.12, 0.12, 0.5}};
  const PackResult r = pack::run(order, o);
  ASSERT_TRUE(r.box.has_value());
  EXPECT_EQ(r.box->index, -1);
  EXPECT_EQ(r.box->size, Vec3(0.25, 0.25, 0.25));
  EXPECT_LT(r.metrics.items_packed, 11);
  EXPECT_GT(r.metrics.items_packed, 0);
  EXPECT_EQ(r.status, Status::partial);
}

TEST(PackBoxes, AnOrderOneBoxCannotTakeIsSharedOutAndEveryShareRunsTheWholeJob) {
  Order order = paper_order();
  order.container.size = {0.25, 0.25, 0.25};  // less than the items' volume
  PackOptions o = arrange_only();
  o.max_boxes = 3;
  const pack::BoxesResult r = pack::run_boxes(order, o);
  ASSERT_TRUE(r.split) << r.summary();
  ASSERT_GE(r.boxes.size(), 2u);
  ASSERT_EQ(r.item_index.size(), r.boxes.size());
  EXPECT_EQ(r.items_total, 11);
  // Every item is in exactly one box's share; those left out of their box are listed.
  std::vector<int> seen(order.items.size(), 0);
  for (std::size_t k = 0; k < r.boxes.size(); ++k) {
    const PackResult& b = r.boxes[k];
    ASSERT_EQ(b.order.items.size(), r.item_index[k].size());
    EXPECT_EQ(b.order.container.size, order.container.size);
    for (std::size_t i = 0; i < r.item_index[k].size(); ++i) {
      const int g = r.item_index[k][i];
      ++seen[static_cast<std::size_t>(g)];
      EXPECT_EQ(b.order.items[i].id, order.items[static_cast<std::size_t>(g)].id);
      const bool listed = std::count(r.unpacked.begin(), r.unpacked.end(), g) == 1;
      EXPECT_EQ(listed, !b.plan.placements[i].packed) << b.order.items[i].id;
    }
    const Metrics m = evaluate(b.order, b.plan);
    EXPECT_NEAR(m.overlap_volume, 0.0, 1e-12);
    EXPECT_NEAR(m.outside_volume, 0.0, 1e-12);
    EXPECT_GT(m.items_packed, 0);
  }
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], 1) << order.items[i].id;
  EXPECT_EQ(r.status, r.unpacked.empty() ? Status::ok : Status::partial) << r.summary();
  // One box is enough for the order in its own container: one job, not split.
  const pack::BoxesResult one = pack::run_boxes(paper_order(), o);
  EXPECT_FALSE(one.split);
  ASSERT_EQ(one.boxes.size(), 1u);
  EXPECT_EQ(one.boxes.front().metrics.items_packed, 11);
  EXPECT_TRUE(one.unpacked.empty());
  EXPECT_EQ(one.summary(), one.boxes.front().summary());
  // pack::run packs one box: it refuses max_boxes rather than ignore it.
  EXPECT_THROW(pack::run(order, o), Error);
  // And with max_boxes 1 the small box leaves items out, as pack::run does.
  o.max_boxes = 1;
  const pack::BoxesResult single = pack::run_boxes(order, o);
  EXPECT_FALSE(single.split);
  EXPECT_FALSE(single.unpacked.empty());
  EXPECT_EQ(single.status, Status::partial);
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
  EXPECT_EQ(files_in(dir), (std::set<std::string>{"metrics.json", "order.json", "pack.json", "plan.json"}));
  const nlohmann::json pj = nlohmann::json::parse(io::read_text_file(dir / "pack.json"));
  EXPECT_EQ(pj.at("status"), "ok");
  EXPECT_EQ(pj.at("run"), "complete");
  EXPECT_EQ(pj.at("files").size(), 4u);
  // An earlier run's file that this run does not write is gone afterwards: runs never mix.
  std::ofstream(dir / "verify.json") << "{}";
  pack::write_run_folder(dir, order, o, r, "order.json");
  EXPECT_FALSE(fs::exists(dir / "verify.json"));
  EXPECT_EQ(files_in(dir).size(), 4u);
  // Nothing of the temporary or old folders is left beside it.
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".whole."), std::string::npos) << e.path();
}

TEST(RunFolder, InAChosenBoxHoldsTheOrderInThatBox) {
  const Order order = paper_order();
  PackOptions o = arrange_only();
  o.boxes = offered_boxes();
  const PackResult r = pack::run(order, o);
  const fs::path dir = scratch("boxed");
  pack::write_run_folder(dir, order, o, r, "order.json");
  EXPECT_EQ(files_in(dir), (std::set<std::string>{"metrics.json", "order.json", "pack.json", "plan.json"}));
  const Order boxed = read_order(dir / "order.json");
  EXPECT_TRUE(boxed.container.size.isApprox(Vec3(0.4, 0.3, 0.25)));
  ASSERT_EQ(boxed.items.size(), order.items.size());
  // plan.json is a plan of order.json (its container is checked against the order's), not of
  // the order as given.
  const nlohmann::json plan = nlohmann::json::parse(io::read_text_file(dir / "plan.json"));
  EXPECT_EQ(parse_plan(plan, boxed).packed_count(), 11);
  EXPECT_THROW(parse_plan(plan, order), Error);
  const nlohmann::json pj = nlohmann::json::parse(io::read_text_file(dir / "pack.json"));
  EXPECT_EQ(pj.at("box").at("chosen"), 2);
  EXPECT_EQ(pj.at("box").at("offered_m").size(), 4u);
}

TEST(RunFolder, ASplitJobHasAFolderPerBoxAndAPackJsonListingThem) {
  Order order = paper_order();
  order.container.size = {0.25, 0.25, 0.25};
  PackOptions o = arrange_only();
  o.max_boxes = 3;
  const pack::BoxesResult r = pack::run_boxes(order, o);
  ASSERT_TRUE(r.split);
  const fs::path dir = scratch("split");
  const std::vector<std::string> files = pack::write_boxes_folder(dir, order, o, r, "order.json");
  EXPECT_EQ(files_in(dir), std::set<std::string>(files.begin(), files.end()));
  const nlohmann::json pj = nlohmann::json::parse(io::read_text_file(dir / "pack.json"));
  EXPECT_EQ(pj.at("format"), "robopack.boxes/1");
  EXPECT_EQ(pj.at("status"), std::string(to_string(r.status)));
  ASSERT_EQ(pj.at("boxes").size(), r.boxes.size());
  std::size_t listed = pj.at("unpacked").size();
  for (std::size_t k = 0; k < r.boxes.size(); ++k) {
    const fs::path box = dir / ("box-" + std::to_string(k + 1));
    EXPECT_EQ(pj.at("boxes")[k].at("folder"), "box-" + std::to_string(k + 1));
    listed += pj.at("boxes")[k].at("items").size();
    // Each box's folder is a run folder of its share: its plan is of its order.json.
    const Order share = read_order(box / "order.json");
    EXPECT_EQ(share.items.size(), r.item_index[k].size());
    const nlohmann::json plan = nlohmann::json::parse(io::read_text_file(box / "plan.json"));
    EXPECT_EQ(parse_plan(plan, share).packed_count(), r.boxes[k].metrics.items_packed);
    EXPECT_EQ(nlohmann::json::parse(io::read_text_file(box / "pack.json")).at("format"), "robopack.pack/1");
  }
  EXPECT_GE(listed, order.items.size());  // each item once in a box, the unpacked again
  // A later single-box run replaces the split folder as a whole.
  const PackOptions single = arrange_only();
  pack::write_run_folder(dir, paper_order(), single, pack::run(paper_order(), single), "order.json");
  EXPECT_FALSE(fs::exists(dir / "box-1"));
}

TEST(RunFolder, ASplitJobHasAPageLinkingEachBoxsReportAndSayingWhatNoBoxHolds) {
  if (io::embedded_viewer_js().empty()) GTEST_SKIP() << "built without the viewer: no reports";
  Order order = paper_order();
  order.name = "split <test> & co";
  order.container.size = {0.25, 0.25, 0.25};
  Item tiny = order.items.front();  // no face of it holds a cup of the cell's: no box takes it
  tiny.id = "tiny";
  tiny.size = {0.015, 0.015, 0.015};  // no face of it holds a cup of the cell's (the 20 mm one needs 22 mm)
  order.items.push_back(tiny);
  PackOptions o = arrange_only();
  o.report = true;
  o.max_boxes = 3;
  const pack::BoxesResult r = pack::run_boxes(order, o);
  ASSERT_TRUE(r.split) << r.summary();
  // Every item no box holds has its reason; the tiny one the cup's.
  ASSERT_EQ(r.unpacked_reasons.size(), r.unpacked.size());
  for (const std::string& why : r.unpacked_reasons) EXPECT_FALSE(why.empty());
  const auto t = std::find(r.unpacked.begin(), r.unpacked.end(), 11);
  ASSERT_NE(t, r.unpacked.end());
  EXPECT_NE(r.unpacked_reasons[static_cast<std::size_t>(t - r.unpacked.begin())].find("cup"), std::string::npos);

  const fs::path dir = scratch("split-page");
  const std::vector<std::string> files = pack::write_boxes_folder(dir, order, o, r, "order.json");
  EXPECT_NE(std::find(files.begin(), files.end(), "report.html"), files.end());
  EXPECT_EQ(files_in(dir), std::set<std::string>(files.begin(), files.end()));
  const std::string page = io::read_text_file(dir / "report.html");
  EXPECT_NE(page.find("split &lt;test&gt; &amp; co"), std::string::npos);
  EXPECT_EQ(page.find("<test>"), std::string::npos);  // the order's name is escaped
  for (std::size_t k = 0; k < r.boxes.size(); ++k) {
    const std::string box = "box-" + std::to_string(k + 1);
    EXPECT_NE(page.find("href=\"" + box + "/report.html\""), std::string::npos) << box;
    EXPECT_TRUE(fs::exists(dir / box / "report.html")) << box;
    for (const int g : r.item_index[k])
      EXPECT_NE(page.find(order.items[static_cast<std::size_t>(g)].id), std::string::npos);
  }
  EXPECT_NE(page.find("Not packed"), std::string::npos);
  EXPECT_NE(page.find(io::html_escape(r.unpacked_reasons.front())), std::string::npos);
  const nlohmann::json pj = nlohmann::json::parse(io::read_text_file(dir / "pack.json"));
  ASSERT_EQ(pj.at("unpacked_reasons").size(), r.unpacked.size());
  EXPECT_EQ(pj.at("unpacked_reasons").front(), r.unpacked_reasons.front());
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
