#include "conetrack/prior/motion_trial.h"

#include <utility>

#include "conetrack/body/mirror.h"

namespace conetrack::prior {

std::vector<MotionTrial> WithMirrorImages(const body::BodyModel& model,
                                          std::vector<MotionTrial> trials) {
  const body::PoseMirror mirror(model);
  const size_t n = trials.size();
  for (size_t i = 0; i < n; ++i) {
    MotionTrial image = trials[i];
    image.name += " (mirrored)";
    for (Eigen::VectorXd& q : image.poses) q = mirror.Apply(q);
    trials.push_back(std::move(image));
  }
  return trials;
}

}  // namespace conetrack::prior
