// A bounded particle-swarm minimiser of f: R^d -> R over a box. It knows
// nothing of bodies: the re-initialiser (and init's pose refinement) give it
// a cost over the DOFs of a limb chain and the chain's DOF limits.
//
// The swarm moves by the constriction-coefficient update of Clerc & Kennedy,
// "The particle swarm — explosion, stability, and convergence in a
// multidimensional complex space", IEEE Trans. Evolutionary Computation 6(1),
// 2002, pp. 58-73. For particle i, coordinate j, generation t:
//
//   v_ij <- chi * (v_ij + c1 r1 (p_ij - x_ij) + c2 r2 (g_ij - x_ij))
//   x_ij <- x_ij + v_ij
//   chi   = 2 / |2 - phi - sqrt(phi^2 - 4 phi)|,  phi = c1 + c2 > 4
//
// with r1, r2 ~ U[0, 1) drawn per coordinate, p_i the particle's own best
// position and g_i the best of its neighbourhood's (the whole swarm, or a
// ring of radius k). phi = 4.1 (c1 = c2 = 2.05) gives chi = 0.7298, the
// setting of Clerc & Kennedy's paper.
//
// Bounds: after each move a coordinate outside [lower_j, upper_j] is put on
// the bound and its velocity set to zero (an "absorbing wall", Robinson &
// Rahmat-Samii, IEEE Trans. Antennas Propag. 52(2), 2004). The particle then
// sits exactly on the bound, so an optimum on a bound or in a corner is
// reached exactly, and the attraction of p and g alone decides whether it
// leaves; a reflecting wall would throw it back inside, away from such an
// optimum. Velocities are also clamped to velocity_clamp times the box width
// per coordinate.
//
// Initial swarm: the caller's seed positions (clamped into the box), then
// points uniform in the box; each particle starts with v = (u - x) / 2 for
// u uniform in the box (half the way to a random point: moves of the box's
// scale, whatever the coordinate's units).
//
// Randomness and threads: all draws of particle i in generation t come from
// rng.Derive({t, i}) (core/random.h), the costs of one generation are
// evaluated in parallel and every best update is made afterwards, serially,
// in particle order. The result is therefore bit-identical for a given rng
// (its seed and stream, not its position) whatever the OpenMP thread count,
// provided the cost itself is deterministic.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/core/random.h"

namespace conetrack::reinit {

// The cost of one point. Called concurrently from several threads: it must
// be thread-safe, and must not throw (it runs inside an OpenMP loop; use the
// batch form to report errors). NaN is taken as +infinity (never a best).
using CostFn = std::function<double(const Eigen::VectorXd& x)>;

// The costs of a whole generation at once, so that the caller runs its own
// parallel loop (e.g. the filter's, with its per-thread scratch): costs(i) <-
// f(positions.col(i)). `costs` comes sized to positions.cols(). Called from
// one thread at a time. NaN is taken as +infinity.
using BatchCostFn = std::function<void(const Eigen::MatrixXd& positions, Eigen::VectorXd& costs)>;

// The box lower <= x <= upper (coordinatewise; lower_j == upper_j fixes x_j).
struct Bounds {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;

  int Dim() const { return static_cast<int>(lower.size()); }
  // CONETRACK_CHECK: equal sizes > 0, finite, lower <= upper.
  void CheckValid() const;
};

enum class PsoNeighbourhood {
  kGlobal,  // g_i = the best of the whole swarm ("gbest")
  kRing,    // g_i = the best of particles i-k .. i+k, cyclically ("lbest")
};

inline constexpr std::pair<PsoNeighbourhood, const char*> kPsoNeighbourhoodNames[] = {
    {PsoNeighbourhood::kGlobal, "global"},
    {PsoNeighbourhood::kRing, "ring"},
};

struct PsoOptions {
  // Particles in the swarm, in [1, 1e6].
  int swarm_size = 50;
  // Generations at most, the initial swarm's included: at most swarm_size *
  // generations evaluations. In [1, 1e6].
  int generations = 100;
  // Acceleration towards the particle's own best (c1) and its
  // neighbourhood's best (c2), each >= 0 with c1 + c2 > 4 (the constriction
  // of Clerc & Kennedy 2002 is real only for phi > 4).
  double c1 = 2.05;
  double c2 = 2.05;
  // Whose best attracts a particle: the whole swarm, or a ring.
  PsoNeighbourhood neighbourhood = PsoNeighbourhood::kGlobal;
  // Neighbours on each side in the ring, in [1, 1e6] (2k + 1 >= swarm_size
  // is the global neighbourhood).
  int ring_radius = 1;
  // |v_j| <= velocity_clamp * (upper_j - lower_j), > 0; infinity = no clamp.
  // The constriction alone keeps the swarm stable; a clamp of one box width
  // only stops the first generations from flying far outside the box.
  double velocity_clamp = 1.0;
  // Stop after this many generations in a row without a relative
  // improvement of the best cost larger than stagnation_tolerance; 0 = never.
  int stagnation_generations = 20;
  // An improvement counts if best_before - best_now > tol * |best_before|,
  // tol >= 0 (0: any decrease counts).
  double stagnation_tolerance = 1e-6;

  // phi = c1 + c2 and the constriction coefficient chi of Clerc & Kennedy.
  double Phi() const { return c1 + c2; }
  double Chi() const;

  // The fields' table (core/options.h): swarm_size, generations, c1, c2,
  // neighbourhood, ring_radius, velocity_clamp, stagnation {generations,
  // tolerance}.
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field (and "c1 + c2" for phi <= 4).
  void Check() const;
};

struct PsoResult {
  Eigen::VectorXd best_position;
  double best_cost = std::numeric_limits<double>::infinity();
  int64_t evaluations = 0;
  int generations = 0;  // generations run, the initial swarm's included
  bool stopped_on_stagnation = false;
  // The best cost so far after each generation (size `generations`).
  std::vector<double> best_cost_history;
  // Each particle's best position (a column each) and its cost, at the end:
  // the distinct good points a re-initialisation injects, not only the best.
  Eigen::MatrixXd personal_bests;
  Eigen::VectorXd personal_best_costs;
};

// Minimises `cost` over `bounds`. The initial swarm is `seeds` (at most
// swarm_size points of dimension bounds.Dim(), each clamped into the box;
// e.g. database poses and the last good estimate) followed by points drawn
// uniformly in the box. `rng` roots every stream (see above); it is not
// advanced, so the same rng gives the same result.
PsoResult MinimizePso(const CostFn& cost, const Bounds& bounds, const PsoOptions& options,
                      const Rng& rng, const std::vector<Eigen::VectorXd>& seeds = {});

// The same with a generation's costs from the caller: bit-identical to
// MinimizePso with a per-point cost giving the same values.
PsoResult MinimizePsoBatch(const BatchCostFn& cost, const Bounds& bounds, const PsoOptions& options,
                           const Rng& rng, const std::vector<Eigen::VectorXd>& seeds = {});

}  // namespace conetrack::reinit
