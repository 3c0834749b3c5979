// ParticleSet: the weighted sample {x_t^(i), w_t^(i)}, i = 1..N, that
// represents the filtering density p(x_t | y_{1:t}) ~ sum_i w^(i) delta(x - x^(i))
// (Doucet, de Freitas & Gordon, "Sequential Monte Carlo Methods in Practice",
// Springer 2001, ch. 1).
//
// Structure of arrays (ARCHITECTURE.md, data flow): one column per particle in
// each matrix, so that the particle loop reads contiguous memory and resampling
// copies whole columns, with no per-particle allocation.
//   latent       LatentDim x N  the state the motion prior defines (its Init/
//                               Propagate act on these columns)
//   poses        NumDofs x N    the BodyPose values each latent state maps to
//                               (MotionPrior::ToPose), the input of the likelihood
//   log_weights  N              unnormalised log-weights log w^(i); the filter
//                               never exponentiates them outside weights.h
#pragma once

#include <Eigen/Core>
#include <vector>

namespace conetrack::filter {

struct ParticleSet {
  ParticleSet() = default;
  // n particles with zero latent states and poses and uniform weights log(1/n).
  ParticleSet(int latent_dim, int num_dofs, int n) { Resize(latent_dim, num_dofs, n); }

  Eigen::MatrixXd latent;       // LatentDim x N
  Eigen::MatrixXd poses;        // NumDofs x N
  Eigen::VectorXd log_weights;  // N

  // Number of particles N (the number of columns; all three agree, see Check()).
  int size() const { return static_cast<int>(log_weights.size()); }
  int latent_dim() const { return static_cast<int>(latent.rows()); }
  int num_dofs() const { return static_cast<int>(poses.rows()); }

  // Resizes to n particles; contents become zero states with uniform weights
  // log(1/n). Reuses storage when the sizes do not change.
  void Resize(int latent_dim, int num_dofs, int n);

  // Sets every log-weight to log(1/N).
  void SetUniformWeights();

  // Replaces the set by the particles `indices` (any length M >= 0, entries in
  // [0, N)), in that order, with uniform weights log(1/M): the "select" step of
  // sampling-importance-resampling after Resample() (resampling.h). Columns
  // are gathered into scratch matrices kept by the set and swapped in, so
  // repeated calls with the same sizes allocate nothing. Throws InternalError
  // on an index out of range.
  void Select(const std::vector<int>& indices);

  // Throws InternalError unless latent, poses and log_weights have N columns.
  void Check() const;

 private:
  Eigen::MatrixXd latent_scratch_;
  Eigen::MatrixXd poses_scratch_;
};

}  // namespace conetrack::filter
