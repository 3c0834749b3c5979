// conetrack sample-prior: K independent samples of N frames drawn from a
// motion prior from one start, drawn as a strip image (one row per sample,
// one column every E frames) or a video (a grid of the K samples per frame),
// like the figure of samples from the example-based prior in Sidenbladh,
// Black & Sigal (ECCV 2002, Fig. 3).
//
// Sample k: x_0 = InitMoving(q_{F-1}, q_F) (or Init(q) for a pose file), then
// x_f ~ p(x_f | x_{f-1}), f = 1..N, all from Rng(seed, {kSampleStream, k}),
// so the pictures are identical for a seed whatever the thread count.
//
// Drawing: each sample has its own camera, fixed over its N frames: a side
// view (looking at the start pose's right side, horizontally, so that walking
// forward moves the body to the right of the picture), placed so that the
// cones of all its frames fit in a tile. Each tile shows the cones' footprints
// (camera/cone_projection.h) painted far to near: left parts blue, right parts
// red, the rest grey, on a light background with the lowest point of the
// sample's motion as a ground line.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <memory>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "command.h"
#include "conetrack/body/body_pose.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/camera/camera.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/core/error.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/pose_io.h"
#include "conetrack/io/trial_list.h"
#include "conetrack/io/video_source.h"
#include "output_files.h"
#include "prior_args.h"
#include "track.h"

namespace conetrack::tools {
namespace {

namespace fs = std::filesystem;

constexpr uint64_t kSampleStream = 63;
// Strip layout: a column of row labels on the left, a row of column labels on top (px).
constexpr int kLabelWidth = 36;
constexpr int kHeaderHeight = 22;
// Space kept around the body in a tile (mm) and the camera's horizontal field of view.
constexpr double kMarginMm = 100.0;
constexpr double kFovRad = 30.0 * std::numbers::pi / 180.0;

struct SamplePriorArgs {
  PriorArgs prior;
  fs::path config;  // --config: the priors' noise levels (track.h ReadConfigSettings)
  fs::path start;
  int start_frame = 1;
  fs::path asf;
  double amc_fps = 120.0;
  int frames = 0;
  int samples = 10;
  int every = 0;
  int tile_width = 160;
  int tile_height = 200;
  double fps = 30.0;
  uint64_t seed = 1;
  fs::path out;
};

bool HasExtension(const fs::path& path, std::initializer_list<const char*> extensions) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* e : extensions)
    if (ext == e) return true;
  return false;
}

// The start: the body model, the pose at the start and the one a frame before
// (equal for a pose file: then Init, not InitMoving).
struct Start {
  std::shared_ptr<const body::BodyModel> model;
  body::BodyPose previous;
  body::BodyPose pose;
  bool moving = false;
  std::string description;
};

Start ReadStart(const SamplePriorArgs& args) {
  if (!fs::exists(args.start))
    throw InputError(args.start.string(), 0, "--start: the start file does not exist");
  const auto check_frame = [&](int frames) {
    if (args.start_frame < 1 || args.start_frame >= frames)
      throw InputError(args.start.string(), 0,
                       fmt::format("--start-frame must be in [1, {}] (the file has {} frames; "
                                   "frame F - 1 gives the velocity), got {}",
                                   frames - 1, frames, args.start_frame));
  };
  if (HasExtension(args.start, {".yaml", ".yml", ".json"})) {
    auto model = std::make_shared<const body::BodyModel>(io::ReadBodyModel(DefaultBodyModelPath()));
    const body::BodyPose pose = io::ReadPose(args.start, model);
    const std::vector<std::string> violations = pose.LimitViolations();
    if (!violations.empty())
      throw InputError(
          args.start.string(), 0,
          fmt::format("--start: the pose is outside the model's limits: {}", violations.front()));
    return {model, pose, pose, false, args.start.string() + " (at rest)"};
  }
  if (HasExtension(args.start, {".h5", ".hdf5"})) {
    const io::GroundTruth gt = io::ReadGroundTruth(args.start);
    check_frame(gt.NumFrames());
    const int f = args.start_frame;
    return {gt.body_model, body::BodyPose(gt.body_model, gt.poses.row(f - 1).transpose()),
            body::BodyPose(gt.body_model, gt.poses.row(f).transpose()), true,
            fmt::format("{} frame {}", args.start.string(), f)};
  }
  if (HasExtension(args.start, {".amc", ".bvh"})) {
    auto model = std::make_shared<const body::BodyModel>(io::ReadBodyModel(DefaultBodyModelPath()));
    const io::TrialList list = io::ReadTrialList(args.start, args.amc_fps, args.asf);
    const prior::MotionTrial trial = LoadTrial(list.held_out.front(), *model, 30.0);
    check_frame(trial.NumFrames());
    const int f = args.start_frame;
    return {model, body::BodyPose(model, trial.poses[f - 1]), body::BodyPose(model, trial.poses[f]),
            true, fmt::format("{} frame {} (retargeted at 30 Hz)", args.start.string(), f)};
  }
  throw InputError(args.start.string(), 0,
                   "--start: expected a pose file (.yaml, .yml, .json), a ground truth (.h5) or a "
                   "motion file (.amc, .bvh)");
}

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

// The camera on the right of the motion, looking along -right, that shows
// every cone of `poses` inside a width x height tile.
camera::Camera FitCamera(const std::vector<body::BodyPose>& poses, const ViewAxes& axes, int width,
                         int height) {
  double a_min = std::numeric_limits<double>::infinity(), a_max = -a_min;
  double b_min = a_min, b_max = -a_min, c_max = -a_min;
  for (const body::BodyPose& pose : poses) {
    for (const body::TruncatedCone& cone :
         body::WorldCones(pose.model(), body::ForwardKinematics(pose))) {
      for (const auto& [p, r] : {std::pair{cone.proximal, cone.radius_proximal},
                                 std::pair{cone.distal, cone.radius_distal}}) {
        const double a = p.dot(axes.forward), b = p.dot(axes.up), c = p.dot(axes.right);
        a_min = std::min(a_min, a - r);
        a_max = std::max(a_max, a + r);
        b_min = std::min(b_min, b - r);
        b_max = std::max(b_max, b + r);
        c_max = std::max(c_max, c + r);
      }
    }
  }
  const double extent_a = a_max - a_min + 2 * kMarginMm;
  const double extent_b = b_max - b_min + 2 * kMarginMm;
  const double f = (width / 2.0) / std::tan(kFovRad / 2.0);
  // Every point is at depth >= distance, where extent/2 spans at most half the tile.
  const double distance = std::max(extent_a * f / width, extent_b * f / height);
  const Eigen::Vector3d centre = 0.5 * (a_min + a_max) * axes.forward +
                                 0.5 * (b_min + b_max) * axes.up + (c_max + distance) * axes.right;
  Eigen::Matrix3d cam_from_world_rotation;
  cam_from_world_rotation.row(0) = axes.forward.transpose();  // image x: forward
  cam_from_world_rotation.row(1) = -axes.up.transpose();      // image y: down
  cam_from_world_rotation.row(2) = -axes.right.transpose();   // viewing direction
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();
  cam_from_world.linear() = cam_from_world_rotation;
  cam_from_world.translation() = -cam_from_world_rotation * centre;
  return camera::Camera::FromFieldOfView(width, height, kFovRad, cam_from_world);
}

// The height (world z, mm) of the lowest point of `poses`' cones.
double LowestPoint(const std::vector<body::BodyPose>& poses) {
  double z = std::numeric_limits<double>::infinity();
  for (const body::BodyPose& pose : poses)
    for (const body::TruncatedCone& cone :
         body::WorldCones(pose.model(), body::ForwardKinematics(pose)))
      z = std::min(
          {z, cone.proximal.z() - cone.radius_proximal, cone.distal.z() - cone.radius_distal});
  return z;
}

cv::Scalar PartColour(const std::string& name) {
  if (name.starts_with("left")) return {200, 120, 40};  // BGR: blue
  if (name.starts_with("right")) return {50, 50, 210};  // red
  return {150, 150, 150};                               // grey
}

// One tile: the cones of `pose` seen by `camera`, and the ground line at
// height `ground_z` through the point below the camera's centre.
cv::Mat DrawTile(const camera::Camera& camera, const body::BodyPose& pose, double ground_z) {
  cv::Mat tile(camera.height(), camera.width(), CV_8UC3, cv::Scalar(245, 245, 245));
  const camera::ProjectedBody body =
      camera::ProjectBody(camera, pose.model(), body::ForwardKinematics(pose));
  // The ground line: two far-apart points on the floor at the depth of the
  // nearest body point projected at the tile's centre column.
  const Eigen::Matrix3d world_from_cam = camera.cam_from_world().linear().transpose();
  const Eigen::Vector3d forward = world_from_cam.col(0);
  const Eigen::Vector3d view = world_from_cam.col(2);
  double depth = std::numeric_limits<double>::infinity();
  for (const camera::ProjectedCone& p : body.parts)
    if (p.in_front) depth = std::min(depth, p.min_depth);
  if (std::isfinite(depth)) {
    Eigen::Vector3d on_floor = camera.center_in_world() + view * depth;
    on_floor.z() = ground_z;
    const Eigen::Vector2d u0 =
        camera.ProjectFromCam(camera.cam_from_world() * (on_floor - 1e5 * forward));
    const Eigen::Vector2d u1 =
        camera.ProjectFromCam(camera.cam_from_world() * (on_floor + 1e5 * forward));
    cv::line(tile, cv::Point2d(u0.x(), u0.y()), cv::Point2d(u1.x(), u1.y()),
             cv::Scalar(120, 160, 120), 1, cv::LINE_AA);
  }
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

void Label(cv::Mat* image, const std::string& text, cv::Point origin) {
  cv::putText(*image, text, origin, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(40, 40, 40), 1,
              cv::LINE_AA);
}

void RunSamplePrior(const SamplePriorArgs& args) {
  if (args.frames < 1) throw InputError(fmt::format("--frames must be >= 1 (got {})", args.frames));
  if (args.samples < 1)
    throw InputError(fmt::format("--samples must be >= 1 (got {})", args.samples));
  if (args.every < 0 || args.every > args.frames)
    throw InputError(
        fmt::format("--every must be in [1, --frames = {}], or 0 for about 8 columns (got {})",
                    args.frames, args.every));
  for (const auto& [flag, v] :
       {std::pair{"--tile-width", args.tile_width}, std::pair{"--tile-height", args.tile_height}})
    if (v < 32 || v > 2048)
      throw InputError(fmt::format("{} must be in [32, 2048] px (got {})", flag, v));
  if (!(args.fps > 0)) throw InputError(fmt::format("--fps must be > 0 (got {})", args.fps));
  if (!(args.amc_fps > 0))
    throw InputError(fmt::format("--amc-fps must be > 0 (got {})", args.amc_fps));
  const bool strip = HasExtension(args.out, {".png"});
  if (!strip && !HasExtension(args.out, {".avi", ".mp4", ".mkv"}))
    throw InputError(
        fmt::format("--out: expected a strip image (.png) or a video (.avi, .mp4, .mkv), got '{}'",
                    args.out.string()));

  const prior::MotionPriorOptions options =
      MakePriorOptions(args.prior, PriorSectionsOf(ReadConfigSettings(args.config)));
  const Start start = ReadStart(args);
  const std::unique_ptr<prior::MotionPrior> prior =
      prior::MotionPrior::Create(options, start.model);

  // poses[k][f]: sample k at frame f = 0 (the start) .. N.
  const int n = args.frames;
  const int k_count = args.samples;
  std::vector<std::vector<body::BodyPose>> poses(k_count);
  std::vector<std::string> failures(k_count);
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < k_count; ++k) {
    try {
      Rng rng(args.seed, {kSampleStream, static_cast<uint64_t>(k)});
      Eigen::VectorXd latent = start.moving ? prior->InitMoving(start.previous, start.pose, rng)
                                            : prior->Init(start.pose, rng);
      poses[k].reserve(n + 1);
      poses[k].push_back(prior->ToPose(latent));
      for (int f = 1; f <= n; ++f) {
        latent = prior->Propagate(latent, rng);
        poses[k].push_back(prior->ToPose(latent));
      }
    } catch (const Error& e) {
      failures[k] = e.what();
    }
  }
  for (const std::string& f : failures)
    if (!f.empty()) throw InputError(f);

  const ViewAxes axes = SideAxes(start.pose);
  std::vector<camera::Camera> cameras;
  std::vector<double> ground;
  for (int k = 0; k < k_count; ++k) {
    cameras.push_back(FitCamera(poses[k], axes, args.tile_width, args.tile_height));
    ground.push_back(LowestPoint(poses[k]));
  }
  const int w = args.tile_width, h = args.tile_height;

  OutputFiles outputs(args.out.parent_path().empty() ? fs::path(".") : args.out.parent_path());
  const fs::path out = outputs.Add(args.out.filename().string());
  if (strip) {
    const int every = args.every > 0 ? args.every : std::max(1, (n + 7) / 8);
    std::vector<int> columns;
    for (int f = 0; f <= n; f += every) columns.push_back(f);
    const int c_count = static_cast<int>(columns.size());
    cv::Mat image(kHeaderHeight + k_count * h, kLabelWidth + c_count * w, CV_8UC3,
                  cv::Scalar(255, 255, 255));
#pragma omp parallel for schedule(dynamic, 1)
    for (int k = 0; k < k_count; ++k)
      for (int c = 0; c < c_count; ++c)
        DrawTile(cameras[k], poses[k][columns[c]], ground[k])
            .copyTo(image(cv::Rect(kLabelWidth + c * w, kHeaderHeight + k * h, w, h)));
    for (int c = 0; c < c_count; ++c) {
      Label(&image, fmt::format("f {}", columns[c]), {kLabelWidth + c * w + 4, kHeaderHeight - 7});
      if (c > 0)
        cv::line(image, {kLabelWidth + c * w, kHeaderHeight}, {kLabelWidth + c * w, image.rows - 1},
                 cv::Scalar(210, 210, 210));
    }
    for (int k = 0; k < k_count; ++k) {
      Label(&image, std::to_string(k + 1), {6, kHeaderHeight + k * h + h / 2});
      if (k > 0)
        cv::line(image, {kLabelWidth, kHeaderHeight + k * h},
                 {image.cols - 1, kHeaderHeight + k * h}, cv::Scalar(210, 210, 210));
    }
    if (!cv::imwrite(out.string(), image))
      throw InputError(out.string(), 0, "--out: cannot write the PNG file");
    spdlog::info("{}: {} samples (rows) x {} columns (frames 0..{} every {}), {}x{} px, from {}",
                 out.string(), k_count, c_count, columns.back(), every, image.cols, image.rows,
                 start.description);
  } else {
    const int grid_cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(k_count))));
    const int grid_rows = (k_count + grid_cols - 1) / grid_cols;
    const int width = grid_cols * w + (grid_cols * w) % 2;  // even, for the codecs
    const int height_raw = kHeaderHeight + grid_rows * h;
    const int height = height_raw + height_raw % 2;
    io::VideoWriter writer;
    writer.Open(out, args.fps, cv::Size(width, height));
    cv::Mat image(height, width, CV_8UC3);
    for (int f = 1; f <= n; ++f) {
      image.setTo(cv::Scalar(255, 255, 255));
#pragma omp parallel for schedule(dynamic, 1)
      for (int k = 0; k < k_count; ++k) {
        const int row = k / grid_cols, col = k % grid_cols;
        cv::Mat tile = DrawTile(cameras[k], poses[k][f], ground[k]);
        Label(&tile, std::to_string(k + 1), {4, 14});
        tile.copyTo(image(cv::Rect(col * w, kHeaderHeight + row * h, w, h)));
      }
      Label(&image, fmt::format("{} prior, frame {}/{}", std::string(prior->Name()), f, n),
            {4, kHeaderHeight - 7});
      writer.Write(image);
    }
    writer.Close();
    spdlog::info("{}: {} frames of {} samples ({}x{} grid), {}x{} px, from {}", out.string(), n,
                 k_count, grid_cols, grid_rows, width, height, start.description);
  }
  outputs.Commit();
}

}  // namespace

void AddSamplePriorCommand(CLI::App& app) {
  auto args = std::make_shared<SamplePriorArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sample-prior",
      "Draw K samples of N frames from a motion prior, all from one start, to see what the\n"
      "prior believes (like the samples from the example-based prior in Sidenbladh, Black &\n"
      "Sigal, ECCV 2002). The start is a pose file (Init; the constant-velocity prior then\n"
      "starts at rest) or frame F of a ground truth .h5 or of a motion file (.amc/.bvh,\n"
      "retargeted at 30 Hz), frame F-1 giving the velocity (InitMoving). Each sample has its\n"
      "own fixed side camera (from the start pose's right) that keeps all its frames in view,\n"
      "so forward motion shows as displacement to the right; left parts are blue, right parts\n"
      "red, the ground line is the sample's lowest point. A .png is a strip: one row per\n"
      "sample (labelled 1..K on the left), one column every E frames from frame 0 (labelled\n"
      "'f 0', 'f E', ... on top); column 'f 0' is the start pose, the same pose in every row\n"
      "(the reference). Its size is (36 + columns x tile width) x (22 + K x tile height) px.\n"
      "A .avi/.mp4/.mkv is a video of frames 1..N, each a grid of the K samples (labelled\n"
      "1..K). Deterministic for a seed, whatever the number of threads.\n"
      "Example: conetrack sample-prior --prior constant-velocity --amc-fps 30\n"
      "  --start $CONETRACK_DATA/mocap/cmu_amc/35/walk30_00.amc --start-frame 10\n"
      "  --frames 60 --samples 10 --out samples.png");
  AddPriorOptions(cmd, &args->prior);
  AddPriorConfigOption(cmd, &args->config);
  cmd->add_option(
         "--start", args->start,
         "Start: a pose file (.yaml/.json), a ground truth .h5 or a motion file (.amc/.bvh)")
      ->required();
  cmd->add_option("--start-frame", args->start_frame,
                  "F, the start frame of a .h5 or motion file (>= 1; F-1 gives the velocity)")
      ->capture_default_str();
  cmd->add_option("--asf", args->asf,
                  "Skeleton of an .amc start (default: the only .asf beside it)");
  cmd->add_option("--amc-fps", args->amc_fps,
                  "Frame rate of an .amc start (CMU: 120, walk30_*: 30)")
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "N, frames propagated after the start (>= 1)")
      ->required();
  cmd->add_option("--samples", args->samples, "K, number of samples (>= 1)")->capture_default_str();
  cmd->add_option("--every", args->every,
                  "E, frames between the strip's columns 0, E, 2E, ... <= N (0: ceil(N / 8), 8 or "
                  "9 columns)")
      ->capture_default_str();
  cmd->add_option("--tile-width", args->tile_width, "Tile width (px, 32..2048)")
      ->capture_default_str();
  cmd->add_option("--tile-height", args->tile_height, "Tile height (px, 32..2048)")
      ->capture_default_str();
  cmd->add_option("--fps", args->fps, "Frame rate of a video --out")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Random seed")->capture_default_str();
  cmd->add_option("--out", args->out, "Strip image (.png) or video (.avi, .mp4, .mkv)")->required();
  cmd->callback([args] { RunSamplePrior(*args); });
}

}  // namespace conetrack::tools
