// The synthetic sequence of experiment/synth_job.h.
#include "conetrack/experiment/synth_job.h"

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <utility>

#include "conetrack/body/kinematics.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/progress.h"
#include "conetrack/core/random.h"
#include "conetrack/experiment/output_files.h"
#include "conetrack/experiment/overlay.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/camera_io.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/joint_labels.h"
#include "conetrack/io/options_yaml.h"
#include "conetrack/io/pose_io.h"
#include "conetrack/io/video_source.h"
#include "conetrack/mocap/motion_file.h"
#include "conetrack/synth/clothing.h"
#include "conetrack/synth/renderer.h"
#include "conetrack/synth/scene.h"
#include "conetrack/synth/sequence_motion.h"
#include "conetrack/synth/walking.h"

namespace conetrack::experiment {
namespace {

namespace fs = std::filesystem;

// The background image: an image file, or frame K of a video or image directory.
cv::Mat LoadBackground(const SynthJob& args) {
  std::string path = args.background;
  if (path.empty()) {
    const fs::path shared = FindDataFile("video/vtest.avi");
    if (shared.empty()) {
      spdlog::warn("no --background and {} is absent: rendering over plain grey",
                   (DataDir() / "video/vtest.avi").string());
      return {};
    }
    path = shared.string();
  }
  return io::ReadBackgroundImage(path, args.background_frame);
}

// The motion that the arguments ask for (one of --motion, --mocap, --pose,
// the walk).
synth::SequenceMotion MakeMotion(const SynthJob& args) {
  if (int(!args.motion.empty()) + int(!args.mocap.empty()) + int(!args.pose.empty()) > 1)
    throw InputError("--motion, --mocap and --pose exclude each other");
  if (!args.motion.empty()) {
    const io::GroundTruth recorded = io::ReadGroundTruth(args.motion);
    if (recorded.NumFrames() == 0) throw InputError(args.motion.string(), 0, "holds no frames");
    std::vector<body::BodyPose> poses;
    for (int i = 0; i < recorded.NumFrames(); ++i)
      poses.emplace_back(recorded.body_model, Eigen::VectorXd(recorded.poses.row(i).transpose()));
    return synth::RecordedMotion(std::move(poses), recorded.fps, args.start_time_s, args.fps,
                                 args.motion.string());
  }
  io::BodyModelReadOptions body_options;
  body_options.height_mm = args.subject_height_mm;
  body_options.Check();
  const auto model =
      std::make_shared<const body::BodyModel>(io::ReadBodyModel(args.body, body_options));
  if (!args.mocap.empty()) {
    const mocap::JointTrajectories trajectories =
        mocap::ReadMotionFile(args.mocap, args.motion_file);
    Progress progress("retarget", trajectories.NumFrames(), "frames");
    synth::SequenceMotion motion =
        synth::MocapMotion(trajectories, *model, args.start_time_s, args.fps, args.mocap.string(),
                           [&](int) { progress.Tick(); });
    progress.Finish();
    spdlog::info("retargeted {} frames of {} at {} Hz: residual mean {:.1f} mm, max {:.1f} mm",
                 motion.recorded_frames, args.mocap.string(), motion.recorded_fps,
                 motion.retarget_mean_mm, motion.retarget_max_mm);
    return motion;
  }
  if (!args.pose.empty())
    return synth::HeldMotion(io::ReadPose(args.pose, model), args.pose.string());
  return synth::WalkingMotion(model, args.Walking());
}

// The appearance: clothing cut from photographs, random, or the default.
synth::Appearance MakeAppearance(const SynthJob& args, const body::BodyModel& model,
                                 std::string* clothing_source) {
  if (!args.clothing_photos.empty()) {
    const fs::path csv = args.clothing_photos / "joints.csv";
    std::vector<io::LabelledImage> labels = io::ReadJointLabels(csv);
    if (args.clothing_images > 0 && static_cast<int>(labels.size()) > args.clothing_images)
      labels.resize(args.clothing_images);
    std::vector<synth::LabelledPhoto> photos;
    for (const io::LabelledImage& l : labels) {
      photos.push_back({args.clothing_photos / l.image, {}});
      for (int j = 0; j < io::kNumLspJoints; ++j)
        if (l.visible[j]) photos.back().joints.emplace(io::kLspJointNames[j], l.joints_px.col(j));
    }
    const synth::ClothingPhotos clothing = synth::CutClothing(photos, args.seed, csv.string());
    *clothing_source = clothing.source;
    return synth::Appearance::WithPhotos(model, args.seed, clothing.photos, clothing.mm_per_px);
  }
  return args.random_appearance ? synth::Appearance::Random(model, args.seed)
                                : synth::Appearance::Default(model);
}

camera::Camera MakeCamera(const SynthJob& args, const std::vector<body::BodyPose>& motion) {
  const synth::CameraPlacement& place = args.camera;
  if (args.camera_file.empty()) return synth::CameraForSequence(motion, place.ToOptions());
  const camera::Camera camera = io::ReadCamera(args.camera_file);
  if (camera.width() != place.width || camera.height() != place.height)
    throw InputError(args.camera_file.string(), 0,
                     fmt::format("camera image size {}x{} differs from --width/--height {}x{}",
                                 camera.width(), camera.height(), place.width, place.height));
  return camera;
}

// A glitch of the capture (body_pose.h LargestRootTurn), said before rendering.
void WarnOfImplausibleTurn(const SynthJob& args, const synth::SequenceMotion& motion,
                           const body::RootTurn& turn) {
  if (turn.degrees_per_s <= body::kImplausibleRootTurnDegPerS) return;
  spdlog::warn(
      "{}: the root turns at {:.0f} degrees/s between frames {} and {} ({:.2f} s after "
      "--start-time); people turn at a few hundred: a glitch in the capture? Another "
      "--start-time or --frames may leave it out",
      motion.source.empty() ? "the motion" : motion.source, turn.degrees_per_s, turn.frame - 1,
      turn.frame, turn.frame / args.fps);
}

// The settings used, as YAML (stored in the ground truth and DIR/synth.yaml):
// the inputs and what the motion turned out to be, then the options' table.
std::string ConfigYaml(const SynthJob& a, const fs::path& background,
                       const synth::SequenceMotion& motion, const body::RootTurn& turn,
                       const std::string& clothing_source) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  const auto put = [&](const char* key, const auto& value) {
    out << YAML::Key << key << YAML::Value << value;
  };
  put("command", "synth");
  put("conetrack_version", Version());
  for (const auto& [key, path] : {std::pair{"background", background},
                                  {"body", a.body},
                                  {"camera", a.camera_file},
                                  {"pose", a.pose},
                                  {"motion", a.motion},
                                  {"mocap", a.mocap},
                                  {"clothing_photos", a.clothing_photos}})
    put(key, path.string());
  put("clothing_source", clothing_source);
  put("random_appearance", a.random_appearance);
  if (motion.retarget_mean_mm >= 0.0) {
    out << YAML::Key << "retarget_residual_mm" << YAML::Value << YAML::BeginMap;
    put("mean", motion.retarget_mean_mm);
    put("max", motion.retarget_max_mm);
    out << YAML::EndMap;
  }
  out << YAML::Key << "largest_root_turn" << YAML::Value << YAML::BeginMap;
  put("degrees_per_s", turn.degrees_per_s);
  put("frame", turn.frame);
  out << YAML::EndMap << YAML::EndMap;
  synth::SequenceOptions settings = a;
  return std::string(out.c_str()) + "\n" + io::OptionsYaml(FieldsOf(settings));
}

// The sequence's files, each registered with `outputs`.
struct SynthFiles {
  fs::path video, truth, camera, preview, config;
};

// The column of the induced occluder's joint in the middle occluded frame
// (NaN when no frame is occluded or the joint is behind the camera).
double OccluderJointColumn(const synth::InducedLosses& induced,
                           const std::vector<body::BodyPose>& poses, const camera::Camera& camera) {
  if (induced.occluder_start < 0) return std::numeric_limits<double>::quiet_NaN();
  const int middle = std::min(induced.occluder_start + induced.occluder_frames / 2,
                              static_cast<int>(poses.size()) - 1);
  if (middle < 0) return std::numeric_limits<double>::quiet_NaN();
  const io::Joints2d px = io::ProjectJoints(camera, body::JointPositions(poses[middle]));
  return px(0, body::JointIndex(induced.occluder_joint));
}

// The induced occluder of `frame` drawn over `image` (InducedLosses).
void DrawOccluder(const synth::InducedLosses& induced, int frame, double joint_column,
                  cv::Mat* image) {
  if (!induced.Occluded(frame) || !std::isfinite(joint_column)) return;
  const double centre = induced.OccluderCentre(frame, joint_column);
  const int x0 = std::clamp(static_cast<int>(std::lround(centre - induced.occluder_width_px / 2)),
                            0, image->cols);
  const int x1 = std::clamp(static_cast<int>(std::lround(centre + induced.occluder_width_px / 2)),
                            0, image->cols);
  if (x1 > x0)
    (*image)(cv::Rect(x0, 0, x1 - x0, image->rows)).setTo(cv::Scalar::all(induced.occluder_grey));
}

// Renders every frame and writes the video, the ground truth, the optional
// frames and labels, the preview, the camera and the settings; returns the
// frames written (all but the dropped ones).
int WriteSequence(const SynthJob& args, const SynthFiles& files,
                  const synth::SequenceMotion& motion, const std::vector<body::BodyPose>& poses,
                  const camera::Camera& camera, const cv::Mat& background,
                  const synth::Appearance& appearance, const synth::SequenceRenderOptions& render,
                  const std::string& config) {
  const int num_frames = static_cast<int>(poses.size());
  io::VideoWriter video;
  video.Open(files.video, args.fps, cv::Size(args.camera.width, args.camera.height));
  io::GroundTruthWriter truth(files.truth, camera, *motion.model, args.fps, config);
  if (args.save_frames) {
    fs::create_directories(args.out / "frames");
    fs::create_directories(args.out / "labels");
  }
  const double occluder_column = OccluderJointColumn(args.induced, poses, camera);
  Progress progress("synth", num_frames, "frames");
  int written = 0;  // frames in the video and the ground truth (dropped ones are not)
  bool previewed = false;
  int last_kept = num_frames - 1;
  while (last_kept > 0 && args.induced.Dropped(last_kept)) --last_kept;
  for (int i = 0; i < num_frames; ++i) {
    if (args.induced.Dropped(i)) {
      progress.Tick();
      continue;
    }
    synth::Rendering r =
        synth::RenderSequenceFrame(camera, motion, poses[i], i, background, appearance, render);
    DrawOccluder(args.induced, i, occluder_column, &r.image);
    const body::Joints3d joints3d = body::JointPositions(poses[i]);
    const io::Joints2d joints2d = io::ProjectJoints(camera, joints3d);
    video.Write(r.image);
    truth.AppendFrame(written, poses[i].values(), joints3d, joints2d);
    if (args.save_frames) {
      io::WriteImage(args.out / "frames" / fmt::format("{:05d}.png", written), r.image);
      io::WriteImage(args.out / "labels" / fmt::format("{:05d}.png", written), r.labels);
    }
    ++written;
    // The middle frame, or the first kept after it, or the last kept.
    if ((i >= num_frames / 2 || i == last_kept) && !previewed) {
      previewed = true;
      cv::Mat preview = r.image.clone();
      DrawSkeleton(&preview, joints2d);
      io::WriteImage(files.preview, preview);
    }
    progress.Tick();
  }
  progress.Finish();
  video.Close();
  truth.Close();
  io::WriteCamera(files.camera, camera);
  std::ofstream(files.config) << config;
  return written;
}

}  // namespace

SynthResult RunSynthJob(const SynthJob& args) {
  // Said without the table's "finite and" (tests/tools/bad_input_test pins it).
  if (!(args.fps > 0)) throw InputError(fmt::format("--fps must be > 0 (got {})", args.fps));
  args.Check();

  // Read and check every input before anything is written.
  const synth::SequenceMotion motion = MakeMotion(args);
  const int num_frames =
      synth::SequenceFrameCount(motion, args.frames, args.fps, args.start_time_s);
  if (args.induced.drop_start == 0 && args.induced.drop_frames >= num_frames)
    throw InputError(fmt::format("--drop-start {} --drop-frames {} drops all {} frames",
                                 args.induced.drop_start, args.induced.drop_frames, num_frames));
  std::vector<body::BodyPose> poses;
  poses.reserve(num_frames);
  for (int i = 0; i < num_frames; ++i) poses.push_back(motion.pose_at(i / args.fps));
  const body::RootTurn turn = body::LargestRootTurn(poses, args.fps);
  WarnOfImplausibleTurn(args, motion, turn);
  const camera::Camera camera = MakeCamera(args, poses);
  const cv::Mat background = LoadBackground(args);
  const synth::SequenceRenderOptions render = args.Rendering();
  std::string clothing_source;
  const synth::Appearance appearance = MakeAppearance(args, *motion.model, &clothing_source);
  if (!clothing_source.empty()) spdlog::info("clothing cut from {}", clothing_source);

  OutputFiles outputs(args.out);
  const SynthFiles files{outputs.Add(args.video_name), outputs.Add("groundtruth.h5"),
                         outputs.Add("camera.yaml"), outputs.Add("preview.png"),
                         outputs.Add("synth.yaml")};
  const fs::path background_path =
      args.background.empty() ? FindDataFile("video/vtest.avi") : fs::path(args.background);
  const int written =
      WriteSequence(args, files, motion, poses, camera, background, appearance, render,
                    ConfigYaml(args, background_path, motion, turn, clothing_source));
  outputs.Commit();

  return SynthResult{written,     motion.model->name(), files.video,
                     files.truth, files.camera,         files.preview};
}

}  // namespace conetrack::experiment
