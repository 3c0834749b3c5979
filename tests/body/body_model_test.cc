#include "conetrack/body/body_model.h"

#include <gtest/gtest.h>

#include "conetrack/core/error.h"
#include "testing/body_fixtures.h"

namespace conetrack::body {
namespace {

using conetrack::testing::TestBodySpec;

std::string CreateError(BodyModel::Spec spec) {
  try {
    BodyModel::Create(std::move(spec));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BodyModel, TestBodyHas25DofsAnd10Parts) {
  const BodyModel m = BodyModel::Create(TestBodySpec());
  EXPECT_EQ(m.NumDofs(), 25);
  EXPECT_EQ(m.NumParts(), 10);
  EXPECT_EQ(m.global_rotation_dof(), 3);
  EXPECT_EQ(m.global_translation_dofs(), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(m.DofIndex("left_knee"), m.RequireDof("left_knee"));
  EXPECT_EQ(m.DofIndex("nope"), -1);
  EXPECT_EQ(m.dof(m.RequireDof("right_elbow")).part, m.PartIndex("right_forearm"));
  ASSERT_EQ(m.joints().size(), 15u);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(m.joints()[j].name, kJointNames[j]);
}

TEST(BodyModel, StandingHeightAndScaling) {
  const BodyModel m = BodyModel::Create(TestBodySpec());
  // Head top at 520 + 260 above the pelvis; shin bottom at 850 below, with
  // the vertical shin's disc adding no height. Head disc horizontal too.
  EXPECT_NEAR(m.StandingHeight(), 520 + 260 + 430 + 420, 1e-9);
  const BodyModel s = m.ScaledToHeight(1800);
  EXPECT_NEAR(s.StandingHeight(), 1800, 1e-9);
  const double f = 1800.0 / 1630.0;
  EXPECT_NEAR(s.part(s.PartIndex("left_shin")).length, 420 * f, 1e-9);
  EXPECT_NEAR(s.part(s.PartIndex("left_shin")).radius_proximal, 55 * f, 1e-9);
  EXPECT_NEAR(s.joints()[1].in_part.z(), 520 * f, 1e-9);
  EXPECT_THROW(m.Scaled(-1), InputError);
}

TEST(BodyModel, RejectsBadSizesWithThePartName) {
  auto spec = TestBodySpec();
  spec.parts[9].radius_distal = -3;
  EXPECT_EQ(CreateError(spec), "part 'left_shin': radius_distal must be > 0 mm (got -3)");
  spec = TestBodySpec();
  spec.parts[2].length = 0;
  EXPECT_EQ(CreateError(spec), "part 'right_upper_arm': length must be > 0 mm (got 0)");
}

TEST(BodyModel, RejectsBrokenStructure) {
  auto spec = TestBodySpec();
  spec.parts[3].name = spec.parts[2].name;
  EXPECT_NE(CreateError(spec).find("used twice"), std::string::npos);
  spec = TestBodySpec();
  spec.dofs[10].min = 2;
  spec.dofs[10].max = 1;
  EXPECT_NE(CreateError(spec).find("min <= max"), std::string::npos);
  spec = TestBodySpec();
  spec.joints.pop_back();
  EXPECT_EQ(CreateError(spec), "joint 'head' is missing");
  spec = TestBodySpec();
  spec.parts[1].parent = 5;
  EXPECT_NE(CreateError(spec).find("parent must be listed before"), std::string::npos);
}

TEST(BodyModel, RequireNamesTheValidChoices) {
  const BodyModel m = BodyModel::Create(TestBodySpec());
  try {
    m.RequireDof("left_kne");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown DOF 'left_kne' (the model has: global_tx"),
              std::string::npos);
  }
  EXPECT_THROW(m.RequirePart("tail"), InputError);
}

TEST(BodyModel, WithoutOptionalPartsDropsThemAndTheirDofs) {
  auto spec = TestBodySpec();
  Part hand;
  hand.name = "right_hand";
  hand.parent = 3;
  hand.offset = {0, 0, -260};
  hand.length = 170;
  hand.radius_proximal = 30;
  hand.radius_distal = 25;
  hand.optional = true;
  Dof wrist;
  wrist.name = "right_wrist_flexion";
  wrist.min = -1;
  wrist.max = 1;
  hand.dofs = {static_cast<int>(spec.dofs.size())};
  spec.dofs.push_back(wrist);
  spec.parts.push_back(hand);
  const BodyModel full = BodyModel::Create(spec);
  EXPECT_EQ(full.NumParts(), 11);
  EXPECT_EQ(full.NumDofs(), 26);
  const BodyModel core = full.WithoutOptionalParts();
  EXPECT_EQ(core.NumParts(), 10);
  EXPECT_EQ(core.NumDofs(), 25);
  EXPECT_EQ(core.DofIndex("right_wrist_flexion"), -1);
  EXPECT_EQ(core.part(core.PartIndex("right_forearm")).parent, core.PartIndex("right_upper_arm"));
}

}  // namespace
}  // namespace conetrack::body
