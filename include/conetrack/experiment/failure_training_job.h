// The failure detector trained and evaluated on tracking runs
// (`conetrack train-failure`, `evaluate-failure`; reinit/failure_training.h).
// A run is a results file tracked with the detector on (track --reinit
// detect or auto: its /reinit group holds every frame's chain features,
// io/results.h) and the ground truth of its sequence. A sample is one watched
// chain on one frame, labelled lost when the chain's end joint (wrist or
// ankle) is more than lost_mm from the truth after root alignment
// (eval/metrics.h joint_root_relative_mm): root-relative, so that a depth
// offset of the whole body, which re-initialising a limb cannot mend, does
// not label every chain lost.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/eval/metrics.h"
#include "conetrack/io/results.h"
#include "conetrack/reinit/failure_training.h"
#include "conetrack/reinit/reinitializer.h"

namespace conetrack::experiment {

struct FailureRun {
  std::filesystem::path results, ground_truth;
};

struct FailureSamples {
  Eigen::MatrixXd features;                  // n x F (reinit::kChainFeatureNames)
  std::vector<char> lost;                    // the label
  std::vector<double> recorded_probability;  // the run's own detector's P(lost)
  std::vector<char> recorded_lost;           // and its k-of-n verdict
  std::vector<std::string> chain;            // the sample's chain name
  std::vector<int> run;                      // index into the runs
  std::vector<int64_t> frame_index;
  std::vector<double> error_mm;  // the end joint's root-relative 3D error
  std::vector<double> error_px;  // and its 2D error (NaN: not projected)
  int NumSamples() const { return static_cast<int>(lost.size()); }
};

// InputError naming the file for a run without /reinit, with other
// features than this build's, or whose frames the truth lacks. lost_px > 0:
// labelled by the end joint's 2D error instead (more than lost_px; what the
// image can show), a frame where it does not project left out.
FailureSamples CollectFailureSamples(const std::vector<FailureRun>& runs, double lost_mm,
                                     double lost_px = 0.0);

struct FailureTrainingJob {
  std::vector<FailureRun> runs;
  std::filesystem::path out;  // the model .h5
  double lost_mm = 100.0;
  reinit::LogisticFitOptions fit;
  void VisitFields(OptionVisitor& v);  // lost_mm and the fit's
  void Check() const;
};

// Fits the model, writes it, and returns its summary: {"model": path,
// "samples", "lost", "bias", "weights": {feature: w}, "training_auc", ...}.
nlohmann::json RunFailureTraining(const FailureTrainingJob& job);

struct FailureEvaluationJob {
  std::vector<FailureRun> runs;
  std::string model = "default";      // "default" (the shipped), or an .h5 path
  double lost_mm = 0.0;               // 0: the model's own
  double lost_px = 0.0;               // > 0: label by the 2D error instead
  double threshold = 0.5;             // the operating point: P(lost) above it
  std::filesystem::path roc_plot;     // optional PNG of the ROC curve
  std::filesystem::path samples_csv;  // optional: one row per sample, for one's own analysis
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

// ROC AUC of the model's P(lost) on the runs (overall and per chain), and
// of the true 2D error of the end joint as the score (the ceiling of a
// detector that sees the image only),
// precision, recall and false-positive rate at the threshold, the same of
// the runs' recorded k-of-n verdicts, and the ROC curve's points.
nlohmann::json RunFailureEvaluation(const FailureEvaluationJob& job);

// The failure detector's and re-initialiser's record in a results file
// against the truth (evaluation of the same files), null when the file has
// no /reinit: per watched chain the frames judged lost, the searches and
// those that replaced particles, their evaluations; and its losses: the runs
// of frames whose end joint is more than lost_mm off (root-relative), each
// detected on its first frame judged lost (else missed), recovered when the
// run ends before the sequence (else unrecovered); frames_to_recovery
// {count, median, max}: from the detection to the first frame within
// lost_mm; false_alarm_frames: frames judged lost within lost_mm.
nlohmann::json ReinitSummary(const io::Results& results, const eval::Evaluation& evaluation,
                             double lost_mm = 100.0);

// The detector's bias and weights from its `model` (unless "none"):
// InputError when the file is missing or its features are not this build's.
void LoadFailureModel(reinit::FailureDetectorOptions* options);

}  // namespace conetrack::experiment
