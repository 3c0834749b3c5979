#include "conetrack/camera/cone_projection.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"

namespace conetrack::camera {
namespace {

// Longest piece (px) of a footprint edge mapped through the distortion.
constexpr double kMaxDistortedEdgePx = 4.0;
// End-circle samples for the bounding box under distortion.
constexpr int kBoxSamplesPerCircle = 32;

// An end disc of a cone in the camera frame: centre (mm), orthonormal
// in-plane directions, radius (mm).
struct DiscInCam {
  Eigen::Vector3d center;
  Eigen::Vector3d e1;
  Eigen::Vector3d e2;
  double radius;
};

// Range [lo, hi] of (A + B cos t + C sin t) / (D + E cos t + F sin t) over t,
// for D > sqrt(E^2 + F^2): the ratio takes the value x iff
// (A - x D)^2 <= (B - x E)^2 + (C - x F)^2, a quadratic in x opening upwards.
void RatioRange(double A, double B, double C, double D, double E, double F, double* lo,
                double* hi) {
  const double qa = D * D - E * E - F * F;
  const double qb = -2.0 * (A * D - B * E - C * F);
  const double qc = A * A - B * B - C * C;
  const double sq = std::sqrt(std::max(0.0, qb * qb - 4.0 * qa * qc));
  *lo = (-qb - sq) / (2.0 * qa);
  *hi = (-qb + sq) / (2.0 * qa);
}

// Exact pixel box of a projected disc, without distortion.
void ExtendBoxByDisc(const Camera& camera, const DiscInCam& disc, Eigen::AlignedBox2d* box) {
  const Eigen::Vector3d& p = disc.center;
  const Eigen::Vector3d b1 = disc.radius * disc.e1;
  const Eigen::Vector3d b2 = disc.radius * disc.e2;
  double a_lo, a_hi, b_lo, b_hi;
  RatioRange(p.x(), b1.x(), b2.x(), p.z(), b1.z(), b2.z(), &a_lo, &a_hi);
  RatioRange(p.y(), b1.y(), b2.y(), p.z(), b1.z(), b2.z(), &b_lo, &b_hi);
  box->extend(Eigen::Vector2d(camera.fx() * a_lo + camera.cx(), camera.fy() * b_lo + camera.cy()));
  box->extend(Eigen::Vector2d(camera.fx() * a_hi + camera.cx(), camera.fy() * b_hi + camera.cy()));
}

// Calls fn(x_in_cam) for the n vertices of the regular polygon around `disc`
// with vertex radius disc.radius * scale; angles by a rotation recurrence.
template <typename Fn>
void ForEachRimPoint(const DiscInCam& disc, int n, double scale, Fn&& fn) {
  const double step = 2.0 * kPi / n;
  const double cs = std::cos(step), sn = std::sin(step);
  double c = 1.0, s = 0.0;
  const double r = disc.radius * scale;
  for (int i = 0; i < n; ++i) {
    fn(disc.center + r * (c * disc.e1 + s * disc.e2));
    const double c_next = c * cs - s * sn;
    s = s * cs + c * sn;
    c = c_next;
  }
}

// 2D cross product of (b - a) and (c - a).
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// The end discs of `cone` in the camera frame, given its unit axis in the
// camera frame (R (distal - proximal) / length, which is R cone.Axis() bit
// for bit: Eigen's normalized() divides by the same square root).
void EndDiscs(const Camera& camera, const body::TruncatedCone& cone,
              const Eigen::Vector3d& axis_in_cam, DiscInCam* proximal, DiscInCam* distal) {
  const Eigen::Isometry3d& cam_from_world = camera.cam_from_world();
  const Eigen::Vector3d e1 = axis_in_cam.unitOrthogonal();
  const Eigen::Vector3d e2 = axis_in_cam.cross(e1);
  *proximal = {cam_from_world * cone.proximal, e1, e2, cone.radius_proximal};
  *distal = {cam_from_world * cone.distal, e1, e2, cone.radius_distal};
}

// Outward unit image normal at the image point of x_in_cam of the boundary
// whose tangent plane through the centre has normal normal_in_cam: the
// gradient of N . (undistort(pixel), 1), (diag(f) J_distort)^-T (N_x, N_y).
Eigen::Vector2d BoundaryNormalPx(const Camera& camera, const Eigen::Vector3d& normal_in_cam,
                                 const Eigen::Vector3d& x_in_cam) {
  Eigen::Vector2d g(normal_in_cam.x() / camera.fx(), normal_in_cam.y() / camera.fy());
  if (camera.has_distortion()) {
    const Eigen::Vector2d ab = x_in_cam.head<2>() / x_in_cam.z();
    const Eigen::Matrix2d J = camera.DistortJacobian(ab);
    g = J.transpose().inverse() * g;
  }
  const double norm = g.norm();
  return norm > 0.0 ? Eigen::Vector2d(g / norm) : Eigen::Vector2d::Zero();
}

}  // namespace

// Every field of *out is written (no zeroing of the whole struct first and
// no copy of a returned one: the particle loop projects every cone of every
// particle, and both were a fifth of the projection's time, measured).
void ProjectCone(const Camera& camera, const body::TruncatedCone& cone, ProjectedCone* out_ptr) {
  ProjectedCone& out = *out_ptr;
  const double length = cone.Length();
  const double r0 = cone.radius_proximal;
  const double r1 = cone.radius_distal;
  CONETRACK_CHECK(length > 0.0 && r0 > 0.0 && r1 > 0.0,
                  "degenerate cone (length {} mm, radii {} and {} mm)", length, r0, r1);
  const Eigen::Isometry3d& cam_from_world = camera.cam_from_world();
  const Eigen::Vector3d u = (cone.distal - cone.proximal) / length;
  const double k = (r1 - r0) / length;

  // Depth range: over a disc of centre depth z and radius r, perpendicular to
  // the axis u_in_cam, z varies by +- r sqrt(1 - u_z^2).
  const Eigen::Vector3d u_in_cam = cam_from_world.linear() * u;
  DiscInCam disc0, disc1;
  EndDiscs(camera, cone, u_in_cam, &disc0, &disc1);
  const double u_z = u_in_cam.z();
  const double lateral = std::sqrt(std::max(0.0, 1.0 - u_z * u_z));
  out.min_depth = std::min(disc0.center.z() - r0 * lateral, disc1.center.z() - r1 * lateral);
  out.max_depth = std::max(disc0.center.z() + r0 * lateral, disc1.center.z() + r1 * lateral);
  out.depth = 0.5 * (disc0.center.z() + disc1.center.z());
  out.in_front = out.min_depth > Camera::kMinDepth;

  // Occluding generators: c . n = rho with rho = r0 + k (c . u).
  const Eigen::Vector3d c = camera.center_in_world() - cone.proximal;
  const double c_axial = c.dot(u);
  const Eigen::Vector3d c_perp = c - c_axial * u;
  const double d = c_perp.norm();
  const double rho = r0 + k * c_axial;
  out.has_boundaries = d > std::abs(rho);
  if (out.has_boundaries) {
    const double cos_phi = rho / d;
    const double sin_phi = std::sqrt(std::max(0.0, 1.0 - cos_phi * cos_phi));
    const Eigen::Vector3d e_c = c_perp / d;
    const Eigen::Vector3d e_t = u.cross(e_c);
    const double inv_norm = 1.0 / std::sqrt(1.0 + k * k);
    for (int i = 0; i < 2; ++i) {
      const double sign = i == 0 ? 1.0 : -1.0;
      const Eigen::Vector3d n = cos_phi * e_c + sign * sin_phi * e_t;
      ConeBoundary& b = out.boundaries[i];
      b.start_in_world = cone.proximal + r0 * n;
      b.end_in_world = cone.distal + r1 * n;
      b.normal_in_world = (n - k * u) * inv_norm;
    }
  } else {
    out.boundaries = {};  // zero
  }
  if (!out.in_front) {
    // The 2D fields are zero and the box empty (the header's contract).
    out.axis_start_px.setZero();
    out.axis_end_px.setZero();
    for (ConeBoundary& b : out.boundaries) {
      b.start_px.setZero();
      b.end_px.setZero();
      b.normal_px.setZero();
    }
    out.bbox.setEmpty();
    return;
  }

  out.axis_start_px = camera.ProjectFromCam(disc0.center);
  out.axis_end_px = camera.ProjectFromCam(disc1.center);
  if (out.has_boundaries) {
    for (ConeBoundary& b : out.boundaries) {
      const Eigen::Vector3d start_in_cam = cam_from_world * b.start_in_world;
      const Eigen::Vector3d end_in_cam = cam_from_world * b.end_in_world;
      b.start_px = camera.ProjectFromCam(start_in_cam);
      b.end_px = camera.ProjectFromCam(end_in_cam);
      const Eigen::Vector3d normal_in_cam = cam_from_world.linear() * b.normal_in_world;
      const Eigen::Vector2d local =
          BoundaryNormalPx(camera, normal_in_cam, 0.5 * (start_in_cam + end_in_cam));
      const Eigen::Vector2d chord = b.end_px - b.start_px;
      const double chord_length = chord.norm();
      if (!camera.has_distortion() || !(chord_length > 1e-9)) {
        b.normal_px = local;
      } else {
        b.normal_px = Eigen::Vector2d(chord.y(), -chord.x()) / chord_length;
        if (b.normal_px.dot(local) < 0.0) b.normal_px = -b.normal_px;
      }
    }
  }

  out.bbox.setEmpty();
  if (!camera.has_distortion()) {
    ExtendBoxByDisc(camera, disc0, &out.bbox);
    ExtendBoxByDisc(camera, disc1, &out.bbox);
  } else {
    const double scale = 1.0 / std::cos(kPi / kBoxSamplesPerCircle);
    auto extend = [&](const Eigen::Vector3d& x_in_cam) {
      if (x_in_cam.z() > 0.0) out.bbox.extend(camera.ProjectFromCam(x_in_cam));
    };
    ForEachRimPoint(disc0, kBoxSamplesPerCircle, scale, extend);
    ForEachRimPoint(disc1, kBoxSamplesPerCircle, scale, extend);
  }
}

ProjectedCone ProjectCone(const Camera& camera, const body::TruncatedCone& cone) {
  ProjectedCone out;
  ProjectCone(camera, cone, &out);
  return out;
}

void SampleBoundary(const Camera& camera, const ConeBoundary& boundary, int n,
                    std::vector<Eigen::Vector2d>* points_px,
                    std::vector<Eigen::Vector2d>* normals_px) {
  CONETRACK_CHECK(n >= 2, "SampleBoundary needs at least 2 points (got {})", n);
  const Eigen::Isometry3d& cam_from_world = camera.cam_from_world();
  const Eigen::Vector3d start_in_cam = cam_from_world * boundary.start_in_world;
  const Eigen::Vector3d step_in_cam =
      cam_from_world.linear() * (boundary.end_in_world - boundary.start_in_world) / (n - 1);
  const Eigen::Vector3d normal_in_cam = cam_from_world.linear() * boundary.normal_in_world;
  points_px->resize(n);
  if (normals_px != nullptr) normals_px->resize(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x_in_cam = start_in_cam + i * step_in_cam;
    (*points_px)[i] = camera.ProjectFromCam(x_in_cam);
    if (normals_px != nullptr) (*normals_px)[i] = BoundaryNormalPx(camera, normal_in_cam, x_in_cam);
  }
}

std::vector<Eigen::Vector2d> SampleBoundary(const Camera& camera, const ConeBoundary& boundary,
                                            int n) {
  std::vector<Eigen::Vector2d> points;
  SampleBoundary(camera, boundary, n, &points);
  return points;
}

void FootprintPolygon(const Camera& camera, const body::TruncatedCone& cone, int samples_per_circle,
                      std::vector<Eigen::Vector2d>* polygon) {
  CONETRACK_CHECK(samples_per_circle >= 3,
                  "FootprintPolygon needs >= 3 samples per circle (got {})", samples_per_circle);
  std::vector<Eigen::Vector2d>& buffer = *polygon;
  buffer.clear();
  DiscInCam disc0, disc1;
  EndDiscs(camera, cone, camera.cam_from_world().linear() * cone.Axis(), &disc0, &disc1);
  const double u_z = disc0.e1.cross(disc0.e2).z();
  const double lateral = std::sqrt(std::max(0.0, 1.0 - u_z * u_z));
  const double min_depth = std::min(disc0.center.z() - disc0.radius * lateral,
                                    disc1.center.z() - disc1.radius * lateral);
  if (!(min_depth > Camera::kMinDepth)) return;

  // Circumscribed polygons, unless their vertices would leave the front of
  // the camera (a cone grazing the camera plane): then inscribed ones.
  const int n = samples_per_circle;
  double scale = 1.0 / std::cos(kPi / n);
  const double max_radius = std::max(disc0.radius, disc1.radius);
  if (!(min_depth - (scale - 1.0) * max_radius * lateral > 0.5 * Camera::kMinDepth)) scale = 1.0;

  // Sorted normalised points in [0, m), hull after them.
  const int m = 2 * n;
  buffer.resize(3 * m + 1);
  int count = 0;
  auto add = [&](const Eigen::Vector3d& x_in_cam) {
    buffer[count++] = x_in_cam.head<2>() / x_in_cam.z();
  };
  ForEachRimPoint(disc0, n, scale, add);
  ForEachRimPoint(disc1, n, scale, add);
  std::sort(buffer.begin(), buffer.begin() + m,
            [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
              return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
            });

  // Andrew's monotone chain: counter-clockwise in (a, b), collinear points dropped.
  Eigen::Vector2d* hull = buffer.data() + m;
  int h = 0;
  for (int i = 0; i < m; ++i) {
    while (h >= 2 && Cross(hull[h - 2], hull[h - 1], buffer[i]) <= 0.0) --h;
    hull[h++] = buffer[i];
  }
  for (int i = m - 2, lower = h + 1; i >= 0; --i) {
    while (h >= lower && Cross(hull[h - 2], hull[h - 1], buffer[i]) <= 0.0) --h;
    hull[h++] = buffer[i];
  }
  --h;  // the last point repeats the first
  for (int j = 0; j < h; ++j) buffer[j] = buffer[m + j];
  buffer.resize(h);

  const double fx = camera.fx(), fy = camera.fy(), cx = camera.cx(), cy = camera.cy();
  if (!camera.has_distortion()) {
    for (Eigen::Vector2d& p : buffer) p = Eigen::Vector2d(fx * p.x() + cx, fy * p.y() + cy);
    return;
  }
  // Subdivide each edge in normalised coordinates, then distort: output after
  // the hull, then moved to the front.
  int total = 0;
  auto pieces = [&](int j) {
    const Eigen::Vector2d e = buffer[(j + 1) % h] - buffer[j];
    const double length_px = std::hypot(fx * e.x(), fy * e.y());
    return std::max(1, static_cast<int>(std::ceil(length_px / kMaxDistortedEdgePx)));
  };
  for (int j = 0; j < h; ++j) total += pieces(j);
  buffer.resize(h + total);
  int out = h;
  for (int j = 0; j < h; ++j) {
    const int p = pieces(j);
    const Eigen::Vector2d a = buffer[j];
    const Eigen::Vector2d e = buffer[(j + 1) % h] - a;
    for (int i = 0; i < p; ++i) {
      const Eigen::Vector2d distorted = camera.Distort(a + (static_cast<double>(i) / p) * e);
      buffer[out++] = Eigen::Vector2d(fx * distorted.x() + cx, fy * distorted.y() + cy);
    }
  }
  for (int j = 0; j < total; ++j) buffer[j] = buffer[h + j];
  buffer.resize(total);
}

std::vector<Eigen::Vector2d> FootprintPolygon(const Camera& camera, const body::TruncatedCone& cone,
                                              int samples_per_circle) {
  std::vector<Eigen::Vector2d> polygon;
  FootprintPolygon(camera, cone, samples_per_circle, &polygon);
  return polygon;
}

double PolygonArea(const std::vector<Eigen::Vector2d>& polygon) {
  const int n = static_cast<int>(polygon.size());
  double twice_area = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % n];
    twice_area += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * twice_area;
}

void PolygonPixels(const std::vector<Eigen::Vector2d>& polygon, int width, int height, int stride,
                   std::vector<Eigen::Vector2i>* pixels) {
  CONETRACK_CHECK(stride >= 1, "PolygonPixels needs stride >= 1 (got {})", stride);
  pixels->clear();
  const int n = static_cast<int>(polygon.size());
  if (n < 3) return;
  double y_min = polygon[0].y(), y_max = polygon[0].y();
  for (const Eigen::Vector2d& p : polygon) {
    y_min = std::min(y_min, p.y());
    y_max = std::max(y_max, p.y());
  }
  auto first_on_grid = [stride](double x) {  // smallest multiple of stride >= x, x >= 0
    const long i = static_cast<long>(std::ceil(x));
    return static_cast<int>((i + stride - 1) / stride * stride);
  };
  const int v_first = first_on_grid(std::max(0.0, y_min));
  const int v_last = static_cast<int>(std::min<double>(height - 1, std::floor(y_max)));

  // Crossings of one row: a convex polygon has two, the image of one under
  // moderate distortion a few; a larger heap buffer only past 64.
  constexpr int kInline = 64;
  std::array<double, kInline> inline_crossings;
  std::vector<double> heap_crossings;
  for (int v = v_first; v <= v_last; v += stride) {
    int count = 0;
    double* xs = inline_crossings.data();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d& p = polygon[i];
      const Eigen::Vector2d& q = polygon[i + 1 < n ? i + 1 : 0];
      if ((p.y() <= v) == (q.y() <= v)) continue;
      const double x = p.x() + (v - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
      if (count == kInline) {
        heap_crossings.assign(inline_crossings.begin(), inline_crossings.end());
      }
      if (count >= kInline) {
        heap_crossings.push_back(x);
        xs = heap_crossings.data();
      } else {
        xs[count] = x;
      }
      ++count;
    }
    std::sort(xs, xs + count);
    for (int i = 0; i + 1 < count; i += 2) {
      // Centres u with xs[i] <= u < xs[i + 1].
      const double x0 = std::max(0.0, xs[i]);
      const double x1 = std::min<double>(width, xs[i + 1]);
      if (!(x0 < x1)) continue;
      const int u_end = static_cast<int>(std::ceil(x1));
      for (int u = first_on_grid(x0); u < u_end; u += stride) pixels->emplace_back(u, v);
    }
  }
}

void FootprintPixels(const Camera& camera, const body::TruncatedCone& cone, int samples_per_circle,
                     int stride, Footprint* footprint) {
  FootprintPolygon(camera, cone, samples_per_circle, &footprint->polygon);
  PolygonPixels(footprint->polygon, camera.width(), camera.height(), stride, &footprint->pixels);
}

namespace {

// The joints and the depth order of ProjectBody, from out->parts.
void ProjectJointsAndOrder(const Camera& camera, const body::BodyModel& model,
                           const std::vector<Eigen::Isometry3d>& world_from_part,
                           ProjectedBody* out) {
  out->joints_in_world = body::JointPositions(model, world_from_part);
  for (int j = 0; j < body::kNumJoints; ++j) {
    const Eigen::Vector3d x_in_cam = camera.cam_from_world() * out->joints_in_world.col(j);
    out->joint_in_front[j] = x_in_cam.z() > Camera::kMinDepth;
    out->joints_px.col(j) =
        out->joint_in_front[j] ? camera.ProjectFromCam(x_in_cam) : Eigen::Vector2d::Zero();
  }
  std::iota(out->depth_order.begin(), out->depth_order.end(), 0);
  const std::vector<ProjectedCone>& parts = out->parts;
  std::sort(out->depth_order.begin(), out->depth_order.end(), [&parts](int a, int b) {
    return parts[a].depth < parts[b].depth || (parts[a].depth == parts[b].depth && a < b);
  });
}

}  // namespace

void ProjectBody(const Camera& camera, const body::BodyModel& model,
                 const std::vector<Eigen::Isometry3d>& world_from_part, ProjectedBody* out) {
  const int num_parts = model.NumParts();
  CONETRACK_CHECK(static_cast<int>(world_from_part.size()) == num_parts,
                  "ProjectBody: {} part transforms for a model of {} parts", world_from_part.size(),
                  num_parts);
  out->cones.resize(num_parts);
  out->parts.resize(num_parts);
  out->depth_order.resize(num_parts);
  out->world_from_part = world_from_part;
  for (int i = 0; i < num_parts; ++i) {
    out->cones[i] = body::PartCone(model, i, world_from_part[i]);
    ProjectCone(camera, out->cones[i], &out->parts[i]);
  }
  ProjectJointsAndOrder(camera, model, world_from_part, out);
}

void ReprojectParts(const Camera& camera, const body::BodyModel& model,
                    const std::vector<Eigen::Isometry3d>& world_from_part, uint64_t moved,
                    ProjectedBody* out) {
  const int num_parts = model.NumParts();
  CONETRACK_CHECK(num_parts <= 64, "ReprojectParts handles at most 64 parts (got {})", num_parts);
  if (static_cast<int>(out->parts.size()) != num_parts ||
      static_cast<int>(out->cones.size()) != num_parts ||
      static_cast<int>(out->world_from_part.size()) != num_parts ||
      static_cast<int>(out->depth_order.size()) != num_parts) {
    ProjectBody(camera, model, world_from_part, out);  // nothing to keep
    return;
  }
  CONETRACK_CHECK(static_cast<int>(world_from_part.size()) == num_parts,
                  "ReprojectParts: {} part transforms for a model of {} parts",
                  world_from_part.size(), num_parts);
  for (int i = 0; i < num_parts; ++i) {
    if (!((moved >> i) & 1)) continue;
    out->world_from_part[i] = world_from_part[i];
    out->cones[i] = body::PartCone(model, i, world_from_part[i]);
    ProjectCone(camera, out->cones[i], &out->parts[i]);
  }
  ProjectJointsAndOrder(camera, model, world_from_part, out);
}

ProjectedBody ProjectBody(const Camera& camera, const body::BodyModel& model,
                          const std::vector<Eigen::Isometry3d>& world_from_part) {
  ProjectedBody out;
  ProjectBody(camera, model, world_from_part, &out);
  return out;
}

bool IsOccluded(const ProjectedBody& body, const Camera& camera, int part,
                const Eigen::Vector3d& x_in_world, double tolerance_mm) {
  const int num_parts = static_cast<int>(body.cones.size());
  CONETRACK_CHECK(part >= 0 && part < num_parts, "IsOccluded: part {} out of range [0, {})", part,
                  num_parts);
  const Eigen::Vector3d center = camera.center_in_world();
  const Eigen::Vector3d to_point = x_in_world - center;
  const double distance = to_point.norm();
  if (!(distance > tolerance_mm)) return false;
  const Eigen::Vector3d direction = to_point / distance;
  const double t_max = distance - tolerance_mm;
  for (int j = 0; j < num_parts; ++j) {
    if (j == part) continue;
    const body::TruncatedCone& cone = body.cones[j];
    // Bounding sphere about the axis midpoint through the rims.
    const Eigen::Vector3d mid = 0.5 * (cone.proximal + cone.distal);
    const double half_length = 0.5 * (cone.distal - cone.proximal).norm();
    const double r = std::max(cone.radius_proximal, cone.radius_distal);
    const double t_closest = std::clamp((mid - center).dot(direction), 0.0, t_max);
    if ((center + t_closest * direction - mid).squaredNorm() > half_length * half_length + r * r) {
      continue;
    }
    const std::optional<body::RayHit> hit = body::IntersectRay(cone, center, direction, 0.0);
    if (hit && hit->t < t_max) return true;
  }
  return false;
}

}  // namespace conetrack::camera
