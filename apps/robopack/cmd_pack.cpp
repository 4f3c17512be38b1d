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

}  // namespace

// The main job: plan the order, evaluate the plan, plan the robot's motions, check the plan
// in physics, execute it with the simulated robot, and write the run folder with a report.
void add_pack_command(CLI::App& app, Io& io) {
  struct Args {
    std::string order, output = "out";
    PlanningArgs planning;
    std::string cell;
    int replan_rounds = 3;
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
  cmd->add_flag("--no-motion", args->no_motion, "Skip the robot motion (and so the execution)");
  cmd->add_flag("--no-verify", args->no_verify, "Skip the physics check");
  cmd->add_flag("--no-execute", args->no_execute, "Skip the execution with the simulated robot");
  cmd->add_flag("--no-report", args->no_report, "Skip the HTML report");
  add_planning_options(*cmd, args->planning);
  cmd->callback([args, &io] {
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
    // an item away from where its motion failed (motion::plan_with_robot).
    Plan plan;
    std::optional<motion::MotionResult> motions;
    motion::MotionOptions motion_options;
    motion_options.seed = args->planning.seed;
    if (cup_given) motion_options.suction.cup_diameter = cup;
    if (!motion) {
      announce("planning the arrangement (" + args->planning.planner + ")");
      plan = run_planner(order, args->planning, io.err, tool_cup);
    } else {
      const fs::path cache = fs::temp_directory_path() / "robopack-reachability.bin";
      const motion::ReachabilityMap reach = motion::ReachabilityMap::load_or_compute(
          *robot_cell, motion::default_reachability_grid(robot_cell->cell, order.container.size), cache);
      if (args->planning.planner == "robopack") {
        announce("planning the arrangement and the robot's motions (robopack, up to " +
                 std::to_string(args->replan_rounds) + " rounds)");
        const arrange::PlannerOptions po = robopack_options(args->planning, io.err);
        motion::ReplanOptions ro;
        ro.max_rounds = args->replan_rounds;
        const auto show_round = [&](const motion::ReplanRound& r) {
          if (args->planning.quiet) return;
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
        const arrange::CupFilter cup_filtered = cup_filter(order, args->planning, tool_cup);
        motion::RobotPlan rp =
            motion::plan_with_robot(cup_filtered.order, po, *robot_cell, motion_options, &reach, ro, show_round);
        arrange::explain_cup_exclusions(cup_filtered, rp.plan);
        plan = std::move(rp.plan);
        motions = std::move(rp.motion);
        io.out << "re-planning: " << rp.rounds.size() << " round" << (rp.rounds.size() == 1 ? "" : "s")
               << ", kept round " << rp.chosen_round << ", " << rp.vetoes.size() << " placements vetoed\n";
      } else {
        announce("planning the arrangement (" + args->planning.planner + ") and the robot's motions");
        plan = run_planner(order, args->planning, io.err, tool_cup);
        motions = motion::plan_motions(*robot_cell, order, plan, motion_options, &reach);
      }
    }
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
