// The options tables (core/options.h) of every options struct on the way
// from a configuration file or the command line to the tracker: each field
// has help text, a value out of its range is refused by the struct's own
// Check(), and YAML -> options -> YAML gives every field back exactly, with
// values no default has (so that a field the reader or the writer misses is
// seen).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "conetrack/core/error.h"
#include "conetrack/core/options.h"
#include "conetrack/eval/metrics.h"
#include "conetrack/filter/particle_filter.h"
#include "conetrack/io/options_yaml.h"
#include "conetrack/likelihood/likelihood.h"
#include "conetrack/prior/motion_prior.h"
#include "conetrack/tracker/tracking_settings.h"
#include "testing/options_contract.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

TEST(OptionsTable, ResamplingPolicy) {
  testing::ExpectOptionsContract(filter::ResamplingPolicy{}, "ResamplingPolicy");
}
TEST(OptionsTable, ParticleFilterOptions) {
  testing::ExpectOptionsContract(filter::ParticleFilterOptions{}, "ParticleFilterOptions");
}
TEST(OptionsTable, ConstantVelocityOptions) {
  testing::ExpectOptionsContract(prior::ConstantVelocityOptions{}, "ConstantVelocityOptions");
}
TEST(OptionsTable, PcaWalkingOptions) {
  testing::ExpectOptionsContract(prior::PcaWalkingOptions{}, "PcaWalkingOptions");
}
TEST(OptionsTable, ExampleBasedOptions) {
  testing::ExpectOptionsContract(prior::ExampleBasedOptions{}, "ExampleBasedOptions");
}
TEST(OptionsTable, MotionPriorOptions) {
  testing::ExpectOptionsContract(prior::MotionPriorOptions{}, "MotionPriorOptions");
}
TEST(OptionsTable, EdgeCueOptions) {
  testing::ExpectOptionsContract(likelihood::EdgeCueOptions{}, "EdgeCueOptions");
}
TEST(OptionsTable, EdgeModelOptions) {
  testing::ExpectOptionsContract(likelihood::EdgeModelOptions{}, "EdgeModelOptions");
}
TEST(OptionsTable, RidgeCueOptions) {
  testing::ExpectOptionsContract(likelihood::RidgeCueOptions{}, "RidgeCueOptions");
}
TEST(OptionsTable, FlowCueOptions) {
  testing::ExpectOptionsContract(likelihood::FlowCueOptions{}, "FlowCueOptions");
}
TEST(OptionsTable, MetricsOptions) {
  testing::ExpectOptionsContract(eval::MetricsOptions{}, "MetricsOptions");
}
TEST(OptionsTable, TrackerOptions) {
  testing::ExpectOptionsContract(tracker::TrackerOptions{}, "TrackerOptions");
}

// LikelihoodOptions has no numeric field of its own: its text fields round
// trip, and bad values are refused where they are read.
TEST(OptionsTable, LikelihoodOptionsTextFields) {
  likelihood::LikelihoodOptions o;
  for (const OptionInfo& f : ListFields(FieldsOf(o))) EXPECT_FALSE(f.help.empty()) << f.path;
  SetField(FieldsOf(o), "cues", "edge,ridge");
  SetField(FieldsOf(o), "cue_weights", "0.5,0.125");
  SetField(FieldsOf(o), "likelihood_model", "mine.h5");
  const std::string yaml = io::OptionsYaml(FieldsOf(o));
  EXPECT_NE(yaml.find("cue_weights: 0.5,0.125"), std::string::npos) << yaml;
  likelihood::LikelihoodOptions read;
  io::ReadOptionsYaml(yaml, "written", &read);
  ASSERT_EQ(read.cues.size(), 2u);
  EXPECT_EQ(read.cues[1].name, "ridge");
  EXPECT_EQ(read.cues[1].weight, 0.125);
  EXPECT_EQ(read.model_path, "mine.h5");
  EXPECT_THROW(SetField(FieldsOf(o), "cues", "edge,smell"), InputError);
  EXPECT_THROW(SetField(FieldsOf(o), "cue_weights", "1,2,3"), InputError);
  EXPECT_THROW(SetField(FieldsOf(o), "cue_weights", "-1"), InputError);
  SetField(FieldsOf(o), "cues", "none");
  EXPECT_TRUE(o.cues.empty());
}

// The track command's settings: its defaults differ from the library's only
// in the likelihood, and its table is the tracker's with `body` first.
TEST(OptionsTable, TrackingSettingsAreTheTrackersTableWithTheBody) {
  tracker::TrackingSettings s;
  const std::vector<OptionInfo> fields = ListFields(FieldsOf(s));
  ASSERT_FALSE(fields.empty());
  EXPECT_EQ(fields[0].path, "body");
  tracker::TrackerOptions library;
  EXPECT_EQ(fields.size(), ListFields(FieldsOf(library)).size() + 1);
  EXPECT_EQ(s.tracker.num_particles, library.num_particles);
  EXPECT_EQ(s.tracker.likelihood.model_path, "default");
  EXPECT_EQ(s.tracker.likelihood.cues.size(), 3u);
}

TEST(OptionsTable, RangesReadAsTheirErrorsSayThem) {
  EXPECT_EQ(Range::Closed(1, 1000000).Text(true), "in [1, 1000000]");
  EXPECT_EQ(Range::AtLeast(0).Text(false), "finite and >= 0");
  EXPECT_EQ(Range::Above(0).Infinite().Text(false), "> 0");
  EXPECT_EQ(Range::OpenClosed(0, 1).Text(false), "in (0, 1]");
  EXPECT_TRUE(Range::Above(0).Infinite().Contains(INFINITY));
  EXPECT_FALSE(Range::Above(0).Contains(INFINITY));
  EXPECT_FALSE(Range::Open(0, 1).Contains(0));
  EXPECT_FALSE(Range::Closed(0, 1).Contains(NAN));
  filter::ParticleFilterOptions o;
  o.num_particles = 0;
  EXPECT_EQ(testing::ErrorOf([&] { o.Check(); }).message(),
            "particles must be in [1, 1000000] (got 0)");
  prior::ConstantVelocityOptions cv;
  cv.left_arm.velocity = -1;
  EXPECT_EQ(testing::ErrorOf([&] { cv.Check(); }).message(),
            "constant-velocity options: left_arm.velocity must be finite and >= 0 (got -1)");
}

}  // namespace
}  // namespace conetrack
