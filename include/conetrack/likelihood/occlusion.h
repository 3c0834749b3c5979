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
// A candidate whose box contains the pixel then goes to an interval test
// that settles nearly every point without the exact ray test. On the line of
// sight C + t v, t in [0, 1] (v = x - C), let s(t) = s0 + t v.u be the axial
// position and
//   h(t) = |w_perp + t v_perp|^2 - (r(s0) + k t v.u)^2 = A t^2 + B t + C,
// the squared radial distance minus the squared radius of the extended cone
// (w = C - proximal, w_perp and v_perp their parts across the axis; r(s) =
// r0 + k s is positive on the slab 0 <= s <= length). The segment meets the
// solid iff h <= 0 somewhere on it within the slab: a quadratic on an
// interval, whose minimum (A > 0) is at its vertex clamped into the
// interval. With a margin m = 1e-3 mm, far above the rounding of both this
// test and the exact one (~1e-8 mm^2 in h, ~1e-11 mm in distances): the point
// is visible (for this candidate) if h computed with radius r + m is > 0 over
// [0, t_max + m] within the slab grown by m, and hidden if h with radius
// r - m is < 0 at some t <= t_max - m within the slab shrunk by m (the
// camera centre is outside every part in front of it, so the ray has then
// entered the solid before t_max); in both cases the exact test gives the
// same answer. The rest (A <= 0: a line of sight steeper than the cone's
// sides about its axis; a point within 1 mm of the centre; a line within the
// margins of the surface or of t_max; NaNs) go to the exact ray test, which is
// body::IntersectRay's arithmetic operation for operation (so the same
// roots, bit for bit) with everything that depends only on the camera centre
// and the cone (axial offset, radial offset, the quadric's constant term,
// the caps' plane offsets) computed once per body in the constructor, and
// the hit test reduced to "is there a valid root in (0, t_max)" (the nearest
// root is below t_max iff one is). Where every candidate has been ruled out
// or one has ruled the point in, the answer is therefore the exact test's. A
// run of points (HiddenAlong) is tested candidate by candidate, four points
// at a time with AVX2 (one division per four points and candidate, 1 / |v|
// from the approximate reciprocal square root, bounded by its error). Up to
// 64 parts.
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
  // Hidden, given in_box = CandidatesAt(Candidates(part), x_px) (or of a
  // mask as above).
  bool HiddenBy(uint64_t in_box, const Eigen::Vector3d& x_in_world) const;
  // Longest run HiddenAlong takes.
  static constexpr int kMaxRun = 256;
  // hidden[k] = HiddenBy(in_box[k], (x[k], y[k], z[k])) for k < n <=
  // kMaxRun, with in_box[k] = CandidatesAt(mask, (x_px[k] + offset_x,
  // y_px[k] + offset_y), depth[k]) (the pixel in ROI coordinates): the same
  // answers for a run of points, computed candidate by candidate, four
  // points at a time with AVX2: the image-box test, then for the points in
  // the box the interval test of the header comment, the exact test only
  // where that cannot decide.
  void HiddenAlong(uint64_t mask, int n, const double* x_px, const double* y_px, double offset_x,
                   double offset_y, const double* depth, const double* x, const double* y,
                   const double* z, uint8_t* hidden) const;

 private:
  // What the interval test needs of a candidate and of the test (see the
  // header comment), as plain numbers.
  struct IntervalTerms {
    double ux, uy, uz;  // unit axis
    double wx, wy, wz;  // radial part of centre - proximal, w_perp
    // 1 + k^2, k; the extended cone's radius at s0 minus the margin; that
    // radius plus and minus the margin times k; |w_perp|^2 minus the squares
    // of that radius plus and minus the margin.
    double one_plus_k_sq, k, rho_minus, k_rho_plus, k_rho_minus, c_plus, c_minus;
    // The ends of the slab 0 <= s <= length, grown and shrunk by the margin,
    // minus s0.
    double grown_lo, grown_hi, shrunk_lo, shrunk_hi;
    double tolerance_minus_margin, tolerance_plus_margin;
  };
  // What the tests need of an occluding candidate, precomputed per body.
  // Filled only for parts that are some part's candidate; no default
  // initialisers, so the unused entries cost nothing.
  struct Occluder {
    IntervalTerms interval;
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
  // The exact test (Blocks) of the candidates in `exact` for x_in_world.
  bool ExactlyHiddenBy(uint64_t exact, const Eigen::Vector3d& x_in_world) const;
  // HiddenAlong's state for a run: bit k of word k / 64 for point k.
  using RunBits = std::array<uint64_t, kMaxRun / 64>;
  // HiddenAlong's interval test of candidate j for the points k < n in
  // `in_j` and not in *hidden: adds to *hidden those whose line of sight
  // surely enters the solid before t_max, and to *uncertain_bits those for
  // which the test can neither rule that in nor out, with bit j of
  // uncertain[k] (defined where *uncertain_bits has bit k).
  void IntervalTest(int j, int n, const double* x, const double* y, const double* z,
                    const RunBits& in_j, RunBits* hidden, RunBits* uncertain_bits,
                    uint64_t* uncertain) const;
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
// tolerance is `tolerance_mm` and it was built for these parts or more (a
// test of more targets answers the same for each), else one built here. Building one is a good
// part of a cue's cost per particle, which cues sharing it save. (A local
// object, not a std::optional: emplacing the 20 kB test into an optional
// cost a fifth of the edge cue's time, measured.)
template <class F>
auto WithOcclusionTest(const CueContext& context, double tolerance_mm, F&& f) {
  if (context.occlusion != nullptr && context.occlusion->tolerance_mm() == tolerance_mm &&
      (context.occlusion->targets() & context.parts) == context.parts)
    return f(*context.occlusion);
  const OcclusionTest own(context.body, context.camera, tolerance_mm, context.parts);
  return f(own);
}

}  // namespace conetrack::likelihood
