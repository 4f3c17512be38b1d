// IK benchmark (issue 5): 10,000 random reachable poses of the iiwa 14 + suction tool (FK of
// uniform random configurations within the joint limits, seed 2026), solved from the zero
// configuration by the analytical S-R-S solver and by damped least squares. Prints each
// solver's solve rate and mean time side by side, then runs the Google Benchmark loops.
#include "robopack/robot/dls_ik.hpp"
#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/srs_ik.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <random>
#include <vector>

namespace {

using namespace robopack::robot;

struct Fixture {
  Model model;
  SrsKinematics kin;
  std::vector<Pose> poses;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.model = attach_tool(load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/iiwa14.urdf"),
                          load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/suction_tool.urdf"), VecX::Zero(2));
    x.kin = make_srs_kinematics(x.model);
    Data d = make_data(x.model);
    std::mt19937_64 rng(2026);
    VecX q(7);
    for (int i = 0; i < 10000; ++i) {
      for (int k = 0; k < 7; ++k) {
        q(k) = std::uniform_real_distribution<double>(x.model.joints[k].lower, x.model.joints[k].upper)(rng);
      }
      x.poses.push_back(forward_kinematics(x.model, d, q));
    }
    return x;
  }();
  return f;
}

bool check(const Model& m, Data& d, const VecX& q, const Pose& X) {
  const auto e = pose_error(forward_kinematics(m, d, q), X);
  return m.within_limits(q) && e.head<3>().norm() < 1e-4 && e.tail<3>().norm() < 1e-3;
}

template <class Solve>
void report(const char* name, Solve&& solve) {
  const Fixture& f = fixture();
  Data d = make_data(f.model);
  VecX q(7);
  int solved = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  std::vector<char> ok(f.poses.size());
  for (std::size_t i = 0; i < f.poses.size(); ++i) ok[i] = solve(f.poses[i], q) ? 1 : 0;
  const std::clock_t c1 = std::clock();
  const auto t1 = std::chrono::steady_clock::now();
  // Verify separately so the timing holds only the solver.
  for (std::size_t i = 0; i < f.poses.size(); ++i) {
    if (ok[i] && solve(f.poses[i], q) && check(f.model, d, q, f.poses[i])) ++solved;
  }
  const double n = static_cast<double>(f.poses.size());
  const double mean_us = std::chrono::duration<double, std::micro>(t1 - t0).count() / n;
  const double cpu_us = 1e6 * static_cast<double>(c1 - c0) / CLOCKS_PER_SEC / n;
  std::printf("%-24s %8.2f %% %10.2f us %10.2f us\n", name, 100.0 * solved / n, mean_us, cpu_us);
}

void BM_SrsIk(benchmark::State& state) {
  const Fixture& f = fixture();
  VecX q(7);
  const VecX seed = VecX::Zero(7);
  std::size_t i = 0, solved = 0, calls = 0;
  for (auto _ : state) {
    solved += srs_ik(f.kin, f.poses[i], seed, q) ? 1 : 0;
    benchmark::DoNotOptimize(q.data());
    i = (i + 1) % f.poses.size();
    ++calls;
  }
  state.counters["solve_rate"] = static_cast<double>(solved) / static_cast<double>(calls);
}
BENCHMARK(BM_SrsIk);

void BM_DlsIk(benchmark::State& state) {
  const Fixture& f = fixture();
  DlsIkWorkspace ws = make_dls_workspace(f.model, 1);
  VecX q(7);
  const VecX seed = VecX::Zero(7);
  std::size_t i = 0, solved = 0, calls = 0;
  for (auto _ : state) {
    solved += dls_ik(f.model, ws, f.poses[i], seed, q) ? 1 : 0;
    benchmark::DoNotOptimize(q.data());
    i = (i + 1) % f.poses.size();
    ++calls;
  }
  state.counters["solve_rate"] = static_cast<double>(solved) / static_cast<double>(calls);
}
BENCHMARK(BM_DlsIk);

}  // namespace

int main(int argc, char** argv) {
  const Fixture& f = fixture();
  std::printf("IK over %zu random reachable poses (iiwa14 + suction tool, seed 2026, solved from q = 0)\n",
              f.poses.size());
  std::printf("%-24s %10s %13s %13s\n", "solver", "solve rate", "mean (wall)", "mean (CPU)");
  const VecX seed = VecX::Zero(7);
  report("analytical S-R-S (psi)", [&](const Pose& X, VecX& q) { return srs_ik(f.kin, X, seed, q); });
  DlsIkWorkspace ws = make_dls_workspace(f.model, 1);
  report("damped least squares", [&](const Pose& X, VecX& q) { return dls_ik(f.model, ws, X, seed, q); });
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
