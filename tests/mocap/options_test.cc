// The options tables (core/options.h) of the mocap module: every field has
// help, every bound is refused by Check(), and YAML round trips exactly.
#include <gtest/gtest.h>

#include <string>

#include "conetrack/core/error.h"
#include "conetrack/io/options_yaml.h"
#include "conetrack/mocap/motion_file.h"
#include "testing/options_contract.h"

namespace conetrack::mocap {
namespace {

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

}  // namespace
}  // namespace conetrack::mocap
