// The options tables (core/options.h) of the likelihood module's training
// and evaluation options: testing::ExpectOptionsContract.
#include <gtest/gtest.h>

#include "conetrack/core/error.h"
#include "conetrack/likelihood/discrimination.h"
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

}  // namespace
}  // namespace conetrack
