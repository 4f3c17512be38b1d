#include "commands.hpp"
#include "physics_options.hpp"
#include "planning.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/sim/execute.hpp"
#include "robopack/sim/execute_animation.hpp"
#include "robopack/sim/execute_io.hpp"
#include "robopack/sim/result_json.hpp"
#include "robopack/sim/trajectory_check.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <ostream>
#include <string>

namespace robopack::cli {


// robopack execute ORDER PLAN TRAJ [--cell CELL] [--json] [--render DIR]: the whole plan
// executed by the simulated robot in MuJoCo (docs/execute.md).
void add_execute_command(CLI::App& app, Io& io) {
  struct Args {
    std::string order, plan, trajectory, cell, animation;
    double animation_period = 1.0;
    int animation_delay_ms = 100;
    bool noise = false, no_perception = false, no_guard = false, place_correction = false, no_retime = false;
    PhysicsArgs shared;
    int monte_carlo = 0;
    double frame_period = 0.0;
    std::string cup, vacuum = "60kPa";
    sim::ExecuteOptions options;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("execute", "Execute a plan with the simulated robot (MuJoCo): pick, carry, place, transport");
  cmd->add_option("ORDER", args->order, "Order file (JSON)")->required();
  cmd->add_option("PLAN", args->plan, "Plan file (JSON)")->required();
  cmd->add_option("TRAJ", args->trajectory, "Trajectory file of `robopack motion` (JSON)")->required();
  cmd->add_option("--cell", args->cell, "Cell file (JSON; default: the bundled cells/default.json)");
  add_physics_options(cmd, args->shared, args->options.physics, args->options.render.width, args->options.render.height,
                      "Write PNG keyframes (and with --frame-period an image sequence) here");
  cmd->add_option("--frame-period", args->frame_period, "With --render: one frame every this many simulated seconds");
  cmd->add_option("--animation", args->animation, "Write an animated PNG (APNG) of the execution to this file");
  cmd->add_option("--animation-period", args->animation_period,
                  "With --animation: one frame every this many simulated seconds (unless --frame-period)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--animation-delay", args->animation_delay_ms, "With --animation: each frame shown this long [ms]")
      ->capture_default_str()
      ->check(CLI::Range(1, 60000));
  cmd->add_option("--cup-diameter", args->cup,
                  "Suction cup diameter, a length with a unit suffix (e.g. 40mm), for the items whose motion names no "
                  "cup (cup_m); default: the tool URDF's cup (40 mm in the default cell), else 40mm");
  cmd->add_option("--vacuum", args->vacuum, "Vacuum below ambient, a pressure with a unit suffix (Pa or kPa)")
      ->capture_default_str();
  cmd->add_option("--servo-bandwidth", args->options.servo.bandwidth_hz, "Joint servo bandwidth [Hz]")
      ->capture_default_str();
  cmd->add_option("--speed-override", args->options.speed_override,
                  "Controller speed override in (0, 1]: the same paths, slower (accelerations x override^2)")
      ->capture_default_str();
  cmd->add_flag("--noise", args->noise, "Add the real robot's errors (pick pose, sizes, servo tracking)");
  cmd->add_option("--noise-pick-position", args->options.noise.pick_position, "Sigma of the pick position [m]")
      ->capture_default_str();
  cmd->add_option("--noise-pick-yaw", args->options.noise.pick_yaw, "Sigma of the pick yaw [rad]")->capture_default_str();
  cmd->add_option("--noise-size", args->options.noise.size, "Sigma of each item size [m]")->capture_default_str();
  cmd->add_option("--noise-joint", args->options.noise.joint_offset, "Sigma of the servo joint offsets [rad]")
      ->capture_default_str();
  cmd->add_option("--noise-gain", args->options.noise.gain_scale, "Relative spread of each joint's servo gains")
      ->capture_default_str();
  cmd->add_option("--seed", args->options.noise.seed, "Seed of the noise")->capture_default_str();
  cmd->add_flag("--no-perception", args->no_perception,
                "With --noise: the robot does not measure the item at the pick station and picks at the nominal "
                "pose (the raw effect of the pick noise); by default it grasps at the measured pose");
  cmd->add_option("--perception-position", args->options.perception.position,
                  "Sigma of the camera's position measurement at the pick station [m]")
      ->capture_default_str();
  cmd->add_option("--perception-yaw", args->options.perception.yaw,
                  "Sigma of the camera's yaw measurement at the pick station [rad]")
      ->capture_default_str();
  // Measured and not kept (docs/experiments.md): under --help-all only.
  const std::string experiments = show_all_options() ? "Experiments (measured, not kept: docs/experiments.md)" : "";
  cmd->add_option("--perception-size", args->options.perception.size,
                  "Sigma of the camera's measurement of each item size at the pick station [m]")
      ->capture_default_str()
      ->group(experiments);
  cmd->add_flag("--place-correction", args->place_correction,
                "With --noise and the camera: the camera also measures each item's size, the cup meets the measured "
                "face and the place target is moved to keep a gap to the walls and to what is already in the box "
                "(docs/execute.md, 'Size measurement and the place correction'); off by default")
      ->group(experiments);
  cmd->add_option("--place-margin", args->options.perception.place_margin,
                  "Place correction: the gap kept to each side, at most the plan's [m]")
      ->capture_default_str()
      ->group(experiments);
  cmd->add_option("--max-place-shift", args->options.perception.max_place_shift,
                  "Place correction: bound of the target's shift along x and y [m]")
      ->capture_default_str()
      ->group(experiments);
  cmd->add_flag("--box-camera", args->options.box_camera.enabled,
                "A camera over the box sees where every placed item is before each pick, and the next place target "
                "is moved (up to --box-camera-max-shift) to keep a gap to the items as seen (docs/execute.md, 'The "
                "box camera'); off by default")
      ->group(experiments);
  cmd->add_option("--box-camera-max-shift", args->options.box_camera.max_shift,
                  "Box camera: bound of the target's shift along x and y [m]")
      ->capture_default_str()
      ->group(experiments);
  cmd->add_flag("--no-held-retiming", args->no_retime,
                "With --noise and the camera: play the corrected trajectory with the planned timing; by default "
                "its held segments are measured again with the motion planner's load model and a segment over "
                "--retime-max-load is slowed down (docs/execute.md, 'Re-timing the held segments')");
  cmd->add_option("--retime-max-load", args->options.perception.retime_max_load,
                  "Re-timing: the model's load a held segment may reach, as a share of the holding force")
      ->capture_default_str();
  cmd->add_flag("--no-guarded-descent", args->no_guard,
                "Play the planned descent as it is; by default the descent is force-guarded: a contact "
                "before the planned height stops it, the tool moves away from the contact and goes on "
                "(docs/execute.md, 'Guarded descent')");
  cmd->add_option("--guard-force", args->options.guard.contact_force, "Guarded descent: sensed force that stops it [N]")
      ->capture_default_str();
  cmd->add_option("--guard-step", args->options.guard.step, "Guarded descent: the tool's move per correction [m]")
      ->capture_default_str();
  cmd->add_option("--guard-slide-speed", args->options.guard.slide_speed,
                  "Guarded descent: the tool's top speed below the top of a neighbour or a wall beside the "
                  "item [m/s]; 0: the planned speed")
      ->capture_default_str();
  cmd->add_option("--guard-squeeze-force", args->options.guard.squeeze_force,
                  "Guarded descent: touched on both sides with no room, press the item down between the "
                  "contacts up to this sensed force [N] before giving up; 0: give up at once")
      ->capture_default_str();
  cmd->add_option("--pick-retries", args->options.pick_retries,
                  "How often a pick the cup does not seal on is tried again (the arm backs up along its approach "
                  "and the camera measures the item again); 0: not picked at once")
      ->capture_default_str();
  cmd->add_option("--monte-carlo", args->monte_carlo, "Run K seeds with noise and report success rates per item")
      ->check(CLI::Range(0, 1000));
  cmd->callback([args, &io] {
    const Order order = io::read_order_file(args->order);
    const Plan plan = io::read_plan_file(args->plan, order);
    const sim::ExecutionCell cell =
        sim::read_execution_cell(args->cell.empty() ? sim::default_execution_cell_path() : std::filesystem::path(args->cell));
    const std::vector<sim::ItemTrajectory> trajectories = sim::read_trajectory_file(args->trajectory, order);
    const std::vector<std::filesystem::path> inputs = {args->order, args->plan, args->trajectory, args->cell,
                                                       cell.robot_urdf, cell.tool_urdf};
    if (!args->animation.empty()) io::refuse_overwriting_inputs(args->animation, inputs, "--animation");
    // The trajectory must be the one `motion` planned for this plan, and within the robot's limits.
    const std::string digest = sim::read_trajectory_plan_digest(args->trajectory);
    if (digest.empty())
      io.err << "robopack: warning: " << args->trajectory
             << ": has no plan_digest (written before robopack checked it): cannot tell whether it is for " << args->plan
             << "\n";
    else if (digest != io::plan_digest(order, plan))
      throw Error(args->trajectory + ": plan_digest: the trajectory was planned for another plan than " + args->plan +
                  " (run `robopack motion` for this plan)");
    sim::check_trajectories(order, plan, trajectories, sim::arm_joint_limits(cell.robot_urdf));
    sim::ExecuteOptions options = args->options;
    if (!args->cup.empty()) options.suction.cup_diameter = parse_cup_diameter(args->cup, "--cup-diameter");
    options.suction.vacuum = parse_vacuum(args->vacuum, "--vacuum");
    options.noise.enabled = args->noise;
    options.perception.enabled = !args->no_perception;
    options.perception.place_correction = args->place_correction;
    options.perception.retime_held = !args->no_retime;
    options.guard.enabled = !args->no_guard;
    apply_transport(args->shared, options.physics);
    options.validate();
    const double steps = sim::execution_steps(trajectories, options);  // refuses unbounded work
    const double period = args->frame_period > 0.0 ? args->frame_period : args->animation.empty() ? 0.0 : args->animation_period;
    if ((!args->shared.render_dir.empty() || !args->animation.empty()) && period > 0.0 &&
        !(steps * options.physics.timestep / period <= 10000.0))
      throw Error(std::string(args->frame_period > 0.0 ? "--frame-period" : "--animation-period") + ": " +
                  fixed(period, 6) + " s would make more than 10000 frames of " +
                  fixed(steps * options.physics.timestep, 1) + " s simulated");
    // Progress: one line updated in place on a terminal; one line per step otherwise (logs).
    const bool terminal = is_terminal(io.err);
    const auto progress = [&](std::string_view stage, int done, int total) {
      if (args->shared.quiet) return;
      if (terminal) io.err << "\rexecute: " << stage << " " << done << "/" << total << std::flush;
      else io.err << "execute: " << stage << " " << done << "/" << total << "\n" << std::flush;
    };
    if (args->monte_carlo > 0) {
      const sim::MonteCarloResult mc = sim::monte_carlo(order, plan, cell, trajectories, options, args->monte_carlo, progress);
      if (!args->shared.quiet && terminal) io.err << "\n";
      io.report(sim::status_of(mc));
      if (args->shared.json) {
        io.out << sim::monte_carlo_to_json(order, mc, options).dump(2) << "\n";
      } else {
        io.out << "Monte Carlo over " << mc.runs << " seeds: " << fixed(100 * mc.placed_ok_share, 1)
               << " % of items placed within tolerance, " << mc.successful_runs << " runs fully successful\n";
        for (std::size_t k = 0; k < mc.order_index.size(); ++k)
          io.out << "  item " << mc.order_index[k] + 1 << " " << order.items[mc.order_index[k]].id << ": "
                 << fixed(100 * mc.item_success_rate[k], 1) << " %\n";
        for (const std::string& f : mc.failures) io.out << "  " << f << "\n";
      }
      return;
    }
    std::vector<sim::Image> images;
    std::vector<std::string> pictures;
    if (!args->shared.render_dir.empty()) {
      options.render.keyframes = true;
      options.render.frame_period = args->frame_period;
    }
    if (!args->animation.empty())
      options.render.frame_period = args->frame_period > 0.0 ? args->frame_period : args->animation_period;
    sim::ExecutionResult r = sim::execute(order, plan, cell, trajectories, options,
                                          options.render.enabled() ? &images : nullptr, progress);
    sim::explain_missing_motions(r, sim::read_motion_failures(args->trajectory, order));
    if (!args->shared.quiet && terminal) io.err << "\n";
    if (!args->shared.render_dir.empty()) pictures = sim::write_pictures(args->shared.render_dir, images);
    if (!args->animation.empty()) {
      std::vector<const sim::Image*> frames;
      for (const sim::Image& im : images)
        if (im.name.rfind("frame-", 0) == 0) frames.push_back(&im);
      const std::vector<std::uint8_t> apng = sim::encode_apng(frames, args->animation_delay_ms);
      io::write_text_file(args->animation, std::string(apng.begin(), apng.end()));  // temporary, then rename
      pictures.push_back(args->animation);
    }
    io.report(sim::status_of(r));
    if (args->shared.json) {
      io.out << sim::execution_to_json(r, options, pictures).dump(2) << "\n";
      return;
    }
    io.out << r.message << "\n"
           << "  cup " << fixed(1000 * r.cup_diameter, 0) << " mm, holding force " << fixed(r.holding_force, 1) << " N\n";
    if (options.noise.enabled)
      io.out << "  noise on (seed " << options.noise.seed << "); "
             << (options.perception.enabled
                     ? "the camera measures each item at the pick station (" +
                           fixed(1000 * options.perception.position, 1) + " mm, " +
                           fixed(options.perception.yaw * 180 / std::numbers::pi, 1) + " deg sigma), " +
                           std::to_string(r.corrected_picks) + " grasps at the measured pose (solver residual up to " +
                           fixed(1e6 * r.max_correction_residual, 3) + " um)"
                     : std::string("no camera (--no-perception): every pick at the nominal pose"))
             << "; item in the cup up to " << fixed(1000 * r.max_grasp_offset, 1) << " mm off the planned grasp"
             << (options.perception.enabled && options.perception.place_correction
                     ? "; sizes measured (" + fixed(1000 * options.perception.size, 1) + " mm sigma), " +
                           std::to_string(r.place_corrections) + " place targets moved (up to " +
                           fixed(1000 * r.max_place_shift, 1) + " mm)"
                     : std::string())
             << "\n";
    if (options.box_camera.enabled) {
      double seen = 0.0;
      for (const sim::ItemExecution& e : r.items) seen = std::max(seen, e.box_seen_error);
      io.out << "box camera: placed items seen up to " << fixed(1000 * seen, 1) << " mm from their plan; "
             << r.place_corrections << " place targets moved (up to " << fixed(1000 * r.max_place_shift, 1)
             << " mm)\n";
    }
    for (const sim::ItemExecution& e : r.items)
      io.out << "  item " << e.order_index + 1 << " " << e.id << ": " << (e.placed_ok ? "ok" : "FAILED")
             << (e.picked ? "" : ", not picked")
             << (e.pick_retries > 0 ? ", tried again " + std::to_string(e.pick_retries) + " x after a failed seal"
                                    : "")
             << (e.dropped ? ", dropped" : "")
             << ", error " << (std::isfinite(e.position_error) ? fixed(1000 * e.position_error, 1) : std::string("-"))
             << " mm " << fixed(e.orientation_error * 180 / std::numbers::pi, 1) << " deg, suction load "
             << fixed(100 * e.peak_suction_load, 0) << " % (cup tilt up to "
             << fixed(e.max_cup_tilt * 180 / std::numbers::pi, 0) << " deg, acceleration up to "
             << fixed(e.peak_acceleration, 1) << " m/s^2), " << e.unintended_contacts << " contacts"
             << (e.tipped ? ", tipped" : "") << "\n";
    for (const std::string& f : r.failures) io.out << "  - " << f << "\n";
    for (const std::string& c : r.descent_reports) io.out << "  guarded descent: " << c << "\n";
    io.out << "simulated " << fixed(r.simulated_time, 1) << " s (robot motion " << fixed(r.robot_time, 1) << " s) in "
           << fixed(r.wall_time, 2) << " s wall: real-time factor " << fixed(r.real_time_factor, 1) << "\n";
    for (const std::string& p : pictures) io.out << "wrote " << p << "\n";
  });
}

}  // namespace robopack::cli
