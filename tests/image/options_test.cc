// The options table (core/options.h) of the image features: every field has
// help, every bound is refused by Check(), and YAML round trips exactly.
#include <gtest/gtest.h>

#include <string>

#include "conetrack/core/error.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/io/options_yaml.h"
#include "testing/options_contract.h"

namespace conetrack::image {
namespace {

TEST(ImageOptionsTable, FeatureOptions) {
  testing::ExpectOptionsContract(FeatureOptions{}, "FeatureOptions");
}

// roi is not a setting: not in the table, and the YAML does not touch it.
TEST(ImageOptionsTable, FeatureOptionsRoiIsNotAField) {
  FeatureOptions o;
  o.roi = cv::Rect(1, 2, 3, 4);
  for (const OptionInfo& f : ListFields(FieldsOf(o)))
    EXPECT_EQ(f.path.find("roi"), std::string::npos);
  FeatureOptions read = o;
  io::ReadOptionsYaml(io::OptionsYaml(FieldsOf(o)), "written", &read);
  EXPECT_EQ(read.roi, cv::Rect(1, 2, 3, 4));
}

}  // namespace
}  // namespace conetrack::image
