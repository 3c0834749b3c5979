#include "conetrack/reinit/pso.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "conetrack/core/error.h"

namespace conetrack::reinit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The swarm, one column (or entry) per particle.
struct Swarm {
  Eigen::MatrixXd x;          // positions, d x n
  Eigen::MatrixXd v;          // velocities
  Eigen::MatrixXd best_x;     // each particle's best position so far (p_i)
  Eigen::VectorXd cost;       // f(x_i) of this generation
  Eigen::VectorXd best_cost;  // f(p_i)
};

// Particle i's stream in generation t (0: the initial draws).
Rng StreamOf(const Rng& rng, int t, int i) {
  return rng.Derive({static_cast<uint64_t>(t), static_cast<uint64_t>(i)});
}

double CostOrInf(double c) { return std::isnan(c) ? kInf : c; }

// (cost, index) order: the lower cost, on a tie the lower index, so that the
// bests do not depend on the order a neighbourhood is scanned in.
bool Better(const Eigen::VectorXd& cost, int a, int b) {
  return cost(a) < cost(b) || (cost(a) == cost(b) && a < b);
}

// x_ij and v_ij of particle i at generation 0 (see pso.h, "Initial swarm").
void InitializeParticle(const Bounds& bounds, const std::vector<Eigen::VectorXd>& seeds, int i,
                        Rng rng, Swarm& s) {
  const bool seeded = i < static_cast<int>(seeds.size());
  for (int j = 0; j < bounds.Dim(); ++j) {
    const double lo = bounds.lower(j), hi = bounds.upper(j);
    const double x = seeded ? std::clamp(seeds[i](j), lo, hi) : rng.Uniform(lo, hi);
    s.x(j, i) = x;
    s.v(j, i) = 0.5 * (rng.Uniform(lo, hi) - x);
  }
}

// The index of the best personal best in each particle's neighbourhood
// (g_i of pso.h), from the personal bests of the previous generation.
std::vector<int> NeighbourhoodBests(const Eigen::VectorXd& best_cost, const PsoOptions& options) {
  const int n = static_cast<int>(best_cost.size());
  std::vector<int> g(n);
  const bool global = options.neighbourhood == PsoNeighbourhood::kGlobal ||
                      2 * int64_t{options.ring_radius} + 1 >= n;
  if (global) {
    int best = 0;
    for (int i = 1; i < n; ++i)
      if (Better(best_cost, i, best)) best = i;
    std::fill(g.begin(), g.end(), best);
    return g;
  }
  const int k = options.ring_radius;
  for (int i = 0; i < n; ++i) {
    int best = i;
    for (int offset = -k; offset <= k; ++offset) {
      const int m = ((i + offset) % n + n) % n;
      if (Better(best_cost, m, best)) best = m;
    }
    g[i] = best;
  }
  return g;
}

// One constriction-coefficient move of particle i towards p_i and g (Clerc &
// Kennedy 2002: v <- chi (v + c1 r1 (p - x) + c2 r2 (g - x)), x <- x + v),
// then the velocity clamp and the absorbing walls of pso.h.
void MoveParticle(const Bounds& bounds, const PsoOptions& options, double chi,
                  const Eigen::VectorXd& v_max, int i, int g, Rng rng, Swarm& s) {
  for (int j = 0; j < bounds.Dim(); ++j) {
    const double r1 = rng.Uniform(), r2 = rng.Uniform();
    const double x = s.x(j, i);
    double v = chi * (s.v(j, i) + options.c1 * r1 * (s.best_x(j, i) - x) +
                      options.c2 * r2 * (s.best_x(j, g) - x));
    v = std::clamp(v, -v_max(j), v_max(j));
    double moved = x + v;
    if (moved <= bounds.lower(j) || moved >= bounds.upper(j)) {
      moved = std::clamp(moved, bounds.lower(j), bounds.upper(j));
      v = 0.0;  // absorbing wall: stay on the bound until p and g pull back
    }
    s.x(j, i) = moved;
    s.v(j, i) = v;
  }
}

// Generation 0: positions and velocities; p_i = x_i, f(p_i) = +inf until
// evaluated.
Swarm InitialSwarm(const Bounds& bounds, int n, const std::vector<Eigen::VectorXd>& seeds,
                   const Rng& rng) {
  Swarm s;
  s.x.resize(bounds.Dim(), n);
  s.v.resize(bounds.Dim(), n);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) InitializeParticle(bounds, seeds, i, StreamOf(rng, 0, i), s);
  s.best_x = s.x;
  s.best_cost = Eigen::VectorXd::Constant(n, kInf);
  return s;
}

// Generation t > 0: every particle moved, towards the bests of generation t - 1.
void MoveSwarm(const Bounds& bounds, const PsoOptions& options, double chi,
               const Eigen::VectorXd& v_max, int t, const Rng& rng, Swarm& s) {
  const std::vector<int> g = NeighbourhoodBests(s.best_cost, options);
  const int n = static_cast<int>(s.x.cols());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i)
    MoveParticle(bounds, options, chi, v_max, i, g[i], StreamOf(rng, t, i), s);
}

// Counts generations without a relative improvement of the best cost.
class StagnationCounter {
 public:
  explicit StagnationCounter(double tolerance) : tolerance_(tolerance) {}
  // Returns the generations in a row, this one included, without one.
  int Update(double best) {
    const bool improved =
        best < reference_ &&
        (std::isinf(reference_) || reference_ - best > tolerance_ * std::abs(reference_));
    if (improved) {
      reference_ = best;
      since_ = 0;
    } else {
      ++since_;
    }
    return since_;
  }

 private:
  double tolerance_;
  double reference_ = kInf;
  int since_ = 0;
};

// The costs of this generation's positions, NaN as +inf.
void Evaluate(const BatchCostFn& cost, Swarm& s) {
  s.cost.resize(s.x.cols());
  cost(s.x, s.cost);
  CONETRACK_CHECK(s.cost.size() == s.x.cols(), "batch cost gave {} costs for {} positions",
                  s.cost.size(), s.x.cols());
  s.cost = s.cost.unaryExpr(&CostOrInf);
}

// The serial reduction, in particle order: personal bests, then the swarm's.
void UpdateBests(Swarm& s, PsoResult& result) {
  for (int i = 0; i < s.x.cols(); ++i) {
    if (s.cost(i) < s.best_cost(i)) {
      s.best_cost(i) = s.cost(i);
      s.best_x.col(i) = s.x.col(i);
    }
    if (s.best_cost(i) < result.best_cost) {
      result.best_cost = s.best_cost(i);
      result.best_position = s.best_x.col(i);
    }
  }
}

void CheckSeeds(const Bounds& bounds, const PsoOptions& options,
                const std::vector<Eigen::VectorXd>& seeds) {
  CONETRACK_CHECK(static_cast<int>(seeds.size()) <= options.swarm_size,
                  "{} seed positions for a swarm of {}", seeds.size(), options.swarm_size);
  for (const Eigen::VectorXd& seed : seeds) {
    CONETRACK_CHECK(seed.size() == bounds.Dim(), "seed position of size {}, expected {}",
                    seed.size(), bounds.Dim());
    CONETRACK_CHECK(seed.allFinite(), "seed position not finite");
  }
}

Eigen::VectorXd VelocityLimits(const Bounds& bounds, double fraction) {
  const Eigen::VectorXd width = bounds.upper - bounds.lower;
  if (std::isinf(fraction)) return Eigen::VectorXd::Constant(width.size(), kInf);
  return fraction * width;
}

}  // namespace

void Bounds::CheckValid() const {
  CONETRACK_CHECK(lower.size() > 0 && lower.size() == upper.size(),
                  "bounds of sizes {} and {}, expected equal and > 0", lower.size(), upper.size());
  CONETRACK_CHECK(lower.allFinite() && upper.allFinite(), "bounds not finite");
  CONETRACK_CHECK((lower.array() <= upper.array()).all(), "lower bound above the upper bound");
}

double PsoOptions::Chi() const {
  // Clerc & Kennedy (2002), the constriction coefficient with kappa = 1:
  // chi = 2 / |2 - phi - sqrt(phi^2 - 4 phi)|, real and < 1 for phi > 4.
  const double phi = Phi();
  return 2.0 / std::abs(2.0 - phi - std::sqrt(phi * phi - 4.0 * phi));
}

void PsoOptions::VisitFields(OptionVisitor& v) {
  v.Integer("swarm_size", &swarm_size, Range::Closed(1, 1000000), "Particles in the swarm");
  v.Integer("generations", &generations, Range::Closed(1, 1000000),
            "Generations at most, the initial swarm's included");
  v.Number("c1", &c1, Range::AtLeast(0),
           "Acceleration towards the particle's own best (c1 + c2 > 4)");
  v.Number("c2", &c2, Range::AtLeast(0),
           "Acceleration towards the neighbourhood's best (c1 + c2 > 4)");
  ChoiceField(v, "neighbourhood", &neighbourhood, kPsoNeighbourhoodNames,
              "Whose best attracts a particle: global (the swarm's) or ring");
  v.Integer("ring_radius", &ring_radius, Range::Closed(1, 1000000),
            "Neighbours on each side of a particle in the ring");
  v.Number("velocity_clamp", &velocity_clamp, Range::Above(0).Infinite(),
           "Largest |velocity| per coordinate, times the box's width (.inf: none)");
  v.Section("stagnation", "Stop when the best cost stops improving", [this](OptionVisitor& s) {
    s.Integer("generations", &stagnation_generations, Range::Closed(0, 1000000),
              "Generations in a row without a relative improvement > tolerance; 0 = never stop");
    s.Number("tolerance", &stagnation_tolerance, Range::AtLeast(0),
             "Relative improvement of the best cost that counts");
  });
}

void PsoOptions::Check() const {
  CheckFieldsOf(*this);
  // The constriction coefficient is real only for phi > 4 (Clerc & Kennedy 2002).
  if (!(Phi() > 4.0)) throw InputError(RangeError("", "c1 + c2", Range::Above(4), false, Phi()));
}

PsoResult MinimizePsoBatch(const BatchCostFn& cost, const Bounds& bounds, const PsoOptions& options,
                           const Rng& rng, const std::vector<Eigen::VectorXd>& seeds) {
  options.Check();
  bounds.CheckValid();
  CheckSeeds(bounds, options, seeds);
  const int n = options.swarm_size;
  const double chi = options.Chi();
  const Eigen::VectorXd v_max = VelocityLimits(bounds, options.velocity_clamp);

  Swarm s = InitialSwarm(bounds, n, seeds, rng);
  PsoResult result;
  result.best_position = s.x.col(0);  // kept if every cost is +inf
  StagnationCounter stagnation(options.stagnation_tolerance);
  for (int t = 0; t < options.generations; ++t) {
    if (t > 0) MoveSwarm(bounds, options, chi, v_max, t, rng, s);
    Evaluate(cost, s);
    UpdateBests(s, result);
    result.evaluations += n;
    result.generations = t + 1;
    result.best_cost_history.push_back(result.best_cost);
    const int stalled = stagnation.Update(result.best_cost);
    if (options.stagnation_generations > 0 && stalled >= options.stagnation_generations) {
      result.stopped_on_stagnation = true;
      break;
    }
  }
  result.personal_bests = std::move(s.best_x);
  result.personal_best_costs = std::move(s.best_cost);
  return result;
}

PsoResult MinimizePso(const CostFn& cost, const Bounds& bounds, const PsoOptions& options,
                      const Rng& rng, const std::vector<Eigen::VectorXd>& seeds) {
  const BatchCostFn batch = [&cost](const Eigen::MatrixXd& positions, Eigen::VectorXd& costs) {
    const int n = static_cast<int>(positions.cols());
#pragma omp parallel
    {
      Eigen::VectorXd x(positions.rows());  // per thread: no allocation per evaluation
#pragma omp for schedule(static)
      for (int i = 0; i < n; ++i) {
        x = positions.col(i);
        costs(i) = cost(x);
      }
    }
  };
  return MinimizePsoBatch(batch, bounds, options, rng, seeds);
}

}  // namespace conetrack::reinit
