// The options tables (core/options.h) of the prior module's training,
// prediction and sampling options: testing::ExpectOptionsContract.
#include <gtest/gtest.h>

#include "conetrack/prior/example_based.h"
#include "conetrack/prior/pca_walking.h"
#include "testing/options_contract.h"

namespace conetrack {
namespace {

TEST(PriorOptionsTable, PcaWalkingTrainOptions) {
  testing::ExpectOptionsContract(prior::PcaWalkingTrainOptions{}, "PcaWalkingTrainOptions");
}
TEST(PriorOptionsTable, ExampleTrainOptions) {
  testing::ExpectOptionsContract(prior::ExampleTrainOptions{}, "ExampleTrainOptions");
}

}  // namespace
}  // namespace conetrack
