// The options table (core/options.h) of the particle swarm: every field has
// help, every bound is refused by Check(), and YAML round trips exactly.
#include <gtest/gtest.h>

#include "conetrack/reinit/pso.h"
#include "conetrack/reinit/reinitializer.h"
#include "testing/options_contract.h"

namespace conetrack::reinit {
namespace {

TEST(ReinitOptionsTable, PsoOptions) { testing::ExpectOptionsContract(PsoOptions{}, "PsoOptions"); }

TEST(ReinitOptionsTable, ReinitAndDetectorOptions) {
  testing::ExpectOptionsContract(FailureDetectorOptions{}, "FailureDetectorOptions");
  testing::ExpectOptionsContract(ReinitOptions{}, "ReinitOptions");
}

TEST(ReinitOptionsTable, NeighbourhoodByName) {
  PsoOptions o;
  SetField(FieldsOf(o), "neighbourhood", "ring");
  EXPECT_EQ(o.neighbourhood, PsoNeighbourhood::kRing);
  EXPECT_THROW(SetField(FieldsOf(o), "neighbourhood", "star"), InputError);
}

}  // namespace
}  // namespace conetrack::reinit
