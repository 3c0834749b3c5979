#include "conetrack/filter/particle_set.h"

#include <cmath>

#include "conetrack/core/error.h"

namespace conetrack::filter {

void ParticleSet::Resize(int latent_dim, int num_dofs, int n) {
  CONETRACK_CHECK(latent_dim >= 0 && num_dofs >= 0 && n >= 0, "ParticleSet::Resize({}, {}, {})",
                  latent_dim, num_dofs, n);
  latent.setZero(latent_dim, n);
  poses.setZero(num_dofs, n);
  log_weights.resize(n);
  SetUniformWeights();
}

void ParticleSet::SetUniformWeights() {
  if (size() > 0) log_weights.setConstant(-std::log(static_cast<double>(size())));
}

void ParticleSet::Select(const std::vector<int>& indices) {
  Check();
  const int n = size();
  const int m = static_cast<int>(indices.size());
  latent_scratch_.resize(latent.rows(), m);
  poses_scratch_.resize(poses.rows(), m);
  for (int k = 0; k < m; ++k) {
    const int i = indices[k];
    CONETRACK_CHECK(i >= 0 && i < n, "ParticleSet::Select: index {} of {} particles", i, n);
    latent_scratch_.col(k) = latent.col(i);
    poses_scratch_.col(k) = poses.col(i);
  }
  latent.swap(latent_scratch_);
  poses.swap(poses_scratch_);
  log_weights.resize(m);
  SetUniformWeights();
}

void ParticleSet::Check() const {
  CONETRACK_CHECK(latent.cols() == log_weights.size() && poses.cols() == log_weights.size(),
                  "ParticleSet: latent has {} columns, poses {}, log_weights {} entries",
                  latent.cols(), poses.cols(), log_weights.size());
}

}  // namespace conetrack::filter
