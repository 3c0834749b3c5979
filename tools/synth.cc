// conetrack synth: renders a synthetic walking sequence (or a held pose) of
// the cone body over a real background, with its ground truth
// (experiment/synth_job.h).
#include <cstdio>
#include <utility>

#include "command.h"
#include "conetrack/experiment/synth_job.h"
#include "option_flags.h"

namespace conetrack::tools {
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
    {"--seed", "seed"},
    {"--occluder-start", "occluder_start"},
    {"--occluder-frames", "occluder_frames"},
    {"--occluder-width", "occluder_width_px"},
    {"--occluder-sweep", "occluder_sweep_px"},
    {"--occluder-grey", "occluder_grey"},
    {"--occluder-joint", "occluder_joint"},
    {"--drop-start", "drop_start"},
    {"--drop-frames", "drop_frames"}};
// Flags whose range errors name the field (Check()) or are said by hand:
// tests/tools/bad_input_test pins "--fps must be > 0" and "noise_sigma".
constexpr std::pair<const char*, const char*> kFieldNamedFlags[] = {{"--fps", "fps"},
                                                                    {"--noise", "noise_sigma"}};

void PrintSynthResult(const experiment::SynthJob& job, const experiment::SynthResult& r) {
  std::printf("rendered %d frames (%dx%d, %.4g fps) of the cone body '%s'\n", r.frames,
              job.camera.width, job.camera.height, job.fps, r.body.c_str());
  std::printf("  video:        %s\n  ground truth: %s\n  camera:       %s\n  preview:      %s\n",
              r.video.c_str(), r.ground_truth.c_str(), r.camera.c_str(), r.preview.c_str());
}

void AddInputOptions(CLI::App* cmd, experiment::SynthJob* args) {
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
  auto args = std::make_shared<experiment::SynthJob>();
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
    PrintSynthResult(*args, experiment::RunSynthJob(*args));
  });
}

}  // namespace conetrack::tools
