// How well cues tell a true placement of the body from perturbed ones
// (`conetrack evaluate-likelihood`): per limb of a labelled image, or per
// frame of a synthetic sequence, the score of the truth against the scores
// of perturbations, per cue, and the ROC AUC of each cue over all such
// (true, perturbed) pairs (PairedAuc, training.h):
//   AUC = P(true > perturbed) + 0.5 P(tie); 0.5 is chance, 1 perfect.
// And how a tracking run's estimate scores against the truth
// (`conetrack search-errors`): per frame, the truth's score minus the
// estimate's, summarised per cue.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/camera/camera.h"
#include "conetrack/core/options.h"
#include "conetrack/core/random.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/likelihood/cue_panel.h"
#include "conetrack/likelihood/histogram_model.h"
#include "conetrack/likelihood/training.h"

namespace conetrack::likelihood {

// One limb (or frame): the true scores and those of the perturbations, per cue.
struct CueTrial {
  std::vector<double> truth;
  std::vector<std::vector<double>> perturbed;
};

// One AUC per cue of `num_cues` over every trial of every group.
std::vector<PairedAuc> CueAucs(const std::vector<std::vector<CueTrial>>& trials, size_t num_cues);

// The 2D cues of LimbTrials, in score order: "placeholder_edge" (the
// parametric edge model, PlaceholderEdgeScore), "edge", "ridge" (ScoreLimb)
// and "edge+ridge".
const std::vector<std::string>& LimbCueNames();

struct DiscriminationOptions {
  int perturbations = 4;   // per limb or frame, >= 1
  PerturbOptions perturb;  // the ranges of shift and rotation
  uint64_t seed = 1;
  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  // InputError naming the field (and PerturbOptions::Check).
  void Check() const;
};

// The trials of the limbs of one labelled image (number `image_number`, for
// the streams Rng(seed, {4, image_number, limb})): each limb's true
// placement and options.perturbations PerturbLimb placements, scored by the
// LimbCueNames() cues with the default LimbSampling. `model` must hold the
// edge and ridge histograms of `frame`'s scales.
std::vector<CueTrial> LimbTrials(const image::FrameFeatures& frame,
                                 const std::vector<NamedLimb>& limbs, const LikelihoodModel& model,
                                 const DiscriminationOptions& options, int image_number);

// A perturbed pose of `model`: one limb chain (a random one of the right and
// left arm and leg: upper part and lower part) with each revolute DOF moved by
// +-U(min_angle, max_angle), and the body shifted across the line of sight of
// the pelvis so that it projects U(min_shift, max_shift) px away in a uniform
// image direction; then clamped to the limits.
Eigen::VectorXd PerturbPose(const camera::Camera& camera,
                            const std::shared_ptr<const body::BodyModel>& model,
                            const Eigen::VectorXd& pose, const PerturbOptions& options, Rng& rng);

// The trial of frame `row` >= 1 of sequence `sequence` (streams
// Rng(seed, {5, sequence, row})): the true pose and options.perturbations
// PerturbPose poses, scored by the panel, all with the true pose at t - 1
// for the flow.
CueTrial PoseTrial(const CuePanel& panel, const image::FrameFeatures& frame,
                   const camera::Camera& camera,
                   const std::shared_ptr<const body::BodyModel>& model, const Eigen::VectorXd& pose,
                   const Eigen::VectorXd& previous, const DiscriminationOptions& options,
                   int sequence, int row);

// Poses of `model` seen by `camera`: row i of `poses` (DOF values) is frame
// index frame_indices[i]. The referenced data must outlive the track.
struct ScoredTrack {
  const camera::Camera& camera;
  std::shared_ptr<const body::BodyModel> model;
  const std::vector<int64_t>& frame_indices;
  const Eigen::MatrixXd& poses;
};

// The truth's panel scores minus the estimate's, frame by frame of a video
// whose frame r is frame index r: a tracker whose estimate scores below the
// truth under its own likelihood missed a better pose (a search error).
class SearchErrorScorer {
 public:
  SearchErrorScorer(const ScoredTrack& truth, const ScoredTrack& estimate);
  // For frame index `row` >= 1 with `frame` its features (and the previous
  // pyramid): per panel cue, the truth's score minus the estimate's, each
  // scored with its own body and camera and its own pose at row - 1 for the
  // flow; nullopt unless both tracks hold row and row - 1.
  std::optional<std::vector<double>> Deltas(const CuePanel& panel,
                                            const image::FrameFeatures& frame, int64_t row) const;

 private:
  ScoredTrack truth_, estimate_;
  std::map<int64_t, int> truth_rows_, estimate_rows_;  // row of each frame index
};

// A cue's truth-minus-estimate differences over frames: in how many the truth
// scores higher (> 0), their median and mean (0 without frames).
struct DeltaSummary {
  int truth_higher = 0;
  double median = 0;
  double mean = 0;
};
DeltaSummary SummarizeDeltas(std::vector<double> deltas);

}  // namespace conetrack::likelihood
