// The options table (core/options.h) of synth::SampleSheetOptions:
// testing::ExpectOptionsContract.
#include <gtest/gtest.h>

#include "conetrack/synth/sample_sheet.h"
#include "testing/options_contract.h"

namespace conetrack {
namespace {

TEST(SynthOptionsTable, SampleSheetOptions) {
  testing::ExpectOptionsContract(synth::SampleSheetOptions{}, "SampleSheetOptions");
}

}  // namespace
}  // namespace conetrack
