#include "conetrack/camera/cone_projection.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/core/math.h"
#include "conetrack/core/random.h"
#include "conetrack/core/rotation.h"
#include "testing/body_fixtures.h"

namespace conetrack::camera {
namespace {

using body::TruncatedCone;

Camera MakeCamera(const Eigen::Isometry3d& cam_from_world, bool distorted = false) {
  Eigen::Matrix3d K;
  K << 800, 0, 319.5, 0, 780, 239.5, 0, 0, 1;
  Eigen::VectorXd d;
  if (distorted) {
    d.resize(5);
    d << -0.25, 0.08, 0.002, -0.001, -0.01;
  }
  return Camera(640, 480, K, d, cam_from_world);
}

Eigen::Vector3d RandomUnit(Rng& rng) {
  return Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
}

TruncatedCone MakeCone(const Eigen::Vector3d& proximal, const Eigen::Vector3d& axis, double length,
                       double r0, double r1) {
  TruncatedCone cone;
  cone.proximal = proximal;
  cone.distal = proximal + length * axis.normalized();
  cone.radius_proximal = r0;
  cone.radius_distal = r1;
  return cone;
}

// Dense samples of the solid's surface: the side (around x along) and both
// end discs (rings x angles), projected. The cone must be in front.
struct Samples {
  std::vector<Eigen::Vector2d> side_px;  // side surface
  std::vector<Eigen::Vector2d> all_px;   // side and discs
};

Samples SampleSurface(const Camera& camera, const TruncatedCone& cone, int around = 2000,
                      int along = 200, int rings = 30, int ring_points = 600) {
  const Eigen::Vector3d u = cone.Axis();
  const Eigen::Vector3d e1 = u.unitOrthogonal();
  const Eigen::Vector3d e2 = u.cross(e1);
  const double length = cone.Length();
  Samples out;
  out.side_px.reserve(around * along);
  auto project = [&](const Eigen::Vector3d& x, std::vector<Eigen::Vector2d>* v) {
    Eigen::Vector2d p;
    if (camera.Project(x, &p)) v->push_back(p);
  };
  for (int j = 0; j < along; ++j) {
    const double s = length * j / (along - 1);
    const double r =
        cone.radius_proximal + (cone.radius_distal - cone.radius_proximal) * s / length;
    for (int i = 0; i < around; ++i) {
      const double t = 2 * kPi * i / around;
      project(cone.proximal + s * u + r * (std::cos(t) * e1 + std::sin(t) * e2), &out.side_px);
    }
  }
  out.all_px = out.side_px;
  for (int end = 0; end < 2; ++end) {
    const Eigen::Vector3d c = end == 0 ? cone.proximal : cone.distal;
    const double radius = end == 0 ? cone.radius_proximal : cone.radius_distal;
    for (int k = 1; k <= rings; ++k) {
      const double r = radius * k / rings;
      for (int i = 0; i < ring_points; ++i) {
        const double t = 2 * kPi * (i + 0.5 * k) / ring_points;
        project(c + r * (std::cos(t) * e1 + std::sin(t) * e2), &out.all_px);
      }
    }
  }
  return out;
}

// Projected rim of one end disc (dense).
std::vector<Eigen::Vector2d> ProjectedRim(const Camera& camera, const TruncatedCone& cone, int end,
                                          int n = 4000) {
  const Eigen::Vector3d u = cone.Axis();
  const Eigen::Vector3d e1 = u.unitOrthogonal();
  const Eigen::Vector3d e2 = u.cross(e1);
  const Eigen::Vector3d c = end == 0 ? cone.proximal : cone.distal;
  const double r = end == 0 ? cone.radius_proximal : cone.radius_distal;
  std::vector<Eigen::Vector2d> rim;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n;
    Eigen::Vector2d p;
    if (camera.Project(c + r * (std::cos(t) * e1 + std::sin(t) * e2), &p)) rim.push_back(p);
  }
  return rim;
}

// Signed distance of p outside a convex polygon of positive orientation
// (max over edges of the outward edge distance; <= 0 inside).
double OutsideDistance(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  double worst = -1e300;
  const int n = static_cast<int>(polygon.size());
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d e = polygon[(i + 1) % n] - a;
    const double len = e.norm();
    if (len == 0) continue;
    // Positive orientation: the interior is on the left, (-e_y, e_x).
    const double outward = ((p - a).x() * e.y() - (p - a).y() * e.x()) / len;
    worst = std::max(worst, outward);
  }
  return worst;
}

// Pixel centres whose ray meets the solid, found without the code under
// test: along a ray t -> t D (camera frame) the function
// f(t) = |w_perp(t)| - r(s(t)) is convex (a norm of an affine map minus an
// affine map), so golden-section search on the t-interval where
// 0 <= s(t) <= L finds its minimum; the pixel is covered iff min f <= 0.
std::set<std::pair<int, int>> BruteForceSilhouette(const Camera& camera, const TruncatedCone& cone,
                                                   const Eigen::AlignedBox2d& box) {
  const Eigen::Vector3d p0 = camera.cam_from_world() * cone.proximal;
  const Eigen::Vector3d u = camera.cam_from_world().linear() * cone.Axis();
  const double length = cone.Length();
  const double k = (cone.radius_distal - cone.radius_proximal) / length;
  std::set<std::pair<int, int>> covered;
  const int u_lo = std::max(0, static_cast<int>(std::floor(box.min().x())) - 2);
  const int u_hi = std::min(camera.width() - 1, static_cast<int>(std::ceil(box.max().x())) + 2);
  const int v_lo = std::max(0, static_cast<int>(std::floor(box.min().y())) - 2);
  const int v_hi = std::min(camera.height() - 1, static_cast<int>(std::ceil(box.max().y())) + 2);
  for (int v = v_lo; v <= v_hi; ++v) {
    for (int x = u_lo; x <= u_hi; ++x) {
      const Eigen::Vector2d ab = camera.UndistortPixel(Eigen::Vector2d(x, v));
      const Eigen::Vector3d D(ab.x(), ab.y(), 1.0);
      const double du = D.dot(u);
      const double s_at_zero = -p0.dot(u);
      auto f = [&](double t) {
        const Eigen::Vector3d w = t * D - p0;
        const double s = w.dot(u);
        return (w - s * u).norm() - (cone.radius_proximal + k * s);
      };
      double t_lo, t_hi;
      if (std::abs(du) < 1e-12) {
        if (s_at_zero < 0 || s_at_zero > length) continue;
        t_lo = 0;
        t_hi = 1e6;
      } else {
        t_lo = (0.0 - s_at_zero) / du;
        t_hi = (length - s_at_zero) / du;
        if (t_lo > t_hi) std::swap(t_lo, t_hi);
        t_lo = std::max(t_lo, 0.0);
        if (t_hi <= t_lo) continue;
      }
      const double g = 0.5 * (std::sqrt(5.0) - 1.0);
      double a = t_lo, b = t_hi;
      double c = b - g * (b - a), d = a + g * (b - a);
      double fc = f(c), fd = f(d);
      for (int it = 0; it < 80 && b - a > 1e-6; ++it) {
        if (fc < fd) {
          b = d;
          d = c;
          fd = fc;
          c = b - g * (b - a);
          fc = f(c);
        } else {
          a = c;
          c = d;
          fc = fd;
          d = a + g * (b - a);
          fd = f(d);
        }
      }
      const double best = std::min({fc, fd, f(t_lo), f(t_hi)});
      if (best <= 0.0) covered.emplace(x, v);
    }
  }
  return covered;
}

// A random cone at the origin seen by a camera at a random direction and
// distance, looking near its middle.
struct Scene {
  TruncatedCone cone;
  Camera camera;
};

Scene RandomScene(Rng& rng, double r0, double r1, double min_distance, double max_distance,
                  bool distorted = false) {
  const double length = rng.Uniform(150, 500);
  const TruncatedCone cone = MakeCone(
      Eigen::Vector3d(rng.Uniform(-100, 100), rng.Uniform(-100, 100), rng.Uniform(-100, 100)),
      RandomUnit(rng), length, r0, r1);
  const Eigen::Vector3d mid = 0.5 * (cone.proximal + cone.distal);
  const double reach = std::hypot(0.5 * length, std::max(r0, r1));
  const double distance = reach + rng.Uniform(min_distance, max_distance);
  const Eigen::Vector3d eye = mid + distance * RandomUnit(rng);
  const Eigen::Vector3d target = mid + 0.2 * reach * RandomUnit(rng);
  Eigen::Vector3d up = RandomUnit(rng);
  return {cone, MakeCamera(LookAt(eye, target, up), distorted)};
}

// Checks the two boundaries of a cone in front of a distortion-free camera
// against its projected surface samples; returns the largest |outward
// distance of the outermost sample| over both lines (px): 0 for a boundary
// that supports the silhouette exactly.
double ExpectBoundariesSupportSilhouette(const Camera& camera, const TruncatedCone& cone,
                                         const ProjectedCone& projected, const Samples& samples,
                                         bool check_order = true) {
  EXPECT_TRUE(projected.in_front);
  EXPECT_TRUE(projected.has_boundaries);
  const Eigen::Vector3d center = camera.center_in_world();
  const Eigen::Vector3d u = cone.Axis();
  double worst = 0.0;
  for (int i = 0; i < 2; ++i) {
    const ConeBoundary& b = projected.boundaries[i];
    // 3D: on the rims, the tangent plane contains the camera centre.
    EXPECT_NEAR((b.start_in_world - cone.proximal).norm(), cone.radius_proximal, 1e-9);
    EXPECT_NEAR((b.end_in_world - cone.distal).norm(), cone.radius_distal, 1e-9);
    EXPECT_NEAR((b.start_in_world - cone.proximal).dot(u), 0.0, 1e-9);
    EXPECT_NEAR((b.end_in_world - cone.distal).dot(u), 0.0, 1e-9);
    EXPECT_NEAR(b.normal_in_world.norm(), 1.0, 1e-12);
    EXPECT_NEAR(b.normal_in_world.dot((b.end_in_world - b.start_in_world).normalized()), 0.0,
                1e-12);
    EXPECT_NEAR(b.normal_in_world.dot((center - b.start_in_world).normalized()), 0.0, 1e-9);
    EXPECT_NEAR(b.normal_px.norm(), 1.0, 1e-12);

    // (a) every sample is inside the line, and (tight) some touch it.
    double max_out = -1e300;
    for (const Eigen::Vector2d& q : samples.all_px) {
      max_out = std::max(max_out, b.normal_px.dot(q - b.start_px));
    }
    EXPECT_LT(max_out, 0.05) << "boundary " << i;
    EXPECT_GT(max_out, -0.05) << "boundary " << i << " is not tight";
    worst = std::max(worst, std::abs(max_out));

    // (b) side samples within 0.05 px of the line cover the whole segment.
    const Eigen::Vector2d e = b.end_px - b.start_px;
    const double len2 = e.squaredNorm();
    std::vector<double> ts;
    for (const Eigen::Vector2d& q : samples.side_px) {
      if (std::abs(b.normal_px.dot(q - b.start_px)) < 0.05)
        ts.push_back((q - b.start_px).dot(e) / len2);
    }
    std::sort(ts.begin(), ts.end());
    EXPECT_FALSE(ts.empty());
    if (ts.empty()) continue;
    EXPECT_LT(ts.front(), 0.005);
    EXPECT_GT(ts.back(), 0.995);
    double gap = 0.0;
    for (size_t j = 1; j < ts.size(); ++j) {
      if (ts[j] >= 0.0 && ts[j - 1] <= 1.0) gap = std::max(gap, ts[j] - ts[j - 1]);
    }
    EXPECT_LT(gap, 0.02) << "boundary " << i;
  }
  // (c) distinct, on opposite sides of the projected axis.
  const ConeBoundary& b0 = projected.boundaries[0];
  const ConeBoundary& b1 = projected.boundaries[1];
  EXPECT_GT((0.5 * (b0.start_px + b0.end_px) - 0.5 * (b1.start_px + b1.end_px)).norm(), 1.0);
  if (check_order) {
    const Eigen::Vector2d axis = projected.axis_end_px - projected.axis_start_px;
    const Eigen::Vector2d axis_mid = 0.5 * (projected.axis_start_px + projected.axis_end_px);
    auto side = [&](const ConeBoundary& b) {
      const Eigen::Vector2d w = 0.5 * (b.start_px + b.end_px) - axis_mid;
      return axis.x() * w.y() - axis.y() * w.x();
    };
    EXPECT_GT(side(b0), 0.0);
    EXPECT_LT(side(b1), 0.0);
  }
  return worst;
}

TEST(ProjectCone, BoundariesSupportBruteForceSilhouetteOfRandomCones) {
  Rng rng(20);
  double worst = 0.0;
  int cases = 0;
  for (int trial = 0; trial < 18; ++trial) {
    // Tapered, cylinders and strongly tapered cones, near and far.
    const int kind = trial % 3;
    const double r0 = rng.Uniform(30, 120);
    const double r1 = kind == 0 ? rng.Uniform(30, 120) : kind == 1 ? r0 : rng.Uniform(2, 8);
    const Scene scene = RandomScene(rng, r0, r1, 100, trial < 9 ? 1500 : 6000);
    const ProjectedCone projected = ProjectCone(scene.camera, scene.cone);
    if (!projected.has_boundaries) continue;  // end-on; covered below
    ++cases;
    const Samples samples = SampleSurface(scene.camera, scene.cone, 2000, 200, 8, 400);
    worst = std::max(
        worst, ExpectBoundariesSupportSilhouette(scene.camera, scene.cone, projected, samples));
  }
  EXPECT_GE(cases, 15);
  RecordProperty("max_boundary_deviation_px", fmt::format("{:.3e}", worst));
}

TEST(ProjectCone, AxisDepthAndBoxNumbers) {
  // Camera at the origin looking along +z (identity); a vertical cylinder
  // (image v axis) at depth 2000 mm.
  const Camera camera = MakeCamera(Eigen::Isometry3d::Identity());
  const TruncatedCone cone = MakeCone({100, -200, 2000}, {0, 1, 0}, 400, 50, 50);
  const ProjectedCone p = ProjectCone(camera, cone);
  ASSERT_TRUE(p.in_front);
  ASSERT_TRUE(p.has_boundaries);
  EXPECT_NEAR(p.depth, 2000, 1e-9);
  EXPECT_NEAR(p.min_depth, 1950, 1e-9);
  EXPECT_NEAR(p.max_depth, 2050, 1e-9);
  EXPECT_LT((p.axis_start_px - Eigen::Vector2d(319.5 + 800 * 0.05, 239.5 - 780 * 0.1)).norm(),
            1e-9);
  EXPECT_LT((p.axis_end_px - Eigen::Vector2d(319.5 + 800 * 0.05, 239.5 + 780 * 0.1)).norm(), 1e-9);
  // The boundary generators are where the tangent plane through the origin
  // touches the cylinder: x = 100 + 50 cos(phi), cos(phi) = 50 / |c_perp|.
  const double d = std::hypot(100.0, 2000.0);
  const double angle_out = std::asin(50 / d);  // angular radius about the camera
  const double angle_axis = std::atan2(100.0, 2000.0);
  const double u_right = 319.5 + 800 * std::tan(angle_axis + angle_out);
  const double u_left = 319.5 + 800 * std::tan(angle_axis - angle_out);
  // boundaries[0] is right of the downward-pointing axis as drawn: smaller u.
  EXPECT_NEAR(p.boundaries[0].start_px.x(), u_left, 1e-9);
  EXPECT_NEAR(p.boundaries[1].start_px.x(), u_right, 1e-9);
  EXPECT_LT((p.boundaries[0].normal_px - Eigen::Vector2d(-1, 0)).norm(), 1e-12);
  EXPECT_LT((p.boundaries[1].normal_px - Eigen::Vector2d(1, 0)).norm(), 1e-12);
  // The box: u from the boundaries; v from the end circles' extremes, at the
  // near rim (z = 1950): 239.5 -+ 780 * 200 / 1950.
  EXPECT_NEAR(p.bbox.min().x(), u_left, 1e-9);
  EXPECT_NEAR(p.bbox.max().x(), u_right, 1e-9);
  EXPECT_NEAR(p.bbox.min().y(), 239.5 - 780 * 200 / 1950.0, 1e-9);
  EXPECT_NEAR(p.bbox.max().y(), 239.5 + 780 * 200 / 1950.0, 1e-9);

  // Depth is that of the axis midpoint; the range includes the rims.
  const TruncatedCone receding = MakeCone({0, 0, 1000}, {0, 0.6, 0.8}, 500, 40, 20);
  const ProjectedCone q = ProjectCone(camera, receding);
  EXPECT_NEAR(q.depth, 1000 + 0.5 * 500 * 0.8, 1e-9);
  EXPECT_NEAR(q.min_depth, 1000 - 40 * 0.6, 1e-9);
  EXPECT_NEAR(q.max_depth, 1400 + 20 * 0.6, 1e-9);
}

// ProjectCone(camera, cone, &out) writes every field: into an output that
// holds another cone's projection (in front or behind, with boundaries or
// seen end-on) it gives, bit for bit, a fresh ProjectCone's result.
TEST(ProjectCone, IntoAReusedOutputEqualsAFreshProjection) {
  const Camera camera = MakeCamera(Eigen::Isometry3d::Identity());
  const std::vector<TruncatedCone> cones = {
      MakeCone({100, -200, 2000}, {0, 1, 0}, 400, 50, 50),     // in front, boundaries
      MakeCone({0, 0, -500}, {1, 0, 0}, 300, 50, 40),          // behind the camera
      MakeCone({0, 0, 1000}, {0, 0, 1}, 300, 60, 40),          // end-on: no boundaries
      MakeCone({0, 0, -400}, {0, 0, -1}, 300, 60, 40),         // behind, end-on
      MakeCone({-100, 0, 2000}, {1, 0.3, 0.2}, 300, 50, 40)};  // oblique
  const auto same = [](const ProjectedCone& a, const ProjectedCone& b) {
    bool equal = a.in_front == b.in_front && a.has_boundaries == b.has_boundaries &&
                 a.axis_start_px == b.axis_start_px && a.axis_end_px == b.axis_end_px &&
                 a.depth == b.depth && a.min_depth == b.min_depth && a.max_depth == b.max_depth &&
                 a.bbox.isEmpty() == b.bbox.isEmpty() &&
                 (a.bbox.isEmpty() || (a.bbox.min() == b.bbox.min() && a.bbox.max() == b.bbox.max()));
    for (int i = 0; i < 2; ++i) {
      const ConeBoundary &x = a.boundaries[i], &y = b.boundaries[i];
      equal = equal && x.start_in_world == y.start_in_world && x.end_in_world == y.end_in_world &&
              x.normal_in_world == y.normal_in_world && x.start_px == y.start_px &&
              x.end_px == y.end_px && x.normal_px == y.normal_px;
    }
    return equal;
  };
  EXPECT_FALSE(ProjectCone(camera, cones[2]).has_boundaries);
  EXPECT_TRUE(ProjectCone(camera, cones[2]).in_front);
  EXPECT_FALSE(ProjectCone(camera, cones[3]).in_front);
  for (std::size_t before = 0; before < cones.size(); ++before) {
    for (std::size_t after = 0; after < cones.size(); ++after) {
      ProjectedCone reused;
      ProjectCone(camera, cones[before], &reused);
      ProjectCone(camera, cones[after], &reused);
      EXPECT_TRUE(same(reused, ProjectCone(camera, cones[after])))
          << "cone " << after << " projected over cone " << before;
    }
  }
}

TEST(ProjectCone, BoundingBoxContainsAndTouchesTheSilhouette) {
  Rng rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const bool distorted = trial >= 10;
    const Scene scene =
        RandomScene(rng, rng.Uniform(20, 120), rng.Uniform(20, 120), 200, 4000, distorted);
    const ProjectedCone p = ProjectCone(scene.camera, scene.cone);
    ASSERT_TRUE(p.in_front);
    const Samples samples = SampleSurface(scene.camera, scene.cone, 400, 40, 4, 400);
    Eigen::AlignedBox2d brute;
    for (const Eigen::Vector2d& q : samples.all_px) brute.extend(q);
    if (!distorted) {
      // Exact: the closed form touches the silhouette on all four sides.
      EXPECT_NEAR(p.bbox.min().x(), brute.min().x(), 0.02) << trial;
      EXPECT_NEAR(p.bbox.min().y(), brute.min().y(), 0.02) << trial;
      EXPECT_NEAR(p.bbox.max().x(), brute.max().x(), 0.02) << trial;
      EXPECT_NEAR(p.bbox.max().y(), brute.max().y(), 0.02) << trial;
      EXPECT_TRUE(p.bbox.contains(brute));
    } else {
      // From circumscribed samples: contains the silhouette and exceeds it
      // by at most (1 / cos(pi / 32) - 1) = 0.5% of the half-size.
      const Eigen::Vector2d slack = 0.5 * 0.0049 * brute.sizes() + Eigen::Vector2d::Constant(0.05);
      for (int c = 0; c < 2; ++c) {
        EXPECT_LE(p.bbox.min()[c], brute.min()[c] + 0.05) << trial;
        EXPECT_GE(p.bbox.max()[c], brute.max()[c] - 0.05) << trial;
        EXPECT_GE(p.bbox.min()[c], brute.min()[c] - slack[c]) << trial;
        EXPECT_LE(p.bbox.max()[c], brute.max()[c] + slack[c]) << trial;
      }
    }
  }
}

TEST(ProjectCone, HasBoundariesSwitchesExactlyAtTheAnalyticCondition) {
  // A cone along +z from the origin; the camera at (d, 0, h) looks along the
  // axis direction. Boundaries exist iff d > |rho|, rho = r0 + k h.
  const double length = 400;
  for (const auto& [r0, r1] : {std::pair{60.0, 60.0}, std::pair{80.0, 30.0}, std::pair{30.0, 90.0},
                               std::pair{120.0, 3.0}}) {
    const TruncatedCone cone = MakeCone({0, 0, 0}, {0, 0, 1}, length, r0, r1);
    const double k = (r1 - r0) / length;
    for (double h : {-3000.0, -900.0, 1500.0, 4000.0}) {
      const double rho = r0 + k * h;
      if (std::abs(rho) < 5) continue;
      const Eigen::Vector3d target =
          h < 0 ? Eigen::Vector3d(0, 0, length) : Eigen::Vector3d::Zero();
      for (double factor : {1 - 1e-6, 1 + 1e-6, 0.5, 1.05, 3.0}) {
        const Eigen::Vector3d eye(std::abs(rho) * factor, 0, h);
        const Camera camera = MakeCamera(LookAt(eye, target, Eigen::Vector3d::UnitX()));
        const ProjectedCone p = ProjectCone(camera, cone);
        EXPECT_EQ(p.has_boundaries, factor > 1) << r0 << " " << r1 << " h " << h << " f " << factor;
        ASSERT_TRUE(p.in_front);
        // Independent evidence: inside the extended cone one projected rim
        // contains the other; outside (by a margin) neither does.
        if (std::abs(factor - 1) < 1e-3) continue;
        const std::vector<Eigen::Vector2d> rim0 = ProjectedRim(camera, cone, 0, 720);
        const std::vector<Eigen::Vector2d> rim1 = ProjectedRim(camera, cone, 1, 720);
        auto max_outside = [](const std::vector<Eigen::Vector2d>& rim,
                              const std::vector<Eigen::Vector2d>& of) {
          std::vector<Eigen::Vector2d> polygon = rim;
          if (PolygonArea(polygon) < 0) std::reverse(polygon.begin(), polygon.end());
          double worst = -1e300;
          for (const Eigen::Vector2d& q : of) worst = std::max(worst, OutsideDistance(polygon, q));
          return worst;
        };
        const bool nested = max_outside(rim0, rim1) < 0.01 || max_outside(rim1, rim0) < 0.01;
        EXPECT_EQ(nested, factor < 1) << r0 << " " << r1 << " h " << h << " f " << factor;
      }
    }
  }
}

TEST(ProjectCone, NearlyEndOnConesHaveShortOrNoBoundaries) {
  // The axis within a few degrees of the viewing ray through its middle.
  Rng rng(22);
  int with = 0, without = 0;
  for (double degrees : {0.2, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0}) {
    for (int trial = 0; trial < 3; ++trial) {
      const int kind = trial % 3;
      const double r0 = rng.Uniform(40, 100);
      const double r1 = kind == 0 ? r0 : kind == 1 ? rng.Uniform(10, 40) : rng.Uniform(100, 140);
      const double distance = rng.Uniform(1200, 3000);
      const Eigen::Vector3d view = RandomUnit(rng);
      const Eigen::Vector3d tilt_axis = view.cross(RandomUnit(rng)).normalized();
      const Eigen::Vector3d axis = AxisAngle(tilt_axis, DegToRad(degrees)) * view;
      const double length = 300;
      const Eigen::Vector3d mid = distance * view;
      const bool toward = trial == 1;  // distal disc nearer the camera
      const TruncatedCone cone = MakeCone(mid - (toward ? -0.5 : 0.5) * length * axis,
                                          toward ? -axis : axis, length, r0, r1);
      const Camera camera = MakeCamera(LookAt(Eigen::Vector3d::Zero(), mid, RandomUnit(rng)));
      const ProjectedCone p = ProjectCone(camera, cone);
      ASSERT_TRUE(p.in_front);
      // The analytic condition, recomputed here.
      const Eigen::Vector3d u = cone.Axis();
      const Eigen::Vector3d c = camera.center_in_world() - cone.proximal;
      const double rho = r0 + (r1 - r0) / length * c.dot(u);
      const double d = (c - c.dot(u) * u).norm();
      EXPECT_EQ(p.has_boundaries, d > std::abs(rho)) << degrees;
      const Samples samples = SampleSurface(camera, cone, 2000, 100, 10, 400);
      if (p.has_boundaries) {
        ++with;
        ExpectBoundariesSupportSilhouette(camera, cone, p, samples, /*check_order=*/false);
        continue;
      }
      ++without;
      // The footprint is the larger projected end disc.
      const std::vector<Eigen::Vector2d> rim0 = ProjectedRim(camera, cone, 0);
      const std::vector<Eigen::Vector2d> rim1 = ProjectedRim(camera, cone, 1);
      const double area0 = std::abs(PolygonArea(rim0));
      const double area1 = std::abs(PolygonArea(rim1));
      const std::vector<Eigen::Vector2d> footprint = FootprintPolygon(camera, cone, 64);
      const double area = PolygonArea(footprint);
      EXPECT_NEAR(area / std::max(area0, area1), 1.0, 0.005) << degrees;
      // Every vertex of the footprint lies just outside the larger rim
      // (circumscribed polygon): within r (1/cos(pi/64) - 1) of it.
      const std::vector<Eigen::Vector2d>& rim = area0 > area1 ? rim0 : rim1;
      std::vector<Eigen::Vector2d> rim_polygon = rim;
      if (PolygonArea(rim_polygon) < 0) std::reverse(rim_polygon.begin(), rim_polygon.end());
      const double radius_px = std::sqrt(std::max(area0, area1) / kPi);
      for (const Eigen::Vector2d& v : footprint) {
        const double out = OutsideDistance(rim_polygon, v);
        EXPECT_GT(out, -1e-3);
        EXPECT_LT(out, radius_px * (1 / std::cos(kPi / 64) - 1) * 1.6 + 1e-3);
      }
      for (const Eigen::Vector2d& q : samples.all_px)
        EXPECT_LE(OutsideDistance(footprint, q), 1e-6);
    }
  }
  EXPECT_GT(with, 3);
  EXPECT_GT(without, 3);
}

TEST(ProjectCone, SampleBoundaryFollowsTheDistortedSilhouette) {
  Rng rng(23);
  double worst_local = 0.0;
  for (int trial = 0; trial < 12; ++trial) {
    const Scene scene = RandomScene(rng, rng.Uniform(30, 100), rng.Uniform(10, 100), 300, 2500,
                                    /*distorted=*/true);
    const ProjectedCone p = ProjectCone(scene.camera, scene.cone);
    if (!p.has_boundaries) continue;
    const Samples samples = SampleSurface(scene.camera, scene.cone, 2000, 100, 6, 400);
    for (const ConeBoundary& b : p.boundaries) {
      std::vector<Eigen::Vector2d> points, normals;
      SampleBoundary(scene.camera, b, 21, &points, &normals);
      ASSERT_EQ(points.size(), 21u);
      ASSERT_EQ(normals.size(), 21u);
      EXPECT_LT((points.front() - b.start_px).norm(), 1e-9);
      EXPECT_LT((points.back() - b.end_px).norm(), 1e-9);
      EXPECT_EQ(SampleBoundary(scene.camera, b, 21), points);
      for (int i = 0; i < 21; ++i) {
        Eigen::Vector2d expected;
        ASSERT_TRUE(scene.camera.Project(
            b.start_in_world + i / 20.0 * (b.end_in_world - b.start_in_world), &expected));
        EXPECT_LT((points[i] - expected).norm(), 1e-9);
        EXPECT_NEAR(normals[i].norm(), 1.0, 1e-12);
        // The local normal is perpendicular to the curve ...
        if (i > 0 && i < 20) {
          const Eigen::Vector2d tangent = (points[i + 1] - points[i - 1]).normalized();
          EXPECT_LT(std::abs(normals[i].dot(tangent)), 2e-3);
        }
        // ... and outward: samples within 6 px of the point are inside its
        // tangent line up to the curvature of the distorted boundary.
        double local = -1e300;
        for (const Eigen::Vector2d& q : samples.all_px) {
          if ((q - points[i]).squaredNorm() < 36)
            local = std::max(local, normals[i].dot(q - points[i]));
        }
        EXPECT_LT(local, 0.05);
        EXPECT_GT(local, -0.05);
        worst_local = std::max(worst_local, local);
      }
      // The chord normal points the same way as the local normals.
      EXPECT_GT(b.normal_px.dot(normals[10]), 0.99);
    }
  }
  RecordProperty("max_local_deviation_px", fmt::format("{:.3e}", worst_local));
}

TEST(Footprint, ContainsSurfaceSamplesAndMatchesBruteForcePixelCount) {
  Rng rng(24);
  double worst_mismatch = 0.0, worst_area = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    const int kind = trial % 4;
    const double r0 = rng.Uniform(40, 120);
    const double r1 = kind == 0 ? r0 : kind == 1 ? rng.Uniform(3, 10) : rng.Uniform(40, 120);
    const bool distorted = kind == 3;
    const Scene scene = RandomScene(rng, r0, r1, 300, 1500, distorted);
    const ProjectedCone p = ProjectCone(scene.camera, scene.cone);
    ASSERT_TRUE(p.in_front);
    Footprint footprint;
    FootprintPixels(scene.camera, scene.cone, 64, 1, &footprint);
    const double area = PolygonArea(footprint.polygon);
    EXPECT_GT(area, 0.0);
    if (!distorted) {
      const Samples samples = SampleSurface(scene.camera, scene.cone, 1000, 100, 10, 300);
      double worst = -1e300;
      for (const Eigen::Vector2d& q : samples.all_px)
        worst = std::max(worst, OutsideDistance(footprint.polygon, q));
      EXPECT_LE(worst, 1e-9) << trial;
    }
    const std::set<std::pair<int, int>> brute =
        BruteForceSilhouette(scene.camera, scene.cone, p.bbox);
    ASSERT_GT(brute.size(), 500u) << trial;
    // Only pixels inside the image count; the scene keeps most of the cone in view.
    const std::set<std::pair<int, int>> ours = [&] {
      std::set<std::pair<int, int>> s;
      for (const Eigen::Vector2i& q : footprint.pixels) s.emplace(q.x(), q.y());
      return s;
    }();
    EXPECT_EQ(ours.size(), footprint.pixels.size());  // no duplicates
    int missing = 0, extra = 0;
    for (const auto& q : brute) missing += !ours.count(q);
    for (const auto& q : ours) extra += !brute.count(q);
    const double n = static_cast<double>(brute.size());
    EXPECT_LT((missing + extra) / n, 0.02)
        << trial << ": missing " << missing << " extra " << extra;
    worst_mismatch = std::max(worst_mismatch, (missing + extra) / n);
    if (!distorted) {
      EXPECT_LE(missing, 2) << trial;  // the polygon circumscribes the silhouette
    }
    // The area in pixels, where the cone is wholly in the image.
    if (scene.camera.InImage(p.bbox.min()) && scene.camera.InImage(p.bbox.max())) {
      EXPECT_NEAR(area / n, 1.0, 0.03) << trial;
      worst_area = std::max(worst_area, std::abs(area / n - 1.0));
    }
  }
  RecordProperty("max_pixel_mismatch_fraction", fmt::format("{:.3e}", worst_mismatch));
  RecordProperty("max_area_vs_pixel_count", fmt::format("{:.3e}", worst_area));
}

TEST(Footprint, PolygonPixelsGridStrideAndHalfOpenEdges) {
  // The square [10, 20) x [5, 8): centres u = 10..19, v = 5..7.
  const std::vector<Eigen::Vector2d> square = {{10, 5}, {20, 5}, {20, 8}, {10, 8}};
  std::vector<Eigen::Vector2i> pixels;
  PolygonPixels(square, 640, 480, 1, &pixels);
  EXPECT_EQ(pixels.size(), 30u);
  EXPECT_EQ(pixels.front(), Eigen::Vector2i(10, 5));
  EXPECT_EQ(pixels.back(), Eigen::Vector2i(19, 7));
  PolygonPixels(square, 640, 480, 4, &pixels);
  // No row: v = 5..7 holds no multiple of 4 and v = 8 is excluded (half-open).
  EXPECT_TRUE(pixels.empty());
  const std::vector<Eigen::Vector2d> big = {{-10.5, -3}, {30.2, -3}, {30.2, 17.9}, {-10.5, 17.9}};
  PolygonPixels(big, 25, 12, 3, &pixels);
  // Clipped to the 25 x 12 image: u in {0, 3, ..., 24}, v in {0, 3, 6, 9}.
  EXPECT_EQ(pixels.size(), 9u * 4u);
  for (const Eigen::Vector2i& q : pixels) {
    EXPECT_EQ(q.x() % 3, 0);
    EXPECT_EQ(q.y() % 3, 0);
    EXPECT_LT(q.x(), 25);
    EXPECT_LT(q.y(), 12);
  }
  // Two triangles sharing a diagonal count every centre once.
  const std::vector<Eigen::Vector2d> t1 = {{0, 0}, {10, 0}, {0, 10}};
  const std::vector<Eigen::Vector2d> t2 = {{10, 0}, {10, 10}, {0, 10}};
  const std::vector<Eigen::Vector2d> sq = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  std::vector<Eigen::Vector2i> a, b, c;
  PolygonPixels(t1, 640, 480, 1, &a);
  PolygonPixels(t2, 640, 480, 1, &b);
  PolygonPixels(sq, 640, 480, 1, &c);
  EXPECT_EQ(a.size() + b.size(), c.size());
  EXPECT_EQ(c.size(), 100u);
  // Orientation does not matter.
  std::vector<Eigen::Vector2d> reversed(sq.rbegin(), sq.rend());
  PolygonPixels(reversed, 640, 480, 1, &a);
  EXPECT_EQ(a, c);
  EXPECT_NEAR(PolygonArea(sq), 100.0, 1e-12);
  EXPECT_NEAR(PolygonArea(reversed), -100.0, 1e-12);
}

TEST(Footprint, EmptyBehindTheCameraAndPositiveOrientation) {
  const Camera camera = MakeCamera(Eigen::Isometry3d::Identity());
  const TruncatedCone behind = MakeCone({0, 0, -500}, {1, 0, 0}, 300, 50, 40);
  EXPECT_TRUE(FootprintPolygon(camera, behind).empty());
  const ProjectedCone p = ProjectCone(camera, behind);
  EXPECT_FALSE(p.in_front);
  EXPECT_TRUE(p.bbox.isEmpty());
  const TruncatedCone straddling = MakeCone({0, 0, -100}, {0, 0, 1}, 300, 50, 40);
  EXPECT_FALSE(ProjectCone(camera, straddling).in_front);
  EXPECT_TRUE(FootprintPolygon(camera, straddling).empty());
  const TruncatedCone ahead = MakeCone({-100, 0, 2000}, {1, 0.3, 0.2}, 300, 50, 40);
  const std::vector<Eigen::Vector2d> polygon = FootprintPolygon(camera, ahead, 32);
  EXPECT_GT(PolygonArea(polygon), 0.0);
  EXPECT_LE(polygon.size(), 64u);
  // Reusing the output does not reallocate.
  std::vector<Eigen::Vector2d> reused;
  FootprintPolygon(camera, ahead, 32, &reused);
  const Eigen::Vector2d* data = reused.data();
  const size_t capacity = reused.capacity();
  for (int i = 0; i < 5; ++i) FootprintPolygon(camera, ahead, 32, &reused);
  EXPECT_EQ(reused.data(), data);
  EXPECT_EQ(reused.capacity(), capacity);
  EXPECT_EQ(reused, polygon);
}

// Two parts, one in front of the other, each with its own frame (the
// transforms are given directly, so the tree and DOFs do not matter).
body::BodyModel TwoConeModel() {
  body::BodyModel::Spec spec;
  spec.name = "two_cones";
  body::Part far;
  far.name = "far";
  far.direction = Eigen::Vector3d::UnitX();
  far.length = 1000;
  far.radius_proximal = 100;
  far.radius_distal = 100;
  body::Part near = far;
  near.name = "near";
  near.parent = 0;
  near.direction = Eigen::Vector3d::UnitY();
  near.length = 400;
  near.radius_proximal = 50;
  near.radius_distal = 50;
  spec.parts = {far, near};
  for (int j = 0; j < body::kNumJoints; ++j) {
    spec.joints.push_back(
        {std::string(body::kJointNames[j]), j % 2, Eigen::Vector3d(10.0 * j, 0, 0)});
  }
  return body::BodyModel::Create(spec);
}

TEST(ProjectBody, DepthOrderAndOcclusionInATwoConeScene) {
  const body::BodyModel model = TwoConeModel();
  // Camera at the origin looking along +z. "far": a horizontal cylinder of
  // radius 100 along x at z = 3000; "near": a vertical cylinder of radius 50
  // along y at x = 0, z = 2000, spanning y in [-200, 200].
  const Camera camera = MakeCamera(Eigen::Isometry3d::Identity());
  std::vector<Eigen::Isometry3d> world_from_part(2, Eigen::Isometry3d::Identity());
  world_from_part[0].translation() = Eigen::Vector3d(-500, 0, 3000);
  world_from_part[1].translation() = Eigen::Vector3d(0, -200, 2000);
  ProjectedBody body = ProjectBody(camera, model, world_from_part);
  ASSERT_EQ(body.parts.size(), 2u);
  EXPECT_EQ(body.depth_order, (std::vector<int>{1, 0}));
  EXPECT_NEAR(body.parts[0].depth, 3000, 1e-9);
  EXPECT_NEAR(body.parts[1].depth, 2000, 1e-9);
  for (int i = 0; i < 2; ++i) {
    const TruncatedCone cone = body::PartCone(model, i, world_from_part[i]);
    EXPECT_LT((body.cones[i].proximal - cone.proximal).norm(), 1e-12);
    EXPECT_LT((body.cones[i].distal - cone.distal).norm(), 1e-12);
    const ProjectedCone expected = ProjectCone(camera, cone);
    EXPECT_LT((body.parts[i].axis_start_px - expected.axis_start_px).norm(), 1e-12);
    EXPECT_LT((body.parts[i].boundaries[0].start_px - expected.boundaries[0].start_px).norm(),
              1e-12);
  }
  const body::Joints3d joints = body::JointPositions(model, world_from_part);
  for (int j = 0; j < body::kNumJoints; ++j) {
    EXPECT_LT((body.joints_in_world.col(j) - joints.col(j)).norm(), 1e-12);
    Eigen::Vector2d pixel;
    ASSERT_TRUE(camera.Project(joints.col(j), &pixel));
    EXPECT_TRUE(body.joint_in_front[j]);
    EXPECT_LT((body.joints_px.col(j) - pixel).norm(), 1e-12);
  }

  // The front of "far" at height y = 0 is (x, 0, 2900). The ray to it passes
  // the axis of "near" (x = 0, z = 2000) at distance 2000 |x| / hypot(x, 2900):
  // occluded iff that is < 50, i.e. |x| < 72.52 mm.
  const double threshold =
      std::sqrt(50.0 * 50.0 * 2900.0 * 2900.0 / (2000.0 * 2000.0 - 50.0 * 50.0));
  EXPECT_NEAR(threshold, 72.52, 0.01);
  EXPECT_TRUE(IsOccluded(body, camera, 0, {0, 0, 2900}));
  EXPECT_TRUE(IsOccluded(body, camera, 0, {threshold - 1.0, 0, 2900}));
  EXPECT_TRUE(IsOccluded(body, camera, 0, {-(threshold - 1.0), 0, 2900}));
  EXPECT_FALSE(IsOccluded(body, camera, 0, {threshold + 1.0, 0, 2900}));
  EXPECT_FALSE(IsOccluded(body, camera, 0, {-(threshold + 1.0), 0, 2900}));
  EXPECT_FALSE(IsOccluded(body, camera, 0, {400, 0, 2900}));
  // "far" spans y in [-100, 100] and the ray to its top (y = 99) crosses
  // z = 2000 at y = 67, inside "near"'s span [-200, 200]: hidden too.
  EXPECT_TRUE(IsOccluded(body, camera, 0, {0, 99, 3000 - std::sqrt(100.0 * 100.0 - 99.0 * 99.0)}));
  // "near" is in front of everything.
  EXPECT_FALSE(IsOccluded(body, camera, 1, {0, 0, 1950}));
  EXPECT_FALSE(IsOccluded(body, camera, 1, {50, 100, 2000}));
  // The part itself is skipped: the back of "far" behind its own front is
  // not hidden by "far", but it is by "far" when asked for "near".
  EXPECT_FALSE(IsOccluded(body, camera, 0, {300, 0, 3100}));
  EXPECT_TRUE(IsOccluded(body, camera, 1, {300, 0, 3100}));

  // Move "near" aside (x = 1500): nothing occludes "far"'s front any more.
  world_from_part[1].translation() = Eigen::Vector3d(1500, -200, 2000);
  ProjectBody(camera, model, world_from_part, &body);
  for (double x = -500; x <= 500; x += 25) {
    EXPECT_FALSE(IsOccluded(body, camera, 0, {x, 0, 2900})) << x;
    EXPECT_FALSE(
        IsOccluded(body, camera, 0, {x, 70, 3000 - std::sqrt(100.0 * 100.0 - 70.0 * 70.0)}))
        << x;
  }
  EXPECT_EQ(body.depth_order, (std::vector<int>{1, 0}));
  // The tolerance: a point of "near" touching "far"'s front surface is not
  // hidden by it, one 2 mm inside "far" is.
  EXPECT_FALSE(IsOccluded(body, camera, 1, {0, 0, 2900}));
  EXPECT_FALSE(IsOccluded(body, camera, 1, {0, 0, 2900.5}));
  EXPECT_TRUE(IsOccluded(body, camera, 1, {0, 0, 2902}));
  EXPECT_FALSE(IsOccluded(body, camera, 1, {0, 0, 2902}, /*tolerance_mm=*/3.0));
  // Move "near" behind "far": the order flips.
  world_from_part[1].translation() = Eigen::Vector3d(0, -200, 4000);
  ProjectBody(camera, model, world_from_part, &body);
  EXPECT_EQ(body.depth_order, (std::vector<int>{0, 1}));
  EXPECT_FALSE(IsOccluded(body, camera, 0, {0, 0, 2900}));
  EXPECT_TRUE(IsOccluded(body, camera, 1, {0, 0, 3950}));
}

TEST(ProjectBody, ReusesItsOutputWithoutReallocating) {
  const body::BodyModel model = TwoConeModel();
  const Camera camera = MakeCamera(Eigen::Isometry3d::Identity());
  std::vector<Eigen::Isometry3d> world_from_part(2, Eigen::Isometry3d::Identity());
  world_from_part[0].translation() = Eigen::Vector3d(-500, 0, 3000);
  world_from_part[1].translation() = Eigen::Vector3d(0, -200, 2000);
  ProjectedBody body;
  ProjectBody(camera, model, world_from_part, &body);
  const void* cones = body.cones.data();
  const void* parts = body.parts.data();
  const void* order = body.depth_order.data();
  for (int i = 0; i < 10; ++i) {
    world_from_part[1].translation().z() = 2000 + 300 * i;
    ProjectBody(camera, model, world_from_part, &body);
  }
  EXPECT_EQ(body.cones.data(), cones);
  EXPECT_EQ(body.parts.data(), parts);
  EXPECT_EQ(body.depth_order.data(), order);
}

// A posed 10-part body seen from 3.5 m: IsOccluded against an independent
// ray march (body::TruncatedCone::Contains at 0.25 mm steps inside each other
// part's bounding sphere) for points all over every part's side surface.
TEST(ProjectBody, IsOccludedAgreesWithRayMarchingOnAPosedBody) {
  const auto model = conetrack::testing::TestBody();
  Rng rng(25);
  int occluded = 0, total = 0, mismatches = 0;
  for (int pose = 0; pose < 3; ++pose) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model->NumDofs());
    for (int i = 0; i < model->NumDofs(); ++i) {
      const body::Dof& dof = model->dof(i);
      if (dof.type == body::DofType::kRevolute) {
        q[i] = rng.Uniform(std::max(dof.min, -1.2), std::min(dof.max, 1.2));
      }
    }
    q[model->RequireDof("global_tz")] = 900;
    q[model->global_rotation_dof() + 2] = rng.Uniform(-kPi, kPi);
    std::vector<Eigen::Isometry3d> world_from_part;
    body::ForwardKinematics(*model, q, &world_from_part);
    const Camera camera = MakeCamera(LookAt({0, 3500, 1100}, {0, 0, 800}));
    const ProjectedBody projected = ProjectBody(camera, *model, world_from_part);
    const Eigen::Vector3d center = camera.center_in_world();
    for (int part = 0; part < model->NumParts(); ++part) {
      const TruncatedCone& cone = projected.cones[part];
      const Eigen::Vector3d u = cone.Axis();
      const Eigen::Vector3d e1 = u.unitOrthogonal(), e2 = u.cross(e1);
      for (int i = 0; i < 40; ++i) {
        const double s = rng.Uniform(0, cone.Length());
        const double t = rng.Uniform(0, 2 * kPi);
        const Eigen::Vector3d x =
            cone.proximal + s * u + cone.RadiusAt(s) * (std::cos(t) * e1 + std::sin(t) * e2);
        const bool ours = IsOccluded(projected, camera, part, x);
        const double distance = (x - center).norm();
        const Eigen::Vector3d direction = (x - center) / distance;
        bool marched = false;
        for (int j = 0; j < model->NumParts() && !marched; ++j) {
          if (j == part) continue;
          const TruncatedCone& other = projected.cones[j];
          const Eigen::Vector3d mid = 0.5 * (other.proximal + other.distal);
          const double radius = std::hypot(0.5 * other.Length(),
                                           std::max(other.radius_proximal, other.radius_distal));
          const double along = (mid - center).dot(direction);
          const double off2 = (center + along * direction - mid).squaredNorm();
          if (off2 > radius * radius) continue;
          const double half = std::sqrt(radius * radius - off2);
          const double t_end = std::min(along + half, distance - 1.0);
          for (double step = std::max(0.0, along - half); step < t_end && !marched; step += 0.25) {
            marched = other.Contains(center + step * direction);
          }
        }
        ++total;
        occluded += ours;
        mismatches += ours != marched;
      }
    }
  }
  // Disagreement only for rays grazing a surface within the march step.
  EXPECT_LE(mismatches, 2) << "of " << total;
  EXPECT_GT(occluded, total / 10);
  EXPECT_LT(occluded, total * 9 / 10);
  RecordProperty("occluded_fraction", fmt::format("{:.3f}", static_cast<double>(occluded) / total));
  RecordProperty("mismatches", mismatches);
}

}  // namespace
}  // namespace conetrack::camera

namespace conetrack::camera {
namespace {

// A posed 10-part body whose left hip moves: reprojecting the left thigh and
// shin (the parts it moves) into the old projection gives exactly the new
// projection, and the parts left out keep their old one.
TEST(ReprojectParts, EqualsProjectBodyForTheMovedPartsBitForBit) {
  const auto model = conetrack::testing::TestBody();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model->NumDofs());
  q[model->RequireDof("global_tz")] = 900;
  q[model->RequireDof("right_elbow")] = 0.8;
  q[model->RequireDof("left_hip_flexion")] = 0.3;
  const Camera camera = MakeCamera(LookAt({1500, 3500, 1100}, {0, 0, 800}));
  std::vector<Eigen::Isometry3d> before, after;
  body::ForwardKinematics(*model, q, &before);
  q[model->RequireDof("left_hip_flexion")] = 0.9;
  body::ForwardKinematics(*model, q, &after);
  const ProjectedBody expected = ProjectBody(camera, *model, after);
  const int thigh = model->PartIndex("left_thigh"), shin = model->PartIndex("left_shin");
  const uint64_t moved = (uint64_t{1} << thigh) | (uint64_t{1} << shin);

  ProjectedBody body = ProjectBody(camera, *model, before);
  ReprojectParts(camera, *model, after, moved, &body);
  for (int p = 0; p < model->NumParts(); ++p) {
    const ProjectedCone& a = body.parts[p];
    const ProjectedCone& b = expected.parts[p];
    EXPECT_EQ(body.cones[p].proximal, expected.cones[p].proximal) << "part " << p;
    EXPECT_EQ(body.cones[p].distal, expected.cones[p].distal) << "part " << p;
    EXPECT_EQ(a.in_front, b.in_front);
    EXPECT_EQ(a.has_boundaries, b.has_boundaries);
    EXPECT_EQ(a.depth, b.depth) << "part " << p;
    EXPECT_EQ(a.bbox.min(), b.bbox.min()) << "part " << p;
    EXPECT_EQ(a.bbox.max(), b.bbox.max()) << "part " << p;
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(a.boundaries[i].start_px, b.boundaries[i].start_px) << "part " << p;
      EXPECT_EQ(a.boundaries[i].normal_px, b.boundaries[i].normal_px) << "part " << p;
    }
  }
  EXPECT_EQ(body.joints_px, expected.joints_px);
  EXPECT_EQ(body.depth_order, expected.depth_order);

  // Without the shin in `moved` it keeps the old pose's projection, which is
  // elsewhere (its distal end moves by more than 20 px in this view).
  ProjectedBody stale = ProjectBody(camera, *model, before);
  ReprojectParts(camera, *model, after, uint64_t{1} << thigh, &stale);
  EXPECT_GT((stale.parts[shin].axis_end_px - expected.parts[shin].axis_end_px).norm(), 20.0);
  EXPECT_EQ(stale.parts[thigh].axis_end_px, expected.parts[thigh].axis_end_px);
}

}  // namespace
}  // namespace conetrack::camera
