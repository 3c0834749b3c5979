// The body's limb chains: the units a tracker loses and re-finds one at a
// time (reinit/). A chain is a subtree hanging off the root part that ends
// in a wrist or an ankle (left arm with its hand, right arm, left leg with its
// foot, right leg); the root with every other subtree (the head) is the
// torso chain, which also carries the global DOFs. The hand trackers this
// follows re-initialise fingers the same way (Oikonomidis et al., BMVC 2011;
// Qian et al., CVPR 2014).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "conetrack/body/body_model.h"

namespace conetrack::body {

struct LimbChain {
  std::string name;       // "torso", "left_arm", "right_arm", "left_leg", "right_leg"
  uint64_t parts = 0;     // bit p: part p is on the chain
  std::vector<int> dofs;  // the DOFs of those parts, ascending
  int end_joint = -1;     // index in kJointNames: the wrist, ankle, or (torso) the head
};

// The chains of `model`, torso first, then the limbs in the order of their
// subtrees. Every part is on exactly one chain. A model without a limb (no
// arms, say) has no chain for it. InputError for a model of more than 64
// parts.
std::vector<LimbChain> LimbChains(const BodyModel& model);

}  // namespace conetrack::body
