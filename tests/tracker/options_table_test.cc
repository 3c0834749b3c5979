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
#include "conetrack/filter/particle_filter.h"
#include "conetrack/io/options_yaml.h"
#include "conetrack/likelihood/likelihood.h"
#include "conetrack/prior/motion_prior.h"
#include "conetrack/tracker/tracking_settings.h"
#include "testing/testing.h"

namespace conetrack {
namespace {

// A value inside `range` that differs from `x` (and from the usual round
// defaults), for the round trip.
double UnusualInside(const Range& range, double x, bool integer) {
  const bool lo = std::isfinite(range.lo), hi = std::isfinite(range.hi);
  double y = lo && hi ? range.lo + 0.375 * (range.hi - range.lo) : (lo ? range.lo + 1.625 : 0.8125);
  if (integer) y = std::ceil(y);
  if (y == x) y = integer ? y + 1 : 0.5 * (y + (hi ? range.hi : y + 2));
  return y;
}

// A value just outside the range (the first bound found), or NaN if none.
double Outside(const Range& range, bool integer) {
  if (std::isfinite(range.lo)) return range.lo_open ? range.lo : range.lo - (integer ? 1 : 0.5);
  if (std::isfinite(range.hi)) return range.hi_open ? range.hi : range.hi + (integer ? 1 : 0.5);
  return NAN;
}

bool Numeric(const OptionInfo& f) { return f.kind == "number" || f.kind == "integer"; }

template <class Options>
void ExpectOptionsContract(const Options& defaults, const std::string& what) {
  SCOPED_TRACE(what);
  Options options = defaults;
  const std::vector<OptionInfo> fields = ListFields(FieldsOf(options));
  ASSERT_FALSE(fields.empty());
  // Help for every field.
  for (const OptionInfo& f : fields) EXPECT_FALSE(f.help.empty()) << f.path;
  // Every bound is enforced by Check(), at that field.
  int bounded = 0;
  for (const OptionInfo& f : fields) {
    if (!Numeric(f)) continue;
    const double bad = Outside(f.range, f.kind == "integer");
    if (std::isnan(bad)) continue;
    ++bounded;
    Options broken = defaults;
    SetField(FieldsOf(broken), f.path, NumberText(bad));
    try {
      broken.Check();
      ADD_FAILURE() << f.path << " = " << bad << " passed Check()";
    } catch (const InputError& e) {
      EXPECT_NE(e.message().find("must be"), std::string::npos) << f.path << ": " << e.message();
    }
  }
  EXPECT_GT(bounded, 0);
  // The round trip, every number changed to an unusual value inside its range.
  for (const OptionInfo& f : fields) {
    if (Numeric(f)) {
      SetField(FieldsOf(options), f.path,
               NumberText(UnusualInside(f.range, ParseNumber(f.value, f.path), f.kind == "integer")));
    } else if (f.kind == "seed") {
      SetField(FieldsOf(options), f.path, "18446744073709551557");
    } else if (f.kind == "numbers") {
      SetField(FieldsOf(options), f.path, "1.5,0.30000000000000004");
    }
  }
  options.Check();  // the unusual values are in range
  const std::string yaml = io::OptionsYaml(FieldsOf(options));
  Options read = defaults;
  io::ReadOptionsYaml(yaml, "written", &read);
  EXPECT_EQ(io::OptionsYaml(FieldsOf(read)), yaml);
  const std::vector<OptionInfo> changed = ListFields(FieldsOf(options));
  const std::vector<OptionInfo> back = ListFields(FieldsOf(read));
  ASSERT_EQ(changed.size(), back.size());
  int differs_from_default = 0;
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].value, changed[i].value) << back[i].path;
    differs_from_default += changed[i].value != fields[i].value;
  }
  EXPECT_GT(differs_from_default, 0);
}

TEST(OptionsTable, ResamplingPolicy) {
  ExpectOptionsContract(filter::ResamplingPolicy{}, "ResamplingPolicy");
}
TEST(OptionsTable, ParticleFilterOptions) {
  ExpectOptionsContract(filter::ParticleFilterOptions{}, "ParticleFilterOptions");
}
TEST(OptionsTable, ConstantVelocityOptions) {
  ExpectOptionsContract(prior::ConstantVelocityOptions{}, "ConstantVelocityOptions");
}
TEST(OptionsTable, PcaWalkingOptions) {
  ExpectOptionsContract(prior::PcaWalkingOptions{}, "PcaWalkingOptions");
}
TEST(OptionsTable, ExampleBasedOptions) {
  ExpectOptionsContract(prior::ExampleBasedOptions{}, "ExampleBasedOptions");
}
TEST(OptionsTable, MotionPriorOptions) {
  ExpectOptionsContract(prior::MotionPriorOptions{}, "MotionPriorOptions");
}
TEST(OptionsTable, TrackerOptions) {
  ExpectOptionsContract(tracker::TrackerOptions{}, "TrackerOptions");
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
