#include "robopack/sim/guarded_descent.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

namespace robopack::sim {

namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

constexpr double kCapFilter = 0.02;  // time constant of the speed cap's filter [s]

void guard_require(bool ok, const std::string& field, double value, const char* rule) {
  if (!ok) throw Error("guarded descent options: " + field + " = " + std::to_string(value) + ", must be " + rule);
}

/// The quintic of the pick correction's ramps (CorrectionRamp): its value, first and second
/// derivative in u on [0, 1].
void guard_quintic(double u, double& s, double& ds, double& dds) {
  if (u <= 0.0 || u >= 1.0) {
    s = u <= 0.0 ? 0.0 : 1.0;
    ds = dds = 0.0;
    return;
  }
  CorrectionRamp ramp;
  ramp.in_start = 0.0, ramp.in_end = 1.0, ramp.out_start = ramp.out_end = 2.0;
  s = ramp.at(u);
  ds = 30.0 * u * u * (1.0 - u) * (1.0 - u);
  dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
}

/// Damped least-squares solve J x = b (the pick correction's damping).
VectorXd guard_dls(const Jacobian& J, const Eigen::Matrix<double, 6, 1>& b) {
  const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
  return J.transpose() * A.ldlt().solve(b);
}

std::string guard_num(double v, int decimals = 1) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

/// The gap between two boxes along each axis (< 0: they overlap along it by at least that much;
/// contact_zones() and side_room() share it).
Vector3d separation(const PlannedBox& p, const PlannedBox& q) {
  return (p.centre - q.centre).cwiseAbs() - 0.5 * (p.size + q.size);
}

}  // namespace

std::string describe_corrections(const std::string& subject, const std::vector<DescentCorrection>& cs) {
  std::string out = subject;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const DescentCorrection& c = cs[k];
    if (k > 0) out += "; then";
    const std::string other = c.other.empty() ? "something" : c.other;
    const std::string when = " at t = " + guard_num(c.time) + " s, " + guard_num(c.force) + " N";
    switch (c.kind) {
      case DescentCorrection::Kind::Touch: {
        const int axis = std::abs(c.move.x()) >= std::abs(c.move.y()) ? 0 : 1;
        out += " touched " + other + " during descent" + when + ", " + guard_num(1000 * c.height) +
               " mm above the planned release; moved " + guard_num(1000 * std::abs(c.move(axis))) + " mm away (" +
               (c.move(axis) >= 0 ? "+" : "-") + (axis == 0 ? "x" : "y") + ")";
        break;
      }
      case DescentCorrection::Kind::Support:
        out += " met its support (" + other + ") " + guard_num(1000 * c.height) + " mm above the planned release height" +
               when + ": stopped and released there";
        break;
      case DescentCorrection::Kind::Abort:
        out += " touched " + other + " during descent" + when + ", " + guard_num(1000 * c.height) +
               " mm above the planned release, and the guarded descent gave up: " + c.reason;
        break;
    }
  }
  return out;
}

std::vector<std::pair<double, double>> contact_zones(const PlannedBox& item, const std::vector<PlannedBox>& placed,
                                                     const Vector3d& container, double release_gap, double near) {
  std::vector<std::pair<double, double>> zones;
  const double released_bottom = item.centre.z() - 0.5 * item.size.z() + release_gap;
  const auto add = [&](double top) {
    const double h = top - released_bottom;
    if (h > 0.0) zones.emplace_back(h - 0.004, h + 0.008);
  };
  for (const PlannedBox& b : placed) {
    const Vector3d gap = separation(item, b);
    if (gap.x() < near && gap.y() < near && std::max(gap.x(), gap.y()) > -1e-9) add(b.centre.z() + 0.5 * b.size.z());
  }
  const Vector3d lo = item.centre - 0.5 * item.size, hi = item.centre + 0.5 * item.size;
  if (lo.x() < near || lo.y() < near || hi.x() > container.x() - near || hi.y() > container.y() - near) add(container.z());
  return zones;
}

Eigen::Matrix2d side_room(const PlannedBox& item, const std::vector<PlannedBox>& placed, const Vector3d& container) {
  const Vector3d lo = item.centre - 0.5 * item.size, hi = item.centre + 0.5 * item.size;
  Eigen::Matrix2d room;
  room << lo.x(), container.x() - hi.x(), lo.y(), container.y() - hi.y();
  for (const PlannedBox& b : placed) {
    if (b.centre.z() + 0.5 * b.size.z() <= lo.z() + 1e-9) continue;  // below it
    const Vector3d gap = separation(item, b);
    if (gap.x() > 0.0 && gap.y() > 0.0) continue;  // diagonal to it
    // Beside it along the axis it is apart on; overlapping both ways (planned into it), along
    // the axis of the smaller overlap.
    const int a = gap.x() >= gap.y() ? 0 : 1;
    const int side = b.centre(a) >= item.centre(a) ? 1 : 0;
    room(a, side) = std::min(room(a, side), gap(a));
  }
  return room;
}

void GuardedDescentOptions::validate() const {
  guard_require(contact_force > 0, "guard.contact_force", contact_force, "> 0");
  guard_require(force_limit > contact_force, "guard.force_limit", force_limit, "> contact_force");
  guard_require(step > 0, "guard.step", step, "> 0");
  guard_require(max_offset >= step, "guard.max_offset", max_offset, ">= step");
  guard_require(max_tries >= 1, "guard.max_tries", max_tries, ">= 1");
  guard_require(backoff >= 0, "guard.backoff", backoff, ">= 0");
  guard_require(support_zone >= 0, "guard.support_zone", support_zone, ">= 0");
  guard_require(stop_time > 0, "guard.stop_time", stop_time, "> 0");
  guard_require(move_time > 0, "guard.move_time", move_time, "> 0");
  guard_require(approach_speed > 0, "guard.approach_speed", approach_speed, "> 0");
  guard_require(braking > 0, "guard.braking", braking, "> 0");
  guard_require(near >= 0, "guard.near", near, ">= 0");
  guard_require(final_zone >= 0, "guard.final_zone", final_zone, ">= 0");
  guard_require(slide_speed >= 0, "guard.slide_speed", slide_speed, ">= 0");
  guard_require(squeeze_force == 0 || (squeeze_force > contact_force && squeeze_force < force_limit),
                "guard.squeeze_force", squeeze_force, "0 or > contact_force and < force_limit");
}

GuardedDescent::GuardedDescent(const GuardedDescentOptions& options, const ItemTrajectory& tr,
                               ToolKinematicsFn kinematics, double dt, VectorXd lower, VectorXd upper)
    : opt_(options), tr_(&tr), kin_(std::move(kinematics)), dt_(dt), lower_(std::move(lower)), upper_(std::move(upper)) {
  if (!opt_.enabled || tr.t.size() < 2 || !(dt > 0.0)) return;
  const double transfer = tr.phase_end("transfer"), descent = tr.phase_end("descent");
  if (transfer < 0.0 || descent <= transfer) return;
  t_descent_ = transfer;
  t_release_ = tr.t_release;
  t_end_ = tr.t.back();
  // The lift after a stop goes back up the descent. A top grasp's retreat is the descent
  // reversed, ending where the descent began; a side grasp's backs off the face and goes
  // straight up, ending beside where the descent began (backoff_; a blend to its end).
  std::size_t k0 = 0;
  while (k0 + 1 < tr.t.size() && tr.t[k0] < t_descent_ - 1e-9) ++k0;
  if (tr.qd[k0].cwiseAbs().maxCoeff() > 1e-3) return;  // the descent starts at rest (to the pick correction's differences)
  Pose3 X;
  Jacobian J(6, tr.q.front().size());
  if ((tr.q[k0] - tr.q.back()).cwiseAbs().maxCoeff() > 1e-6) {
    kin_(tr.q.back(), X, J);
    const Vector3d end = X.translation();
    kin_(tr.q[k0], X, J);
    const Vector3d d = end - X.translation();
    if (d.norm() > 0.2) return;  // neither retreat: the path is played as planned
    reversible_ = false;
    backoff_ = Vector3d(d.x(), d.y(), 0.0);
  }
  double z_release = 0.0;
  for (std::size_t k = k0; k < tr.t.size() && tr.t[k] <= t_release_ + 1e-9; ++k) {
    kin_(tr.q[k], X, J);
    h_t_.push_back(tr.t[k]);
    h_z_.push_back(X.translation().z());
    z_release = X.translation().z();
  }
  if (h_t_.size() < 2) return;
  for (double& z : h_z_) z -= z_release;
  dq_ = VectorXd::Zero(tr.q.front().size());
  active_ = true;
}

double GuardedDescent::height_at(double tau) const {
  if (h_t_.empty()) return 0.0;
  if (tau <= h_t_.front()) return h_z_.front();
  if (tau >= h_t_.back()) return h_z_.back();
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(h_t_.begin(), h_t_.end(), tau) - h_t_.begin());
  const double u = (tau - h_t_[k - 1]) / (h_t_[k] - h_t_[k - 1]);
  return h_z_[k - 1] + u * (h_z_[k] - h_z_[k - 1]);
}

double GuardedDescent::path_speed(double tau) const {
  if (tau <= t_descent_ || tau >= t_release_ || h_t_.size() < 2) return 0.0;
  const double e = 1e-3;
  return std::abs(height_at(std::min(tau + e, t_release_)) - height_at(std::max(tau - e, t_descent_))) /
         (std::min(tau + e, t_release_) - std::max(tau - e, t_descent_));
}

double GuardedDescent::speed_cap(double tau) const {
  if (tau <= t_descent_ || tau >= t_release_ || h_t_.size() < 2) return 1.0;
  const double h = height_at(tau);
  // The path's own vertical speed per unit of its time there.
  const double dh = path_speed(tau);
  if (dh <= 1e-9) return 1.0;
  double v = std::numeric_limits<double>::infinity();
  const auto zone = [&](double low, double high) {
    if (h < low) {  // passed: beside the face from here on
      if (opt_.slide_speed > 0.0) v = std::min(v, opt_.slide_speed);
      return;
    }
    const double above = std::max(0.0, h - high);
    v = std::min(v, std::sqrt(opt_.approach_speed * opt_.approach_speed + 2.0 * opt_.braking * above));
  };
  zone(-1.0, opt_.final_zone);
  for (const auto& [low, high] : zones_) zone(low, high);
  return std::min(1.0, v / dh);
}

void GuardedDescent::set_rate(double target, double duration) {
  pristine_ = false;
  rate0_ = rate_, rate1_ = target, rate_t0_ = clock_, rate_T_ = duration;
}

void GuardedDescent::start_offset(const Vector3d& target, double duration) {
  pristine_ = false;
  off0_ = offset_, off1_ = target, off_t0_ = clock_, off_T_ = duration;
}

Vector3d GuardedDescent::offset_at(double t, Vector3d* v, Vector3d* a) const {
  double s, ds, dds;
  guard_quintic((t - off_t0_) / off_T_, s, ds, dds);
  if (v) *v = (off1_ - off0_) * (ds / off_T_);
  if (a) *a = (off1_ - off0_) * (dds / (off_T_ * off_T_));
  return off0_ + s * (off1_ - off0_);
}

void GuardedDescent::begin_retreat(State s) {
  state_ = s;
  state_t0_ = clock_;
  set_rate(-1.0, opt_.move_time);
}

double GuardedDescent::advance() {
  ++steps_;
  clock_ = static_cast<double>(steps_) * dt_;
  if (!active_) {
    tau_ = clock_;
    return tau_;
  }
  const bool forward = state_ == State::Follow || state_ == State::Resume || state_ == State::Stopping;
  if (pristine_) {
    if (speed_cap(clock_) >= 1.0) {
      tau_ = clock_;
      return tau_;
    }
    pristine_ = false;  // the approach speed from here on
    tau_ = clock_ - dt_;
  }
  const double previous = rate_;
  double s, ds, dds;
  guard_quintic((clock_ - rate_t0_) / rate_T_, s, ds, dds);
  rate_ = rate0_ + s * (rate1_ - rate0_);
  if (forward && rate_ > 0.0) {
    // A first-order filter (time constant kCapFilter) on the cap, so that the path's rate, and
    // with it the joint reference's velocity, does not jump at every trajectory sample (its
    // numerical derivative would put spikes into the feed-forward acceleration).
    // Where the cap rises (out of a zone) the tool speeds up again no harder than it brakes.
    double cap = cap_ + (speed_cap(tau_) - cap_) * std::min(1.0, dt_ / kCapFilter);
    const double dh = path_speed(tau_);
    if (dh > 1e-9) cap = std::min(cap, cap_ + opt_.braking * dt_ / dh);
    cap_ = cap;
    rate_ = std::min(rate_, cap_);
  }
  rate_dot_ = (rate_ - previous) / dt_;
  tau_ += 0.5 * (previous + rate_) * dt_;
  if ((state_ == State::Retreat || state_ == State::Lift) && tau_ <= t_descent_) {
    if (reversible_) {
      // Back at the pre-place, at rest: the retreat's end is the same configuration.
      tau_ = t_end_;
      state_ = State::End;
      rate0_ = rate1_ = rate_ = 1.0;
      rate_dot_ = 0.0;
    } else {
      // Back at the pre-place (plus the back-off): blend in joint space to the retreat's end,
      // from the reference last commanded (the offset's correction included).
      state_ = State::Blend;
      blend_from_ = last_q_.size() == tr_->q.back().size() ? last_q_ : tr_->q[0];
      const double dq = (tr_->q.back() - blend_from_).cwiseAbs().maxCoeff();
      blend_t0_ = clock_;
      blend_T_ = std::max(2.0 * opt_.move_time, 1.875 * dq / 0.5);  // the quintic's peak speed <= 0.5 rad/s
      off0_ = off1_ = offset_ = Vector3d::Zero();
      off_t0_ = clock_, off_T_ = dt_;
      ramped_out_ = true;
      dq_.setZero();
    }
  }
  if (state_ == State::Blend) {
    tau_ = t_descent_;
    rate0_ = rate1_ = rate_ = 0.0;
    rate_dot_ = 0.0;
    if (clock_ >= blend_t0_ + blend_T_) {
      tau_ = t_end_;
      state_ = State::End;
      rate0_ = rate1_ = rate_ = 1.0;
    }
    return tau_;
  }
  if (tau_ < 0.0) tau_ = 0.0;
  offset_ = offset_at(clock_, nullptr, nullptr);
  if (tau_ >= t_end_ && !ramped_out_ && clock_ >= off_t0_ + off_T_) {
    ramped_out_ = true;
    if (offset_.norm() > 0.0) start_offset(Vector3d::Zero(), 2.0 * opt_.move_time);
  }
  return tau_;
}

bool GuardedDescent::finished(double dwell) const {
  const double end = t_end_ > 0.0 ? t_end_ : (tr_->t.empty() ? 0.0 : tr_->t.back());
  if (!active_ || pristine_) return steps_ >= static_cast<long>(std::ceil((end + dwell) / dt_ - 1e-9));
  if (clock_ > end + dwell + 60.0) return true;  // a bound on the whole motion
  return tau_ >= end + dwell - 1e-9 && ramped_out_ && clock_ >= off_t0_ + off_T_;
}

void GuardedDescent::modify(VectorXd& q, VectorXd& qd, VectorXd& qdd) {
  if (!active_ || pristine_) return;
  if (state_ == State::Blend) {
    double s, ds, dds;
    guard_quintic((clock_ - blend_t0_) / blend_T_, s, ds, dds);
    const VectorXd d = tr_->q.back() - blend_from_;
    q = blend_from_ + s * d;
    qd = (ds / blend_T_) * d;
    qdd = (dds / (blend_T_ * blend_T_)) * d;
    last_q_ = q;
    return;
  }
  qdd = qdd * (rate_ * rate_) + qd * rate_dot_;
  qd *= rate_;
  if (offset_.isZero(0.0) && off1_.isZero(0.0) && off0_.isZero(0.0)) {
    dq_.setZero();
    last_q_ = q;
    return;
  }
  Pose3 X;
  Jacobian J(6, q.size());
  kin_(q, X, J);
  Pose3 target = X;
  target.translation() += offset_;
  VectorXd q1 = q + dq_;
  kin_(q1, X, J);
  Eigen::Matrix<double, 6, 1> e = robot::pose_error(X, target);
  for (int it = 0; it < 6 && (e.head<3>().norm() > 1e-9 || e.tail<3>().norm() > 1e-9); ++it) {
    q1 += guard_dls(J, e);
    if (lower_.size() == q1.size()) q1 = q1.cwiseMax(lower_);
    if (upper_.size() == q1.size()) q1 = q1.cwiseMin(upper_);
    kin_(q1, X, J);
    e = robot::pose_error(X, target);
  }
  max_residual_ = std::max(max_residual_, e.head<3>().norm());
  dq_ = q1 - q;
  q = q1;
  last_q_ = q;
  Vector3d v, a;
  offset_at(clock_, &v, &a);
  Eigen::Matrix<double, 6, 1> tv = Eigen::Matrix<double, 6, 1>::Zero(), ta = Eigen::Matrix<double, 6, 1>::Zero();
  tv.head<3>() = v;
  ta.head<3>() = a;
  qd += guard_dls(J, tv);
  qdd += guard_dls(J, ta);
}

void GuardedDescent::give_up(const std::string& why) {
  DescentCorrection c;
  c.kind = DescentCorrection::Kind::Abort;
  c.time = touch_time_, c.force = peak_, c.height = touch_height_, c.other = peak_sense_.other, c.reason = why;
  corrections_.push_back(c);
  aborted_ = true;
  start_offset(offset_, opt_.move_time);  // hold the offset where it is
  begin_retreat(State::Lift);
}

void GuardedDescent::touch(double force, const DescentSense& s) {
  touch_time_ = clock_;
  touch_height_ = height_at(tau_) + offset_.z();
  peak_ = force;
  peak_sense_ = s;
  state_ = State::Stopping;
  state_t0_ = clock_;
}

bool GuardedDescent::classify_stop() {
  // Stopped: what was it? The centre of pressure: where the sensed force's line of
  // action meets the item's bottom face, against where the item is by the grasp.
  const Vector3d F = peak_sense_.force;
  const Vector3d& M = peak_sense_.moment;
  const double zb = peak_sense_.bottom;
  const bool below = F.z() > 0.0 && F.z() >= 0.7 * F.norm();
  Eigen::Vector2d cop = Eigen::Vector2d::Zero(), side = Eigen::Vector2d::Zero();
  const bool vertical = F.z() > 0.2 * F.norm() && F.z() > 1e-6;
  if (vertical) {
    cop = Eigen::Vector2d((zb * F.x() - M.y()) / F.z(), (M.x() + zb * F.y()) / F.z());
    for (int a = 0; a < 2; ++a) side(a) = peak_sense_.half(a) > 0 ? cop(a) / peak_sense_.half(a) : 0.0;
  }
  const bool inside = vertical && side.cwiseAbs().maxCoeff() <= 0.5;
  if (below && inside && touch_height_ <= opt_.support_zone) {
    DescentCorrection c;
    c.kind = DescentCorrection::Kind::Support;
    c.time = touch_time_, c.force = peak_, c.height = touch_height_, c.other = peak_sense_.other;
    corrections_.push_back(c);
    state_ = State::Released;
    state_t0_ = clock_;
    return true;
  }
  if (squeezing_) {  // pressed in between the contacts and stopped again
    give_up("touched on both sides with no room, and pressed in with up to " + guard_num(opt_.squeeze_force, 0) +
            " N it did not go down");
    return false;
  }
  const bool sideways = F.head<2>().norm() >= 0.2 * F.norm();
  if (inside && !sideways) {
    give_up("the item rests flat on something " + guard_num(1000 * touch_height_) +
            " mm above the planned release height");
    return false;
  }
  if (++tries_ > opt_.max_tries) {
    give_up("the contact persisted after " + std::to_string(opt_.max_tries) + " corrections");
    return false;
  }
  // Away from the side the contact is on (the centre of pressure towards an edge of the
  // footprint), or along the horizontal force of a contact on a side face. A force more
  // horizontal than vertical is a side face's (its normal force, with the friction of the
  // slide down it upward): its line of action says nothing about the side (a yawed item's
  // corner against a wall puts the centre of pressure at the corner, as near the edge
  // across the wall as the one along it), its horizontal direction says which way is free.
  const bool side_face = F.head<2>().norm() >= std::abs(F.z());
  int axis = 0;
  double sign = 1.0;
  if (vertical && !inside && !side_face) {
    axis = std::abs(side.x()) >= std::abs(side.y()) ? 0 : 1;
    sign = cop(axis) > 0.0 ? -1.0 : 1.0;
  } else {
    axis = std::abs(F.x()) >= std::abs(F.y()) ? 0 : 1;
    sign = F(axis) >= 0.0 ? 1.0 : -1.0;
  }
  // The plan's word on it (set_side_room()): a contact on a side where the plan puts nothing
  // near, while a neighbour or a wall stands close along the other axis, is that one's.
  // (Order 89 of the study, with noise: a cookie box 2 mm from a powder pouch along y and 34
  // and 25 mm from anything along x met the pouch's top edge with its bottom edge; the force
  // pointed along x, and three moves along x ended at the 4 mm bound.)
  if (side_room_) {
    const Eigen::Matrix2d& room = *side_room_;
    const int other = 1 - axis;
    const int contact_side = sign > 0.0 ? 0 : 1;  // moving + means the contact is on the - side
    if (room(axis, contact_side) > 2.0 * opt_.near && room.row(other).minCoeff() <= opt_.near) {
      axis = other;
      sign = room(other, 0) <= room(other, 1) ? 1.0 : -1.0;
    }
  }
  move_aside(axis, sign);
  return false;
}

void GuardedDescent::move_aside(int axis, double sign) {
  // Bracket the room along the axis: a contact that sends the tool + at offset o says the
  // item is blocked at o and below (lo_), one that sends it − at o, at o and above (hi_).
  // Touched on both sides (squeezed between a wall and a neighbour, say): go to the middle
  // of what is left, instead of stepping back and forth by a whole step.
  const double o = offset_(axis);
  if (sign > 0.0) {
    lo_(axis) = std::max(lo_(axis), o);
  } else {
    hi_(axis) = std::min(hi_(axis), o);
  }
  // The room left is tried while it is at least a fifth of a step wide (the tool, at one
  // end of it, moves half of that). Until 23 Dec 2026 a move under a quarter step gave up
  // as well, so that a room under half a step (0.75 mm) was never tried.
  double target = o + sign * opt_.step;
  if (lo_(axis) > -1.0 && hi_(axis) < 1.0) {
    target = 0.5 * (lo_(axis) + hi_(axis));
    if (hi_(axis) - lo_(axis) < 0.2 * opt_.step) {
      if (opt_.squeeze_force > 0.0 && !squeezing_) {
        squeezing_ = true;  // to the middle, and down again pressing up to squeeze_force
      } else {
        give_up("touched on both sides along " + std::string(axis == 0 ? "x" : "y") + " " +
                guard_num(1000 * std::max(0.0, hi_(axis) - lo_(axis))) + " mm apart: no room");
        return;
      }
    }
  }
  Vector3d next = offset_;
  next.z() = 0.0;
  next(axis) = std::clamp(target, -opt_.max_offset, opt_.max_offset);
  const double moved = next(axis) - offset_(axis);
  if (next(axis) != target && std::abs(moved) < 0.25 * opt_.step) {
    give_up("the correction reached its bound of " + std::to_string(opt_.max_offset * 1000).substr(0, 3) + " mm");
    return;
  }
  DescentCorrection c;
  c.kind = DescentCorrection::Kind::Touch;
  c.time = touch_time_, c.force = peak_, c.height = touch_height_, c.other = peak_sense_.other;
  c.move = Eigen::Vector2d::Zero();
  c.move(axis) = moved;
  corrections_.push_back(c);
  side_target_ = next;
  state_ = State::Up;
  state_t0_ = clock_;
  start_offset(Vector3d(offset_.x(), offset_.y(), offset_.z() + opt_.backoff), opt_.move_time);
}

bool GuardedDescent::sense(const DescentSense& s) {
  if (!active_) return false;
  const double f = s.force.norm();
  const bool window = s.held && tau_ > t_descent_ && tau_ < t_release_ - 1e-9;
  const double stop_force = squeezing_ ? opt_.squeeze_force : opt_.contact_force;
  switch (state_) {
    case State::Follow:
    case State::Resume:
      if (window && s.force.z() > stop_force) {
        touch(f, s);
        set_rate(0.0, opt_.stop_time);
        if (f >= opt_.force_limit) give_up("the force reached " + std::to_string(f) + " N");
      }
      return false;
    case State::Down:
      if (window && s.force.z() > stop_force) {
        touch(f, s);
        start_offset(offset_, opt_.stop_time);  // stop the move down where it is
      }
      if (clock_ >= off_t0_ + off_T_ && state_ == State::Down) {
        state_ = State::Resume;
        set_rate(1.0, opt_.move_time);
      }
      return false;
    case State::Stopping: {
      if (f > peak_) peak_ = f, peak_sense_ = s;
      if (peak_ >= opt_.force_limit) {
        give_up("the force reached the " + std::to_string(static_cast<int>(opt_.force_limit)) + " N limit");
        return false;
      }
      if (!s.held || tau_ >= t_release_ - 1e-9) {  // released (or dropped) meanwhile: go on
        state_ = State::Follow;
        set_rate(1.0, opt_.move_time);
        return false;
      }
      if (clock_ < std::max(rate_t0_ + rate_T_, off_t0_ + off_T_)) return false;
      return classify_stop();
    }
    case State::Up:
      if (clock_ >= off_t0_ + off_T_) {
        state_ = State::Side;
        start_offset(Vector3d(side_target_.x(), side_target_.y(), offset_.z()), opt_.move_time);
      }
      return false;
    case State::Side:
      if (clock_ >= off_t0_ + off_T_) {
        state_ = State::Down;
        start_offset(Vector3d(offset_.x(), offset_.y(), 0.0), opt_.move_time);
      }
      return false;
    case State::Released:
      if (clock_ - state_t0_ >= 0.1) {
        if (reversible_) {
          begin_retreat(State::Retreat);
        } else {
          // A side grasp: the cup backs off the face as the planned retreat does (at most
          // 0.1 m/s), then goes up the descent with that offset.
          state_ = State::BackOff;
          state_t0_ = clock_;
          start_offset(offset_ + backoff_, std::max(opt_.move_time, 1.875 * backoff_.norm() / 0.1));
        }
      }
      return false;
    case State::BackOff:
      if (clock_ >= off_t0_ + off_T_) begin_retreat(State::Retreat);
      return false;
    case State::Retreat:
    case State::Lift:
    case State::Blend:
    case State::End:
      return false;
  }
  return false;
}

}  // namespace robopack::sim
