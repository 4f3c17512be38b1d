// The run folder: pack.json and the stages' files, written whole or not at all.
#include "robopack/pack/run_folder.hpp"

#include "robopack/pack/boxes.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/sim/result_json.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <system_error>

namespace robopack::pack {

const Order& packed_order(const Order& given, const PackResult& result) {
  return result.order.items.empty() ? given : result.order;
}

namespace {

using nlohmann::json;

json ids(const Order& order, const std::vector<int>& items) {
  json a = json::array();
  for (int i : items) a.push_back(order.items[static_cast<std::size_t>(i)].id);
  return a;
}

json candidate_json(const Order& order, const PackResult& r, std::size_t k) {
  const sim::ScreenedCandidate& c = r.screening.candidates[k];
  json j = {{"seed", c.seed}, {"chosen", k == r.screening.chosen}, {"items_packed", c.items_packed},
            {"objective_F", c.objective}, {"feedback_round", c.feedback_round}};
  const bool variants = !r.variants.empty();
  j["clearance_m"] = variants ? json(r.variants[static_cast<std::size_t>(c.variant)].clearance) : json(nullptr);
  j["braced"] = variants && r.variants[static_cast<std::size_t>(c.variant)].brace;
  const bool chosen = k == r.screening.chosen;
  j["motions_valid"] = chosen && r.motions         ? json(r.motions->succeeded)
                       : !chosen && c.planned.motions ? json(c.planned.motions->succeeded)
                                                      : json(nullptr);
  if (r.screened) {
    j["parent"] = c.parent >= 0 ? json(c.parent) : json(nullptr);
    j["stable_orientation_items"] = ids(order, c.restricted);
    j["items_off_target"] = ids(order, c.failed);
    j["items_without_motion"] = c.items_without_motion;
    j["items_checked"] = c.items_checked;
    j["items_within_tolerance"] = c.items_within_tolerance;
    j["toppled_items"] = c.toppled_items;
    j["max_displacement_m"] = c.max_displacement;
    j["plan_wall_time_s"] = c.plan_wall_time_s;
    j["verify_wall_time_s"] = c.verify_wall_time_s;
  }
  return j;
}

/// The variant options pack.json records.
void variant_fields(const PackOptions& o, const PackResult& r, json& j) {
  const bool robopack = o.plan.planner == Planner::robopack;
  j["fallback_clearance_m"] = nullptr;
  j["brace_fallback"] = false;
  j["clearance_m"] = nullptr;  // the PSO planners keep none
  j["cups_m"] = json::array();  // nor filter orientations for the cups
  j["braced"] = false;
  if (!robopack) return;
  for (const Variant& v : r.variants) {
    if (v.fallback_clearance && r.screened) j["fallback_clearance_m"] = v.clearance;
    if (v.brace && !o.plan.brace && r.screened) j["brace_fallback"] = true;
  }
  j["cups_m"] = r.cups;
  if (!r.screening.candidates.empty() && !r.variants.empty()) {
    const Variant& kept = r.variants[static_cast<std::size_t>(r.screening.candidates[r.screening.chosen].variant)];
    j["clearance_m"] = kept.clearance;
    j["braced"] = kept.brace;
  }
}

}  // namespace

json pack_json(const Order& given, const PackOptions& o, const PackResult& r, const std::string& order_source,
               const std::vector<std::string>& files) {
  const Order& order = packed_order(given, r);
  json j = {{"format", "robopack.pack/1"},
            {"status", std::string(to_string(r.status))},
            {"run", r.interrupted ? "interrupted" : "complete"},
            {"summary", r.summary()},
            {"order", order_source},
            {"planner", std::string(to_string(o.plan.planner))},
            {"seed", o.plan.seed},
            {"cell", (o.cell.empty() ? io::default_cell_path() : o.cell).string()},
            {"replan_rounds", o.replan_rounds},
            {"max_suction_load", o.plan.max_suction_load},
            {"files", files}};
  json stages = json::object();
  for (const auto& [stage, status] : r.stage_status) stages[std::string(to_string(stage))] = std::string(to_string(status));
  j["stages"] = stages;
  json times = json::object();
  for (const auto& [stage, t] : r.stage_wall_time_s) times[std::string(to_string(stage))] = t;
  j["stage_wall_time_s"] = times;
  variant_fields(o, r, j);
  j["box"] = nullptr;
  if (r.box) {
    json offered = json::array();
    for (const Vec3& b : o.boxes) offered.push_back({b.x(), b.y(), b.z()});
    j["box"] = {{"offered_m", offered},
                {"chosen", r.box->index >= 0 ? json(r.box->index) : json(nullptr)},
                {"size_m", {r.box->size.x(), r.box->size.y(), r.box->size.z()}}};
  }
  j["candidates"] = r.screened ? o.candidates : 1;
  j["feedback_rounds"] = r.screened ? o.feedback_rounds : 0;
  j["fresh_seeds"] = r.screened && o.experiments.fresh_seeds;
  j["rating_release_gaps_m"] = r.screened ? o.experiments.rating_release_gaps : std::vector<double>{};
  if (!r.screening.candidates.empty()) {
    j["chosen_seed"] = r.screening.candidates[r.screening.chosen].seed;
    j["chosen_candidate"] = r.screening.chosen;
  }
  json plans = json::array();
  for (std::size_t k = 0; k < r.screening.candidates.size(); ++k) plans.push_back(candidate_json(order, r, k));
  j["candidate_plans"] = std::move(plans);
  return j;
}

namespace {

namespace fs = std::filesystem;

/// A fresh sibling folder of `dir` named ".NAME.<what>-<pid>-<n>".
fs::path sibling(const fs::path& dir, const std::string& what) {
  static std::atomic<int> counter{0};
  const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
  return parent / ("." + dir.filename().string() + "." + what + "-" + std::to_string(::getpid()) + "-" +
                   std::to_string(counter++));
}

/// Refuses `dir` unless it is missing, empty or a robopack run folder.
void check_replaceable(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw Error(dir.string() + ": exists and is not a folder; nothing written");
  if (fs::is_empty(dir, ec) || fs::is_regular_file(dir / "pack.json", ec)) return;
  throw Error(dir.string() + ": the folder holds files but is not a robopack run folder (no pack.json); "
              "give a new or empty folder; nothing written");
}

/// Write a run folder's files into `into` (a fresh folder), pictures named as they will lie in
/// `dir`; returns them relative to `into`, pack.json last.
std::vector<std::string> fill_run_folder(const fs::path& into, const fs::path& dir, const Order& given,
                                         const PackOptions& o, const PackResult& r, const std::string& order_source) {
  const Order& order = packed_order(given, r);
  std::vector<std::string> files;
  const auto put = [&](const std::string& name, const std::string& text) {
    io::write_text_file(into / name, text);
    files.push_back(name);
  };
  fs::create_directories(into);
  // The order the plan is of (in a chosen box, or one box's share, not the order as given).
  put("order.json", io::order_to_json(order).dump(2) + "\n");
  if (!r.screening.candidates.empty()) {
    put("plan.json", io::plan_to_json(order, r.plan, &r.metrics).dump(2) + "\n");
    put("metrics.json", io::metrics_to_json(order, r.metrics).dump(2) + "\n");
  }
  if (r.trajectories) put("trajectories.json", r.trajectories->dump(1) + "\n");
  if (r.verify) {
    std::vector<std::string> pictures;  // as verify --render names them: DIR/pictures/NAME.png
    for (const sim::Image& im : r.pictures) pictures.push_back((dir / "pictures" / (im.name + ".png")).string());
    sim::write_pictures(into / "pictures", r.pictures);
    for (const sim::Image& im : r.pictures) files.push_back("pictures/" + im.name + ".png");
    put("verify.json", sim::verify_to_json(*r.verify, r.verify_options, pictures).dump(2) + "\n");
  }
  if (r.execution) put("execute.json", sim::execution_to_json(*r.execution, r.execute_options).dump(2) + "\n");
  if (r.report_html) put("report.html", *r.report_html);
  files.push_back("pack.json");
  io::write_text_file(into / "pack.json", pack_json(given, o, r, order_source, files).dump(2) + "\n");
  return files;
}

/// Write the folder `dir` whole: `fill` writes the files into a fresh temporary folder beside
/// it (returning them), which then takes DIR's place; an earlier run folder goes as a whole.
std::vector<std::string> write_whole(const fs::path& dir_in,
                                     const std::function<std::vector<std::string>(const fs::path&, const fs::path&)>& fill) {
  const fs::path dir = dir_in.has_filename() ? dir_in : dir_in.parent_path();
  check_replaceable(dir);
  const fs::path tmp = sibling(dir, "tmp");
  std::vector<std::string> files;
  try {
    fs::create_directories(tmp);
    files = fill(tmp, dir);
    const fs::path old = sibling(dir, "old");
    const bool had = fs::exists(dir);
    if (had) fs::rename(dir, old);
    fs::rename(tmp, dir);
    if (had) fs::remove_all(old);
  } catch (const fs::filesystem_error& e) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw Error(dir.string() + ": cannot write the run folder: " + e.what());
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  return files;
}

}  // namespace

std::vector<std::string> write_run_folder(const fs::path& dir, const Order& order, const PackOptions& o,
                                          const PackResult& r, const std::string& order_source) {
  return write_whole(dir, [&](const fs::path& tmp, const fs::path& final_dir) {
    return fill_run_folder(tmp, final_dir, order, o, r, order_source);
  });
}

std::vector<std::string> write_boxes_folder(const fs::path& dir, const Order& order, const PackOptions& o,
                                            const BoxesResult& r, const std::string& order_source) {
  if (!r.split) {
    if (r.boxes.empty()) throw Error(dir.string() + ": no job to write; nothing written");
    return write_run_folder(dir, order, o, r.boxes.front(), order_source);
  }
  return write_whole(dir, [&](const fs::path& tmp, const fs::path& final_dir) {
    std::vector<std::string> files;
    for (std::size_t k = 0; k < r.boxes.size(); ++k) {
      const std::string sub = box_folder(k);
      for (const std::string& f : fill_run_folder(tmp / sub, final_dir / sub, order, o, r.boxes[k], order_source))
        files.push_back(sub + "/" + f);
    }
    if (std::any_of(r.boxes.begin(), r.boxes.end(), [](const PackResult& b) { return b.report_html.has_value(); })) {
      io::write_text_file(tmp / "report.html", boxes_report_html(order, r));
      files.push_back("report.html");
    }
    files.push_back("pack.json");
    io::write_text_file(tmp / "pack.json", boxes_json(order, o, r, order_source, files).dump(2) + "\n");
    return files;
  });
}

json boxes_json(const Order& order, const PackOptions& o, const BoxesResult& r, const std::string& order_source,
                const std::vector<std::string>& files) {
  json boxes = json::array();
  for (std::size_t k = 0; k < r.boxes.size(); ++k) {
    const PackResult& b = r.boxes[k];
    const Vec3 size = b.order.container.size;
    boxes.push_back({{"folder", box_folder(k)},
                     {"status", std::string(to_string(b.status))},
                     {"summary", b.summary()},
                     {"size_m", {size.x(), size.y(), size.z()}},
                     {"items", ids(order, r.item_index[k])}});
  }
  return {{"format", "robopack.boxes/1"},
          {"status", std::string(to_string(r.status))},
          {"run", r.interrupted ? "interrupted" : "complete"},
          {"summary", r.summary()},
          {"order", order_source},
          {"max_boxes", o.max_boxes},
          {"boxes", std::move(boxes)},
          {"unpacked", ids(order, r.unpacked)},
          {"unpacked_reasons", r.unpacked_reasons},
          {"files", files}};
}

}  // namespace robopack::pack
