// Benchmarks of the evaluation (arrange::evaluate, arrange::paper_terms, rules::find_violations)
// on random arrangements of n items, n = 11 (the paper order) up to 100. Run by hand:
//   build/bench/bench_metrics
#include "robopack/arrange/metrics.hpp"
#include "robopack/io/order_json.hpp"

#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

namespace {

using namespace robopack;

struct Case {
  Order order;
  std::vector<Plan> plans;  // 16 random arrangements, some items stacked on others.
};

/// `n` items: the paper order's 11 items repeated, in random arrangements that stack about
/// half of them on earlier ones (so supports and stacks are exercised), the paper's rules.
Case make_case(int n) {
  static const Order paper = io::read_order_file(ROBOPACK_SOURCE_DIR "/examples/paper/order.json");
  Case c;
  c.order.container = paper.container;
  c.order.rules = paper.rules;
  for (int i = 0; i < n; ++i) {
    Item it = paper.items[static_cast<std::size_t>(i) % paper.items.size()];
    it.id += '#';
    it.id += std::to_string(i);
    c.order.items.push_back(it);
  }
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec3 box = c.order.container.size;
  for (int k = 0; k < 16; ++k) {
    Plan plan;
    for (int i = 0; i < n; ++i) {
      Placement p;
      p.packed = true;
      p.orientation = kAllOrientations[rng() % 6];
      const Vec3 s = oriented_size(c.order.items[i].size, p.orientation);
      p.position = Vec3(u(rng) * box.x(), u(rng) * box.y(), 0.5 * s.z());
      if (i > 0 && u(rng) < 0.5) {
        const Aabb below =
            Aabb::from_centre(plan.placements[rng() % i].position,
                              oriented_size(c.order.items[0].size, Orientation::WDH));
        p.position.z() = below.max.z() + 0.5 * s.z();
      }
      plan.placements.push_back(p);
    }
    c.plans.push_back(plan);
  }
  return c;
}

void BM_Evaluate(benchmark::State& state) {
  const Case c = make_case(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(arrange::evaluate(c.order, c.plans[k++ % 16]));
  state.SetItemsProcessed(state.iterations());
}

void BM_PaperTerms(benchmark::State& state) {
  const Case c = make_case(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(arrange::paper_terms(c.order, c.plans[k++ % 16]));
  state.SetItemsProcessed(state.iterations());
}

void BM_FindViolations(benchmark::State& state) {
  const Case c = make_case(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(rules::find_violations(c.order, c.plans[k++ % 16]));
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_Evaluate)->Arg(11)->Arg(30)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PaperTerms)->Arg(11)->Arg(30)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FindViolations)->Arg(11)->Arg(30)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
