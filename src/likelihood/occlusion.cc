#include "conetrack/likelihood/occlusion.h"

#include <bit>

#include "conetrack/body/cone.h"
#include "conetrack/core/error.h"

namespace conetrack::likelihood {

namespace {

bool BoxesOverlap(const Eigen::AlignedBox2d& a, const Eigen::AlignedBox2d& b) {
  return !a.isEmpty() && !b.isEmpty() && a.intersects(b);
}

}  // namespace

OcclusionTest::OcclusionTest(const camera::ProjectedBody& body, const camera::Camera& camera,
                             double tolerance_mm)
    : body_(body), center_in_world_(camera.center_in_world()), tolerance_mm_(tolerance_mm) {
  const int n = static_cast<int>(body.parts.size());
  CONETRACK_CHECK(n <= kMaxParts, "OcclusionTest handles at most {} parts (got {})", kMaxParts, n);
  for (int p = 0; p < n; ++p) {
    const camera::ProjectedCone& target = body.parts[p];
    if (!target.in_front) continue;
    for (int j = 0; j < n; ++j) {
      const camera::ProjectedCone& other = body.parts[j];
      if (j == p || !other.in_front || other.min_depth >= target.max_depth) continue;
      if (BoxesOverlap(other.bbox, target.bbox)) candidates_[p] |= uint64_t{1} << j;
    }
  }
}

bool OcclusionTest::Hidden(int part, const Eigen::Vector3d& x_in_world,
                           const Eigen::Vector2d& x_px) const {
  uint64_t mask = candidates_[part];
  if (mask == 0) return false;
  const Eigen::Vector3d to_point = x_in_world - center_in_world_;
  const double distance = to_point.norm();
  if (!(distance > tolerance_mm_)) return false;
  const Eigen::Vector3d direction = to_point / distance;
  const double t_max = distance - tolerance_mm_;
  while (mask != 0) {
    const int j = std::countr_zero(mask);
    mask &= mask - 1;
    if (!body_.parts[j].bbox.contains(x_px)) continue;
    const std::optional<body::RayHit> hit =
        body::IntersectRay(body_.cones[j], center_in_world_, direction, 0.0);
    if (hit && hit->t < t_max) return true;
  }
  return false;
}

}  // namespace conetrack::likelihood
