// conetrack demo: renders a synthetic walk, tracks it with and without the
// likelihood, and reports the errors against the exact ground truth
// (experiment/demo_job.h).
#include <cstdio>

#include "command.h"
#include "conetrack/experiment/demo_job.h"
#include "option_flags.h"

namespace conetrack::tools {
namespace {

void PrintDemo(const experiment::DemoOptions& o, const experiment::DemoResult& r) {
  std::printf("\nconetrack demo: %d frames of a synthetic walk, %d particles, seed %llu\n",
              o.frames, o.particles, static_cast<unsigned long long>(o.seed));
  std::printf("  %-24s %10s %10s %10s %8s\n", "mean over frames", "MPJPE-rr", "MPJPE", "2D",
              "PCK3D");
  std::printf("  %-24s %10s %10s %10s %8s\n", "", "(mm)", "(mm)", "(px)", "@150mm");
  for (const experiment::DemoRun& run : r.runs) {
    const eval::Evaluation& e = run.evaluation;
    std::printf("  %-24s %10.1f %10.1f %10.1f %8.2f\n", run.name.c_str(),
                e.mpjpe_root_relative_mm.mean, e.mpjpe_mm.mean, e.error_2d_px.mean, e.pck3d.mean);
  }
  std::printf("\nsequence:      %s (video.avi, groundtruth.h5, camera.yaml)\n", r.sequence.c_str());
  for (const experiment::DemoRun& run : r.runs)
    std::printf("%-14s %s (results.h5, overlay.mp4, joints.csv, errors.csv, errors.png)\n",
                (run.dir.filename().string() + ":").c_str(), run.dir.c_str());
}

}  // namespace

void AddDemoCommand(CLI::App& app) {
  auto options = std::make_shared<experiment::DemoOptions>();
  auto flags = std::make_shared<OptionFlags>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "The whole pipeline on synthetic data: renders a walking sequence with exact ground\n"
      "truth (conetrack synth), tracks it from the true first pose with the learned edge,\n"
      "ridge and flow likelihood (models/likelihood/default.h5) and, for comparison, with the\n"
      "placeholder edge model and with the motion prior alone (conetrack track), and prints the\n"
      "errors (conetrack evaluate: root-relative and absolute MPJPE in mm, 2D joint error in\n"
      "px, PCK3D at 150 mm) and where the overlay videos, CSVs and error plots are.");
  cmd->add_option("--out", options->out, "Output directory")->capture_default_str();
  flags->AddAll(cmd, FieldsOf(*options));
  cmd->callback([options, flags] {
    flags->Apply(FieldsOf(*options));
    PrintDemo(*options, experiment::RunDemo(*options));
  });
}

}  // namespace conetrack::tools
