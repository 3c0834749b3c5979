// MotionPrior: the temporal model p(x_t | x_{t-1}) of the particle filter
// (ARCHITECTURE.md, "Interfaces"). A prior owns the layout of its latent
// state x (a pose and whatever else it needs: velocities, a phase, PCA
// coefficients) and maps it to a body pose with ToPose.
//
// Contract (tests/testing/prior_contract.h checks it on every prior):
//   - Init(pose, rng) has LatentDim() entries and ToPose(Init(pose, rng))
//     equals `pose` (within 1e-9 in the tangent space of body_pose.h);
//   - Propagate draws x_t ~ p(x_t | x_{t-1}); all its randomness comes from
//     `rng`, so the same latent and Rng stream give bit-identical results,
//     and it is safe to call concurrently (one Rng per particle);
//   - every pose ToPose returns for a propagated state is finite and within
//     the model's limits.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>

#include "conetrack/body/body_model.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/core/random.h"
#include "conetrack/prior/constant_velocity_options.h"

namespace conetrack::prior {

struct MotionPriorOptions {
  // Which prior: "constant-velocity" (ConstantVelocity, constant_velocity.h).
  // "walking" (PCA walking cycle) and "example" (example-based, from motion
  // capture) are planned and not yet available.
  std::string type = "constant-velocity";
  // Options of the "constant-velocity" prior.
  ConstantVelocityOptions constant_velocity;
  // A trained prior (HDF5 under priors/) for the learned types; must be empty
  // for "constant-velocity", which has nothing to load.
  std::string model_path;

  // Throws InputError for an unknown or unavailable type (listing the known
  // ones), a model_path the type does not use, or bad options of the type.
  void Check() const;
};

class MotionPrior {
 public:
  virtual ~MotionPrior() = default;

  // Size of the latent state.
  virtual int LatentDim() const = 0;
  // Latent state of a particle that starts at `pose` (a pose of the prior's model).
  virtual Eigen::VectorXd Init(const body::BodyPose& pose, Rng& rng) const = 0;
  // Latent state of a particle at `pose` that was at `previous` one frame
  // earlier (both poses of the prior's model), for a start from two known
  // frames. A prior with a velocity takes it from the two (the constant
  // velocity prior: pose (-) previous); the default ignores `previous` and
  // returns Init(pose, rng).
  virtual Eigen::VectorXd InitMoving(const body::BodyPose& previous, const body::BodyPose& pose,
                                     Rng& rng) const {
    (void)previous;
    return Init(pose, rng);
  }
  // x_t ~ p(x_t | x_{t-1} = latent). Thread-safe; all randomness from rng.
  virtual Eigen::VectorXd Propagate(const Eigen::VectorXd& latent, Rng& rng) const = 0;
  // A local move of a latent state for the layers of an annealed particle
  // filter (Deutscher, Blake & Reid, CVPR 2000): DOF k of the pose moved by
  // zero-mean Gaussian noise of dof_scales[k] (>= 0; NumDofs entries) times
  // the prior's one-frame spread of that DOF, other latent parts kept
  // consistent with the move, limits respected; DOFs of scale 0 are not
  // touched. Thread-safe; randomness from rng.
  virtual Eigen::VectorXd Diffuse(const Eigen::VectorXd& latent, const Eigen::VectorXd& dof_scales,
                                  Rng& rng) const = 0;
  // The body pose of a latent state.
  virtual body::BodyPose ToPose(const Eigen::VectorXd& latent) const = 0;
  // The type name the factory knows it by, e.g. "constant-velocity".
  virtual std::string_view Name() const = 0;

  // The prior `options.type` over `model` (not null). Calls options.Check(),
  // so an unknown type is an InputError that lists the known ones.
  static std::unique_ptr<MotionPrior> Create(const MotionPriorOptions& options,
                                             std::shared_ptr<const body::BodyModel> model);
};

}  // namespace conetrack::prior
