#include "conetrack/synth/renderer.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "conetrack/body/cone.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/rotation.h"
#include "conetrack/synth/scene.h"
#include "conetrack/synth/walking.h"
#include "synth/synth_fixtures.h"
#include "testing/testing.h"

namespace conetrack::synth {
namespace {

using Frames = std::vector<Eigen::Isometry3d>;

// The nearest part and camera depth along the ray through `pixel`, computed
// independently of the renderer: the camera module's ray in the world and
// body::IntersectRay against the world cones.
struct AnalyticHit {
  int part = -1;
  double depth = 0.0;
};

AnalyticHit CastAnalytic(const camera::Camera& camera, const std::vector<body::TruncatedCone>& cones,
                         const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d origin = camera.center_in_world(), dir = camera.RayInWorld(pixel);
  AnalyticHit best;
  double best_t = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < cones.size(); ++k) {
    const auto hit = body::IntersectRay(cones[k], origin, dir);
    if (hit && hit->t < best_t) {
      best_t = hit->t;
      best.part = static_cast<int>(k);
      best.depth = (camera.cam_from_world() * (origin + hit->t * dir)).z();
    }
  }
  return best;
}

std::vector<body::BodyPose> ShortWalk(int frames, double fps = 15.0) {
  WalkingOptions walk;
  walk.start_xy_mm = {0.0, -700.0};
  return WalkingGait(testing::FullBody(), walk).Sequence(fps, frames);
}

RenderOptions Plain() {
  RenderOptions options;
  options.supersampling = 1;
  return options;
}

Rendering RenderPose(const camera::Camera& camera, const body::BodyPose& pose, const RenderOptions& options,
                     uint64_t seed = 1, const cv::Mat& background = cv::Mat()) {
  return Render(camera, pose.model(), body::ForwardKinematics(pose), background,
                Appearance::Default(pose.model()), options, seed);
}

bool SameMat(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

TEST(Renderer, OutputsHaveTheDocumentedTypes) {
  const auto pose = testing::StandingPose(testing::FullBody());
  const camera::Camera camera = testing::LookingCamera({3000, 500, 1200}, {0, 0, 900}, 320, 240);
  const Rendering r = RenderPose(camera, pose, RenderOptions{});
  EXPECT_EQ(r.image.type(), CV_8UC3);
  EXPECT_EQ(r.labels.type(), CV_8U);
  EXPECT_EQ(r.depth.type(), CV_32F);
  EXPECT_EQ(r.image.size(), cv::Size(320, 240));
  double max_label = 0;
  cv::minMaxLoc(r.labels, nullptr, &max_label);
  EXPECT_LE(max_label, pose.model().NumParts());
  EXPECT_GT(cv::countNonZero(r.labels), 2000);
  // Depth is set exactly where a part is.
  EXPECT_EQ(cv::countNonZero(r.labels > 0), cv::countNonZero(r.depth > 0));
}

TEST(Renderer, GroundTruthJointsLieInsideTheSilhouette) {
  const std::vector<body::BodyPose> walk = ShortWalk(20);
  for (const double azimuth : {-kPi / 2, kPi / 4, kPi}) {
    SequenceCameraOptions placement;
    placement.azimuth_rad = azimuth;
    const camera::Camera camera = CameraForSequence(walk, placement);
    for (const body::BodyPose& pose : walk) {
      const Rendering r = RenderPose(camera, pose, Plain());
      const body::Joints3d joints = body::JointPositions(pose);
      for (int j = 0; j < body::kNumJoints; ++j) {
        Eigen::Vector2d x;
        if (!camera.Project(joints.col(j), &x) || !camera.InImage(x)) continue;
        bool inside = false;
        for (int v = static_cast<int>(std::floor(x.y() - 1)); v <= static_cast<int>(std::ceil(x.y() + 1)); ++v) {
          for (int u = static_cast<int>(std::floor(x.x() - 1)); u <= static_cast<int>(std::ceil(x.x() + 1)); ++u) {
            if (u < 0 || v < 0 || u >= camera.width() || v >= camera.height()) continue;
            if (std::abs(u - x.x()) > 1.0 || std::abs(v - x.y()) > 1.0) continue;
            inside = inside || r.labels.at<uint8_t>(v, u) > 0;
          }
        }
        EXPECT_TRUE(inside) << body::kJointNames[j] << " at " << x.transpose() << ", azimuth " << azimuth;
      }
    }
  }
}

// A side view of a standing body with the right arm swung forward: from the
// right the arm is in front of the torso, from the left it is behind it.
TEST(Renderer, NearerPartWinsWhereAnArmOverlapsTheTorso) {
  const auto model = testing::FullBody();
  body::BodyPose pose = testing::StandingPose(model);
  pose.Set("right_shoulder_flexion", 0.5);
  pose.Set("right_shoulder_abduction", 0.1);
  const Frames frames = body::ForwardKinematics(pose);
  const int torso = model->RequirePart("torso"), arm = model->RequirePart("right_upper_arm");
  const std::vector<body::TruncatedCone> cones = body::WorldCones(*model, frames);
  const Eigen::Vector3d arm_middle = frames[arm] * Eigen::Vector3d(0, 0, -145);
  for (const double side : {1.0, -1.0}) {
    const camera::Camera camera = testing::LookingCamera({side * 3000, 0, 1300}, {0, 0, 1200});
    const Rendering r = RenderPose(camera, pose, RenderOptions{});
    Eigen::Vector2d x;
    ASSERT_TRUE(camera.Project(arm_middle, &x));
    const int u = static_cast<int>(std::lround(x.x())), v = static_cast<int>(std::lround(x.y()));
    const Eigen::Vector2d pixel(u, v);
    const Eigen::Vector3d origin = camera.center_in_world(), dir = camera.RayInWorld(pixel);
    const auto arm_hit = body::IntersectRay(cones[arm], origin, dir);
    const auto torso_hit = body::IntersectRay(cones[torso], origin, dir);
    ASSERT_TRUE(arm_hit && torso_hit) << "both parts must cover the pixel";
    const int nearer = arm_hit->t < torso_hit->t ? arm : torso;
    EXPECT_EQ(nearer, side > 0 ? arm : torso);
    EXPECT_EQ(r.labels.at<uint8_t>(v, u), nearer + 1) << (side > 0 ? "from the right" : "from the left");
    const double nearer_depth = (camera.cam_from_world() *
                                 (origin + std::min(arm_hit->t, torso_hit->t) * dir)).z();
    const double farther_depth = (camera.cam_from_world() *
                                  (origin + std::max(arm_hit->t, torso_hit->t) * dir)).z();
    EXPECT_NEAR(r.depth.at<float>(v, u), nearer_depth, 0.01);
    EXPECT_LT(r.depth.at<float>(v, u), farther_depth - 50.0);
    // The arm's pixels: many from the right, far fewer from the left (hidden).
    const int arm_pixels = cv::countNonZero(r.labels == arm + 1);
    if (side > 0) {
      EXPECT_GT(arm_pixels, 1500);
    } else {
      EXPECT_LT(arm_pixels, 600);
    }
  }
}

// Compares labels and depth with CastAnalytic on every other pixel.
void ExpectAnalyticDepthAndLabels(const camera::Camera& camera, const std::vector<body::BodyPose>& poses,
                                  const RenderOptions& options) {
  int foreground = 0, mismatched = 0;
  double worst_depth_error = 0.0;
  for (const body::BodyPose& pose : poses) {
    const Frames frames = body::ForwardKinematics(pose);
    const std::vector<body::TruncatedCone> cones = body::WorldCones(pose.model(), frames);
    const Rendering r = Render(camera, pose.model(), frames, cv::Mat(), Appearance::Default(pose.model()),
                               options, 3);
    for (int v = 0; v < camera.height(); v += 2) {
      for (int u = 0; u < camera.width(); u += 2) {
        const AnalyticHit hit = CastAnalytic(camera, cones, Eigen::Vector2d(u, v));
        const int label = r.labels.at<uint8_t>(v, u);
        foreground += hit.part >= 0;
        if (label != hit.part + 1) {
          ++mismatched;
          continue;
        }
        if (hit.part < 0) {
          ASSERT_EQ(r.depth.at<float>(v, u), 0.0f);
        } else {
          worst_depth_error = std::max(worst_depth_error, std::abs(r.depth.at<float>(v, u) - hit.depth));
        }
      }
    }
  }
  ASSERT_GT(foreground, 3000);
  // Only rays grazing a rim can differ (rounding in another frame).
  EXPECT_LE(mismatched, foreground / 1000 + 1);
  EXPECT_LT(worst_depth_error, 0.01);  // mm; float32 depth near 4 m has 0.0005 mm steps
}

TEST(Renderer, DepthAndLabelsEqualAnalyticRayCasting) {
  const std::vector<body::BodyPose> walk = ShortWalk(8, 6.0);
  SequenceCameraOptions placement;
  placement.azimuth_rad = -kPi / 3;
  const camera::Camera camera = CameraForSequence(walk, placement);
  // Supersampled: labels and depth still come from the pixel centres.
  ExpectAnalyticDepthAndLabels(camera, {walk[1], walk[5]}, RenderOptions{});
}

TEST(Renderer, DepthAndLabelsEqualAnalyticRayCastingUnderLensDistortion) {
  const std::vector<body::BodyPose> walk = ShortWalk(8, 6.0);
  const camera::Camera pinhole = CameraForSequence(walk, SequenceCameraOptions{});
  Eigen::VectorXd distortion(5);
  distortion << -0.25, 0.08, 0.002, -0.001, 0.0;  // barrel, as a wide camcorder lens
  const camera::Camera camera(pinhole.width(), pinhole.height(), pinhole.camera_matrix(), distortion,
                              pinhole.cam_from_world());
  ExpectAnalyticDepthAndLabels(camera, {walk[2]}, Plain());
}

TEST(Renderer, SilhouetteAgreesWithTheUnionOfFootprintPolygons) {
  const std::vector<body::BodyPose> walk = ShortWalk(10);
  const camera::Camera camera = CameraForSequence(walk, SequenceCameraOptions{});
  for (size_t f = 0; f < walk.size(); f += 3) {
    const Frames frames = body::ForwardKinematics(walk[f]);
    const Rendering r = RenderPose(camera, walk[f], Plain());
    cv::Mat footprint = cv::Mat::zeros(camera.height(), camera.width(), CV_8U);
    std::vector<Eigen::Vector2i> pixels;
    for (const body::TruncatedCone& cone : body::WorldCones(walk[f].model(), frames)) {
      camera::PolygonPixels(camera::FootprintPolygon(camera, cone, 64), camera.width(), camera.height(), 1,
                            &pixels);
      for (const Eigen::Vector2i& p : pixels) footprint.at<uint8_t>(p.y(), p.x()) = 1;
    }
    const cv::Mat silhouette = r.labels > 0;
    const double intersection = cv::countNonZero(silhouette & (footprint > 0));
    const double union_ = cv::countNonZero(silhouette | (footprint > 0));
    EXPECT_GT(intersection / union_, 0.97) << "frame " << f;
    EXPECT_GT(union_, 3000);
  }
}

TEST(Renderer, IsBitIdenticalForAnyThreadCount) {
  const std::vector<body::BodyPose> walk = ShortWalk(3);
  const camera::Camera camera = CameraForSequence(walk, SequenceCameraOptions{});
  RenderOptions options;
  options.noise_sigma = 3.0;
  options.blur_sigma_px = 0.8;
  std::vector<Frames> sub_frames;
  for (const body::BodyPose& pose : walk) sub_frames.push_back(body::ForwardKinematics(pose));
  const Appearance appearance = Appearance::Random(walk[0].model(), 9);
  const int threads = omp_get_max_threads();
  std::vector<Rendering> single, motion;
  for (const int n : {1, 2}) {
    omp_set_num_threads(n);
    single.push_back(Render(camera, walk[0].model(), sub_frames[0], cv::Mat(), appearance, options, 77));
    motion.push_back(RenderMotionBlurred(camera, walk[0].model(), sub_frames, cv::Mat(), appearance, options, 77));
  }
  omp_set_num_threads(threads);
  for (const auto* renders : {&single, &motion}) {
    EXPECT_TRUE(SameMat((*renders)[0].image, (*renders)[1].image));
    EXPECT_TRUE(SameMat((*renders)[0].labels, (*renders)[1].labels));
    EXPECT_TRUE(SameMat((*renders)[0].depth, (*renders)[1].depth));
  }
}

TEST(Renderer, SeedChangesOnlyTheNoise) {
  const auto walk = ShortWalk(1);
  const camera::Camera camera = CameraForSequence(walk, SequenceCameraOptions{});
  RenderOptions clean;
  const Rendering a = RenderPose(camera, walk[0], clean, 1), b = RenderPose(camera, walk[0], clean, 2);
  EXPECT_TRUE(SameMat(a.image, b.image));
  RenderOptions noisy;
  noisy.noise_sigma = 4.0;
  const Rendering c = RenderPose(camera, walk[0], noisy, 1), d = RenderPose(camera, walk[0], noisy, 2),
                  e = RenderPose(camera, walk[0], noisy, 1);
  EXPECT_TRUE(SameMat(c.image, e.image));
  EXPECT_FALSE(SameMat(c.image, d.image));
  EXPECT_TRUE(SameMat(a.labels, c.labels) && SameMat(c.labels, d.labels));
  EXPECT_TRUE(SameMat(a.depth, c.depth) && SameMat(c.depth, d.depth));
  // c - d is the difference of two independent noises: mean 0, sd 4 sqrt 2,
  // the same on and off the body (no saturation with these colours).
  cv::Mat diff;
  cv::subtract(c.image, d.image, diff, cv::noArray(), CV_32FC3);
  for (const cv::Mat& mask : {cv::Mat(a.labels > 0), cv::Mat(a.labels == 0)}) {
    cv::Scalar mean, sd;
    cv::meanStdDev(diff, mean, sd, mask);
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(mean[ch], 0.0, 0.2);
      EXPECT_NEAR(sd[ch], 4.0 * std::sqrt(2.0), 0.3);
    }
  }
}

TEST(Renderer, NoiseSigmaMeasuredOnAFlatBackgroundMatchesTheOption) {
  const auto pose = testing::StandingPose(testing::FullBody());
  const camera::Camera camera = testing::LookingCamera({4000, 0, 1200}, {0, 0, 900});
  for (const double sigma : {1.5, 4.0, 10.0}) {
    RenderOptions options;
    options.noise_sigma = sigma;
    options.background_bgr = {100, 110, 120};
    const Rendering r = RenderPose(camera, pose, options, 5);
    cv::Mat near_body;
    cv::dilate(r.labels > 0, near_body, cv::Mat::ones(7, 7, CV_8U));
    cv::Scalar mean, sd;
    cv::meanStdDev(r.image, mean, sd, near_body == 0);
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(mean[ch], 100 + 10 * ch, 0.05 * sigma);
      // Rounding to integers adds variance 1/12.
      EXPECT_NEAR(sd[ch], std::sqrt(sigma * sigma + 1.0 / 12.0), 0.02 * sigma) << "sigma " << sigma;
    }
  }
}

// One vertical cylinder, plain albedo: the shading is Lambert's law exactly.
TEST(Renderer, ShadesLambertianPlusAmbient) {
  body::BodyModel::Spec spec;
  spec.name = "cylinder";
  body::Part part;
  part.name = "torso";
  part.direction = Eigen::Vector3d::UnitZ();
  part.length = 1000;
  part.radius_proximal = part.radius_distal = 150;
  spec.parts.push_back(part);
  for (const auto& name : body::kJointNames) spec.joints.push_back({std::string(name), 0, Eigen::Vector3d::Zero()});
  const body::BodyModel model = body::BodyModel::Create(spec);
  const Frames frames = {Eigen::Isometry3d::Identity()};
  const camera::Camera camera = testing::LookingCamera({0, -3000, 500}, {0, 0, 500});
  const std::vector<body::TruncatedCone> cones = body::WorldCones(model, frames);
  Appearance appearance;
  appearance.parts.resize(1);
  appearance.parts[0].primary_bgr = {0.4, 0.5, 0.6};
  appearance.parts[0].noise_amplitude = 0.0;
  RenderOptions options = Plain();
  options.ambient = 0.3;
  options.diffuse = 0.6;
  const int v = static_cast<int>(std::lround(camera.cy()));
  for (const Eigen::Vector3d& light : {Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0.7, -0.7, 0.1),
                                      Eigen::Vector3d(0, 1, 0)}) {
    options.light_direction = light;
    const Rendering r = Render(camera, model, frames, cv::Mat(), appearance, options, 0);
    int checked = 0;
    for (int u = 0; u < camera.width(); ++u) {
      const Eigen::Vector3d origin = camera.center_in_world(), dir = camera.RayInWorld(Eigen::Vector2d(u, v));
      const auto hit = body::IntersectRay(cones[0], origin, dir);
      ASSERT_EQ(r.labels.at<uint8_t>(v, u), hit ? 1 : 0) << u;
      if (!hit) continue;
      const double shade = 0.3 + 0.6 * std::max(0.0, hit->normal.dot(light.normalized()));
      const cv::Vec3b c = r.image.at<cv::Vec3b>(v, u);
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_NEAR(c[ch], 255.0 * appearance.parts[0].primary_bgr[ch] * shade, 0.51) << "u " << u;
      }
      ++checked;
    }
    EXPECT_GT(checked, 40);
  }
}

TEST(Renderer, SupersamplingAntialiasesEdgesButKeepsLabelsAndDepth) {
  const auto pose = testing::StandingPose(testing::FullBody());
  const camera::Camera camera = testing::LookingCamera({3500, -1000, 1200}, {0, 0, 900});
  RenderOptions options = Plain();
  options.background_bgr = {0, 0, 0};
  const Rendering one = RenderPose(camera, pose, options);
  options.supersampling = 2;
  const Rendering two = RenderPose(camera, pose, options);
  options.supersampling = 3;
  const Rendering three = RenderPose(camera, pose, options);
  EXPECT_TRUE(SameMat(one.labels, two.labels) && SameMat(one.labels, three.labels));
  EXPECT_TRUE(SameMat(one.depth, two.depth) && SameMat(one.depth, three.depth));
  // Background pixels next to the silhouette pick up some body colour when
  // supersampled, never without.
  cv::Mat ring;
  cv::dilate(one.labels > 0, ring, cv::Mat::ones(3, 3, CV_8U));
  ring &= one.labels == 0;
  cv::Mat grey_one, grey_two;
  cv::cvtColor(one.image, grey_one, cv::COLOR_BGR2GRAY);
  cv::cvtColor(two.image, grey_two, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::countNonZero(grey_one & ring), 0);
  EXPECT_GT(cv::countNonZero(grey_two & ring), cv::countNonZero(ring) / 6);
  // Far from any edge the two agree closely.
  cv::Mat interior;
  cv::erode(one.labels > 0, interior, cv::Mat::ones(5, 5, CV_8U));
  cv::Mat diff;
  cv::absdiff(grey_one, grey_two, diff);
  cv::Scalar mean_diff = cv::mean(diff, interior);
  EXPECT_LT(mean_diff[0], 6.0);
}

TEST(Renderer, MotionBlurIsTheMeanOfSubFrameRenderings) {
  const std::vector<body::BodyPose> walk = ShortWalk(3, 30.0);
  const camera::Camera camera = CameraForSequence(walk, SequenceCameraOptions{});
  const body::BodyModel& model = walk[0].model();
  const Appearance appearance = Appearance::Default(model);
  const RenderOptions options;
  std::vector<Frames> frames;
  std::vector<Rendering> singles;
  for (const body::BodyPose& pose : walk) {
    frames.push_back(body::ForwardKinematics(pose));
    singles.push_back(Render(camera, model, frames.back(), cv::Mat(), appearance, options, 4));
  }
  // One pose repeated is that pose.
  const Rendering same = RenderMotionBlurred(camera, model, {frames[0], frames[0]}, cv::Mat(), appearance, options, 4);
  EXPECT_TRUE(SameMat(same.image, singles[0].image));
  // Three poses: every pixel lies between the sub-frames (up to rounding), and
  // somewhere strictly inside; labels and depth are the middle pose's.
  const Rendering blurred = RenderMotionBlurred(camera, model, frames, cv::Mat(), appearance, options, 4);
  EXPECT_TRUE(SameMat(blurred.labels, singles[1].labels));
  EXPECT_TRUE(SameMat(blurred.depth, singles[1].depth));
  cv::Mat lo = cv::min(cv::min(singles[0].image, singles[1].image), singles[2].image);
  cv::Mat hi = cv::max(cv::max(singles[0].image, singles[1].image), singles[2].image);
  cv::Mat below, above;
  cv::subtract(lo, blurred.image, below);  // saturates at 0
  cv::subtract(blurred.image, hi, above);
  double worst_below, worst_above;
  cv::minMaxLoc(below.reshape(1), nullptr, &worst_below);
  cv::minMaxLoc(above.reshape(1), nullptr, &worst_above);
  EXPECT_LE(worst_below, 1.0);
  EXPECT_LE(worst_above, 1.0);
  cv::Mat differs;
  cv::absdiff(blurred.image, singles[1].image, differs);
  EXPECT_GT(cv::countNonZero(differs.reshape(1) > 10), 500);
}

TEST(Renderer, TextureIsAttachedToTheParts) {
  // Ambient light only, so a surface point's colour is its albedo wherever
  // the body moves. A point seen in pose A, carried by its part to pose B,
  // must show the same colour there.
  const auto model = testing::FullBody();
  const body::BodyPose a = testing::StandingPose(model);
  body::BodyPose b = a;
  b.Set("global_tx", 120.0);
  b.Set("global_ty", -80.0);
  b.SetGlobalRotation(AxisAngle(Eigen::Vector3d::UnitZ(), 0.35));
  b.Set("right_shoulder_twist", 0.6);
  const camera::Camera camera = testing::LookingCamera({2500, 1500, 1200}, {0, 0, 1000});
  RenderOptions options = Plain();
  options.ambient = 1.0;
  options.diffuse = 0.0;
  const Frames fa = body::ForwardKinematics(a), fb = body::ForwardKinematics(b);
  const Rendering ra = RenderPose(camera, a, options), rb = RenderPose(camera, b, options);
  cv::Mat interior;
  cv::erode(ra.labels > 0, interior, cv::Mat::ones(5, 5, CV_8U));
  int compared = 0, matched = 0, matched_shifted = 0;
  for (int v = 0; v < camera.height(); v += 2) {
    for (int u = 0; u < camera.width(); u += 2) {
      if (!interior.at<uint8_t>(v, u)) continue;
      const int k = ra.labels.at<uint8_t>(v, u) - 1;
      const Eigen::Vector3d x_in_cam = ra.depth.at<float>(v, u) * Eigen::Vector3d((u - camera.cx()) / camera.fx(),
                                                                                  (v - camera.cy()) / camera.fy(), 1);
      const Eigen::Vector3d x_in_part = fa[k].inverse() * (camera.cam_from_world().inverse() * x_in_cam);
      const Eigen::Vector3d moved = fb[k] * x_in_part;
      Eigen::Vector2d y;
      if (!camera.Project(moved, &y)) continue;
      const int ub = static_cast<int>(std::lround(y.x())), vb = static_cast<int>(std::lround(y.y()));
      if (ub < 3 || vb < 3 || ub >= camera.width() - 3 || vb >= camera.height() - 3) continue;
      if (rb.labels.at<uint8_t>(vb, ub) != k + 1) continue;
      if (std::abs(rb.depth.at<float>(vb, ub) - (camera.cam_from_world() * moved).z()) > 15.0) continue;
      ++compared;
      auto close = [&](int uu, int vv) {
        const cv::Vec3b p = ra.image.at<cv::Vec3b>(v, u), q = rb.image.at<cv::Vec3b>(vv, uu);
        return std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) <= 24;
      };
      matched += close(ub, vb);
      matched_shifted += close(ub + 3, vb + 3);
    }
  }
  ASSERT_GT(compared, 2000);
  EXPECT_GT(matched, 0.85 * compared);
  // The check has teeth: a few pixels off, colours no longer agree as well.
  EXPECT_LT(matched_shifted, matched - 0.1 * compared);
}

TEST(FitBackground, CoversThenCropsTheCentre) {
  // A 800 x 480 image with its column index in blue: scale 1, 80 columns
  // cropped on each side.
  cv::Mat wide(480, 800, CV_8UC3);
  for (int u = 0; u < 800; ++u) wide.col(u).setTo(cv::Scalar(u % 256, u / 256, 7));
  const cv::Mat fitted = FitBackground(wide, 640, 480);
  ASSERT_EQ(fitted.size(), cv::Size(640, 480));
  EXPECT_EQ(fitted.at<cv::Vec3b>(0, 0), wide.at<cv::Vec3b>(0, 80));
  EXPECT_EQ(fitted.at<cv::Vec3b>(479, 639), wide.at<cv::Vec3b>(479, 719));
  // A smaller image is enlarged to cover: 320 x 320 -> 640 x 640, rows 80..559 kept.
  cv::Mat square(320, 320, CV_8U);
  for (int v = 0; v < 320; ++v) square.row(v).setTo(v % 256);
  const cv::Mat up = FitBackground(square, 640, 480);
  ASSERT_EQ(up.type(), CV_8UC3);
  cv::Mat reference;
  cv::resize(square, reference, cv::Size(640, 640), 0, 0, cv::INTER_LINEAR);
  EXPECT_EQ(up.at<cv::Vec3b>(0, 10)[1], reference.at<uint8_t>(80, 10));
  EXPECT_EQ(up.at<cv::Vec3b>(300, 10)[2], reference.at<uint8_t>(380, 10));
  // Empty: uniform fill.
  const cv::Mat fill = FitBackground(cv::Mat(), 16, 8, {1, 2, 3});
  EXPECT_EQ(fill.at<cv::Vec3b>(7, 15), cv::Vec3b(1, 2, 3));
  EXPECT_THROW(FitBackground(cv::Mat(10, 10, CV_32F), 16, 8), InputError);
}

TEST(Renderer, ShowsARealBackgroundExactlyWhereNoPartIs) {
  CONETRACK_REQUIRE_DATA(path, "images/basketball1.png");
  const cv::Mat background = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(background.empty());
  const auto walk = ShortWalk(1);
  const camera::Camera camera = CameraForSequence(walk, SequenceCameraOptions{});
  const Rendering r = RenderPose(camera, walk[0], Plain(), 1, background);
  const cv::Mat fitted = FitBackground(background, camera.width(), camera.height());
  cv::Mat diff;
  cv::absdiff(r.image, fitted, diff);
  cv::Mat grey_diff;
  cv::cvtColor(diff, grey_diff, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::countNonZero(grey_diff & (r.labels == 0)), 0);
  EXPECT_GT(cv::countNonZero(grey_diff & (r.labels > 0)), cv::countNonZero(r.labels > 0) / 2);
}

TEST(RenderOptions, CheckRejectsValuesOutOfRange) {
  EXPECT_NO_THROW(RenderOptions{}.Check());
  auto expect_throw = [](auto modify) {
    RenderOptions o;
    modify(o);
    EXPECT_THROW(o.Check(), InputError);
  };
  expect_throw([](RenderOptions& o) { o.supersampling = 0; });
  expect_throw([](RenderOptions& o) { o.supersampling = 9; });
  expect_throw([](RenderOptions& o) { o.light_direction.setZero(); });
  expect_throw([](RenderOptions& o) { o.ambient = -0.1; });
  expect_throw([](RenderOptions& o) { o.ambient = 0.0, o.diffuse = 0.0; });
  expect_throw([](RenderOptions& o) { o.noise_sigma = -1.0; });
  expect_throw([](RenderOptions& o) { o.blur_sigma_px = -1.0; });
  expect_throw([](RenderOptions& o) { o.background_bgr.x() = 300.0; });
  const auto pose = testing::StandingPose(testing::FullBody());
  const camera::Camera camera = testing::LookingCamera({3000, 0, 1200}, {0, 0, 900});
  Appearance wrong = Appearance::Default(pose.model());
  wrong.parts.pop_back();
  EXPECT_THROW(Render(camera, pose.model(), body::ForwardKinematics(pose), cv::Mat(), wrong, RenderOptions{}, 0),
               InputError);
  EXPECT_THROW(RenderMotionBlurred(camera, pose.model(), {}, cv::Mat(), Appearance::Default(pose.model()),
                                   RenderOptions{}, 0),
               InputError);
}

}  // namespace
}  // namespace conetrack::synth
