// The particle swarm's own cost per evaluation (reinit/pso.h): a cost as
// cheap as a sphere, so that the time per evaluation is PSO's bookkeeping
// (random draws, the constriction update, walls, best updates, the parallel
// loops), the figure to set against a body likelihood's evaluation.
// Threads from OMP_NUM_THREADS. Counter per_eval: wall time per evaluation.
#include <benchmark/benchmark.h>

#include "conetrack/reinit/pso.h"

namespace conetrack::reinit {
namespace {

double Sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }

PsoOptions Options(int swarm, bool ring) {
  PsoOptions o;
  o.swarm_size = swarm;
  o.generations = 100;
  o.stagnation_generations = 0;  // a fixed budget: swarm * 100 evaluations
  if (ring) o.neighbourhood = PsoNeighbourhood::kRing;
  return o;
}

void Report(benchmark::State& state, int64_t evaluations) {
  state.SetItemsProcessed(evaluations);
  // Seconds per evaluation, shown with an SI prefix ("250n" = 250 ns).
  state.counters["per_eval"] = benchmark::Counter(
      static_cast<double>(evaluations), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Args: dimension, swarm size, ring (0/1).
void BM_PsoSphere(benchmark::State& state) {
  const int d = static_cast<int>(state.range(0));
  const Bounds box{Eigen::VectorXd::Constant(d, -5.0), Eigen::VectorXd::Constant(d, 5.0)};
  const PsoOptions o = Options(static_cast<int>(state.range(1)), state.range(2) != 0);
  int64_t evaluations = 0;
  for (auto _ : state) {
    const PsoResult r = MinimizePso(Sphere, box, o, Rng(1));
    benchmark::DoNotOptimize(r.best_cost);
    evaluations += r.evaluations;
  }
  Report(state, evaluations);
}
BENCHMARK(BM_PsoSphere)
    ->ArgNames({"d", "swarm", "ring"})
    ->Args({10, 50, 0})
    ->Args({10, 50, 1})
    ->Args({30, 50, 0})
    ->Args({10, 200, 0})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The same through the batch form, its costs in one serial loop.
void BM_PsoSphereBatch(benchmark::State& state) {
  const int d = static_cast<int>(state.range(0));
  const Bounds box{Eigen::VectorXd::Constant(d, -5.0), Eigen::VectorXd::Constant(d, 5.0)};
  const PsoOptions o = Options(static_cast<int>(state.range(1)), false);
  const BatchCostFn batch = [](const Eigen::MatrixXd& x, Eigen::VectorXd& costs) {
    costs = x.colwise().squaredNorm().transpose();
  };
  int64_t evaluations = 0;
  for (auto _ : state) {
    const PsoResult r = MinimizePsoBatch(batch, box, o, Rng(1));
    benchmark::DoNotOptimize(r.best_cost);
    evaluations += r.evaluations;
  }
  Report(state, evaluations);
}
BENCHMARK(BM_PsoSphereBatch)
    ->ArgNames({"d", "swarm"})
    ->Args({10, 50})
    ->Args({30, 50})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace conetrack::reinit
