// conetrack synth: renders a synthetic walking sequence (or a held pose) of
// the cone body over a real background, with its ground truth.
#include "synth.h"

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <utility>

#include "command.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/progress.h"
#include "conetrack/core/random.h"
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
#include "option_flags.h"
#include "output_files.h"
#include "overlay.h"

namespace conetrack::tools {
namespace {

namespace fs = std::filesystem;

// The background image: an image file, or frame K of a video or image directory.
cv::Mat LoadBackground(const SynthArgs& args) {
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
synth::SequenceMotion MakeMotion(const SynthArgs& args) {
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
synth::Appearance MakeAppearance(const SynthArgs& args, const body::BodyModel& model,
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

camera::Camera MakeCamera(const SynthArgs& args, const std::vector<body::BodyPose>& motion) {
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
void WarnOfImplausibleTurn(const SynthArgs& args, const synth::SequenceMotion& motion,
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
std::string ConfigYaml(const SynthArgs& a, const fs::path& background,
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

// Renders every frame and writes the video, the ground truth, the optional
// frames and labels, the preview, the camera and the settings.
void WriteSequence(const SynthArgs& args, const SynthFiles& files,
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
  Progress progress("synth", num_frames, "frames");
  for (int i = 0; i < num_frames; ++i) {
    const synth::Rendering r =
        synth::RenderSequenceFrame(camera, motion, poses[i], i, background, appearance, render);
    const body::Joints3d joints3d = body::JointPositions(poses[i]);
    const io::Joints2d joints2d = io::ProjectJoints(camera, joints3d);
    video.Write(r.image);
    truth.AppendFrame(i, poses[i].values(), joints3d, joints2d);
    if (args.save_frames) {
      io::WriteImage(args.out / "frames" / fmt::format("{:05d}.png", i), r.image);
      io::WriteImage(args.out / "labels" / fmt::format("{:05d}.png", i), r.labels);
    }
    if (i == num_frames / 2) {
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
}

}  // namespace

int RunSynth(const SynthArgs& args) {
  // Said without the table's "finite and" (tests/tools/bad_input_test pins it).
  if (!(args.fps > 0)) throw InputError(fmt::format("--fps must be > 0 (got {})", args.fps));
  args.Check();

  // Read and check every input before anything is written.
  const synth::SequenceMotion motion = MakeMotion(args);
  const int num_frames =
      synth::SequenceFrameCount(motion, args.frames, args.fps, args.start_time_s);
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
  WriteSequence(args, files, motion, poses, camera, background, appearance, render,
                ConfigYaml(args, background_path, motion, turn, clothing_source));
  outputs.Commit();

  std::printf("rendered %d frames (%dx%d, %.4g fps) of the cone body '%s'\n", num_frames,
              args.camera.width, args.camera.height, args.fps, motion.model->name().c_str());
  std::printf("  video:        %s\n  ground truth: %s\n  camera:       %s\n  preview:      %s\n",
              files.video.c_str(), files.truth.c_str(), files.camera.c_str(),
              files.preview.c_str());
  return 0;
}

namespace {

// The flags of the sequence's table, named as before it had one.
constexpr std::pair<const char*, const char*> kFlags[] = {
    {"--frames", "frames"},
    {"--width", "width"},
    {"--height", "height"},
    {"--background-frame", "background_frame"},
    {"--subject-height", "subject_height_mm"},
    {"--distance", "distance_mm"},
    {"--camera-height", "camera_height_mm"},
    {"--azimuth", "azimuth_deg"},
    {"--fov", "fov_deg"},
    {"--asf", "asf"},
    {"--amc-fps", "amc_fps"},
    {"--start-time", "start_time_s"},
    {"--clothing-images", "clothing_images"},
    {"--walk-speed", "walk_speed_mm_per_s"},
    {"--walk-period", "walk_period_s"},
    {"--heading", "heading_deg"},
    {"--blur", "blur_sigma_px"},
    {"--motion-blur", "motion_blur"},
    {"--supersampling", "supersampling"},
    {"--ambient", "ambient"},
    {"--diffuse", "diffuse"},
    {"--seed", "seed"}};
// Flags whose range errors name the field (Check()) or are said by hand:
// tests/tools/bad_input_test pins "--fps must be > 0" and "noise_sigma".
constexpr std::pair<const char*, const char*> kFieldNamedFlags[] = {{"--fps", "fps"},
                                                                    {"--noise", "noise_sigma"}};

void AddInputOptions(CLI::App* cmd, SynthArgs* args) {
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->required();
  cmd->add_option("--background", args->background,
                  "Background: an image, a video or an image directory (default: the shared "
                  "video/vtest.avi; plain grey if absent)");
  cmd->add_option("--body", args->body, "Body model YAML")->capture_default_str();
  cmd->add_option("--camera", args->camera_file,
                  "Camera calibration YAML (OpenCV FileStorage with extrinsics); default: placed "
                  "automatically from --distance/--camera-height/--azimuth/--fov");
  cmd->add_option("--pose", args->pose,
                  "Hold this pose (YAML/JSON with named DOFs) instead of walking");
  cmd->add_option("--motion", args->motion,
                  "Render this recorded motion instead of walking: a pose sequence in the "
                  "ground-truth layout (e.g. from 'conetrack retarget'), on its own body model, "
                  "resampled to --fps");
  cmd->add_option("--mocap", args->mocap,
                  "Render motion capture: an .amc (with its .asf) or .bvh file, retargeted onto "
                  "--body fitted to the subject (see 'conetrack retarget'), resampled to --fps");
  cmd->add_option("--clothing-photos", args->clothing_photos,
                  "Cut the shirt and trousers from a photograph of a person: a directory with "
                  "joints.csv and the images, e.g. $CONETRACK_DATA/images/lspet (image chosen by "
                  "--seed)");
  cmd->add_flag("--random-appearance", args->random_appearance,
                "Clothing colours and patterns drawn from the seed");
  cmd->add_option("--video-name", args->video_name, "Video file name in DIR (.avi, .mp4 or .mkv)")
      ->capture_default_str();
  cmd->add_flag("--save-frames", args->save_frames,
                "Also write DIR/frames/NNNNN.png and the part labels DIR/labels/NNNNN.png");
}

}  // namespace

void AddSynthCommand(CLI::App& app) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synth",
      "Render a synthetic sequence of the cone body with exact ground truth.\n"
      "By default a person walks (a built-in procedural gait, not motion capture) across a\n"
      "frame of the shared video video/vtest.avi, seen by a camera placed so that the whole\n"
      "body stays in view. Writes DIR/video.avi, DIR/groundtruth.h5 (pose, 15 joints in 3D\n"
      "and 2D, camera, body model; see the README), DIR/camera.yaml, DIR/preview.png (the\n"
      "middle frame with the projected joints drawn) and DIR/synth.yaml (the settings).\n"
      "Example: conetrack synth --out out/walk --frames 120 --azimuth -90 --noise 4");
  AddInputOptions(cmd, args.get());
  auto flags = std::make_shared<OptionFlags>();
  auto field_named = std::make_shared<OptionFlags>(/*check_ranges=*/false);
  synth::SequenceOptions& options = *args;
  for (const auto& [flag, path] : kFlags) flags->Add(cmd, FieldsOf(options), flag, path);
  for (const auto& [flag, path] : kFieldNamedFlags)
    field_named->Add(cmd, FieldsOf(options), flag, path);
  cmd->callback([args, flags, field_named] {
    synth::SequenceOptions& options = *args;
    flags->Apply(FieldsOf(options));
    field_named->Apply(FieldsOf(options));
    RunSynth(*args);
  });
}

}  // namespace conetrack::tools
