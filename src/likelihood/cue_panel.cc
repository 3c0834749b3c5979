#include "conetrack/likelihood/cue_panel.h"

#include "conetrack/body/body_pose.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"

namespace conetrack::likelihood {
namespace {

std::shared_ptr<const LikelihoodModel> Checked(std::shared_ptr<const LikelihoodModel> model,
                                               const std::string& name) {
  for (const char* cue : {"edge", "ridge", "flow"})
    if (model->Scales(cue).empty())
      throw InputError(name, 0, std::string("the 3D cues need a model with ") + cue + " histograms");
  return model;
}

}  // namespace

CuePanel::CuePanel(std::shared_ptr<const LikelihoodModel> model, const std::string& model_name)
    : model_(Checked(std::move(model), model_name)),
      placeholder_(EdgeCueOptions()),
      edge_(EdgeCueOptions(), model_),
      ridge_(RidgeCueOptions(), model_),
      flow_(FlowCueOptions(), model_) {
  features_.sigmas = model_->Scales("edge");
  features_.second_order = false;
  features_.ridge_sigmas = model_->Scales("ridge");
  features_.pyramid_levels = flow_.NumLevels();
}

const std::vector<std::string>& CuePanel::Names() {
  static const std::vector<std::string> names = {
      "placeholder_edge", "edge", "ridge", "flow", "edge+ridge", "edge+ridge+flow"};
  return names;
}

std::vector<double> CuePanel::Scores(const CueContext& context) const {
  std::vector<double> s{placeholder_.LogRatio(context), edge_.LogRatio(context),
                        ridge_.LogRatio(context), flow_.LogRatio(context)};
  s.push_back(s[1] + s[2]);
  s.push_back(s[1] + s[2] + s[3]);
  return s;
}

camera::ProjectedBody ProjectPose(const camera::Camera& camera,
                                  const std::shared_ptr<const body::BodyModel>& model,
                                  const Eigen::VectorXd& pose) {
  return camera::ProjectBody(camera, *model, body::ForwardKinematics(body::BodyPose(model, pose)));
}

std::vector<double> ScorePose(const CuePanel& panel, const image::FrameFeatures& frame,
                              const camera::Camera& camera,
                              const std::shared_ptr<const body::BodyModel>& model,
                              const Eigen::VectorXd& pose, const Eigen::VectorXd& previous) {
  const camera::ProjectedBody now = ProjectPose(camera, model, pose);
  const camera::ProjectedBody before = ProjectPose(camera, model, previous);
  return panel.Scores(CueContext{camera, now, &before, frame});
}

}  // namespace conetrack::likelihood
