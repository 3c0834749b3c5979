// The tracker's parameters of filter::ParticleFilter (filter/particle_filter.h):
// the motion prior as the filter's Dynamics, and the projected bodies as its
// payload pool.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/camera/camera.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/filter/particle_filter.h"
#include "conetrack/prior/motion_prior.h"

namespace conetrack::tracker {

// A MotionPrior as the filter's Dynamics: latent states are the prior's,
// poses its ToPose values.
class PriorDynamics final : public filter::Dynamics {
 public:
  PriorDynamics(const prior::MotionPrior& prior, int num_dofs)
      : prior_(prior), num_dofs_(num_dofs) {}
  int LatentDim() const override { return prior_.LatentDim(); }
  int PoseDim() const override { return num_dofs_; }
  void ToPose(const Eigen::Ref<const Eigen::VectorXd>& latent,
              Eigen::Ref<Eigen::VectorXd> pose) const override;
  void Propagate(Eigen::Ref<Eigen::VectorXd> latent, Rng& rng) const override;
  void Diffuse(Eigen::Ref<Eigen::VectorXd> latent, const Eigen::VectorXd& dof_scales,
               Rng& rng) const override;

 private:
  const prior::MotionPrior& prior_;
  int num_dofs_;
};

// Bit p: part p or one of its ancestors has a DOF whose value differs, bit
// for bit, between the two poses (so forward kinematics gives part p another
// world_from_part). Parents come before their children in a model.
uint64_t MovedParts(const body::BodyModel& model, const Eigen::Ref<const Eigen::VectorXd>& before,
                    const Eigen::Ref<const Eigen::VectorXd>& after);

// The projected bodies of the particles (a few kB each): forward kinematics
// and camera::ProjectBody into a slot; Reproject projects again only the
// parts whose DOFs (or an ancestor's) changed (camera::ReprojectParts; the
// others keep their projection, which is bit for bit what projecting them
// again gives). Scratch per thread (filter::ParticleFilter::MaxThreads()).
class BodyPool final : public filter::PayloadPool {
 public:
  // n slots for the current frame, and n for the previous one when
  // keep_previous. At most 64 parts (the partitions' bit masks).
  BodyPool(std::shared_ptr<const body::BodyModel> model, const camera::Camera& camera, int n,
           bool keep_previous);
  void Project(const Eigen::Ref<const Eigen::VectorXd>& pose, int slot, int thread) override;
  void Reproject(const Eigen::Ref<const Eigen::VectorXd>& before,
                 const Eigen::Ref<const Eigen::VectorXd>& after, int slot, int thread) override;
  void Copy(int from, int to) override { bodies_[to] = bodies_[from]; }
  void KeepAsPrevious() override { previous_.swap(bodies_); }

  const camera::ProjectedBody& body(int slot) const { return bodies_[slot]; }
  const camera::ProjectedBody& previous(int slot) const { return previous_[slot]; }
  int size() const { return static_cast<int>(bodies_.size()); }

 private:
  std::shared_ptr<const body::BodyModel> model_;
  camera::Camera camera_;
  std::vector<camera::ProjectedBody> bodies_, previous_;
  std::vector<std::vector<Eigen::Isometry3d>> world_from_part_;  // per thread
};

}  // namespace conetrack::tracker
