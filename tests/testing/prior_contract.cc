#include "testing/prior_contract.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "conetrack/core/random.h"

namespace conetrack::testing {
namespace {

constexpr uint64_t kSeed = 20001;

bool BitIdentical(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) return false;
  }
  return true;
}

// Latent states of every particle after every step: [step][particle].
using Trajectories = std::vector<std::vector<Eigen::VectorXd>>;

// Propagates particles [begin, end) of `out` from `init`, stream (seed, step, particle).
void RunParticles(const prior::MotionPrior& prior, const Eigen::VectorXd& init, uint64_t seed,
                  int begin, int end, Trajectories* out) {
  for (int p = begin; p < end; ++p) {
    Eigen::VectorXd x = init;
    for (int t = 0; t < kContractSteps; ++t) {
      Rng rng(seed, {static_cast<uint64_t>(t), static_cast<uint64_t>(p)});
      x = prior.Propagate(x, rng);
      (*out)[t][p] = x;
    }
  }
}

Trajectories Empty() {
  return Trajectories(kContractSteps, std::vector<Eigen::VectorXd>(kContractParticles));
}

}  // namespace

void ExpectMotionPriorContract(const prior::MotionPrior& prior, const body::BodyPose& start) {
  SCOPED_TRACE(std::string("motion prior contract: ") + std::string(prior.Name()));
  EXPECT_FALSE(prior.Name().empty());
  ASSERT_GT(prior.LatentDim(), 0);
  ASSERT_TRUE(start.LimitViolations().empty())
      << "the contract needs a start pose within the limits";

  // Init: size, determinism, round trip through ToPose.
  Rng init_rng_a(kSeed, {0xFFFF}), init_rng_b(kSeed, {0xFFFF});
  const Eigen::VectorXd init = prior.Init(start, init_rng_a);
  ASSERT_EQ(init.size(), prior.LatentDim());
  EXPECT_TRUE(BitIdentical(init, prior.Init(start, init_rng_b)))
      << "Init is not deterministic for a seed";
  EXPECT_TRUE(init.allFinite());
  const body::BodyPose round_trip = prior.ToPose(init);
  ASSERT_EQ(round_trip.model().NumDofs(), start.model().NumDofs());
  for (int i = 0; i < start.model().NumDofs(); ++i)
    EXPECT_EQ(round_trip.model().dof(i).name, start.model().dof(i).name);
  EXPECT_LE(round_trip.Minus(start).lpNorm<Eigen::Infinity>(), 1e-9)
      << "ToPose(Init(start)) != start";

  // Propagate: determinism, seed dependence, input untouched.
  const Eigen::VectorXd input = init;
  Rng a(kSeed, {1, 2}), b(kSeed, {1, 2}), other(kSeed + 1, {1, 2});
  const Eigen::VectorXd xa = prior.Propagate(input, a);
  EXPECT_TRUE(BitIdentical(input, init)) << "Propagate changed its input";
  ASSERT_EQ(xa.size(), prior.LatentDim());
  EXPECT_TRUE(BitIdentical(xa, prior.Propagate(input, b)))
      << "Propagate is not deterministic for a seed";
  EXPECT_FALSE(BitIdentical(xa, prior.Propagate(input, other))) << "Propagate ignores the seed";

  // Diffuse: zero scales keep the pose, a move is deterministic, finite and
  // within the limits, and moves only the DOFs of nonzero scale.
  const int num_dofs = start.model().NumDofs();
  Rng da(kSeed, {3}), db(kSeed, {3}), dz(kSeed, {4});
  const Eigen::VectorXd still = prior.Diffuse(xa, Eigen::VectorXd::Zero(num_dofs), dz);
  EXPECT_LE(prior.ToPose(still).Minus(prior.ToPose(xa)).lpNorm<Eigen::Infinity>(), 1e-9)
      << "Diffuse with zero scales moved the pose";
  Eigen::VectorXd one_dof = Eigen::VectorXd::Zero(num_dofs);
  one_dof[num_dofs - 1] = 3.0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd moved = prior.Diffuse(xa, one_dof, da);
    const Eigen::VectorXd delta = prior.ToPose(moved).Minus(prior.ToPose(xa));
    EXPECT_TRUE(moved.allFinite());
    EXPECT_TRUE(prior.ToPose(moved).LimitViolations().empty()) << "Diffuse left the limits";
    EXPECT_LE(delta.head(num_dofs - 1).lpNorm<Eigen::Infinity>(), 1e-9)
        << "Diffuse moved a DOF of scale 0";
    EXPECT_TRUE(BitIdentical(moved, prior.Diffuse(xa, one_dof, db)))
        << "Diffuse is not deterministic for a seed";
  }

  // Many steps and particles: finite and within the limits.
  Trajectories serial = Empty();
  RunParticles(prior, init, kSeed, 0, kContractParticles, &serial);
  int bad = 0;
  for (int t = 0; t < kContractSteps; ++t) {
    for (int p = 0; p < kContractParticles; ++p) {
      const Eigen::VectorXd& x = serial[t][p];
      ASSERT_EQ(x.size(), prior.LatentDim());
      const body::BodyPose pose = prior.ToPose(x);
      const std::vector<std::string> violations = pose.LimitViolations();
      const bool ok = x.allFinite() && pose.values().allFinite() && violations.empty();
      if (!ok && ++bad <= 5) {
        ADD_FAILURE() << "step " << t << ", particle " << p << ": non-finite or outside the limits"
                      << (violations.empty() ? std::string() : ": " + violations.front());
      }
    }
  }
  EXPECT_EQ(bad, 0) << "states non-finite or outside the limits";

  // Thread safety: the same streams on several threads give the same states.
  Trajectories parallel = Empty();
  constexpr int kThreads = 4;
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k) {
    const int begin = k * kContractParticles / kThreads,
              end = (k + 1) * kContractParticles / kThreads;
    threads.emplace_back(RunParticles, std::cref(prior), std::cref(init), kSeed, begin, end,
                         &parallel);
  }
  for (std::thread& thread : threads) thread.join();
  int differ = 0;
  for (int t = 0; t < kContractSteps; ++t)
    for (int p = 0; p < kContractParticles; ++p)
      differ += !BitIdentical(serial[t][p], parallel[t][p]);
  EXPECT_EQ(differ, 0) << "parallel propagation differs from serial";
}

}  // namespace conetrack::testing
