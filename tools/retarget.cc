// conetrack retarget: fits the cone body to a motion-capture file (ASF/AMC or
// BVH) and writes the pose sequence in the ground-truth layout
// (io/ground_truth.h), with the per-joint residual of the fit.
#include "conetrack/mocap/retarget.h"

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "command.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/core/data_path.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/progress.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/mocap/motion_file.h"
#include "conetrack/mocap/retarget_report.h"
#include "conetrack/synth/scene.h"
#include "option_flags.h"
#include "conetrack/experiment/output_files.h"

namespace conetrack::tools {
namespace {

namespace fs = std::filesystem;

struct RetargetArgs {
  fs::path input;
  fs::path out;
  fs::path body;  // empty: the default model
  bool no_fit = false;
  bool json = false;
  mocap::MotionFileOptions read;   // --asf, --amc-fps
  mocap::RetargetOptions options;  // --fps
  // --width, --height, --azimuth (default: a side view from the subject's right)
  synth::CameraPlacement camera{.azimuth_deg =
                                    RadToDeg(synth::SequenceCameraOptions().azimuth_rad)};
};

// The settings and the fit's outcome, stored in the file's config attribute.
std::string ConfigYaml(const RetargetArgs& a, const fs::path& body_path,
                       const mocap::JointTrajectories& motion, const mocap::RetargetResult& r) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  const auto put = [&](const char* key, const auto& value) {
    out << YAML::Key << key << YAML::Value << value;
  };
  put("command", "retarget");
  put("conetrack_version", Version());
  put("input", a.input.string());
  put("asf", a.read.asf.string());
  put("skeleton_family", mocap::FamilyName(motion.family));
  put("input_frames", r.input_frames);
  put("input_fps", r.input_fps);
  put("fps", r.fps);
  put("resampling", "linear interpolation of the mocap points before the IK (mocap/retarget.h)");
  put("body", body_path.string());
  put("fit_body", !a.no_fit);
  out << YAML::Key << "body_dimensions" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, value] : r.dimensions.Named()) put(name.c_str(), value);
  out << YAML::EndMap;
  put("joints3d", "the fitted body's joints at the solved poses (not the mocap points)");
  put("camera",
      "placed by synth::CameraForSequence so that every pose is in view (a mocap file has no "
      "camera)");
  put("width", a.camera.width);
  put("height", a.camera.height);
  put("azimuth_deg", a.camera.azimuth_deg);
  put("residual_mean_mm", r.overall.mean_mm);
  put("residual_max_mm", r.overall.max_mm);
  put("restarts", r.restarts);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void PrintReport(const RetargetArgs& a, const mocap::JointTrajectories& motion,
                 const mocap::RetargetResult& r, const body::RootTurn& turn) {
  if (a.json) {
    nlohmann::json j = mocap::RetargetReportJson(r, motion, turn);
    j["input"] = a.input.string();
    j["output"] = a.out.string();
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("retargeted %s (%s, %d frames at %.4g Hz) onto the cone body: %d frames at %.4g Hz\n",
              a.input.c_str(), mocap::FamilyName(motion.family).c_str(), r.input_frames,
              r.input_fps, r.NumFrames(), r.fps);
  std::printf("%swrote %s\n", mocap::RetargetReportText(r, turn).c_str(), a.out.c_str());
}

// The fit as a ground truth (ground_truth.h) seen by a camera placed to keep
// every pose in view.
void WriteRetargeted(const fs::path& out_path, const RetargetArgs& args, const fs::path& body_path,
                     const mocap::JointTrajectories& motion, const mocap::RetargetResult& result) {
  const camera::Camera camera = synth::CameraForSequence(result.poses, args.camera.ToOptions());
  io::GroundTruthWriter writer(out_path, camera, *result.model, result.fps,
                               ConfigYaml(args, body_path, motion, result));
  for (int f = 0; f < result.NumFrames(); ++f)
    writer.AppendFrame(f, result.poses[f].values(), result.joints[f],
                       io::ProjectJoints(camera, result.joints[f]));
  writer.Close();
}

int RunRetarget(RetargetArgs args) {
  if (args.out.empty() || args.out.filename().empty())
    throw InputError("--out must name a file (e.g. motion.h5)");

  // Read and check every input before anything is written.
  args.options.fit_body = !args.no_fit;
  args.read.Check();
  args.options.Check();
  args.camera.Check();
  const mocap::RetargetOptions& options = args.options;
  const fs::path body_path = args.body.empty() ? experiment::DefaultBodyModelPath() : args.body;
  const body::BodyModel base = io::ReadBodyModel(body_path);
  const mocap::JointTrajectories motion = mocap::ReadMotionFile(args.input, args.read);
  spdlog::info("{}: {} frames at {:g} Hz, {} points ({})", args.input.string(), motion.NumFrames(),
               motion.fps, motion.NumJoints(), mocap::FamilyName(motion.family));

  const fs::path dir = args.out.parent_path().empty() ? fs::path(".") : args.out.parent_path();
  experiment::OutputFiles outputs(dir);  // fails now, not after the fit, if OUT cannot be written
  const fs::path out_path = outputs.Add(args.out.filename().string());

  mocap::RetargetResult result;
  {
    const double fps = options.output_fps;
    const int frames = fps > 0 ? mocap::Resample(motion, fps).NumFrames() : motion.NumFrames();
    Progress progress("retarget", frames, "frames");
    result = mocap::Retarget(motion, base, options, [&](int) { progress.Tick(); });
    progress.Finish();
  }

  WriteRetargeted(out_path, args, body_path, motion, result);
  outputs.Commit();

  const body::RootTurn turn = body::LargestRootTurn(result.poses, result.fps);
  if (turn.degrees_per_s > body::kImplausibleRootTurnDegPerS)
    spdlog::warn(
        "{}: the root turns at {:.0f} degrees/s between frames {} and {} ({:.2f} s); "
        "people turn at a few hundred: a glitch in the capture?",
        args.input.string(), turn.degrees_per_s, turn.frame - 1, turn.frame,
        turn.frame / result.fps);
  PrintReport(args, motion, result, turn);
  if (result.restarts > 0)
    spdlog::info(
        "{} frames needed restarts of the IK (the warm start was off by more than {:g} mm)",
        result.restarts, options.restart_threshold_mm);
  return 0;
}

// The tables of the reading, the fit and the camera, one level.
OptionFields FieldsOfArgs(RetargetArgs& a) {
  return [&a](OptionVisitor& v) {
    a.read.VisitFields(v);
    a.options.VisitFields(v);
    a.camera.VisitFields(v);
  };
}

constexpr std::pair<const char*, const char*> kFlags[] = {
    {"--asf", "asf"},     {"--amc-fps", "amc_fps"}, {"--fps", "output_fps"},
    {"--width", "width"}, {"--height", "height"},   {"--azimuth", "azimuth_deg"}};

}  // namespace

void AddRetargetCommand(CLI::App& app) {
  auto args = std::make_shared<RetargetArgs>();
  CLI::App* cmd = app.add_subcommand(
      "retarget",
      "Fit the cone body to a motion-capture file and write its pose sequence.\n"
      "Reads FILE (.amc with its .asf skeleton, or .bvh), maps the mocap joints onto the\n"
      "body's 15 joints (pelvis = midpoint of the hip joints; see\n"
      "include/conetrack/mocap/retarget.h for the table), sets the body's dimensions to the\n"
      "subject's (medians over frames: thigh, shin, upper-arm and forearm lengths per side,\n"
      "pelvis to thorax, hip half-width, neck to head top, and each shoulder's offset from\n"
      "the pelvis in the torso frame; radii, hands and feet scaled with the overall size;\n"
      "see mocap/body_fit.h), then solves the 25 DOFs of each frame by damped least squares\n"
      "within the joint limits, warm-started from the previous frame.\n"
      "Writes OUT (HDF5, the ground-truth layout that 'conetrack synth' writes: pose,\n"
      "joints3d of the fitted body, joints2d, fps, the fitted body model, a camera, and the\n"
      "settings and fitted dimensions as YAML in the config attribute). A mocap file has no\n"
      "camera, so one is placed to keep every pose in view (side view from the subject's\n"
      "right by default, --azimuth) so that joints2d is meaningful.\n"
      "Reports the residual: per joint, the distance (mm) between the fitted body's joint\n"
      "and the mapped mocap point, mean and max over frames, and overall. It is not zero on\n"
      "real data: the cone body has a rigid one-piece torso (no spine bend), shoulders fixed\n"
      "on it (no clavicle motion) and no ankle or wrist DOFs.\n"
      "Frame rate: --fps resamples the mocap points (linear interpolation) before the fit;\n"
      "120 -> 30 Hz takes exactly every 4th frame. .amc files do not store their rate: pass\n"
      "--amc-fps 30 for the shared walk30_*/jog30_* files.\n"
      "Example: conetrack retarget $CONETRACK_DATA/mocap/cmu_amc/07/07_01.amc --out walk.h5");
  cmd->add_option("FILE", args->input, "Motion file: .amc (ASF/AMC) or .bvh")->required();
  cmd->add_option("--out", args->out, "Output file (.h5), ground-truth layout")->required();
  cmd->add_option("--body", args->body, "Body model YAML (default: models/body/sidenbladh.yaml)");
  cmd->add_flag("--no-fit", args->no_fit,
                "Keep the body model's dimensions instead of fitting them to the subject");
  cmd->add_flag("--json", args->json,
                "Print only the report as JSON on stdout: {input, skeleton_family, output,\n"
                "input_frames, input_fps, frames, fps, residual: {mean_mm, max_mm, per_joint:\n"
                "{JOINT: {mean_mm, max_mm}}}, body_dimensions: {NAME: mm, scale},\n"
                "largest_root_turn: {degrees_per_s, frame} (a glitch of the capture when\n"
                "over 720), restarts}");
  auto flags = std::make_shared<OptionFlags>();
  for (const auto& [flag, path] : kFlags) flags->Add(cmd, FieldsOfArgs(*args), flag, path);
  cmd->callback([args, flags] {
    flags->Apply(FieldsOfArgs(*args));
    RunRetarget(*args);
  });
}

}  // namespace conetrack::tools
