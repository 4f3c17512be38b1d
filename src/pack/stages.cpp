// Stages 2 to 5: the motions re-validated, the physics check, the execution, the report.
#include "robopack/core/error.hpp"
#include "robopack/io/report.hpp"
#include "robopack/io/report_robot.hpp"
#include "event.hpp"
#include "robopack/pack/run.hpp"
#include "robopack/sim/execute_io.hpp"
#include "robopack/sim/result_json.hpp"

#include <chrono>
#include <string>

namespace robopack::pack {

namespace {

using detail::emit;

/// Forwards a simulation's progress ("placing 3/11") as lines of `stage`.
sim::ProgressFn sim_progress(const Setup& s, const Callbacks& cb, Stage stage, const std::string& what) {
  if (!cb.progress) return {};
  return [&s, &cb, stage, what](std::string_view step, int done, int total) {
    emit(s, cb, stage, false, what + ": " + std::string(step) + " " + std::to_string(done) + "/" + std::to_string(total));
  };
}

}  // namespace

void check_motions(const Setup& s, PackResult& r, const Callbacks& cb) {
  if (!r.motions) throw Error("pack: the motion stage needs the arrange stage's motions");
  emit(s, cb, Stage::motion, true, "checking the robot's motions (dense re-validation)");
  // The kept candidate's motion options (its seed), as the motion planner used them.
  const motion::MotionOptions mo = motion_options(s, r.screening.candidates[r.screening.chosen].seed);
  r.motion_problems = motion::validate_motions(*s.robot_cell, s.order, r.plan, *r.motions, mo);
  if (!r.motion_problems.empty()) throw Error("pack: motion validation failed: " + r.motion_problems);
  r.stage_status.emplace_back(Stage::motion, motion::status_of(*r.motions));
}

void verify(const Setup& s, PackResult& r, const Callbacks& cb) {
  emit(s, cb, Stage::verify, true, "checking the arrangement in physics (MuJoCo)");
  sim::VerifyOptions o;  // the verify command's defaults, with its final views
  o.render.final_views = true;
  o.validate();
  r.verify_options = o;
  r.pictures.clear();
  r.verify = sim::verify(s.order, r.plan, o, &r.pictures, sim_progress(s, cb, Stage::verify, "verify"));
  r.stage_status.emplace_back(Stage::verify, sim::status_of(*r.verify));
}

void execute(const Setup& s, PackResult& r, const Callbacks& cb) {
  if (!r.trajectories) throw Error("pack: the execute stage needs the arrange stage's motions");
  emit(s, cb, Stage::execute, true, "executing the plan with the simulated robot (MuJoCo)");
  const sim::ExecutionCell cell = sim::read_execution_cell(s.cell_path);
  // The motions exactly as trajectories.json holds them (see sim::trajectories_from_json).
  const std::vector<sim::ItemTrajectory> trajectories = sim::trajectories_from_json(*r.trajectories, s.order);
  sim::ExecuteOptions o;  // the execute command's defaults
  if (s.options.plan.cup_diameter) o.suction.cup_diameter = *s.options.plan.cup_diameter;
  r.execute_options = o;
  r.execution = sim::execute(s.order, r.plan, cell, trajectories, o, nullptr,
                             sim_progress(s, cb, Stage::execute, "execute"));
  sim::explain_missing_motions(*r.execution, sim::motion_failures_from_json(*r.trajectories, s.order));
  r.stage_status.emplace_back(Stage::execute, sim::status_of(*r.execution));
}

void report(const Setup& s, PackResult& r, const Callbacks& cb) {
  emit(s, cb, Stage::report, true, "writing the HTML report");
  io::ReportOptions o;
  if (r.trajectories) {
    o.trajectories = *r.trajectories;
    o.robot = io::robot_animation_json(*s.robot_cell, *r.trajectories, 0.1);
  }
  if (r.verify) {
    std::vector<std::string> pictures;
    for (const sim::Image& im : r.pictures) pictures.push_back("pictures/" + im.name + ".png");
    o.verify = sim::verify_to_json(*r.verify, r.verify_options, pictures);
  }
  r.report_html = io::report_html(io::report_data(s.order, r.plan, r.metrics, o), io::embedded_viewer_js());
  r.stage_status.emplace_back(Stage::report, Status::ok);
}

}  // namespace robopack::pack
