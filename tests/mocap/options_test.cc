// The options tables (core/options.h) of the mocap module: every field has
// help, every bound is refused by Check(), and YAML round trips exactly.
#include <gtest/gtest.h>

#include <string>

#include "conetrack/core/error.h"
#include "conetrack/io/options_yaml.h"
#include "conetrack/mocap/asf_amc.h"
#include "conetrack/mocap/bvh.h"
#include "conetrack/mocap/motion_file.h"
#include "conetrack/mocap/retarget.h"
#include "conetrack/mocap/retarget_ik.h"
#include "testing/options_contract.h"

namespace conetrack::mocap {
namespace {

TEST(MocapOptionsTable, AmcOptions) { testing::ExpectOptionsContract(AmcOptions{}, "AmcOptions"); }
TEST(MocapOptionsTable, BvhReadOptions) {
  testing::ExpectOptionsContract(BvhReadOptions{}, "BvhReadOptions");
}
TEST(MocapOptionsTable, BvhWriteOptions) {
  testing::ExpectOptionsContract(BvhWriteOptions{}, "BvhWriteOptions");
  BvhWriteOptions own_unit;  // 0: the skeleton's unit
  own_unit.Check();
  own_unit.mm_per_unit = -1;
  EXPECT_THROW(own_unit.Check(), InputError);
}

TEST(MocapOptionsTable, MotionFileOptions) {
  testing::ExpectOptionsContract(MotionFileOptions{}, "MotionFileOptions");
}

TEST(MocapOptionsTable, MotionFileOptionsAsfRoundTrips) {
  MotionFileOptions o;
  SetField(FieldsOf(o), "asf", "skel/07.asf");
  MotionFileOptions read;
  io::ReadOptionsYaml(io::OptionsYaml(FieldsOf(o)), "written", &read);
  EXPECT_EQ(read.asf, "skel/07.asf");
}

TEST(MocapOptionsTable, PoseSolverOptions) {
  testing::ExpectOptionsContract(PoseSolverOptions{}, "PoseSolverOptions");
}
TEST(MocapOptionsTable, RetargetOptions) {
  testing::ExpectOptionsContract(RetargetOptions{}, "RetargetOptions");
}

TEST(MocapOptionsTable, RetargetTextFieldsRoundTripAndRefuseBadValues) {
  RetargetOptions o;
  SetField(FieldsOf(o), "fit_body", "false");
  SetField(FieldsOf(o), "solver.joint_weights", "0,1,2,3,4,5,6,7,8,9,10,11,12,13,0.5");
  RetargetOptions read;
  io::ReadOptionsYaml(io::OptionsYaml(FieldsOf(o)), "written", &read);
  EXPECT_FALSE(read.fit_body);
  EXPECT_EQ(read.solver.joint_weights[14], 0.5);
  EXPECT_EQ(read.solver.joint_weights[0], 0.0);
  EXPECT_THROW(SetField(FieldsOf(o), "fit_body", "yes"), InputError);
  EXPECT_THROW(SetField(FieldsOf(o), "solver.joint_weights", "1,2"), InputError);
  EXPECT_THROW(SetField(FieldsOf(o), "solver.joint_weights", std::string(15 * 2 + 1, '1')),
               InputError);
  SetField(FieldsOf(o), "solver.joint_weights", "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0");
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace conetrack::mocap
