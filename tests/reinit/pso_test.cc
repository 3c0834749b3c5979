// MinimizePso (reinit/pso.h): convergence on the standard test functions
// within stated budgets, optima on the bounds reached exactly, the same bits
// for any thread count, both neighbourhoods, the stagnation stop, seed
// positions, NaN costs, and the options' checks.
#include "conetrack/reinit/pso.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "conetrack/core/error.h"

namespace conetrack::reinit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }

// Minimum 0 at (1, ..., 1); for d >= 4 also a local minimum near
// (-1, 1, ..., 1) with f ~ 3.99.
double Rosenbrock(const Eigen::VectorXd& x) {
  double f = 0.0;
  for (int i = 0; i + 1 < x.size(); ++i) {
    const double a = x(i + 1) - x(i) * x(i), b = 1.0 - x(i);
    f += 100.0 * a * a + b * b;
  }
  return f;
}

// Minimum 0 at 0; a local minimum at every integer point, the nearest ones
// (one coordinate +-1) at f ~ 0.995.
double Rastrigin(const Eigen::VectorXd& x) {
  double f = 10.0 * x.size();
  for (int i = 0; i < x.size(); ++i)
    f += x(i) * x(i) - 10.0 * std::cos(2 * std::numbers::pi * x(i));
  return f;
}

Bounds Box(int d, double lo, double hi) {
  return {Eigen::VectorXd::Constant(d, lo), Eigen::VectorXd::Constant(d, hi)};
}

PsoOptions Budget(int swarm, int generations) {
  PsoOptions o;
  o.swarm_size = swarm;
  o.generations = generations;
  o.stagnation_generations = 0;
  return o;
}

PsoOptions Ring(PsoOptions o, int k) {
  o.neighbourhood = PsoNeighbourhood::kRing;
  o.ring_radius = k;
  return o;
}

void ExpectSameBits(const PsoResult& a, const PsoResult& b) {
  EXPECT_EQ(a.best_cost, b.best_cost);
  ASSERT_EQ(a.best_position.size(), b.best_position.size());
  for (int j = 0; j < a.best_position.size(); ++j)
    EXPECT_EQ(a.best_position(j), b.best_position(j)) << j;
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.generations, b.generations);
  EXPECT_EQ(a.stopped_on_stagnation, b.stopped_on_stagnation);
  EXPECT_EQ(a.best_cost_history, b.best_cost_history);
}

TEST(PsoOptions, ChiOfClercKennedy) {
  // phi = 4.1: chi = 2 / (2.1 + sqrt(0.41)) = 0.72984 (Clerc & Kennedy 2002).
  const PsoOptions o;
  EXPECT_DOUBLE_EQ(o.Phi(), 4.1);
  EXPECT_NEAR(o.Chi(), 2.0 / (2.1 + std::sqrt(0.41)), 1e-15);
  EXPECT_NEAR(o.Chi(), 0.7298, 1e-4);
}

std::string CheckMessage(const PsoOptions& o) {
  try {
    o.Check();
  } catch (const InputError& e) {
    return e.message();
  }
  return "";
}

TEST(PsoOptions, CheckNamesTheField) {
  EXPECT_EQ(CheckMessage(PsoOptions{}), "");
  PsoOptions o;
  o.swarm_size = 0;
  EXPECT_NE(CheckMessage(o).find("swarm_size must be"), std::string::npos) << CheckMessage(o);
  o = {};
  o.generations = 0;
  EXPECT_NE(CheckMessage(o).find("generations must be"), std::string::npos) << CheckMessage(o);
  o = {};
  o.c1 = -1;
  EXPECT_NE(CheckMessage(o).find("c1 must be"), std::string::npos) << CheckMessage(o);
  o = {};
  o.c1 = o.c2 = 2.0;  // phi = 4: chi = 1, no constriction
  EXPECT_NE(CheckMessage(o).find("c1 + c2 must be finite and > 4"), std::string::npos)
      << CheckMessage(o);
  o = {};
  o.ring_radius = 0;
  EXPECT_NE(CheckMessage(o).find("ring_radius must be"), std::string::npos) << CheckMessage(o);
  o = {};
  o.velocity_clamp = 0;
  EXPECT_NE(CheckMessage(o).find("velocity_clamp must be"), std::string::npos) << CheckMessage(o);
  o = {};
  o.stagnation_tolerance = -1;
  EXPECT_NE(CheckMessage(o).find("stagnation.tolerance must be"), std::string::npos)
      << CheckMessage(o);
  o = {};
  o.stagnation_generations = -1;
  EXPECT_NE(CheckMessage(o).find("stagnation.generations must be"), std::string::npos)
      << CheckMessage(o);
}

TEST(Pso, RejectsBadBoundsAndSeeds) {
  const PsoOptions o = Budget(4, 2);
  Bounds crossed = Box(2, 0, 1);
  crossed.lower(1) = 2;
  EXPECT_THROW(MinimizePso(Sphere, crossed, o, Rng(1)), InternalError);
  EXPECT_THROW(MinimizePso(Sphere, Bounds{Eigen::VectorXd(2), Eigen::VectorXd(3)}, o, Rng(1)),
               InternalError);
  EXPECT_THROW(MinimizePso(Sphere, Box(2, 0, 1), o, Rng(1), {Eigen::VectorXd::Zero(3)}),
               InternalError);
  EXPECT_THROW(MinimizePso(Sphere, Box(2, 0, 1), o, Rng(1),
                           std::vector<Eigen::VectorXd>(5, Eigen::VectorXd::Zero(2))),
               InternalError);
  PsoOptions bad = o;
  bad.c2 = 1;
  EXPECT_THROW(MinimizePso(Sphere, Box(2, 0, 1), bad, Rng(1)), InputError);
}

// The 10-D Rosenbrock valley, 100 particles in a ring of radius 2 for 10^4
// generations (10^6 evaluations): 30 of 30 seeds reached f < 1e-3 when this
// was written (the global swarm, faster but greedier, ends in the local
// minimum f ~ 3.99 for about 1 seed in 6 with the same budget).
TEST(Pso, Rosenbrock10dWithinBudget) {
  const PsoResult r =
      MinimizePso(Rosenbrock, Box(10, -5, 10), Ring(Budget(100, 10000), 2), Rng(1, {28}));
  EXPECT_LT(r.best_cost, 1e-3);
  EXPECT_LT((r.best_position - Eigen::VectorXd::Ones(10)).lpNorm<Eigen::Infinity>(), 0.1);
  EXPECT_EQ(r.evaluations, 1000000);
  EXPECT_EQ(r.generations, 10000);
  EXPECT_FALSE(r.stopped_on_stagnation);
}

// The best of `evaluations` points uniform in the box, from stream `rng`.
double RandomSearch(const CostFn& cost, const Bounds& bounds, int64_t evaluations, Rng rng) {
  double best = kInf;
  Eigen::VectorXd x(bounds.Dim());
  for (int64_t k = 0; k < evaluations; ++k) {
    for (int j = 0; j < x.size(); ++j) x(j) = rng.Uniform(bounds.lower(j), bounds.upper(j));
    best = std::min(best, cost(x));
  }
  return best;
}

// 5-D Rastrigin on [-5.12, 5.12]^5, 50 particles in a ring of radius 1 for
// 1000 generations: when written, 29 of 30 seeds ended in the global basin
// and the 30th in a neighbouring minimum (f = 0.995); random search with the
// same 5 10^4 evaluations got no better than f = 4.1 over those 30 seeds.
TEST(Pso, Rastrigin5dBeatsRandomSearch) {
  const Bounds box = Box(5, -5.12, 5.12);
  const PsoResult r = MinimizePso(Rastrigin, box, Ring(Budget(50, 1000), 1), Rng(2, {28}));
  const double random = RandomSearch(Rastrigin, box, r.evaluations, Rng(2, {29}));
  EXPECT_LT(r.best_cost, 1.0);
  EXPECT_LT(r.best_cost, 0.25 * random) << "random search: " << random;
}

TEST(Pso, RingAndGlobalBothConvergeAndDiffer) {
  const Bounds box = Box(10, -3, 5);
  const PsoResult global = MinimizePso(Sphere, box, Budget(30, 300), Rng(3));
  const PsoResult ring = MinimizePso(Sphere, box, Ring(Budget(30, 300), 1), Rng(3));
  EXPECT_LT(global.best_cost, 1e-8);
  EXPECT_LT(ring.best_cost, 1e-4);
  EXPECT_NE(global.best_cost_history, ring.best_cost_history);  // the option is used
  // The global swarm follows the best it knows: faster on a unimodal cost.
  EXPECT_LT(global.best_cost, ring.best_cost);
  // A ring as wide as the swarm is the global neighbourhood.
  ExpectSameBits(MinimizePso(Sphere, box, Ring(Budget(30, 300), 15), Rng(3)), global);
}

// A sphere centred outside the box: the minimum over the box is its nearest
// corner, which the absorbing walls reach exactly.
TEST(Pso, ReachesAnOptimumOnTheBoundsExactly) {
  const Eigen::VectorXd centre = (Eigen::VectorXd(4) << 2.0, -3.0, 0.25, 7.0).finished();
  const Bounds box = Box(4, -1, 1);
  const PsoResult r =
      MinimizePso([&](const Eigen::VectorXd& x) { return (x - centre).squaredNorm(); }, box,
                  Budget(20, 200), Rng(4));
  EXPECT_EQ(r.best_position(0), 1.0);
  EXPECT_EQ(r.best_position(1), -1.0);
  EXPECT_NEAR(r.best_position(2), 0.25, 1e-6);
  EXPECT_EQ(r.best_position(3), 1.0);
  // A linear cost: the lower corner, exactly.
  const PsoResult linear =
      MinimizePso([](const Eigen::VectorXd& x) { return x.sum(); }, box, Budget(20, 100), Rng(4));
  EXPECT_EQ(linear.best_cost, -4.0);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(linear.best_position(j), -1.0);
}

TEST(Pso, FixedCoordinateStaysFixed) {
  Bounds box = Box(3, -2, 2);
  box.lower(1) = box.upper(1) = 0.5;
  const PsoResult r = MinimizePso(Sphere, box, Budget(10, 50), Rng(5));
  EXPECT_EQ(r.best_position(1), 0.5);
  EXPECT_NEAR(r.best_cost, 0.25, 1e-6);
}

PsoResult WithThreads(int threads, const PsoOptions& options) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  const PsoResult r = MinimizePso(Rastrigin, Box(6, -5.12, 5.12), options, Rng(6, {1, 2}));
  omp_set_num_threads(before);
  return r;
}

TEST(Pso, SameBitsForOneAndTwoThreads) {
  PsoOptions global = Budget(37, 60);  // a swarm the threads do not split evenly
  global.stagnation_generations = 10;
  ExpectSameBits(WithThreads(1, global), WithThreads(2, global));
  ExpectSameBits(WithThreads(1, Ring(global, 2)), WithThreads(2, Ring(global, 2)));
}

TEST(Pso, BatchCostGivesTheSameBits) {
  const Bounds box = Box(6, -5.12, 5.12);
  const PsoOptions o = Ring(Budget(20, 40), 1);
  int calls = 0;
  const BatchCostFn batch = [&](const Eigen::MatrixXd& positions, Eigen::VectorXd& costs) {
    ++calls;
    ASSERT_EQ(positions.cols(), 20);
    ASSERT_EQ(costs.size(), 20);
    for (int i = 0; i < positions.cols(); ++i) costs(i) = Rastrigin(positions.col(i));
  };
  ExpectSameBits(MinimizePsoBatch(batch, box, o, Rng(7)), MinimizePso(Rastrigin, box, o, Rng(7)));
  EXPECT_EQ(calls, 40);  // one call per generation
}

TEST(Pso, SameRngSameResultOtherSeedOtherResult) {
  const Bounds box = Box(3, -5.12, 5.12);
  const PsoOptions o = Budget(10, 20);
  const Rng rng(8, {3});
  ExpectSameBits(MinimizePso(Rastrigin, box, o, rng), MinimizePso(Rastrigin, box, o, rng));
  EXPECT_NE(MinimizePso(Rastrigin, box, o, rng).best_cost_history,
            MinimizePso(Rastrigin, box, o, Rng(9, {3})).best_cost_history);
}

TEST(Pso, StagnationStopsOnAFlatCost) {
  PsoOptions o = Budget(12, 1000);
  o.stagnation_generations = 7;
  const PsoResult r =
      MinimizePso([](const Eigen::VectorXd&) { return 1.0; }, Box(3, 0, 1), o, Rng(10));
  EXPECT_TRUE(r.stopped_on_stagnation);
  EXPECT_EQ(r.generations, 8);  // generation 0 sets the reference, 7 without improvement
  EXPECT_EQ(r.evaluations, 8 * 12);
  EXPECT_EQ(r.best_cost_history, std::vector<double>(8, 1.0));
  // Off: every generation runs.
  o.stagnation_generations = 0;
  o.generations = 30;
  const PsoResult all =
      MinimizePso([](const Eigen::VectorXd&) { return 1.0; }, Box(3, 0, 1), o, Rng(10));
  EXPECT_FALSE(all.stopped_on_stagnation);
  EXPECT_EQ(all.generations, 30);
}

// With tolerance 0 an improvement is any decrease: the swarm stops at the
// first run of `stagnation_generations` generations that leave the best cost
// as it was, and not before (the best of a swarm may pause for a few
// generations on a sphere too).
TEST(Pso, StagnationStopsAtTheFirstRunWithoutImprovement) {
  for (const int patience : {3, 6, 12}) {
    SCOPED_TRACE(patience);
    PsoOptions o = Budget(10, 400);
    o.stagnation_generations = patience;
    o.stagnation_tolerance = 0.0;
    const PsoResult r = MinimizePso(Rastrigin, Box(4, -5.12, 5.12), o, Rng(11));
    const std::vector<double>& h = r.best_cost_history;
    ASSERT_EQ(static_cast<int>(h.size()), r.generations);
    int run = 0, first_stop = -1;  // generations in a row without a decrease
    for (int t = 1; t < r.generations && first_stop < 0; ++t) {
      EXPECT_LE(h[t], h[t - 1]);
      run = h[t] < h[t - 1] ? 0 : run + 1;
      if (run == patience) first_stop = t + 1;
    }
    ASSERT_TRUE(r.stopped_on_stagnation);
    EXPECT_EQ(r.generations, first_stop);
    EXPECT_EQ(h.back(), r.best_cost);
  }
}

TEST(Pso, SeedPositionsAreEvaluatedFirst) {
  const Eigen::VectorXd optimum = (Eigen::VectorXd(3) << 0.3, -0.7, 0.1).finished();
  const CostFn cost = [&](const Eigen::VectorXd& x) { return (x - optimum).squaredNorm(); };
  const std::vector<Eigen::VectorXd> seeds = {Eigen::VectorXd::Constant(3, 0.9), optimum};
  const PsoResult r = MinimizePso(cost, Box(3, -1, 1), Budget(10, 5), Rng(12), seeds);
  EXPECT_EQ(r.best_cost_history[0], 0.0);
  EXPECT_EQ(r.best_position, optimum);
  // Every particle's own best is returned, each no worse than its start, the
  // swarm's best among them.
  ASSERT_EQ(r.personal_bests.cols(), 10);
  ASSERT_EQ(r.personal_best_costs.size(), 10);
  EXPECT_EQ(r.personal_best_costs.minCoeff(), r.best_cost);
  EXPECT_LE(r.personal_best_costs(0), cost(seeds[0]));
  for (int i = 0; i < 10; ++i)
    EXPECT_EQ(r.personal_best_costs(i), cost(r.personal_bests.col(i))) << i;
  // A seed outside the box is clamped into it: here onto the optimum, a corner.
  const Eigen::VectorXd corner = Eigen::VectorXd::Ones(3);
  const CostFn to_corner = [&](const Eigen::VectorXd& x) { return (x - corner).squaredNorm(); };
  const PsoResult clamped = MinimizePso(to_corner, Box(3, -1, 1), Budget(10, 1), Rng(12),
                                        {Eigen::VectorXd::Constant(3, 5.0)});
  EXPECT_EQ(clamped.best_cost, 0.0);
  EXPECT_EQ(clamped.best_position, corner);
}

TEST(Pso, NanCostIsInfinite) {
  // NaN for x_0 > 0: the minimum over the rest, on the wall x_0 = 0.
  const CostFn cost = [](const Eigen::VectorXd& x) {
    return x(0) > 0 ? std::numeric_limits<double>::quiet_NaN() : (x.array() - 0.5).square().sum();
  };
  const PsoResult r = MinimizePso(cost, Box(2, -1, 1), Budget(20, 200), Rng(13));
  EXPECT_LE(r.best_position(0), 0.0);
  EXPECT_NEAR(r.best_cost, 0.25, 1e-6);
  // Nothing but NaN: no best, a position in the box all the same.
  const PsoResult none = MinimizePso([](const Eigen::VectorXd&) { return std::nan(""); },
                                     Box(2, -1, 1), Budget(5, 3), Rng(13));
  EXPECT_EQ(none.best_cost, kInf);
  ASSERT_EQ(none.best_position.size(), 2);
  EXPECT_TRUE((none.best_position.array().abs() <= 1.0).all());
  EXPECT_EQ(none.evaluations, 15);
}

}  // namespace
}  // namespace conetrack::reinit
