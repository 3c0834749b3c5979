// The 3D cues side by side, each with its default options, for comparing
// them on one frame (`conetrack evaluate-likelihood --sequences`,
// `conetrack search-errors`): the placeholder edge cue, the learned edge,
// ridge and flow cues of one model, and the learned sums at unit weights.
#pragma once

#include <Eigen/Core>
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

namespace conetrack::likelihood {

class CuePanel {
 public:
  // InputError naming `model_name` (its file) when the model lacks edge,
  // ridge or flow histograms.
  CuePanel(std::shared_ptr<const LikelihoodModel> model, const std::string& model_name);
  // "placeholder_edge", "edge", "ridge", "flow", "edge+ridge", "edge+ridge+flow".
  static const std::vector<std::string>& Names();
  // The log ratios of Names(), in order: the placeholder (on the learned
  // model's edge scales, which are the tracker's default feature_sigmas too),
  // the learned edge, ridge and flow, and the learned sums at unit weights.
  std::vector<double> Scores(const CueContext& context) const;
  // What the cues read of a frame: the model's edge and ridge scales, no
  // second order, the flow's pyramid levels.
  const image::FeatureOptions& features() const { return features_; }

 private:
  std::shared_ptr<const LikelihoodModel> model_;
  EdgeCue placeholder_;
  EdgeCue edge_;
  RidgeCue ridge_;
  FlowCue flow_;
  image::FeatureOptions features_;
};

// The body of `model` at `pose` (its DOF values), projected by `camera`.
camera::ProjectedBody ProjectPose(const camera::Camera& camera,
                                  const std::shared_ptr<const body::BodyModel>& model,
                                  const Eigen::VectorXd& pose);

// The panel's scores of `pose` at frame t with `previous` (its pose at t - 1)
// for the flow, both of `model` seen by `camera`.
std::vector<double> ScorePose(const CuePanel& panel, const image::FrameFeatures& frame,
                              const camera::Camera& camera,
                              const std::shared_ptr<const body::BodyModel>& model,
                              const Eigen::VectorXd& pose, const Eigen::VectorXd& previous);

}  // namespace conetrack::likelihood
