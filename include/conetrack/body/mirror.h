// PoseMirror: the left-right mirror image of a pose.
//
// Reflecting the world through the body's sagittal plane (x -> -x, M =
// diag(-1, 1, 1)) maps a body in pose q onto the same body in another pose,
// mirror(q), when the model is left-right symmetric: each "left_" part is the
// reflection of its "right_" part (offset and direction reflected, the same
// sizes) and the DOFs of the two act about reflected axes. A rotation
// R(a, t) becomes M R(a, t) M = R(-M a, t) (an axis is a pseudo-vector) and a
// translation along a becomes one along M a, so each DOF maps to the DOF in
// the same place on the mirror part, with the same value or its negative.
// For models/body/sidenbladh.yaml: left and right swap with equal values;
// global_tx, global_ry, global_rz, neck_lateral and neck_twist change sign.
//
// Used to train motion priors on mirrored motion capture as well, so that a
// prior does not learn its subjects' asymmetries (a right arm held closer to
// the body than the left) as those of people.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "conetrack/body/body_model.h"

namespace conetrack::body {

class PoseMirror {
 public:
  // Throws InputError naming the part or DOF that breaks the symmetry.
  explicit PoseMirror(const BodyModel& model);

  // mirror(q): q has the model's DOF count. Applying it twice gives q back.
  Eigen::VectorXd Apply(const Eigen::VectorXd& q) const;

  // DOF i of the mirrored pose is sign(i) * q[source(i)].
  int source(int dof) const { return source_[dof]; }
  double sign(int dof) const { return sign_[dof]; }

 private:
  std::vector<int> source_;
  std::vector<double> sign_;
};

}  // namespace conetrack::body
