// conetrack evaluate: compares a tracking run (results HDF5) with the ground
// truth of its sequence (experiment/evaluation_job.h) and reports the errors.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "command.h"
#include "conetrack/eval/summary_table.h"
#include "conetrack/experiment/evaluation_job.h"
#include "option_flags.h"

namespace conetrack::tools {
namespace {

struct EvaluateArgs {
  experiment::EvaluationJob job;
  bool json = false;
};

void PrintTable(const eval::Evaluation& e, const EvaluateArgs& args) {
  std::printf("evaluated %d frames of %s against %s (%d ground-truth frames)\n", e.NumFrames(),
              args.job.results.c_str(), args.job.ground_truth.c_str(), e.num_ground_truth_frames);
  if (e.results_complete) {
    std::printf("results file: complete\n");
  } else {
    std::printf(
        "results file: INCOMPLETE (the tracking run did not finish); only its %d completed "
        "frames are evaluated\n",
        e.NumFrames());
  }
  std::printf("%s", eval::SummaryTable(e).c_str());
}

void PrintReinit(const nlohmann::json& r) {
  std::printf("re-initialisation: %d searches, %d replaced particles, on %d frames\n",
              r["searches"].get<int>(), r["searches_injected"].get<int>(),
              r["frames_reinitialised"].get<int>());
  for (const auto& [name, c] : r["chains"].items()) {
    const nlohmann::json& ep = c["episodes"];
    const nlohmann::json& f = ep["frames_to_recovery"];
    std::printf(
        "  %-10s %d losses (end joint > %g mm; %d frames): %d detected, %d recovered "
        "(frames from detection: median %s, max %s), %d missed; judged lost on %d "
        "frames, %d of them false alarms\n",
        name.c_str(), ep["losses"].get<int>(), r["lost_mm"].get<double>(),
        ep["lost_frames"].get<int>(), ep["detected"].get<int>(), ep["recovered"].get<int>(),
        f["median"].is_null() ? "-" : f["median"].dump().c_str(),
        f["max"].is_null() ? "-" : f["max"].dump().c_str(), ep["missed"].get<int>(),
        c["frames_judged_lost"].get<int>(), ep["false_alarm_frames"].get<int>());
  }
}

void Report(const experiment::EvaluationOutput& out, const EvaluateArgs& args) {
  const eval::Evaluation& e = out.evaluation;
  if (args.json) {
    nlohmann::json j = eval::ToJson(e);
    if (!out.reinit.is_null()) j["reinit"] = out.reinit;
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    PrintTable(e, args);
    if (!out.reinit.is_null()) PrintReinit(out.reinit);
  }
  spdlog::info("per-frame errors: {}", out.csv.string());
  if (!args.job.plot.empty()) spdlog::info("plot: {}", args.job.plot.string());
  if (!e.results_complete)
    spdlog::warn("{} is incomplete: {} of {} ground-truth frames evaluated",
                 args.job.results.string(), e.NumFrames(), e.num_ground_truth_frames);
}

}  // namespace

void AddEvaluateCommand(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  auto flags = std::make_shared<OptionFlags>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Compare a tracking run with the ground truth of its sequence.\n"
      "Reads RESULTS.h5 (written by 'conetrack track') and GT.h5 (groundtruth.h5 written by\n"
      "'conetrack synth'), matches their frames by frame index, and prints per metric the\n"
      "mean, median, maximum and standard deviation over the frames, the number of frames,\n"
      "and whether the results file is incomplete (a killed run: its completed frames are\n"
      "evaluated). The metrics, per frame, over the 15 joints (pelvis, thorax, head, shoulders,\n"
      "elbows, wrists, hips, knees, ankles) of the mean pose:\n"
      "  mpjpe_mm                mean 3D joint distance to the truth, world frame (mm)\n"
      "                          (MPJPE, Ionescu et al., Human3.6M, TPAMI 2014)\n"
      "  mpjpe_root_relative_mm  the same after subtracting each skeleton's own pelvis (mm):\n"
      "                          ignores an error in global position\n"
      "  error_2d_px             mean distance of the projected joints to the true\n"
      "                          projections (px), over the joints both project\n"
      "  pck3d                   fraction (0..1) of joints within --pck-mm of the truth (3D,\n"
      "                          world frame)\n"
      "  pck2d                   fraction (0..1) of projected joints within --pck-px\n"
      "  rr_along_ray_mm         the root-relative error's part along each true joint's line\n"
      "                          of sight (mm): what moves a joint without moving its pixel,\n"
      "                          the depth a single view shows least\n"
      "  rr_across_ray_mm        its part across the lines of sight (mm): what the image sees\n"
      "  root_depth_mm           the root's error along its line of sight (mm, + = farther\n"
      "                          than the truth): the slide in depth the root-relative errors\n"
      "                          leave out; summarised as root_depth_abs_mm, of |error|\n"
      "and per joint the root-relative and 2D errors (mean, max), which show the limb a run\n"
      "lost (a lost arm: its elbow and wrist far above the other joints).\n"
      "Writes the per-frame errors as CSV (default: RESULTS_errors.csv beside RESULTS.h5) with\n"
      "the columns frame_index,mpjpe_mm,mpjpe_root_relative_mm,error_2d_px,pck3d,pck2d,\n"
      "rr_along_ray_mm,rr_across_ray_mm,root_depth_mm (one row per frame; 'nan' where a metric is\n"
      "undefined, e.g. no joint in view).\n"
      "Errors: frame counts that differ (unless the results are incomplete), frames absent\n"
      "from the ground truth, or another body-model DOF layout end with a one-line message.\n"
      "Example: conetrack evaluate out/run/results.h5 out/walk/groundtruth.h5 --plot errors.png");
  cmd->add_option("RESULTS", args->job.results, "Results file of 'conetrack track' (.h5)")->required();
  cmd->add_option("GT", args->job.ground_truth, "Ground-truth file of 'conetrack synth' (.h5)")
      ->required();
  cmd->add_flag("--json", args->json,
                "Print only the summary as JSON on stdout: {num_frames, num_ground_truth_frames,\n"
                "results_complete, options, metrics: {METRIC: {count, mean, median, std, max}},\n"
                "per_joint: {JOINT: {root_relative_mm: {..}, error_2d_px: {..}}}, failure}");
  cmd->add_option("--csv", args->job.csv,
                  "Per-frame errors CSV to write (default: RESULTS_errors.csv beside RESULTS)");
  cmd->add_option("--plot", args->job.plot,
                  "Also plot the errors against the frame index to this PNG (3D MPJPE absolute\n"
                  "and root-relative, 2D error) with scripts/plot_errors.py and /usr/bin/python3\n"
                  "(matplotlib)");
  flags->Add(cmd, FieldsOf(args->job.metrics), "--pck-mm", "pck_threshold_mm");
  flags->Add(cmd, FieldsOf(args->job.metrics), "--pck-px", "pck_threshold_px");
  cmd->callback([args, flags] {
    flags->Apply(FieldsOf(args->job.metrics));
    Report(experiment::RunEvaluationJob(args->job), *args);
  });
}

}  // namespace conetrack::tools
