// MotionTrial: one motion-capture trial retargeted onto the cone body, the
// training (and evaluation) input of the learned motion priors
// (pca_walking.h, example_based.h). The prior module knows nothing of mocap
// files: `conetrack train-prior` reads and retargets them (mocap/retarget.h)
// and hands the poses over in this form.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "conetrack/body/body_model.h"

namespace conetrack::prior {

struct MotionTrial {
  // Where it came from, e.g. "cmu_amc/07/07_02.amc" (for manifests and errors).
  std::string name;
  // The action, e.g. "walking", "jogging", "jumping" (from the file's name).
  std::string motion_type;
  // Frame rate of `poses`, Hz (> 0).
  double fps = 0.0;
  // One DOF vector per frame (BodyPose::values() of the prior's body model:
  // mm and radians, the model's DOF order), all within the model's limits.
  std::vector<Eigen::VectorXd> poses;

  int NumFrames() const { return static_cast<int>(poses.size()); }
};

// `trials` followed by the left-right mirror image of each (body/mirror.h
// PoseMirror of `model`, the trials' poses' model), named "<name> (mirrored)":
// trained on both, a prior does not learn its subjects' asymmetries. Throws
// InputError where PoseMirror finds the model not symmetric.
std::vector<MotionTrial> WithMirrorImages(const body::BodyModel& model,
                                          std::vector<MotionTrial> trials);

}  // namespace conetrack::prior
