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

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// One planned candidate of `pack --candidates`: its plan, its motions and how the physics
/// check rated it.
struct Candidate {
  std::uint64_t seed = 0;
  Plan plan;
  std::optional<motion::MotionResult> motions;
  std::string replan_line;  // "re-planning: ..." (robopack with motion only)
  int packed = 0, within = 0, checked = 0, toppled = 0;
  int motions_valid = -1;  // -1: no motions planned
  double max_displacement = 0, objective = 0, verify_s = 0;
  bool screened = false;
};

/// Whether candidate `a` is better than `b`: more items within tolerance after the transport,
/// then fewer toppled, then the smaller largest displacement (the margin to the tolerance),
/// then the larger paper objective F.
bool better(const Candidate& a, const Candidate& b) {
  if (a.within != b.within) return a.within > b.within;
  if (a.toppled != b.toppled) return a.toppled < b.toppled;
  if (a.max_displacement != b.max_displacement) return a.max_displacement < b.max_displacement;
  return a.objective > b.objective;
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
    bool no_motion = false, no_verify = false, no_execute = false, no_report = false;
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
                  "after the transport, then fewest toppled, then the smallest largest displacement, then "
                  "the paper objective; 1: plan once, no screening (the default with --no-verify unless "
                  "--candidates is given)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->add_flag("--no-motion", args->no_motion, "Skip the robot motion (and so the execution)");
  cmd->add_flag("--no-verify", args->no_verify, "Skip the physics check");
  cmd->add_flag("--no-execute", args->no_execute, "Skip the execution with the simulated robot");
  cmd->add_flag("--no-report", args->no_report, "Skip the HTML report");
  add_planning_options(*cmd, args->planning);
  cmd->callback([args, &io, candidates_opt] {
    namespace fs = std::filesystem;
    // Read and check everything before writing anything.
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
                                  {"replan_rounds", args->replan_rounds}};
    // The cup the arrangement leaves a face for: the cell's tool cup unless --cup-diameter says
    // otherwise (then the motion planner and the executor use that cup too); 0: no cup filter.
    const fs::path cell_path = args->cell.empty() ? io::default_cell_path() : fs::path(args->cell);
    std::optional<motion::RobotCell> robot_cell;
    if (motion || args->planning.planner == "robopack")
      robot_cell = motion::load_robot_cell(io::read_cell_file(cell_path));
    const double tool_cup = robot_cell ? motion::tool_cup_diameter(robot_cell->model) : kDefaultCupDiameter;
    const double cup = cup_diameter(args->planning, tool_cup);
    const bool cup_given = args->planning.cup_diameter_mm > 0;
    std::string clearance_text;
    if (args->planning.planner == "robopack") {
      PlanningArgs resolved = args->planning;
      resolved.quiet = true;
      const double clearance = robopack_options(resolved, io.err).clearance;
      run_options["clearance_m"] = clearance;
      std::ostringstream c;
      c << ", clearance " << 1000.0 * clearance << " mm per side";
      if (cup > 0)
        c << ", faces for a " << 1000.0 * cup << " mm cup (" << (cup_given ? "--cup-diameter" : "the cell's tool") << ")";
      else
        c << ", no cup filter";
      clearance_text = c.str();
      run_options["cup_diameter_m"] = cup > 0 ? nlohmann::json(cup) : nlohmann::json(nullptr);
    } else {
      run_options["clearance_m"] = nullptr;  // the PSO planners keep none
      run_options["cup_diameter_m"] = nullptr;  // nor filter orientations for the cup
    }

    // 1. Arrange, and plan the robot's motions: with robopack's planner, in rounds that keep
    // an item away from where its motion failed (motion::plan_with_robot). With --candidates
    // K > 1, K times with seeds seed .. seed + K - 1, each candidate checked in physics.
    std::optional<motion::ReachabilityMap> reach;
    if (motion) {
      const fs::path cache = fs::temp_directory_path() / "robopack-reachability.bin";
      reach = motion::ReachabilityMap::load_or_compute(
          *robot_cell, motion::default_reachability_grid(robot_cell->cell, order.container.size), cache);
    }
    // The screening is a physics check: --no-verify turns it off too, unless --candidates is
    // given explicitly.
    const int n_candidates = args->no_verify && candidates_opt->count() == 0 ? 1 : args->candidates;
    // `tag` empty: one plan, announced as the first stage; else one of several candidates of
    // that stage, announced on one progress line of its own.
    const auto plan_candidate = [&](std::uint64_t seed, const std::string& tag) {
      const auto say = [&](const std::string& what) {
        if (tag.empty()) announce(what);
        else if (!args->planning.quiet) io.err << "  " << tag << ": " << what << "\n" << std::flush;
      };
      Candidate c;
      c.seed = seed;
      PlanningArgs pa = args->planning;
      pa.seed = seed;
      motion::MotionOptions mo;
      mo.seed = seed;
      if (cup_given) mo.suction.cup_diameter = cup;
      if (!motion) {
        say("planning the arrangement (" + pa.planner + ")");
        c.plan = run_planner(order, pa, io.err, tool_cup);
      } else if (pa.planner == "robopack") {
        say("planning the arrangement and the robot's motions (robopack, up to " +
            std::to_string(args->replan_rounds) + " rounds)");
        const arrange::PlannerOptions po = robopack_options(pa, io.err);
        motion::ReplanOptions ro;
        ro.max_rounds = args->replan_rounds;
        const auto show_round = [&](const motion::ReplanRound& r) {
          if (pa.quiet) return;
          io.err << "  round " << r.round << ": " << r.packed << " packed, " << r.succeeded << " of " << r.attempted
                 << " motions valid, out-of-reach placements rejected: " << r.filtered << " (arrangement "
                 << std::fixed << std::setprecision(2) << r.arrange_time_s << " s, motions " << r.motion_time_s
                 << " s)\n"
                 << std::defaultfloat;
          for (const motion::Veto& v : r.new_vetoes) {
            io.err << "    " << order.items[static_cast<std::size_t>(v.item)].id << ": " << v.reason
                   << "; kept away from there in the next round\n";
          }
          io.err << std::flush;
        };
        const arrange::CupFilter cup_filtered = cup_filter(order, pa, tool_cup);
        motion::RobotPlan rp = motion::plan_with_robot(cup_filtered.order, po, *robot_cell, mo, &*reach, ro, show_round);
        arrange::explain_cup_exclusions(cup_filtered, rp.plan);
        c.plan = std::move(rp.plan);
        c.motions = std::move(rp.motion);
        std::ostringstream line;
        line << "re-planning: " << rp.rounds.size() << " round" << (rp.rounds.size() == 1 ? "" : "s") << ", kept round "
             << rp.chosen_round << ", " << rp.vetoes.size() << " placements vetoed\n";
        c.replan_line = line.str();
      } else {
        say("planning the arrangement (" + pa.planner + ") and the robot's motions");
        c.plan = run_planner(order, pa, io.err, tool_cup);
        c.motions = motion::plan_motions(*robot_cell, order, c.plan, mo, &*reach);
      }
      const arrange::Metrics m = arrange::evaluate(order, c.plan);
      c.packed = m.items_packed;
      c.objective = m.paper.f;
      if (c.motions) c.motions_valid = c.motions->succeeded;
      return c;
    };
    std::vector<Candidate> candidates;
    std::size_t chosen = 0;
    if (n_candidates == 1) {
      candidates.push_back(plan_candidate(args->planning.seed, ""));
    } else {
      announce("planning " + std::to_string(n_candidates) + " candidates (seeds " + std::to_string(args->planning.seed) +
               " to " + std::to_string(args->planning.seed + static_cast<std::uint64_t>(n_candidates - 1)) +
               ") and checking each in physics (MuJoCo)");
      for (int k = 0; k < n_candidates; ++k) {
        const std::uint64_t seed = args->planning.seed + static_cast<std::uint64_t>(k);
        Candidate c = plan_candidate(seed, "candidate " + std::to_string(k + 1) + " of " + std::to_string(n_candidates) +
                                               " (seed " + std::to_string(seed) + ")");
        const auto t0 = std::chrono::steady_clock::now();
        const sim::VerifyResult r = sim::verify(order, c.plan, sim::VerifyOptions{});
        c.verify_s = seconds_since(t0);
        c.screened = true;
        c.within = r.items_within_tolerance;
        c.checked = r.items_checked;
        c.toppled = r.toppled_items;
        c.max_displacement = r.max_displacement;
        if (!args->planning.quiet)
          io.err << "  candidate " << k + 1 << " of " << n_candidates << " (seed " << seed << "): " << c.packed
                 << " packed, " << (c.motions ? std::to_string(c.motions_valid) + " motions valid, " : std::string())
                 << "physics check " << c.within << " of " << c.checked << " within tolerance, " << c.toppled
                 << " toppled, largest displacement " << std::fixed << std::setprecision(1)
                 << 1000.0 * c.max_displacement << " mm (" << std::setprecision(2) << c.verify_s << " s)\n"
                 << std::defaultfloat << std::flush;
        candidates.push_back(std::move(c));
        if (better(candidates.back(), candidates[chosen])) chosen = candidates.size() - 1;
      }
    }
    Candidate& best = candidates[chosen];
    Plan plan = std::move(best.plan);
    std::optional<motion::MotionResult> motions = std::move(best.motions);
    motion::MotionOptions motion_options;  // the chosen candidate's, for the dense re-validation
    motion_options.seed = best.seed;
    if (cup_given) motion_options.suction.cup_diameter = cup;
    io.out << best.replan_line;
    if (n_candidates > 1)
      io.out << "candidates: " << n_candidates << " (seeds " << args->planning.seed << " to "
             << args->planning.seed + static_cast<std::uint64_t>(n_candidates - 1) << "), kept seed " << best.seed
             << ": " << best.within << " of " << best.checked << " within tolerance in the physics check, "
             << std::fixed << std::setprecision(1) << 1000.0 * best.max_displacement << " mm largest displacement\n"
             << std::defaultfloat;
    run_options["candidates"] = n_candidates;
    run_options["chosen_seed"] = best.seed;
    nlohmann::json cand_json = nlohmann::json::array();
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const Candidate& c = candidates[k];
      nlohmann::json j = {{"seed", c.seed}, {"chosen", k == chosen}, {"items_packed", c.packed},
                          {"objective_F", c.objective}};
      j["motions_valid"] = c.motions_valid >= 0 ? nlohmann::json(c.motions_valid) : nlohmann::json(nullptr);
      if (c.screened) {
        j["items_checked"] = c.checked;
        j["items_within_tolerance"] = c.within;
        j["toppled_items"] = c.toppled;
        j["max_displacement_m"] = c.max_displacement;
        j["verify_wall_time_s"] = c.verify_s;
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
