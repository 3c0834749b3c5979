// conetrack bench: the tracker's speed (experiment/bench.h).
#include <cstdio>

#include "command.h"
#include "conetrack/experiment/bench.h"
#include "conetrack/experiment/run_settings.h"
#include "option_flags.h"

namespace conetrack::tools {
namespace {

constexpr const char* kBenchHelp =
    "Measure the tracker's speed on a synthetic 640x480 walking sequence rendered in memory\n"
    "(the shipped body model walking across the shared video's first frame, or plain grey,\n"
    "with sensor noise), with the default TrackerOptions (partitioned annealing) and the\n"
    "likelihood of --cues / --likelihood-model (default: learned edge, ridge and flow), or\n"
    "the settings of --config (body, prior, annealing, features, likelihood).\n"
    "Figures:\n"
    "  (a) likelihood evaluations: --eval-particles poses, one prior propagation from the\n"
    "      true pose, each evaluated as in the tracker (forward kinematics,\n"
    "      camera::ProjectBody, Likelihood::Evaluate) on all threads, repeated for\n"
    "      >= --min-time s. evals/s = evaluations / wall time; samples/eval = mean image\n"
    "      samples per evaluation (CueScore::num_samples; a point at S scales counts S);\n"
    "      ns/sample = wall time / samples; ns/sample*thread = threads x wall / samples\n"
    "      (the cost of one sample on one core). 'likelihood only' times Evaluate alone on\n"
    "      poses projected beforehand.\n"
    "  (b) features: image::ComputeFrameFeatures per frame (ms) on the ROI the tracker uses\n"
    "      (StepResult::roi of frame 1) and on the whole image.\n"
    "  (c) tracker: Tracker::Step over --frames frames for each --particles-list entry:\n"
    "      mean and max wall ms per step, its features_ms and particles_ms (propagation,\n"
    "      projection, likelihood, partition layers), likelihood evaluations per frame\n"
    "      (particles x layers: partition passes x 6 partitions + 1) and how many of them\n"
    "      were computed (mean; the others are of exact copies of a resampled particle,\n"
    "      which get its score: StepResult::computed_evaluations), samples per evaluation\n"
    "      and the peak resident set (VmHWM of /proc/self/status, over the whole process\n"
    "      so far) after the run. Frame 0 (one layer, particles at the initial pose) is\n"
    "      not timed. With re-initialisation on (--config: reinit: {mode: auto}) it also\n"
    "      counts the frames with a search and gives their mean step and the others'.\n"
    "  --memory-frames N: 2000 particles over N frames (the rendered ones back and forth),\n"
    "      VmHWM and VmRSS after frames 10, N/2 and N: memory should stay flat.\n"
    "Targets (2 cores): >= 250,000 evals/s with the edge cue alone, >= 100,000 with edge,\n"
    "ridge and flow (a), <= 5 ns per sample (a, wall / samples),\n"
    "<= 33 ms mean step at 1000 particles (c). Prints a table, or JSON with --json\n"
    "(machine, scene, likelihood, features, tracker, memory, targets). Progress on stderr.\n"
    "Run on an idle machine: other load takes cores from the OpenMP loops (the load average\n"
    "is reported; OMP_WAIT_POLICY=passive avoids spinning on preempted threads).\n"
    "Example: conetrack bench --particles-list 1000 --frames 20 --json\n"
    "The speed of a run's settings: conetrack bench --config out/track/results.h5";

struct BenchArgs {
  experiment::BenchOptions options;
  std::string config;
  bool json = false;
};

}  // namespace

void AddBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", kBenchHelp);
  cmd->add_flag("--json", args->json, "Print one JSON object instead of the table");
  auto flags = std::make_shared<OptionFlags>();
  flags->AddAll(cmd, FieldsOf(args->options));
  tracker::TrackingSettings defaults;
  auto settings_flags = std::make_shared<OptionFlags>(/*check_ranges=*/false);
  for (const char* path : {"cues", "cue_weights", "likelihood_model"})
    settings_flags->Add(cmd, FieldsOf(defaults), FlagOf(path), path);
  cmd->add_option("--config", args->config,
                  "Tracking settings (a YAML file or a results file, as `track --config` reads "
                  "them): the body, prior, likelihood, annealing and features of every figure; "
                  "--cues, --cue-weights, --likelihood-model given override it; the particle "
                  "counts and the seed are this command's. The targets are for the defaults");
  cmd->callback([args, flags, settings_flags] {
    flags->Apply(FieldsOf(args->options));
    tracker::TrackingSettings settings = experiment::ReadConfigSettings(args->config);
    settings_flags->Apply(FieldsOf(settings));
    const auto result = experiment::RunBench(args->options, settings, args->config);
    if (args->json) {
      std::printf("%s\n", result.dump(2).c_str());
    } else {
      experiment::PrintBenchTable(result, stdout);
    }
    std::fflush(stdout);
  });
}

}  // namespace conetrack::tools
