// A ray-casting renderer of a posed body of truncated cones over a real
// background image: synthetic frames with exact ground truth (part labels
// and depth) for testing and training the tracker.
//
// Per sample position x (pixels; (0, 0) is the centre of the top-left pixel,
// camera.h) the ray from the camera centre through x is cast against the
// closed solid of every part (body::IntersectRay), each part restricted to
// its projected bounding box: the box, in undistorted normalised image
// coordinates, of the 8 corners of the squares circumscribing the cone's end
// discs (their convex hull contains the solid, so the box is conservative;
// a part that reaches behind the camera is tested everywhere). The nearest
// hit wins, which gives exact self-occlusion.
//
// Shading (Lambert's cosine law plus an ambient term), at a hit with outward
// unit normal n on part k with albedo a(w, s) (appearance.h):
//   colour = 255 a(w, s) (ambient + diffuse max(0, n . l)),  clamped to 255,
// l the unit direction towards a distant light (world frame).
//
// Pixel value with supersampling n x n: the mean of the colours of the n^2
// samples at offsets ((i + 1/2) / n - 1/2, (j + 1/2) / n - 1/2) px from the
// pixel centre, a sample that misses every part taking the background
// pixel's colour (a box filter: antialiased silhouettes and texture).
// Labels and depth are always those of the ray through the pixel centre:
//   labels(v, u) = k + 1 for the nearest part k, 0 for background;
//   depth(v, u)  = z in the camera frame of the nearest hit (mm; not the
//                  distance along the ray), 0 for background.
//
// Image formation after the geometry, in this order: (1) the mean over
// motion-blur sub-frames of the composited images (RenderMotionBlurred),
// (2) optical blur, a Gaussian of sigma blur_sigma_px (border reflected),
// (3) sensor noise, i.i.d. N(0, noise_sigma^2) grey levels per pixel and
// channel, (4) rounding to 8 bits with saturation. The noise of row v comes
// from Rng(seed, {kNoiseStream, v}), so a rendering is bit-identical for a
// seed whatever the number of OpenMP threads, and the seed changes nothing
// but the noise.
//
// Background rule (FitBackground): the image is scaled uniformly by the
// larger of width / W and height / H, so that it covers the camera's image
// (INTER_AREA when shrinking, INTER_LINEAR when enlarging), then its centre
// is cropped to width x height. Grey images are converted to BGR and BGRA
// images lose alpha. An empty background is a uniform image of
// RenderOptions::background_bgr.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/camera/camera.h"
#include "conetrack/core/options.h"
#include "conetrack/synth/appearance.h"

namespace conetrack::synth {

struct RenderOptions {
  // Samples per pixel along each image axis (n x n per pixel); 1 = no
  // antialiasing. In [1, 8].
  int supersampling = 2;
  // Direction towards the light, world frame (normalised internally; not
  // zero). The default lights from above, slightly in front of and to the
  // right of a person facing +y.
  Eigen::Vector3d light_direction = Eigen::Vector3d(0.3, 0.5, 0.8);
  // Ambient and diffuse weights of the shading, >= 0, ambient + diffuse > 0.
  double ambient = 0.35;
  double diffuse = 0.75;
  // Gaussian sensor noise, standard deviation in grey levels (0..255 scale)
  // per pixel and channel; 0 = none.
  double noise_sigma = 0.0;
  // Gaussian optical blur, sigma in pixels; 0 = none.
  double blur_sigma_px = 0.0;
  // Colour of the background where no background image is given (BGR, 0..255).
  Eigen::Vector3d background_bgr = Eigen::Vector3d(128, 128, 128);

  // The table (core/options.h) of the numbers: supersampling, ambient,
  // diffuse, noise_sigma, blur_sigma_px (light_direction and background_bgr,
  // vectors, are set in code).
  void VisitFields(OptionVisitor& v);
  // Throws InputError naming the field that is out of range.
  void Check() const;
};

struct Rendering {
  cv::Mat image;   // CV_8UC3, BGR
  cv::Mat labels;  // CV_8U: 0 = background, part index + 1
  cv::Mat depth;   // CV_32F: camera-frame z of the nearest surface (mm), 0 = background
};

// Stream id of the sensor noise: row v draws from Rng(seed, {kNoiseStream, v}).
inline constexpr uint64_t kNoiseStream = 0x5e750;

// Renders the body with parts at `world_from_part` (size model.NumParts(),
// e.g. from body::ForwardKinematics) seen by `camera` over `background` (any
// size, CV_8UC1, CV_8UC3 or CV_8UC4; may be empty). Throws InputError on
// invalid options, appearance or background; the model may have at most 254
// parts. Rows run in parallel (OpenMP).
Rendering Render(const camera::Camera& camera, const body::BodyModel& model,
                 const std::vector<Eigen::Isometry3d>& world_from_part, const cv::Mat& background,
                 const Appearance& appearance, const RenderOptions& options, uint64_t seed);

// Motion blur: the image is the mean of the composited renderings of the
// sub-frame poses `world_from_part_samples` (e.g. evenly spread over the
// shutter interval), each antialiased as in Render, followed by blur and
// noise once. Labels and depth are those of the middle sample, index
// (size - 1) / 2. With one sample this equals Render.
Rendering RenderMotionBlurred(
    const camera::Camera& camera, const body::BodyModel& model,
    const std::vector<std::vector<Eigen::Isometry3d>>& world_from_part_samples,
    const cv::Mat& background, const Appearance& appearance, const RenderOptions& options,
    uint64_t seed);

// `background` fitted to width x height by the rule in the file comment,
// as CV_8UC3; a uniform `fill_bgr` image if `background` is empty.
cv::Mat FitBackground(const cv::Mat& background, int width, int height,
                      const Eigen::Vector3d& fill_bgr = Eigen::Vector3d(128, 128, 128));

}  // namespace conetrack::synth
