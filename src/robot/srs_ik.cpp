#include "robopack/robot/srs_ik.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace robopack::robot {
namespace {

using Mat3 = Eigen::Matrix3d;

Mat3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

Mat3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

Mat3 skew(const Vec3& u) {
  Mat3 K;
  K << 0, -u.z(), u.y(), u.z(), 0, -u.x(), -u.y(), u.x(), 0;
  return K;
}

// Z-Y-Z Euler angles of M = Rz(a) Ry(b) Rz(c) on both branches: index 0 with b >= 0, index 1
// with b <= 0 (a and c turned by π, b negated).
struct Zyz {
  double a[2], b[2], c[2];
};

double turned(double x) { return x > 0 ? x - std::numbers::pi : x + std::numbers::pi; }

void zyz(const Mat3& M, Zyz& z) {
  const double cb = std::clamp(M(2, 2), -1.0, 1.0);
  const double sb = std::sqrt(std::max(0.0, 1.0 - cb * cb));
  const double b = std::atan2(sb, cb);
  z.b[0] = b;
  z.b[1] = -b;
  if (sb > 1e-10) {
    z.a[0] = std::atan2(M(1, 2), M(0, 2));
    z.c[0] = std::atan2(M(2, 1), -M(2, 0));
    z.a[1] = turned(z.a[0]);
    z.c[1] = turned(z.c[0]);
  } else {  // b = 0 or π: only a ± c is defined; put it all on c
    z.a[0] = z.a[1] = 0.0;
    z.c[0] = z.c[1] = std::atan2(M(1, 0), M(0, 0)) * (cb > 0 ? 1.0 : -1.0);
  }
}

// The parts of the solution that do not depend on ψ, for one elbow sign.
struct ElbowBranch {
  bool exists = false;
  double theta4 = 0.0;
  Mat3 As, Bs, Cs;  // R03(ψ) = As sin ψ + Bs cos ψ + Cs
  Mat3 Aw, Bw, Cw;  // R47(ψ) = Aw sin ψ + Bw cos ψ + Cw
};

struct Prepared {
  bool reachable = false;
  ElbowBranch branch[2];
};

Prepared prepare(const SrsKinematics& kin, const Pose& X_base_tip) {
  Prepared out;
  const Pose X_base_7 = X_base_tip * kin.X_7_tip.inverse();
  const Mat3 R07 = X_base_7.linear();
  const Vec3 W = X_base_7.translation() - kin.d_w7 * R07.col(2);
  const Vec3 SW = W - Vec3(0, 0, kin.d_bs);
  const double L = SW.norm();
  if (L < 1e-9) return out;
  const double c4 = (L * L - kin.d_se * kin.d_se - kin.d_ew * kin.d_ew) / (2 * kin.d_se * kin.d_ew);
  if (c4 > 1.0 + 1e-12 || c4 < -1.0 - 1e-12) return out;
  out.reachable = true;
  const Vec3 u = SW / L;
  const Mat3 K = skew(u);
  const Mat3 K2 = K * K;
  const double horiz = std::hypot(SW.x(), SW.y());
  const double theta1_ref = horiz > 1e-9 ? std::atan2(SW.y(), SW.x()) : 0.0;
  const double phi_sw = std::atan2(horiz, SW.z());
  for (int s = 0; s < 2; ++s) {
    ElbowBranch& b = out.branch[s];
    b.exists = true;
    b.theta4 = (s == 0 ? 1.0 : -1.0) * std::acos(std::clamp(c4, -1.0, 1.0));
    const double vx = kin.d_ew * std::sin(b.theta4);
    const double vz = kin.d_se + kin.d_ew * std::cos(b.theta4);
    const double theta2_ref = phi_sw - std::atan2(vx, vz);
    const Mat3 R03_ref = rot_z(theta1_ref) * rot_y(theta2_ref);
    b.As = K * R03_ref;
    b.Bs = -K2 * R03_ref;
    b.Cs = (Mat3::Identity() + K2) * R03_ref;
    const Mat3 R34t = rot_y(b.theta4).transpose();
    b.Aw = R34t * b.As.transpose() * R07;
    b.Bw = R34t * b.Bs.transpose() * R07;
    b.Cw = R34t * b.Cs.transpose() * R07;
  }
  return out;
}

int solve_at(const SrsKinematics& kin, const Prepared& prep, double psi,
             std::array<std::array<double, 7>, 8>& out, std::array<bool, 8>& valid, double margin) {
  valid.fill(false);
  if (!prep.reachable) return 0;
  const double s = std::sin(psi), c = std::cos(psi);
  int count = 0;
  for (int e = 0; e < 2; ++e) {
    const ElbowBranch& b = prep.branch[e];
    const Mat3 R03 = b.As * s + b.Bs * c + b.Cs;
    const Mat3 R47 = b.Aw * s + b.Bw * c + b.Cw;
    Zyz sh{}, wr{};
    zyz(R03, sh);
    zyz(R47, wr);
    for (int g2 = 0; g2 < 2; ++g2) {
      for (int g6 = 0; g6 < 2; ++g6) {
        const int i = e * 4 + g2 * 2 + g6;
        const std::array<double, 7> theta = {sh.a[g2], sh.b[g2], sh.c[g2], b.theta4, wr.a[g6], wr.b[g6], wr.c[g6]};
        bool ok = true;
        for (int k = 0; k < 7; ++k) {
          out[i][k] = kin.sign[k] * theta[k];
          if (out[i][k] < kin.lower[k] + margin || out[i][k] > kin.upper[k] - margin) ok = false;
        }
        valid[i] = ok;
        count += ok ? 1 : 0;
      }
    }
  }
  return count;
}

}  // namespace

SrsKinematics make_srs_kinematics(const Model& model) {
  if (model.nq() != 7) {
    throw Error("robot '" + model.name + "': the S-R-S solver needs 7 joints, it has " +
                std::to_string(model.nq()));
  }
  static constexpr int kStdAxis[7] = {2, 1, 2, 1, 2, 1, 2};
  SrsKinematics kin;
  std::array<double, 7> d{};
  for (int k = 0; k < 7; ++k) {
    const Joint& j = model.joints[k];
    const Vec3 a = j.axis;
    const double along = a(kStdAxis[k]);
    if (std::abs(std::abs(along) - 1.0) > 1e-9) {
      throw Error("robot '" + model.name + "': joint '" + j.name + "': axis must be ±" +
                  (kStdAxis[k] == 2 ? "z" : "y") + " for the S-R-S solver");
    }
    kin.sign[k] = along > 0 ? 1.0 : -1.0;
    const Vec3 t = j.X_parent_joint.translation();
    if (!j.X_parent_joint.linear().isIdentity(1e-9) || std::abs(t.x()) > 1e-9 || std::abs(t.y()) > 1e-9) {
      throw Error("robot '" + model.name + "': joint '" + j.name +
                  "': origin must be a pure offset along z for the S-R-S solver");
    }
    d[k] = t.z();
    kin.lower[k] = j.lower;
    kin.upper[k] = j.upper;
  }
  kin.d_bs = d[0] + d[1];
  kin.d_se = d[2] + d[3];
  kin.d_ew = d[4] + d[5];
  kin.d_w7 = d[6];
  if (kin.d_se <= 0 || kin.d_ew <= 0) {
    throw Error("robot '" + model.name + "': upper arm and forearm lengths must be > 0");
  }
  kin.X_7_tip = model.X_last_tip;
  return kin;
}

int srs_ik_at_arm_angle(const SrsKinematics& kin, const Pose& X_base_tip, double psi,
                        std::array<std::array<double, 7>, 8>& out, std::array<bool, 8>& valid,
                        double limit_margin) {
  return solve_at(kin, prepare(kin, X_base_tip), psi, out, valid, limit_margin);
}

bool srs_ik_at_arm_angles(const SrsKinematics& kin, const Pose& X_base_tip, const double* psi, int n,
                          std::array<std::array<double, 7>, 8>* out, std::array<bool, 8>* valid,
                          double limit_margin) {
  const Prepared prep = prepare(kin, X_base_tip);
  for (int i = 0; i < n; ++i) solve_at(kin, prep, psi[i], out[i], valid[i], limit_margin);
  return prep.reachable;
}

double arm_angle(const SrsKinematics& kin, const VecX& q) {
  std::array<double, 7> t{};
  for (int k = 0; k < 7; ++k) t[k] = kin.sign[k] * q(k);
  const Mat3 R02 = rot_z(t[0]) * rot_y(t[1]);
  const Mat3 R03 = R02 * rot_z(t[2]);
  const Vec3 SW = kin.d_se * R03.col(2) + kin.d_ew * (R03 * rot_y(t[3])).col(2);
  const double L = SW.norm();
  if (L < 1e-9) return 0.0;
  const Vec3 u = SW / L;
  // Reference shoulder (joint 3 at zero) for the same elbow angle.
  const double horiz = std::hypot(SW.x(), SW.y());
  const double theta1_ref = horiz > 1e-9 ? std::atan2(SW.y(), SW.x()) : 0.0;
  const double vx = kin.d_ew * std::sin(t[3]);
  const double vz = kin.d_se + kin.d_ew * std::cos(t[3]);
  const double theta2_ref = std::atan2(horiz, SW.z()) - std::atan2(vx, vz);
  const Vec3 e0 = (rot_z(theta1_ref) * rot_y(theta2_ref)).col(2);
  const Vec3 e = R02.col(2);
  const Vec3 e0p = e0 - u.dot(e0) * u;
  const Vec3 ep = e - u.dot(e) * u;
  return std::atan2(u.dot(e0p.cross(ep)), e0p.dot(ep));
}

bool srs_ik(const SrsKinematics& kin, const Pose& X_base_tip, const VecX& seed, VecX& q,
            const SrsIkOptions& options) {
  if (seed.size() != 7) throw Error("srs_ik: seed has " + std::to_string(seed.size()) + " values, needs 7");
  const Prepared prep = prepare(kin, X_base_tip);
  if (!prep.reachable) return false;
  const double psi0 = arm_angle(kin, seed);
  std::array<std::array<double, 7>, 8> sol{};
  std::array<bool, 8> valid{};
  for (const int n : {options.coarse_samples, options.fine_samples}) {
    if (n <= 0) continue;
    const double step = 2 * std::numbers::pi / n;
    for (int i = 0; i <= n; ++i) {
      // ψ0, ψ0 + δ, ψ0 − δ, ψ0 + 2δ, ...
      const double psi = psi0 + ((i % 2 == 1) ? 1.0 : -1.0) * ((i + 1) / 2) * step;
      if (solve_at(kin, prep, psi, sol, valid, options.limit_margin) == 0) continue;
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (int b = 0; b < 8; ++b) {
        if (!valid[b]) continue;
        double dist = 0;
        for (int k = 0; k < 7; ++k) dist += (sol[b][k] - seed(k)) * (sol[b][k] - seed(k));
        if (dist < best_d) {
          best_d = dist;
          best = b;
        }
      }
      if (q.size() != 7) q.resize(7);
      for (int k = 0; k < 7; ++k) q(k) = sol[best][k];
      return true;
    }
  }
  return false;
}

}  // namespace robopack::robot
