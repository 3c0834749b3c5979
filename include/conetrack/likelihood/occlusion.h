// Fast occlusion queries for the points a cue samples on one projected body.
//
// Same answer as camera::IsOccluded (the segment from the camera centre to
// the point enters another part's solid by more than a tolerance), but the
// parts that can hide part p are found once per body: those in front of the
// camera whose image box overlaps p's and whose nearest depth is smaller than
// p's farthest. A point is then tested only against the candidates whose
// image box contains its pixel (exact without distortion, where the boxes are
// exact; under distortion the boxes contain the silhouettes up to << 0.1 px,
// cone_projection.h), most often none, so the cost per point is a few
// comparisons. Up to 64 parts.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "conetrack/camera/camera.h"
#include "conetrack/camera/cone_projection.h"

namespace conetrack::likelihood {

class OcclusionTest {
 public:
  static constexpr int kMaxParts = 64;
  OcclusionTest(const camera::ProjectedBody& body, const camera::Camera& camera,
                double tolerance_mm);
  // True if part `part`'s surface point x_in_world, whose pixel is x_px, is
  // hidden by another part.
  bool Hidden(int part, const Eigen::Vector3d& x_in_world, const Eigen::Vector2d& x_px) const;
  // Bit j of the mask: part j may hide `part`.
  uint64_t Candidates(int part) const { return candidates_[part]; }

 private:
  const camera::ProjectedBody& body_;
  Eigen::Vector3d center_in_world_;
  double tolerance_mm_;
  std::array<uint64_t, kMaxParts> candidates_{};
};

}  // namespace conetrack::likelihood
