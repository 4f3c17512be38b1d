// robopack pack ORDER -o DIR: the whole job (pack::run), its progress and its summary, and the
// run folder (pack::write_run_folder). Options map onto pack::PackOptions, whose defaults
// are the product's.
#include "commands.hpp"
#include "planning.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/pack/boxes.hpp"
#include "robopack/pack/run.hpp"
#include "robopack/pack/run_folder.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace robopack::cli {

namespace {

/// Set by SIGINT and SIGTERM while `pack` runs: the job stops at the next stage or candidate.
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

/// Installs the stop handlers for its lifetime, restoring the previous ones after.
struct StopSignals {
  using Handler = void (*)(int);
  Handler int_before, term_before;
  StopSignals() {
    g_stop = false;
    int_before = std::signal(SIGINT, on_stop_signal);
    term_before = std::signal(SIGTERM, on_stop_signal);
  }
  ~StopSignals() {
    std::signal(SIGINT, int_before);
    std::signal(SIGTERM, term_before);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

struct Args {
  std::string order, output = "out";
  PlanningArgs planning;
  std::string cell, reach_cache, boxes;
  pack::PackOptions options;
  int max_boxes = 1;
  bool no_motion = false, no_verify = false, no_execute = false, no_report = false, json = false;
  bool no_fresh_seeds = false, no_brace_fallback = false;
  std::string rating_release_gaps;  // empty: the default
  std::string fallback_clearance;   // empty: 3/4 of the clearance; "none": no fallback
  CLI::Option* candidates = nullptr;
  CLI::Option* feedback = nullptr;
};

/// The options under --help-all only: the planner's finer settings and the study-only ones.
void add_hidden_options(CLI::App& cmd, Args& a, const std::string& group) {
  cmd.add_option("--replan-rounds", a.options.replan_rounds,
                 "Arrangement + motion rounds: an item whose motion fails is kept away from that place and the "
                 "order re-planned (robopack planner only)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->group(group);
  cmd.add_option("--fallback-clearance", a.fallback_clearance,
                 "robopack: when the candidates leave items off target, screen candidates planned with this "
                 "clearance per side too and keep the best of all; a length (m, or with a suffix mm, cm, m) or none "
                 "(default: 3/4 of --clearance, 1.5mm at the default 2mm)")
      ->group(group);
  cmd.add_flag("--no-brace-fallback", a.no_brace_fallback,
               "robopack: do not screen braced candidates last (by default, when the candidates at --clearance and "
               "at the fallback clearance leave items off target, the same seeds and rounds are planned braced)")
      ->group(group);
  cmd.add_option("--reach-cache", a.reach_cache,
                 "Reachability map cache file; default: robopack-reachability.bin in the temporary folder")
      ->group(group);
  cmd.add_flag("--no-fresh-seeds", a.no_fresh_seeds,
               "Experiment: stop the feedback rounds when the feedback restricts nothing new (by default such a "
               "round plans the same restrictions with the next unused seed)")
      ->group(group);
  cmd.add_option("--rating-release-gaps", a.rating_release_gaps,
                 "Experiment: rate each candidate by the worst of the plain physics check and one more check per "
                 "release gap listed here (comma-separated lengths, default 5mm,10mm; 'none': the plain check alone)")
      ->group(group);
}

/// Map the command line onto pack::PackOptions (the library's defaults where nothing is given).
pack::PackOptions pack_options(const Args& a, std::ostream& err) {
  pack::PackOptions o = a.options;
  PlanningArgs planning = a.planning;
  planning.quiet = true;  // no planner progress bar: pack prints its own lines
  o.plan = plan_options(planning, err);
  o.cell = a.cell;
  if (!a.boxes.empty()) o.boxes = parse_box_list(a.boxes);
  o.max_boxes = a.max_boxes;
  o.reach_cache = a.reach_cache;
  o.motion = !a.no_motion;
  o.verify = !a.no_verify;
  o.execute = o.motion && !a.no_execute;
  o.report = !a.no_report;
  o.experiments.fresh_seeds = !a.no_fresh_seeds;
  o.brace_fallback = !a.no_brace_fallback;
  if (a.planning.planner != "robopack") {
    if (!a.fallback_clearance.empty()) throw Error("--fallback-clearance: applies to --planner robopack only");
    if (a.no_brace_fallback) throw Error("--no-brace-fallback: applies to --planner robopack only");
  }
  if (a.fallback_clearance == "none") {
    o.clearance_fallback = false;
  } else if (!a.fallback_clearance.empty()) {
    o.fallback_clearance = parse_clearance(a.fallback_clearance, "--fallback-clearance");
    if (*o.fallback_clearance == o.plan.clearance)
      throw Error("--fallback-clearance: '" + a.fallback_clearance + "' is the clearance itself; give another length, or none");
  }
  if (a.rating_release_gaps == "none") {
    o.experiments.rating_release_gaps.clear();
  } else if (!a.rating_release_gaps.empty()) {
    o.experiments.rating_release_gaps.clear();
    std::stringstream list(a.rating_release_gaps);
    for (std::string gap; std::getline(list, gap, ',');)
      o.experiments.rating_release_gaps.push_back(parse_length(gap, "--rating-release-gaps"));
  }
  // --candidates 1 alone plans once (no feedback unless --feedback-rounds is given too); the
  // screening is a physics check: --no-verify turns it off too, unless --candidates or
  // --feedback-rounds is given.
  const bool candidates_given = a.candidates->count() > 0, feedback_given = a.feedback->count() > 0;
  if (o.candidates == 1 && !feedback_given) o.feedback_rounds = 0;
  if (a.no_verify && !candidates_given && !feedback_given) {
    o.candidates = 1;
    o.feedback_rounds = 0;
  }
  o.validate();
  return o;
}

/// The lines printed after the arrange stage: the candidates and the metrics table.
void print_arrangement(const Order& order, const Args& a, const pack::PackOptions& o, const pack::PackResult& r,
                       std::ostream& out) {
  out << r.note;
  const std::size_t chosen = r.screening.chosen;
  const sim::ScreenedCandidate& best = r.screening.candidates[chosen];
  const auto mm = [](double m) {
    std::ostringstream t;
    t << 1000.0 * m << " mm";
    return t.str();
  };
  if (r.screened) {
    int with_feedback = 0;
    std::vector<int> per_variant(r.variants.size() + 1, 0);
    for (const sim::ScreenedCandidate& c : r.screening.candidates) {
      with_feedback += c.feedback_round > 0 ? 1 : 0;
      ++per_variant[static_cast<std::size_t>(c.variant)];
    }
    out << "candidates: " << r.screening.candidates.size() << " (seeds " << o.plan.seed << " to "
        << o.plan.seed + static_cast<std::uint64_t>(o.candidates - 1) << ", " << with_feedback << " with feedback";
    for (std::size_t v = 1; v < r.variants.size(); ++v)
      if (per_variant[v] > 0)
        out << ", " << per_variant[v] << " of them "
            << (r.variants[v].fallback_clearance ? "at the fallback clearance " + mm(r.variants[v].clearance)
                                                 : std::string("braced"));
    out << "), kept " << r.candidate_names[chosen] << ": " << best.items_within_tolerance << " of "
        << best.items_checked << " within tolerance in the physics check, " << std::fixed << std::setprecision(1)
        << 1000.0 * best.max_displacement << " mm largest displacement\n"
        << std::defaultfloat;
  }
  std::string clearance_text;
  if (!r.variants.empty()) {
    const pack::Variant& kept = r.variants[static_cast<std::size_t>(best.variant)];
    clearance_text = ", clearance " + mm(kept.clearance) + " per side" +
                     (kept.fallback_clearance ? " (the fallback)" : "") +
                     (kept.brace ? (best.variant > 0 ? ", braced (the brace fallback)" : ", braced") : "");
    std::ostringstream c;
    if (!r.cups.empty()) {
      c << ", faces for the ";
      for (std::size_t k = 0; k < r.cups.size(); ++k)
        c << (k == 0 ? "" : k + 1 == r.cups.size() ? " or " : ", ") << 1000.0 * r.cups[k];
      c << " mm cup (" << (o.plan.cup_diameter ? "--cup-diameter" : r.cups.size() > 1 ? "the cell's tool rack" : "the cell's tool")
        << ")";
    } else
      c << ", no cup filter";
    clearance_text += c.str();
  }
  if (r.box) {
    if (r.box->index >= 0)
      out << "box: " << r.box->index + 1 << " of " << o.boxes.size() << " offered (" << size_mm(r.box->size)
          << "), the smallest that takes every item\n";
    else
      out << "box: none of the " << o.boxes.size() << " offered takes every item; packed into the largest ("
          << size_mm(r.box->size) << ")\n";
  }
  out << "order: " << (order.name.empty() ? a.order : order.name) << " (" << order.items.size() << " items)\n"
      << "planner: " << r.plan.summary.planner << ", seed " << r.plan.summary.seed << ", " << r.plan.summary.time_s
      << " s" << clearance_text << "\n\n"
      << io::metrics_table(order, r.metrics) << "\n";
}

/// The lines printed for the stages after the arrangement.
void print_stages(const pack::PackResult& r, const std::filesystem::path& dir, std::ostream& out) {
  const auto seconds = [&](pack::Stage s) {
    for (const auto& [stage, t] : r.stage_wall_time_s)
      if (stage == s) return t;
    return 0.0;
  };
  if (r.motions) {
    out << "motion: " << r.motions->succeeded << " of " << r.motions->attempted << " packed items with valid motions in "
        << r.motions->time_s << " s; wrote " << (dir / "trajectories.json").string() << "\n";
    for (const motion::ItemMotion& m : r.motions->items)
      if (m.status != motion::MotionStatus::Success && m.status != motion::MotionStatus::NotPacked)
        out << "  " << m.item_id << ": " << motion::to_string(m.status) << ": " << m.message << "\n";
    out << "motion check: every trajectory is collision-free and within limits\n";
  }
  if (r.verify)
    out << "physics check: " << r.verify->items_within_tolerance << " of " << r.verify->items_checked
        << " items within tolerance after settling and transport" << (r.verify->stable ? " (stable)" : " (NOT stable)")
        << ", " << seconds(pack::Stage::verify) << " s\n";
  if (r.execution)
    out << "execution: " << r.execution->items_placed_ok << " of " << r.execution->items_total
        << " items placed within tolerance, " << r.execution->collisions << " collisions, " << r.execution->dropped
        << " dropped, " << seconds(pack::Stage::execute) << " s\n";
}

/// The lines printed for a job split over several boxes.
void print_boxes(const Order& order, const pack::BoxesResult& r, const std::filesystem::path& dir, std::ostream& out) {
  out << "one box does not take every item: shared out over " << r.boxes.size() << " boxes\n";
  for (std::size_t k = 0; k < r.boxes.size(); ++k)
    out << "box " << k + 1 << " of " << r.boxes.size() << " (" << size_mm(r.boxes[k].order.container.size) << ", "
        << r.item_index[k].size() << " items): " << r.boxes[k].summary() << "\n";
  if (!r.unpacked.empty()) {
    out << "no box holds:";
    for (const int i : r.unpacked) out << " " << order.items[static_cast<std::size_t>(i)].id;
    out << "\n";
  }
  out << "\nstatus: " << r.summary() << "\n\nrun folder: " << dir.string() << "\n";
  for (std::size_t k = 0; k < r.boxes.size(); ++k) out << "  box-" << k + 1 << "/\n";
  out << "  pack.json\n";
}

}  // namespace

// The main job: plan the order, evaluate the plan, plan the robot's motions, check the plan
// in physics, execute it with the simulated robot, and write the run folder with a report.
void add_pack_command(CLI::App& app, Io& io) {
  auto args = std::make_shared<Args>();
  Args& a = *args;
  auto* cmd = app.add_subcommand(
      "pack", "The whole job on one order: plan, evaluate, robot motion, physics check, simulated execution and an "
              "HTML report, all in one run folder (exit code 0 ok, 2 partial, 3 failed, 1 error, 130 interrupted)");
  cmd->add_option("ORDER", a.order, "Order file (JSON)")->required();
  cmd->add_option("-o,--output", a.output, "Run folder to write (replaced as a whole; a folder of other files is refused)")
      ->capture_default_str()
      ->group("Input and output");
  cmd->add_option("--cell", a.cell, "Robot cell file (JSON); default: the bundled one")->group("Input and output");
  cmd->add_flag("--json", a.json, "Print pack.json's summary (status, stages, files) as JSON instead of the text")
      ->group("Input and output");
  add_planning_options(*cmd, a.planning, /*hide_advanced=*/true);
  cmd->add_option("--boxes", a.boxes,
                  "Offered box sizes W x D x H, comma-separated, in m or with a unit suffix (e.g. "
                  "320x270x360mm,0.4x0.3x0.3): pack into the smallest that takes every item the cup can hold, or the "
                  "largest if none does (the run folder's order.json is the order in that box)")
      ->group("Planner");
  cmd->add_option("--max-boxes", a.max_boxes,
                  "When one box does not take every item, share them out over at most N boxes of its size (each as "
                  "full as it goes) and run the whole job for each, in DIR/box-1, DIR/box-2, ...")
      ->capture_default_str()
      ->check(CLI::Range(1, 64))
      ->group("Planner");
  a.candidates = cmd->add_option("--candidates", a.options.candidates,
                                 "Plan this many candidates (seeds --seed, --seed + 1, ...), check each in physics and "
                                 "keep the best (most items within tolerance after the transport); 1: plan once")
                     ->capture_default_str()
                     ->check(CLI::Range(1, 64))
                     ->group("Physics-screened candidates");
  a.feedback = cmd->add_option("--feedback-rounds", a.options.feedback_rounds,
                               "After the candidates, plan up to this many more with the physics check's feedback "
                               "(items off target restricted to stable orientations), while items stay off target")
                   ->capture_default_str()
                   ->check(CLI::Range(0, 16))
                   ->group("Physics-screened candidates");
  cmd->add_flag("--no-motion", a.no_motion, "Skip the robot motion (and so the execution)")->group("Stages");
  cmd->add_flag("--no-verify", a.no_verify, "Skip the physics check (and the screening, unless --candidates or --feedback-rounds is given)")->group("Stages");
  cmd->add_flag("--no-execute", a.no_execute, "Skip the execution with the simulated robot")->group("Stages");
  cmd->add_flag("--no-report", a.no_report, "Skip the HTML report")->group("Stages");
  add_hidden_options(*cmd, a, show_all_options() ? "Advanced and experiments (--help-all)" : "");
  cmd->callback([args, &io] {
    const Args& given = *args;
    // Read and check everything before any work; the folder is written only at the end.
    const pack::PackOptions options = pack_options(given, io.err);
    const Order order = io::read_order_file(given.order);
    const std::filesystem::path dir = given.output;
    // The run folder is replaced as a whole: an input inside it would be lost with it.
    for (const std::string& in : {given.order, given.cell}) {
      if (in.empty()) continue;
      const std::filesystem::path f = std::filesystem::weakly_canonical(in), d = std::filesystem::weakly_canonical(dir);
      if (std::mismatch(d.begin(), d.end(), f.begin(), f.end()).first == d.end())
        throw Error("-o '" + dir.string() + "': the input '" + in +
                    "' lies inside the run folder, which is replaced as a whole; keep inputs outside it");
    }
    pack::Callbacks cb;
    if (!given.planning.quiet)
      cb.progress = [&io](const pack::Event& e) {
        if (e.stage_started)
          io.err << "[" << e.stage_number << "/" << e.stages << "] " << e.text << "\n" << std::flush;
        else
          io.err << e.text << "\n" << std::flush;
      };
    cb.cancelled = [] { return g_stop.load(); };
    StopSignals signals;
    const pack::BoxesResult boxes = pack::run_boxes(order, options, cb);
    const std::vector<std::string> files = pack::write_boxes_folder(dir, order, options, boxes, given.order);
    if (boxes.interrupted) {
      io.err << "pack: interrupted; the stages done so far are in " << dir.string() << " (pack.json: run \"interrupted\")\n";
      throw Interrupted();
    }
    io.report(boxes.status);
    if (boxes.split) {
      if (given.json)
        io.out << pack::boxes_json(order, options, boxes, given.order, files).dump(2) << "\n";
      else
        print_boxes(order, boxes, dir, io.out);
      return;
    }
    const pack::PackResult& r = boxes.boxes.front();
    if (given.json) {
      io.out << pack::pack_json(order, options, r, given.order, files).dump(2) << "\n";
      return;
    }
    if (!r.screening.candidates.empty()) print_arrangement(pack::packed_order(order, r), given, options, r, io.out);
    print_stages(r, dir, io.out);
    io.out << "\nstatus: " << r.summary() << "\n";
    io.out << "\nrun folder: " << dir.string() << "\n";
    for (const std::string& f : files)
      if (f.find('/') == std::string::npos) io.out << "  " << f << "\n";
  });
}

}  // namespace robopack::cli
