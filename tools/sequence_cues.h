// The 3D cues of `evaluate-likelihood --sequences` and `search-errors`, each
// with its default options, scoring a projected body on a frame of a
// synthetic sequence, and the loop over the frames of its video.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/camera/camera.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/likelihood/cue.h"
#include "conetrack/likelihood/edge_cue.h"
#include "conetrack/likelihood/flow_cue.h"
#include "conetrack/likelihood/histogram_model.h"
#include "conetrack/likelihood/ridge_cue.h"

namespace conetrack::tools {

class SequenceCues {
 public:
  // InputError naming model_path when the model lacks edge, ridge or flow
  // histograms.
  SequenceCues(std::shared_ptr<const likelihood::LikelihoodModel> model,
               const std::filesystem::path& model_path);
  // "placeholder_edge", "edge", "ridge", "flow", "edge+ridge", "edge+ridge+flow".
  static const std::vector<std::string>& Names();
  // The log ratios of Names(), in order: the placeholder (on the learned
  // model's edge scales, which are the tracker's default feature_sigmas too),
  // the learned edge, ridge and flow, and the learned sums at unit weights.
  std::vector<double> Scores(const likelihood::CueContext& context) const;
  // What the cues read of a frame.
  const image::FeatureOptions& features() const { return features_; }

 private:
  std::shared_ptr<const likelihood::LikelihoodModel> model_;
  likelihood::EdgeCue placeholder_;
  likelihood::EdgeCue edge_;
  likelihood::RidgeCue ridge_;
  likelihood::FlowCue flow_;
  image::FeatureOptions features_;
};

// The body of `model` at `pose` (D values), projected by `camera`.
camera::ProjectedBody ProjectPose(const camera::Camera& camera,
                                  const std::shared_ptr<const body::BodyModel>& model,
                                  const Eigen::VectorXd& pose);

// Reads video frame by frame (grey) and calls visit(row, frame) with the
// frame's features (options) and, from the second frame on, the previous
// frame's pyramid in frame.previous_levels.
void ForEachSequenceFrame(const std::filesystem::path& video, const image::FeatureOptions& options,
                          const std::function<void(int row, image::FrameFeatures& frame)>& visit);

}  // namespace conetrack::tools
