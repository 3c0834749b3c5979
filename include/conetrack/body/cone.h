// A truncated cone in 3D: the shape of every body part (Sidenbladh, Black &
// Fleet, ECCV 2000, Sec. 3: "the body is modelled as a set of tapered
// cylinders"). The solid is the convex hull of its two end discs, which are
// perpendicular to the axis from `proximal` to `distal`.
#pragma once

#include <Eigen/Core>

#include <optional>

namespace conetrack::body {

struct TruncatedCone {
  Eigen::Vector3d proximal = Eigen::Vector3d::Zero();  // centre of the proximal disc (mm)
  Eigen::Vector3d distal = Eigen::Vector3d::UnitZ();   // centre of the distal disc (mm)
  double radius_proximal = 1.0;                        // mm, > 0
  double radius_distal = 1.0;                          // mm, > 0

  double Length() const { return (distal - proximal).norm(); }
  Eigen::Vector3d Axis() const { return (distal - proximal).normalized(); }
  // Radius at distance s (mm) from the proximal disc along the axis, s in [0, Length()].
  double RadiusAt(double s) const;
  // True if p lies inside the solid (surface included, within `tolerance` mm).
  bool Contains(const Eigen::Vector3d& p, double tolerance = 1e-9) const;
};

struct RayHit {
  double t = 0.0;                                 // distance along the unit ray (mm)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward unit surface normal at the hit
  double s = 0.0;                                 // axial position of the hit, 0..Length()
  bool on_cap = false;                            // hit one of the end discs
};

// Nearest intersection with t > t_min of the ray origin + t * direction
// (direction of unit length) with the closed solid (side and both end caps).
// The side is the quadric |p - a - ((p - a).u) u| = r(s); solved in closed form.
std::optional<RayHit> IntersectRay(const TruncatedCone& cone, const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& direction, double t_min = 1e-9);

}  // namespace conetrack::body
