// Reachability-map and motion-planning benchmark (issue 5). Prints: the time to build the
// default map for the paper's box and its size, O(1) query time, then the per-item motion
// planning times over the paper order (robopack arrangement, default cell and options,
// seed 1): median and total, items with valid motions. Then the Google Benchmark loops.
#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/motion/reachability.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

namespace {

using namespace robopack;

const motion::RobotCell& cell() {
  static const motion::RobotCell c = motion::load_robot_cell(io::read_cell_file(io::default_cell_path()));
  return c;
}

const motion::ReachabilityMap& map() {
  static const motion::ReachabilityMap m = [] {
    const Order order = arrange::paper_order();
    const auto grid = motion::default_reachability_grid(cell().cell, order.container.size);
    const auto t0 = std::chrono::steady_clock::now();
    motion::ReachabilityMap r = motion::ReachabilityMap::compute(cell(), grid);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto path = std::filesystem::temp_directory_path() / "robopack-bench-reach.bin";
    r.save(path);
    const auto t1 = std::chrono::steady_clock::now();
    bool cached = false;
    motion::ReachabilityMap::load_or_compute(cell(), grid, path, &cached);
    const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
    std::printf("reachability map: %.0f x %.0f x %.0f cm grid at %.0f mm, %d cup rotations: built in %.2f s, "
                "%.1f %% of cells reachable, reloaded from cache (%s) in %.2f ms\n",
                100 * (grid.max - grid.min).x(), 100 * (grid.max - grid.min).y(), 100 * (grid.max - grid.min).z(),
                1000 * grid.resolution, grid.theta_steps, s, 100 * r.reachable_fraction(), cached ? "hit" : "miss",
                load_ms);
    return r;
  }();
  return m;
}

void BM_ReachQuery(benchmark::State& state) {
  const auto& m = map();
  std::mt19937_64 rng(1);
  std::vector<motion::Vec3> pts;
  for (int i = 0; i < 4096; ++i) {
    pts.emplace_back(std::uniform_real_distribution<double>(m.grid().min.x(), m.grid().max.x())(rng),
                     std::uniform_real_distribution<double>(m.grid().min.y(), m.grid().max.y())(rng),
                     std::uniform_real_distribution<double>(m.grid().min.z(), m.grid().max.z())(rng));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.query(pts[i]));
    i = (i + 1) & 4095;
  }
}
BENCHMARK(BM_ReachQuery);

void paper_motion_report() {
  const Order order = arrange::paper_order();
  arrange::PlannerOptions po;
  po.time_limit_s = 0;
  po.max_generations = 8;
  const Plan plan = arrange::plan_robopack(order, po);
  const std::clock_t c0 = std::clock();
  std::clock_t last = c0;
  std::vector<double> cpu_ms;  // per item, from the progress callback
  const motion::MotionResult r = motion::plan_motions(cell(), order, plan, {}, &map(), [&](const motion::ItemMotion&) {
    const std::clock_t now = std::clock();
    cpu_ms.push_back(1000.0 * static_cast<double>(now - last) / CLOCKS_PER_SEC);
    last = now;
  });
  std::sort(cpu_ms.begin(), cpu_ms.end());
  const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  for (const auto& m : r.items) {
    if (m.status != motion::MotionStatus::Success) {
      std::printf("  %s: %s: %s\n", m.item_id.c_str(), std::string(motion::to_string(m.status)).c_str(), m.message.c_str());
    }
  }
  std::vector<double> t;
  for (const auto& m : r.items) t.push_back(1000 * m.planning_time_s);
  std::sort(t.begin(), t.end());
  const double median = t.empty() ? 0 : (t.size() % 2 ? t[t.size() / 2] : 0.5 * (t[t.size() / 2 - 1] + t[t.size() / 2]));
  const std::string problems = motion::validate_motions(cell(), order, plan, r);
  if (!cpu_ms.empty()) {
    std::printf("paper order motion, CPU per item: median %.1f ms, max %.1f ms\n", cpu_ms[cpu_ms.size() / 2],
                cpu_ms.back());
  }
  std::printf("paper order motion: %d of %d items with valid motions; per item median %.1f ms, max %.1f ms (wall); "
              "whole order %.3f s wall, %.3f s CPU; %ld collision checks; dense re-validation: %s\n",
              r.succeeded, r.attempted, median, t.empty() ? 0 : t.back(), r.time_s, cpu_s, r.collision_checks,
              problems.empty() ? "all valid" : problems.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  map();
  paper_motion_report();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
