#include "conetrack/body/cone.h"

#include <algorithm>
#include <cmath>

namespace conetrack::body {

double TruncatedCone::RadiusAt(double s) const {
  const double length = Length();
  const double f = length > 0 ? std::clamp(s / length, 0.0, 1.0) : 0.0;
  return radius_proximal + f * (radius_distal - radius_proximal);
}

bool TruncatedCone::Contains(const Eigen::Vector3d& p, double tolerance) const {
  const Eigen::Vector3d u = Axis();
  const Eigen::Vector3d w = p - proximal;
  const double s = w.dot(u);
  if (s < -tolerance || s > Length() + tolerance) return false;
  return (w - s * u).norm() <= RadiusAt(s) + tolerance;
}

namespace {

// Keeps `candidate` in `best` if it is nearer than what `best` holds.
void KeepNearest(const RayHit& candidate, std::optional<RayHit>* best) {
  if (!*best || candidate.t < (*best)->t) *best = candidate;
}

// The disc of radius r centred at c with outward normal n, hit at t > t_min.
void IntersectCap(const Eigen::Vector3d& c, const Eigen::Vector3d& n, double r, double s,
                  const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                  std::optional<RayHit>* best) {
  const double denom = d.dot(n);
  if (std::abs(denom) < 1e-15) return;
  const double t = (c - o).dot(n) / denom;
  if (t <= t_min) return;
  if ((o + t * d - c).squaredNorm() > r * r) return;
  KeepNearest(RayHit{t, n, s, true}, best);
}

}  // namespace

// Side surface: with w = o - a, s(t) = s0 + t du (axial), the radial vector
// w_perp + t d_perp must have length r(s) = r0 + k s, k = (r1 - r0) / L:
//   |w_perp + t d_perp|^2 = (r0 + k s0 + k du t)^2,
// a quadratic A t^2 + B t + C = 0 with A = |d_perp|^2 - k^2 du^2,
// B = 2 (w_perp . d_perp - k du (r0 + k s0)), C = |w_perp|^2 - (r0 + k s0)^2.
std::optional<RayHit> IntersectRay(const TruncatedCone& cone, const Eigen::Vector3d& o,
                                   const Eigen::Vector3d& d, double t_min) {
  const double length = cone.Length();
  if (!(length > 0)) return std::nullopt;
  const Eigen::Vector3d u = (cone.distal - cone.proximal) / length;
  const double k = (cone.radius_distal - cone.radius_proximal) / length;
  const Eigen::Vector3d w = o - cone.proximal;
  const double s0 = w.dot(u), du = d.dot(u);
  const Eigen::Vector3d w_perp = w - s0 * u, d_perp = d - du * u;
  const double r_at_s0 = cone.radius_proximal + k * s0;

  const double A = d_perp.squaredNorm() - k * k * du * du;
  const double B = 2.0 * (w_perp.dot(d_perp) - k * du * r_at_s0);
  const double C = w_perp.squaredNorm() - r_at_s0 * r_at_s0;

  std::optional<RayHit> best;
  auto try_side = [&](double t) {
    if (!(t > t_min)) return;
    const double s = s0 + t * du;
    if (s < 0.0 || s > length) return;
    if (cone.radius_proximal + k * s < 0.0) return;  // the other nappe of the quadric
    const Eigen::Vector3d radial = w_perp + t * d_perp;
    const double rn = radial.norm();
    if (rn < 1e-12) return;
    const Eigen::Vector3d normal = (radial / rn - k * u).normalized();
    KeepNearest(RayHit{t, normal, s, false}, &best);
  };
  if (std::abs(A) > 1e-14) {
    const double disc = B * B - 4.0 * A * C;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      // Numerically stable roots (Numerical Recipes, Sec. 5.6).
      const double q = -0.5 * (B + (B >= 0 ? sq : -sq));
      try_side(q / A);
      if (q != 0.0) try_side(C / q);
    }
  } else if (std::abs(B) > 1e-14) {
    try_side(-C / B);
  }
  IntersectCap(cone.proximal, -u, cone.radius_proximal, 0.0, o, d, t_min, &best);
  IntersectCap(cone.distal, u, cone.radius_distal, length, o, d, t_min, &best);
  return best;
}

}  // namespace conetrack::body
