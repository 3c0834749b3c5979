#include "conetrack/synth/renderer.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "conetrack/body/cone.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/random.h"

namespace conetrack::synth {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Hull corners nearer than this (mm, camera z) make a part's box unbounded.
constexpr double kMinHullDepth = 1e-6;
constexpr int kMaxParts = 254;

uint64_t Mix(uint64_t x) { return SplitMix64(x); }

// A unit vector perpendicular to the unit vector u: the x axis made
// orthogonal to u, or the y axis if u is along x.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& u) {
  Eigen::Vector3d r = Eigen::Vector3d::UnitX() - u.x() * u;
  if (r.norm() < 1e-6) r = Eigen::Vector3d::UnitY() - u.y() * u;
  return r.normalized();
}

// One part, in the camera frame, ready for ray casting and texturing.
struct PartInCam {
  int index = -1;                  // part index in the model
  body::TruncatedCone cone;        // the solid, camera frame
  Eigen::Vector3d origin, e1, e2;  // texture frame: proximal centre and the angle's reference axes
  double circumference = 0.0;      // mm
  uint64_t key = 0;                // texture hash key
  // Bounding box in undistorted normalised coordinates (x / z, y / z).
  double a_min = -kInf, a_max = kInf, b_min = -kInf, b_max = kInf;
};

struct Scene {
  std::vector<PartInCam> parts;  // parts that may be visible
  Eigen::Vector3d light_in_cam;  // unit, towards the light
};

Scene BuildScene(const camera::Camera& camera, const body::BodyModel& model,
                 const std::vector<Eigen::Isometry3d>& world_from_part,
                 const Appearance& appearance, const RenderOptions& options) {
  Scene scene;
  scene.light_in_cam = camera.cam_from_world().linear() * options.light_direction.normalized();
  for (int k = 0; k < model.NumParts(); ++k) {
    const body::Part& part = model.part(k);
    const Eigen::Isometry3d cam_from_part = camera.cam_from_world() * world_from_part[k];
    PartInCam p;
    p.index = k;
    p.cone = body::PartCone(model, k, cam_from_part);
    const Eigen::Vector3d axis_in_part = part.direction.normalized();
    p.origin = p.cone.proximal;
    p.e1 = cam_from_part.linear() * Perpendicular(axis_in_part);
    p.e2 = (cam_from_part.linear() * axis_in_part).cross(p.e1);
    p.circumference = 2.0 * kPi * std::max(part.radius_proximal, part.radius_distal);
    p.key = Mix(appearance.texture_seed ^ Mix(static_cast<uint64_t>(k)));

    // Corners of the squares circumscribing both end discs.
    const Eigen::Vector3d u = p.cone.Axis(), q1 = Perpendicular(u), q2 = u.cross(q1);
    bool all_behind = true, any_behind = false;
    double a_min = kInf, a_max = -kInf, b_min = kInf, b_max = -kInf;
    for (const auto& [centre, r] : {std::pair{p.cone.proximal, p.cone.radius_proximal},
                                    std::pair{p.cone.distal, p.cone.radius_distal}}) {
      for (const double s1 : {-1.0, 1.0}) {
        for (const double s2 : {-1.0, 1.0}) {
          const Eigen::Vector3d x = centre + r * (s1 * q1 + s2 * q2);
          if (x.z() <= kMinHullDepth) {
            any_behind = true;
            continue;
          }
          all_behind = false;
          const double a = x.x() / x.z(), b = x.y() / x.z();
          a_min = std::min(a_min, a);
          a_max = std::max(a_max, a);
          b_min = std::min(b_min, b);
          b_max = std::max(b_max, b);
        }
      }
    }
    if (all_behind) continue;  // the whole hull, hence the solid, is behind the camera
    if (!any_behind) {
      p.a_min = a_min;
      p.a_max = a_max;
      p.b_min = b_min;
      p.b_max = b_max;
    }
    scene.parts.push_back(p);
  }
  return scene;
}

// The nearest hit of the ray through normalised (a, b) among `active` parts.
struct Sample {
  int part = -1;  // into Scene::parts, -1 = miss
  body::RayHit hit;
  Eigen::Vector3d dir;  // unit, camera frame
};

void CastRay(const Scene& scene, const std::vector<int>& active, double a, double b,
             Sample* sample) {
  sample->part = -1;
  bool have_dir = false;
  for (const int i : active) {
    const PartInCam& p = scene.parts[i];
    if (a < p.a_min || a > p.a_max || b < p.b_min || b > p.b_max) continue;
    if (!have_dir) {
      sample->dir = Eigen::Vector3d(a, b, 1.0).normalized();
      have_dir = true;
    }
    const std::optional<body::RayHit> hit =
        body::IntersectRay(p.cone, Eigen::Vector3d::Zero(), sample->dir);
    if (hit && (sample->part < 0 || hit->t < sample->hit.t)) {
      sample->part = i;
      sample->hit = *hit;
    }
  }
}

Eigen::Vector3d Shade(const Scene& scene, const Appearance& appearance,
                      const RenderOptions& options, const Sample& sample) {
  const PartInCam& p = scene.parts[sample.part];
  const Eigen::Vector3d q = sample.hit.t * sample.dir - p.origin;
  double w = std::atan2(q.dot(p.e2), q.dot(p.e1)) / (2.0 * kPi);
  if (w < 0.0) w += 1.0;
  if (w >= 1.0) w -= 1.0;
  const Eigen::Vector3d albedo =
      TextureAlbedo(appearance.parts[p.index], p.key, w, sample.hit.s, p.circumference);
  const double lambert = std::max(0.0, sample.hit.normal.dot(scene.light_in_cam));
  const double shading = options.ambient + options.diffuse * lambert;
  return (255.0 * shading * albedo).cwiseMin(255.0);
}

// The composited colour (CV_32FC3, 0..255) with labels and depth, before
// blur, noise and quantisation.
struct LinearRendering {
  cv::Mat colour;
  cv::Mat labels;
  cv::Mat depth;
};

LinearRendering RenderLinear(const camera::Camera& camera, const body::BodyModel& model,
                             const std::vector<Eigen::Isometry3d>& world_from_part,
                             const cv::Mat& background, const Appearance& appearance,
                             const RenderOptions& options) {
  CONETRACK_CHECK(static_cast<int>(world_from_part.size()) == model.NumParts(),
                  "world_from_part has {} frames, the model {} parts", world_from_part.size(),
                  model.NumParts());
  const Scene scene = BuildScene(camera, model, world_from_part, appearance, options);
  const int width = camera.width(), height = camera.height(), n = options.supersampling;
  std::vector<double> offsets(n);
  for (int i = 0; i < n; ++i) offsets[i] = (i + 0.5) / n - 0.5;
  const bool centre_in_grid = n % 2 == 1;
  const double inv_samples = 1.0 / (n * n);
  const bool distorted = camera.has_distortion();
  const double fx = camera.fx(), fy = camera.fy(), cx = camera.cx(), cy = camera.cy();
  auto normalised = [&](double u, double v) -> Eigen::Vector2d {
    if (!distorted) return Eigen::Vector2d((u - cx) / fx, (v - cy) / fy);
    return camera.UndistortPixel(Eigen::Vector2d(u, v));
  };

  LinearRendering out;
  out.colour.create(height, width, CV_32FC3);
  out.labels.create(height, width, CV_8U);
  out.depth.create(height, width, CV_32F);
  const int num_parts = static_cast<int>(scene.parts.size());

#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < height; ++v) {
    // Parts whose box meets this row, and the columns they may cover (the
    // whole row when the camera has distortion).
    std::vector<int> active;
    int u_first = 0, u_last = width - 1;
    if (!distorted) {
      const double b_lo = (v - 0.5 - cy) / fy, b_hi = (v + 0.5 - cy) / fy;
      double a_lo = kInf, a_hi = -kInf;
      for (int i = 0; i < num_parts; ++i) {
        const PartInCam& p = scene.parts[i];
        if (p.b_max < b_lo || p.b_min > b_hi) continue;
        active.push_back(i);
        a_lo = std::min(a_lo, p.a_min);
        a_hi = std::max(a_hi, p.a_max);
      }
      if (!active.empty()) {
        const double u_lo = std::clamp(fx * a_lo + cx - 1.5, -1.0, static_cast<double>(width));
        const double u_hi = std::clamp(fx * a_hi + cx + 1.5, -1.0, static_cast<double>(width));
        u_first = std::max(0, static_cast<int>(std::floor(u_lo)));
        u_last = std::min(width - 1, static_cast<int>(std::ceil(u_hi)));
      }
    } else {
      for (int i = 0; i < num_parts; ++i) active.push_back(i);
    }

    const cv::Vec3b* bg = background.ptr<cv::Vec3b>(v);
    cv::Vec3f* colour = out.colour.ptr<cv::Vec3f>(v);
    uint8_t* labels = out.labels.ptr<uint8_t>(v);
    float* depth = out.depth.ptr<float>(v);
    Sample sample, centre;
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d bg_colour(bg[u][0], bg[u][1], bg[u][2]);
      if (active.empty() || u < u_first || u > u_last) {
        colour[u] = cv::Vec3f(bg[u][0], bg[u][1], bg[u][2]);
        labels[u] = 0;
        depth[u] = 0.0f;
        continue;
      }
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector2d ab = normalised(u + offsets[i], v + offsets[j]);
          CastRay(scene, active, ab.x(), ab.y(), &sample);
          sum += sample.part >= 0 ? Shade(scene, appearance, options, sample) : bg_colour;
          if (centre_in_grid && i == n / 2 && j == n / 2) centre = sample;
        }
      }
      if (!centre_in_grid) {
        const Eigen::Vector2d ab = normalised(u, v);
        CastRay(scene, active, ab.x(), ab.y(), &centre);
      }
      sum *= inv_samples;
      colour[u] = cv::Vec3f(static_cast<float>(sum[0]), static_cast<float>(sum[1]),
                            static_cast<float>(sum[2]));
      if (centre.part >= 0) {
        labels[u] = static_cast<uint8_t>(scene.parts[centre.part].index + 1);
        depth[u] = static_cast<float>(centre.hit.t * centre.dir.z());
      } else {
        labels[u] = 0;
        depth[u] = 0.0f;
      }
    }
  }
  return out;
}

void CheckInputs(const camera::Camera& camera, const body::BodyModel& model,
                 const Appearance& appearance, const RenderOptions& options) {
  options.Check();
  appearance.Check(model);
  if (camera.width() <= 0 || camera.height() <= 0) {
    throw InputError(fmt::format("render: the camera has no image size ({} x {})", camera.width(),
                                 camera.height()));
  }
  if (model.NumParts() > kMaxParts) {
    throw InputError(fmt::format("render: model '{}' has {} parts; labels hold at most {}",
                                 model.name(), model.NumParts(), kMaxParts));
  }
}

// Blur, noise and quantisation (renderer.h, steps 2-4).
Rendering Finish(LinearRendering linear, const RenderOptions& options, uint64_t seed) {
  cv::Mat& colour = linear.colour;
  if (options.blur_sigma_px > 0.0) {
    cv::GaussianBlur(colour, colour, cv::Size(0, 0), options.blur_sigma_px, options.blur_sigma_px,
                     cv::BORDER_REFLECT_101);
  }
  if (options.noise_sigma > 0.0) {
    const int rows = colour.rows, values = colour.cols * colour.channels();
#pragma omp parallel for schedule(static)
    for (int v = 0; v < rows; ++v) {
      Rng rng(seed, {kNoiseStream, static_cast<uint64_t>(v)});
      float* row = colour.ptr<float>(v);
      for (int i = 0; i < values; ++i) {
        row[i] = static_cast<float>(row[i] + options.noise_sigma * rng.Normal());
      }
    }
  }
  Rendering rendering;
  colour.convertTo(rendering.image, CV_8UC3);
  rendering.labels = std::move(linear.labels);
  rendering.depth = std::move(linear.depth);
  return rendering;
}

}  // namespace

void RenderOptions::VisitFields(OptionVisitor& v) {
  v.Integer("supersampling", &supersampling, Range::Closed(1, 8),
            "Antialiasing samples per pixel axis");
  v.Number("ambient", &ambient, Range::AtLeast(0), "Ambient weight of the shading");
  v.Number("diffuse", &diffuse, Range::AtLeast(0), "Diffuse weight of the shading");
  v.Number("noise_sigma", &noise_sigma, Range::AtLeast(0), "Sensor noise sigma (grey levels)");
  v.Number("blur_sigma_px", &blur_sigma_px, Range::Closed(0, 100), "Optical blur sigma (px)");
}

void RenderOptions::Check() const {
  CheckFieldsOf(*this, "render options");
  if (!light_direction.allFinite() || !(light_direction.norm() > 0.0)) {
    throw InputError(
        fmt::format("render options: light_direction must be finite and non-zero (got {}, {}, {})",
                    light_direction.x(), light_direction.y(), light_direction.z()));
  }
  if (!(ambient + diffuse > 0.0)) {
    throw InputError(fmt::format(
        "render options: ambient and diffuse must be >= 0 with a positive sum (got {}, {})",
        ambient, diffuse));
  }
  for (int i = 0; i < 3; ++i) {
    if (!(background_bgr[i] >= 0.0 && background_bgr[i] <= 255.0)) {
      throw InputError(
          fmt::format("render options: background_bgr must be in [0, 255] (got {}, {}, {})",
                      background_bgr[0], background_bgr[1], background_bgr[2]));
    }
  }
}

cv::Mat FitBackground(const cv::Mat& background, int width, int height,
                      const Eigen::Vector3d& fill_bgr) {
  if (width <= 0 || height <= 0) {
    throw InputError(
        fmt::format("background: target size must be positive (got {} x {})", width, height));
  }
  if (background.empty()) {
    return cv::Mat(height, width, CV_8UC3, cv::Scalar(fill_bgr[0], fill_bgr[1], fill_bgr[2]));
  }
  if (background.depth() != CV_8U || background.dims != 2 ||
      (background.channels() != 1 && background.channels() != 3 && background.channels() != 4)) {
    throw InputError(fmt::format(
        "background: expected an 8-bit grey, BGR or BGRA image (got depth {}, {} channels)",
        background.depth(), background.channels()));
  }
  cv::Mat bgr;
  if (background.channels() == 1) {
    cv::cvtColor(background, bgr, cv::COLOR_GRAY2BGR);
  } else if (background.channels() == 4) {
    cv::cvtColor(background, bgr, cv::COLOR_BGRA2BGR);
  } else {
    bgr = background;
  }
  const double scale =
      std::max(static_cast<double>(width) / bgr.cols, static_cast<double>(height) / bgr.rows);
  const int scaled_w = std::max(width, static_cast<int>(std::lround(bgr.cols * scale)));
  const int scaled_h = std::max(height, static_cast<int>(std::lround(bgr.rows * scale)));
  cv::Mat scaled;
  if (scaled_w == bgr.cols && scaled_h == bgr.rows) {
    scaled = bgr;
  } else {
    cv::resize(bgr, scaled, cv::Size(scaled_w, scaled_h), 0, 0,
               scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  const int x0 = (scaled_w - width) / 2, y0 = (scaled_h - height) / 2;
  return scaled(cv::Rect(x0, y0, width, height)).clone();
}

Rendering Render(const camera::Camera& camera, const body::BodyModel& model,
                 const std::vector<Eigen::Isometry3d>& world_from_part, const cv::Mat& background,
                 const Appearance& appearance, const RenderOptions& options, uint64_t seed) {
  CheckInputs(camera, model, appearance, options);
  const cv::Mat fitted =
      FitBackground(background, camera.width(), camera.height(), options.background_bgr);
  return Finish(RenderLinear(camera, model, world_from_part, fitted, appearance, options), options,
                seed);
}

Rendering RenderMotionBlurred(
    const camera::Camera& camera, const body::BodyModel& model,
    const std::vector<std::vector<Eigen::Isometry3d>>& world_from_part_samples,
    const cv::Mat& background, const Appearance& appearance, const RenderOptions& options,
    uint64_t seed) {
  CheckInputs(camera, model, appearance, options);
  if (world_from_part_samples.empty()) {
    throw InputError("render: motion blur needs at least one sub-frame pose");
  }
  const cv::Mat fitted =
      FitBackground(background, camera.width(), camera.height(), options.background_bgr);
  const size_t middle = (world_from_part_samples.size() - 1) / 2;
  LinearRendering result;
  cv::Mat sum;
  for (size_t k = 0; k < world_from_part_samples.size(); ++k) {
    LinearRendering linear =
        RenderLinear(camera, model, world_from_part_samples[k], fitted, appearance, options);
    if (k == 0) {
      sum = linear.colour;
    } else {
      sum += linear.colour;
    }
    if (k == middle) {
      result.labels = linear.labels;
      result.depth = linear.depth;
    }
  }
  result.colour = sum * (1.0 / static_cast<double>(world_from_part_samples.size()));
  return Finish(std::move(result), options, seed);
}

}  // namespace conetrack::synth
