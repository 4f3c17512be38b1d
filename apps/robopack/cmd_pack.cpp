#include "commands.hpp"
#include "planning.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/io/trajectory_json.hpp"
#include "robopack/motion/replan.hpp"
#include "robopack/sim/execute.hpp"
#include "robopack/sim/execute_io.hpp"
#include "robopack/sim/screen.hpp"
#include "robopack/sim/verify.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace robopack::cli {

namespace {

/// Run one stage as the subcommand a user would type, in-process. Its results go to `out`,
/// its diagnostics to the caller's stderr. Throws if the stage fails.
void run_stage(const std::string& name, const std::vector<std::string>& args, std::ostream& out,
               std::ostream& err) {
  Io io{out, err};
  const int code = run(args, io);
  if (code != 0) throw Error("pack: the " + name + " stage failed (exit code " + std::to_string(code) + ")");
}

/// First noise seed of the screening's executions with noise (--rating-noise-executions): far from
/// the seeds a study gives the execute stage (the order's seed, + 1000, + 2000).
constexpr std::uint64_t kRatingNoiseSeed = 1000001;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// The main job: plan the order, evaluate the plan, plan the robot's motions, check the plan
// in physics, execute it with the simulated robot, and write the run folder with a report.
void add_pack_command(CLI::App& app, Io& io) {
  struct Args {
    std::string order, output = "out";
    PlanningArgs planning;
    std::string cell;
    int replan_rounds = 3;
    int candidates = 3;
    int feedback_rounds = 8;
    bool no_motion = false, no_verify = false, no_execute = false, no_report = false;
    bool no_fresh_seeds = false;
    std::string rating_release_gaps;  // empty: ScreenOptions' default
    int rating_size_samples = sim::ScreenOptions{}.rating_size_samples;
    std::string rating_size_noise;  // empty: ScreenOptions' default
    std::string rating_margin;      // empty: ScreenOptions' default (off)
    std::string fallback_clearance;  // empty: 3/4 of the clearance; "none": no fallback
    bool no_brace_fallback = false;
    bool rating_execution = false;
    int rating_noise_executions = 0;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "pack", "The whole job on one order: plan, evaluate, robot motion, physics check, "
              "simulated execution and an HTML report, all in one run folder");
  cmd->add_option("ORDER", args->order, "Order file (JSON)")->required();
  cmd->add_option("-o,--output", args->output, "Run folder to write")->capture_default_str();
  cmd->add_option("--cell", args->cell, "Robot cell file (JSON); default: the bundled one");
  cmd->add_option("--replan-rounds", args->replan_rounds,
                  "Arrangement + motion rounds: an item whose motion fails is kept away from that place "
                  "and the order re-planned (robopack planner only)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI::Option* candidates_opt = cmd->add_option("--candidates", args->candidates,
                  "Plan this many candidates (seeds --seed, --seed + 1, ...), check each in physics (the "
                  "verify stage's simulation, no pictures) and keep the best: most items within tolerance "
                  "after the transport, then fewest packed but off target (an item the check says falls is better "
                  "left out), then fewest toppled, then the smallest "
                  "largest displacement, then "
                  "the paper objective; 1: plan once, no screening unless --feedback-rounds is given (the "
                  "default with --no-verify unless --candidates or --feedback-rounds is given)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  CLI::Option* feedback_opt = cmd->add_option("--feedback-rounds", args->feedback_rounds,
                  "After the candidates, plan this many more from the best so far with the physics check's "
                  "feedback: the items it found off target and what they stand on restricted to their stable "
                  "orientations (footprint's smaller side / height >= 0.4, else the most stable), same seed (the "
                  "next unused seed when that restricts nothing new); "
                  "kept if the physics check rates it better (also when it packs fewer items); rounds run only "
                  "while the best candidate has items off target (or at risk: --rating-margin); 0: none (and with "
                  "--candidates 1 unless given)")
      ->capture_default_str()
      ->check(CLI::Range(0, 16));
  cmd->add_flag("--no-fresh-seeds", args->no_fresh_seeds,
                "Stop the feedback rounds when the feedback restricts nothing new (the items off target and "
                "their neighbours already stand in stable orientations); by default such a round plans the "
                "same restrictions with the next unused seed");
  cmd->add_option("--rating-release-gaps", args->rating_release_gaps,
                  "Rate each candidate by the worst of the plain physics check and one more check per release "
                  "gap listed here (comma-separated lengths, in m or with a unit suffix mm, cm or m, e.g. "
                  "5mm,10mm, the default; 'none': the plain check alone): an item counts off target if any check "
                  "finds it so (the verify stage stays the plain check)");
  cmd->add_option("--rating-size-samples", args->rating_size_samples,
                  "Rate each candidate also by this many checks with the item sizes drawn as the execution's "
                  "noise draws them (sigma --rating-size-noise per dimension), the plan restacked on the drawn "
                  "sizes; 0: none, the default (docs/physics.md, 'Rating with the size noise')")
      ->capture_default_str()
      ->check(CLI::Range(0, 16));
  cmd->add_option("--rating-size-noise", args->rating_size_noise,
                  "Sigma of each item dimension in the size checks of --rating-size-samples (a length, m or with "
                  "a suffix mm, cm, m; default 1mm, the execution's --noise-size)");
  cmd->add_option("--rating-margin", args->rating_margin,
                  "An item within tolerance that moved more than this in a candidate's rating is at risk: of "
                  "candidates tied down to their toppled items the one with fewer at risk is kept, and the "
                  "feedback rounds run also while the best candidate has items at risk, feeding them back as "
                  "items off target (a length, m or with a suffix mm, cm, m; default 0: off)");
  CLI::Option* rating_execution_opt = cmd->add_flag("--rating-execution", args->rating_execution,
                "Execute the best candidates with the simulated robot in the screening, without noise as the "
                "execute stage does: an item the robot does not place counts off target in the candidate's "
                "rating, and a candidate the execution rates worse gives its place to another, which is then "
                "executed in turn (off by default: docs/physics.md, 'Executed candidates')");
  CLI::Option* noise_executions_opt = cmd->add_option("--rating-noise-executions", args->rating_noise_executions,
                  "With --rating-execution (implied), execute each of those candidates also this many times with "
                  "the execute stage's --noise (noise seeds 1000001, 1000002, ...; none a study uses), an item any "
                  "execution loses counting off target; 0: without noise only")
      ->capture_default_str()
      ->check(CLI::Range(0, 8));
  cmd->add_option("--fallback-clearance", args->fallback_clearance,
                  "robopack: when the candidates at --clearance leave items off target in the physics check "
                  "(or pack fewer items than one of them did), screen candidates planned with this clearance "
                  "per side too (seeds, then feedback rounds) and keep the best of all; a length (m, or with "
                  "a suffix mm, cm, m) or none (default: 3/4 of --clearance, 1.5mm at the default 2mm)");
  cmd->add_flag("--no-brace-fallback", args->no_brace_fallback,
                "robopack: do not screen braced candidates last (by default, when the candidates at --clearance "
                "and at the fallback clearance leave items off target, the same seeds and rounds are planned with "
                "--brace at --clearance and the best of all kept; not with --brace, which braces every candidate)");
  cmd->add_flag("--no-motion", args->no_motion, "Skip the robot motion (and so the execution)");
  cmd->add_flag("--no-verify", args->no_verify, "Skip the physics check");
  cmd->add_flag("--no-execute", args->no_execute, "Skip the execution with the simulated robot");
  cmd->add_flag("--no-report", args->no_report, "Skip the HTML report");
  add_planning_options(*cmd, args->planning);
  cmd->callback([args, &io, candidates_opt, feedback_opt, rating_execution_opt, noise_executions_opt] {
    namespace fs = std::filesystem;
    // Read and check everything before writing anything.
    std::optional<std::vector<double>> rating_release_gaps;  // unset: ScreenOptions' default
    if (args->rating_release_gaps == "none") {
      rating_release_gaps.emplace();
    } else if (!args->rating_release_gaps.empty()) {
      rating_release_gaps.emplace();
      std::stringstream list(args->rating_release_gaps);
      for (std::string gap; std::getline(list, gap, ',');)
        rating_release_gaps->push_back(parse_length(gap, "--rating-release-gaps"));
    }
    // The screening's execution option given ("" if none), for the checks below.
    const std::string execution_option = rating_execution_opt->count() > 0     ? "--rating-execution"
                                         : noise_executions_opt->count() > 0 ? "--rating-noise-executions"
                                                                             : "";
    if (args->no_motion && !execution_option.empty())
      throw Error(execution_option + ": executes the candidates' motions, and --no-motion plans none");
    std::optional<double> rating_size_noise;  // unset: ScreenOptions' default
    if (!args->rating_size_noise.empty())
      rating_size_noise = parse_length(args->rating_size_noise, "--rating-size-noise");
    std::optional<double> rating_margin;  // unset: ScreenOptions' default
    if (!args->rating_margin.empty()) rating_margin = parse_length(args->rating_margin, "--rating-margin");
    const Order order = io::read_order_file(args->order);
    const fs::path dir = args->output;
    const std::string plan_path = (dir / "plan.json").string();
    const std::string traj_path = (dir / "trajectories.json").string();
    const std::string verify_path = (dir / "verify.json").string();
    const std::string execute_path = (dir / "execute.json").string();
    const std::string report_path = (dir / "report.html").string();
    const bool motion = !args->no_motion;
    const bool execute = motion && !args->no_execute;
    const int stages = 1 + (motion ? 1 : 0) + (args->no_verify ? 0 : 1) + (execute ? 1 : 0) +
                       (args->no_report ? 0 : 1);
    int stage = 0;
    auto announce = [&](const std::string& what) {
      ++stage;
      if (args->planning.quiet) return;
      io.err << "[" << stage << "/" << stages << "] " << what << "\n" << std::flush;
    };
    std::vector<std::string> cell_args;
    if (!args->cell.empty()) cell_args = {"--cell", args->cell};
    // The planning options that shape what the robot meets, recorded in the run folder: the
    // clearance per side the arrangement keeps (robopack only; the shared --clearance option).
    nlohmann::json run_options = {{"order", args->order},
                                  {"planner", args->planning.planner},
                                  {"seed", args->planning.seed},
                                  {"cell", args->cell.empty() ? io::default_cell_path().string() : args->cell},
                                  {"replan_rounds", args->replan_rounds},
                                  {"max_suction_load", max_suction_load(args->planning)}};
    // The cup the arrangement leaves a face for: the cell's tool cup unless --cup-diameter says
    // otherwise (then the motion planner and the executor use that cup too); 0: no cup filter.
    const fs::path cell_path = args->cell.empty() ? io::default_cell_path() : fs::path(args->cell);
    std::optional<motion::RobotCell> robot_cell;
    if (motion || args->planning.planner == "robopack")
      robot_cell = motion::load_robot_cell(io::read_cell_file(cell_path));
    const double tool_cup = robot_cell ? motion::tool_cup_diameter(robot_cell->model) : kDefaultCupDiameter;
    const double cup = cup_diameter(args->planning, tool_cup);
    const bool cup_given = args->planning.cup_diameter_mm > 0;
    // The planner variants the screening may try in turn (robopack only): [0] --clearance,
    // then the fallback clearance, then braced at --clearance (the brace fallback).
    struct Variant {
      double clearance = 0;
      bool brace = false;
      bool fallback_clearance = false;  // the fallback clearance's variant
    };
    std::vector<Variant> variants;
    std::string cup_text;
    if (args->planning.planner == "robopack") {
      PlanningArgs resolved = args->planning;
      resolved.quiet = true;
      const double clearance = robopack_options(resolved, io.err).clearance;
      variants.push_back(Variant{clearance, args->planning.brace, false});
      std::optional<double> fallback;
      if (args->fallback_clearance.empty()) {
        if (clearance > 0) fallback = 0.75 * clearance;
      } else if (args->fallback_clearance != "none") {
        fallback = parse_clearance(args->fallback_clearance, "--fallback-clearance");
        if (*fallback == clearance)
          throw Error("--fallback-clearance: '" + args->fallback_clearance +
                      "' is the clearance itself; give another length, or none");
      }
      if (fallback) variants.push_back(Variant{*fallback, args->planning.brace, true});
      run_options["fallback_clearance_m"] = fallback ? nlohmann::json(*fallback) : nlohmann::json(nullptr);
      const bool brace_fallback = !args->no_brace_fallback && !args->planning.brace;
      if (brace_fallback) variants.push_back(Variant{clearance, true, false});
      run_options["brace_fallback"] = brace_fallback;
      std::ostringstream c;
      if (cup > 0)
        c << ", faces for a " << 1000.0 * cup << " mm cup (" << (cup_given ? "--cup-diameter" : "the cell's tool") << ")";
      else
        c << ", no cup filter";
      cup_text = c.str();
      run_options["cup_diameter_m"] = cup > 0 ? nlohmann::json(cup) : nlohmann::json(nullptr);
    } else {
      if (!args->fallback_clearance.empty())
        throw Error("--fallback-clearance: applies to --planner robopack only");
      if (args->no_brace_fallback) throw Error("--no-brace-fallback: applies to --planner robopack only");
      run_options["fallback_clearance_m"] = nullptr;
      run_options["brace_fallback"] = false;
      run_options["clearance_m"] = nullptr;  // the PSO planners keep none
      run_options["cup_diameter_m"] = nullptr;  // nor filter orientations for the cup
    }

    // 1. Arrange, and plan the robot's motions: with robopack's planner, in rounds that keep
    // an item away from where its motion failed (motion::plan_with_robot). With --candidates
    // K > 1, K times with seeds seed .. seed + K - 1, each candidate checked in physics.
    // The screening is a physics check: --no-verify turns it off too, unless --candidates or
    // --feedback-rounds is given explicitly.
    const bool screen_given = candidates_opt->count() > 0 || feedback_opt->count() > 0;
    sim::ScreenOptions screen;
    screen.variants = std::max<int>(1, static_cast<int>(variants.size()));
    screen.first_seed = args->planning.seed;
    screen.seeds = args->candidates;
    screen.feedback_rounds = args->feedback_rounds;
    screen.fresh_seeds = !args->no_fresh_seeds;
    if (rating_release_gaps) screen.rating_release_gaps = *rating_release_gaps;
    screen.rating_size_samples = args->rating_size_samples;
    if (rating_size_noise) screen.rating_size_noise = *rating_size_noise;
    if (rating_margin) screen.rating_margin = *rating_margin;
    // --candidates 1 alone plans once (no feedback unless --feedback-rounds is given too).
    if (screen.seeds == 1 && feedback_opt->count() == 0) screen.feedback_rounds = 0;
    const bool screening = !(args->no_verify && !screen_given) && (screen.seeds > 1 || screen.feedback_rounds > 0);
    if (!screening && !execution_option.empty())
      throw Error(execution_option +
                  ": executes the screening's candidates, and this run screens none (--candidates 1 without "
                  "--feedback-rounds, or --no-verify without --candidates)");
    std::optional<motion::ReachabilityMap> reach;
    if (motion) {
      const fs::path cache = fs::temp_directory_path() / "robopack-reachability.bin";
      reach = motion::ReachabilityMap::load_or_compute(
          *robot_cell, motion::default_reachability_grid(robot_cell->cell, order.container.size), cache);
    }
    // robopack's planner plans the order with the cup filter applied, so that the feedback's
    // stable orientations are chosen among those the cup can hold.
    std::optional<arrange::CupFilter> cup_filtered;
    if (args->planning.planner == "robopack") cup_filtered = cup_filter(order, args->planning, tool_cup);
    const Order& base = cup_filtered ? cup_filtered->order : order;
    // Plan `o` (base with some orientation sets restricted) with `seed`. `tag` empty: one
    // plan, announced as the first stage; else one of several candidates of that stage,
    // announced on one progress line of its own.
    std::string tag;
    const auto plan_candidate = [&](const Order& o, std::uint64_t seed, int variant) {
      const auto say = [&](const std::string& what) {
        if (tag.empty()) announce(what);
        else if (!args->planning.quiet) io.err << "  " << tag << ": " << what << "\n" << std::flush;
      };
      sim::PlannedCandidate c;
      PlanningArgs pa = args->planning;
      pa.seed = seed;
      // robopack's options for this candidate: the variant's clearance (validated above) and
      // bracing.
      const auto robopack_for = [&] {
        const Variant& v = variants[static_cast<std::size_t>(variant)];
        pa.brace = v.brace;
        arrange::PlannerOptions po = robopack_options(pa, io.err);
        po.clearance = v.clearance;
        return po;
      };
      motion::MotionOptions mo;
      mo.seed = seed;
      if (cup_given) mo.suction.cup_diameter = cup;
      mo.suction.max_load = max_suction_load(pa);
      if (pa.planner == "robopack" && !motion) {
        say("planning the arrangement (robopack)");
        c.plan = arrange::plan_robopack(o, robopack_for());
      } else if (!motion) {
        say("planning the arrangement (" + pa.planner + ")");
        c.plan = run_planner(o, pa, io.err, tool_cup);
      } else if (pa.planner == "robopack") {
        say("planning the arrangement and the robot's motions (robopack, up to " +
            std::to_string(args->replan_rounds) + " rounds)");
        const arrange::PlannerOptions po = robopack_for();
        motion::ReplanOptions ro;
        ro.max_rounds = args->replan_rounds;
        const auto show_round = [&](const motion::ReplanRound& r) {
          if (pa.quiet) return;
          io.err << "  round " << r.round << ": " << r.packed << " packed, " << r.succeeded << " of " << r.attempted
                 << " motions valid, out-of-reach placements rejected: " << r.filtered;
          if (r.side_filtered > 0) io.err << ", side grasps out of reach: " << r.side_filtered;
          io.err << " (arrangement "
                 << std::fixed << std::setprecision(2) << r.arrange_time_s << " s, motions " << r.motion_time_s
                 << " s)\n"
                 << std::defaultfloat;
          if (!r.left_out.empty()) {
            io.err << "    left unpacked, their motion failed in the best round:";
            for (const int i : r.left_out) io.err << " " << order.items[static_cast<std::size_t>(i)].id;
            io.err << "\n";
          }
          for (const motion::Veto& v : r.new_vetoes) {
            io.err << "    " << order.items[static_cast<std::size_t>(v.item)].id << ": " << v.reason
                   << "; kept away from there in the next round\n";
          }
          io.err << std::flush;
        };
        motion::RobotPlan rp = motion::plan_with_robot(o, po, *robot_cell, mo, &*reach, ro, show_round);
        c.plan = std::move(rp.plan);
        c.motions = std::move(rp.motion);
        std::ostringstream line;
        line << "re-planning: " << rp.rounds.size() << " round" << (rp.rounds.size() == 1 ? "" : "s") << ", kept round "
             << rp.chosen_round << ", " << rp.vetoes.size() << " placements vetoed\n";
        c.note = line.str();
      } else {
        say("planning the arrangement (" + pa.planner + ") and the robot's motions");
        c.plan = run_planner(o, pa, io.err, tool_cup);
        c.motions = motion::plan_motions(*robot_cell, order, c.plan, mo, &*reach);
      }
      if (cup_filtered) arrange::explain_cup_exclusions(*cup_filtered, c.plan);
      return c;
    };
    const auto item_ids = [&](const std::vector<int>& items) {
      std::string s;
      for (int i : items) s += (s.empty() ? "" : ", ") + order.items[static_cast<std::size_t>(i)].id;
      return s;
    };
    // A clearance [m] as pack prints it, e.g. "1.5 mm".
    const auto mm = [](double metres) {
      std::ostringstream t;
      t << 1000.0 * metres << " mm";
      return t.str();
    };
    // What a candidate's variant changes, e.g. ", fallback clearance 1.5 mm" ("" for the first).
    const auto variant_text = [&](int variant) -> std::string {
      if (variant <= 0) return "";
      const Variant& v = variants[static_cast<std::size_t>(variant)];
      if (v.fallback_clearance) return ", fallback clearance " + mm(v.clearance);
      return ", braced (the brace fallback)";
    };
    const auto candidate_name = [&](const sim::ScreenedCandidate& c, int index) {
      std::string name = "candidate " + std::to_string(index + 1);
      const std::string fallback = variant_text(c.variant);
      if (c.feedback_round == 0 && c.variant == 0)
        name += " of " + std::to_string(screen.seeds) + " (seed " + std::to_string(c.seed) + ")";
      else if (c.feedback_round == 0)
        name += " (seed " + std::to_string(c.seed) + fallback + ")";
      else
        name += " (feedback " + std::to_string(c.feedback_round) + " from candidate " + std::to_string(c.parent + 1) +
                ", seed " + std::to_string(c.seed) + fallback +
                (c.restricted.empty() ? std::string(", nothing restricted")
                                      : ", stable orientations for " + item_ids(c.restricted)) +
                ")";
      return name;
    };
    // The fallbacks the screening may try, as the first progress line says.
    const auto fallback_plan_text = [&]() -> std::string {
      std::string t;
      for (std::size_t v = 1; v < variants.size(); ++v)
        t += (t.empty() ? "" : ", then ") +
             (variants[v].fallback_clearance ? "at a fallback clearance of " + mm(variants[v].clearance)
                                             : std::string("braced"));
      return t.empty() ? t : ", the same " + t + " if items stay off target";
    };
    // The screening executes its best candidates with the simulated robot (sim::CandidateExecutor):
    // the execute stage's simulation (its defaults, the cell and cup given here), without noise and
    // with --rating-noise-executions noise seeds (--no-execute skips the execute stage only, as
    // --no-verify leaves the screening's checks when --candidates is given). The checks above
    // refused either option without a screening or without motions.
    const bool rate_by_execution = args->rating_execution || args->rating_noise_executions > 0;
    std::optional<sim::ExecutionCell> execution_cell;
    if (rate_by_execution)
      execution_cell = sim::read_execution_cell(args->cell.empty() ? sim::default_execution_cell_path() : cell_path);
    std::vector<std::uint64_t> rating_noise_seeds;
    for (int k = 0; k < args->rating_noise_executions; ++k)
      rating_noise_seeds.push_back(kRatingNoiseSeed + static_cast<std::uint64_t>(k));
    sim::CandidateExecutor executor;
    if (rate_by_execution)
      executor = [&](const Order& o, const sim::PlannedCandidate& c) {
        std::vector<sim::VerifyResult> runs;
        if (!c.motions) return runs;
        const std::vector<sim::ItemTrajectory> trajectories =
            sim::parse_trajectories(io::motion_to_json(o, *robot_cell, *c.motions).dump(), o, "candidate motions");
        sim::ExecuteOptions eo;
        if (cup_given) eo.suction.cup_diameter = cup;
        runs.push_back(sim::execution_check(sim::execute(o, c.plan, *execution_cell, trajectories, eo), eo.physics));
        for (const std::uint64_t seed : rating_noise_seeds) {
          eo.noise.enabled = true;
          eo.noise.seed = seed;
          runs.push_back(sim::execution_check(sim::execute(o, c.plan, *execution_cell, trajectories, eo), eo.physics));
        }
        return runs;
      };
    sim::ScreenResult screened;
    if (!screening) {
      sim::ScreenedCandidate c;
      c.seed = args->planning.seed;
      c.planned = plan_candidate(base, c.seed, 0);
      const arrange::Metrics m = arrange::evaluate(order, c.planned.plan);
      c.items_packed = m.items_packed;
      c.objective = m.paper.f;
      screened.candidates.push_back(std::move(c));
    } else {
      announce("planning " + std::to_string(screen.seeds) + " candidate" + (screen.seeds == 1 ? "" : "s") + " (seeds " +
               std::to_string(screen.first_seed) + " to " +
               std::to_string(screen.first_seed + static_cast<std::uint64_t>(screen.seeds - 1)) + ") and up to " +
               std::to_string(screen.feedback_rounds) + " with the physics feedback" +
               fallback_plan_text() +
               ", checking each in physics (MuJoCo)");
      sim::ScreenProgress progress;
      progress.started = [&](const sim::ScreenedCandidate& c, int index) { tag = candidate_name(c, index); };
      progress.checked = [&](const sim::ScreenedCandidate& c, int index) {
        if (args->planning.quiet) return;
        io.err << "  " << candidate_name(c, index) << ": " << c.items_packed << " packed, "
               << (c.planned.motions ? std::to_string(c.planned.motions->succeeded) + " motions valid, " : std::string())
               << (c.items_without_motion > 0
                       ? std::to_string(c.items_without_motion) + " without a motion left out of the check, "
                       : std::string())
               << "physics check " << c.items_within_tolerance << " of " << c.items_checked << " within tolerance, "
               << c.toppled_items << " toppled, largest displacement " << std::fixed << std::setprecision(1)
               << 1000.0 * c.max_displacement << " mm (plan " << std::setprecision(2) << c.plan_wall_time_s
               << " s, check " << c.verify_wall_time_s << " s)\n"
               << std::defaultfloat << std::flush;
      };
      progress.executed = [&](const sim::ScreenedCandidate& c, int index) {
        if (args->planning.quiet) return;
        if (c.executions_within_tolerance.empty()) return;  // no motions to execute
        io.err << "  " << candidate_name(c, index) << ": executed with the robot, "
               << c.executions_within_tolerance.front() << " of " << c.items_checked << " placed ok without noise";
        if (c.executions_within_tolerance.size() > 1) {
          io.err << ", with noise seeds " << rating_noise_seeds.front() << " to " << rating_noise_seeds.back() << ":";
          for (std::size_t k = 1; k < c.executions_within_tolerance.size(); ++k)
            io.err << (k > 1 ? "," : "") << " " << c.executions_within_tolerance[k];
        }
        io.err << "; rating now " << c.items_within_tolerance << " of " << c.items_checked << " within tolerance ("
               << std::fixed << std::setprecision(2) << c.execution_wall_time_s << " s)\n"
               << std::defaultfloat << std::flush;
      };
      screened = sim::screen_candidates(base, plan_candidate, screen, progress, executor);
    }
    const std::size_t chosen = screened.chosen;
    sim::ScreenedCandidate& best = screened.candidates[chosen];
    Plan plan = std::move(best.planned.plan);
    std::optional<motion::MotionResult> motions = std::move(best.planned.motions);
    motion::MotionOptions motion_options;  // the chosen candidate's, for the dense re-validation
    motion_options.seed = best.seed;
    if (cup_given) motion_options.suction.cup_diameter = cup;
    motion_options.suction.max_load = max_suction_load(args->planning);
    io.out << best.planned.note;
    const int n_candidates = static_cast<int>(screened.candidates.size());
    if (screening) {
      int with_feedback = 0;
      std::vector<int> per_variant(variants.size() + 1, 0);
      for (const sim::ScreenedCandidate& c : screened.candidates) {
        with_feedback += c.feedback_round > 0 ? 1 : 0;
        ++per_variant[static_cast<std::size_t>(c.variant)];
      }
      io.out << "candidates: " << n_candidates << " (seeds " << screen.first_seed << " to "
             << screen.first_seed + static_cast<std::uint64_t>(screen.seeds - 1) << ", " << with_feedback
             << " with feedback";
      for (std::size_t v = 1; v < variants.size(); ++v)
        if (per_variant[v] > 0)
          io.out << ", " << per_variant[v] << " of them "
                 << (variants[v].fallback_clearance ? "at the fallback clearance " + mm(variants[v].clearance)
                                                    : std::string("braced"));
      io.out << "), kept " << candidate_name(best, static_cast<int>(chosen))
             << ": " << best.items_within_tolerance << " of " << best.items_checked
             << (best.executed ? " within tolerance in the physics checks and the robot's executions, "
                               : " within tolerance in the physics check, ")
             << std::fixed << std::setprecision(1)
             << 1000.0 * best.max_displacement << " mm largest displacement\n"
             << std::defaultfloat;
    }
    // The kept plan's clearance (the fallback's when a fallback candidate was kept).
    std::string clearance_text = cup_text;
    if (!variants.empty()) {
      const Variant& kept = variants[static_cast<std::size_t>(best.variant)];
      run_options["clearance_m"] = kept.clearance;
      run_options["braced"] = kept.brace;
      clearance_text = ", clearance " + mm(kept.clearance) + " per side" +
                       (kept.fallback_clearance ? " (the fallback)" : "") +
                       (kept.brace ? (best.variant > 0 ? ", braced (the brace fallback)" : ", braced") : "") + cup_text;
    } else {
      run_options["braced"] = false;
    }
    if (!screening) {  // no screening, no fallback
      run_options["fallback_clearance_m"] = nullptr;
      run_options["brace_fallback"] = false;
    }
    run_options["candidates"] = screening ? screen.seeds : 1;
    run_options["feedback_rounds"] = screening ? screen.feedback_rounds : 0;
    run_options["fresh_seeds"] = screening && screen.fresh_seeds;
    run_options["rating_release_gaps_m"] = screening ? screen.rating_release_gaps : std::vector<double>{};
    run_options["rating_size_samples"] = screening ? screen.rating_size_samples : 0;
    run_options["rating_size_noise_m"] = screening ? screen.rating_size_noise : 0.0;
    run_options["rating_margin_m"] = screening ? screen.rating_margin : 0.0;
    run_options["rating_execution"] = rate_by_execution;
    run_options["rating_noise_seeds"] = rating_noise_seeds;
    run_options["chosen_seed"] = best.seed;
    run_options["chosen_candidate"] = chosen;
    nlohmann::json cand_json = nlohmann::json::array();
    for (std::size_t k = 0; k < screened.candidates.size(); ++k) {
      const sim::ScreenedCandidate& c = screened.candidates[k];
      nlohmann::json j = {{"seed", c.seed}, {"chosen", k == chosen}, {"items_packed", c.items_packed},
                          {"objective_F", c.objective}, {"feedback_round", c.feedback_round}};
      j["clearance_m"] = variants.empty() ? nlohmann::json(nullptr)
                                          : nlohmann::json(variants[static_cast<std::size_t>(c.variant)].clearance);
      j["braced"] = !variants.empty() && variants[static_cast<std::size_t>(c.variant)].brace;
      j["motions_valid"] = c.planned.motions ? nlohmann::json(c.planned.motions->succeeded) : nlohmann::json(nullptr);
      if (screening) {
        j["parent"] = c.parent >= 0 ? nlohmann::json(c.parent) : nlohmann::json(nullptr);
        nlohmann::json ids = nlohmann::json::array();
        for (int i : c.restricted) ids.push_back(order.items[static_cast<std::size_t>(i)].id);
        j["stable_orientation_items"] = std::move(ids);
        nlohmann::json failed = nlohmann::json::array();
        for (int i : c.failed) failed.push_back(order.items[static_cast<std::size_t>(i)].id);
        j["items_off_target"] = std::move(failed);
        j["items_without_motion"] = c.items_without_motion;
        j["items_checked"] = c.items_checked;
        j["items_within_tolerance"] = c.items_within_tolerance;
        j["toppled_items"] = c.toppled_items;
        j["max_displacement_m"] = c.max_displacement;
        j["items_at_risk"] = c.at_risk.size();
        j["plan_wall_time_s"] = c.plan_wall_time_s;
        j["verify_wall_time_s"] = c.verify_wall_time_s;
        j["executed"] = c.executed;
        j["executions_within_tolerance"] = c.executions_within_tolerance;
        j["execution_wall_time_s"] = c.execution_wall_time_s;
      }
      cand_json.push_back(std::move(j));
    }
    run_options["candidate_plans"] = std::move(cand_json);
    const arrange::Metrics metrics = arrange::evaluate(order, plan);
    io::write_text_file(plan_path, io::plan_to_json(order, plan, &metrics).dump(2) + "\n");
    io::write_text_file(dir / "metrics.json", io::metrics_to_json(order, metrics).dump(2) + "\n");
    io::write_text_file(dir / "pack.json", run_options.dump(2) + "\n");
    io.out << "order: " << (order.name.empty() ? args->order : order.name) << " ("
           << order.items.size() << " items)\n"
           << "planner: " << plan.summary.planner << ", seed " << plan.summary.seed << ", "
           << plan.summary.time_s << " s"
           << clearance_text << "\n\n"
           << io::metrics_table(order, metrics) << "\n";

    // 2. The robot's motions, written and checked independently (dense re-validation).
    if (motion) {
      announce("checking the robot's motions (dense re-validation)");
      io::write_text_file(traj_path, io::motion_to_json(order, *robot_cell, *motions).dump(1) + "\n");
      io.out << "motion: " << motions->succeeded << " of " << motions->attempted
             << " packed items with valid motions in " << motions->time_s << " s; wrote " << traj_path << "\n";
      for (const motion::ItemMotion& m : motions->items) {
        if (m.status != motion::MotionStatus::Success && m.status != motion::MotionStatus::NotPacked) {
          io.out << "  " << m.item_id << ": " << motion::to_string(m.status) << ": " << m.message << "\n";
        }
      }
      const std::string problems = motion::validate_motions(*robot_cell, order, plan, *motions, motion_options);
      io.out << "motion check: "
             << (problems.empty() ? "every trajectory is collision-free and within limits" : problems) << "\n";
      if (!problems.empty()) throw Error("pack: motion validation failed: " + problems);
    }

    // 3. Physics check of the arrangement.
    if (!args->no_verify) {
      announce("checking the arrangement in physics (MuJoCo)");
      const auto t0 = std::chrono::steady_clock::now();
      std::ostringstream json;
      std::vector<std::string> a = {"verify", args->order, plan_path, "--json", "--render",
                                    (dir / "pictures").string()};
      if (args->planning.quiet) a.push_back("--quiet");
      run_stage("verify", a, json, io.err);
      io::write_text_file(verify_path, json.str());
      const auto v = nlohmann::json::parse(json.str());
      io.out << "physics check: " << v.value("items_within_tolerance", 0) << " of "
             << v.value("items_checked", 0) << " items within tolerance after settling and transport"
             << (v.value("stable", false) ? " (stable)" : " (NOT stable)") << ", "
             << seconds_since(t0) << " s\n";
    }

    // 4. Execution with the simulated robot.
    if (execute) {
      announce("executing the plan with the simulated robot (MuJoCo)");
      const auto t0 = std::chrono::steady_clock::now();
      std::ostringstream json;
      std::vector<std::string> a = {"execute", args->order, plan_path, traj_path, "--json"};
      a.insert(a.end(), cell_args.begin(), cell_args.end());
      if (cup_given) a.insert(a.end(), {"--cup-diameter", std::to_string(args->planning.cup_diameter_mm)});
      if (args->planning.quiet) a.push_back("--quiet");
      run_stage("execute", a, json, io.err);
      io::write_text_file(execute_path, json.str());
      const auto e = nlohmann::json::parse(json.str());
      io.out << "execution: " << e.value("items_placed_ok", 0) << " of " << e.value("items_total", 0)
             << " items placed within tolerance, " << e.value("collisions", 0) << " collisions, "
             << e.value("dropped", 0) << " dropped, " << seconds_since(t0) << " s\n";
    }

    // 5. Report.
    if (!args->no_report) {
      announce("writing the HTML report");
      std::vector<std::string> a = {"report", args->order, plan_path, "-o", report_path};
      if (motion) {
        a.insert(a.end(), {"--trajectories", traj_path});
        a.insert(a.end(), cell_args.begin(), cell_args.end());
      }
      if (!args->no_verify) a.insert(a.end(), {"--verify", verify_path});
      std::ostringstream ignored;
      run_stage("report", a, ignored, io.err);
    }
    io.out << "\nrun folder: " << dir.string() << "\n";
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file()) io.out << "  " << entry.path().filename().string() << "\n";
  });
}

}  // namespace robopack::cli
