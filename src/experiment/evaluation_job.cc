#include "conetrack/experiment/evaluation_job.h"

#include "conetrack/core/error.h"
#include "conetrack/experiment/failure_training_job.h"
#include "conetrack/experiment/output_files.h"
#include "conetrack/experiment/resources.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/results.h"

namespace conetrack::experiment {
namespace {

namespace fs = std::filesystem;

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

eval::Evaluation EvaluateRead(const io::Results& results, const io::GroundTruth& ground_truth,
                              const eval::MetricsOptions& options, const fs::path& results_path,
                              const fs::path& ground_truth_path) {
  return eval::Evaluate(TrackOf(results), TrackOf(ground_truth), options, results_path.string(),
                        ground_truth_path.string());
}

eval::Evaluation EvaluateFiles(const fs::path& results, const fs::path& ground_truth,
                               const eval::MetricsOptions& options) {
  return EvaluateRead(io::ReadResults(results), io::ReadGroundTruth(ground_truth), options, results,
                      ground_truth);
}

void PlotErrors(const fs::path& csv, const fs::path& png) {
  RunPlotScript("plot_errors.py", {csv, png}, png);
  if (!fs::exists(png)) throw InputError(png.string(), 0, "plot_errors.py wrote no plot");
}

EvaluationOutput RunEvaluationJob(const EvaluationJob& job) {
  job.metrics.Check();
  const io::Results results = io::ReadResults(job.results);
  EvaluationOutput out{EvaluateRead(results, io::ReadGroundTruth(job.ground_truth), job.metrics,
                                    job.results, job.ground_truth),
                       job.csv, nullptr};
  out.reinit = ReinitSummary(results, out.evaluation);
  if (out.csv.empty()) out.csv = Beside(job.results, "_errors.csv");
  OutputFiles csv_output(DirectoryOf(out.csv));
  csv_output.Add(out.csv.filename().string());
  eval::WriteFramesCsv(out.evaluation, out.csv);
  if (!job.plot.empty()) {
    OutputFiles plot_output(DirectoryOf(job.plot));
    plot_output.Add(job.plot.filename().string());
    PlotErrors(out.csv, job.plot);
    plot_output.Commit();
  }
  csv_output.Commit();
  return out;
}

}  // namespace conetrack::experiment
