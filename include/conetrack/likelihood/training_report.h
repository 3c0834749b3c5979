// The per-image and per-frame steps of likelihood training, and the record
// of a training run that the samples and the
// library's options determine (`conetrack train-likelihood` adds the files,
// the command line and the date and stores it as the model's manifest,
// io/likelihood_model_io.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/likelihood/training.h"

namespace conetrack::likelihood {

// The options of a training run (`conetrack train-likelihood`): the edge and
// ridge scales, the flow's pyramid and frame sampling, the seed, and the
// options of each step, whose fields a run sets listed in one table.
struct TrainingRunOptions {
  std::vector<double> edge_sigmas{1, 2, 4};   // px, each in (0, 256], distinct
  std::vector<double> ridge_sigmas{2, 4, 8};  // px, likewise
  int flow_levels = 2;                        // pyramid levels of the flow, [1, 6]
  int flow_frame_step = 1;                    // flow from every n-th frame, >= 1
  // Of these the table lists off_per_on, the flow's static_per_on,
  // static_shift_px and background_per_on, and flow_on_outliers; the
  // switches limbs.torso_and_head and samples.refine_width are not in it.
  LimbOptions limbs;
  SampleOptions samples;
  FlowSampleOptions flow;
  LearnOptions learn;
  uint64_t seed = 1;  // of every image's and frame's stream

  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h)
  // InputError naming the field out of range, an empty or repeated scale,
  // or what the steps' own Check() find.
  void Check() const;
};

// The edge and ridge samples of one labelled image (number `image_number`,
// for the stream Rng(seed, {1, image_number})): CollectImageSamples over the
// limbs LspLimbs finds for `joints` on `model`. `frame` must hold the edge
// and ridge scales.
TrainingSamples CollectLabelledImageSamples(const image::FrameFeatures& frame,
                                            const JointPositions2d& joints,
                                            const body::BodyModel& model,
                                            const LimbOptions& limb_options,
                                            const SampleOptions& sample_options, uint64_t seed,
                                            int image_number);

// The flow samples of frame `row` >= 1 of synthetic sequence `sequence`
// (stream Rng(seed, {2, sequence, row})): CollectFlowSamples with the true
// poses at t and t - 1 (default FlowCueOptions), then
// round(static_per_on x the frame's on samples) CollectStaticDifferences
// between a random pair of consecutive `static_pyramids` (>= 2 pyramids of a
// static-camera video), carried up to static_shift_px. `frame` holds levels
// and previous_levels.
void CollectSequenceFlowSamples(const camera::Camera& camera,
                                const std::shared_ptr<const body::BodyModel>& model,
                                const Eigen::VectorXd& pose, const Eigen::VectorXd& previous,
                                const image::FrameFeatures& frame,
                                const std::vector<std::vector<cv::Mat>>& static_pyramids,
                                const FlowSampleOptions& options, uint64_t seed, int sequence,
                                int row, TrainingSamples* samples);

// A JSON object with
//   samples: {edge, ridge, flow: [{scale, num_on, num_off}]} per scale (the
//     flow per level, its counts those LearnModel learns from: FlowOnSamples
//     with learn.flow_on_outliers, FlowOffSamples);
//   flow_off_sources: [{level, wrong_motion, static_video,
//     sequence_background}], the off samples per source;
//   signed_edge: {statistics: [{scale, count, fraction_positive, mean,
//     skewness}] of the outward-signed on-edge responses per edge scale
//     (ComputeSignedStatistics), sign_convention, decision ("absolute"),
//     reason (the statistics in words)};
//   options: {limb_sampling: {spacing_px, min_samples, max_samples},
//     edge_bins, ridge_bins, flow_bins: {min, max, linear_scale, num_bins},
//     smoothing: {pseudo_count, kernel_bins}}.
// `samples` holds edge_on_signed for every edge sigma.
std::string TrainingReportJson(const TrainingSamples& samples,
                               const std::vector<double>& edge_sigmas,
                               const std::vector<double>& ridge_sigmas,
                               const SampleOptions& sample_options,
                               const LearnOptions& learn_options);

}  // namespace conetrack::likelihood
