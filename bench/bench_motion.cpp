// Motion-planning benchmark (issue 5): the paper order (robopack arrangement, default cell and
// options, cached reachability map) planned with motion seeds 1..R (R = 5, or the first
// argument; a cell file as the second, e.g. data/cells/ur10.json). Prints per-item CPU time (this thread's CPU clock, so the figures do not depend on
// the machine's load): median, 90th percentile and max over all items of all runs; the whole
// order's CPU time per run (median, max); collision checks per item; items with valid motions
// and the dense re-validation; transfers by method; per item of the first run its transfer
// method, the peak acceleration of the held item and the peak cup load. Then the Google Benchmark loop of one whole-order run.
#include "bench_common.hpp"
#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/grasp_filter.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/motion/reachability.hpp"
#include "robopack/motion/suction.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace {

using namespace robopack;
using bench::quantile;
using bench::thread_cpu_s;

// The second argument, if given; else the bundled default cell (set in main: io::data_dir()
// must not run during static initialisation, where its own statics may not exist yet).
std::filesystem::path g_cell;

const motion::RobotCell& cell() {
  static const motion::RobotCell c = motion::load_robot_cell(io::read_cell_file(g_cell));
  return c;
}

// The paper order as plan and pack give it to the planner: each item's orientations
// restricted to those whose top face holds the tool's cup (arrange::filter_for_cup).
const Order& order() {
  static const Order o = [] {
    arrange::CupOptions cup;
    cup.diameter = motion::tool_cup_diameter(cell().model);
    return arrange::filter_for_cup(arrange::paper_order(), cup).order;
  }();
  return o;
}

const Plan& plan() {
  static const Plan p = [] {
    arrange::PlannerOptions po;
    po.time_limit_s = 0;
    po.max_generations = 8;
    return arrange::plan_robopack(order(), po);
  }();
  return p;
}

const motion::ReachabilityMap& map() {
  static const motion::ReachabilityMap m = motion::ReachabilityMap::load_or_compute(
      cell(), motion::default_reachability_grid(cell().cell, order().container.size),
      std::filesystem::temp_directory_path() / ("robopack-bench-motion-reach-" + g_cell.stem().string() + ".bin"));
  return m;
}

void report(int runs) {
  std::vector<double> item_ms, order_s, checks;
  int ok = 0, attempted = 0;
  std::string problems;
  std::map<std::string, int> methods;
  double worst_load = 0;
  for (int run = 1; run <= runs; ++run) {
    motion::MotionOptions o;
    o.seed = static_cast<std::uint64_t>(run);
    double last = thread_cpu_s();
    const double t0 = last;
    const motion::MotionResult r = motion::plan_motions(cell(), order(), plan(), o, &map(), [&](const motion::ItemMotion&) {
      const double now = thread_cpu_s();
      item_ms.push_back(1000 * (now - last));
      last = now;
    });
    order_s.push_back(thread_cpu_s() - t0);
    checks.push_back(static_cast<double>(r.collision_checks) / std::max(1, r.attempted));
    ok += r.succeeded;
    attempted += r.attempted;
    for (const auto& m : r.items) {
      if (m.status == motion::MotionStatus::Success) ++methods[m.transfer_method];
      double peak_a = 0, load = 0;
      for (const auto& seg : m.segments) {
        if (!seg.with_item) continue;
        peak_a = std::max(peak_a, seg.peak_item_acceleration);
        load = std::max(load, seg.peak_suction_load);
      }
      worst_load = std::max(worst_load, load);
      if (run == 1 && m.status == motion::MotionStatus::Success) {
        std::printf("  seed 1: %-22s transfer %-16s peak item acceleration %5.2f m/s^2, peak cup load %.2f of F_hold/k\n",
                    m.item_id.c_str(), m.transfer_method.c_str(), peak_a, load);
      }
      if (run == 1 && m.status == motion::MotionStatus::Success && m.transfer_method != "upright") {
        std::printf("    (upright transfer not taken: %s)\n", m.upright_failure.c_str());
      }
      if (m.status != motion::MotionStatus::Success) {
        std::printf("  seed %d: %s: %s: %s\n", run, m.item_id.c_str(), std::string(motion::to_string(m.status)).c_str(),
                    m.message.c_str());
      }
    }
    const std::string p = motion::validate_motions(cell(), order(), plan(), r, o);
    if (!p.empty()) problems += "seed " + std::to_string(run) + ": " + p + "; ";
  }
  std::printf("paper order motion, %d runs (motion seeds 1..%d): %d of %d items with valid motions\n", runs, runs, ok,
              attempted);
  std::printf("  per item CPU: median %.1f ms, p90 %.1f ms, max %.1f ms; collision checks per item: median %.0f\n",
              quantile(item_ms, 0.5), quantile(item_ms, 0.9), quantile(item_ms, 1.0), quantile(checks, 0.5));
  std::printf("  whole order CPU: median %.3f s, max %.3f s\n", quantile(order_s, 0.5), quantile(order_s, 1.0));
  std::printf("  transfers:");
  for (const auto& [name, count] : methods) std::printf(" %s %d", name.c_str(), count);
  std::printf("; largest held-segment cup load %.2f of F_hold/k\n", worst_load);
  std::printf("  dense re-validation: %s\n", problems.empty() ? "all valid" : problems.c_str());
}

void BM_PaperOrderMotion(benchmark::State& state) {
  motion::MotionOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(motion::plan_motions(cell(), order(), plan(), o, &map()));
}
BENCHMARK(BM_PaperOrderMotion)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  if (argc > 1 && argv[1][0] != '-') {
    runs = std::max(1, std::atoi(argv[1]));
    argv[1] = argv[0];
    --argc;
    ++argv;
  }
  if (argc > 1 && argv[1][0] != '-') {  // a cell file (default: the bundled default cell)
    g_cell = argv[1];
    argv[1] = argv[0];
    --argc;
    ++argv;
  }
  if (g_cell.empty()) g_cell = io::default_cell_path();
  std::printf("cell: %s\n", g_cell.string().c_str());
  map();
  report(runs);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
