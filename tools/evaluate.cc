// conetrack evaluate: compares a tracking run (results HDF5) with the ground
// truth of its sequence (eval/metrics.h) and reports the errors.
#include <spdlog/spdlog.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "command.h"
#include "conetrack/body/body_model.h"
#include "conetrack/core/error.h"
#include "conetrack/eval/metrics.h"
#include "conetrack/eval/summary_table.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/results.h"
#include "output_files.h"

#ifndef CONETRACK_SCRIPTS_DIR
#define CONETRACK_SCRIPTS_DIR "scripts"
#endif

namespace conetrack::tools {
namespace {

namespace fs = std::filesystem;

struct EvaluateArgs {
  fs::path results;
  fs::path ground_truth;
  bool json = false;
  fs::path csv;   // empty: <results dir>/<results stem>_errors.csv
  fs::path plot;  // empty: no plot
  double pck_mm = eval::MetricsOptions().pck_threshold_mm;
  double pck_px = eval::MetricsOptions().pck_threshold_px;
};

// `path` in single quotes for the shell (built piecewise: GCC 12 warns
// falsely with -Wrestrict on "'" + std::string).
std::string ShellQuoted(const fs::path& path) {
  std::string quoted(1, '\'');
  for (char c : path.string()) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  quoted += '\'';
  return quoted;
}

// Plots the errors CSV; InputError with the script's reason when it fails
// or writes no PNG.
void Plot(const fs::path& csv, const fs::path& png) {
  RunPlotScript("plot_errors.py", {csv, png}, png);
  if (!fs::exists(png)) throw InputError(png.string(), 0, "plot_errors.py wrote no plot");
}

void PrintTable(const eval::Evaluation& e, const EvaluateArgs& args) {
  std::printf("evaluated %d frames of %s against %s (%d ground-truth frames)\n", e.NumFrames(),
              args.results.c_str(), args.ground_truth.c_str(), e.num_ground_truth_frames);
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

int RunEvaluate(const EvaluateArgs& args) {
  if (!(args.pck_mm > 0))
    throw InputError(fmt::format("--pck-mm must be > 0 (got {})", args.pck_mm));
  if (!(args.pck_px > 0))
    throw InputError(fmt::format("--pck-px must be > 0 (got {})", args.pck_px));
  eval::MetricsOptions options;
  options.pck_threshold_mm = args.pck_mm;
  options.pck_threshold_px = args.pck_px;
  options.Check();

  // Read and check every input before anything is written.
  const eval::Evaluation evaluation = EvaluateFiles(args.results, args.ground_truth, options);

  const fs::path csv = args.csv.empty() ? Beside(args.results, "_errors.csv") : args.csv;
  OutputFiles csv_output(DirectoryOf(csv));
  csv_output.Add(csv.filename().string());
  eval::WriteFramesCsv(evaluation, csv);
  if (!args.plot.empty()) {
    OutputFiles plot_output(DirectoryOf(args.plot));
    plot_output.Add(args.plot.filename().string());
    Plot(csv, args.plot);
    plot_output.Commit();
  }
  csv_output.Commit();

  if (args.json) {
    std::printf("%s\n", eval::ToJson(evaluation).dump(2).c_str());
  } else {
    PrintTable(evaluation, args);
  }
  spdlog::info("per-frame errors: {}", csv.string());
  if (!args.plot.empty()) spdlog::info("plot: {}", args.plot.string());
  if (!evaluation.results_complete)
    spdlog::warn("{} is incomplete: {} of {} ground-truth frames evaluated", args.results.string(),
                 evaluation.NumFrames(), evaluation.num_ground_truth_frames);
  return 0;
}

// The joints of a results or ground-truth file, as eval reads them.
eval::JointTrack TrackOf(const io::Results& results) {
  return {.dof_names = results.dof_names,
          .frame_indices = results.frame_indices,
          .joints3d = results.joints3d,
          .joints2d = results.joints2d,
          .complete = results.complete(),
          .camera_center_in_world = results.camera.center_in_world()};
}
eval::JointTrack TrackOf(const io::GroundTruth& gt) {
  return {.dof_names = gt.dof_names,
          .frame_indices = gt.frame_indices,
          .joints3d = gt.joints3d,
          .joints2d = gt.joints2d,
          .complete = gt.complete(),
          .camera_center_in_world = gt.camera.center_in_world()};
}

}  // namespace

eval::Evaluation EvaluateFiles(const fs::path& results, const fs::path& ground_truth,
                               const eval::MetricsOptions& options) {
  const io::Results r = io::ReadResults(results);
  const io::GroundTruth gt = io::ReadGroundTruth(ground_truth);
  return eval::Evaluate(TrackOf(r), TrackOf(gt), options, results.string(), ground_truth.string());
}

void PlotErrors(const fs::path& csv, const fs::path& png) { Plot(csv, png); }

std::string RunPlotScript(const std::string& script_name, const std::vector<fs::path>& args,
                          const fs::path& output) {
  const char* scripts_env = std::getenv("CONETRACK_SCRIPTS");
  const fs::path script =
      fs::path(scripts_env && *scripts_env ? scripts_env : CONETRACK_SCRIPTS_DIR) / script_name;
  if (!fs::exists(script)) throw InputError(script.string(), 0, "the plotting script is missing");
  const char* env = std::getenv("CONETRACK_PYTHON");
  const std::string python = env && *env ? env : "/usr/bin/python3";
  std::string command = python + " " + ShellQuoted(script);
  for (const fs::path& arg : args) command += " " + ShellQuoted(arg);
  command += " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw InputError(output.string(), 0, "cannot run " + python);
  std::string text;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) text.append(buffer.data(), n);
  const int status = pclose(pipe);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (status == 0) return text;
  const size_t last_line = text.rfind('\n');
  std::string reason = last_line == std::string::npos ? text : text.substr(last_line + 1);
  if (reason.empty()) reason = fmt::format("exit status {}", status);
  throw InputError(output.string(), 0,
                   fmt::format("plotting with {} {} failed: {}", python, script.string(), reason));
}

void AddEvaluateCommand(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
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
      "and per joint the root-relative and 2D errors (mean, max), which show the limb a run\n"
      "lost (a lost arm: its elbow and wrist far above the other joints).\n"
      "Writes the per-frame errors as CSV (default: RESULTS_errors.csv beside RESULTS.h5) with\n"
      "the columns frame_index,mpjpe_mm,mpjpe_root_relative_mm,error_2d_px,pck3d,pck2d,\n"
      "rr_along_ray_mm,rr_across_ray_mm (one row per frame; 'nan' where a metric is\n"
      "undefined, e.g. no joint in view).\n"
      "Errors: frame counts that differ (unless the results are incomplete), frames absent\n"
      "from the ground truth, or another body-model DOF layout end with a one-line message.\n"
      "Example: conetrack evaluate out/run/results.h5 out/walk/groundtruth.h5 --plot errors.png");
  cmd->add_option("RESULTS", args->results, "Results file of 'conetrack track' (.h5)")->required();
  cmd->add_option("GT", args->ground_truth, "Ground-truth file of 'conetrack synth' (.h5)")
      ->required();
  cmd->add_flag("--json", args->json,
                "Print only the summary as JSON on stdout: {num_frames, num_ground_truth_frames,\n"
                "results_complete, options, metrics: {METRIC: {count, mean, median, std, max}},\n"
                "per_joint: {JOINT: {root_relative_mm: {..}, error_2d_px: {..}}}, failure}");
  cmd->add_option("--csv", args->csv,
                  "Per-frame errors CSV to write (default: RESULTS_errors.csv beside RESULTS)");
  cmd->add_option("--plot", args->plot,
                  "Also plot the errors against the frame index to this PNG (3D MPJPE absolute\n"
                  "and root-relative, 2D error) with scripts/plot_errors.py and /usr/bin/python3\n"
                  "(matplotlib)");
  cmd->add_option("--pck-mm", args->pck_mm, "PCK3D threshold (mm)")->capture_default_str();
  cmd->add_option("--pck-px", args->pck_px, "PCK2D threshold (px)")->capture_default_str();
  cmd->callback([args] { RunEvaluate(*args); });
}

}  // namespace conetrack::tools
