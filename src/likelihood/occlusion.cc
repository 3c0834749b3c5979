#include "conetrack/likelihood/occlusion.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

#include "conetrack/body/cone.h"
#include "conetrack/core/error.h"

namespace conetrack::likelihood {

namespace {

// Margin of the interval test (header comment): far above its rounding and
// IntersectRay's (~1e-8 mm^2 in the squared distances, ~1e-11 mm in the
// distances, at body distances), far below anything that matters for the
// share of points it settles.
constexpr double kIntervalMarginMm = 1e-3;

// The interval test's arithmetic on one lane (double, bool) or four (V4, M4):
// one template, so that both paths compute the same thing.
inline double Splat(double x, double) { return x; }
inline double ApproxInverseSqrt(double x) { return 1.0 / std::sqrt(x); }
// _mm256_min_pd / _mm256_max_pd's semantics (the second operand if either is NaN).
inline double Min(double a, double b) { return a < b ? a : b; }
inline double Max(double a, double b) { return a > b ? a : b; }
inline bool Lt(double a, double b) { return a < b; }
inline bool Le(double a, double b) { return a <= b; }
inline bool Gt(double a, double b) { return a > b; }
inline bool Ordered(double a) { return a == a; }
inline bool Not(bool a) { return !a; }
#if defined(__AVX2__) && defined(__FMA__)
struct V4 {
  __m256d v;
};
struct M4 {
  __m256d m;
};
inline V4 Splat(double x, V4) { return {_mm256_set1_pd(x)}; }
inline V4 operator+(V4 a, V4 b) { return {_mm256_add_pd(a.v, b.v)}; }
inline V4 operator-(V4 a, V4 b) { return {_mm256_sub_pd(a.v, b.v)}; }
inline V4 operator*(V4 a, V4 b) { return {_mm256_mul_pd(a.v, b.v)}; }
inline V4 operator/(V4 a, V4 b) { return {_mm256_div_pd(a.v, b.v)}; }
// 1 / sqrt(a) to a relative 3.7e-4 (vrsqrtps), for 1 < a < 1e38.
inline V4 ApproxInverseSqrt(V4 a) {
  return {_mm256_cvtps_pd(_mm_rsqrt_ps(_mm256_cvtpd_ps(a.v)))};
}
inline V4 Min(V4 a, V4 b) { return {_mm256_min_pd(a.v, b.v)}; }
inline V4 Max(V4 a, V4 b) { return {_mm256_max_pd(a.v, b.v)}; }
inline M4 Lt(V4 a, V4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)}; }
inline M4 Le(V4 a, V4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)}; }
inline M4 Gt(V4 a, V4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
inline M4 Ordered(V4 a) { return {_mm256_cmp_pd(a.v, a.v, _CMP_ORD_Q)}; }
inline M4 operator&(M4 a, M4 b) { return {_mm256_and_pd(a.m, b.m)}; }
inline M4 operator|(M4 a, M4 b) { return {_mm256_or_pd(a.m, b.m)}; }
inline M4 Not(M4 a) { return {_mm256_xor_pd(a.m, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)))}; }
#endif

// The interval test (header comment) of the lines of sight C + t v, t in
// [0, 1], v = (vx, vy, vz), against one candidate: *hidden where the line
// surely enters the solid before t_max, *uncertain where the test can
// neither rule that in nor out (and the exact test must decide).
// (Terms: OcclusionTest::IntervalTerms, private there.)
template <class Terms, class V, class M>
void Classify(const Terms& c, V vx, V vy, V vz, M* hidden, M* uncertain) {
  const auto s = [&](double x) { return Splat(x, vx); };
  const V zero = s(0.0), one = s(1.0);
  const V a = vx * vx + vy * vy + vz * vz;
  // Bounds of 1 / |v| (the approximation's error is below 4e-4; the
  // margins along the line of sight below then still hold).
  const V inv_distance = ApproxInverseSqrt(a);
  const V inv_lo = inv_distance * s(1.0 - 1e-3), inv_hi = inv_distance * s(1.0 + 1e-3);
  const V b = vx * s(c.ux) + vy * s(c.uy) + vz * s(c.uz);  // v . u
  const V w = vx * s(c.wx) + vy * s(c.wy) + vz * s(c.wz);  // v . w_perp
  // h(t) = |w_perp + t v_perp|^2 - (rho + k b t)^2 = A t^2 + B t + C.
  const V quad_a = a - s(c.one_plus_k_sq) * b * b;
  // 1 / b and 1 / (2 A) from one division (an infinity or a NaN where b or
  // A is 0: the former is what the slab needs, the latter leaves the vertex
  // out or the point to the exact test, below).
  const V inv_ab = one / (b * quad_a);
  const V inv_b = quad_a * inv_ab;
  const V half_inv_a = s(0.5) * b * inv_ab;
  // The t where s0 + t b is in the slab grown (shrunk) by the margin.
  const V g0 = s(c.grown_lo) * inv_b, g1 = s(c.grown_hi) * inv_b;
  const V s0 = s(c.shrunk_lo) * inv_b, s1 = s(c.shrunk_hi) * inv_b;
  // h_plus and h_minus: h with rho = r(s0) +- margin, B and C to match. Their
  // minima over an interval are at their vertices clamped into it (h is
  // convex where A > 0).
  const V b_plus = s(2.0) * (w - s(c.k_rho_plus) * b);
  const V b_minus = s(2.0) * (w - s(c.k_rho_minus) * b);
  const V vertex_plus = zero - b_plus * half_inv_a, vertex_minus = zero - b_minus * half_inv_a;
  // Left to the exact test: points within 1 mm of the centre, lines of sight
  // for which h is not convex (steeper than the cone's sides about its axis:
  // rare) and the NaNs of b = 0 or A = 0.
  const M ok = Gt(a, one) & Gt(quad_a, zero) & Ordered(g0) & Ordered(g1) & Ordered(s0) &
               Ordered(s1) & Ordered(vertex_plus) & Ordered(vertex_minus);
  // [0, t_max + margin] and [0, t_max - margin] as fractions of |v| (t_max =
  // |v| - tolerance), the former rounded up, the latter down.
  const V t_far = one - Min(s(c.tolerance_minus_margin) * inv_lo,
                            s(c.tolerance_minus_margin) * inv_hi);
  const V t_near = one - s(c.tolerance_plus_margin) * inv_hi;
  const V lo_v = Max(zero, Min(g0, g1)), hi_v = Min(t_far, Max(g0, g1));
  const V lo_h = Max(zero, Min(s0, s1)), hi_h = Min(t_near, Max(s0, s1));
  const auto h = [&](V quad_b, double quad_c, V t) { return (quad_a * t + quad_b) * t + s(quad_c); };
  // Visible: outside the solid grown by the margin all along [0, t_max + margin].
  const V t_v = Min(Max(vertex_plus, lo_v), hi_v);
  const M visible = ok & (Not(Le(lo_v, hi_v)) | Gt(h(b_plus, c.c_plus, t_v), zero));
  // Hidden: a point inside the solid shrunk by the margin before t_max - margin.
  const V t_h = Min(Max(vertex_minus, lo_h), hi_h);
  *hidden = ok & Le(lo_h, hi_h) & Lt(h(b_minus, c.c_minus, t_h), zero) &
            Gt(s(c.rho_minus) + s(c.k) * b * t_h, zero);
  *uncertain = Not(visible | *hidden);
}

}  // namespace

OcclusionTest::OcclusionTest(const camera::ProjectedBody& body, const camera::Camera& camera,
                             double tolerance_mm, uint64_t targets)
    : center_in_world_(camera.center_in_world()), tolerance_mm_(tolerance_mm), targets_(targets) {
  const int n = static_cast<int>(body.parts.size());
  CONETRACK_CHECK(n <= kMaxParts, "OcclusionTest handles at most {} parts (got {})", kMaxParts, n);
  CONETRACK_CHECK(body.cones.size() == body.parts.size(), "OcclusionTest: {} cones for {} parts",
                  body.cones.size(), n);
  // The parts' boxes and depths as structure of arrays first, padded to a
  // multiple of 4 with boxes that meet nothing: the n^2 pair test below is
  // then a few branch-free comparisons per pair, four pairs at a time with
  // AVX2.
  std::array<double, kMaxParts> min_x, min_y, max_x, max_y, min_depth, max_depth;
  uint64_t in_front = 0;
  for (int p = 0; p < n; ++p) {
    const camera::ProjectedCone& part = body.parts[p];
    const bool usable = part.in_front && !part.bbox.isEmpty();
    in_front |= uint64_t{usable} << p;
    boxes_[p] = Box{part.bbox.min().x(), part.bbox.min().y(), part.bbox.max().x(),
                    part.bbox.max().y(), part.min_depth};
    min_x[p] = part.bbox.min().x();
    min_y[p] = part.bbox.min().y();
    max_x[p] = part.bbox.max().x();
    max_y[p] = part.bbox.max().y();
    min_depth[p] = part.min_depth;
    max_depth[p] = part.max_depth;
  }
  const int padded = std::min(kMaxParts, (n + 3) & ~3);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  for (int p = n; p < padded; ++p) {
    min_x[p] = min_y[p] = min_depth[p] = kInfinity;
    max_x[p] = max_y[p] = -kInfinity;
  }
  uint64_t used = 0;
  for (int p = 0; p < n; ++p) {
    if (!((in_front >> p) & 1) || !((targets >> p) & 1)) continue;
    // Eigen::AlignedBox2d::intersects of non-empty boxes, and the depths.
    uint64_t mask = 0;
    int j = 0;
#if defined(__AVX2__) && defined(__FMA__)
    const __m256d t_min_x = _mm256_set1_pd(min_x[p]), t_max_x = _mm256_set1_pd(max_x[p]);
    const __m256d t_min_y = _mm256_set1_pd(min_y[p]), t_max_y = _mm256_set1_pd(max_y[p]);
    const __m256d t_max_depth = _mm256_set1_pd(max_depth[p]);
    for (; j < padded; j += 4) {
      const __m256d overlap = _mm256_and_pd(
          _mm256_and_pd(_mm256_cmp_pd(_mm256_loadu_pd(&min_x[j]), t_max_x, _CMP_LE_OQ),
                        _mm256_cmp_pd(t_min_x, _mm256_loadu_pd(&max_x[j]), _CMP_LE_OQ)),
          _mm256_and_pd(_mm256_cmp_pd(_mm256_loadu_pd(&min_y[j]), t_max_y, _CMP_LE_OQ),
                        _mm256_cmp_pd(t_min_y, _mm256_loadu_pd(&max_y[j]), _CMP_LE_OQ)));
      const __m256d may_hide = _mm256_and_pd(
          overlap, _mm256_cmp_pd(_mm256_loadu_pd(&min_depth[j]), t_max_depth, _CMP_LT_OQ));
      mask |= uint64_t(_mm256_movemask_pd(may_hide)) << j;
    }
#endif
    for (; j < n; ++j) {
      const bool overlap = (min_x[j] <= max_x[p]) & (min_x[p] <= max_x[j]) &
                           (min_y[j] <= max_y[p]) & (min_y[p] <= max_y[j]);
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
    const double m = kIntervalMarginMm;
    const double rho_plus = oc.r_at_s0 + m, rho_minus = oc.r_at_s0 - m;
    const double w_perp_sq = oc.w_perp.squaredNorm();
    oc.interval = IntervalTerms{oc.u.x(),
                                oc.u.y(),
                                oc.u.z(),
                                oc.w_perp.x(),
                                oc.w_perp.y(),
                                oc.w_perp.z(),
                                1.0 + oc.k * oc.k,
                                oc.k,
                                rho_minus,
                                oc.k * rho_plus,
                                oc.k * rho_minus,
                                w_perp_sq - rho_plus * rho_plus,
                                w_perp_sq - rho_minus * rho_minus,
                                -m - oc.s0,
                                oc.length + m - oc.s0,
                                m - oc.s0,
                                oc.length - m - oc.s0,
                                tolerance_mm_ - m,
                                tolerance_mm_ + m};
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

bool OcclusionTest::Hidden(int part, const Eigen::Vector3d& x_in_world,
                           const Eigen::Vector2d& x_px) const {
  return Hidden(candidates_[part], x_in_world, x_px);
}

bool OcclusionTest::HiddenBy(uint64_t in_box, const Eigen::Vector3d& x_in_world) const {
  const Eigen::Vector3d v = x_in_world - center_in_world_;
  uint64_t exact = 0;  // candidates the interval test leaves undecided
  while (in_box != 0) {
    const int j = std::countr_zero(in_box);
    in_box &= in_box - 1;
    const Occluder& oc = occluders_[j];
    if (oc.degenerate) continue;  // Blocks finds nothing
    bool hidden, uncertain;
    Classify(oc.interval, v.x(), v.y(), v.z(), &hidden, &uncertain);
    if (hidden) return true;
    exact |= uncertain ? uint64_t{1} << j : uint64_t{0};
  }
  return exact != 0 && ExactlyHiddenBy(exact, x_in_world);
}

bool OcclusionTest::ExactlyHiddenBy(uint64_t exact, const Eigen::Vector3d& x_in_world) const {
  const Eigen::Vector3d v = x_in_world - center_in_world_;
  const double a = v.squaredNorm();
  // A point within the tolerance of the centre is never hidden (the interval
  // test cannot find it hidden either: it needs a point of the line of sight
  // before |v| - tolerance - margin).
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

void OcclusionTest::IntervalTest(int j, int n, const double* x, const double* y,
                                 const double* z, const RunBits& in_j, RunBits* hidden,
                                 RunBits* uncertain_bits, uint64_t* uncertain) const {
  const IntervalTerms& terms = occluders_[j].interval;
  const Eigen::Vector3d& c = center_in_world_;
  for (int word = 0; word * 64 < n; ++word) {
    uint64_t active = in_j[word] & ~(*hidden)[word];
    // The groups of four points (aligned) that hold an active one.
    while (active != 0) {
      const int first = std::countr_zero(active) & ~3;
      const int lanes = static_cast<int>((active >> first) & 0xF);
      active &= ~(uint64_t{0xF} << first);
      const int k = 64 * word + first;
      int hidden_lanes = 0, uncertain_lanes = 0;
#if defined(__AVX2__) && defined(__FMA__)
      // Masked loads past n (those lanes are not active).
      const __m256i load =
          _mm256_cmpgt_epi64(_mm256_set1_epi64x(n - k), _mm256_setr_epi64x(0, 1, 2, 3));
      M4 is_hidden, is_uncertain;
      Classify(terms, V4{_mm256_sub_pd(_mm256_maskload_pd(x + k, load), _mm256_set1_pd(c.x()))},
               V4{_mm256_sub_pd(_mm256_maskload_pd(y + k, load), _mm256_set1_pd(c.y()))},
               V4{_mm256_sub_pd(_mm256_maskload_pd(z + k, load), _mm256_set1_pd(c.z()))},
               &is_hidden, &is_uncertain);
      hidden_lanes = _mm256_movemask_pd(is_hidden.m) & lanes;
      uncertain_lanes = _mm256_movemask_pd(is_uncertain.m) & lanes;
#else
      for (int l = 0; l < 4; ++l) {
        if (!((lanes >> l) & 1)) continue;
        bool is_hidden, is_uncertain;
        Classify(terms, x[k + l] - c.x(), y[k + l] - c.y(), z[k + l] - c.z(), &is_hidden,
                 &is_uncertain);
        hidden_lanes |= int{is_hidden} << l;
        uncertain_lanes |= int{is_uncertain} << l;
      }
#endif
      (*hidden)[word] |= uint64_t(hidden_lanes) << first;
      if (uncertain_lanes == 0) continue;  // the common case
      for (int l = 0; l < 4; ++l) {
        if (!((uncertain_lanes >> l) & 1)) continue;
        const bool seen = ((*uncertain_bits)[word] >> (first + l)) & 1;
        uncertain[k + l] = (seen ? uncertain[k + l] : 0) | uint64_t{1} << j;
      }
      (*uncertain_bits)[word] |= uint64_t(uncertain_lanes) << first;
    }
  }
}

void OcclusionTest::HiddenAlong(uint64_t mask, int n, const double* x_px, const double* y_px,
                                double offset_x, double offset_y, const double* depth,
                                const double* x, const double* y, const double* z,
                                uint8_t* hidden) const {
  CONETRACK_CHECK(n >= 0 && n <= kMaxRun, "HiddenAlong takes at most {} points (got {})", kMaxRun,
                  n);
  RunBits hidden_bits{}, uncertain_bits{};
  std::array<uint64_t, kMaxRun> uncertain;  // defined where uncertain_bits has the point
  while (mask != 0) {
    const int j = std::countr_zero(mask);
    mask &= mask - 1;
    if (occluders_[j].degenerate) continue;  // Blocks finds nothing
    // The points in j's box (CandidatesAt's comparisons, operand for
    // operand), as bits.
    const Box box = boxes_[j];
    RunBits in_j;
    for (int word = 0; word * 64 < n; ++word) {
      const int end = std::min(n, 64 * word + 64);
      uint64_t bits = 0;  // in a register, not read-modify-write in memory
      int k = 64 * word;
#if defined(__AVX2__) && defined(__FMA__)
      const __m256d ox = _mm256_set1_pd(offset_x), oy = _mm256_set1_pd(offset_y);
      const __m256d margin = _mm256_set1_pd(kDepthMarginMm);
      const __m256d min_x = _mm256_set1_pd(box.min_x), max_x = _mm256_set1_pd(box.max_x);
      const __m256d min_y = _mm256_set1_pd(box.min_y), max_y = _mm256_set1_pd(box.max_y);
      const __m256d min_depth = _mm256_set1_pd(box.min_depth);
      for (; k + 4 <= end; k += 4) {
        const __m256d px = _mm256_add_pd(_mm256_loadu_pd(x_px + k), ox);
        const __m256d py = _mm256_add_pd(_mm256_loadu_pd(y_px + k), oy);
        const __m256d max_depth = _mm256_add_pd(_mm256_loadu_pd(depth + k), margin);
        const __m256d inside = _mm256_and_pd(
            _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(px, min_x, _CMP_GE_OQ),
                                        _mm256_cmp_pd(px, max_x, _CMP_LE_OQ)),
                          _mm256_and_pd(_mm256_cmp_pd(py, min_y, _CMP_GE_OQ),
                                        _mm256_cmp_pd(py, max_y, _CMP_LE_OQ))),
            _mm256_cmp_pd(min_depth, max_depth, _CMP_LT_OQ));
        bits |= uint64_t(_mm256_movemask_pd(inside)) << (k & 63);
      }
#endif
      for (; k < end; ++k) {
        const double px = x_px[k] + offset_x, py = y_px[k] + offset_y;
        const double max_depth = depth[k] + kDepthMarginMm;
        const bool inside = (px >= box.min_x) & (px <= box.max_x) & (py >= box.min_y) &
                            (py <= box.max_y) & (box.min_depth < max_depth);
        bits |= uint64_t{inside} << (k & 63);
      }
      in_j[word] = bits;
    }
    IntervalTest(j, n, x, y, z, in_j, &hidden_bits, &uncertain_bits, uncertain.data());
  }
  // The exact test where the interval test could not decide (rare).
  for (int word = 0; word * 64 < n; ++word) {
    uint64_t left = uncertain_bits[word] & ~hidden_bits[word];
    while (left != 0) {
      const int k = 64 * word + std::countr_zero(left);
      left &= left - 1;
      if (ExactlyHiddenBy(uncertain[k], Eigen::Vector3d(x[k], y[k], z[k])))
        hidden_bits[word] |= uint64_t{1} << (k & 63);
    }
  }
  for (int k = 0; k < n; ++k) hidden[k] = (hidden_bits[k >> 6] >> (k & 63)) & 1;
}

}  // namespace conetrack::likelihood
