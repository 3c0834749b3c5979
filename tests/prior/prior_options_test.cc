// The options tables (core/options.h) of the prior module's training,
// prediction and sampling options: testing::ExpectOptionsContract.
#include <gtest/gtest.h>

#include "conetrack/prior/example_based.h"
#include "conetrack/prior/pca_walking.h"
#include "conetrack/prior/prediction_errors.h"
#include "conetrack/prior/prior_samples.h"
#include "testing/options_contract.h"

namespace conetrack {
namespace {

TEST(PriorOptionsTable, PcaWalkingTrainOptions) {
  testing::ExpectOptionsContract(prior::PcaWalkingTrainOptions{}, "PcaWalkingTrainOptions");
}
TEST(PriorOptionsTable, ExampleTrainOptions) {
  testing::ExpectOptionsContract(prior::ExampleTrainOptions{}, "ExampleTrainOptions");
}
TEST(PriorOptionsTable, PriorSamplesOptions) {
  testing::ExpectOptionsContract(prior::PriorSamplesOptions{}, "PriorSamplesOptions");
}
TEST(PriorOptionsTable, PredictionOptions) {
  testing::ExpectOptionsContract(prior::PredictionOptions{}, "PredictionOptions");
  prior::PredictionOptions options;
  SetField(FieldsOf(options), "horizons", "10,1,5");
  EXPECT_EQ(options.horizons, (std::vector<int>{1, 5, 10}));
  for (const char* bad : {"", "0", "1,1.5", "5,5", "1,x"})
    EXPECT_THROW(SetField(FieldsOf(options), "horizons", bad), InputError) << bad;
}

}  // namespace
}  // namespace conetrack
