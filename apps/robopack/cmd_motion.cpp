#include "commands.hpp"
#include "planning.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/io/trajectory_json.hpp"
#include "robopack/motion/cell_check.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/motion/reachability.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <numbers>
#include <optional>
#include <ostream>

namespace robopack::cli {

// robopack motion ORDER PLAN [--cell CELL] -o TRAJ: the robot's motion for every packed item.
void add_motion_command(CLI::App& app, Io& io) {
  struct Args {
    std::string order, plan, cell, output, reach_cache;
    motion::MotionOptions options;
    bool no_reach = false, validate = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("motion", "Plan the robot's motion (iiwa + suction) for every packed item of a plan");
  cmd->add_option("ORDER", args->order, "Order file (JSON)")->required();
  cmd->add_option("PLAN", args->plan, "Plan file (JSON)")->required();
  cmd->add_option("-o,--output", args->output, "Trajectory file to write (JSON)")->required();
  cmd->add_option("--cell", args->cell, "Cell file (JSON); default: the bundled data/cells/default.json");
  cmd->add_option("--seed", args->options.seed, "Seed of the planners' samplers")->capture_default_str();
  cmd->add_option("--rrt-iterations", args->options.rrt_iterations,
                  "Budget of one RRT-Connect query [planner iterations] (work, not time: the same motions on a busy machine)")
      ->capture_default_str();
  cmd->add_option("--item-checks", args->options.item_collision_checks,
                  "No further cup rotation is tried on an item after this many collision checks on it")
      ->capture_default_str();
  cmd->add_option("--planning-time", args->options.planning_time, "Wall-time cap of one RRT-Connect query [s]; 0: none (the --rrt-iterations budget alone)")
      ->capture_default_str();
  cmd->add_option("--theta-steps", args->options.theta_steps, "Cup rotations tried per item")->capture_default_str();
  cmd->add_option("--margin", args->options.collision.link_margin, "Safety margin of the arm's links [m]")
      ->capture_default_str();
  cmd->add_option("--descent-margin", args->options.descent_tool_margin,
                  "Top grasps: the tool's margin on the straight descent inside the box when the full tool margin "
                  "collides there [m] (0.005: the full margin throughout)")
      ->capture_default_str();
  cmd->add_option("--reach-cache", args->reach_cache,
                  "Reachability map cache file; default: robopack-reachability.bin in the temporary folder");
  cmd->add_flag("--no-reachability", args->no_reach, "Do not use the reachability map");
  cmd->add_flag("--validate", args->validate, "Re-validate every trajectory densely (5 mm / 0.005 rad steps)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->add_flag_callback("--no-upright", [args] { args->options.upright_transfer = false; },
                         "Transfer as planned joint-space paths (no upright Cartesian transfer)");
  cmd->add_flag_callback("--no-payload-timing", [args] { args->options.payload_timing = false; },
                         "Do not slow held-item segments down to what the suction cup holds");
  cmd->add_option_function<double>("--max-tilt", [args](double deg) { args->options.max_tilt = deg * 3.14159265358979323846 / 180; },
                                   "Tilt limit of the held item in the fallback transfer planner [deg] (default 5)");
  cmd->add_option_function<std::string>(
      "--vacuum", [args](const std::string& v) { args->options.suction.vacuum = parse_vacuum(v, "--vacuum"); },
      "Suction vacuum below ambient, a pressure with a unit suffix (Pa or kPa; default 60kPa)");
  cmd->add_option("--safety-factor", args->options.suction.safety_factor, "Suction safety factor (capacity = F_hold / k)")
      ->capture_default_str();
  cmd->add_option("--max-suction-load", args->options.suction.max_load,
                  "The largest load a held motion may put on the suction cup, as a share of its holding force (without "
                  "the safety factor), (0, 1]: the margin for the dynamics the planner does not model; side faces whose "
                  "static load is over it are not used")
      ->capture_default_str();
  cmd->callback([args, &io] {
    const Order order = io::read_order_file(args->order);
    const Plan plan = io::read_plan_file(args->plan, order);
    const std::filesystem::path cell_path = args->cell.empty() ? io::default_cell_path() : std::filesystem::path(args->cell);
    const motion::Cell cell_file = io::read_cell_file(cell_path);
    const std::vector<std::filesystem::path> inputs = {args->order, args->plan, cell_path, cell_file.robot_urdf,
                                                       cell_file.tool_urdf};
    io::refuse_overwriting_inputs(args->output, inputs, "-o");
    if (!args->reach_cache.empty()) io::refuse_overwriting_inputs(args->reach_cache, inputs, "--reach-cache");
    if (!args->reach_cache.empty() &&
        std::filesystem::weakly_canonical(args->output) == std::filesystem::weakly_canonical(args->reach_cache))
      throw Error("--reach-cache: '" + args->reach_cache + "' is the trajectory file (-o)");
    const motion::RobotCell cell = motion::load_robot_cell(cell_file);
    motion::refuse_unworkable_cell(cell, order.container.size, cell_path.string(), args->options.collision);
    std::optional<motion::ReachabilityMap> reach;
    if (!args->no_reach) {
      const std::filesystem::path cache = args->reach_cache.empty()
                                              ? std::filesystem::temp_directory_path() / "robopack-reachability.bin"
                                              : std::filesystem::path(args->reach_cache);
      bool cached = false;
      std::string warning;
      reach = motion::ReachabilityMap::load_or_compute(
          cell, motion::default_reachability_grid(cell.cell, order.container.size), cache, &cached, &warning);
      if (!warning.empty()) io.err << "robopack: warning: " << warning << "\n";
      if (!args->quiet) io.err << "reachability map: " << (cached ? "read from " : "computed and cached in ") << cache << "\n";
    }
    const auto progress = [&](const motion::ItemMotion& m) {
      if (args->quiet) return;
      io.err << "  " << std::left << std::setw(20) << m.item_id << std::setw(22) << motion::to_string(m.status);
      if (m.status == motion::MotionStatus::Success) {
        io.err << "θz " << std::lround(m.theta_z * 180 / std::numbers::pi) << "°, " << std::fixed
               << std::setprecision(1) << m.trajectory.back().t << " s of motion";
      } else {
        io.err << m.message;
      }
      io.err << " (" << std::fixed << std::setprecision(1) << 1000 * m.planning_time_s << " ms)\n"
             << std::defaultfloat;
    };
    const motion::MotionResult result =
        motion::plan_motions(cell, order, plan, args->options, reach ? &*reach : nullptr, progress);
    nlohmann::json traj = io::motion_to_json(order, cell, result);
    traj["plan_digest"] = io::plan_digest(order, plan);  // execute checks that it runs this plan
    io::write_text_file(args->output, traj.dump(1) + "\n");
    io.out << "motion: " << result.succeeded << " of " << result.attempted << " packed items with valid motions in "
           << result.time_s << " s; wrote " << args->output << "\n";
    io.report(motion::status_of(result));
    if (args->validate) {
      const std::string problems = motion::validate_motions(cell, order, plan, result, args->options);
      io.out << "validation: " << (problems.empty() ? "every trajectory is collision-free and within limits" : problems)
             << "\n";
      if (!problems.empty()) throw Error("validation failed: " + problems);
    }
  });
}

}  // namespace robopack::cli
