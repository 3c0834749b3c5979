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
#include "conetrack/prior/example_based_options.h"
#include "conetrack/prior/pca_walking_options.h"

namespace conetrack::prior {

// Trained models of the learned priors (pca_walking.h, example_based.h),
// read from HDF5 by io/motion_prior_io.h (the prior module has no file I/O).
struct PcaWalkingModel;
struct ExampleModel;

struct MotionPriorOptions {
  // Which prior: "constant-velocity" (ConstantVelocity, constant_velocity.h),
  // "walking" (PcaWalking, pca_walking.h: a PCA model of the walking cycle)
  // or "example" (ExampleBased, example_based.h: snippets of motion capture).
  std::string type = "constant-velocity";
  // Options of each type; only those of `type` are used.
  ConstantVelocityOptions constant_velocity;
  PcaWalkingOptions walking;
  ExampleBasedOptions example;
  // The trained model of a learned type, and the file it was read from
  // (for records; io::LoadMotionPriorModel reads it into the pointer). The
  // "constant-velocity" prior has no model: both must then be empty.
  std::string model_path;
  std::shared_ptr<const PcaWalkingModel> walking_model;
  std::shared_ptr<const ExampleModel> example_model;

  // The fields' table (core/options.h): prior (the type), prior_model (the
  // model file; "" or "default" = the shipped one, which io reads), and the
  // constant_velocity, walking and example sections.
  void VisitFields(OptionVisitor& v);
  // Throws InputError for an unknown type (listing the known ones), a
  // learned type without its model (or with the other type's), a model for
  // "constant-velocity", or bad options of the type.
  void Check() const;
};

// InputError unless `type` names a motion prior (constant-velocity, walking,
// example), listing them.
void CheckMotionPriorType(const std::string& type);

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
  // The latent state `latent` moved to show `pose` (a pose of the prior's
  // model), for a re-initialisation's injected particle (reinit/): a prior
  // with a velocity keeps it on the DOFs `pose` leaves as they were and
  // starts the changed ones at rest; the default is Init(pose).
  virtual Eigen::VectorXd WithPose(const Eigen::VectorXd& latent, const body::BodyPose& pose) const {
    (void)latent;
    Rng unused(0);
    return Init(pose, unused);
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

 protected:
  // InternalError unless `latent` has LatentDim() entries.
  void CheckLatent(const Eigen::VectorXd& latent) const;
  // CheckLatent, and InternalError unless dof_scales has num_dofs finite
  // entries >= 0 (the arguments of Diffuse).
  void CheckDiffuseArguments(const Eigen::VectorXd& latent, const Eigen::VectorXd& dof_scales,
                             int num_dofs) const;
};

}  // namespace conetrack::prior
