#include "conetrack/synth/sample_sheet.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "conetrack/body/kinematics.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/core/error.h"

namespace conetrack::synth {
namespace {

// Space kept around the body in a tile (mm) and the camera's horizontal field of view.
constexpr double kMarginMm = 100.0;
constexpr double kFovRad = 30.0 * std::numbers::pi / 180.0;

// Side-view axes of the start pose: forward (where it faces, horizontal),
// up (+z) and right (forward x up).
struct ViewAxes {
  Eigen::Vector3d forward, up, right;
};

ViewAxes SideAxes(const body::BodyPose& start) {
  Eigen::Vector3d forward = start.GlobalRotation() * Eigen::Vector3d::UnitY();
  forward.z() = 0.0;
  if (forward.norm() < 1e-6) forward = Eigen::Vector3d::UnitY();  // lying face up or down
  forward.normalize();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  return {forward, up, forward.cross(up)};
}

// The bounds of `poses`' cones along the axes: forward [a_min, a_max], up
// [b_min, b_max], right up to c_max.
struct AxisBounds {
  double a_min = std::numeric_limits<double>::infinity(), a_max = -a_min;
  double b_min = a_min, b_max = -a_min, c_max = -a_min;
};

AxisBounds Bounds(const std::vector<body::BodyPose>& poses, const ViewAxes& axes) {
  AxisBounds k;
  for (const body::BodyPose& pose : poses)
    for (const body::TruncatedCone& cone :
         body::WorldCones(pose.model(), body::ForwardKinematics(pose)))
      for (const auto& [p, r] : {std::pair{cone.proximal, cone.radius_proximal},
                                 std::pair{cone.distal, cone.radius_distal}}) {
        const double a = p.dot(axes.forward), b = p.dot(axes.up), c = p.dot(axes.right);
        k.a_min = std::min(k.a_min, a - r);
        k.a_max = std::max(k.a_max, a + r);
        k.b_min = std::min(k.b_min, b - r);
        k.b_max = std::max(k.b_max, b + r);
        k.c_max = std::max(k.c_max, c + r);
      }
  return k;
}

cv::Scalar PartColour(const std::string& name) {
  if (name.starts_with("left")) return {200, 120, 40};  // BGR: blue
  if (name.starts_with("right")) return {50, 50, 210};  // red
  return {150, 150, 150};                               // grey
}

// The ground line: two far-apart points on the floor at the depth of the
// nearest body point projected at the tile's centre column.
void DrawGroundLine(const camera::Camera& camera, const camera::ProjectedBody& body,
                    double ground_z, cv::Mat* tile) {
  const Eigen::Matrix3d world_from_cam = camera.cam_from_world().linear().transpose();
  const Eigen::Vector3d forward = world_from_cam.col(0);
  const Eigen::Vector3d view = world_from_cam.col(2);
  double depth = std::numeric_limits<double>::infinity();
  for (const camera::ProjectedCone& p : body.parts)
    if (p.in_front) depth = std::min(depth, p.min_depth);
  if (!std::isfinite(depth)) return;
  Eigen::Vector3d on_floor = camera.center_in_world() + view * depth;
  on_floor.z() = ground_z;
  const Eigen::Vector2d u0 =
      camera.ProjectFromCam(camera.cam_from_world() * (on_floor - 1e5 * forward));
  const Eigen::Vector2d u1 =
      camera.ProjectFromCam(camera.cam_from_world() * (on_floor + 1e5 * forward));
  cv::line(*tile, cv::Point2d(u0.x(), u0.y()), cv::Point2d(u1.x(), u1.y()),
           cv::Scalar(120, 160, 120), 1, cv::LINE_AA);
}

void Label(cv::Mat* image, const std::string& text, cv::Point origin) {
  cv::putText(*image, text, origin, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(40, 40, 40), 1,
              cv::LINE_AA);
}

}  // namespace

camera::Camera SideViewCamera(const std::vector<body::BodyPose>& poses, const body::BodyPose& start,
                              int width, int height) {
  const ViewAxes axes = SideAxes(start);
  const AxisBounds k = Bounds(poses, axes);
  const double extent_a = k.a_max - k.a_min + 2 * kMarginMm;
  const double extent_b = k.b_max - k.b_min + 2 * kMarginMm;
  const double f = (width / 2.0) / std::tan(kFovRad / 2.0);
  // Every point is at depth >= distance, where extent/2 spans at most half the tile.
  const double distance = std::max(extent_a * f / width, extent_b * f / height);
  const Eigen::Vector3d centre = 0.5 * (k.a_min + k.a_max) * axes.forward +
                                 0.5 * (k.b_min + k.b_max) * axes.up +
                                 (k.c_max + distance) * axes.right;
  Eigen::Matrix3d cam_from_world_rotation;
  cam_from_world_rotation.row(0) = axes.forward.transpose();  // image x: forward
  cam_from_world_rotation.row(1) = -axes.up.transpose();      // image y: down
  cam_from_world_rotation.row(2) = -axes.right.transpose();   // viewing direction
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();
  cam_from_world.linear() = cam_from_world_rotation;
  cam_from_world.translation() = -cam_from_world_rotation * centre;
  return camera::Camera::FromFieldOfView(width, height, kFovRad, cam_from_world);
}

double LowestPoint(const std::vector<body::BodyPose>& poses) {
  double z = std::numeric_limits<double>::infinity();
  for (const body::BodyPose& pose : poses)
    for (const body::TruncatedCone& cone :
         body::WorldCones(pose.model(), body::ForwardKinematics(pose)))
      z = std::min(
          {z, cone.proximal.z() - cone.radius_proximal, cone.distal.z() - cone.radius_distal});
  return z;
}

cv::Mat DrawConesTile(const camera::Camera& camera, const body::BodyPose& pose, double ground_z) {
  cv::Mat tile(camera.height(), camera.width(), CV_8UC3, cv::Scalar(245, 245, 245));
  const camera::ProjectedBody body =
      camera::ProjectBody(camera, pose.model(), body::ForwardKinematics(pose));
  DrawGroundLine(camera, body, ground_z, &tile);
  std::vector<cv::Point> points;
  for (auto it = body.depth_order.rbegin(); it != body.depth_order.rend(); ++it) {
    const int part = *it;
    if (!body.parts[part].in_front) continue;
    const std::vector<Eigen::Vector2d> polygon =
        camera::FootprintPolygon(camera, body.cones[part], 24);
    if (polygon.size() < 3) continue;
    points.clear();
    for (const Eigen::Vector2d& p : polygon)
      points.emplace_back(cvRound(p.x() * 16), cvRound(p.y() * 16));
    const cv::Scalar colour = PartColour(pose.model().part(part).name);
    cv::fillConvexPoly(tile, points, colour, cv::LINE_AA, 4);
    cv::polylines(tile, points, true, colour * 0.6, 1, cv::LINE_AA, 4);
  }
  return tile;
}

void SampleSheetOptions::VisitFields(OptionVisitor& v) {
  v.Integer("tile_width", &tile_width, Range::Closed(32, 2048), "Tile width (px)");
  v.Integer("tile_height", &tile_height, Range::Closed(32, 2048), "Tile height (px)");
}

void SampleSheetOptions::Check() const { CheckFieldsOf(*this, "sample sheet"); }

SampleSheet::SampleSheet(std::vector<std::vector<body::BodyPose>> samples,
                         const body::BodyPose& start, const SampleSheetOptions& options)
    : samples_(std::move(samples)), options_(options) {
  options_.Check();
  CONETRACK_CHECK(!samples_.empty() && !samples_.front().empty());
  for (const std::vector<body::BodyPose>& sample : samples_) {
    CONETRACK_CHECK(sample.size() == samples_.front().size());
    cameras_.push_back(SideViewCamera(sample, start, options_.tile_width, options_.tile_height));
    ground_.push_back(LowestPoint(sample));
  }
}

std::vector<int> SampleSheet::StripColumns(int every) const {
  CONETRACK_CHECK(every >= 1);
  std::vector<int> columns;
  for (int f = 0; f <= NumFrames(); f += every) columns.push_back(f);
  return columns;
}

cv::Mat SampleSheet::Strip(const std::vector<int>& columns) const {
  const int w = options_.tile_width, h = options_.tile_height;
  const int k_count = NumSamples(), c_count = static_cast<int>(columns.size());
  cv::Mat image(kSheetHeaderHeight + k_count * h, kSheetLabelWidth + c_count * w, CV_8UC3,
                cv::Scalar(255, 255, 255));
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < k_count; ++k)
    for (int c = 0; c < c_count; ++c)
      DrawConesTile(cameras_[k], samples_[k][columns[c]], ground_[k])
          .copyTo(image(cv::Rect(kSheetLabelWidth + c * w, kSheetHeaderHeight + k * h, w, h)));
  for (int c = 0; c < c_count; ++c) {
    Label(&image, fmt::format("f {}", columns[c]),
          {kSheetLabelWidth + c * w + 4, kSheetHeaderHeight - 7});
    if (c > 0)
      cv::line(image, {kSheetLabelWidth + c * w, kSheetHeaderHeight},
               {kSheetLabelWidth + c * w, image.rows - 1}, cv::Scalar(210, 210, 210));
  }
  for (int k = 0; k < k_count; ++k) {
    Label(&image, std::to_string(k + 1), {6, kSheetHeaderHeight + k * h + h / 2});
    if (k > 0)
      cv::line(image, {kSheetLabelWidth, kSheetHeaderHeight + k * h},
               {image.cols - 1, kSheetHeaderHeight + k * h}, cv::Scalar(210, 210, 210));
  }
  return image;
}

int SampleSheet::GridColumns() const {
  return static_cast<int>(std::ceil(std::sqrt(static_cast<double>(NumSamples()))));
}

int SampleSheet::GridRows() const { return (NumSamples() + GridColumns() - 1) / GridColumns(); }

cv::Size SampleSheet::VideoSize() const {
  const int width = GridColumns() * options_.tile_width;
  const int height = kSheetHeaderHeight + GridRows() * options_.tile_height;
  return {width + width % 2, height + height % 2};
}

cv::Mat SampleSheet::VideoFrame(int f, const std::string& title) const {
  const int w = options_.tile_width, h = options_.tile_height, grid_cols = GridColumns();
  const cv::Size size = VideoSize();
  cv::Mat image(size.height, size.width, CV_8UC3, cv::Scalar(255, 255, 255));
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < NumSamples(); ++k) {
    const int row = k / grid_cols, col = k % grid_cols;
    cv::Mat tile = DrawConesTile(cameras_[k], samples_[k][f], ground_[k]);
    Label(&tile, std::to_string(k + 1), {4, 14});
    tile.copyTo(image(cv::Rect(col * w, kSheetHeaderHeight + row * h, w, h)));
  }
  Label(&image, title, {4, kSheetHeaderHeight - 7});
  return image;
}

}  // namespace conetrack::synth
