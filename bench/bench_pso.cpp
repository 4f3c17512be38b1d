// Benchmarks of the PSO baseline: one evaluation of the paper's objective for the 11-item
// paper order (the hot loop), and whole small PSO runs. Run by hand:
//   build/bench/bench_pso
#include "robopack/arrange/pso.hpp"
#include "robopack/io/order_json.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

namespace {

using namespace robopack;

const Order& paper_order() {
  static const Order order = io::read_order_file(ROBOPACK_SOURCE_DIR "/examples/paper/order.json");
  return order;
}

/// 64 random arrangements inside the container (random orientations).
struct Arrangements {
  std::vector<std::vector<Vec3>> centres;
  std::vector<std::vector<Orientation>> orient;
};

Arrangements random_arrangements(const Order& o) {
  Arrangements a;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 64; ++k) {
    std::vector<Vec3> c;
    std::vector<Orientation> r;
    for (const Item& it : o.items) {
      Orientation best = Orientation::WDH;
      for (int t = 0; t < 12; ++t) {  // a random orientation that fits
        best = kAllOrientations[static_cast<int>(u(rng) * 6) % 6];
        if ((oriented_size(it.size, best).array() <= o.container.size.array()).all()) break;
      }
      const Vec3 s = oriented_size(it.size, best);
      Vec3 p;
      for (int d = 0; d < 3; ++d) p[d] = 0.5 * s[d] + u(rng) * std::max(0.0, o.container.size[d] - s[d]);
      c.push_back(p);
      r.push_back(best);
    }
    a.centres.push_back(c);
    a.orient.push_back(r);
  }
  return a;
}

void objective(benchmark::State& state, bool compared) {
  const Order& o = paper_order();
  const arrange::PaperObjective obj(o, arrange::MetricsOptions{}, !compared);
  auto ws = obj.make_workspace();
  const Arrangements a = random_arrangements(o);
  std::size_t k = 0;
  for (auto _ : state) {
    const arrange::PaperTerms t = obj.evaluate(a.centres[k], a.orient[k], ws, false);
    benchmark::DoNotOptimize(t.f);
    k = (k + 1) % a.centres.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_PaperObjective_Full(benchmark::State& state) { objective(state, false); }
void BM_PaperObjective_Compared(benchmark::State& state) { objective(state, true); }
BENCHMARK(BM_PaperObjective_Full);
BENCHMARK(BM_PaperObjective_Compared);

// The slow path for comparison: arrange::paper_terms() on a Plan (allocates).
void BM_PaperTerms_Metrics(benchmark::State& state) {
  const Order& o = paper_order();
  const Arrangements a = random_arrangements(o);
  std::vector<Plan> plans(a.centres.size());
  for (std::size_t k = 0; k < plans.size(); ++k)
    for (std::size_t i = 0; i < o.items.size(); ++i)
      plans[k].placements.push_back(Placement{true, a.centres[k][i], a.orient[k][i], ""});
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(arrange::paper_terms(o, plans[k]).f);
    k = (k + 1) % plans.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PaperTerms_Metrics);

// A whole run: particles x iterations given as arguments.
void BM_PlanPso(benchmark::State& state) {
  arrange::PsoOptions p;
  p.particles = static_cast<int>(state.range(0));
  p.iterations = static_cast<int>(state.range(1));
  p.compared = state.range(2) != 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    p.seed = seed++;
    const Plan plan = arrange::plan_pso(paper_order(), p);
    benchmark::DoNotOptimize(plan.summary.evaluations);
  }
  state.SetItemsProcessed(state.iterations() * p.particles * (p.iterations + 1));
}
BENCHMARK(BM_PlanPso)->Args({20, 100, 0})->Args({20, 100, 1})->Args({100, 2000, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
