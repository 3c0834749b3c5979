#include "sequence_cues.h"

#include <opencv2/core.hpp>

#include "conetrack/body/body_pose.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/io/video_source.h"

namespace conetrack::tools {

namespace {

std::shared_ptr<const likelihood::LikelihoodModel> Checked(
    std::shared_ptr<const likelihood::LikelihoodModel> model, const std::filesystem::path& path) {
  for (const char* cue : {"edge", "ridge", "flow"})
    if (model->Scales(cue).empty())
      throw InputError(path.string(), 0,
                       std::string("the 3D cues need a model with ") + cue + " histograms");
  return model;
}

}  // namespace

SequenceCues::SequenceCues(std::shared_ptr<const likelihood::LikelihoodModel> model,
                           const std::filesystem::path& model_path)
    : model_(Checked(std::move(model), model_path)),
      placeholder_(likelihood::EdgeCueOptions()),
      edge_(likelihood::EdgeCueOptions(), model_),
      ridge_(likelihood::RidgeCueOptions(), model_),
      flow_(likelihood::FlowCueOptions(), model_) {
  features_.sigmas = model_->Scales("edge");
  features_.second_order = false;
  features_.ridge_sigmas = model_->Scales("ridge");
  features_.pyramid_levels = flow_.NumLevels();
}

const std::vector<std::string>& SequenceCues::Names() {
  static const std::vector<std::string> names = {
      "placeholder_edge", "edge", "ridge", "flow", "edge+ridge", "edge+ridge+flow"};
  return names;
}

std::vector<double> SequenceCues::Scores(const likelihood::CueContext& context) const {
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

void ForEachSequenceFrame(const std::filesystem::path& video, const image::FeatureOptions& options,
                          const std::function<void(int row, image::FrameFeatures& frame)>& visit) {
  io::VideoSourceOptions video_options;
  video_options.grayscale = true;
  io::VideoSource source(video, video_options);
  std::vector<cv::Mat> previous_levels;
  cv::Mat grey;
  for (int row = 0; source.Read(&grey); ++row) {
    image::FrameFeatures frame = image::ComputeFrameFeatures(grey, options);
    if (row > 0) frame.previous_levels = previous_levels;
    visit(row, frame);
    previous_levels = frame.levels;
  }
}

}  // namespace conetrack::tools
