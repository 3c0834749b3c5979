#include "conetrack/tracker/body_pool.h"

#include <omp.h>

#include <algorithm>
#include <bit>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"

namespace conetrack::tracker {

void PriorDynamics::ToPose(const Eigen::Ref<const Eigen::VectorXd>& latent,
                           Eigen::Ref<Eigen::VectorXd> pose) const {
  pose = prior_.ToPose(latent).values();
}

void PriorDynamics::Propagate(Eigen::Ref<Eigen::VectorXd> latent, Rng& rng) const {
  latent = prior_.Propagate(latent, rng);
}

void PriorDynamics::Diffuse(Eigen::Ref<Eigen::VectorXd> latent, const Eigen::VectorXd& dof_scales,
                            Rng& rng) const {
  latent = prior_.Diffuse(latent, dof_scales, rng);
}

uint64_t MovedParts(const body::BodyModel& model, const Eigen::Ref<const Eigen::VectorXd>& before,
                    const Eigen::Ref<const Eigen::VectorXd>& after) {
  uint64_t moved = 0;
  for (int k = 0; k < model.NumDofs(); ++k) {
    if (std::bit_cast<uint64_t>(before[k]) != std::bit_cast<uint64_t>(after[k]))
      moved |= uint64_t{1} << model.dof(k).part;
  }
  for (int p = 0; p < model.NumParts(); ++p) {
    const int parent = model.part(p).parent;
    if (parent >= 0 && ((moved >> parent) & 1)) moved |= uint64_t{1} << p;
  }
  return moved;
}

BodyPool::BodyPool(std::shared_ptr<const body::BodyModel> model, const camera::Camera& camera,
                   int n, bool keep_previous)
    : model_(std::move(model)), camera_(camera), bodies_(n) {
  CONETRACK_CHECK(model_ != nullptr, "BodyPool needs a body model");
  CONETRACK_CHECK(model_->NumParts() <= 64, "the tracker handles at most 64 parts");
  if (keep_previous) previous_.resize(n);
  world_from_part_.resize(std::max(1, omp_get_max_threads()));
}

void BodyPool::Project(const Eigen::Ref<const Eigen::VectorXd>& pose, int slot, int thread) {
  std::vector<Eigen::Isometry3d>& world_from_part = world_from_part_[thread];
  body::ForwardKinematics(*model_, pose, &world_from_part);
  camera::ProjectBody(camera_, *model_, world_from_part, &bodies_[slot]);
}

void BodyPool::Reproject(const Eigen::Ref<const Eigen::VectorXd>& before,
                         const Eigen::Ref<const Eigen::VectorXd>& after, int slot, int thread) {
  std::vector<Eigen::Isometry3d>& world_from_part = world_from_part_[thread];
  body::ForwardKinematics(*model_, after, &world_from_part);
  camera::ReprojectParts(camera_, *model_, world_from_part, MovedParts(*model_, before, after),
                         &bodies_[slot]);
}

}  // namespace conetrack::tracker
