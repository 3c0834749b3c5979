// conetrack demo: renders a synthetic walk, tracks it with and without the
// likelihood, and reports the errors against the exact ground truth.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "command.h"
#include "conetrack/core/error.h"
#include "conetrack/core/timing.h"
#include "conetrack/eval/metrics.h"
#include "synth.h"
#include "track.h"

namespace conetrack::tools {
namespace {

struct DemoArgs {
  fs::path out = "out/demo";
  int frames = 60;
  int particles = 500;
  uint64_t seed = 1;
};

// Tracks the rendered sequence into dir; returns its evaluation.
// The likelihood of one of the demo's runs, as `track --cues --likelihood-model`;
// null: track's default (the learned edge, ridge and flow).
struct DemoLikelihood {
  const char* cues = nullptr;
  const char* model = nullptr;
};

eval::Evaluation TrackAndEvaluate(const DemoArgs& args, const fs::path& sequence,
                                  const fs::path& dir, const DemoLikelihood& likelihood) {
  TrackArgs track;
  track.video = sequence / "video.avi";
  track.camera = sequence / "camera.yaml";
  track.init = sequence / "groundtruth.h5";
  track.out = dir / "results.h5";
  track.overlay = dir / "overlay.mp4";
  track.csv = dir / "joints.csv";
  track.settings.tracker.num_particles = args.particles;
  track.settings.tracker.seed = args.seed;
  if (likelihood.cues) {
    SetField(FieldsOf(track.settings), "cues", likelihood.cues);
    SetField(FieldsOf(track.settings), "likelihood_model", likelihood.model);
  }
  fs::create_directories(dir);
  Timer timer;
  RunTrack(track);
  spdlog::info("tracked {} frames (cues {}, model {}) in {:.1f} s", args.frames,
               ListFields(FieldsOf(track.settings.tracker.likelihood))[0].value,
               track.settings.tracker.likelihood.model_path, timer.Seconds());
  const eval::Evaluation e = EvaluateFiles(track.out, track.init, eval::MetricsOptions{});
  eval::WriteFramesCsv(e, dir / "errors.csv");
  try {
    PlotErrors(dir / "errors.csv", dir / "errors.png");
  } catch (const InputError& error) {
    spdlog::warn("no plot: {}", error.what());
  }
  return e;
}

void PrintRow(const char* name, const eval::Evaluation& e) {
  std::printf("  %-24s %10.1f %10.1f %10.1f %8.2f\n", name, e.mpjpe_root_relative_mm.mean,
              e.mpjpe_mm.mean, e.error_2d_px.mean, e.pck3d.mean);
}

int RunDemo(const DemoArgs& args) {
  if (args.frames < 2) throw InputError(fmt::format("--frames must be >= 2 (got {})", args.frames));
  SynthArgs synth;
  synth.out = args.out / "sequence";
  synth.frames = args.frames;
  synth.seed = args.seed;
  spdlog::info("rendering {} frames into {}", args.frames, synth.out.string());
  RunSynth(synth);
  const eval::Evaluation learned =
      TrackAndEvaluate(args, synth.out, args.out / "track", DemoLikelihood{});
  const eval::Evaluation placeholder =
      TrackAndEvaluate(args, synth.out, args.out / "placeholder_edge", {"edge", "placeholder"});
  const eval::Evaluation without =
      TrackAndEvaluate(args, synth.out, args.out / "prior_only", {"none", "placeholder"});

  std::printf("\nconetrack demo: %d frames of a synthetic walk, %d particles, seed %llu\n",
              args.frames, args.particles, static_cast<unsigned long long>(args.seed));
  std::printf("  %-24s %10s %10s %10s %8s\n", "mean over frames", "MPJPE-rr", "MPJPE", "2D",
              "PCK3D");
  std::printf("  %-24s %10s %10s %10s %8s\n", "", "(mm)", "(mm)", "(px)", "@150mm");
  PrintRow("learned edge+ridge+flow", learned);
  PrintRow("placeholder edge", placeholder);
  PrintRow("prior only (no image)", without);
  std::printf("\nsequence:      %s (video.avi, groundtruth.h5, camera.yaml)\n", synth.out.c_str());
  for (const char* dir : {"track", "placeholder_edge", "prior_only"}) {
    const fs::path d = args.out / dir;
    std::printf("%-14s %s (results.h5, overlay.mp4, joints.csv, errors.csv, errors.png)\n",
                (std::string(dir) + ":").c_str(), d.c_str());
  }
  return 0;
}

}  // namespace

void AddDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "The whole pipeline on synthetic data: renders a walking sequence with exact ground\n"
      "truth (conetrack synth), tracks it from the true first pose with the learned edge,\n"
      "ridge and flow likelihood (models/likelihood/default.h5) and, for comparison, with the\n"
      "placeholder edge model and with the motion prior alone (conetrack track), and prints the\n"
      "errors (conetrack evaluate: root-relative and absolute MPJPE in mm, 2D joint error in\n"
      "px, PCK3D at 150 mm) and where the overlay videos, CSVs and error plots are.");
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_option("--frames", args->frames, "Frames to render and track")->capture_default_str();
  cmd->add_option("--particles", args->particles, "Particles")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the rendering and the tracker")
      ->capture_default_str();
  cmd->callback([args] { RunDemo(*args); });
}

}  // namespace conetrack::tools
