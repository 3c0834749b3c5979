#include "conetrack/likelihood/occlusion.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "conetrack/body/cone.h"
#include "conetrack/core/error.h"

namespace conetrack::likelihood {

namespace {

// Added to the capsule radius: far above the rounding of the capsule and ray
// tests (~1e-11 mm at body distances), far below anything that matters for
// the rejection rate.
constexpr double kCapsuleMarginMm = 1e-3;

}  // namespace

OcclusionTest::OcclusionTest(const camera::ProjectedBody& body, const camera::Camera& camera,
                             double tolerance_mm, uint64_t targets)
    : center_in_world_(camera.center_in_world()), tolerance_mm_(tolerance_mm), targets_(targets) {
  const int n = static_cast<int>(body.parts.size());
  CONETRACK_CHECK(n <= kMaxParts, "OcclusionTest handles at most {} parts (got {})", kMaxParts, n);
  CONETRACK_CHECK(body.cones.size() == body.parts.size(), "OcclusionTest: {} cones for {} parts",
                  body.cones.size(), n);
  // The parts' boxes and depths in compact arrays first: the n^2 pair test
  // below is then a few branch-free comparisons per pair.
  std::array<double, kMaxParts> min_depth, max_depth;
  uint64_t in_front = 0;
  for (int p = 0; p < n; ++p) {
    const camera::ProjectedCone& part = body.parts[p];
    const bool usable = part.in_front && !part.bbox.isEmpty();
    in_front |= uint64_t{usable} << p;
    boxes_[p] = Box{part.bbox.min().x(), part.bbox.min().y(), part.bbox.max().x(),
                    part.bbox.max().y(), part.min_depth};
    min_depth[p] = part.min_depth;
    max_depth[p] = part.max_depth;
  }
  uint64_t used = 0;
  for (int p = 0; p < n; ++p) {
    if (!((in_front >> p) & 1) || !((targets >> p) & 1)) continue;
    const Box& target = boxes_[p];
    uint64_t mask = 0;
    for (int j = 0; j < n; ++j) {
      const Box& other = boxes_[j];
      // Eigen::AlignedBox2d::intersects of non-empty boxes.
      const bool overlap = (other.min_x <= target.max_x) & (target.min_x <= other.max_x) &
                           (other.min_y <= target.max_y) & (target.min_y <= other.max_y);
      const bool may_hide = overlap & (min_depth[j] < max_depth[p]);
      mask |= uint64_t{may_hide} << j;
    }
    candidates_[p] = mask & in_front & ~(uint64_t{1} << p);
    used |= candidates_[p];
  }
  const Eigen::Vector3d& o = center_in_world_;
  while (used != 0) {
    const int j = std::countr_zero(used);
    used &= used - 1;
    const body::TruncatedCone& cone = body.cones[j];
    Occluder& oc = occluders_[j];
    oc.proximal_from_center = cone.proximal - o;
    oc.axis = cone.distal - cone.proximal;
    const double radius = std::max(cone.radius_proximal, cone.radius_distal) + kCapsuleMarginMm;
    oc.capsule_radius_sq = radius * radius;
    oc.w0 = o - cone.proximal;
    oc.w0_sq = oc.w0.squaredNorm();
    // The terms of body::IntersectRay that do not depend on the direction,
    // written as there so that they round the same.
    oc.length = cone.Length();
    oc.degenerate = !(oc.length > 0);
    if (oc.degenerate) continue;
    oc.u = (cone.distal - cone.proximal) / oc.length;
    oc.minus_u = -oc.u;
    oc.k = (cone.radius_distal - cone.radius_proximal) / oc.length;
    const Eigen::Vector3d w = o - cone.proximal;
    oc.s0 = w.dot(oc.u);
    oc.w_perp = w - oc.s0 * oc.u;
    oc.r_at_s0 = cone.radius_proximal + oc.k * oc.s0;
    oc.c_term = oc.w_perp.squaredNorm() - oc.r_at_s0 * oc.r_at_s0;
    oc.proximal_cap_offset = (cone.proximal - o).dot(oc.minus_u);
    oc.distal_cap_offset = (cone.distal - o).dot(oc.u);
    oc.radius_proximal = cone.radius_proximal;
    oc.radius_distal = cone.radius_distal;
    oc.proximal = cone.proximal;
    oc.distal = cone.distal;
  }
}

// body::IntersectRay(cone, centre, d, 0) with a hit below t_max; the nearest
// valid root is below t_max iff some valid root is, so the first one found
// answers.
bool OcclusionTest::Blocks(const Occluder& oc, const Eigen::Vector3d& d, double t_max) const {
  if (oc.degenerate) return false;
  const Eigen::Vector3d& o = center_in_world_;
  const Eigen::Vector3d& u = oc.u;
  const double k = oc.k;
  const double du = d.dot(u);
  const Eigen::Vector3d d_perp = d - du * u;
  const double A = d_perp.squaredNorm() - k * k * du * du;
  const double B = 2.0 * (oc.w_perp.dot(d_perp) - k * du * oc.r_at_s0);
  const double C = oc.c_term;

  auto side_hit = [&](double t) {
    if (!(t > 0.0) || !(t < t_max)) return false;
    const double s = oc.s0 + t * du;
    if (s < 0.0 || s > oc.length) return false;
    if (oc.radius_proximal + k * s < 0.0) return false;  // the other nappe of the quadric
    return (oc.w_perp + t * d_perp).norm() >= 1e-12;
  };
  if (std::abs(A) > 1e-14) {
    const double disc = B * B - 4.0 * A * C;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      // Numerically stable roots (Numerical Recipes, Sec. 5.6).
      const double q = -0.5 * (B + (B >= 0 ? sq : -sq));
      if (side_hit(q / A)) return true;
      if (q != 0.0 && side_hit(C / q)) return true;
    }
  } else if (std::abs(B) > 1e-14) {
    if (side_hit(-C / B)) return true;
  }
  auto cap_hit = [&](const Eigen::Vector3d& c, const Eigen::Vector3d& normal, double offset,
                     double r) {
    const double denom = d.dot(normal);
    if (std::abs(denom) < 1e-15) return false;
    const double t = offset / denom;
    if (t <= 0.0 || !(t < t_max)) return false;
    return !((o + t * d - c).squaredNorm() > r * r);
  };
  return cap_hit(oc.proximal, oc.minus_u, oc.proximal_cap_offset, oc.radius_proximal) ||
         cap_hit(oc.distal, oc.u, oc.distal_cap_offset, oc.radius_distal);
}

uint64_t OcclusionTest::CandidatesIn(int part, const Eigen::AlignedBox2d& region,
                                     double max_depth) const {
  uint64_t mask = candidates_[part], out = 0;
  if (region.isEmpty()) return 0;
  while (mask != 0) {
    const int j = std::countr_zero(mask);
    mask &= mask - 1;
    const Box& b = boxes_[j];
    if (region.min().x() <= b.max_x && region.max().x() >= b.min_x && region.min().y() <= b.max_y &&
        region.max().y() >= b.min_y && b.min_depth < max_depth + kDepthMarginMm)
      out |= uint64_t{1} << j;
  }
  return out;
}

void OcclusionTest::CandidatesAlong(uint64_t mask, int n, const double* x_px, const double* y_px,
                                    double offset_x, double offset_y, const double* depth,
                                    uint64_t* in_box) const {
  std::fill(in_box, in_box + n, uint64_t{0});
  while (mask != 0) {
    const int j = std::countr_zero(mask);
    mask &= mask - 1;
    const Box b = boxes_[j];
    const uint64_t bit = uint64_t{1} << j;
    // CandidatesAt's comparisons, operand for operand.
    for (int k = 0; k < n; ++k) {
      const double px = x_px[k] + offset_x, py = y_px[k] + offset_y;
      const double max_depth = depth[k] + kDepthMarginMm;
      const bool inside = (px >= b.min_x) & (px <= b.max_x) & (py >= b.min_y) & (py <= b.max_y) &
                          (b.min_depth < max_depth);
      in_box[k] |= inside ? bit : uint64_t{0};
    }
  }
}

bool OcclusionTest::Hidden(int part, const Eigen::Vector3d& x_in_world,
                           const Eigen::Vector2d& x_px) const {
  return Hidden(candidates_[part], x_in_world, x_px);
}

bool OcclusionTest::HiddenBy(uint64_t in_box, const Eigen::Vector3d& x_in_world) const {
  // The line of sight C + t v, t in [0, 1], v = x - C (not normalised: only
  // the exact test needs the unit direction, and its length: the square root
  // is taken only there, off the path of the points the capsule or the
  // certificate settles).
  const Eigen::Vector3d v = x_in_world - center_in_world_;
  const double a = v.squaredNorm();
  // (1 - t) |v| > tolerance + margin: before t_max by the margin.
  const double before_sq = (tolerance_mm_ + kCapsuleMarginMm) * (tolerance_mm_ + kCapsuleMarginMm);
  uint64_t exact = 0;  // candidates neither test settles
  while (in_box != 0) {
    const int j = std::countr_zero(in_box);
    in_box &= in_box - 1;
    const Occluder& oc = occluders_[j];
    // (No capsule depth test here: a candidate in the box has its nearest
    // depth below the point's, CandidatesAt, which leaves a depth test along
    // the ray next to nothing to reject, measured.)
    // Inside certificate. Minimising |w0 + t v - s u|^2 (w0 = C - p): s = e + t b
    // and t (a - b^2) = e b - d, with b = v.u, d = v.w0, e = w0.u = s0.
    if (!oc.degenerate) {
      const double b = v.dot(oc.u), d = v.dot(oc.w0), e = oc.s0;
      const double m = kCapsuleMarginMm;
      const double denom = a - b * b;
      double t = denom > 1e-9 * a ? (e * b - d) / denom : 0.0;
      double s_q = e + t * b;
      if (!(s_q >= m && s_q <= oc.length - m)) {  // nearest the clamped axis point
        const double s_c = std::clamp(s_q, m, std::max(m, oc.length - m));
        t = (s_c * b - d) / a;
        s_q = e + t * b;
      }
      const double radial_sq = oc.w0_sq + 2 * t * d + t * t * a - s_q * s_q;
      const double r_q = oc.radius_proximal + oc.k * s_q - m;
      // Non-short-circuit: one branch, on the certificate's outcome.
      if ((t > 0) & (t < 1) & ((1 - t) * (1 - t) * a > before_sq) & (s_q >= m) &
          (s_q <= oc.length - m) & (r_q > 0) & (radial_sq < r_q * r_q))
        return true;
    }
    // Capsule: distance from the line to the axis segment p + s axis,
    // s in [0, 1], is |(p - C) x v + s axis x v| / |v| minimised over s.
    // Without a division: with q = -alpha . beta the minimum is at s = 0
    // (q <= 0), s = 1 (q >= |beta|^2), else |alpha|^2 - q^2 / |beta|^2.
    const Eigen::Vector3d alpha = oc.proximal_from_center.cross(v);
    const Eigen::Vector3d beta = oc.axis.cross(v);
    const double bb = beta.squaredNorm();
    const double q = -alpha.dot(beta);
    const double r_sq = oc.capsule_radius_sq * a;
    if (q <= 0 || !(bb > 0)) {
      if (alpha.squaredNorm() > r_sq) continue;
    } else if (q >= bb) {
      if ((alpha + beta).squaredNorm() > r_sq) continue;
    } else if ((alpha.squaredNorm() - r_sq) * bb > q * q) {
      continue;
    }
    exact |= uint64_t{1} << j;
  }
  if (exact == 0) return false;
  // A point within the tolerance of the centre is never hidden (the
  // certificate above then cannot hold either: it needs (1 - t) |v| >
  // tolerance + margin).
  const double distance = std::sqrt(a);  // == v.norm()
  if (!(distance > tolerance_mm_)) return false;
  const Eigen::Vector3d direction = v / distance;
  const double t_max = distance - tolerance_mm_;
  while (exact != 0) {
    const int j = std::countr_zero(exact);
    exact &= exact - 1;
    if (Blocks(occluders_[j], direction, t_max)) return true;
  }
  return false;
}

}  // namespace conetrack::likelihood
