#include "conetrack/likelihood/flow_cue.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

#include "conetrack/core/error.h"
#include "conetrack/likelihood/occlusion.h"

namespace conetrack::likelihood {

namespace {

// One pyramid level of frame t and of frame t - 1 as raw arrays.
struct LevelPair {
  const float* now;
  const float* before;
  size_t now_stride, before_stride;  // floats per row
  int now_cols, before_cols, now_rows, before_rows;
  double scale;  // 1 / 2^l
  bool gather;   // every tap's index y * stride + x of both images fits an int (Bilinear4)
};

// Bilinear sample at (x, y) inside [0, cols - 1] x [0, rows - 1] (weights
// in float).
inline float Bilinear(const float* data, size_t stride, int cols, int rows, double x, double y) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, cols - 1), y1 = std::min(y0 + 1, rows - 1);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  const float* r0 = data + y0 * stride;
  const float* r1 = data + y1 * stride;
  const float top = r0[x0] + ax * (r0[x1] - r0[x0]);
  const float bottom = r1[x0] + ax * (r1[x1] - r1[x0]);
  return top + ay * (bottom - top);
}

#if defined(__AVX2__) && defined(__FMA__)
// Bilinear at four points, lane by lane the same operations (so the same
// floats): the taps gathered at y * stride + x, which must fit an int
// (LevelPair::gather).
inline __m128 Bilinear4(const float* data, int stride, int cols, int rows, __m256d x, __m256d y) {
  const __m128i one = _mm_set1_epi32(1);
  const __m128i x0 = _mm256_cvttpd_epi32(x), y0 = _mm256_cvttpd_epi32(y);
  const __m128i x1 = _mm_min_epi32(_mm_add_epi32(x0, one), _mm_set1_epi32(cols - 1));
  const __m128i y1 = _mm_min_epi32(_mm_add_epi32(y0, one), _mm_set1_epi32(rows - 1));
  const __m128 ax = _mm256_cvtpd_ps(_mm256_sub_pd(x, _mm256_cvtepi32_pd(x0)));
  const __m128 ay = _mm256_cvtpd_ps(_mm256_sub_pd(y, _mm256_cvtepi32_pd(y0)));
  const __m128i r0 = _mm_mullo_epi32(y0, _mm_set1_epi32(stride));
  const __m128i r1 = _mm_mullo_epi32(y1, _mm_set1_epi32(stride));
  const __m128 p00 = _mm_i32gather_ps(data, _mm_add_epi32(r0, x0), 4);
  const __m128 p01 = _mm_i32gather_ps(data, _mm_add_epi32(r0, x1), 4);
  const __m128 p10 = _mm_i32gather_ps(data, _mm_add_epi32(r1, x0), 4);
  const __m128 p11 = _mm_i32gather_ps(data, _mm_add_epi32(r1, x1), 4);
  // Bilinear's expressions on four lanes (GCC contracts them as there).
  const __m128 top = p00 + ax * (p01 - p00);
  const __m128 bottom = p10 + ax * (p11 - p10);
  return top + ay * (bottom - top);
}
#endif

// A camera-frame point's pixel; false when it is not in front of the camera
// (Camera::Project's test). Without distortion the pinhole formula inline.
struct Projector {
  const camera::Camera& camera;
  double fx, fy, cx, cy;
  bool distortion;
  explicit Projector(const camera::Camera& c)
      : camera(c), fx(c.fx()), fy(c.fy()), cx(c.cx()), cy(c.cy()), distortion(c.has_distortion()) {}
  bool operator()(const Eigen::Vector3d& x_in_cam, double* u, double* v) const {
    if (!(x_in_cam.z() > camera::Camera::kMinDepth)) return false;
    if (distortion) {
      const Eigen::Vector2d px = camera.ProjectFromCam(x_in_cam);
      *u = px.x();
      *v = px.y();
    } else {
      const double inv_z = 1.0 / x_in_cam.z();
      *u = fx * (x_in_cam.x() * inv_z) + cx;
      *v = fy * (x_in_cam.y() * inv_z) + cy;
    }
    return true;
  }
};

// The sample points of a run of axial positions of one part that are in
// front of the camera and inside every level at t, in the order of the
// points (axial, lateral): at most OcclusionTest::kMaxRun, so that one
// HiddenAlong call tests them all.
struct Run {
  static constexpr int kMaxPoints = OcclusionTest::kMaxRun;
  int size = 0;
  std::array<double, kMaxPoints> u, v, depth;  // level-0 pixel and camera depth at t
  std::array<double, kMaxPoints> x, y, z;      // the world point (for the occlusion test)
  std::array<double, kMaxPoints> before_x, before_y, before_z;  // camera point at t - 1
  std::array<uint8_t, kMaxPoints> hidden;
  std::array<double, kMaxPoints> before_u, before_v;  // level-0 pixel at t - 1 (KeepSeenBefore)
};

// What VisitSamples needs of the frames, the camera and the lateral grid.
struct Sampling {
  const Projector& project;
  double max_u, max_v;  // the level-0 box inside every level
  const Eigen::Vector3d& center;
  const Eigen::Isometry3d& cam_from_world;
  const Eigen::Matrix3d& cam_from_world_r;
  int lateral;
  const std::array<double, FlowCueOptions::kMaxLateral>& side;  // a_j
  const std::array<double, FlowCueOptions::kMaxLateral>& view;  // sqrt(1 - a_j^2)
  bool inside(double u, double v) const { return u >= 0 && v >= 0 && u <= max_u && v <= max_v; }
};

#if !(defined(__AVX2__) && defined(__FMA__))
// Appends to *run the points of axial position s of `cone` (the points c +
// r (a_j e_side + b_j e_view) of the header comment) in front of the camera
// and inside every level at t; with `world`, their world points too.
void AddAxialPosition(const Sampling& g, const body::TruncatedCone& cone, const Eigen::Vector3d& u,
                      const Eigen::Vector3d& axis, double s,
                      const Eigen::Isometry3d& previous_cam_from_world,
                      const Eigen::Matrix3d& previous_r, bool world, Run* run) {
  const Eigen::Vector3d on_axis = cone.proximal + s * axis;
  const double radius = cone.radius_proximal + s * (cone.radius_distal - cone.radius_proximal);
  Eigen::Vector3d e_view = g.center - on_axis;
  e_view -= e_view.dot(u) * u;
  const double norm = e_view.norm();
  if (!(norm > 0)) return;  // the camera on the axis line (no boundaries, excluded above)
  e_view /= norm;
  const Eigen::Vector3d side_in_world = radius * u.cross(e_view);
  const Eigen::Vector3d view_in_world = radius * e_view;
  const Eigen::Vector3d c_now = g.cam_from_world * on_axis;
  const Eigen::Vector3d side_now = g.cam_from_world_r * side_in_world;
  const Eigen::Vector3d view_now = g.cam_from_world_r * view_in_world;
  const Eigen::Vector3d c_before = previous_cam_from_world * on_axis;
  const Eigen::Vector3d side_before = previous_r * side_in_world;
  const Eigen::Vector3d view_before = previous_r * view_in_world;
  for (int j = 0; j < g.lateral; ++j) {
    const Eigen::Vector3d x_now = c_now + g.side[j] * side_now + g.view[j] * view_now;
    double u0, v0;
    if (!g.project(x_now, &u0, &v0) || !g.inside(u0, v0)) continue;
    const int i = run->size++;
    run->u[i] = u0;
    run->v[i] = v0;
    run->depth[i] = x_now.z();
    if (world) {
      const Eigen::Vector3d x_in_world =
          on_axis + g.side[j] * side_in_world + g.view[j] * view_in_world;
      run->x[i] = x_in_world.x();
      run->y[i] = x_in_world.y();
      run->z[i] = x_in_world.z();
    }
    const Eigen::Vector3d x_before = c_before + g.side[j] * side_before + g.view[j] * view_before;
    run->before_x[i] = x_before.x();
    run->before_y[i] = x_before.y();
    run->before_z[i] = x_before.z();
  }
}
#endif

#if defined(__AVX2__) && defined(__FMA__)
// Four lanes of a 3-vector (four axial positions).
struct Lanes3 {
  __m256d x, y, z;
};

Lanes3 Broadcast(const Eigen::Vector3d& a) {
  return {_mm256_set1_pd(a.x()), _mm256_set1_pd(a.y()), _mm256_set1_pd(a.z())};
}

// a * b rounded, kept out of GCC's contraction into the addition it feeds.
// The lanes below repeat, operation for operation, what GCC 12 made of the
// scalar AddAxialPosition with AVX2 and FMA (the build before them, so the
// scores stay the same doubles): there these products are rounded (its x
// and y terms go in pairs through vmulpd and are added unfused).
inline __m256d RoundedProduct(__m256d a, __m256d b) {
  __m256d p = _mm256_mul_pd(a, b);
  asm("" : "+x"(p));
  return p;
}

// A 3 x 3 matrix (m[3 r + c]) and the rows of an isometry's 4 x 4 matrix but
// the last (m[4 r + c]), each entry broadcast: once per part, not per lane
// group.
struct RotationLanes {
  __m256d m[9];
};
struct IsometryLanes {
  __m256d m[12];
};
RotationLanes RotationLanesOf(const Eigen::Matrix3d& m) {
  RotationLanes out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.m[3 * r + c] = _mm256_set1_pd(m(r, c));
  return out;
}
IsometryLanes IsometryLanesOf(const Eigen::Isometry3d& t) {
  IsometryLanes out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) out.m[4 * r + c] = _mm256_set1_pd(t.matrix()(r, c));
  return out;
}

// m * w lane by lane, with the fused multiply-adds of Eigen's 3 x 3 product
// as GCC compiled it in AddAxialPosition (rows x and y column by column,
// row z from its middle column).
Lanes3 RotatedLanes(const RotationLanes& rotation, const Lanes3& w) {
  const auto& m = rotation.m;
  const auto row_xy = [&](int r) {
    return _mm256_fmadd_pd(m[3 * r + 2], w.z,
                           _mm256_fmadd_pd(m[3 * r + 1], w.y, _mm256_mul_pd(m[3 * r], w.x)));
  };
  const __m256d z =
      _mm256_fmadd_pd(m[6], w.x, _mm256_fmadd_pd(m[8], w.z, _mm256_mul_pd(m[7], w.y)));
  return {row_xy(0), row_xy(1), z};
}

// t * x lane by lane, as Eigen's Isometry3d product (the 4 x 4 matrix times
// (x, 1) column by column; the last column's product by 1 is exact).
Lanes3 TransformedLanes(const IsometryLanes& t, const Lanes3& x) {
  const auto& m = t.m;
  const auto row = [&](int r) {
    const __m256d linear = _mm256_fmadd_pd(
        m[4 * r + 2], x.z, _mm256_fmadd_pd(m[4 * r + 1], x.y, _mm256_mul_pd(m[4 * r], x.x)));
    return _mm256_add_pd(linear, m[4 * r + 3]);
  };
  return {row(0), row(1), row(2)};
}

Lanes3 Scaled(__m256d a, const Lanes3& v) {
  return {_mm256_mul_pd(a, v.x), _mm256_mul_pd(a, v.y), _mm256_mul_pd(a, v.z)};
}

// fma(b, w, fma(a, v, c)) coordinate by coordinate: a lateral point from
// its axial position's three vectors.
Lanes3 LateralPoint(__m256d a, __m256d b, const Lanes3& c, const Lanes3& v, const Lanes3& w) {
  return {_mm256_fmadd_pd(b, w.x, _mm256_fmadd_pd(a, v.x, c.x)),
          _mm256_fmadd_pd(b, w.y, _mm256_fmadd_pd(a, v.y, c.y)),
          _mm256_fmadd_pd(b, w.z, _mm256_fmadd_pd(a, v.z, c.z))};
}

// AddAxialPosition's vectors of four axial positions at once (s per lane),
// each lane the same doubles as the scalar code's (RoundedProduct).
struct AxialFrames4 {
  Lanes3 on_axis, side_in_world, view_in_world;
  Lanes3 c_now, side_now, view_now, c_before, side_before, view_before;
  int valid;  // bit i: lane i's e_view has a norm > 0
};

// What AxialFramesOf takes of a part and the camera, broadcast.
struct PartLanes {
  Lanes3 u, axis, proximal, center;
  __m256d radius_slope, radius_proximal;  // radius_distal - radius_proximal; radius_proximal
  IsometryLanes now, before;              // cam_from_world and the part's at t - 1
  RotationLanes now_r, before_r;          // their linear parts
};

PartLanes PartLanesOf(const Sampling& g, const body::TruncatedCone& cone, const Eigen::Vector3d& u,
                      const Eigen::Vector3d& axis, const Eigen::Isometry3d& previous_cam_from_world,
                      const Eigen::Matrix3d& previous_r) {
  return {Broadcast(u),
          Broadcast(axis),
          Broadcast(cone.proximal),
          Broadcast(g.center),
          _mm256_set1_pd(cone.radius_distal - cone.radius_proximal),
          _mm256_set1_pd(cone.radius_proximal),
          IsometryLanesOf(g.cam_from_world),
          IsometryLanesOf(previous_cam_from_world),
          RotationLanesOf(g.cam_from_world_r),
          RotationLanesOf(previous_r)};
}

AxialFrames4 AxialFramesOf(const PartLanes& part, __m256d s) {
  const Lanes3 &u = part.u, &a = part.axis, &p = part.proximal, &center = part.center;
  AxialFrames4 f;
  f.on_axis = {_mm256_fmadd_pd(s, a.x, p.x), _mm256_fmadd_pd(s, a.y, p.y),
               _mm256_fmadd_pd(s, a.z, p.z)};
  const __m256d radius = _mm256_fmadd_pd(s, part.radius_slope, part.radius_proximal);
  Lanes3 e = {_mm256_sub_pd(center.x, f.on_axis.x), _mm256_sub_pd(center.y, f.on_axis.y),
              _mm256_sub_pd(center.z, f.on_axis.z)};
  const __m256d dot =
      _mm256_fmadd_pd(e.z, u.z, _mm256_add_pd(RoundedProduct(e.x, u.x), RoundedProduct(e.y, u.y)));
  e = {_mm256_fnmadd_pd(dot, u.x, e.x), _mm256_fnmadd_pd(dot, u.y, e.y),
       _mm256_fnmadd_pd(dot, u.z, e.z)};
  const __m256d norm = _mm256_sqrt_pd(
      _mm256_fmadd_pd(e.z, e.z, _mm256_add_pd(RoundedProduct(e.x, e.x), RoundedProduct(e.y, e.y))));
  f.valid = _mm256_movemask_pd(_mm256_cmp_pd(norm, _mm256_setzero_pd(), _CMP_GT_OQ));
  e = {_mm256_div_pd(e.x, norm), _mm256_div_pd(e.y, norm), _mm256_div_pd(e.z, norm)};
  // u x e_view, each coordinate's first product fused (Eigen's cross).
  const Lanes3 cross = {_mm256_fmsub_pd(u.y, e.z, _mm256_mul_pd(u.z, e.y)),
                        _mm256_fmsub_pd(u.z, e.x, _mm256_mul_pd(u.x, e.z)),
                        _mm256_fmsub_pd(u.x, e.y, _mm256_mul_pd(u.y, e.x))};
  f.side_in_world = Scaled(radius, cross);
  f.view_in_world = Scaled(radius, e);
  f.c_now = TransformedLanes(part.now, f.on_axis);
  f.side_now = RotatedLanes(part.now_r, f.side_in_world);
  f.view_now = RotatedLanes(part.now_r, f.view_in_world);
  f.c_before = TransformedLanes(part.before, f.on_axis);
  f.side_before = RotatedLanes(part.before_r, f.side_in_world);
  f.view_before = RotatedLanes(part.before_r, f.view_in_world);
  return f;
}

// Projector's pinhole formula and Sampling::inside on four camera points
// (the same doubles lane by lane): their pixels to u[0..3] and v[0..3];
// returns bit i set where point i is in front of the camera and inside.
int PinholeInside(const Sampling& g, const Lanes3& x, double* u, double* v) {
  const __m256d inv_z = _mm256_div_pd(_mm256_set1_pd(1.0), x.z);
  const __m256d u0 = _mm256_fmadd_pd(_mm256_mul_pd(x.x, inv_z), _mm256_set1_pd(g.project.fx),
                                     _mm256_set1_pd(g.project.cx));
  const __m256d v0 = _mm256_fmadd_pd(_mm256_mul_pd(x.y, inv_z), _mm256_set1_pd(g.project.fy),
                                     _mm256_set1_pd(g.project.cy));
  const __m256d zero = _mm256_setzero_pd();
  const __m256d in_front =
      _mm256_cmp_pd(x.z, _mm256_set1_pd(camera::Camera::kMinDepth), _CMP_GT_OQ);
  const __m256d inside = _mm256_and_pd(
      _mm256_and_pd(_mm256_cmp_pd(u0, zero, _CMP_GE_OQ), _mm256_cmp_pd(v0, zero, _CMP_GE_OQ)),
      _mm256_and_pd(_mm256_cmp_pd(u0, _mm256_set1_pd(g.max_u), _CMP_LE_OQ),
                    _mm256_cmp_pd(v0, _mm256_set1_pd(g.max_v), _CMP_LE_OQ)));
  _mm256_storeu_pd(u, u0);
  _mm256_storeu_pd(v, v0);
  return _mm256_movemask_pd(_mm256_and_pd(in_front, inside));
}

// The points of the first `count` lanes of f, every lateral point of a lane
// (AddAxialPosition's of each), lateral point by lateral point four lanes at
// a time, kept in the order (lane, lateral).
class LateralPoints4 {
 public:
  LateralPoints4(const Sampling& g, const AxialFrames4& f, bool world) {
    for (int j = 0; j < g.lateral; ++j) Compute(g, f, j, world);
  }
  // Appends the points kept to *run.
  void AppendTo(const Sampling& g, const AxialFrames4& f, int count, bool world, Run* run) const {
    for (int lane = 0; lane < count; ++lane) {
      if (!((f.valid >> lane) & 1)) continue;
      for (int j = 0; j < g.lateral; ++j) {
        if (!((keep_[j] >> lane) & 1)) continue;
        const int i = run->size++;
        run->u[i] = u_[j][lane];
        run->v[i] = v_[j][lane];
        run->depth[i] = depth_[j][lane];
        if (world) {
          run->x[i] = x_[j][lane];
          run->y[i] = y_[j][lane];
          run->z[i] = z_[j][lane];
        }
        run->before_x[i] = before_x_[j][lane];
        run->before_y[i] = before_y_[j][lane];
        run->before_z[i] = before_z_[j][lane];
      }
    }
  }

 private:
  void Compute(const Sampling& g, const AxialFrames4& f, int j, bool world) {
    const __m256d a = _mm256_set1_pd(g.side[j]), b = _mm256_set1_pd(g.view[j]);
    const Lanes3 now = LateralPoint(a, b, f.c_now, f.side_now, f.view_now);
    _mm256_storeu_pd(depth_[j], now.z);
    if (g.project.distortion) {
      alignas(32) double x[4], y[4];
      _mm256_store_pd(x, now.x);
      _mm256_store_pd(y, now.y);
      keep_[j] = 0;
      for (int lane = 0; lane < 4; ++lane) {
        double u0, v0;
        if (!g.project(Eigen::Vector3d(x[lane], y[lane], depth_[j][lane]), &u0, &v0) ||
            !g.inside(u0, v0))
          continue;
        u_[j][lane] = u0;
        v_[j][lane] = v0;
        keep_[j] |= 1 << lane;
      }
    } else {
      keep_[j] = PinholeInside(g, now, u_[j], v_[j]);
    }
    if (world) {
      const Lanes3 x = LateralPoint(a, b, f.on_axis, f.side_in_world, f.view_in_world);
      _mm256_storeu_pd(x_[j], x.x);
      _mm256_storeu_pd(y_[j], x.y);
      _mm256_storeu_pd(z_[j], x.z);
    }
    const Lanes3 before = LateralPoint(a, b, f.c_before, f.side_before, f.view_before);
    _mm256_storeu_pd(before_x_[j], before.x);
    _mm256_storeu_pd(before_y_[j], before.y);
    _mm256_storeu_pd(before_z_[j], before.z);
  }

  static constexpr int kMax = FlowCueOptions::kMaxLateral;
  std::array<int, kMax> keep_;  // bit lane: the point is in front and inside every level at t
  double u_[kMax][4], v_[kMax][4], depth_[kMax][4];
  double x_[kMax][4], y_[kMax][4], z_[kMax][4];
  double before_x_[kMax][4], before_y_[kMax][4], before_z_[kMax][4];
};
#endif

// Appends to *run the points of the axial positions first .. end - 1 of n
// (AddAxialPosition's, in its order); with AVX2 four positions at a time.
void AddAxialPositions(const Sampling& g, const body::TruncatedCone& cone, const Eigen::Vector3d& u,
                       const Eigen::Vector3d& axis, int n, int first, int end,
                       const Eigen::Isometry3d& previous_cam_from_world,
                       const Eigen::Matrix3d& previous_r, bool world, Run* run) {
#if defined(__AVX2__) && defined(__FMA__)
  const PartLanes part = PartLanesOf(g, cone, u, axis, previous_cam_from_world, previous_r);
  for (int k = first; k < end; k += 4) {
    // The lanes past `end` repeat its last position (computed, not kept).
    alignas(32) double s[4];
    for (int lane = 0; lane < 4; ++lane) s[lane] = (std::min(k + lane, end - 1) + 0.5) / n;
    const AxialFrames4 frames = AxialFramesOf(part, _mm256_load_pd(s));
    const LateralPoints4 points(g, frames, world);
    points.AppendTo(g, frames, std::min(4, end - k), world, run);
  }
#else
  for (int k = first; k < end; ++k)
    AddAxialPosition(g, cone, u, axis, (k + 0.5) / n, previous_cam_from_world, previous_r, world,
                     run);
#endif
}

// Moves the points of *run that are not hidden (with `occlusion`) and whose
// camera point at t - 1 is in front of the camera and inside every level to
// the front of run->u and run->v, in their order, with their pixels at t - 1
// in run->before_u and before_v; returns their number.
// Without distortion, with AVX2 four points at a time (PinholeInside).
int KeepSeenBefore(const Sampling& g, bool occlusion, Run* run) {
  int kept = 0, i = 0;
#if defined(__AVX2__) && defined(__FMA__)
  if (!g.project.distortion) {
    for (; i + 4 <= run->size; i += 4) {
      const Lanes3 x_before = {_mm256_loadu_pd(&run->before_x[i]),
                               _mm256_loadu_pd(&run->before_y[i]),
                               _mm256_loadu_pd(&run->before_z[i])};
      double u1[4], v1[4];
      int keep = PinholeInside(g, x_before, u1, v1);
      if (occlusion)
        for (int lane = 0; lane < 4; ++lane) keep &= ~(run->hidden[i + lane] << lane);
      // kept <= i: the points moved down were read already.
      for (int lane = 0; lane < 4; ++lane) {
        if (!((keep >> lane) & 1)) continue;
        run->u[kept] = run->u[i + lane];
        run->v[kept] = run->v[i + lane];
        run->before_u[kept] = u1[lane];
        run->before_v[kept] = v1[lane];
        ++kept;
      }
    }
  }
#endif
  for (; i < run->size; ++i) {
    if (occlusion && run->hidden[i]) continue;
    double u1, v1;
    const Eigen::Vector3d x_before(run->before_x[i], run->before_y[i], run->before_z[i]);
    if (!g.project(x_before, &u1, &v1) || !g.inside(u1, v1)) continue;
    run->u[kept] = run->u[i];
    run->v[kept] = run->v[i];
    run->before_u[kept] = u1;
    run->before_v[kept] = v1;
    ++kept;
  }
  return kept;
}

// d[i] = I_t,l(x_i / 2^l) - I_{t-1},l(x'_i / 2^l) for the points i < n whose
// level-0 pixels are (u0, v0) at t and (u1, v1) at t - 1, all inside the
// level; with AVX2 four points at a time (Bilinear4).
void LevelDifferences(const LevelPair& level, int n, const double* u0, const double* v0,
                      const double* u1, const double* v1, float* d) {
  int i = 0;
#if defined(__AVX2__) && defined(__FMA__)
  if (level.gather) {
    const __m256d scale = _mm256_set1_pd(level.scale);
    const int now_stride = static_cast<int>(level.now_stride);
    const int before_stride = static_cast<int>(level.before_stride);
    for (; i + 4 <= n; i += 4) {
      const __m128 now = Bilinear4(level.now, now_stride, level.now_cols, level.now_rows,
                                   _mm256_mul_pd(_mm256_loadu_pd(u0 + i), scale),
                                   _mm256_mul_pd(_mm256_loadu_pd(v0 + i), scale));
      const __m128 before =
          Bilinear4(level.before, before_stride, level.before_cols, level.before_rows,
                    _mm256_mul_pd(_mm256_loadu_pd(u1 + i), scale),
                    _mm256_mul_pd(_mm256_loadu_pd(v1 + i), scale));
      _mm_storeu_ps(d + i, now - before);
    }
  }
#endif
  for (; i < n; ++i)
    d[i] = Bilinear(level.now, level.now_stride, level.now_cols, level.now_rows,
                    u0[i] * level.scale, v0[i] * level.scale) -
           Bilinear(level.before, level.before_stride, level.before_cols, level.before_rows,
                    u1[i] * level.scale, v1[i] * level.scale);
}

// Calls on_point(d) with the differences d[0 .. num_levels - 1] of every
// kept sample point of the header comment (the points in a fixed order:
// parts, axial, lateral); returns the number of points. Requires a previous
// body and num_levels levels of both frames.
//
// The points of an axial position are c + r (a_j e_side + b_j e_view), so
// their camera coordinates at t are R c + t + a_j (r R e_side) + b_j (r R
// e_view), and at t - 1 the same with the part's cam_from_world *
// world_from_part_{t-1} * part_from_world_t: three camera-frame vectors per
// axial position and per frame, a few multiply-adds per point. The world
// point itself is needed only by the occlusion test. A point is inside
// every level iff its level-0 pixel is inside [0, min_l 2^l (cols_l - 1)] x
// [0, min_l 2^l (rows_l - 1)] (multiplying by 2^l is exact), one test for
// all levels. A part's points go in runs of whole axial positions (Run),
// each in three passes: the points at t, then which are hidden
// (OcclusionTest::HiddenAlong, one call per run, the same answers as
// HiddenBy point by point), then the points at t - 1 and the differences.
template <class OnPoint>
int VisitSamples(const FlowCueOptions& options, int num_levels, const CueContext& context,
                 const OcclusionTest& occlusion, OnPoint&& on_point) {
  const camera::Camera& camera = context.camera;
  const camera::ProjectedBody& body = context.body;
  const camera::ProjectedBody& previous = *context.previous;
  const image::FrameFeatures& frame = context.frame;
  CONETRACK_CHECK(num_levels >= 1 && num_levels <= FlowCue::kMaxLevels, "flow cue: {} levels",
                  num_levels);
  CONETRACK_CHECK(
      body.world_from_part.size() == body.parts.size() && body.cones.size() == body.parts.size(),
      "flow cue: the projected body has {} parts, {} poses and {} cones", body.parts.size(),
      body.world_from_part.size(), body.cones.size());
  std::array<LevelPair, FlowCue::kMaxLevels> levels;
  double max_u = std::numeric_limits<double>::infinity(), max_v = max_u;
  for (int l = 0; l < num_levels; ++l) {
    const cv::Mat& now = frame.levels[l];
    const cv::Mat& before = frame.previous_levels[l];
    CONETRACK_CHECK(
        now.type() == CV_32FC1 && before.type() == CV_32FC1 && !now.empty() && !before.empty(),
        "flow cue: pyramid level {} is not a CV_32FC1 image of both frames", l);
    constexpr double kMaxIndex = std::numeric_limits<int>::max();
    const bool gather = double(now.rows) * double(now.step1()) <= kMaxIndex &&
                        double(before.rows) * double(before.step1()) <= kMaxIndex;
    levels[l] = {now.ptr<float>(0),
                 before.ptr<float>(0),
                 now.step1(),
                 before.step1(),
                 now.cols,
                 before.cols,
                 now.rows,
                 before.rows,
                 std::ldexp(1.0, -l),
                 gather};
    max_u =
        std::min(max_u, std::ldexp(static_cast<double>(std::min(now.cols, before.cols) - 1), l));
    max_v =
        std::min(max_v, std::ldexp(static_cast<double>(std::min(now.rows, before.rows) - 1), l));
  }
  const Projector project(camera);
  const Eigen::Vector3d center = camera.center_in_world();
  const Eigen::Isometry3d& cam_from_world = camera.cam_from_world();
  const Eigen::Matrix3d cam_from_world_r = cam_from_world.linear();
  const int lateral = options.lateral;
  std::array<double, FlowCueOptions::kMaxLateral> side{}, view{};  // a_j and sqrt(1 - a_j^2)
  for (int j = 0; j < lateral; ++j) {
    side[j] = (2.0 * j + 1.0) / lateral - 1.0;
    view[j] = std::sqrt(std::max(0.0, 1.0 - side[j] * side[j]));
  }
  const Sampling sampling{project,          max_u,   max_v, center, cam_from_world,
                          cam_from_world_r, lateral, side,  view};
  // Whole axial positions per run (lateral <= kMaxLateral = 16, so at least 16).
  const int positions_per_run = Run::kMaxPoints / lateral;
  Run run;
  std::array<std::array<float, Run::kMaxPoints>, FlowCue::kMaxLevels> differences;
  std::array<float, FlowCue::kMaxLevels> d;
  int num_points = 0;
  const int num_parts = std::min(static_cast<int>(body.parts.size()),
                                 static_cast<int>(previous.world_from_part.size()));
  for (int p = 0; p < num_parts; ++p) {
    const camera::ProjectedCone& part = body.parts[p];
    if (!part.in_front || !part.has_boundaries || !((context.parts >> p) & 1)) continue;
    const body::TruncatedCone& cone = body.cones[p];
    const uint64_t candidates = options.occlusion ? occlusion.Candidates(p) : 0;
    // x' = world_from_part_{t-1} * part_from_world_t * x, in the camera.
    const Eigen::Isometry3d previous_cam_from_world =
        cam_from_world * (previous.world_from_part[p] * body.world_from_part[p].inverse());
    const Eigen::Matrix3d previous_r = previous_cam_from_world.linear();
    const double length_px = (part.axis_end_px - part.axis_start_px).norm();
    const int n = std::clamp(static_cast<int>(std::lround(length_px / options.sample_spacing_px)),
                             options.min_samples_per_axis, options.max_samples_per_axis);
    const Eigen::Vector3d axis = cone.distal - cone.proximal;
    const double length = axis.norm();
    if (!(length > 0)) continue;
    const Eigen::Vector3d u = axis / length;
    for (int first = 0; first < n; first += positions_per_run) {
      run.size = 0;
      const int end = std::min(n, first + positions_per_run);
      AddAxialPositions(sampling, cone, u, axis, n, first, end, previous_cam_from_world, previous_r,
                        candidates != 0, &run);
      if (candidates != 0)
        occlusion.HiddenAlong(candidates, run.size, run.u.data(), run.v.data(), 0.0, 0.0,
                              run.depth.data(), run.x.data(), run.y.data(), run.z.data(),
                              run.hidden.data());
      const int kept = KeepSeenBefore(sampling, candidates != 0, &run);
      for (int l = 0; l < num_levels; ++l)
        LevelDifferences(levels[l], kept, run.u.data(), run.v.data(), run.before_u.data(),
                         run.before_v.data(), differences[l].data());
      for (int i = 0; i < kept; ++i) {
        for (int l = 0; l < num_levels; ++l) d[l] = differences[l][i];
        ++num_points;
        on_point(d);
      }
    }
  }
  return num_points;
}

// Whether the context has what the cue compares: a previous body and the
// pyramids of both frames.
bool HasMotion(const CueContext& context, int num_levels) {
  return context.previous != nullptr &&
         static_cast<int>(context.frame.levels.size()) >= num_levels &&
         static_cast<int>(context.frame.previous_levels.size()) >= num_levels;
}

}  // namespace

void FlowCueOptions::VisitFields(OptionVisitor& v) {
  v.Number("sample_spacing_px", &sample_spacing_px, Range::Above(0),
           "Spacing of the points along an axis (px)");
  v.Integer("min_samples_per_axis", &min_samples_per_axis, Range::Closed(1, 64),
            "Fewest points along an axis");
  v.Integer("max_samples_per_axis", &max_samples_per_axis, Range::Closed(1, 64),
            "Most points along an axis");
  v.Integer("lateral", &lateral, Range::Closed(1, kMaxLateral), "Points across a limb");
  BoolField(v, "occlusion", &occlusion, "Leave out points hidden by other parts");
  v.Number("occlusion_tolerance_mm", &occlusion_tolerance_mm, Range::AtLeast(0),
           "Depth tolerance of the occlusion test (mm)");
  v.Number("table_step", &table_step, Range::Above(0),
           "Step of the learned model's lookup tables (grey levels)");
}

void FlowCueOptions::Check() const {
  CheckFieldsOf(*this, "flow cue");
  if (min_samples_per_axis > max_samples_per_axis)
    throw InputError(fmt::format(
        "flow cue: samples per axis must satisfy 1 <= min <= max <= 64 (got min {}, max {})",
        min_samples_per_axis, max_samples_per_axis));
}

FlowCue::FlowCue(const FlowCueOptions& options, std::shared_ptr<const LikelihoodModel> model)
    : options_(options), model_(std::move(model)) {
  options_.Check();
  if (model_ == nullptr)
    throw InputError("flow cue: needs a learned likelihood model (--likelihood-model)");
  const std::vector<double> scales = model_->Scales("flow");
  if (scales.empty()) throw InputError("flow cue: the likelihood model has no flow histograms");
  if (static_cast<int>(scales.size()) > kMaxLevels)
    throw InputError(fmt::format("flow cue: the likelihood model has {} flow levels (at most {})",
                                 scales.size(), kMaxLevels));
  for (std::size_t l = 0; l < scales.size(); ++l) {
    if (std::abs(scales[l] - static_cast<double>(l)) > 1e-9)
      throw InputError(fmt::format(
          "flow cue: the flow histograms must be of pyramid levels 0, 1, ..., {} (level {} is {})",
          scales.size() - 1, l, scales[l]));
  }
  for (double scale : scales) {
    const CueHistogram& h = *model_->Find("flow", scale);
    const double entries = (h.bin_edges.back() - h.bin_edges.front()) / options_.table_step + 1;
    if (!(entries <= (1 << 16)))
      throw InputError(fmt::format(
          "flow cue: table_step {} is too fine for the flow histogram of level {} (range [{}, {}])",
          options_.table_step, scale, h.bin_edges.front(), h.bin_edges.back()));
    tables_.emplace_back(h, options_.table_step);
  }
}

void FlowCue::AddFeatureNeeds(image::FeatureOptions* options) const {
  Cue::AddFeatureNeeds(options);
  options->pyramid_levels = std::max(options->pyramid_levels, NumLevels());
}

CueScore FlowCue::Score(const CueContext& context) const {
  const int num_levels = NumLevels();
  if (!HasMotion(context, num_levels)) return CueScore{};
  double sum = 0;
  const int num_points = WithOcclusionTest(
      context, options_.occlusion_tolerance_mm, [&](const OcclusionTest& occlusion) {
        return VisitSamples(options_, num_levels, context, occlusion,
                            [&](const std::array<float, kMaxLevels>& d) {
                              for (int l = 0; l < num_levels; ++l) sum += tables_[l].At(d[l]);
                            });
      });
  return CueScore{sum, num_points * num_levels};
}

std::vector<std::vector<float>> FlowCue::Responses(const CueContext& context) const {
  const int num_levels = NumLevels();
  std::vector<std::vector<float>> out(num_levels);
  if (!HasMotion(context, num_levels)) return out;
  WithOcclusionTest(context, options_.occlusion_tolerance_mm, [&](const OcclusionTest& occlusion) {
    return VisitSamples(options_, num_levels, context, occlusion,
                        [&](const std::array<float, kMaxLevels>& d) {
                          for (int l = 0; l < num_levels; ++l) out[l].push_back(d[l]);
                        });
  });
  return out;
}

}  // namespace conetrack::likelihood
