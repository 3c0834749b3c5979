// The contract every MotionPrior meets (motion_prior.h), as one shared test
// (ARCHITECTURE.md, convention 8): run ExpectMotionPriorContract on each prior.
#pragma once

#include "conetrack/body/body_pose.h"
#include "conetrack/prior/motion_prior.h"

namespace conetrack::testing {

// Records GoogleTest failures (EXPECT_*) unless, for a stochastic prior and a
// `start` pose within the model's limits:
//   - Init(start) has LatentDim() entries, is bit-identical for a seed, and
//     ToPose(Init(start)) equals `start` within 1e-9 in the tangent space
//     (same DOF layout);
//   - Propagate is bit-identical for a seed and differs for another seed;
//   - Propagate does not change its input;
//   - over kContractSteps steps x kContractParticles particles (streams
//     (seed, step, particle)) every latent and pose is finite and within the
//     model's limits (LimitViolations(1e-9) empty);
//   - the same particles propagated on several threads give bit-identical
//     results to the serial run.
inline constexpr int kContractSteps = 50;
inline constexpr int kContractParticles = 20;
void ExpectMotionPriorContract(const prior::MotionPrior& prior, const body::BodyPose& start);

}  // namespace conetrack::testing
