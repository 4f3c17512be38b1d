#include "robopack/robot/ur_ik.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace robopack::robot {
namespace {

constexpr double kPi = std::numbers::pi;

// Rotation by θ about the line through p along unit w.
Pose screw(const Vec3& w, const Vec3& p, double theta) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(theta, w).toRotationMatrix();
  X.translation() = p - X.linear() * p;
  return X;
}

// Subproblem 4: the θ with a · Rot(w, θ) b = c; returns how many (0, 1 or 2).
int dot_angle(const Vec3& a, const Vec3& w, const Vec3& b, double c, double theta[2]) {
  const Vec3 b_par = w * w.dot(b), b_perp = b - b_par;
  const double A = a.dot(b_perp), B = a.dot(w.cross(b_perp)), C = c - a.dot(b_par);
  const double R = std::hypot(A, B);
  if (R < 1e-12) return 0;
  double ratio = C / R;
  if (std::abs(ratio) > 1.0 + 1e-9) return 0;
  ratio = std::clamp(ratio, -1.0, 1.0);
  const double base = std::atan2(B, A), half = std::acos(ratio);
  theta[0] = base + half;
  theta[1] = base - half;
  return 2;
}

// Subproblem 1: the θ with Rot(w, θ) u parallel to v in the plane normal to w; false when u or
// v lies along w (θ is then free).
bool turn_angle(const Vec3& w, const Vec3& u, const Vec3& v, double& theta) {
  const Vec3 up = u - w * w.dot(u), vp = v - w * w.dot(v);
  if (up.norm() < 1e-9 || vp.norm() < 1e-9) return false;
  theta = std::atan2(w.dot(up.cross(vp)), up.dot(vp));
  return true;
}

// θ moved by multiples of 2π to the value nearest `ref` inside [lo, hi]; false if none is.
bool nearest_within(double theta, double ref, double lo, double hi, double& out) {
  double t = ref + std::remainder(theta - ref, 2 * kPi);
  if (t < lo) t += 2 * kPi * std::ceil((lo - t) / (2 * kPi));
  if (t > hi) t -= 2 * kPi * std::ceil((t - hi) / (2 * kPi));
  if (t < lo || t > hi) return false;
  // The other side of ref may be nearer and still inside.
  const double other = t + (t > ref ? -2 * kPi : 2 * kPi);
  if (other >= lo && other <= hi && std::abs(other - ref) < std::abs(t - ref)) t = other;
  out = t;
  return true;
}

bool parallel(const Vec3& a, const Vec3& b) { return a.cross(b).norm() < 1e-9; }

}  // namespace

UrKinematics make_ur_kinematics(const Model& model) {
  if (model.nq() != 6) {
    throw Error("robot '" + model.name + "': UR-type IK needs 6 joints, it has " + std::to_string(model.nq()));
  }
  Data d = make_data(model);
  UrKinematics k;
  k.M = forward_kinematics(model, d, VecX::Zero(6));
  for (int j = 0; j < 6; ++j) {
    const auto J = static_cast<std::size_t>(j);
    k.axis[J] = (d.X_base_joint[J].linear() * model.joints[J].axis).normalized();
    k.point[J] = d.X_base_joint[J].translation();
    k.lower[J] = model.joints[J].lower;
    k.upper[J] = model.joints[J].upper;
  }
  const std::string who = "robot '" + model.name + "': not a UR-type arm: ";
  if (!parallel(k.axis[1], k.axis[2]) || !parallel(k.axis[1], k.axis[3])) {
    throw Error(who + "the axes of joints 2, 3 and 4 are not parallel");
  }
  if (parallel(k.axis[0], k.axis[1])) throw Error(who + "the axes of joints 1 and 2 are parallel");
  // Axes 5 and 6 intersect: the common normal has length 0.
  const Vec3 n = k.axis[4].cross(k.axis[5]);
  if (n.norm() < 1e-9) throw Error(who + "the axes of joints 5 and 6 are parallel");
  const Vec3 dp = k.point[5] - k.point[4];
  if (std::abs(dp.dot(n.normalized())) > 1e-9) throw Error(who + "the axes of joints 5 and 6 do not intersect");
  // Intersection: point[4] + s axis[4] on line 6.
  const double s = dp.cross(k.axis[5]).dot(n) / n.squaredNorm();
  k.wrist = k.point[4] + s * k.axis[4];
  return k;
}

int ur_ik_all(const UrKinematics& k, const Pose& X, const double* reference, IkSolutions& out, IkValid& valid,
              double limit_margin) {
  valid.fill(false);
  const Vec3 &w1 = k.axis[0], &w2 = k.axis[1], &w5 = k.axis[4], &w6 = k.axis[5];
  const Pose X_last = X * k.M.inverse();  // the pose of the last link relative to q = 0
  const Vec3 P = X_last * k.wrist;
  const Vec3 w6_t = X_last.linear() * w6;
  double t1[2];
  if (dot_angle(w2, w1, P - k.point[0], w2.dot(k.wrist) - w2.dot(k.point[0]), t1) == 0) return 0;
  int count = 0;
  for (int i1 = 0; i1 < 2; ++i1) {
    const double q1 = -t1[i1];
    const Vec3 w_par = Eigen::AngleAxisd(q1, w1) * w2;  // the parallel axes' direction
    double t5[2];
    if (dot_angle(w2, w5, w6, w_par.dot(w6_t), t5) == 0) continue;
    for (int i5 = 0; i5 < 2; ++i5) {
      const double q5 = t5[i5];
      double q6 = reference[5];
      turn_angle(w6, X_last.linear().transpose() * w_par, Eigen::AngleAxisd(-q5, w5) * w2, q6);
      // E2 E3 E4 = E1⁻¹ X_last E6⁻¹ E5⁻¹.
      const Pose G = screw(w1, k.point[0], -q1) * X_last * screw(w6, k.point[5], -q6) * screw(w5, k.point[4], -q5);
      const Vec3 Q = G * k.point[3];
      const Vec3 u = k.point[2] - k.point[1], v = k.point[3] - k.point[2];
      const Vec3 up = u - w2 * w2.dot(u), vp = v - w2 * w2.dot(v), Qp = (Q - k.point[1]) - w2 * w2.dot(Q - k.point[1]);
      double t3[2];
      const int n3 = dot_angle(up, w2, vp, 0.5 * (Qp.squaredNorm() - up.squaredNorm() - vp.squaredNorm()), t3);
      for (int i3 = 0; i3 < 2 && n3 > 0; ++i3) {
        const double q3 = t3[i3];
        const Vec3 x3 = up + Eigen::AngleAxisd(q3, w2) * vp;  // the wrist point from axis 2, q2 = 0
        double q2 = 0, phi = 0;
        if (!turn_angle(w2, x3, Qp, q2)) continue;
        const Vec3 perp = w2.unitOrthogonal();
        turn_angle(w2, perp, G.linear() * perp, phi);
        const double q[6] = {q1, q2, q3, phi - q2 - q3, q5, q6};
        const int b = 4 * i1 + 2 * i5 + i3;
        auto& s = out[static_cast<std::size_t>(b)];
        s.fill(0.0);
        bool ok = true;
        for (int j = 0; j < 6 && ok; ++j) {
          const auto J = static_cast<std::size_t>(j);
          ok = nearest_within(q[j], reference[j], k.lower[J] + limit_margin, k.upper[J] - limit_margin, s[J]);
        }
        // The clamped subproblems near the workspace boundary: keep only exact solutions.
        if (ok) {
          Pose F = Pose::Identity();
          for (int j = 0; j < 6; ++j) F = F * screw(k.axis[static_cast<std::size_t>(j)], k.point[static_cast<std::size_t>(j)], s[static_cast<std::size_t>(j)]);
          const auto e = pose_error(F * k.M, X);
          ok = e.head<3>().norm() < 1e-6 && e.tail<3>().norm() < 1e-6;
        }
        valid[static_cast<std::size_t>(b)] = ok;
        count += ok ? 1 : 0;
      }
    }
  }
  return count;
}

bool ur_ik(const UrKinematics& kin, const Pose& X_base_tip, const VecX& seed, VecX& q, double limit_margin) {
  if (seed.size() != 6) throw Error("ur_ik: seed has " + std::to_string(seed.size()) + " values, the arm has 6");
  IkSolutions sol{};
  IkValid valid{};
  if (ur_ik_all(kin, X_base_tip, seed.data(), sol, valid, limit_margin) == 0) return false;
  double best = std::numeric_limits<double>::infinity();
  int pick = -1;
  for (int b = 0; b < 8; ++b) {
    if (!valid[static_cast<std::size_t>(b)]) continue;
    double worst = 0;
    for (int j = 0; j < 6; ++j) worst = std::max(worst, std::abs(sol[static_cast<std::size_t>(b)][static_cast<std::size_t>(j)] - seed(j)));
    if (worst < best) best = worst, pick = b;
  }
  if (q.size() != 6) q.resize(6);
  for (int j = 0; j < 6; ++j) q(j) = sol[static_cast<std::size_t>(pick)][static_cast<std::size_t>(j)];
  return true;
}

}  // namespace robopack::robot
