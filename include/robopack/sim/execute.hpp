#pragma once
/// @file
/// Execution of a whole packing plan by the simulated robot in MuJoCo (issue 7): the arm,
/// built from its URDF, follows the timed joint trajectories of the motion planner under
/// joint servos (computed-torque feed-forward plus PD feedback, torques saturated at the
/// URDF effort limits); the suction cup is a weld constraint switched on when the cup seals
/// on the item's top face and broken when the load exceeds the cup's holding force
/// (cup area × vacuum at −60 kPa; the cup's diameter is the item trajectory's, the one its
/// motion was planned with, else the run's: the tool URDF's, else 40 mm). Items appear one at a
/// time at the pick station as in the paper (Tanaka et al., method.md: the robot picks each
/// item at a fixed station and places it in the packing order); after the last item the
/// container is moved with the physics check's transport profile (robopack/sim/verify.hpp)
/// and every item is compared with the plan.
///
/// Frames: the model's world frame is the container frame at the start (as in
/// robopack/sim/scene.hpp); the cell's poses are given in the cell's world frame and are
/// transformed. The container, the items and the transport come from the physics check's
/// scene (build_scene()).
///
/// Suction-cup load model (a simplification of vacuum-gripper catalogue practice): from
/// the item's Newton–Euler equations the wrench the cup exerts on it is found each step
/// (item mass × acceleration minus gravity and all other contact forces); with n the cup
/// axis, the cup lets go when the pull T = −F·n plus the tilting moment 2|M⊥|/r exceeds the
/// holding force, or when the shear |F⊥| exceeds μ_cup·(F_hold − T), held for longer than
/// SuctionOptions::breakaway_time.

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/sim/guarded_descent_options.hpp"
#include "robopack/sim/options.hpp"
#include "robopack/sim/verify.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <map>
#include <string_view>
#include <vector>

namespace robopack::sim {

using Pose3 = Eigen::Isometry3d;  ///< A rigid transform (pose of B in A is named X_AB).

/// A fixed box in the cell (a table, the robot's pedestal, the floor).
struct CellBox {
  std::string name;                    ///< Used in contact reports ("pick table").
  Pose3 X_world_box = Pose3::Identity();  ///< Pose of the box centre in the cell's world.
  Vec3 size = Vec3::Zero();            ///< Full sizes [m], > 0.
};

/// The cell as the executor needs it (the same content as robopack::motion::Cell).
struct ExecutionCell {
  std::filesystem::path robot_urdf;    ///< The arm's URDF.
  std::filesystem::path tool_urdf;     ///< The tool's URDF, mounted at the arm's tip link; its joints held at 0.
  std::string base_link;               ///< The arm's first link (empty: the URDF's root).
  std::string tip_link;                ///< The arm's link the tool is mounted at (empty: the only leaf).
  std::map<std::string, std::filesystem::path> packages;  ///< `package://` folders of the URDFs' meshes.
  Pose3 X_world_base = Pose3::Identity();       ///< Robot base in the cell's world.
  Pose3 X_world_container = Pose3::Identity();  ///< Container frame (z up).
  Pose3 X_world_pick = Pose3::Identity();       ///< Pick station frame (z up): an item's bottom-face centre.
  std::vector<CellBox> obstacles;      ///< Fixed boxes; the one under the pick frame supports the items there.
  std::string tcp_link = "tcp";        ///< The tool link whose origin is the cup's lip centre, z along the cup axis.
};

/// One timed joint trajectory of one item: pick, carry, place, retreat. Times are relative
/// to the start of this item's motion.
struct ItemTrajectory {
  int item = -1;                 ///< Index in Order::items.
  std::vector<double> t;         ///< Sample times [s], strictly increasing, t[0] = 0.
  std::vector<Eigen::VectorXd> q;   ///< Joint positions [rad] (the arm's actuated joints).
  std::vector<Eigen::VectorXd> qd;  ///< Joint velocities [rad/s].
  /// The tool's joint values for this motion [rad] (RobotMjcf::tool_joints order; empty: all
  /// 0). They turn from the previous motion's values during the first `tool_turn` seconds
  /// (no item held) and are held there.
  Eigen::VectorXd tool_q;
  double tool_turn = 0.0;        ///< [s]
  /// Lip diameter of the cup this motion holds the item with [m]; 0: the executor's cup
  /// (SuctionOptions::cup_diameter resolved).
  double cup_diameter = 0.0;
  double t_grasp = 0.0;          ///< Vacuum on (the cup is at the pick) [s].
  double t_release = 0.0;        ///< Vacuum off (the item is at its place pose) [s], > t_grasp.
  /// Named phases, each ending at `end` [s], in order ("approach", "pick-descent", "lift",
  /// "transfer", "descent", "retreat"); used to say when something happened.
  std::vector<std::pair<std::string, double>> phases;

  /// Duration [s].
  double duration() const { return t.empty() ? 0.0 : t.back(); }
  /// The end of the (last) phase named `name` [s]; `absent` if there is none.
  double phase_end(std::string_view name, double absent = -1.0) const {
    for (auto it = phases.rbegin(); it != phases.rend(); ++it)
      if (it->first == name) return it->second;
    return absent;
  }
};

/// Find the grasp/release times and the phases of a trajectory from its key configurations
/// in order of passage (pre-pick, pick, pre-pick, pre-place, place, retreat: the motion
/// planner's waypoints; with 5 keys pre-pick, pick, the lift's end, pre-place, place, for a
/// side grasp whose lift does not return to pre-pick): each is matched to the closest sample
/// after the previous match.
/// Throws robopack::Error if a key configuration is not passed within `tolerance` [rad].
void mark_phases(ItemTrajectory& trajectory, const std::vector<Eigen::VectorXd>& pre_pick_pick_pre_place_place,
                 double tolerance = 1e-3);

/// The suction cup.
struct SuctionOptions {
  /// Cup lip diameter [m], >= 0; 0: the tool URDF's collision cylinder named "cup" (40 mm in
  /// data/robots/suction_tool.urdf), or 40 mm if the tool has none.
  double cup_diameter = 0.0;
  double vacuum = 60e3;         ///< Vacuum (pressure below ambient) [Pa], > 0.
  double shear_friction = 0.5;  ///< μ_cup: shear capacity per unit of remaining holding force [-], > 0.
  double seal_distance = 0.004; ///< The cup seals if its lip is within this of the top face [m], > 0 (cup compliance).
  double seal_tilt = 0.17;      ///< ... and its axis within this of the face normal [rad], > 0.
  double breakaway_time = 0.006;  ///< An overload must last this long to break the seal [s], >= 0.

  /// The motion planner's capacity model of this cup (robopack/motion/suction.hpp) without a
  /// safety factor: the simulated cup fails at its physical capacity.
  motion::SuctionModel capacity() const { return capacity(cup_diameter); }
  /// The same of a cup of lip diameter `diameter` [m] with this vacuum and lip friction (an
  /// item's own cup, ItemTrajectory::cup_diameter).
  motion::SuctionModel capacity(double diameter) const;
  /// Holding force: vacuum × cup area [N], capacity().holding_force() (0 while cup_diameter
  /// is 0, i.e. not yet resolved).
  double holding_force() const { return holding_force(cup_diameter); }
  /// Holding force of a cup of lip diameter `diameter` [m]: vacuum × π d² / 4 [N],
  /// capacity(diameter).holding_force().
  double holding_force(double diameter) const;
};

/// The joint servos.
struct ServoOptions {
  double bandwidth_hz = 8.0;   ///< Closed-loop natural frequency of each joint [Hz], > 0.
  double damping_ratio = 1.0;  ///< [-], > 0.
  double armature = 0.1;       ///< Reflected rotor inertia added to every joint [kg m^2], >= 0.
  double joint_damping = 0.5;  ///< Viscous joint friction [N m s/rad], >= 0.
  bool feed_forward = true;    ///< Inverse-dynamics feed-forward (else PD plus gravity only).
};

/// Errors the real robot meets, all off by default (`enabled`); sigmas of zero-mean normal
/// distributions, drawn once per item (pick, size) or per run (servo offsets).
struct NoiseOptions {
  bool enabled = false;              ///< Apply the noise below.
  double pick_position = 0.002;      ///< Item position at the pick station, along x and y [m].
  double pick_yaw = 0.0175;          ///< Item yaw at the pick station [rad] (1°).
  double size = 0.001;               ///< Each item size (the real item vs the order's) [m].
  double joint_offset = 0.0002;      ///< Servo tracking: constant offset of each joint [rad].
  double gain_scale = 0.1;           ///< Servo tracking: relative spread of each joint's gains [-].
  std::uint64_t seed = 1;            ///< Seed of the noise.
};

/// The cell's camera at the pick station (the paper's RGB-D camera localising the items by
/// their AR markers, section 5.2): it measures each item's position and yaw there with
/// these errors (zero-mean normal, drawn from their own stream seeded by NoiseOptions::seed,
/// so the noise itself is the same with and without the camera), and the robot grasps at
/// the measured pose: the planned trajectory is corrected by a small rigid motion of the
/// tool, ramped in during the approach and out during the lift
/// (robopack/sim/pick_correction.hpp). It acts only with the noise on: without it the item
/// sits where the plan expects it and the trajectories are played unchanged.
struct PerceptionOptions {
  bool enabled = true;         ///< Measure and grasp at the measured pose; false: pick at the nominal pose (the raw effect of the pick noise).
  double position = 0.0005;    ///< Measurement error of the item's position along x and y [m], >= 0.
  double yaw = 0.005236;       ///< Measurement error of its yaw [rad] (0.3°), >= 0.
  /// The camera also measures each item's size (a depth camera does), with this error on each
  /// full size [m] (zero-mean normal, a stream of its own), >= 0. With `place_correction` the
  /// robot grasps at the measured face and places at a target corrected by the measured size
  /// (robopack/sim/place_correction.hpp).
  double size = 0.0003;
  /// Correct the grasp and the place target by the measured size (with the camera on). Off by
  /// default: in the 30-order study it removed 13 % of the contacts but placed 5 items fewer
  /// (docs/execute.md, "Size measurement and the place correction").
  bool place_correction = false;
  /// The gap the corrected target keeps to each side: min(this, the plan's gap there) [m], >= 0.
  double place_margin = 0.0005;
  /// Bound of the target's shift along each horizontal axis [m], >= 0.
  double max_place_shift = 0.003;
  /// Re-time the held segments of a corrected trajectory (robopack/sim/held_retiming.hpp):
  /// the trajectory the robot plays is measured again with the motion planner's load model,
  /// the item held where the robot believes it is, and each held segment whose load is over
  /// `retime_max_load` is slowed down uniformly until it is within.
  bool retime_held = true;
  /// The re-timing's limit: the model's load as a share of the holding force, in (0, 1]; the
  /// motion planner's own (motion::SuctionModel::max_load).
  double retime_max_load = 0.85;
  double retime_max_time_scale = 4.0;  ///< The re-timing's largest slow-down of a segment, >= 1.
};

/// A camera over the box (closed-loop placing): before each pick it measures where every item
/// the robot has put into the box now is (its position and yaw, with these errors: zero-mean
/// normal per axis, a stream of its own seeded by NoiseOptions::seed; exact without the noise),
/// and the next item's place target is moved horizontally to keep a gap to the items as seen
/// (robopack/sim/place_correction.hpp's place_shift(), the seen boxes for the believed ones):
/// an item that landed a few millimetres off moves the targets of the items beside it. Off by
/// default (docs/execute.md, "The box camera").
struct BoxCameraOptions {
  bool enabled = false;
  double position = 0.0005;  ///< Measurement error of an item's position, each axis [m], >= 0.
  double yaw = 0.005236;     ///< ... of its yaw [rad] (0.3°), >= 0.
  double margin = 0.001;     ///< The gap kept to a seen neighbour: min(this, the plan's gap) [m], >= 0.
  double max_shift = 0.008;  ///< Bound of the target's shift along each horizontal axis [m], >= 0.
};

/// Which pictures to take. Off by default.
struct ExecuteRenderOptions {
  bool keyframes = false;          ///< At each grasp, release and the end.
  double frame_period = 0.0;       ///< > 0: also a frame every this much simulated time [s] (animation).
  int width = 640;                 ///< [px]
  int height = 480;                ///< [px]

  bool enabled() const { return keyframes || frame_period > 0.0; }
};

/// How the execution is simulated and judged.
struct ExecuteOptions {
  VerifyOptions physics;           ///< Time step, friction, transport, tolerances (the physics check's).
  SuctionOptions suction;          ///< The cup.
  ServoOptions servo;              ///< The joint servos.
  NoiseOptions noise;              ///< Errors of the real robot.
  PerceptionOptions perception;    ///< The camera at the pick station (with the noise on).
  BoxCameraOptions box_camera;     ///< The camera over the box (off by default).
  ExecuteRenderOptions render;     ///< Pictures.
  GuardedDescentOptions guard;     ///< The force-guarded descent at the place (robopack/sim/guarded_descent.hpp); on by default.
  double release_gap = 0.005;      ///< Planned height of the item above its target at release [m] (the motion planner's).
  double release_height_tolerance = 0.003;  ///< "Released at the intended height" within this [m], > 0.
  double contact_force_threshold = 0.2;     ///< Contacts below this normal force are ignored [N], >= 0.
  double appear_gap = 0.0005;      ///< Items appear this far above the pick station [m], >= 0.
  double settle_time = 0.5;        ///< Simulated after the last item before the transport [s], >= 0.
  /// The robot controller's speed override in (0, 1]: the trajectories are played along the
  /// same paths s times as fast (accelerations s² times), as a real controller's override does.
  double speed_override = 1.0;
  /// How often a pick the cup does not seal on is tried again, in [0, 10]: the vacuum does not
  /// build up, so the arm backs up along its approach, the camera measures the item again where
  /// it stands (a draw of its own), and the corrected motion is replayed from its start. 3 by
  /// default (docs/execute.md, "Trying a pick again"); without the noise a second try meets the
  /// same pose, so it only costs time.
  int pick_retries = 3;

  /// Throws robopack::Error naming the first bad field and its value.
  void validate() const;
};

/// One unintended contact: the arm or the held item touched something.
struct ContactEvent {
  int item = -1;            ///< Order index of the item being handled.
  std::string subject;      ///< "item 8 (tissue box)" or "the arm (iiwa_link_6)".
  std::string other;        ///< What was touched: "item 5 (snack)", "the container wall", "pick table".
  std::string phase;        ///< "approach", "transfer", "descent", ..., "transport".
  double time = 0.0;        ///< Simulated time of the peak [s].
  double peak_force = 0.0;  ///< Peak normal force [N].
  /// When the held item touched another item or the container: the gap the plan leaves
  /// between the two at their planned poses [m] (0: face to face, so the descent slides
  /// along it); NaN otherwise.
  double planned_gap = std::numeric_limits<double>::quiet_NaN();
};

/// What the re-timing of the held segments did to one of them (robopack/sim/held_retiming.hpp).
struct HeldSegmentTiming {
  std::string phase;          ///< "lift", "transfer", "descent", ...
  double load = 0.0;          ///< The model's peak load of the segment as given, / F_hold.
  double time_scale = 1.0;    ///< Applied (1: left as it was).
  double retimed_load = 0.0;  ///< The model's peak load after the stretch, / F_hold.
  double simulated_load = 0.0;  ///< The simulated cup's peak load in the segment, / F_hold (ItemExecution::peak_suction_load's).
};

/// What happened to one item.
struct ItemExecution {
  int order_index = -1;          ///< Index in Order::items.
  std::string id;                ///< Item id.
  std::string name;              ///< Item name.
  bool has_trajectory = false;   ///< The motion planner gave it a trajectory.
  /// Lip diameter of the cup it was handled with [m]: its trajectory's (ItemTrajectory::
  /// cup_diameter), else the run's (ExecutionResult::cup_diameter); 0 without a trajectory.
  double cup_diameter = 0.0;
  bool picked = false;           ///< The cup sealed and the item left the pick station.
  bool dropped = false;          ///< The seal broke before the release.
  double drop_time = 0.0;        ///< When it dropped [s].
  std::string drop_phase;        ///< During which phase.
  bool released_at_height = false;  ///< Released within release_height_tolerance of the intended height.
  double release_height_error = 0.0;  ///< Item height at release minus the intended height [m].
  double peak_suction_load = 0.0;  ///< Largest load / holding force while held [-].
  double max_cup_tilt = 0.0;     ///< Largest angle of the cup axis from its direction at the grasp while held (straight down for a top grasp; a sideways cup: the horizontal) [rad].
  double peak_acceleration = 0.0;  ///< Largest linear acceleration of the item's centre while held [m/s^2].
  int unintended_contacts = 0;   ///< Contact events while this item was handled.
  double peak_contact_force = 0.0;  ///< Largest of their forces [N].
  double pick_offset = 0.0;      ///< How far the item sat from its nominal pick pose, horizontally [m] (the pick noise).
  double pick_yaw_offset = 0.0;  ///< ... and its yaw off the nominal [rad].
  int pick_retries = 0;          ///< Picks tried again after the cup did not seal (ExecuteOptions::pick_retries).
  bool pick_corrected = false;   ///< The robot grasped at the measured pose (PerceptionOptions).
  double measurement_error = 0.0;  ///< |measured − true| position at the pick station [m] (with the correction).
  double correction_residual = 0.0;  ///< Largest tool-pose residual of the corrected trajectory [m] (solver accuracy).
  double size_measurement_error = 0.0;  ///< Largest |measured − true| full size of the item [m] (PerceptionOptions::size).
  Vec2 place_shift = Vec2::Zero();  ///< The place target's shift by the measured size or the box camera, container x, y [m] (0: as planned).
  /// With the box camera: the largest horizontal distance of an item already in the box from
  /// its planned place, as the camera saw it before this item's pick [m].
  double box_seen_error = 0.0;
  double box_replan_time = 0.0;  ///< With the box camera: CPU time of the observation and the new target [s].
  /// The held segments of a corrected trajectory measured with the motion planner's load
  /// model and re-timed (PerceptionOptions::retime_held; with it off, measured only), with the
  /// simulated peak load of each (empty when the planned trajectory was played).
  std::vector<HeldSegmentTiming> held_timing;
  double grasp_offset = 0.0;     ///< The item's horizontal position in the cup at the grasp, against the planned grasp [m].
  double grasp_yaw_offset = 0.0; ///< ... its rotation against the planned grasp [rad].
  Vec3 placed_position = Vec3::Zero();    ///< Its centre at the end of its own motion, container frame [m].
  double placed_position_error = 0.0;     ///< |position − planned| at the end of its own motion [m].
  double placed_orientation_error = 0.0;  ///< ... orientation error then [rad].
  /// The guarded descent's reactions (robopack/sim/guarded_descent.hpp), in time order; times
  /// are simulated times [s].
  std::vector<DescentCorrection> descent_corrections;
  bool descent_aborted = false;  ///< The guard gave up: the item was lifted back and set aside, not placed.
  std::string descent_report;    ///< The reactions in words (empty: none).
  double settled_position_error = 0.0;    ///< |position − planned| after the last item, before the transport [m].
  double settled_orientation_error = 0.0; ///< ... orientation error then [rad].
  Vec3 final_position = Vec3::Zero();  ///< Centre after the transport, container frame [m].
  double position_error = 0.0;   ///< |final − planned| [m].
  double orientation_error = 0.0;  ///< Rotation angle from the planned orientation [rad].
  double tilt = 0.0;             ///< Tilt of its planned-vertical axis [rad].
  bool tipped = false;           ///< Tilt above physics.topple_tilt.
  bool placed_ok = false;        ///< Within the position and orientation tolerance at the end.
  std::string explanation;       ///< Empty if placed_ok and no contact; else why, in words.
};

/// The outcome of an execution.
struct ExecutionResult {
  std::vector<ItemExecution> items;    ///< Packed items in packing order.
  std::vector<ContactEvent> contacts;  ///< Unintended contacts, in time order.
  int items_total = 0;                 ///< Packed items.
  int items_placed_ok = 0;             ///< Within 5 mm and 3° (the tolerances) after transport.
  int collisions = 0;                  ///< Unintended contact events.
  int dropped = 0;                     ///< Items that fell from the cup.
  int not_picked = 0;                  ///< Items the cup did not seal on, or without trajectory.
  int pick_retries = 0;                ///< Picks tried again after a failed seal, over all items.
  double max_pose_error = 0.0;         ///< Largest position error of a packed item [m].
  double max_orientation_error = 0.0;  ///< Largest orientation error [rad].
  double max_tracking_error = 0.0;     ///< Largest joint tracking error [rad].
  int corrected_picks = 0;             ///< Items grasped at their measured pose.
  double max_correction_residual = 0.0;  ///< Largest ItemExecution::correction_residual [m].
  int place_corrections = 0;           ///< Items whose place target the measured size or the box camera moved (by more than 0.01 mm).
  double max_place_shift = 0.0;        ///< Largest |ItemExecution::place_shift| [m].
  double max_grasp_offset = 0.0;       ///< Largest ItemExecution::grasp_offset of a picked item [m].
  int descent_touches = 0;             ///< Guarded descent: contacts stopped at and corrected.
  int early_releases = 0;              ///< ... supports met early, released there.
  int descent_aborts = 0;              ///< ... items lifted back and set aside.
  int phantom_contacts = 0;            ///< Contacts of an item taken out of the simulation as MuJoCo 2.2.2's box-box
                                       ///< phantoms (google-deepmind/mujoco#3476): deeper than the two boxes overlap
                                       ///< (sim/mujoco_support.hpp); summed over the steps (one lasting 10 steps counts 10).
  std::vector<std::string> descent_reports;  ///< Each item's ItemExecution::descent_report (non-empty ones).
  bool success = false;                ///< All placed ok, no unintended contact, no drop.
  bool simulation_ok = true;           ///< False if MuJoCo reported instability.
  std::vector<std::string> failures;   ///< Each failure in words.
  std::string message;                 ///< One-line verdict.
  double simulated_time = 0.0;         ///< [s]
  double robot_time = 0.0;             ///< Duration of the robot's motions [s].
  double wall_time = 0.0;              ///< [s], pictures excluded.
  /// The run's cup diameter [m] (SuctionOptions::cup_diameter resolved): the cup of the items
  /// whose trajectory names none (each item's: ItemExecution::cup_diameter).
  double cup_diameter = 0.0;
  double holding_force = 0.0;          ///< Its holding force [N].
  double real_time_factor = 0.0;       ///< simulated_time / wall_time.
  std::int64_t steps = 0;              ///< Simulation steps.
};

/// Angle of an item body's rotation `q` from its planned orientation [rad], in [0, π], up to
/// the cuboid's symmetry about its vertical axis: a uniform box turned 180° about z fills
/// the same space (the motion planner uses that symmetry for the cup rotation, so an item
/// may be placed turned by it). The smaller of the angles of q and of q·Rz(π).
double cuboid_orientation_error(const Eigen::Quaterniond& q);

/// cuboid_orientation_error() of an item of oriented size `size` [m]: when its footprint is
/// square (size x and y within 1e-6 m) the quarter turns about z count as symmetries too, as
/// the motion planner's symmetry turns do (it may pick such an item up turned by a quarter turn
/// and place it so: the same space filled, not 90° off).
double cuboid_orientation_error(const Eigen::Quaterniond& q, const Eigen::Vector3d& size);

/// Progress: `stage` "item" (done of total items) or "transport" or "render".
using ExecuteProgressFn = std::function<void(std::string_view stage, int done, int total)>;

/// Execute `plan` of `order` in `cell` along `trajectories` (one per packed item that has a
/// motion; items without are reported as not picked). With options.render enabled, the
/// pictures are appended to `images` (then not null). Throws robopack::Error on bad
/// options, files or MuJoCo errors; failures of the execution are results.
ExecutionResult execute(const Order& order, const Plan& plan, const ExecutionCell& cell,
                        const std::vector<ItemTrajectory>& trajectories, const ExecuteOptions& options,
                        std::vector<Image>* images = nullptr, const ExecuteProgressFn& progress = {});

/// The execution as a physics check, so that pack's screening can rate a candidate by what the
/// robot did (screen_candidates() with a CandidateExecutor): one ItemCheck per item with a
/// trajectory, in packing order; within tolerance = placed ok, toppled = tipped, the errors,
/// tilt and final position after the transport, the settled errors before it (settled within
/// tolerance by `physics`' tolerances, the execution's ExecuteOptions::physics). An item the
/// robot did not place (not picked, set aside) has no pose to compare: its errors stay 0 and
/// its within_tolerance says it. at_rest is true (the execution does not judge it). Pure.
VerifyResult execution_check(const ExecutionResult& execution, const VerifyOptions& physics);

/// Monte-Carlo summary: the execution repeated with noise over K seeds.
struct MonteCarloResult {
  int runs = 0;                         ///< K.
  std::vector<int> order_index;         ///< Packed items in packing order.
  std::vector<double> item_success_rate;  ///< Share of runs in which each was placed ok.
  double placed_ok_share = 0.0;         ///< Placed-ok items over all items of all runs.
  int successful_runs = 0;              ///< Runs with every item placed ok and no contact.
  std::vector<std::string> failures;    ///< "seed 3: ..." for each failure.
  double wall_time = 0.0;               ///< [s]
};

/// Run execute() `runs` times with noise enabled and seeds options.noise.seed + k.
MonteCarloResult monte_carlo(const Order& order, const Plan& plan, const ExecutionCell& cell,
                             const std::vector<ItemTrajectory>& trajectories, const ExecuteOptions& options,
                             int runs, const ExecuteProgressFn& progress = {});

}  // namespace robopack::sim
