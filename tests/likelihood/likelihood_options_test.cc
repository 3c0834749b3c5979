// The options tables (core/options.h) of the likelihood module's training
// and evaluation options: testing::ExpectOptionsContract.
#include <gtest/gtest.h>

#include "conetrack/core/error.h"
#include "conetrack/io/options_yaml.h"
#include "conetrack/likelihood/discrimination.h"
#include "conetrack/likelihood/histogram_model.h"
#include "conetrack/likelihood/limb2d.h"
#include "conetrack/likelihood/training.h"
#include "conetrack/likelihood/training_report.h"
#include "testing/options_contract.h"

namespace conetrack {
namespace {

TEST(LikelihoodOptionsTable, TrainingRunOptions) {
  testing::ExpectOptionsContract(likelihood::TrainingRunOptions{}, "TrainingRunOptions");
  likelihood::TrainingRunOptions repeated;
  repeated.ridge_sigmas = {2, 4, 2};
  EXPECT_THROW(repeated.Check(), InputError);
  likelihood::TrainingRunOptions none;
  none.edge_sigmas.clear();
  EXPECT_THROW(none.Check(), InputError);
}
TEST(LikelihoodOptionsTable, PerturbOptions) {
  testing::ExpectOptionsContract(likelihood::PerturbOptions{}, "PerturbOptions");
}
TEST(LikelihoodOptionsTable, DiscriminationOptions) {
  testing::ExpectOptionsContract(likelihood::DiscriminationOptions{}, "DiscriminationOptions");
}

TEST(LikelihoodOptionsTable, BinOptions) {
  testing::ExpectOptionsContract(likelihood::BinOptions{}, "BinOptions");
  likelihood::BinOptions empty;
  empty.min_response = empty.max_response;
  EXPECT_THROW(empty.Check(), InputError);
}
TEST(LikelihoodOptionsTable, SmoothingOptions) {
  testing::ExpectOptionsContract(likelihood::SmoothingOptions{}, "SmoothingOptions");
}
TEST(LikelihoodOptionsTable, LimbSampling) {
  testing::ExpectOptionsContract(likelihood::LimbSampling{}, "LimbSampling");
  likelihood::LimbSampling crossed;
  crossed.min_samples = crossed.max_samples + 1;
  EXPECT_THROW(crossed.Check(), InputError);
}
TEST(LikelihoodOptionsTable, WidthRefinement) {
  testing::ExpectOptionsContract(likelihood::WidthRefinement{}, "WidthRefinement");
  likelihood::WidthRefinement crossed;
  crossed.max_scale = 0.5 * crossed.min_scale;
  EXPECT_THROW(crossed.Check(), InputError);
}
TEST(LikelihoodOptionsTable, LimbOptions) {
  testing::ExpectOptionsContract(likelihood::LimbOptions{}, "LimbOptions");
}
TEST(LikelihoodOptionsTable, SampleOptions) {
  testing::ExpectOptionsContract(likelihood::SampleOptions{}, "SampleOptions");
}
TEST(LikelihoodOptionsTable, FlowSampleOptions) {
  testing::ExpectOptionsContract(likelihood::FlowSampleOptions{}, "FlowSampleOptions");
  likelihood::FlowSampleOptions crossed;
  crossed.max_offset_mm = 0.5 * crossed.min_offset_mm;
  EXPECT_THROW(crossed.Check(), InputError);
}
TEST(LikelihoodOptionsTable, LearnOptions) {
  testing::ExpectOptionsContract(likelihood::LearnOptions{}, "LearnOptions");
  likelihood::LearnOptions crossed;  // the bins' own Check() runs too
  crossed.ridge_bins.min_response = crossed.ridge_bins.max_response + 1;
  EXPECT_THROW(crossed.Check(), InputError);
}

// The switches round trip as true / false.
TEST(LikelihoodOptionsTable, BoolFieldsRoundTrip) {
  likelihood::SampleOptions samples;
  SetField(FieldsOf(samples), "refine_width", "true");
  likelihood::SampleOptions read;
  io::ReadOptionsYaml(io::OptionsYaml(FieldsOf(samples)), "written", &read);
  EXPECT_TRUE(read.refine_width);
  likelihood::LimbOptions limbs;
  EXPECT_THROW(SetField(FieldsOf(limbs), "torso_and_head", "yes"), InputError);
}

}  // namespace
}  // namespace conetrack
