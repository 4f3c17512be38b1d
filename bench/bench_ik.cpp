// IK benchmark (issues 5, 27): per arm (iiwa 14, UR10, the KR 16-like spherical-wrist arm of
// data/robots/kr16, each with the suction tool) 10,000
// random reachable poses (FK of uniform random configurations within the joint limits, seed
// 2026), solved from the zero configuration by every solver that fits the arm: the analytical
// S-R-S (iiwa), the closed-form UR (UR10), the general numerical solver (both) and the former
// damped least squares (both). Prints the solve rate and the median and mean time per call,
// then runs the Google Benchmark loops.
#include "robopack/robot/arm_ik.hpp"
#include "robopack/robot/dls_ik.hpp"
#include "robopack/robot/kinematics.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace robopack::robot;

struct Arm {
  std::string name;
  Model model;
  std::vector<Pose> poses;
};

Model tool() { return load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/suction_tool.urdf"); }

Arm make_arm(const std::string& name, const Model& model) {
  Arm a{name, model, {}};
  Data d = make_data(model);
  std::mt19937_64 rng(2026);
  VecX q(model.nq());
  for (int i = 0; i < 10000; ++i) {
    for (int k = 0; k < model.nq(); ++k) {
      q(k) = std::uniform_real_distribution<double>(model.joints[k].lower, model.joints[k].upper)(rng);
    }
    a.poses.push_back(forward_kinematics(model, d, q));
  }
  return a;
}

const std::vector<Arm>& arms() {
  static const std::vector<Arm> a = [] {
    std::vector<Arm> out;
    out.push_back(make_arm("iiwa14", attach_tool(load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/iiwa14.urdf"), tool(),
                                                 VecX::Zero(2))));
    UrdfOptions o;
    o.base_link = "base_link";
    o.tip_link = "tool0";
    o.packages["example-robot-data/robots/ur_description"] = ROBOPACK_SOURCE_DIR "/data/robots/ur10";
    out.push_back(make_arm(
        "ur10", attach_tool(load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/ur10/urdf/ur10_robot.urdf", o), tool(),
                            VecX::Zero(2))));
    out.push_back(make_arm("kr16", attach_tool(load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/kr16/kr16_spherical_wrist.urdf",
                                                         "base_link", "tool0"),
                                               tool(), VecX::Zero(2))));
    return out;
  }();
  return a;
}

bool check(const Model& m, Data& d, const VecX& q, const Pose& X) {
  const auto e = pose_error(forward_kinematics(m, d, q), X);
  return m.within_limits(q) && e.head<3>().norm() < 1e-4 && e.tail<3>().norm() < 1e-3;
}

using Solve = std::function<bool(const Pose&, VecX&)>;

void report(const Arm& arm, const char* solver, const Solve& solve) {
  Data d = make_data(arm.model);
  VecX q(arm.model.nq());
  int solved = 0;
  std::vector<double> us(arm.poses.size());
  for (std::size_t i = 0; i < arm.poses.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = solve(arm.poses[i], q);
    const auto t1 = std::chrono::steady_clock::now();
    us[i] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    if (ok && check(arm.model, d, q, arm.poses[i])) ++solved;
  }
  double mean = 0;
  for (const double u : us) mean += u / static_cast<double>(us.size());
  std::nth_element(us.begin(), us.begin() + static_cast<std::ptrdiff_t>(us.size() / 2), us.end());
  std::printf("%-8s %-24s %8.2f %% %10.2f us %10.2f us\n", arm.name.c_str(), solver,
              100.0 * solved / static_cast<double>(arm.poses.size()), us[us.size() / 2], mean);
}

void BM_Ik(benchmark::State& state, int arm_index, IkSolver solver) {
  const Arm& arm = arms()[static_cast<std::size_t>(arm_index)];
  const ArmIk ik = make_arm_ik(arm.model, solver);
  VecX q(arm.model.nq());
  const VecX seed = VecX::Zero(arm.model.nq());
  std::size_t i = 0, solved = 0, calls = 0;
  for (auto _ : state) {
    solved += ik.solve(arm.poses[i], seed, q) ? 1 : 0;
    benchmark::DoNotOptimize(q.data());
    i = (i + 1) % arm.poses.size();
    ++calls;
  }
  state.counters["solve_rate"] = static_cast<double>(solved) / static_cast<double>(calls);
}
BENCHMARK_CAPTURE(BM_Ik, iiwa14_srs, 0, IkSolver::Srs);
BENCHMARK_CAPTURE(BM_Ik, iiwa14_numeric, 0, IkSolver::Numeric);
BENCHMARK_CAPTURE(BM_Ik, ur10_ur, 1, IkSolver::Ur);
BENCHMARK_CAPTURE(BM_Ik, ur10_numeric, 1, IkSolver::Numeric);
BENCHMARK_CAPTURE(BM_Ik, kr16_numeric, 2, IkSolver::Numeric);

}  // namespace

int main(int argc, char** argv) {
  std::printf("IK over 10,000 random reachable poses per arm (+ suction tool, seed 2026, solved from q = 0)\n");
  std::printf("%-8s %-24s %10s %13s %13s\n", "arm", "solver", "solve rate", "median", "mean");
  for (const Arm& arm : arms()) {
    const VecX seed = VecX::Zero(arm.model.nq());
    for (const IkSolver s : {IkSolver::Srs, IkSolver::Ur, IkSolver::Numeric}) {
      ArmIk ik;
      try {
        ik = make_arm_ik(arm.model, s);
      } catch (const std::exception&) {
        continue;  // the structure does not fit this solver
      }
      report(arm, std::string(to_string(s)).c_str(), [&](const Pose& X, VecX& q) { return ik.solve(X, seed, q); });
    }
    DlsIkWorkspace ws = make_dls_workspace(arm.model, 1);
    report(arm, "damped least squares", [&](const Pose& X, VecX& q) { return dls_ik(arm.model, ws, X, seed, q); });
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
