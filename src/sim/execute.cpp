#include "robopack/sim/execute.hpp"

#include "mujoco_support.hpp"
#include "renderer.hpp"

#include "robopack/core/error.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/sim/execute_robot.hpp"
#include "robopack/sim/guarded_descent.hpp"
#include "robopack/sim/held_retiming.hpp"
#include "robopack/sim/pick_correction.hpp"
#include "robopack/sim/place_correction.hpp"
#include "robopack/sim/scene.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <locale>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <tuple>

namespace robopack::sim {

using Eigen::VectorXd;

motion::SuctionModel SuctionOptions::capacity(double diameter) const {
  motion::SuctionModel m;
  m.cup_diameter = diameter;
  m.vacuum = vacuum;
  m.friction = shear_friction;
  m.safety_factor = 1.0;  // the simulated cup fails at its physical capacity
  return m;
}

double SuctionOptions::holding_force(double diameter) const { return capacity(diameter).holding_force(); }

double cuboid_orientation_error(const Eigen::Quaterniond& q) {
  const auto angle = [](double w, double x, double y, double z) {
    return 2.0 * std::atan2(std::sqrt(x * x + y * y + z * z), std::abs(w));
  };
  // q·Rz(π) = (w, x, y, z)·(0, 0, 0, 1) = (−z, y, −x, w).
  return std::min(angle(q.w(), q.x(), q.y(), q.z()), angle(-q.z(), q.y(), -q.x(), q.w()));
}

double cuboid_orientation_error(const Eigen::Quaterniond& q, const Eigen::Vector3d& size) {
  const double e = cuboid_orientation_error(q);
  if (!(std::abs(size.x() - size.y()) < 1e-6)) return e;
  const Eigen::Quaterniond quarter(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  return std::min(e, cuboid_orientation_error(q * quarter));  // q·Rz(π/2), and with Rz(π): q·Rz(−π/2)
}

namespace {

std::string num(double v, int decimals = 1) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

/// "the 20 mm cup" of a lip diameter [m] (a tenth of a millimetre where it is not whole).
std::string cup_name(double diameter) {
  const double mm = 1000.0 * diameter;
  return "the " + num(mm, std::abs(mm - std::round(mm)) < 0.05 ? 0 : 1) + " mm cup";
}

/// ", held 2.3 mm and 0.8° off the planned grasp (...)" when the item sat in the cup more
/// than 1 mm or 0.5° off the grasp the plan assumed; else empty.
std::string held_off(const ItemExecution& ex) {
  if (!ex.picked || (ex.grasp_offset <= 0.001 && ex.grasp_yaw_offset <= 0.0087)) return "";
  const std::string why = ex.pick_corrected ? "grasped at the measured pose, " + num(1000 * ex.measurement_error) +
                                                  " mm measurement error"
                                            : "picked at the nominal pose, the item sat " + num(1000 * ex.pick_offset) +
                                                  " mm and " + num(ex.pick_yaw_offset * 180 / std::numbers::pi) +
                                                  "° off it";
  return ", held " + num(1000 * ex.grasp_offset) + " mm and " + num(ex.grasp_yaw_offset * 180 / std::numbers::pi) +
         "° off the planned grasp (" + why + ")";
}

void require(bool ok, const std::string& field, double value, const char* rule) {
  if (!ok) throw Error("execute options: " + field + " = " + std::to_string(value) + ", must be " + rule);
}

std::string read_file(const std::filesystem::path& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(std::string("execute: cannot read the ") + what + " '" + path.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string pose_attrs(const Pose3& X) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(9);
  const Eigen::Quaterniond q(X.linear());
  const Vec3 t = X.translation();
  s << "pos=\"" << t.x() << ' ' << t.y() << ' ' << t.z() << "\" quat=\"" << q.w() << ' ' << q.x() << ' ' << q.y() << ' '
    << q.z() << "\"";
  return s.str();
}

/// Cubic Hermite interpolation of a sampled trajectory with a moving cursor.
class Reference {
 public:
  explicit Reference(const ItemTrajectory* traj) : traj_(traj) {}

  /// q, q̇, q̈ at time t (held at the ends).
  void at(double t, VectorXd& q, VectorXd& qd, VectorXd& qdd) {
    const auto& T = traj_->t;
    const std::size_t n = T.size();
    if (t <= T.front() || n == 1) {
      q = traj_->q.front();
      qd.setZero(q.size());
      qdd.setZero(q.size());
      if (n > 1 && t > T.front()) qd = traj_->qd.front();
      return;
    }
    if (t >= T.back()) {
      q = traj_->q.back();
      qd.setZero(q.size());
      qdd.setZero(q.size());
      return;
    }
    while (cursor_ + 1 < n && T[cursor_ + 1] <= t) ++cursor_;
    while (cursor_ > 0 && T[cursor_] > t) --cursor_;
    const std::size_t k = cursor_;
    const double h = T[k + 1] - T[k];
    const double s = (t - T[k]) / h;
    const VectorXd& p0 = traj_->q[k];
    const VectorXd& p1 = traj_->q[k + 1];
    const VectorXd m0 = traj_->qd[k] * h;
    const VectorXd m1 = traj_->qd[k + 1] * h;
    const double s2 = s * s, s3 = s2 * s;
    q = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
    qd = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h;
    qdd = ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / (h * h);
  }

 private:
  const ItemTrajectory* traj_;
  std::size_t cursor_ = 0;
};

/// A smooth rest-to-rest joint move (quintic blend) from a to b, sampled every dt.
ItemTrajectory transition(const VectorXd& a, const VectorXd& b, const VectorXd& v_max, double dt) {
  double duration = 0.2;
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    const double v = v_max(j) > 0.0 ? 0.5 * v_max(j) : 0.5;
    duration = std::max(duration, 1.875 * std::abs(b(j) - a(j)) / v);  // peak speed of the quintic
  }
  ItemTrajectory tr;
  const int n = std::max(2, static_cast<int>(std::ceil(duration / dt)) + 1);
  for (int i = 0; i < n; ++i) {
    const double t = duration * i / (n - 1);
    const double s = t / duration;
    const double p = s * s * s * (10 - 15 * s + 6 * s * s);
    const double dp = 30 * s * s * (1 - s) * (1 - s) / duration;
    tr.t.push_back(t);
    tr.q.push_back(a + p * (b - a));
    tr.qd.push_back(dp * (b - a));
  }
  tr.t_grasp = tr.t_release = duration;
  return tr;
}

/// The motion `tr` played backwards from its time `until` to its start: the samples before
/// `until` in reverse order, velocities negated, from rest at the configuration at `until`
/// (with none before it, that configuration alone: Reference holds it, duration 0).
ItemTrajectory reversed_before(const ItemTrajectory& tr, double until) {
  ItemTrajectory back;
  back.item = tr.item;
  VectorXd q, qd, qdd;
  Reference(&tr).at(until, q, qd, qdd);
  back.t.push_back(0.0);
  back.q.push_back(q);
  back.qd.push_back(VectorXd::Zero(q.size()));
  for (std::size_t i = tr.t.size(); i-- > 0;) {
    if (tr.t[i] > until - 1e-6) continue;
    back.t.push_back(until - tr.t[i]);
    back.q.push_back(tr.q[i]);
    back.qd.push_back(-tr.qd[i]);
  }
  back.t_grasp = back.t_release = back.t.back();
  return back;
}

/// What a geom belongs to.
struct GeomOwner {
  enum class Kind { Other, Robot, Tool, Item, Container, Fixed } kind = Kind::Other;
  int index = -1;  // item slot or fixed box
  std::string label;
};

struct ItemSlot : detail::ItemIds {
  int eq = 0;  // the suction weld
};

/// Suction state of the item being handled.
enum class Cup { Idle, Held, Released, NotSealed, Dropped };

struct EventKey {
  int item;
  std::string subject, other, phase;
  bool operator<(const EventKey& o) const {
    return std::tie(item, subject, other, phase) < std::tie(o.item, o.subject, o.other, o.phase);
  }
};

/// The state of one Executor::run(): the noise streams, the joint limits, what the cell believes
/// of the items in the box, the arm's configuration, the frames rendered, a pick to be tried again.
struct RunState {
  RunState(const ExecuteOptions& opt, const RobotMjcf& robot, int joints, std::vector<Image>* frames);
  int n_joints = 0;
  double dt = 0.0;
  std::mt19937_64 rng;             // the items' and the servos' noise
  std::mt19937_64 perception_rng;  // the camera's pose measurement errors
  std::mt19937_64 size_rng;        // its size measurement errors
  std::mt19937_64 retry_rng;       // its second looks after a failed seal
  std::mt19937_64 box_rng;         // the box camera's measurement errors
  VectorXd q_lower, q_upper;
  std::vector<BelievedBox> believed;
  std::vector<char> in_box;
  VectorXd q_now;  // the arm's configuration between motions
  std::vector<Image>* images = nullptr;
  double render_wall = 0.0;  // wall time spent rendering [s]
  double next_frame = 0.0;
  int frame = 0;
  // Set when the cup did not seal and the pick is to be tried again: the motion stops there
  // (at `retry_from`, the item's motion time).
  bool retry_pick = false;
  double retry_from = 0.0;
};

/// One try at an item's pick: where it stands, what the camera measured, the grasp and place
/// corrections, and the trajectory played.
struct PickAttempt {
  Vec3 offset = Vec3::Zero();    // off its nominal pick pose: x, y [m], yaw [rad]
  Vec3 appeared = Vec3::Zero();  // its position at the pick station before the grasp
  VectorXd tool_from, tool_to;   // the tool's joints before and during the motion
  Pose3 X_tool_grasp = Pose3::Identity();    // the planned tool pose at the grasp
  Pose3 X_item_nominal = Pose3::Identity();  // the item's nominal pose at the pick station
  bool sized = false;            // the size measured and the place corrected
  Vec3 measured_half = Vec3::Zero();
  GraspOnMeasuredFace on_face;
  std::optional<CorrectedTrajectory> corrected, shifted;  // the pick and the place corrections
  std::optional<ItemTrajectory> retimed;
  Pose3 T_tool_item = Pose3::Identity();  // where the item sits in the cup
  Vec3 believed_centre = Vec3::Zero(), believed_size = Vec3::Zero();
  const ItemTrajectory& played(const ItemTrajectory& planned) const {
    return retimed ? *retimed : shifted ? shifted->trajectory : corrected ? corrected->trajectory : planned;
  }
};

/// The cup and the item while a motion is played.
struct ItemPlay {
  Cup cup = Cup::Idle;
  double overload_since = -1.0;
  std::string overload_phase;  // the phase the overload began in (a drop is reported there)
  double lift_end = 0.0;
  Vec3 planned = Vec3::Zero();
  bool grasp_checked = false, release_done = false;
  bool tool_turns = false;
  // The cup's tilt is judged from its direction at the grasp: down for a top grasp, the
  // horizontal for a sideways cup.
  Vec3 cup_ref = Vec3(0, 0, -1);
  Vec3 release_offset = Vec3::Zero();  // the guard's move at the release
};

class Executor {
 public:
  Executor(const Order& order, const Plan& plan, const ExecutionCell& cell, const ExecuteOptions& options)
      : order_(order), plan_(plan), cell_(cell), opt_(options) {
    VerifyOptions physics = options.physics;
    physics.render.width = std::max(physics.render.width, options.render.width);
    physics.render.height = std::max(physics.render.height, options.render.height);
    scene_ = build_scene(order, plan, physics);
    build_model();
  }

  ExecutionResult run(const std::vector<ItemTrajectory>& trajectories, std::vector<Image>* images,
                      const ExecuteProgressFn& progress);

 private:
  void build_model();
  // The stages of run(), in order.
  void perturb_servos(RunState& state);
  std::map<int, const ItemTrajectory*> index_trajectories(const std::vector<ItemTrajectory>& trajectories,
                                                          std::vector<ItemTrajectory>& scaled) const;
  void execute_item(RunState& state, int k, const ItemTrajectory& planned_tr, ExecutionResult& result);
  PickAttempt prepare_pick(RunState& state, int k, int attempt, const ItemTrajectory& planned_tr,
                           std::optional<Vec3>& size_measured, ItemExecution& ex);
  void measure_size(RunState& state, int k, PickAttempt& p, std::optional<Vec3>& size_measured, ItemExecution& ex);
  void correct_pick(RunState& state, int k, int attempt, const ItemTrajectory& planned_tr, PickAttempt& p,
                    ItemExecution& ex);
  void shift_place(RunState& state, int k, const ItemTrajectory& planned_tr, PickAttempt& p, ItemExecution& ex);
  void see_box(RunState& state, int k, ItemExecution& ex);
  void retime(int k, PickAttempt& p, ItemExecution& ex);
  ItemPlay play_item(RunState& state, int k, int attempt, const PickAttempt& p, const ItemTrajectory& tr,
                     ItemExecution& ex);
  void item_step(RunState& state, int k, int attempt, const PickAttempt& p, const ItemTrajectory& tr,
                 GuardedDescent& guard, ItemPlay& play, ItemExecution& ex, double t);
  void grasp(RunState& state, int k, int attempt, const PickAttempt& p, ItemPlay& play, ItemExecution& ex, double t);
  void held_step(int k, const ItemTrajectory& tr, const std::string& phase, ItemPlay& play, ItemExecution& ex,
                 double t, double dt);
  void finish_item(RunState& state, int k, const PickAttempt& p, const ItemPlay& play, ExecutionResult& result);
  void settle_and_transport(RunState& state, ExecutionResult& result, const ExecuteProgressFn& progress);
  void judge(ExecutionResult& result) const;
  std::string explain_off(const ExecutionResult& result, int k) const;
  void summarize(ExecutionResult& result, double wall);
  // Steps and frames.
  template <class EachStep>
  void advance(RunState& state, double duration, Reference& ref, EachStep&& each_step);
  void maybe_frame(RunState& state);
  void keyframe(RunState& state, const std::string& name);
  /// The cup axis's tilt from `cup_ref` now [rad].
  double cup_tilt(const Vec3& cup_ref) const;
  std::string item_label(int slot) const {
    const Item& it = order_.items[scene_.items[slot].order_index];
    return "item " + std::to_string(scene_.items[slot].order_index + 1) + " (" + it.name + ")";
  }
  void park(int slot) {
    const ItemSlot& s = slots_[slot];
    mjtNum* q = d_->qpos + s.qpos;
    const Vec3 p = scene_.items[slot].park_position;
    q[0] = p.x(), q[1] = p.y(), q[2] = p.z(), q[3] = 1, q[4] = q[5] = q[6] = 0;
    for (int j = 0; j < 6; ++j) d_->qvel[s.dof + j] = 0;
  }
  /// Put item `slot` at the pick station (with the pick and size noise); returns its offset
  /// from the nominal pick pose (x, y [m], yaw [rad]).
  Vec3 appear(int slot, std::mt19937_64& rng);
  /// Where item `slot` stands at the pick station now: x, y [m] and yaw [rad] off its nominal
  /// pick pose (appear()'s offsets, measured).
  Vec3 standing_offset(int slot) const;
  /// Tool pose and Jacobian at arm configuration q (a scratch mjData; the simulation's is untouched).
  void tool_kinematics(const VectorXd& q, Pose3& X, Eigen::Matrix<double, 6, Eigen::Dynamic>& J);
  /// The item's nominal pose at the pick station (its nominal size; the world is the container frame).
  Pose3 nominal_pick_pose(int slot) const {
    Pose3 X = X_c_pick_;
    X.translate(Vec3(0, 0, 0.5 * scene_.items[slot].size.z() + opt_.appear_gap));
    return X;
  }
  /// Where the container's frame is now (it moves in the transport) [m].
  Vec3 box_position() const {
    return Vec3(d_->xpos[3 * box_.body], d_->xpos[3 * box_.body + 1], d_->xpos[3 * box_.body + 2]);
  }
  /// Pose of MuJoCo body `body` now.
  Pose3 body_pose(int body) const {
    Pose3 X = Pose3::Identity();
    X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d_->xmat + 9 * body);
    X.translation() = Vec3(d_->xpos[3 * body], d_->xpos[3 * body + 1], d_->xpos[3 * body + 2]);
    return X;
  }
  void control(double t_item, Reference& ref);
  void step(double t_item, Reference& ref) {
    for (std::size_t k = 0; k < slots_.size(); ++k)
      if (parked_[k]) park(static_cast<int>(k));
    if (box_driven_) {  // the transport: driven dynamically, as in verify()
      detail::drive_container(d_.get(), box_, opt_.physics.container_mass, box_x_.data(), box_v_.data(), box_a_.data());
    } else {  // clamped on its table while the robot works
      d_->qpos[box_.qpos_x] = d_->qpos[box_.qpos_y] = 0.0;
      d_->qvel[box_.dof_x] = d_->qvel[box_.dof_y] = 0.0;
    }
    mj_step1(m_.get(), d_.get());
    phantom_contacts_ += detail::drop_phantom_contacts(m_.get(), d_.get());
    control(t_item, ref);
    mj_step2(m_.get(), d_.get());
    ++steps_;
  }
  /// Whether item `slot` touches the pick station's support now.
  bool on_pick_support(int slot) const {
    const int g = slots_[slot].geom;
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& c = d_->contact[i];
      if ((c.geom1 == g && c.geom2 == pick_support_) || (c.geom2 == g && c.geom1 == pick_support_)) return true;
    }
    return false;
  }
  std::string phase_at(const ItemTrajectory& tr, double t) const {
    for (const auto& [name, end] : tr.phases)
      if (t <= end + 1e-9) return name;
    return tr.phases.empty() ? "motion" : "after the motion";
  }
  /// Position and orientation error of item `slot` against its plan now [m], [rad] (the
  /// container's displacement removed).
  std::pair<double, double> pose_error(int slot) const {
    const ItemSlot& s = slots_[slot];
    const Vec3 c(d_->xpos[3 * s.body], d_->xpos[3 * s.body + 1], d_->xpos[3 * s.body + 2]);
    const Vec3 box = box_position();
    const mjtNum* q = d_->qpos + s.qpos + 3;
    return {(c - box - scene_.items[slot].planned_position).norm(),
            cuboid_orientation_error(Eigen::Quaterniond(q[0], q[1], q[2], q[3]), scene_.items[slot].size)};
  }
  /// Check the cup seal on item `slot`; empty if it seals, else why not.
  std::string seal(int slot) const;
  /// The cup's load on the held item / the holding force.
  double suction_load(int slot) const;
  /// What the wrist force/torque sensor gives the guarded descent: the contact wrench on the
  /// tool and held item `slot`, about where the item sits by the grasp (T_tool_item).
  DescentSense descent_sense(int slot, const Pose3& T_tool_item, const Vec3& half) const;
  void record_contacts(int slot, Cup cup, double t_item, const std::string& phase, bool intended_support,
                       bool after_release);
  Image render(const std::string& name);
  /// The gap between item `slot` and geom `g` (an item or the container) at their planned
  /// poses [m]: the largest separation along an axis of their boxes; NaN for other geoms.
  double planned_gap(int slot, int g) const {
    const auto box = [&](int geom, Vec3& c, Vec3& h) {
      const GeomOwner& o = owner_[geom];
      if (o.kind == GeomOwner::Kind::Item) {
        c = scene_.items[o.index].planned_position, h = 0.5 * scene_.items[o.index].size;
      } else if (o.kind == GeomOwner::Kind::Container && m_->geom_type[geom] == mjGEOM_BOX) {
        c = Vec3(m_->geom_pos[3 * geom], m_->geom_pos[3 * geom + 1], m_->geom_pos[3 * geom + 2]);
        h = Vec3(m_->geom_size[3 * geom], m_->geom_size[3 * geom + 1], m_->geom_size[3 * geom + 2]);
      } else {
        return false;
      }
      return true;
    };
    Vec3 ca, ha, cb, hb;
    if (!box(slots_[slot].geom, ca, ha) || !box(g, cb, hb)) return std::numeric_limits<double>::quiet_NaN();
    return ((ca - cb).cwiseAbs() - ha - hb).maxCoeff();
  }

  const Order& order_;
  const Plan& plan_;
  const ExecutionCell& cell_;
  ExecuteOptions opt_;  // a copy: the cup diameter is resolved from the tool
  Scene scene_;
  RobotMjcf robot_;
  detail::ModelPtr m_;
  detail::DataPtr d_;
  std::vector<ItemSlot> slots_;
  std::vector<char> parked_;
  std::vector<GeomOwner> owner_;
  int phantom_contacts_ = 0;  // ExecuteResult::phantom_contacts
  std::vector<int> arm_qpos_, arm_dof_;
  VectorXd kp_, kd_, q_offset_, v_max_, effort_;
  int tcp_body_ = 0, pick_support_ = -1;
  std::vector<int> tool_body_;  // per RobotMjcf::tool_joints: the body it turns
  VectorXd tool_now_;           // the tool's joint values now [rad]
  /// Turn the tool's joint bodies to `q` (kinematically: the bodies' poses in their parents).
  void set_tool(const VectorXd& q) {
    for (std::size_t k = 0; k < tool_body_.size(); ++k) {
      const ToolJoint& tj = robot_.tool_joints[k];
      const Eigen::Quaterniond r(tj.X_parent_joint.linear() *
                                 Eigen::AngleAxisd(q(static_cast<Eigen::Index>(k)), tj.axis).toRotationMatrix());
      mjtNum* bq = m_->body_quat + 4 * tool_body_[k];
      bq[0] = r.w(), bq[1] = r.x(), bq[2] = r.y(), bq[3] = r.z();
    }
    tool_now_ = q;
  }
  // The cup on the tool now: its lip diameter [m] (the seal and the load use it), and the
  // tool's "cup" cylinder in the model (-1: none) with its radius and bounding sphere as built.
  double cup_ = 0.0;
  int cup_geom_ = -1;
  double tool_cup_radius_ = 0.0, tool_cup_rbound_ = 0.0;
  /// Find the tool's cup cylinder in the model (build_model()).
  void find_cup_geom();
  /// Put the cup of lip diameter `diameter` [m] on the tool, as a rack swaps it before an
  /// item's approach (nothing held): the seal and the load use it, and the tool's cup cylinder
  /// takes its radius (0: the run's cup, SuctionOptions::cup_diameter, with the cylinder as the
  /// tool URDF has it).
  void fit_cup(double diameter);
  detail::ContainerIds box_;
  Pose3 X_c_pick_ = Pose3::Identity();
  std::int64_t steps_ = 0;
  double time_ = 0.0;
  double max_tracking_ = 0.0;
  std::map<EventKey, int> event_index_;
  std::vector<ContactEvent> events_;
  std::vector<double> mass_;
  std::optional<detail::Renderer> renderer_;
  VectorXd scratch_a_, scratch_b_;
  std::vector<mjtNum> jacp_, kin_jacp_, kin_jacr_;
  detail::DataPtr kin_d_;  // scratch data of tool_kinematics()
  int held_slot_ = -1;
  GuardedDescent* guard_ = nullptr;  // the guarded descent of the motion being played
  // The container's reference during the transport (position, velocity, acceleration).
  bool box_driven_ = false;
  Vec2 box_x_ = Vec2::Zero(), box_v_ = Vec2::Zero(), box_a_ = Vec2::Zero();
};

void Executor::build_model() {
  const Pose3 X_c_w = cell_.X_world_container.inverse();
  RobotMjcfOptions ro;
  ro.armature = opt_.servo.armature;
  ro.joint_damping = opt_.servo.joint_damping;
  ro.friction = opt_.physics.friction;
  ro.base_link = cell_.base_link;
  ro.tip_link = cell_.tip_link;
  ro.packages = cell_.packages;
  ro.arm_dir = cell_.robot_urdf.parent_path();
  ro.tool_dir = cell_.tool_urdf.parent_path();
  robot_ = robot_mjcf(read_file(cell_.robot_urdf, "robot URDF"),
                      cell_.tool_urdf.empty() ? std::string() : read_file(cell_.tool_urdf, "tool URDF"),
                      X_c_w * cell_.X_world_base, ro, cell_.robot_urdf.filename().string());
  if (!(opt_.suction.cup_diameter > 0.0)) opt_.suction.cup_diameter = robot_.cup_diameter > 0.0 ? robot_.cup_diameter : 0.040;
  cup_ = opt_.suction.cup_diameter;
  X_c_pick_ = X_c_w * cell_.X_world_pick;
  if (X_c_pick_.linear().col(2).z() < 1.0 - 1e-6) throw Error("execute: cell pick station: its z axis must point up");

  std::ostringstream w;
  w.imbue(std::locale::classic());
  w.precision(9);
  for (std::size_t k = 0; k < cell_.obstacles.size(); ++k) {
    const CellBox& b = cell_.obstacles[k];
    if (!(b.size.minCoeff() > 0.0)) throw Error("execute: cell obstacle '" + b.name + "': size must be > 0");
    const Vec3 h = 0.5 * b.size;
    w << "    <geom name=\"fixed_" << k << "\" type=\"box\" " << pose_attrs(X_c_w * b.X_world_box) << " size=\"" << h.x()
      << ' ' << h.y() << ' ' << h.z() << "\" rgba=\"0.55 0.57 0.6 1\" friction=\"" << opt_.physics.friction
      << " 0.005 0.0001\" contype=\"" << CollisionBits::fixed_type << "\" conaffinity=\"" << CollisionBits::fixed_affinity
      << "\"/>\n";
  }
  w << robot_.bodies;
  std::ostringstream tail;
  tail.imbue(std::locale::classic());
  tail << "  <equality>\n";
  for (const SceneItem& item : scene_.items)
    tail << "    <weld name=\"suction_" << item.body << "\" body1=\"" << cell_.tcp_link << "\" body2=\"" << item.body
         << "\" active=\"false\" solref=\"" << std::max(0.004, 2.0 * opt_.physics.timestep) << " 1\"/>\n";
  tail << "  </equality>\n  <actuator>\n" << robot_.actuators << "  </actuator>\n";

  std::string mjcf = scene_.mjcf;
  const std::string end_world = "  </worldbody>\n";
  const std::size_t at = mjcf.rfind(end_world);
  if (at == std::string::npos) throw Error("execute: the physics-check scene has no </worldbody>");
  mjcf.insert(at + end_world.size(), tail.str());
  mjcf.insert(at, w.str());
  if (!robot_.assets.empty()) {  // the arm's meshes, before the world body
    const std::size_t world = mjcf.find("  <worldbody>");
    if (world == std::string::npos) throw Error("execute: the physics-check scene has no <worldbody>");
    mjcf.insert(world, "  <asset>\n" + robot_.assets + "  </asset>\n");
  }

  m_ = detail::load_model(mjcf);
  d_.reset(mj_makeData(m_.get()));
  const mjModel* m = m_.get();

  // Geom owners and collision classes.
  owner_.assign(static_cast<std::size_t>(m->ngeom), GeomOwner{});
  const int container_body = detail::object_id(m, mjOBJ_BODY, "container");
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == container_body) {
      owner_[g] = {GeomOwner::Kind::Container, -1, "the container"};
      m_->geom_contype[g] = CollisionBits::container_type;
      m_->geom_conaffinity[g] = CollisionBits::container_affinity;
      const char* name = mj_id2name(m, mjOBJ_GEOM, g);
      if (name != nullptr && std::string(name) == "floor") owner_[g].label = "the container floor";
      else if (name != nullptr) owner_[g].label = std::string("the container wall (") + name + ")";
    }
  for (const std::string& name : robot_.geoms) {
    const int g = detail::object_id(m, mjOBJ_GEOM, name);
    const bool tool = std::find(robot_.tool_geoms.begin(), robot_.tool_geoms.end(), name) != robot_.tool_geoms.end();
    owner_[g] = {tool ? GeomOwner::Kind::Tool : GeomOwner::Kind::Robot, -1,
                 std::string(tool ? "the tool (" : "the arm (") + name.substr(0, name.find('/')) + ")"};
  }
  find_cup_geom();
  // The fixed box under the pick frame supports the items there.
  const Vec3 pick = X_c_pick_.translation();
  double best = 0.05;
  for (std::size_t k = 0; k < cell_.obstacles.size(); ++k) {
    const int g = detail::object_id(m, mjOBJ_GEOM, "fixed_" + std::to_string(k));
    owner_[g] = {GeomOwner::Kind::Fixed, static_cast<int>(k), "the " + cell_.obstacles[k].name};
    const CellBox& b = cell_.obstacles[k];
    const Pose3 X = X_c_w * b.X_world_box;
    const Vec3 local = X.inverse() * pick;
    const double top_gap = std::abs(local.z() - 0.5 * b.size.z());
    if (std::abs(local.x()) <= 0.5 * b.size.x() && std::abs(local.y()) <= 0.5 * b.size.y() && top_gap < best) {
      best = top_gap;
      pick_support_ = g;
    }
  }
  for (std::size_t k = 0; k < scene_.items.size(); ++k) {
    const SceneItem& item = scene_.items[k];
    ItemSlot s;
    static_cast<detail::ItemIds&>(s) = detail::item_ids(m, item.body);
    s.eq = detail::object_id(m, mjOBJ_EQUALITY, "suction_" + item.body);
    owner_[s.geom] = {GeomOwner::Kind::Item, static_cast<int>(k), item_label(static_cast<int>(k))};
    slots_.push_back(s);
    mass_.push_back(m->body_mass[s.body]);
  }
  parked_.assign(slots_.size(), 1);
  tcp_body_ = detail::object_id(m, mjOBJ_BODY, cell_.tcp_link);
  for (const ToolJoint& tj : robot_.tool_joints) tool_body_.push_back(detail::object_id(m, mjOBJ_BODY, tj.body));
  tool_now_ = VectorXd::Zero(static_cast<Eigen::Index>(tool_body_.size()));
  box_ = detail::container_ids(m);

  const int n = static_cast<int>(robot_.joints.size());
  arm_qpos_.resize(static_cast<std::size_t>(n));
  arm_dof_.resize(static_cast<std::size_t>(n));
  v_max_.resize(n);
  effort_.resize(n);
  for (int j = 0; j < n; ++j) {
    const int id = detail::object_id(m, mjOBJ_JOINT, robot_.joints[j].name);
    arm_qpos_[j] = m->jnt_qposadr[id];
    arm_dof_[j] = m->jnt_dofadr[id];
    v_max_(j) = robot_.joints[j].velocity;
    effort_(j) = robot_.joints[j].effort;
    if (detail::object_id(m, mjOBJ_ACTUATOR, robot_.joints[j].name) != j)
      throw Error("execute: motor order differs from joint order");
  }
  const double w_n = 2.0 * std::numbers::pi * opt_.servo.bandwidth_hz;
  kp_ = VectorXd::Constant(n, w_n * w_n);
  kd_ = VectorXd::Constant(n, 2.0 * opt_.servo.damping_ratio * w_n);
  q_offset_ = VectorXd::Zero(n);
  scratch_a_ = VectorXd::Zero(m->nv);
  scratch_b_ = VectorXd::Zero(m->nv);
  jacp_.assign(static_cast<std::size_t>(3 * m->nv), 0.0);
  kin_jacp_.assign(static_cast<std::size_t>(3 * m->nv), 0.0);
  kin_jacr_.assign(static_cast<std::size_t>(3 * m->nv), 0.0);
  kin_d_.reset(mj_makeData(m));
}

// The tool's cup: its collision cylinder named "cup" (robot_mjcf() names the geom
// "<link>/cup"), the first, as motion::tool_cup_diameter() finds it.
void Executor::find_cup_geom() {
  const mjModel* m = m_.get();
  const std::string_view suffix = "/cup";
  for (const std::string& name : robot_.tool_geoms) {
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    const int g = detail::object_id(m, mjOBJ_GEOM, name);
    if (m->geom_type[g] != mjGEOM_CYLINDER) continue;
    cup_geom_ = g;
    tool_cup_radius_ = m->geom_size[3 * g];
    tool_cup_rbound_ = m->geom_rbound[g];
    return;
  }
}

void Executor::fit_cup(double diameter) {
  cup_ = diameter > 0.0 ? diameter : opt_.suction.cup_diameter;
  if (cup_geom_ < 0) return;
  // MuJoCo 2.2's cylinder: size = (radius, half length); its bounding sphere (rbound) is
  // sqrt(r² + h²), what the compiler gives it (no geom_aabb in this version).
  const double r = diameter > 0.0 ? 0.5 * diameter : tool_cup_radius_;
  const double h = m_->geom_size[3 * cup_geom_ + 1];
  m_->geom_size[3 * cup_geom_] = r;
  m_->geom_rbound[cup_geom_] = diameter > 0.0 ? std::sqrt(r * r + h * h) : tool_cup_rbound_;
}

void Executor::tool_kinematics(const VectorXd& q, Pose3& X, Eigen::Matrix<double, 6, Eigen::Dynamic>& J) {
  const mjModel* m = m_.get();
  mjData* d = kin_d_.get();
  const int n = static_cast<int>(arm_qpos_.size());
  for (int j = 0; j < n; ++j) d->qpos[arm_qpos_[j]] = q(j);
  mj_kinematics(m, d);
  mj_comPos(m, d);  // cdof, for mj_jac
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * tcp_body_);
  X.translation() = Vec3(d->xpos[3 * tcp_body_], d->xpos[3 * tcp_body_ + 1], d->xpos[3 * tcp_body_ + 2]);
  mj_jac(m, d, kin_jacp_.data(), kin_jacr_.data(), d->xpos + 3 * tcp_body_, tcp_body_);
  J.resize(6, n);
  for (int j = 0; j < n; ++j)
    for (int r = 0; r < 3; ++r) {
      J(r, j) = kin_jacp_[static_cast<std::size_t>(r * m->nv + arm_dof_[j])];
      J(3 + r, j) = kin_jacr_[static_cast<std::size_t>(r * m->nv + arm_dof_[j])];
    }
}

Vec3 Executor::appear(int slot, std::mt19937_64& rng) {
  const ItemSlot& s = slots_[slot];
  Vec3 half = 0.5 * scene_.items[slot].size;
  double dx = 0, dy = 0, yaw = 0;
  if (opt_.noise.enabled) {
    std::normal_distribution<double> pos(0.0, opt_.noise.pick_position), ang(0.0, opt_.noise.pick_yaw),
        size(0.0, opt_.noise.size);
    dx = pos(rng), dy = pos(rng), yaw = ang(rng);
    for (int a = 0; a < 3; ++a) half(a) = std::max(0.25 * half(a), half(a) + 0.5 * size(rng));
  }
  for (int a = 0; a < 3; ++a) m_->geom_size[3 * s.geom + a] = half(a);
  m_->geom_rbound[s.geom] = half.norm();
  const Vec3 p = X_c_pick_ * Vec3(dx, dy, half.z() + opt_.appear_gap);
  const Eigen::Quaterniond q(X_c_pick_.linear() * Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix());
  mjtNum* qp = d_->qpos + s.qpos;
  qp[0] = p.x(), qp[1] = p.y(), qp[2] = p.z(), qp[3] = q.w(), qp[4] = q.x(), qp[5] = q.y(), qp[6] = q.z();
  for (int j = 0; j < 6; ++j) d_->qvel[s.dof + j] = 0;
  m_->geom_contype[s.geom] = CollisionBits::item_type;
  m_->geom_conaffinity[s.geom] = CollisionBits::item_affinity;
  parked_[slot] = 0;
  return Vec3(dx, dy, yaw);
}

Vec3 Executor::standing_offset(int slot) const {
  const Pose3 X = X_c_pick_.inverse() * body_pose(slots_[slot].body);
  return Vec3(X.translation().x(), X.translation().y(), std::atan2(X.linear()(1, 0), X.linear()(0, 0)));
}

void Executor::control(double t_item, Reference& ref) {
  const int n = static_cast<int>(arm_qpos_.size());
  VectorXd q, qd, qdd;
  ref.at(t_item, q, qd, qdd);
  if (guard_ != nullptr) guard_->modify(q, qd, qdd);  // the guarded descent's rate and tool offset
  q += q_offset_;
  VectorXd acc(n);
  for (int j = 0; j < n; ++j) {
    const double e = q(j) - d_->qpos[arm_qpos_[j]];
    const double ed = qd(j) - d_->qvel[arm_dof_[j]];
    max_tracking_ = std::max(max_tracking_, std::abs(e - q_offset_(j)));
    acc(j) = (opt_.servo.feed_forward ? qdd(j) : 0.0) + kp_(j) * e + kd_(j) * ed;
  }
  // τ = M(q) a + c(q, q̇) + g(q): M a by mj_mulM on a vector nonzero at the arm's dofs only
  // (the arm is its own kinematic tree, so the product's arm rows are the arm block's).
  scratch_a_.setZero();
  for (int j = 0; j < n; ++j) scratch_a_(arm_dof_[j]) = acc(j);
  mj_mulM(m_.get(), d_.get(), scratch_b_.data(), scratch_a_.data());
  VectorXd payload = VectorXd::Zero(n);
  if (held_slot_ >= 0) {  // payload gravity: τ += −Jᵀ m g at the item's centre
    const int body = slots_[held_slot_].body;
    mj_jac(m_.get(), d_.get(), jacp_.data(), nullptr, d_->xipos + 3 * body, tcp_body_);
    const int nv = m_->nv;
    for (int j = 0; j < n; ++j)
      for (int r = 0; r < 3; ++r)
        payload(j) -= jacp_[static_cast<std::size_t>(r * nv + arm_dof_[j])] * mass_[held_slot_] * m_->opt.gravity[r];
  }
  for (int j = 0; j < n; ++j) {
    const int dof = arm_dof_[j];
    double tau = d_->qfrc_bias[dof];
    tau += opt_.servo.feed_forward ? scratch_b_(dof) : d_->qM[m_->dof_Madr[dof]] * acc(j);
    tau += payload(j);
    // the joint's own viscous friction is compensated as a real drive would
    tau += opt_.servo.joint_damping * d_->qvel[dof];
    d_->ctrl[j] = std::clamp(tau, -effort_(j), effort_(j));
  }
}

std::string Executor::seal(int slot) const {
  const ItemSlot& s = slots_[slot];
  const mjtNum* R = d_->xmat + 9 * s.body;  // row-major
  const Eigen::Matrix3d Ri = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R);
  const Vec3 c(d_->xpos[3 * s.body], d_->xpos[3 * s.body + 1], d_->xpos[3 * s.body + 2]);
  const Vec3 half(m_->geom_size[3 * s.geom], m_->geom_size[3 * s.geom + 1], m_->geom_size[3 * s.geom + 2]);
  const Eigen::Matrix3d Rt =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d_->xmat + 9 * tcp_body_);
  const Vec3 p(d_->xpos[3 * tcp_body_], d_->xpos[3 * tcp_body_ + 1], d_->xpos[3 * tcp_body_ + 2]);
  const Vec3 n = Rt.col(2);  // cup axis, out of the tool
  // The face the cup meets: the item face whose outward normal is most opposed to n.
  int axis = 0;
  double best = 0;
  for (int a = 0; a < 3; ++a)
    if (std::abs(Ri.col(a).dot(n)) > best) best = std::abs(Ri.col(a).dot(n)), axis = a;
  const double sign = Ri.col(axis).dot(n) < 0 ? 1.0 : -1.0;
  const Vec3 normal = sign * Ri.col(axis);
  const Vec3 local = Ri.transpose() * (p - c);
  const double gap = local(axis) * sign - half(axis);
  const double tilt = std::acos(std::clamp(-normal.dot(n), -1.0, 1.0));
  const double r = 0.5 * cup_;
  double outside = 0;
  for (int a = 0; a < 3; ++a)
    if (a != axis) outside = std::max(outside, std::abs(local(a)) + r - half(a));
  std::string why;
  if (std::abs(gap) > opt_.suction.seal_distance)
    why += "the cup lip is " + num(1000 * gap) + " mm " + (gap > 0 ? "above" : "into") + " the face";
  if (tilt > opt_.suction.seal_tilt)
    why += (why.empty() ? "" : ", ") + std::string("the cup is tilted ") + num(tilt * 180 / std::numbers::pi) + "°";
  if (outside > 1e-4)
    why += (why.empty() ? "" : ", ") + cup_name(cup_) + " overhangs the face edge by " + num(1000 * outside) + " mm";
  return why;
}

double Executor::suction_load(int slot) const {
  const ItemSlot& s = slots_[slot];
  const mjModel* m = m_.get();
  const mjData* d = d_.get();
  const double mass = mass_[slot];
  const Vec3 c(d->xipos[3 * s.body], d->xipos[3 * s.body + 1], d->xipos[3 * s.body + 2]);
  const Vec3 a(d->qacc[s.dof], d->qacc[s.dof + 1], d->qacc[s.dof + 2]);
  const Vec3 g(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  Vec3 F = mass * (a - g);
  // Moment about the centre: I α + ω × I ω (body frame), to world.
  const Eigen::Matrix3d Rb = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * s.body);
  const Eigen::Quaterniond iq(m->body_iquat[4 * s.body], m->body_iquat[4 * s.body + 1], m->body_iquat[4 * s.body + 2],
                              m->body_iquat[4 * s.body + 3]);
  const Eigen::Matrix3d Ri = iq.toRotationMatrix();
  const Eigen::Matrix3d I =
      Ri * Vec3(m->body_inertia[3 * s.body], m->body_inertia[3 * s.body + 1], m->body_inertia[3 * s.body + 2]).asDiagonal() *
      Ri.transpose();
  const Vec3 alpha(d->qacc[s.dof + 3], d->qacc[s.dof + 4], d->qacc[s.dof + 5]);
  const Vec3 omega(d->qvel[s.dof + 3], d->qvel[s.dof + 4], d->qvel[s.dof + 5]);
  Vec3 M = Rb * (I * alpha + omega.cross(I * omega));
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    if (con.geom1 != s.geom && con.geom2 != s.geom) continue;
    const int other = con.geom1 == s.geom ? con.geom2 : con.geom1;
    if (owner_[other].kind == GeomOwner::Kind::Tool) continue;  // part of the cup's wrench
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    const Eigen::Matrix3d Fr = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(con.frame);
    Vec3 fw = Fr.transpose() * Vec3(f[0], f[1], f[2]);  // on geom2
    if (con.geom1 == s.geom) fw = -fw;
    const Vec3 x(con.pos[0], con.pos[1], con.pos[2]);
    F -= fw;
    M -= (x - c).cross(fw);
  }
  const Eigen::Matrix3d Rt = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * tcp_body_);
  const Vec3 p(d->xpos[3 * tcp_body_], d->xpos[3 * tcp_body_ + 1], d->xpos[3 * tcp_body_ + 2]);
  const Vec3 n = Rt.col(2);
  M -= (p - c).cross(F);  // the cup's moment about its lip centre
  const double hold = opt_.suction.holding_force(cup_);
  const double r = 0.5 * cup_;
  const double pull = -F.dot(n);
  const double shear = (F - F.dot(n) * n).norm();
  const double bend = (M - M.dot(n) * n).norm();
  const double torsion = std::abs(M.dot(n));
  const double pull_ratio = (pull + 2.0 * bend / r) / hold;
  const double spare = opt_.suction.shear_friction * (hold - std::max(0.0, pull));
  // With the pull at or over the holding force no friction is left for the shear: the pull's
  // ratio (>= 1) says how far over (was a 1e9 stand-in, reported as "suction load 1000000000 ×").
  const double shear_ratio = spare > 0 ? std::max(shear, 1.5 * torsion / r) / spare : pull_ratio;
  return std::max(pull_ratio, shear_ratio);
}

DescentSense Executor::descent_sense(int slot, const Pose3& T_tool_item, const Vec3& item_half) const {
  DescentSense s;
  s.held = true;
  const Pose3 X_item = body_pose(tcp_body_) * T_tool_item;
  s.item_centre = X_item.translation();
  const Vec3 half = X_item.linear().cwiseAbs() * item_half;
  s.half = half.head<2>();
  s.bottom = -half.z();
  const int held = slots_[slot].geom;
  const auto ours = [&](int g) { return g == held || owner_[g].kind == GeomOwner::Kind::Tool; };
  double strongest = 0.0;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& con = d_->contact[i];
    if (ours(con.geom1) == ours(con.geom2)) continue;
    const int other = ours(con.geom1) ? con.geom2 : con.geom1;
    if (owner_[other].kind == GeomOwner::Kind::Robot) continue;
    mjtNum f[6];
    mj_contactForce(m_.get(), d_.get(), i, f);
    const Eigen::Matrix3d Fr = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(con.frame);
    Vec3 fw = Fr.transpose() * Vec3(f[0], f[1], f[2]);  // on geom2
    if (ours(con.geom1)) fw = -fw;
    s.force += fw;
    s.moment += (Vec3(con.pos[0], con.pos[1], con.pos[2]) - s.item_centre).cross(fw);
    if (fw.norm() > strongest) strongest = fw.norm(), s.other = owner_[other].label;
  }
  return s;
}

void Executor::record_contacts(int slot, Cup cup, double t_item, const std::string& phase, bool intended_support,
                               bool after_release) {
  const mjData* d = d_.get();
  const int held_geom = cup == Cup::Held ? slots_[slot].geom : -1;
  const int current_geom = slot >= 0 ? slots_[slot].geom : -1;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    int a = con.geom1, b = con.geom2;
    const auto kind = [&](int g) { return owner_[g].kind; };
    const auto robotic = [&](int g) { return kind(g) == GeomOwner::Kind::Robot || kind(g) == GeomOwner::Kind::Tool; };
    // subject: the arm or the held item
    if (robotic(b) || b == held_geom) std::swap(a, b);
    if (!robotic(a) && a != held_geom) continue;
    if (robotic(a) && robotic(b)) continue;
    if (a == held_geom && kind(b) == GeomOwner::Kind::Tool) continue;
    if (robotic(a) && b == held_geom && kind(a) == GeomOwner::Kind::Tool) continue;
    // the cup at the item it picks or has just released
    if (kind(a) == GeomOwner::Kind::Tool && b == current_geom && (cup != Cup::Released || !after_release)) continue;
    if (a == held_geom && b == pick_support_ && intended_support) continue;
    mjtNum f[6];
    mj_contactForce(m_.get(), d, i, f);
    const double force = std::abs(f[0]);
    if (force < opt_.contact_force_threshold) continue;
    const std::string subject = a == held_geom ? item_label(slot) : owner_[a].label;
    const EventKey key{slot >= 0 ? scene_.items[slot].order_index : -1, subject, owner_[b].label, phase};
    auto it = event_index_.find(key);
    if (it == event_index_.end()) {
      it = event_index_.emplace(key, static_cast<int>(events_.size())).first;
      events_.push_back({key.item, subject, owner_[b].label, phase, time_, force,
                         a == held_geom ? planned_gap(slot, b) : std::numeric_limits<double>::quiet_NaN()});
    } else if (force > events_[it->second].peak_force) {
      events_[it->second].peak_force = force;
      events_[it->second].time = time_;
    }
    (void)t_item;
  }
}

Image Executor::render(const std::string& name) {
  if (!renderer_) renderer_.emplace(m_.get(), opt_.render.width, opt_.render.height);
  const Vec3 base = (cell_.X_world_container.inverse() * cell_.X_world_base).translation();
  const Vec3 box = Vec3(0.5 * scene_.container_size.x(), 0.5 * scene_.container_size.y(), 0.0);
  const Vec3 lookat = (base + box + X_c_pick_.translation()) / 3.0 + Vec3(0, 0, 0.1);
  mj_forward(m_.get(), d_.get());
  detail::View v{name, 200.0, -32.0, 2.3, lookat};
  return renderer_->render(m_.get(), d_.get(), v);
}

std::mt19937_64 noise_stream(std::uint64_t seed, std::uint32_t tag) {
  std::seed_seq s{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), tag};
  return std::mt19937_64(s);
}

RunState::RunState(const ExecuteOptions& opt, const RobotMjcf& robot, int joints, std::vector<Image>* frames)
    : n_joints(joints),
      dt(opt.physics.timestep),
      rng(opt.noise.seed),
      // The camera's measurement errors: a stream of their own, so that the noise the items get
      // is the same with and without the camera.
      perception_rng(noise_stream(opt.noise.seed, 0x70657263u)),
      // ... and its size measurement errors another (the pick measurements are those without it).
      size_rng(noise_stream(opt.noise.seed, 0x73697a65u)),
      // ... and the camera's second looks after a failed seal a third.
      retry_rng(noise_stream(opt.noise.seed, 0x72657472u)),
      // ... and the box camera's its own (the other draws stay those without it).
      box_rng(noise_stream(opt.noise.seed, 0x626f7863u)),
      q_lower(n_joints),
      q_upper(n_joints),
      images(frames) {
  for (int j = 0; j < n_joints; ++j) q_lower(j) = robot.joints[j].lower, q_upper(j) = robot.joints[j].upper;
}

void Executor::perturb_servos(RunState& state) {
  if (!opt_.noise.enabled) return;
  std::normal_distribution<double> off(0.0, opt_.noise.joint_offset), gain(0.0, opt_.noise.gain_scale);
  for (int j = 0; j < state.n_joints; ++j) {
    q_offset_(j) = off(state.rng);
    const double s = std::clamp(1.0 + gain(state.rng), 0.5, 1.5);
    kp_(j) *= s * s;
    kd_(j) *= s;
  }
}

std::map<int, const ItemTrajectory*> Executor::index_trajectories(const std::vector<ItemTrajectory>& trajectories,
                                                                  std::vector<ItemTrajectory>& scaled) const {
  const int n_joints = static_cast<int>(arm_qpos_.size());
  // The speed override plays every trajectory slower (or faster) along the same path:
  // times / s, velocities × s (accelerations × s²).
  if (opt_.speed_override != 1.0) {
    const double s = opt_.speed_override;
    scaled = trajectories;
    for (ItemTrajectory& tr : scaled) {
      for (double& t : tr.t) t /= s;
      for (VectorXd& v : tr.qd) v *= s;
      tr.t_grasp /= s, tr.t_release /= s;
      for (auto& phase : tr.phases) phase.second /= s;
    }
  }
  // Trajectories by order index, checked.
  std::map<int, const ItemTrajectory*> by_item;
  for (const ItemTrajectory& tr : opt_.speed_override != 1.0 ? scaled : trajectories) {
    const std::string who = "trajectory of item " + std::to_string(tr.item);
    if (tr.item < 0 || tr.item >= static_cast<int>(order_.items.size())) throw Error(who + ": no such item");
    if (tr.t.size() < 2 || tr.q.size() != tr.t.size() || tr.qd.size() != tr.t.size())
      throw Error(who + ": needs at least 2 samples with t, q and qd each");
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      if (tr.q[k].size() != n_joints || tr.qd[k].size() != n_joints)
        throw Error(who + ": sample " + std::to_string(k) + " has " + std::to_string(tr.q[k].size()) +
                    " joints, the robot has " + std::to_string(n_joints));
      if (k > 0 && !(tr.t[k] > tr.t[k - 1])) throw Error(who + ": time does not increase at sample " + std::to_string(k));
    }
    if (!(tr.t_grasp > 0.0 && tr.t_release > tr.t_grasp && tr.t_release <= tr.t.back() + 1e-9))
      throw Error(who + ": needs 0 < t_grasp < t_release <= duration");
    if (tr.tool_q.size() != 0) {
      if (tr.tool_q.size() != static_cast<Eigen::Index>(robot_.tool_joints.size()))
        throw Error(who + ": tool_q has " + std::to_string(tr.tool_q.size()) + " values, the tool has " +
                    std::to_string(robot_.tool_joints.size()) + " joints");
      for (std::size_t j = 0; j < robot_.tool_joints.size(); ++j) {
        const double v = tr.tool_q(static_cast<Eigen::Index>(j));
        if (!(v >= robot_.tool_joints[j].lower - 1e-6 && v <= robot_.tool_joints[j].upper + 1e-6))
          throw Error(who + ": tool_q: " + robot_.tool_joints[j].name + " = " + std::to_string(v) + " outside its limits");
      }
    }
    if (!(tr.tool_turn >= 0.0 && tr.tool_turn < tr.t_grasp)) throw Error(who + ": needs 0 <= tool_turn < t_grasp");
    if (!(tr.cup_diameter >= 0.0 && std::isfinite(tr.cup_diameter)))
      throw Error(who + ": cup_diameter = " + std::to_string(tr.cup_diameter) + ": must be >= 0 m (0: the run's cup)");
    by_item[tr.item] = &tr;
  }
  return by_item;
}

void Executor::maybe_frame(RunState& state) {
  if (opt_.render.frame_period > 0.0 && time_ + 1e-9 >= state.next_frame) {
    const auto r0 = std::chrono::steady_clock::now();
    char name[32];
    std::snprintf(name, sizeof name, "frame-%05d", state.frame++);
    state.images->push_back(render(name));
    state.next_frame += opt_.render.frame_period;
    state.render_wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
  }
}

void Executor::keyframe(RunState& state, const std::string& name) {
  if (!opt_.render.keyframes) return;
  const auto r0 = std::chrono::steady_clock::now();
  state.images->push_back(render(name));
  state.render_wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
}

template <class EachStep>
void Executor::advance(RunState& state, double duration, Reference& ref, EachStep&& each_step) {
  const int steps = static_cast<int>(std::ceil(duration / state.dt - 1e-9));
  for (int s = 0; s < steps && !state.retry_pick; ++s) {
    const double t_item = (s + 1) * state.dt;
    step(t_item, ref);
    time_ += state.dt;
    each_step(t_item);
    maybe_frame(state);
  }
}

ExecutionResult Executor::run(const std::vector<ItemTrajectory>& trajectories, std::vector<Image>* images,
                              const ExecuteProgressFn& progress) {
  RunState state(opt_, robot_, static_cast<int>(arm_qpos_.size()), images);
  perturb_servos(state);
  std::vector<ItemTrajectory> scaled;
  const std::map<int, const ItemTrajectory*> by_item = index_trajectories(trajectories, scaled);

  ExecutionResult result;
  const int n_items = static_cast<int>(slots_.size());
  result.items.resize(static_cast<std::size_t>(n_items));
  // What the cell knows of each item: its plan, and once it has put it into the box where and
  // how large (the measured size); `in_box`: placed (released, not dropped, not set aside).
  state.believed.resize(static_cast<std::size_t>(n_items));
  state.in_box.assign(static_cast<std::size_t>(n_items), 0);
  for (int k = 0; k < n_items; ++k) {
    BelievedBox& b = state.believed[static_cast<std::size_t>(k)];
    b.planned_centre = b.centre = scene_.items[k].planned_position;
    b.planned_size = b.size = scene_.items[k].size;
  }
  // Start: the arm at the first trajectory's start, at rest.
  state.q_now = VectorXd::Zero(state.n_joints);
  for (const SceneItem& item : scene_.items)
    if (by_item.count(item.order_index)) {
      state.q_now = by_item.at(item.order_index)->q.front();
      break;
    }
  for (int j = 0; j < state.n_joints; ++j) d_->qpos[arm_qpos_[j]] = state.q_now(j);
  mj_forward(m_.get(), d_.get());

  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < n_items; ++k) {
    const int oi = scene_.items[k].order_index;
    ItemExecution& ex = result.items[k];
    ex.order_index = oi;
    ex.id = order_.items[oi].id;
    ex.name = order_.items[oi].name;
    const auto found = by_item.find(oi);
    if (found == by_item.end()) {
      ex.explanation = item_label(k) + " was not handled: the motion planner gave no trajectory";
      if (progress) progress("item", k + 1, n_items);
      continue;
    }
    ex.has_trajectory = true;
    execute_item(state, k, *found->second, result);
    if (progress) progress("item", k + 1, n_items);
  }
  settle_and_transport(state, result, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - state.render_wall;
  keyframe(state, "final");
  judge(result);
  summarize(result, wall);
  return result;
}

// A pick the cup does not seal on is tried again (ExecuteOptions::pick_retries): the arm
// backs up along the approach it came down, the camera measures the item again where it
// now stands, and the motion, corrected anew, is played from its start.
void Executor::execute_item(RunState& state, int k, const ItemTrajectory& planned_tr, ExecutionResult& result) {
  ItemExecution& ex = result.items[k];
  // The cup this motion was planned with, swapped at the rack before the approach.
  fit_cup(planned_tr.cup_diameter);
  ex.cup_diameter = cup_;
  std::optional<Vec3> size_measured;  // the camera measures the size once per item
  for (int attempt = 0;; ++attempt) {
    // Join smoothly if the arm is not where this motion starts.
    if ((planned_tr.q.front() - state.q_now).cwiseAbs().maxCoeff() > 1e-3) {
      const ItemTrajectory join = transition(state.q_now, planned_tr.q.front(), v_max_, 0.02);
      Reference jr(&join);
      advance(state, join.duration(), jr, [](double) {});
    }
    PickAttempt p = prepare_pick(state, k, attempt, planned_tr, size_measured, ex);
    const ItemTrajectory& tr = p.played(planned_tr);
    ItemPlay play = play_item(state, k, attempt, p, tr, ex);
    if (state.retry_pick) {
      // The cup backs up along the approach it came down (the played motion reversed from
      // where it stopped), then the item is measured again and the motion replayed.
      state.retry_pick = false;
      ++ex.pick_retries;
      const ItemTrajectory back = reversed_before(tr, state.retry_from);
      Reference br(&back);
      advance(state, back.duration(), br, [&](double t) {
        record_contacts(k, Cup::NotSealed, t, "retreat from the failed pick", true, false);
      });
      state.q_now = back.q.back();
      continue;
    }
    finish_item(state, k, p, play, result);
    state.q_now = tr.q.back();
    return;
  }
}

PickAttempt Executor::prepare_pick(RunState& state, int k, int attempt, const ItemTrajectory& planned_tr,
                                   std::optional<Vec3>& size_measured, ItemExecution& ex) {
  PickAttempt p;
  p.offset = attempt == 0 ? appear(k, state.rng) : standing_offset(k);
  ex.pick_offset = p.offset.head<2>().norm();
  ex.pick_yaw_offset = std::abs(p.offset.z());
  mj_forward(m_.get(), d_.get());
  p.appeared = body_pose(slots_[k].body).translation();
  // The tool's kinematics below (the pick correction) with the tool's joints of this motion.
  p.tool_from = tool_now_;
  p.tool_to = planned_tr.tool_q.size() != 0 ? planned_tr.tool_q : VectorXd::Zero(tool_now_.size());
  set_tool(p.tool_to);
  // The planned tool pose at the grasp and the item's nominal pose at the pick station.
  {
    std::size_t g = 0;
    while (g + 1 < planned_tr.t.size() && planned_tr.t[g] < planned_tr.t_grasp - 1e-9) ++g;
    Eigen::Matrix<double, 6, Eigen::Dynamic> J;
    tool_kinematics(planned_tr.q[g], p.X_tool_grasp, J);
  }
  p.X_item_nominal = nominal_pick_pose(k);
  measure_size(state, k, p, size_measured, ex);
  correct_pick(state, k, attempt, planned_tr, p, ex);
  if (!p.corrected) p.on_face = GraspOnMeasuredFace{};  // grasped as planned
  // Where the item sits in the cup (by the grasp, the measured size) and where the cell
  // believes it will be at the place: the planned target plus that offset; the target is
  // shifted to keep the gaps to what is already in the box (place_correction.hpp).
  p.T_tool_item = p.X_tool_grasp.inverse() * p.X_item_nominal * Eigen::Translation3d(p.on_face.centre_offset);
  p.believed_centre = scene_.items[k].planned_position;
  p.believed_size = scene_.items[k].size;
  if (opt_.box_camera.enabled) see_box(state, k, ex);
  if (p.sized || opt_.box_camera.enabled) shift_place(state, k, planned_tr, p, ex);
  retime(k, p, ex);
  set_tool(p.tool_from);  // it turns during the motion's first tool_turn seconds
  return p;
}

// The camera also measures the item's size; the robot grasps at the measured face and
// corrects the place target (place_correction.hpp). Its own stream, drawn for every item.
void Executor::measure_size(RunState& state, int k, PickAttempt& p, std::optional<Vec3>& size_measured,
                            ItemExecution& ex) {
  p.sized = opt_.noise.enabled && opt_.perception.enabled && opt_.perception.place_correction;
  p.measured_half = 0.5 * scene_.items[k].size;
  if (!opt_.noise.enabled) return;
  if (!size_measured) {
    std::normal_distribution<double> err(0.0, opt_.perception.size);
    Vec3 m;
    for (int a = 0; a < 3; ++a) {
      const double truth = m_->geom_size[3 * slots_[k].geom + a];
      m(a) = std::max(0.5 * truth, truth + 0.5 * err(state.size_rng));
      ex.size_measurement_error = std::max(ex.size_measurement_error, 2.0 * std::abs(m(a) - truth));
    }
    size_measured = m;
  }
  const Vec3 m = *size_measured;
  if (p.sized) {
    p.measured_half = m;
    const Vec3 cup_axis = p.X_item_nominal.linear().transpose() * p.X_tool_grasp.linear().col(2);
    p.on_face = grasp_on_measured_face(cup_axis, 0.5 * scene_.items[k].size, p.measured_half);
  } else {
    ex.size_measurement_error = 0.0;
  }
}

// The camera measures the item's pose; the robot grasps it there (pick_correction.hpp).
void Executor::correct_pick(RunState& state, int k, int attempt, const ItemTrajectory& planned_tr, PickAttempt& p,
                            ItemExecution& ex) {
  if (!opt_.noise.enabled) return;
  std::normal_distribution<double> pos(0.0, opt_.perception.position), ang(0.0, opt_.perception.yaw);
  // yaw, y, x: a fixed order of the draws; a second look after a failed seal draws from a
  // stream of its own, so that the other items' measurements stay those without retries
  std::mt19937_64& camera = attempt == 0 ? state.perception_rng : state.retry_rng;
  Vec3 error;
  error.z() = ang(camera);
  error.y() = pos(camera);
  error.x() = pos(camera);
  const Vec3 measured = p.offset + error;
  const std::optional<CorrectionRamp> ramp = pick_correction_ramp(planned_tr);
  if (opt_.perception.enabled && (measured != Vec3::Zero() || p.on_face.grasp_shift != Vec3::Zero()) && ramp) {
    Pose3 X_item_measured = X_c_pick_;
    X_item_measured.translate(Vec3(measured.x(), measured.y(), 0.5 * scene_.items[k].size.z() + opt_.appear_gap));
    X_item_measured.rotate(Eigen::AngleAxisd(measured.z(), Vec3::UnitZ()));
    X_item_measured.translate(p.on_face.grasp_shift);  // the cup meets the measured face
    p.corrected = correct_tool_path(planned_tr, pick_correction(p.X_tool_grasp, p.X_item_nominal, X_item_measured),
                                    *ramp,
                                    [this](const VectorXd& q, Pose3& X, Eigen::Matrix<double, 6, Eigen::Dynamic>& J) {
                                      tool_kinematics(q, X, J);
                                    },
                                    state.q_lower, state.q_upper);
    ex.pick_corrected = true;
    ex.measurement_error = (measured - p.offset).head<2>().norm();
    ex.correction_residual = p.corrected->max_position_residual;
  }
}

// The place target shifted by what the measured size leaves of the gaps to the items the cell
// believes are in the box (place_correction.hpp).
void Executor::shift_place(RunState& state, int k, const ItemTrajectory& planned_tr, PickAttempt& p,
                           ItemExecution& ex) {
  std::size_t r = 0;
  while (r + 1 < planned_tr.t.size() && planned_tr.t[r] < planned_tr.t_release - 1e-9) ++r;
  Pose3 X_tool_release;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_release;
  tool_kinematics(planned_tr.q[r], X_tool_release, J_release);
  const Pose3 X_item_release = X_tool_release * p.X_tool_grasp.inverse() * p.X_item_nominal;  // as planned
  const Eigen::Matrix3d R = X_item_release.linear();
  p.believed_centre += R * p.on_face.centre_offset;
  p.believed_size = R.cwiseAbs() * (2.0 * p.measured_half);
  std::vector<BelievedBox> placed;
  for (int j = 0; j < k; ++j)
    if (state.in_box[static_cast<std::size_t>(j)]) placed.push_back(state.believed[static_cast<std::size_t>(j)]);
  BelievedBox me;
  me.planned_centre = scene_.items[k].planned_position;
  me.planned_size = scene_.items[k].size;
  me.centre = p.believed_centre;
  me.size = p.believed_size;
  PlaceShiftOptions po;
  po.margin = opt_.perception.place_margin;
  po.max_shift = opt_.perception.max_place_shift;
  if (opt_.box_camera.enabled) {
    if (!p.sized) po.margin = opt_.box_camera.margin;
    po.max_shift = std::max(po.max_shift, opt_.box_camera.max_shift);
  }
  const auto cpu0 = std::clock();
  const Vec2 d = place_shift(me, placed, scene_.container_size, po);
  if (opt_.box_camera.enabled) ex.box_replan_time += static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double lift = planned_tr.phase_end("lift"), transfer = planned_tr.phase_end("transfer");
  if (d.norm() > 1e-5 && lift >= 0 && transfer > lift) {
    // In during the transfer, held through the descent, the release and the retreat (a top
    // grasp's retreat stays the descent reversed); the next motion joins from there.
    CorrectionRamp ramp;
    ramp.in_start = lift, ramp.in_end = transfer;
    ramp.out_start = ramp.out_end = planned_tr.t.back() + 1.0;
    Pose3 X_target = X_item_release;
    X_target.pretranslate(Vec3(d.x(), d.y(), 0.0));
    p.shifted = correct_tool_path(p.corrected ? p.corrected->trajectory : planned_tr,
                                  pick_correction(X_tool_release, X_item_release, X_target), ramp,
                                  [this](const VectorXd& q, Pose3& X, Eigen::Matrix<double, 6, Eigen::Dynamic>& J) {
                                    tool_kinematics(q, X, J);
                                  },
                                  state.q_lower, state.q_upper);
    ex.place_shift = d;
    p.believed_centre.head<2>() += d;
    ex.correction_residual = std::max(ex.correction_residual, p.shifted->max_position_residual);
  }
}

// The box camera: where every item the cell has put into the box is now, as measured (its true
// pose with the camera's errors), for the place target of item k (shift_place()).
void Executor::see_box(RunState& state, int k, ItemExecution& ex) {
  const auto cpu0 = std::clock();
  mj_forward(m_.get(), d_.get());
  const Vec3 box = box_position();
  std::normal_distribution<double> pos(0.0, opt_.box_camera.position), ang(0.0, opt_.box_camera.yaw);
  for (int j = 0; j < k; ++j) {
    if (!state.in_box[static_cast<std::size_t>(j)] || parked_[j]) continue;
    const Pose3 X = body_pose(slots_[j].body);
    Vec3 err = Vec3::Zero();
    double yaw = 0.0;
    if (opt_.noise.enabled) {  // x, y, z, yaw: a fixed order of the draws
      for (int a = 0; a < 3; ++a) err(a) = pos(state.box_rng);
      yaw = ang(state.box_rng);
    }
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix() * X.linear();
    const Vec3 full(2.0 * m_->geom_size[3 * slots_[j].geom], 2.0 * m_->geom_size[3 * slots_[j].geom + 1],
                    2.0 * m_->geom_size[3 * slots_[j].geom + 2]);
    BelievedBox& b = state.believed[static_cast<std::size_t>(j)];
    b.centre = X.translation() - box + err;
    b.size = R.cwiseAbs() * full;
    ex.box_seen_error = std::max(ex.box_seen_error, (b.centre - b.planned_centre).head<2>().norm());
  }
  ex.box_replan_time += static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
}

// The corrected trajectory measured again with the motion planner's load model, the item
// where the robot believes it holds it; a held segment over the limit is slowed down
// (held_retiming.hpp).
// With the re-timing off the corrected trajectory is measured only (a largest time scale
// of 1), for the report; the planned one is the planner's own, not measured again.
void Executor::retime(int k, PickAttempt& p, ItemExecution& ex) {
  if (!p.shifted && !p.corrected) return;
  const bool apply = opt_.perception.retime_held;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  const motion::ToolPoseFn X_world_tool = [&](const VectorXd& q) {
    Pose3 X;
    tool_kinematics(q, X, J);
    return X;
  };
  std::vector<HeldSegmentTiming> timing;
  ItemTrajectory played = retime_held_segments(
      p.shifted ? p.shifted->trajectory : p.corrected->trajectory, X_world_tool, p.T_tool_item,
      mass_[k], opt_.suction.capacity(cup_), opt_.perception.retime_max_load,
      apply ? opt_.perception.retime_max_time_scale : 1.0, opt_.physics.timestep, timing);
  ex.held_timing = std::move(timing);
  if (apply) p.retimed = std::move(played);
}

// The motion played, with the guarded descent when it is on: the cup seals at the grasp (or a
// retry is asked for), holds the item (or drops it), releases it at the place.
ItemPlay Executor::play_item(RunState& state, int k, int attempt, const PickAttempt& p, const ItemTrajectory& tr,
                             ItemExecution& ex) {
  ItemPlay play;
  play.lift_end = tr.phase_end("lift", tr.t_grasp);
  play.planned = scene_.items[k].planned_position;
  // The tool's joints turn during the first tool_turn seconds (quintic blend), no item held.
  play.tool_turns = (p.tool_to - p.tool_from).cwiseAbs().maxCoeff() > 0;
  Reference ref(&tr);
  const double dwell = 0.2;
  // The guarded descent (guarded_descent.hpp): the item sits in the cup as the grasp planned it.
  GuardedDescent guard(
      opt_.guard, tr,
      [this](const VectorXd& q, Pose3& X, Eigen::Matrix<double, 6, Eigen::Dynamic>& J) { tool_kinematics(q, X, J); },
      state.dt, state.q_lower, state.q_upper);
  if (guard.active()) {  // where contacts may come, from the plan: the tops of the items before it and the walls
    // (the planned boxes, not the believed ones: a neighbour the believed boxes overlap is
    // the one most likely met, and contact_zones() takes overlapping boxes for supports)
    std::vector<PlannedBox> before;
    for (int j = 0; j < k; ++j) before.push_back({scene_.items[j].planned_position, scene_.items[j].size});
    guard.set_slow_zones(contact_zones({play.planned, scene_.items[k].size}, before, scene_.container_size,
                                       opt_.release_gap, opt_.guard.near));
    guard.set_side_room(side_room({play.planned, scene_.items[k].size}, before, scene_.container_size));
  }
  const double item_start = time_;
  const auto each_step = [&](double t) { item_step(state, k, attempt, p, tr, guard, play, ex, t); };
  if (!guard.active()) {
    advance(state, tr.duration() + dwell, ref, each_step);
    return play;
  }
  guard_ = &guard;
  while (!state.retry_pick && !guard.finished(dwell)) {
    const double t = guard.advance();
    step(t, ref);
    time_ += state.dt;
    each_step(t);
    maybe_frame(state);
  }
  guard_ = nullptr;
  for (DescentCorrection c : guard.corrections()) {
    c.time += item_start;
    ex.descent_corrections.push_back(c);
  }
  // Given up: the item is still in the cup, lifted back to the pre-place; the operator
  // takes it from there.
  if (guard.aborted() && play.cup == Cup::Held) {
    m_->eq_active[slots_[k].eq] = 0;
    held_slot_ = -1;
    play.cup = Cup::Idle;
    ex.descent_aborted = true;
    ex.explanation = describe_corrections(item_label(k), ex.descent_corrections) + ": lifted back and set aside, not placed";
  }
  return play;
}

double Executor::cup_tilt(const Vec3& cup_ref) const {
  const Vec3 n(d_->xmat[9 * tcp_body_ + 2], d_->xmat[9 * tcp_body_ + 5], d_->xmat[9 * tcp_body_ + 8]);
  return std::acos(std::clamp(n.dot(cup_ref), -1.0, 1.0));
}

// One control step of an item's motion at its time t: the tool's turn, the grasp, the held
// item's load, the release, the contacts.
void Executor::item_step(RunState& state, int k, int attempt, const PickAttempt& p, const ItemTrajectory& tr,
                         GuardedDescent& guard, ItemPlay& play, ItemExecution& ex, double t) {
  const double dt = state.dt;
  if (play.tool_turns && tool_now_ != p.tool_to) {
    const double s = tr.tool_turn > 0 ? std::clamp(t / tr.tool_turn, 0.0, 1.0) : 1.0;
    set_tool(s >= 1.0 ? p.tool_to : VectorXd(p.tool_from + s * s * s * (10 - 15 * s + 6 * s * s) * (p.tool_to - p.tool_from)));
  }
  const std::string phase =
      guard.reversing() ? (guard.aborted() ? "lift after the guarded stop" : "retreat") : phase_at(tr, t);
  if (!play.grasp_checked && t + 0.5 * dt >= tr.t_grasp) {
    play.grasp_checked = true;
    grasp(state, k, attempt, p, play, ex, t);
  }
  if (play.cup == Cup::Held) held_step(k, tr, phase, play, ex, t, dt);
  bool release_now = false;
  if (guard.active())
    release_now = guard.sense(play.cup == Cup::Held ? descent_sense(k, p.T_tool_item, p.measured_half) : DescentSense{});
  if (!play.release_done && (release_now || (t + 0.5 * dt >= tr.t_release && !guard.aborted()))) {
    play.release_done = true;
    if (guard.active()) play.release_offset = guard.offset();
    if (play.cup == Cup::Held) {
      const Vec3 c(d_->xpos[3 * slots_[k].body], d_->xpos[3 * slots_[k].body + 1], d_->xpos[3 * slots_[k].body + 2]);
      const double bottom = c.z() - m_->geom_size[3 * slots_[k].geom + 2];
      const double intended = play.planned.z() - 0.5 * scene_.items[k].size.z() + opt_.release_gap;
      ex.release_height_error = bottom - intended;
      ex.released_at_height = std::abs(ex.release_height_error) <= opt_.release_height_tolerance;
      m_->eq_active[slots_[k].eq] = 0;
      play.cup = Cup::Released;
      held_slot_ = -1;
      keyframe(state, "key-" + std::to_string(k + 1) + "-release");
    }
  }
  record_contacts(k, play.cup, t, phase, t <= play.lift_end + 1e-9, t > tr.t_release + 0.3);
}

// The grasp: the cup seals (the item welded to it where it sits) or not (tried again, or not
// picked).
void Executor::grasp(RunState& state, int k, int attempt, const PickAttempt& p, ItemPlay& play, ItemExecution& ex,
                     double t) {
  const std::string why = seal(k);
  if (!why.empty()) {
    play.cup = Cup::NotSealed;
    if (attempt < opt_.pick_retries) {  // the vacuum does not build up: back up and look again
      state.retry_pick = true;
      state.retry_from = t;
      return;
    }
    // Knocked before the grasp (by the arm on its way to the pick, say): where it went.
    const double pushed = (body_pose(slots_[k].body).translation() - p.appeared).head<2>().norm();
    const std::string moved = pushed > 0.002 ? "; the item was pushed " + num(1000 * pushed) +
                                                   " mm from where it stood at the pick station before the grasp"
                                             : "";
    ex.explanation = item_label(k) + " was not picked: the cup did not seal (" + why + moved + ")" +
                     (attempt > 0 ? ", at the last of " + std::to_string(attempt + 1) + " tries" : "");
    return;
  }
  // The cup's tilt is judged from its direction at the grasp: down for a top grasp, the
  // horizontal for a sideways cup.
  const Vec3 n(d_->xmat[9 * tcp_body_ + 2], d_->xmat[9 * tcp_body_ + 5], d_->xmat[9 * tcp_body_ + 8]);
  if (std::abs(n.z()) < 0.7 && n.head<2>().norm() > 0) play.cup_ref = Vec3(n.x(), n.y(), 0).normalized();
  // Weld at the current relative pose: relpos = R_tcp^T (x_item − x_tcp), relquat = q_tcp⁻¹ q_item.
  const int eq = slots_[k].eq;
  mjtNum* data = m_->eq_data + mjNEQDATA * eq;
  mjtNum dp[3], rq[4], qi[4];
  for (int a = 0; a < 3; ++a) dp[a] = d_->xpos[3 * slots_[k].body + a] - d_->xpos[3 * tcp_body_ + a];
  for (int a = 0; a < 3; ++a) data[a] = 0.0;  // anchor
  mju_rotVecMatT(data + 3, dp, d_->xmat + 9 * tcp_body_);
  mju_negQuat(qi, d_->xquat + 4 * tcp_body_);
  mju_mulQuat(rq, qi, d_->xquat + 4 * slots_[k].body);
  for (int a = 0; a < 4; ++a) data[6 + a] = rq[a];
  data[10] = 1.0;
  m_->eq_active[eq] = 1;
  play.cup = Cup::Held;
  held_slot_ = k;
  ex.picked = true;
  // The item in the cup against the planned grasp (item frame at the pick station).
  const Pose3 D = (p.X_tool_grasp.inverse() * p.X_item_nominal).inverse() *
                  (body_pose(tcp_body_).inverse() * body_pose(slots_[k].body));
  ex.grasp_offset = D.translation().head<2>().norm();
  ex.grasp_yaw_offset = Eigen::AngleAxisd(D.linear()).angle();
  keyframe(state, "key-" + std::to_string(k + 1) + "-grasp");
}

// The held item: the cup's tilt and load, the item's acceleration; a load over the holding
// force for the breakaway time drops it.
void Executor::held_step(int k, const ItemTrajectory& tr, const std::string& phase, ItemPlay& play, ItemExecution& ex,
                    double t, double dt) {
  const double load = suction_load(k);
  ex.max_cup_tilt = std::max(ex.max_cup_tilt, cup_tilt(play.cup_ref));
  if (t > tr.t_grasp + 0.02) {
    const mjtNum* acc = d_->qacc + slots_[k].dof;
    ex.peak_acceleration = std::max(ex.peak_acceleration, std::sqrt(acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]));
  }
  // The first steps after the switch-on settle the weld: not judged. Nor while the item
  // still bears on the pick station: the table carries it there, and the moment the load
  // model reads is the rigid weld's reaction to a cup pressing it flat from a fraction of
  // a degree off its face (the study's order 68 with noise: 1.3 N m with the cup pressing
  // 44 N, read as 1.3 x the holding force, a "drop" at the start of the lift); a real
  // cup's bellows conform.
  if (!(t > tr.t_grasp + 0.02 && !on_pick_support(k))) return;
  ex.peak_suction_load = std::max(ex.peak_suction_load, load);
  for (HeldSegmentTiming& h : ex.held_timing)
    if (h.phase == phase) h.simulated_load = std::max(h.simulated_load, load);
  if (!(load > 1.0)) {
    play.overload_since = -1.0;
    return;
  }
  if (play.overload_since < 0) play.overload_since = t, play.overload_phase = phase;
  if (t - play.overload_since + dt >= opt_.suction.breakaway_time - 1e-12) {
    m_->eq_active[slots_[k].eq] = 0;
    play.cup = Cup::Dropped;
    held_slot_ = -1;
    ex.dropped = true;
    ex.drop_time = time_;
    ex.drop_phase = play.overload_phase;
    ex.explanation = item_label(k) + " dropped from the cup during " + play.overload_phase + " at t = " + num(time_) +
                     " s: suction load " + num(load, 2) + " × the " + num(opt_.suction.holding_force(cup_), 0) +
                     " N holding force of " + cup_name(cup_) + ", the cup axis " + num(cup_tilt(play.cup_ref) * 180 / std::numbers::pi, 0) +
                     "° from " + (play.cup_ref.z() < -0.5 ? "vertical" : "its horizontal direction at the grasp") +
                     held_off(ex);
  }
}

// After the item's motion: the operator takes away an item the cup did not seal on, and an
// item that fell outside the box (so that it does not clutter the pick station for the next
// ones); the item's pose at its placement; what the cell believes is in the box.
void Executor::finish_item(RunState& state, int k, const PickAttempt& p, const ItemPlay& play, ExecutionResult& result) {
  ItemExecution& ex = result.items[k];
  const Vec3 at(d_->xpos[3 * slots_[k].body], d_->xpos[3 * slots_[k].body + 1], d_->xpos[3 * slots_[k].body + 2]);
  const bool outside = at.x() < 0 || at.y() < 0 || at.z() < 0 || at.x() > scene_.container_size.x() ||
                       at.y() > scene_.container_size.y() || at.z() > scene_.container_size.z();
  if (play.cup == Cup::Dropped && outside) ex.explanation += " and fell outside the box (taken away)";
  if (play.cup == Cup::NotSealed || play.cup == Cup::Idle || (play.cup == Cup::Dropped && outside)) {
    m_->geom_contype[slots_[k].geom] = 0;
    m_->geom_conaffinity[slots_[k].geom] = 0;
    parked_[k] = 1;
  }
  if (!parked_[k]) {
    std::tie(ex.placed_position_error, ex.placed_orientation_error) = pose_error(k);
    const Vec3 box = box_position();
    ex.placed_position = at - box;
  }
  if ((p.sized || opt_.box_camera.enabled) && play.cup == Cup::Released) {  // in the box, where the cell put it
    BelievedBox& b = state.believed[static_cast<std::size_t>(k)];
    b.centre = p.believed_centre + Vec3(play.release_offset.x(), play.release_offset.y(), 0.0);
    b.size = p.believed_size;
    state.in_box[static_cast<std::size_t>(k)] = 1;
  }
  if (ex.place_shift.norm() > 1e-5) {
    ++result.place_corrections;
    result.max_place_shift = std::max(result.max_place_shift, ex.place_shift.norm());
  }
}

// Settle, then transport (the physics check's profile, an exact discrete integration).
void Executor::settle_and_transport(RunState& state, ExecutionResult& result, const ExecuteProgressFn& progress) {
  const double dt = state.dt;
  const int n_items = static_cast<int>(slots_.size());
  ItemTrajectory hold;
  hold.t = {0.0, 1.0};
  hold.q = {state.q_now, state.q_now};
  hold.qd = {VectorXd::Zero(state.n_joints), VectorXd::Zero(state.n_joints)};
  hold.phases = {{"settling", 1e30}};
  Reference href(&hold);
  const auto hold_steps = [&](int steps, const std::string& phase) {
    for (int s = 0; s < steps; ++s) {
      step(1.0, href);
      time_ += dt;
      record_contacts(-1, Cup::Idle, 0.0, phase, false, true);
      maybe_frame(state);
    }
  };
  result.robot_time = time_;
  hold_steps(static_cast<int>(std::lround(opt_.settle_time / dt)), "settling");
  mj_forward(m_.get(), d_.get());
  for (int k = 0; k < n_items; ++k)
    if (!parked_[k]) std::tie(result.items[k].settled_position_error, result.items[k].settled_orientation_error) = pose_error(k);
  box_driven_ = true;
  box_x_ = box_v_ = box_a_ = Vec2::Zero();
  for (std::size_t p = 0; p < opt_.physics.transport.size(); ++p) {
    const TransportPhase& phase = opt_.physics.transport[p];
    const int steps = std::max(1, static_cast<int>(std::lround(phase.duration / dt)));
    // The same velocity change as asked, over a whole number of steps (exact: ends at rest).
    box_a_ = phase.acceleration * (phase.duration / (steps * dt));
    for (int s = 0; s < steps; ++s) {
      hold_steps(1, "transport");  // the reference at the start of the step
      box_x_ += box_v_ * dt + 0.5 * box_a_ * dt * dt;
      box_v_ += box_a_ * dt;
    }
    if (progress) progress("transport", static_cast<int>(p + 1), static_cast<int>(opt_.physics.transport.size()));
  }
  box_v_ = box_a_ = Vec2::Zero();
  hold_steps(static_cast<int>(std::lround(opt_.physics.final_settle_time / dt)), "transport");
  mj_forward(m_.get(), d_.get());
}

// Judge each item at the end: its pose against the plan, and why it is off.
void Executor::judge(ExecutionResult& result) const {
  const int n_items = static_cast<int>(slots_.size());
  const Vec3 container = box_position();
  for (int k = 0; k < n_items; ++k) {
    ItemExecution& ex = result.items[k];
    const ItemSlot& s = slots_[k];
    if (parked_[k]) {
      ex.position_error = std::numeric_limits<double>::infinity();
      if (ex.explanation.empty()) ex.explanation = item_label(k) + " was not placed";
      continue;
    }
    const Vec3 c(d_->xpos[3 * s.body], d_->xpos[3 * s.body + 1], d_->xpos[3 * s.body + 2]);
    ex.final_position = c - container;
    std::tie(ex.position_error, ex.orientation_error) = pose_error(k);
    ex.tilt = std::acos(std::clamp(d_->xmat[9 * s.body + 8], -1.0, 1.0));
    ex.tipped = ex.tilt > opt_.physics.topple_tilt;
    ex.placed_ok = ex.picked && !ex.dropped &&
                   ex.position_error <= opt_.physics.position_tolerance &&
                   ex.orientation_error <= opt_.physics.orientation_tolerance;
    if (!ex.placed_ok && ex.explanation.empty()) ex.explanation = explain_off(result, k);
  }
  for (int k = 0; k < n_items; ++k) {
    ItemExecution& ex = result.items[k];
    if (ex.descent_corrections.empty()) continue;
    ex.descent_report = describe_corrections(item_label(k), ex.descent_corrections) +
                        (ex.descent_aborted ? ": lifted back and set aside, not placed"
                                            : ex.placed_ok ? ", and placed" : ", yet not within tolerance at the end");
    result.descent_reports.push_back(ex.descent_report);
  }
}

// Why item k ends off its planned pose: when it went off (at its own placement, pushed in the
// descent or released off height; while the later items were placed; in the transport), and
// what the plan puts under it that is not there (fell from the cup, or was not handled).
std::string Executor::explain_off(const ExecutionResult& result, int k) const {
  const int n_items = static_cast<int>(slots_.size());
  const ItemExecution& ex = result.items[k];
  const auto off = [&](double p, double a) {
    return p > opt_.physics.position_tolerance || a > opt_.physics.orientation_tolerance;
  };
  const auto deg = [](double a) { return num(a * 180 / std::numbers::pi); };
  std::string when;
  if (off(ex.placed_position_error, ex.placed_orientation_error))
    when = "already at its own placement (" + num(1000 * ex.placed_position_error) + " mm, " +
           deg(ex.placed_orientation_error) + "°" + held_off(ex) + ")";
  else if (off(ex.settled_position_error, ex.settled_orientation_error))
    when = "moved while later items were placed (" + num(1000 * ex.settled_position_error) + " mm, " +
           deg(ex.settled_orientation_error) + "° before the transport)";
  else
    when = "moved in the transport (" + num(1000 * ex.settled_position_error) + " mm, " +
           deg(ex.settled_orientation_error) + "° before it)";
  std::string missing;
  const Vec3 pk = scene_.items[k].planned_position, hk = 0.5 * scene_.items[k].size;
  for (int j = 0; j < n_items; ++j) {
    const Vec3 pj = scene_.items[j].planned_position, hj = 0.5 * scene_.items[j].size;
    const bool under = std::abs(pj.z() + hj.z() - (pk.z() - hk.z())) < 0.002 &&
                       std::abs(pj.x() - pk.x()) < hj.x() + hk.x() && std::abs(pj.y() - pk.y()) < hj.y() + hk.y();
    if (j != k && under && (parked_[j] || result.items[j].dropped))
      missing += (missing.empty() ? "" : ", ") + item_label(j);
  }
  return item_label(k) + " ends " + num(1000 * ex.position_error) + " mm and " + deg(ex.orientation_error) +
         "° from its planned pose after transport" + (ex.tipped ? " (tipped)" : "") + ": " + when +
         (ex.released_at_height ? "" : ", released " + num(1000 * ex.release_height_error) + " mm off the intended height") +
         (missing.empty() ? "" : "; what the plan puts under it is missing: " + missing);
}

// The run's totals, contacts and message.
void Executor::summarize(ExecutionResult& result, double wall) {
  const int n_items = static_cast<int>(slots_.size());
  std::sort(events_.begin(), events_.end(), [](const ContactEvent& a, const ContactEvent& b) { return a.time < b.time; });
  result.contacts = events_;
  for (const ContactEvent& e : events_) {
    for (ItemExecution& ex : result.items)
      if (ex.order_index == e.item) {
        ++ex.unintended_contacts;
        ex.peak_contact_force = std::max(ex.peak_contact_force, e.peak_force);
      }
  }
  result.items_total = n_items;
  for (const ItemExecution& ex : result.items) {
    result.items_placed_ok += ex.placed_ok ? 1 : 0;
    result.dropped += ex.dropped ? 1 : 0;
    result.not_picked += ex.picked ? 0 : 1;
    result.pick_retries += ex.pick_retries;
    if (std::isfinite(ex.position_error)) result.max_pose_error = std::max(result.max_pose_error, ex.position_error);
    else result.max_pose_error = std::numeric_limits<double>::infinity();
    result.max_orientation_error = std::max(result.max_orientation_error, ex.orientation_error);
    result.corrected_picks += ex.pick_corrected ? 1 : 0;
    result.max_correction_residual = std::max(result.max_correction_residual, ex.correction_residual);
    if (ex.picked) result.max_grasp_offset = std::max(result.max_grasp_offset, ex.grasp_offset);
    if (!ex.explanation.empty()) result.failures.push_back(ex.explanation);
    for (const DescentCorrection& c : ex.descent_corrections) {
      result.descent_touches += c.kind == DescentCorrection::Kind::Touch ? 1 : 0;
      result.early_releases += c.kind == DescentCorrection::Kind::Support ? 1 : 0;
      result.descent_aborts += c.kind == DescentCorrection::Kind::Abort ? 1 : 0;
    }
  }
  result.phantom_contacts = phantom_contacts_;
  for (const ContactEvent& e : events_)
    result.failures.push_back(e.subject + " touched " + e.other + " during " + e.phase + " at t = " + num(e.time) +
                              " s, " + num(e.peak_force) + " N" +
                              (e.planned_gap <= 0.001 ? " (the plan leaves " + num(1000 * std::max(0.0, e.planned_gap)) +
                                                            " mm between them)"
                                                      : ""));
  result.collisions = static_cast<int>(events_.size());
  result.max_tracking_error = max_tracking_;
  result.simulation_ok = d_->warning[mjWARN_BADQACC].number == 0 && d_->warning[mjWARN_BADQPOS].number == 0 &&
                         d_->warning[mjWARN_BADQVEL].number == 0 && d_->warning[mjWARN_CONTACTFULL].number == 0 &&
                         d_->warning[mjWARN_CNSTRFULL].number == 0;
  result.success = result.simulation_ok && result.items_placed_ok == n_items && result.collisions == 0;
  result.steps = steps_;
  result.simulated_time = time_;
  result.wall_time = wall;
  result.cup_diameter = opt_.suction.cup_diameter;
  result.holding_force = opt_.suction.holding_force();
  result.real_time_factor = wall > 0 ? time_ / wall : 0.0;
  result.message = std::string(result.success ? "OK" : "FAILED") + ": " + std::to_string(result.items_placed_ok) + " of " +
                   std::to_string(n_items) + " items placed within tolerance after transport, " +
                   std::to_string(result.collisions) + " unintended contacts, " + std::to_string(result.dropped) +
                   " dropped" + (result.simulation_ok ? "" : " (MuJoCo reported instability)");
}

}  // namespace

void ExecuteOptions::validate() const {
  physics.validate();
  require(suction.cup_diameter >= 0, "suction.cup_diameter", suction.cup_diameter, ">= 0 (0: the tool's cup)");
  require(suction.vacuum > 0, "suction.vacuum", suction.vacuum, "> 0");
  require(suction.shear_friction > 0, "suction.shear_friction", suction.shear_friction, "> 0");
  require(suction.seal_distance > 0, "suction.seal_distance", suction.seal_distance, "> 0");
  require(suction.seal_tilt > 0, "suction.seal_tilt", suction.seal_tilt, "> 0");
  require(suction.breakaway_time >= 0, "suction.breakaway_time", suction.breakaway_time, ">= 0");
  require(servo.bandwidth_hz > 0 && servo.bandwidth_hz * physics.timestep < 0.1, "servo.bandwidth_hz", servo.bandwidth_hz,
          "> 0 and below 0.1 / timestep");
  require(servo.damping_ratio > 0, "servo.damping_ratio", servo.damping_ratio, "> 0");
  require(servo.armature >= 0, "servo.armature", servo.armature, ">= 0");
  require(servo.joint_damping >= 0, "servo.joint_damping", servo.joint_damping, ">= 0");
  require(noise.pick_position >= 0, "noise.pick_position", noise.pick_position, ">= 0");
  require(noise.pick_yaw >= 0, "noise.pick_yaw", noise.pick_yaw, ">= 0");
  require(noise.size >= 0, "noise.size", noise.size, ">= 0");
  require(noise.joint_offset >= 0, "noise.joint_offset", noise.joint_offset, ">= 0");
  require(noise.gain_scale >= 0 && noise.gain_scale < 0.5, "noise.gain_scale", noise.gain_scale, "in [0, 0.5)");
  require(perception.position >= 0, "perception.position", perception.position, ">= 0");
  require(perception.yaw >= 0, "perception.yaw", perception.yaw, ">= 0");
  require(perception.size >= 0, "perception.size", perception.size, ">= 0");
  require(perception.place_margin >= 0, "perception.place_margin", perception.place_margin, ">= 0");
  require(perception.max_place_shift >= 0, "perception.max_place_shift", perception.max_place_shift, ">= 0");
  require(perception.retime_max_load > 0 && perception.retime_max_load <= 1, "perception.retime_max_load",
          perception.retime_max_load, "in (0, 1]");
  require(perception.retime_max_time_scale >= 1, "perception.retime_max_time_scale", perception.retime_max_time_scale,
          ">= 1");
  require(render.width >= 16 && render.width <= 4096, "render.width", render.width, "in [16, 4096]");
  require(render.height >= 16 && render.height <= 4096, "render.height", render.height, "in [16, 4096]");
  require(render.frame_period >= 0, "render.frame_period", render.frame_period, ">= 0");
  require(pick_retries >= 0 && pick_retries <= 10, "pick_retries", pick_retries, "in [0, 10]");
  require(box_camera.position >= 0 && box_camera.position <= 0.01, "box_camera.position", box_camera.position, "in [0, 0.01] m");
  require(box_camera.yaw >= 0 && box_camera.yaw <= 0.2, "box_camera.yaw", box_camera.yaw, "in [0, 0.2] rad");
  require(box_camera.margin >= 0 && box_camera.margin <= 0.01, "box_camera.margin", box_camera.margin, "in [0, 0.01] m");
  require(box_camera.max_shift >= 0 && box_camera.max_shift <= 0.05, "box_camera.max_shift", box_camera.max_shift,
          "in [0, 0.05] m");
  require(release_gap >= 0, "release_gap", release_gap, ">= 0");
  require(release_height_tolerance > 0, "release_height_tolerance", release_height_tolerance, "> 0");
  require(contact_force_threshold >= 0, "contact_force_threshold", contact_force_threshold, ">= 0");
  require(appear_gap >= 0, "appear_gap", appear_gap, ">= 0");
  require(settle_time >= 0, "settle_time", settle_time, ">= 0");
  require(speed_override > 0 && speed_override <= 1, "speed_override", speed_override, "in (0, 1]");
  guard.validate();
}

ExecutionResult execute(const Order& order, const Plan& plan, const ExecutionCell& cell,
                        const std::vector<ItemTrajectory>& trajectories, const ExecuteOptions& options,
                        std::vector<Image>* images, const ExecuteProgressFn& progress) {
  options.validate();
  if (options.render.enabled() && images == nullptr) throw Error("execute: render options enabled but no image list given");
  detail::MujocoScope mujoco;
  Executor ex(order, plan, cell, options);
  return ex.run(trajectories, images, progress);
}

VerifyResult execution_check(const ExecutionResult& execution, const VerifyOptions& physics) {
  VerifyResult v;
  for (const ItemExecution& e : execution.items) {
    if (!e.has_trajectory) continue;
    ItemCheck c;
    c.order_index = e.order_index;
    c.id = e.id;
    const bool placed = std::isfinite(e.position_error);
    if (placed) {
      c.final_position = e.final_position;
      c.position_error = e.position_error;
      c.orientation_error = e.orientation_error;
      c.tilt = e.tilt;
      c.settled_position_error = e.settled_position_error;
      c.settled_orientation_error = e.settled_orientation_error;
    }
    c.at_rest = true;
    c.toppled = e.tipped;
    c.within_tolerance = e.placed_ok;
    c.settled_within_tolerance = placed && e.picked && !e.dropped &&
                                 e.settled_position_error <= physics.position_tolerance &&
                                 e.settled_orientation_error <= physics.orientation_tolerance;
    v.items.push_back(std::move(c));
  }
  count_item_totals(v);
  v.items_checked = static_cast<int>(v.items.size());
  v.simulation_ok = execution.simulation_ok;
  v.stable = v.toppled_items == 0;
  v.simulated_time = execution.simulated_time;
  v.steps = execution.steps;
  v.phantom_contacts = execution.phantom_contacts;
  v.wall_time = execution.wall_time;
  v.message = "execution: " + std::to_string(execution.items_placed_ok) + " of " +
              std::to_string(execution.items_total) + " items placed ok";
  return v;
}

MonteCarloResult monte_carlo(const Order& order, const Plan& plan, const ExecutionCell& cell,
                             const std::vector<ItemTrajectory>& trajectories, const ExecuteOptions& options, int runs,
                             const ExecuteProgressFn& progress) {
  if (runs < 1) throw Error("monte_carlo: runs = " + std::to_string(runs) + ", must be >= 1");
  const auto start = std::chrono::steady_clock::now();
  MonteCarloResult mc;
  mc.runs = runs;
  ExecuteOptions o = options;
  o.noise.enabled = true;
  o.render = ExecuteRenderOptions{};
  int ok = 0, total = 0;
  for (int r = 0; r < runs; ++r) {
    o.noise.seed = options.noise.seed + static_cast<std::uint64_t>(r);
    const ExecutionResult res = execute(order, plan, cell, trajectories, o);
    if (mc.order_index.empty()) {
      for (const ItemExecution& ex : res.items) mc.order_index.push_back(ex.order_index);
      mc.item_success_rate.assign(res.items.size(), 0.0);
    }
    for (std::size_t k = 0; k < res.items.size(); ++k) mc.item_success_rate[k] += res.items[k].placed_ok ? 1.0 : 0.0;
    ok += res.items_placed_ok;
    total += res.items_total;
    mc.successful_runs += res.success ? 1 : 0;
    for (const std::string& f : res.failures) mc.failures.push_back("seed " + std::to_string(o.noise.seed) + ": " + f);
    if (progress) progress("run", r + 1, runs);
  }
  for (double& s : mc.item_success_rate) s /= runs;
  mc.placed_ok_share = total > 0 ? static_cast<double>(ok) / total : 0.0;
  mc.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return mc;
}

}  // namespace robopack::sim
