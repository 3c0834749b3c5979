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
// comparisons. A caller that knows a region around a run of points (e.g. a
// boundary chord) narrows the candidates once for the run (CandidatesIn).
//
// A candidate whose box contains the pixel is tried next for an inside
// certificate: the point of the line of sight nearest the axis (with the
// axial position clamped into the cone) lies inside the solid by a margin
// (1e-3 mm, far above rounding) and before t_max - margin along the ray;
// since the camera centre is outside every part in front of it, the ray then
// has entered the solid before t_max, which is the exact test's answer. This
// costs a division and no square root, and settles most hidden points (first,
// since most points in a box are hidden). A candidate it does not settle is
// rejected by a bounding capsule: the solid lies within R = max(r0, r1) of its
// axis segment (plus a margin far above rounding, 1e-3 mm), so it cannot hide
// the point when the line of sight passes farther than R from the segment
// (points in front of the candidate are left out before, by the depth of
// CandidatesAt given the point's). That costs two cross products and removes
// most of the remaining ray tests (a box is much larger than the silhouette of
// an oblique limb). Only what neither test settles goes to the exact ray test
// (the square root of the ray's length is taken only then), which is
// body::IntersectRay's arithmetic operation for operation (so the same
// roots, bit for bit) with everything that depends only on the camera centre
// and the cone (axial offset, radial offset, the quadric's constant term,
// the caps' plane offsets) computed once per body in the constructor, and
// the hit test reduced to "is there a valid root in (0, t_max)" (the nearest
// root is below t_max iff one is). Up to 64 parts.
#pragma once

#include <Eigen/Core>
#include <array>
#include <bit>
#include <cstdint>
#include <limits>

#include "conetrack/camera/camera.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/likelihood/cue.h"

namespace conetrack::likelihood {

class OcclusionTest {
 public:
  static constexpr int kMaxParts = 64;
  // Depth margin of the depth rejections, far above the rounding of depths.
  static constexpr double kDepthMarginMm = 1e-3;
  // Bit p of `targets`: part p's points will be queried. The candidates (and
  // what the tests need of them) are found for those parts only; the others
  // have no candidates (a cue scoring some parts only, cue.h, needs no more).
  OcclusionTest(const camera::ProjectedBody& body, const camera::Camera& camera,
                double tolerance_mm, uint64_t targets = ~uint64_t{0});
  // True if part `part`'s surface point x_in_world, whose pixel is x_px, is
  // hidden by another part.
  bool Hidden(int part, const Eigen::Vector3d& x_in_world, const Eigen::Vector2d& x_px) const;
  double tolerance_mm() const { return tolerance_mm_; }
  uint64_t targets() const { return targets_; }
  // Bit j of the mask: part j may hide `part`.
  uint64_t Candidates(int part) const { return candidates_[part]; }
  // The candidates of `part` whose image box meets `region` (px) and whose
  // nearest depth is below max_depth (plus 1e-3 mm for rounding): the only
  // ones that can hide a point of `part` whose pixel lies in `region` and
  // whose camera depth is at most max_depth (the line of sight from the
  // centre, depth 0, to a point of depth z has depths <= z). A cue computes
  // this once for a run of points (e.g. the box and the deeper end of a
  // boundary chord) and passes it to Hidden below, so that most runs need no
  // test at all.
  uint64_t CandidatesIn(int part, const Eigen::AlignedBox2d& region,
                        double max_depth = std::numeric_limits<double>::infinity()) const;
  // Hidden(part, x_in_world, x_px) given a subset `mask` of Candidates(part)
  // that holds every candidate whose image box contains x_px.
  bool Hidden(uint64_t mask, const Eigen::Vector3d& x_in_world, const Eigen::Vector2d& x_px) const {
    const uint64_t in_box = CandidatesAt(mask, x_px);
    return in_box != 0 && HiddenBy(in_box, x_in_world);
  }
  // The candidates in `mask` whose image box contains x_px and, if given,
  // whose nearest depth is below `depth` (the point's camera depth; as in
  // CandidatesIn). Inline: most points of a cue are in none, and then need
  // nothing else.
  uint64_t CandidatesAt(uint64_t mask, const Eigen::Vector2d& x_px,
                        double depth = std::numeric_limits<double>::infinity()) const {
    uint64_t in_box = 0;
    const double px = x_px.x(), py = x_px.y();
    const double max_depth = depth + kDepthMarginMm;
    while (mask != 0) {
      const int j = std::countr_zero(mask);
      mask &= mask - 1;
      const Box& b = boxes_[j];
      // Non-short-circuit: the outcome is unpredictable, a branch would miss.
      const bool inside = (px >= b.min_x) & (px <= b.max_x) & (py >= b.min_y) & (py <= b.max_y) &
                          (b.min_depth < max_depth);
      in_box |= uint64_t{inside} << j;
    }
    return in_box;
  }
  // in_box[k] = CandidatesAt(mask, (x_px[k] + offset_x, y_px[k] + offset_y),
  // depth[k]) for k < n: the same answers for a run of points, computed
  // candidate by candidate so that the loop over the points vectorises.
  void CandidatesAlong(uint64_t mask, int n, const double* x_px, const double* y_px,
                       double offset_x, double offset_y, const double* depth,
                       uint64_t* in_box) const;
  // Hidden, given in_box = CandidatesAt(Candidates(part), x_px) (or of a
  // mask as above).
  bool HiddenBy(uint64_t in_box, const Eigen::Vector3d& x_in_world) const;

 private:
  // What the tests need of an occluding candidate, precomputed per body (see
  // the header comment). Filled only for parts that are some part's
  // candidate; no default initialisers, so the unused entries cost nothing.
  struct Occluder {
    // Capsule: proximal - camera centre, distal - proximal, square of the
    // radius.
    Eigen::Vector3d proximal_from_center, axis;
    double capsule_radius_sq;
    // Inside certificate: centre - proximal and its square.
    Eigen::Vector3d w0;
    double w0_sq;
    // IntersectRay's terms with the ray origin at the camera centre.
    Eigen::Vector3d u;        // unit axis
    Eigen::Vector3d minus_u;  // proximal cap's outward normal
    Eigen::Vector3d w_perp;   // radial part of centre - proximal
    double length, k, s0, r_at_s0;
    double c_term;               // |w_perp|^2 - r_at_s0^2
    double proximal_cap_offset;  // (proximal - centre) . (-u)
    double distal_cap_offset;    // (distal - centre) . u
    double radius_proximal, radius_distal;
    Eigen::Vector3d proximal, distal;
    bool degenerate;  // zero length: IntersectRay finds nothing
  };
  // The line of sight from the camera centre in `direction` (unit) enters
  // occluder `o` at a distance in (0, t_max).
  bool Blocks(const Occluder& o, const Eigen::Vector3d& direction, double t_max) const;

  Eigen::Vector3d center_in_world_;
  double tolerance_mm_;
  uint64_t targets_;
  std::array<uint64_t, kMaxParts> candidates_{};
  struct Box {
    double min_x, min_y, max_x, max_y;  // ProjectedCone::bbox (px)
    double min_depth;                   // ProjectedCone::min_depth (mm)
  };
  std::array<Box, kMaxParts> boxes_;
  std::array<Occluder, kMaxParts> occluders_;
};

// f(test) with the occlusion test of `context`'s body for its parts: the one
// the likelihood built for all its cues (CueContext::occlusion) when its
// tolerance is `tolerance_mm`, else one built here. Building one is a good
// part of a cue's cost per particle, which cues sharing it save. (A local
// object, not a std::optional: emplacing the 20 kB test into an optional
// cost a fifth of the edge cue's time, measured.)
template <class F>
auto WithOcclusionTest(const CueContext& context, double tolerance_mm, F&& f) {
  if (context.occlusion != nullptr && context.occlusion->tolerance_mm() == tolerance_mm &&
      context.occlusion->targets() == context.parts)
    return f(*context.occlusion);
  const OcclusionTest own(context.body, context.camera, tolerance_mm, context.parts);
  return f(own);
}

}  // namespace conetrack::likelihood
