#include "conetrack/body/limb_chains.h"

#include <algorithm>

#include "conetrack/core/error.h"

namespace conetrack::body {
namespace {

// The root's child whose subtree holds part p (-1 for the root itself).
int BranchOf(const BodyModel& model, int p) {
  if (model.part(p).parent < 0) return -1;
  while (model.part(model.part(p).parent).parent >= 0) p = model.part(p).parent;
  return p;
}

// The limb a branch ends in, from the named joints on its parts.
const char* LimbOfBranch(const BodyModel& model, int branch, int* end_joint) {
  constexpr std::pair<const char*, const char*> kEnds[] = {{"left_wrist", "left_arm"},
                                                           {"right_wrist", "right_arm"},
                                                           {"left_ankle", "left_leg"},
                                                           {"right_ankle", "right_leg"}};
  for (const NamedJoint& joint : model.joints()) {
    if (BranchOf(model, joint.part) != branch) continue;
    for (const auto& [end, limb] : kEnds)
      if (joint.name == end) {
        *end_joint = JointIndex(end);
        return limb;
      }
  }
  return nullptr;
}

}  // namespace

std::vector<LimbChain> LimbChains(const BodyModel& model) {
  if (model.NumParts() > 64)
    throw InputError(fmt::format("limb chains: the body model has {} parts (at most 64)",
                                 model.NumParts()));
  std::vector<LimbChain> chains{{"torso", 0, {}, JointIndex("head")}};
  std::vector<int> chain_of_branch(model.NumParts(), 0);
  for (int p = 0; p < model.NumParts(); ++p) {
    const int branch = BranchOf(model, p);
    if (branch == p) {
      int end = -1;
      if (const char* limb = LimbOfBranch(model, branch, &end)) {
        chain_of_branch[p] = static_cast<int>(chains.size());
        chains.push_back({limb, 0, {}, end});
      }
    }
    const int chain = branch < 0 ? 0 : chain_of_branch[branch];
    chains[chain].parts |= uint64_t{1} << p;
    for (const int d : model.part(p).dofs) chains[chain].dofs.push_back(d);
  }
  for (LimbChain& chain : chains) std::sort(chain.dofs.begin(), chain.dofs.end());
  return chains;
}

}  // namespace conetrack::body
