// Google Benchmark of robopack's planner: one decode-heavy planning run on the paper order
// (library and CLI defaults) and on generated orders of 10 and 25 items, and container loading on BR1 problem 1, on an
// iteration budget (reproducible work).
#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/planner.hpp"

#include <benchmark/benchmark.h>

namespace {

using namespace robopack;

arrange::PlannerOptions budget() {
  arrange::PlannerOptions o;
  o.time_limit_s = 0;  // Iterations only: the same work every run.
  return o;
}

void BM_PlanPaperOrder(benchmark::State& state) {
  const Order order = arrange::paper_order();
  arrange::PlannerOptions o = budget();
  std::uint64_t seed = 0;
  for (auto _ : state) {
    o.seed = ++seed;
    benchmark::DoNotOptimize(arrange::plan_robopack(order, o));
  }
}
BENCHMARK(BM_PlanPaperOrder)->Unit(benchmark::kMillisecond);

// The paper order at the CLI's defaults (robopack plan / pack): 1 mm clearance per side and the
// tipping check at 3 m/s^2 (more generations: the tipping risk keeps improving).
void BM_PlanPaperOrderCliDefaults(benchmark::State& state) {
  const Order order = arrange::paper_order();
  arrange::PlannerOptions o = budget();
  o.clearance = 0.001;
  o.tip_acceleration = 3.0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    o.seed = ++seed;
    benchmark::DoNotOptimize(arrange::plan_robopack(order, o));
  }
}
BENCHMARK(BM_PlanPaperOrderCliDefaults)->Unit(benchmark::kMillisecond);

void BM_PlanGenerated(benchmark::State& state) {
  arrange::GeneratorOptions g;
  g.items = static_cast<int>(state.range(0));
  g.seed = 42;
  const Order order = arrange::generate_order(g);
  arrange::PlannerOptions o = budget();
  for (auto _ : state) benchmark::DoNotOptimize(arrange::plan_robopack(order, o));
}
BENCHMARK(BM_PlanGenerated)->Arg(10)->Arg(25)->Unit(benchmark::kMillisecond);

// Container loading (plan_blocks) on BR1 problem 1, full support, 1000 constructions.
void BM_PlanBlocksBr1(benchmark::State& state) {
  const Order order = arrange::parse_br_text(
      "1\n 1 2502505\n 587 233 220\n 3\n 1 108 0 76 0 30 1 40\n 2 110 0 43 1 25 1 33\n 3 92 1 81 1 55 1 39\n",
      "br1-1").front();
  arrange::PlannerOptions o = budget();
  o.goal = arrange::PlannerGoal::MaxVolume;
  o.min_support = 1.0;
  o.center_cog = false;
  o.population = 10;
  o.max_generations = 100;
  for (auto _ : state) benchmark::DoNotOptimize(arrange::plan_blocks(order, o));
}
BENCHMARK(BM_PlanBlocksBr1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
