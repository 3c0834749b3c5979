#include "conetrack/likelihood/edge_cue.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "conetrack/core/error.h"
#include "conetrack/likelihood/occlusion.h"

namespace conetrack::likelihood {

namespace {

constexpr int kMaxSamplesPerBoundary = 256;

// Bilinear weights and the four neighbours of a point in an interleaved
// gradient mat (FrameFeatures::gradients), or null when the point is outside.
struct BilinearTap {
  const float* p00 = nullptr;
  const float* p01 = nullptr;
  const float* p10 = nullptr;
  const float* p11 = nullptr;
  float w00 = 0, w01 = 0, w10 = 0, w11 = 0;
};

bool MakeTap(const cv::Mat& grad, double x, double y, BilinearTap* tap) {
  if (!(x >= 0 && y >= 0 && x <= grad.cols - 1 && y <= grad.rows - 1)) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, grad.cols - 1), y1 = std::min(y0 + 1, grad.rows - 1);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  const int channels = grad.channels();
  const float* r0 = grad.ptr<float>(y0);
  const float* r1 = grad.ptr<float>(y1);
  tap->p00 = r0 + x0 * channels;
  tap->p01 = r0 + x1 * channels;
  tap->p10 = r1 + x0 * channels;
  tap->p11 = r1 + x1 * channels;
  tap->w00 = (1 - ax) * (1 - ay);
  tap->w01 = ax * (1 - ay);
  tap->w10 = (1 - ax) * ay;
  tap->w11 = ax * ay;
  return true;
}

// Camera-frame to pixel without distortion (the fast path).
Eigen::Vector2d Pinhole(const camera::Camera& camera, const Eigen::Vector3d& x_in_cam) {
  const double inv_z = 1.0 / x_in_cam.z();
  return {camera.fx() * x_in_cam.x() * inv_z + camera.cx(),
          camera.fy() * x_in_cam.y() * inv_z + camera.cy()};
}

}  // namespace

void EdgeModelOptions::Check() const {
  if (!(std::isfinite(background_scale) && background_scale > 0))
    throw InputError(fmt::format("edge cue: model.background_scale must be > 0 (got {})",
                                 background_scale));
  if (!(std::isfinite(boundary_scale) && boundary_scale > background_scale))
    throw InputError(fmt::format(
        "edge cue: model.boundary_scale must be > model.background_scale = {} (got {})",
        background_scale, boundary_scale));
  if (!(std::isfinite(max_response) && max_response > 0))
    throw InputError(
        fmt::format("edge cue: model.max_response must be > 0 (got {})", max_response));
}

void EdgeCueOptions::Check() const {
  if (!(std::isfinite(sample_spacing_px) && sample_spacing_px > 0))
    throw InputError(
        fmt::format("edge cue: sample_spacing_px must be > 0 (got {})", sample_spacing_px));
  if (min_samples_per_boundary < 1 || min_samples_per_boundary > max_samples_per_boundary ||
      max_samples_per_boundary > kMaxSamplesPerBoundary)
    throw InputError(fmt::format(
        "edge cue: need 1 <= min_samples_per_boundary <= max_samples_per_boundary <= {} (got {} "
        "and {})",
        kMaxSamplesPerBoundary, min_samples_per_boundary, max_samples_per_boundary));
  if (!(std::isfinite(occlusion_tolerance_mm) && occlusion_tolerance_mm >= 0))
    throw InputError(fmt::format("edge cue: occlusion_tolerance_mm must be >= 0 (got {})",
                                 occlusion_tolerance_mm));
  model.Check();
}

EdgeCue::EdgeCue(const EdgeCueOptions& options) : options_(options) {
  options_.Check();
  const double b_off = options_.model.background_scale, b_on = options_.model.boundary_scale;
  log_ratio_at_zero_ = std::log(b_off / b_on);
  log_ratio_slope_ = 1.0 / b_off - 1.0 / b_on;
}

double EdgeCue::SampleLogRatio(double response) const {
  return log_ratio_at_zero_ + log_ratio_slope_ * std::min(response, options_.model.max_response);
}

CueScore EdgeCue::Score(const CueContext& context) const {
  const camera::Camera& camera = context.camera;
  const camera::ProjectedBody& body = context.body;
  const image::FrameFeatures& frame = context.frame;
  const cv::Mat& grad = frame.gradients;
  CONETRACK_CHECK(!grad.empty() && grad.depth() == CV_32F &&
                      grad.channels() == 2 * static_cast<int>(frame.scales.size()),
                  "edge cue: the frame features have no interleaved gradients");
  const int num_scales = static_cast<int>(frame.scales.size());
  const float max_response = static_cast<float>(options_.model.max_response);
  const OcclusionTest occlusion(body, camera, options_.occlusion_tolerance_mm);
  const Eigen::Isometry3d& cam_from_world = camera.cam_from_world();

  int num_points = 0;
  double response_sum = 0.0;  // sum of clipped |f_e| over points and scales
  for (int p = 0; p < static_cast<int>(body.parts.size()); ++p) {
    const camera::ProjectedCone& part = body.parts[p];
    if (!part.in_front || !part.has_boundaries) continue;
    for (const camera::ConeBoundary& boundary : part.boundaries) {
      const double length_px = (boundary.end_px - boundary.start_px).norm();
      const int n = std::clamp(static_cast<int>(std::lround(length_px / options_.sample_spacing_px)),
                               options_.min_samples_per_boundary,
                               options_.max_samples_per_boundary);
      const float c = static_cast<float>(boundary.normal_px.x());
      const float s = static_cast<float>(boundary.normal_px.y());
      const Eigen::Vector3d start_in_cam = cam_from_world * boundary.start_in_world;
      const Eigen::Vector3d step_in_cam =
          cam_from_world.linear() * (boundary.end_in_world - boundary.start_in_world);
      for (int k = 0; k < n; ++k) {
        const double fraction = (k + 0.5) / n;
        const Eigen::Vector3d x_in_cam = start_in_cam + fraction * step_in_cam;
        const Eigen::Vector2d x_px =
            camera.has_distortion() ? camera.ProjectFromCam(x_in_cam) : Pinhole(camera, x_in_cam);
        if (options_.occlusion && occlusion.Candidates(p) != 0) {
          const Eigen::Vector3d x_in_world =
              boundary.start_in_world + fraction * (boundary.end_in_world - boundary.start_in_world);
          if (occlusion.Hidden(p, x_in_world, x_px)) continue;
        }
        ++num_points;
        BilinearTap tap;
        if (!MakeTap(grad, x_px.x() - frame.roi.x, x_px.y() - frame.roi.y, &tap)) continue;
        for (int i = 0; i < num_scales; ++i) {
          const int ch = 2 * i;
          const float fx = tap.w00 * tap.p00[ch] + tap.w01 * tap.p01[ch] + tap.w10 * tap.p10[ch] +
                           tap.w11 * tap.p11[ch];
          const float fy = tap.w00 * tap.p00[ch + 1] + tap.w01 * tap.p01[ch + 1] +
                           tap.w10 * tap.p10[ch + 1] + tap.w11 * tap.p11[ch + 1];
          response_sum += std::min(std::abs(c * fx + s * fy), max_response);
        }
      }
    }
  }
  const int num_samples = num_points * num_scales;
  return CueScore{num_samples * log_ratio_at_zero_ + log_ratio_slope_ * response_sum, num_samples};
}

}  // namespace conetrack::likelihood
