#include "conetrack/body/limb_chains.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "testing/body_fixtures.h"

namespace conetrack::body {
namespace {

uint64_t Bit(const BodyModel& model, const char* part) {
  return uint64_t{1} << model.RequirePart(part);
}

TEST(LimbChains, TorsoAndFourLimbsCoverEveryPartOnce) {
  const auto model = testing::TestBody();
  const std::vector<LimbChain> chains = LimbChains(*model);
  ASSERT_EQ(chains.size(), 5u);
  EXPECT_EQ(chains[0].name, "torso");
  EXPECT_EQ(chains[0].parts, Bit(*model, "torso") | Bit(*model, "head"));
  EXPECT_EQ(kJointNames[chains[0].end_joint], "head");
  uint64_t all = 0;
  int dofs = 0;
  for (const LimbChain& chain : chains) {
    EXPECT_EQ(all & chain.parts, 0u) << chain.name;  // on one chain only
    all |= chain.parts;
    dofs += static_cast<int>(chain.dofs.size());
    for (const int d : chain.dofs) EXPECT_TRUE((chain.parts >> model->dof(d).part) & 1) << chain.name;
  }
  EXPECT_EQ(all, (uint64_t{1} << model->NumParts()) - 1);
  EXPECT_EQ(dofs, model->NumDofs());
  for (const auto& [name, upper, lower, end] :
       {std::tuple{"left_arm", "left_upper_arm", "left_forearm", "left_wrist"},
        std::tuple{"right_arm", "right_upper_arm", "right_forearm", "right_wrist"},
        std::tuple{"left_leg", "left_thigh", "left_shin", "left_ankle"},
        std::tuple{"right_leg", "right_thigh", "right_shin", "right_ankle"}}) {
    const auto chain = std::find_if(chains.begin(), chains.end(),
                                    [&](const LimbChain& c) { return c.name == name; });
    ASSERT_NE(chain, chains.end()) << name;
    EXPECT_EQ(chain->parts, Bit(*model, upper) | Bit(*model, lower)) << name;
    EXPECT_EQ(kJointNames[chain->end_joint], end) << name;
  }
  // The torso chain holds the global DOFs.
  const auto& torso = chains[0].dofs;
  EXPECT_NE(std::find(torso.begin(), torso.end(), model->global_rotation_dof()), torso.end());
}

}  // namespace
}  // namespace conetrack::body
