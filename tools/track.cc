// conetrack track: tracks the cone body through a video with the particle
// filter and streams the results to HDF5 (experiment/track_job.h).
#include <filesystem>
#include <utility>

#include "command.h"
#include "conetrack/experiment/run_settings.h"
#include "conetrack/experiment/track_job.h"
#include "option_flags.h"

namespace conetrack::tools {

namespace fs = std::filesystem;

namespace {

// The flags of `track` that set a field of its settings, with that field's path.
constexpr std::pair<const char*, const char*> kSettingsFlags[] = {
    {"--body", "body"},
    {"--particles", "particles"},
    {"--seed", "seed"},
    {"--prior", "prior"},
    {"--prior-model", "prior_model"},
    {"--cues", "cues"},
    {"--cue-weights", "cue_weights"},
    {"--likelihood-model", "likelihood_model"},
    {"--passes", "partition_passes"},
    {"--islands", "islands"},
    {"--reinit", "reinit.mode"},
};

}  // namespace

void AddTrackCommand(CLI::App& app) {
  auto args = std::make_shared<experiment::TrackJob>();
  auto flags = std::make_shared<OptionFlags>(/*check_ranges=*/false);
  auto config = std::make_shared<fs::path>();
  CLI::App* cmd = app.add_subcommand(
      "track",
      "Track the cone body through a video with a particle filter (Sidenbladh, Black & Fleet,\n"
      "ECCV 2000): per frame the motion prior propagates every particle, the edge likelihood\n"
      "scores its projected cones against Gaussian-derivative responses of the frame, and the\n"
      "partitioned annealing layers (Deutscher et al. 2000; MacCormick & Isard 2000) select and\n"
      "refine the body part by part. The results are\n"
      "written frame by frame to an HDF5 file (estimate pose, 15 joints in 3D and 2D, joint\n"
      "spread, ESS, log-likelihood, flags; layout in the README), so a killed run keeps every\n"
      "finished frame. Progress shows frames/s, ETA and the effective sample size.\n"
      "Settings without a flag of their own (the priors' noise levels per DOF group, the\n"
      "annealing, resampling, feature scales) come from --config: a YAML file, or an earlier\n"
      "run's results file, whose `config` attribute holds every setting it used (keys in the\n"
      "README, 'Tracking configuration'). Flags given override the file.\n"
      "Example: conetrack track out/walk/video.avi --camera out/walk/camera.yaml \\\n"
      "           --init out/walk/groundtruth.h5 --out out/track/results.h5 --overlay "
      "out/track/overlay.mp4\n"
      "Repeat a run's settings on another video: conetrack track VIDEO --camera CAM --init INIT "
      "\\\n"
      "           --config out/track/results.h5 --out out/again/results.h5");
  cmd->add_option("VIDEO", args->video, "Video file (any OpenCV reads) or image directory")
      ->required();
  cmd->add_option("--camera", args->camera, "Camera calibration YAML (its image size must match)")
      ->required();
  cmd->add_option(
         "--init", args->init,
         "Initial pose: a ground-truth .h5 (its frame --init-frame; the next frame gives the "
         "initial velocity) or a pose file (.yaml/.json with named DOFs; starts at rest)")
      ->required();
  cmd->add_option("--init-frame", args->init_frame,
                  "Frame of a ground-truth --init (default: --first-frame)");
  cmd->add_option("--config", *config,
                  "Tracking settings: a YAML file, or a results file (.h5) whose settings are "
                  "repeated (its inputs are not); flags given override it");
  cmd->add_option("--out", args->out, "Results file (.h5)")->required();
  cmd->add_option("--overlay", args->overlay, "Overlay video of the estimate (.mp4, .avi, .mkv)");
  cmd->add_flag("--overlay-particles", args->overlay_particles,
                "Also draw the joints of up to 50 particles in the overlay");
  cmd->add_option("--csv", args->csv, "Joints CSV: frame, then x,y,z (mm), u,v (px) per joint");
  cmd->add_flag("--save-particles", args->save_particles,
                "Store every particle's pose and log-weight per frame in the results");
  tracker::TrackingSettings defaults;
  for (const auto& [flag, path] : kSettingsFlags) flags->Add(cmd, FieldsOf(defaults), flag, path);
  cmd->add_option("--first-frame", args->first_frame, "First video frame to track")
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "Number of frames (0 = to the end)")
      ->capture_default_str();
  cmd->add_option("--fps", args->fps, "Frame rate of an image directory")->capture_default_str();
  cmd->callback([args, flags, config] {
    args->settings = experiment::ReadConfigSettings(*config);
    flags->Apply(FieldsOf(args->settings));
    experiment::RunTrackJob(*args);
  });
}

}  // namespace conetrack::tools
