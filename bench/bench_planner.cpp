// Google Benchmark of robopack's planner: one decode-heavy planning run on the paper order
// and on generated orders of 10 and 25 items, on an iteration budget (reproducible work).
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

void BM_PlanGenerated(benchmark::State& state) {
  arrange::GeneratorOptions g;
  g.items = static_cast<int>(state.range(0));
  g.seed = 42;
  const Order order = arrange::generate_order(g);
  arrange::PlannerOptions o = budget();
  for (auto _ : state) benchmark::DoNotOptimize(arrange::plan_robopack(order, o));
}
BENCHMARK(BM_PlanGenerated)->Arg(10)->Arg(25)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
