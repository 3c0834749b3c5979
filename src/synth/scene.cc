#include "conetrack/synth/scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"

namespace conetrack::synth {
namespace {

constexpr int kRimVertices = 12;
constexpr double kMinVertexDepth = 10.0;  // mm
constexpr double kOutsideBox = 100.0;  // mm: nearest camera distance beyond the box's half-diagonal
constexpr double kMaxDistance = 1e7;   // mm
constexpr int kBisections = 50;

// Vertices of the 12-gons circumscribing both end discs of every cone.
void AppendHullVertices(const body::BodyPose& pose, std::vector<Eigen::Vector3d>* vertices) {
  const body::BodyModel& model = pose.model();
  const std::vector<Eigen::Isometry3d> frames = body::ForwardKinematics(pose);
  const double inflate = 1.0 / std::cos(kPi / kRimVertices);
  for (int k = 0; k < model.NumParts(); ++k) {
    const body::TruncatedCone cone = body::PartCone(model, k, frames[k]);
    const Eigen::Vector3d u = cone.Axis();
    Eigen::Vector3d q1 = Eigen::Vector3d::UnitX() - u.x() * u;
    if (q1.norm() < 1e-6) q1 = Eigen::Vector3d::UnitY() - u.y() * u;
    q1.normalize();
    const Eigen::Vector3d q2 = u.cross(q1);
    for (const auto& [centre, r] : {std::pair{cone.proximal, cone.radius_proximal},
                                    std::pair{cone.distal, cone.radius_distal}}) {
      for (int i = 0; i < kRimVertices; ++i) {
        const double angle = 2.0 * kPi * i / kRimVertices;
        vertices->push_back(centre + inflate * r * (std::cos(angle) * q1 + std::sin(angle) * q2));
      }
    }
  }
}

std::vector<Eigen::Vector3d> HullVertices(const std::vector<body::BodyPose>& poses) {
  std::vector<Eigen::Vector3d> vertices;
  for (const body::BodyPose& pose : poses) AppendHullVertices(pose, &vertices);
  return vertices;
}

// Largest focal length (px) at which every vertex projects inside the image
// with the margin, for a centred principal point; 0 if a vertex is not in
// front of the camera.
double MaxFocal(const Eigen::Isometry3d& cam_from_world,
                const std::vector<Eigen::Vector3d>& vertices,
                const SequenceCameraOptions& options) {
  double max_a = 0.0, max_b = 0.0;
  for (const Eigen::Vector3d& v : vertices) {
    const Eigen::Vector3d x = cam_from_world * v;
    if (x.z() <= kMinVertexDepth) return 0.0;
    max_a = std::max(max_a, std::abs(x.x() / x.z()));
    max_b = std::max(max_b, std::abs(x.y() / x.z()));
  }
  const double half_w = 0.5 * (options.width - 1) - options.margin_px;
  const double half_h = 0.5 * (options.height - 1) - options.margin_px;
  const double f_w = max_a > 0.0 ? half_w / max_a : std::numeric_limits<double>::infinity();
  const double f_h = max_b > 0.0 ? half_h / max_b : std::numeric_limits<double>::infinity();
  return std::min(f_w, f_h);
}

}  // namespace

void SequenceCameraOptions::VisitFields(OptionVisitor& v) {
  v.Integer("width", &width, Range::Above(0), "Image width (px)");
  v.Integer("height", &height, Range::Above(0), "Image height (px)");
  v.Number("horizontal_fov_rad", &horizontal_fov_rad, Range::ClosedOpen(0, kPi),
           "Horizontal field of view (rad); 0 = the narrowest that fits at distance_mm");
  v.Number("distance_mm", &distance_mm, Range::AtLeast(0),
           "Horizontal camera distance (mm); 0 = the nearest that keeps the sequence in view");
  v.Number("camera_height_mm", &camera_height_mm, Range::Any(),
           "Camera height above the floor (mm)");
  v.Number("azimuth_rad", &azimuth_rad, Range::Any(),
           "Camera azimuth about +z from the subject's facing direction (rad): 0 frontal, -pi/2 "
           "from the subject's right");
  v.Number("margin_px", &margin_px, Range::AtLeast(0),
           "Free border kept around the body (px), below half the image's smaller side");
}

void SequenceCameraOptions::Check() const {
  CheckFieldsOf(*this, "camera placement");
  if (horizontal_fov_rad == 0.0 && distance_mm == 0.0) {
    throw InputError("camera placement: give horizontal_fov_rad or distance_mm (or both)");
  }
  if (!(margin_px < 0.5 * (std::min(width, height) - 1))) {
    throw InputError(fmt::format("camera placement: margin_px must be in [0, {}) (got {})",
                                 0.5 * (std::min(width, height) - 1), margin_px));
  }
}

void CameraPlacement::VisitFields(OptionVisitor& v) {
  v.Integer("width", &width, Range::Above(0), "Image width (px)");
  v.Integer("height", &height, Range::Above(0), "Image height (px)");
  v.Number("distance_mm", &distance_mm, Range::AtLeast(0),
           "Horizontal camera distance (mm); 0 = nearest that keeps the body in view");
  v.Number("camera_height_mm", &camera_height_mm, Range::Any(),
           "Camera height above the floor (mm)");
  v.Number("azimuth_deg", &azimuth_deg, Range::Any(),
           "Camera azimuth about +z from the subject's facing direction (deg): 0 frontal, -90 "
           "from the subject's right, 180 from behind");
  v.Number("fov_deg", &fov_deg, Range::ClosedOpen(0, 180),
           "Horizontal field of view (deg); 0 = the narrowest that fits at the distance");
}

void CameraPlacement::Check() const {
  CheckFieldsOf(*this, "camera placement");
  if (fov_deg == 0.0 && distance_mm == 0.0)
    throw InputError("camera placement: give fov_deg or distance_mm (or both)");
}

SequenceCameraOptions CameraPlacement::ToOptions() const {
  SequenceCameraOptions options;
  options.width = width;
  options.height = height;
  options.horizontal_fov_rad = DegToRad(fov_deg);
  options.distance_mm = distance_mm;
  options.camera_height_mm = camera_height_mm;
  options.azimuth_rad = DegToRad(azimuth_deg);
  return options;
}

camera::Camera CameraForSequence(const std::vector<body::BodyPose>& poses,
                                 const SequenceCameraOptions& options) {
  options.Check();
  if (poses.empty()) throw InputError("camera placement: the sequence has no poses");
  const std::vector<Eigen::Vector3d> vertices = HullVertices(poses);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d target = 0.5 * (lo + hi);

  Eigen::Vector3d facing = Eigen::Vector3d::Zero();
  for (const body::BodyPose& pose : poses) facing += pose.GlobalRotation().col(1);
  facing.z() = 0.0;
  facing = facing.norm() > 1e-9 ? facing.normalized() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(facing);
  const Eigen::Vector3d horizontal =
      std::cos(options.azimuth_rad) * facing + std::sin(options.azimuth_rad) * side;

  auto cam_from_world_at = [&](double distance) {
    const Eigen::Vector3d eye(target.x() + distance * horizontal.x(),
                              target.y() + distance * horizontal.y(), options.camera_height_mm);
    return camera::LookAt(eye, target);
  };
  auto focal_of_fov = [&](double fov) { return 0.5 * options.width / std::tan(0.5 * fov); };

  double distance = options.distance_mm, fov = options.horizontal_fov_rad;
  if (distance == 0.0) {
    const double f = focal_of_fov(fov);
    const double half_diagonal = 0.5 * Eigen::Vector2d(hi.x() - lo.x(), hi.y() - lo.y()).norm();
    double near = half_diagonal + kOutsideBox;
    if (MaxFocal(cam_from_world_at(near), vertices, options) < f) {
      double far = 2.0 * near;
      while (MaxFocal(cam_from_world_at(far), vertices, options) < f) {
        near = far;
        far *= 2.0;
        if (far > kMaxDistance) {
          throw InputError(
              fmt::format("camera placement: the sequence does not fit at any distance up to {} mm",
                          kMaxDistance));
        }
      }
      for (int i = 0; i < kBisections; ++i) {
        const double mid = 0.5 * (near + far);
        (MaxFocal(cam_from_world_at(mid), vertices, options) >= f ? far : near) = mid;
      }
      near = far;
    }
    distance = near;
  } else if (fov == 0.0) {
    const double f = MaxFocal(cam_from_world_at(distance), vertices, options);
    if (!(f > 0.0)) {
      throw InputError(fmt::format(
          "camera placement: at distance {} mm part of the body is not in front of the camera",
          distance));
    }
    fov = 2.0 * std::atan(0.5 * options.width / f);
  }
  return camera::Camera::FromFieldOfView(options.width, options.height, fov,
                                         cam_from_world_at(distance));
}

bool SequenceInView(const camera::Camera& camera, const std::vector<body::BodyPose>& poses,
                    double margin_px) {
  for (const Eigen::Vector3d& v : HullVertices(poses)) {
    Eigen::Vector2d pixel;
    if (!camera.Project(v, &pixel)) return false;
    if (pixel.x() < margin_px || pixel.x() > camera.width() - 1 - margin_px ||
        pixel.y() < margin_px || pixel.y() > camera.height() - 1 - margin_px) {
      return false;
    }
  }
  return true;
}

}  // namespace conetrack::synth
