#include "conetrack/tracker/tracking_settings.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "conetrack/core/error.h"
#include "conetrack/io/options_yaml.h"
#include "testing/testing.h"

namespace conetrack::tracker {
namespace {

// The run's inputs that a results file's config holds (tools/track.h TrackInputKeys).
const std::vector<std::string> kInputs = {"video",      "camera",      "init",
                                          "init_frame", "first_frame", "frames"};

enum class SettingsSource { kConfigFile, kResultsFile };
using SettingsCheck = std::function<void(const TrackingSettings&)>;

// Reads `text` over *s as `track --config` does (tools/track.cc ReadConfigSettings).
void ParseTrackingSettings(const std::string& text, const std::string& source, SettingsSource kind,
                           TrackingSettings* s, const SettingsCheck& check = {}) {
  io::OptionsYamlRules rules;
  if (kind == SettingsSource::kResultsFile) {
    rules.skip = kInputs;
  } else {
    rules.reject = kInputs;
    rules.reject_why = "is an input of the run, not a setting: give it on the command line";
  }
  io::ReadOptionsYaml(text, source, s, rules, check);
}

std::string TrackingSettingsYaml(TrackingSettings s) { return io::OptionsYaml(FieldsOf(s)); }

using testing::ErrorOf;

// Settings with every field set to a value no default has, so that a field
// that is not written or not read back is seen.
TrackingSettings Unusual() {
  TrackingSettings s;
  s.body = "models/body/other.yaml";
  TrackerOptions& t = s.tracker;
  t.num_particles = 321;
  t.seed = 18446744073709551557ull;  // above 2^53: must not pass through a double
  t.prior.type = "example";
  t.prior.model_path = "priors/mine.h5";
  t.likelihood.cues = {{"edge", 1.0}, {"flow", 0.25}};
  t.likelihood.model_path = "mine.h5";
  t.partition_passes = 3;
  t.islands = 4;
  t.feature_sigmas = {1.5, 3.25};
  t.roi_margin_px = 17.5;
  t.annealing_survival = 0.3;
  t.annealing_diffusion = 0.7;
  t.annealing_decay = 0.9;
  t.final_survival = 0.4;
  t.resampling.scheme = filter::ResamplingScheme::kResidual;
  t.resampling.ess_threshold = 0.1 + 0.2;  // 0.30000000000000004: shortest form must keep it
  t.prior.constant_velocity.global_translation = {7.5, 1.25};
  t.prior.constant_velocity.global_rotation = {0.011, 0.0021};
  t.prior.constant_velocity.neck = {0.031, 0.0041};
  t.prior.constant_velocity.right_arm = {0.061, 0.0071};
  t.prior.constant_velocity.left_arm = {0.062, 0.0072};
  t.prior.constant_velocity.right_leg = {0.033, 0.0043};
  t.prior.constant_velocity.left_leg = {0.034, 0.0044};
  t.prior.constant_velocity.other = {0.025, 0.0015};
  t.prior.constant_velocity.velocity_damping = 0.75;
  t.prior.constant_velocity.joint_velocity_damping = 0.5;
  t.prior.constant_velocity.limit_policy = prior::LimitPolicy::kClamp;
  prior::PcaWalkingOptions& w = t.prior.walking;
  w.translation_sigma = 4.5;
  w.translation_velocity_sigma = 0.55;
  w.rotation_sigma = 0.012;
  w.rotation_velocity_sigma = 0.0017;
  w.phase_sigma = 0.006;
  w.speed_sigma = 0.0012;
  w.coefficient_noise = 0.15;
  w.coefficient_bound = 2.5;
  w.residual_decay = 0.7;
  w.residual_noise = 0.65;
  w.fit_grid = 5;
  w.fit_min_sd = 0.025;
  prior::ExampleBasedOptions& e = t.prior.example;
  e.leaf_size = 9;
  e.descents = 4;
  e.tau = 0.04;
  e.kernel_floor = 0.03;
  e.kernel_relative = 0.6;
  e.max_distance = 2.5;
  e.beta = 0.2;
  e.joint_noise = 0.015;
  e.root_translation_noise = 2.5;
  e.root_rotation_noise = 0.008;
  return s;
}

void ExpectSame(const prior::GroupSigmas& a, const prior::GroupSigmas& b, const char* group) {
  EXPECT_EQ(a.position, b.position) << group;
  EXPECT_EQ(a.velocity, b.velocity) << group;
}

// Field by field, so that the test does not lean on the writer.
void ExpectSame(const TrackingSettings& a, const TrackingSettings& b) {
  EXPECT_EQ(a.body, b.body);
  const TrackerOptions &x = a.tracker, &y = b.tracker;
  EXPECT_EQ(x.num_particles, y.num_particles);
  EXPECT_EQ(x.seed, y.seed);
  EXPECT_EQ(x.prior.type, y.prior.type);
  EXPECT_EQ(x.prior.model_path, y.prior.model_path);
  ASSERT_EQ(x.likelihood.cues.size(), y.likelihood.cues.size());
  for (std::size_t i = 0; i < x.likelihood.cues.size(); ++i) {
    EXPECT_EQ(x.likelihood.cues[i].name, y.likelihood.cues[i].name);
    EXPECT_EQ(x.likelihood.cues[i].weight, y.likelihood.cues[i].weight);
  }
  EXPECT_EQ(x.likelihood.model_path, y.likelihood.model_path);
  EXPECT_EQ(x.partition_passes, y.partition_passes);
  EXPECT_EQ(x.islands, y.islands);
  EXPECT_EQ(x.feature_sigmas, y.feature_sigmas);
  EXPECT_EQ(x.roi_margin_px, y.roi_margin_px);
  EXPECT_EQ(x.annealing_survival, y.annealing_survival);
  EXPECT_EQ(x.annealing_diffusion, y.annealing_diffusion);
  EXPECT_EQ(x.annealing_decay, y.annealing_decay);
  EXPECT_EQ(x.final_survival, y.final_survival);
  EXPECT_EQ(x.resampling.scheme, y.resampling.scheme);
  EXPECT_EQ(x.resampling.ess_threshold, y.resampling.ess_threshold);
  const prior::ConstantVelocityOptions &cv = x.prior.constant_velocity,
                                       &cw = y.prior.constant_velocity;
  ExpectSame(cv.global_translation, cw.global_translation, "global_translation");
  ExpectSame(cv.global_rotation, cw.global_rotation, "global_rotation");
  ExpectSame(cv.neck, cw.neck, "neck");
  ExpectSame(cv.right_arm, cw.right_arm, "right_arm");
  ExpectSame(cv.left_arm, cw.left_arm, "left_arm");
  ExpectSame(cv.right_leg, cw.right_leg, "right_leg");
  ExpectSame(cv.left_leg, cw.left_leg, "left_leg");
  ExpectSame(cv.other, cw.other, "other");
  EXPECT_EQ(cv.velocity_damping, cw.velocity_damping);
  EXPECT_EQ(cv.joint_velocity_damping, cw.joint_velocity_damping);
  EXPECT_EQ(cv.limit_policy, cw.limit_policy);
  const prior::PcaWalkingOptions &w = x.prior.walking, &v = y.prior.walking;
  EXPECT_EQ(w.translation_sigma, v.translation_sigma);
  EXPECT_EQ(w.translation_velocity_sigma, v.translation_velocity_sigma);
  EXPECT_EQ(w.rotation_sigma, v.rotation_sigma);
  EXPECT_EQ(w.rotation_velocity_sigma, v.rotation_velocity_sigma);
  EXPECT_EQ(w.phase_sigma, v.phase_sigma);
  EXPECT_EQ(w.speed_sigma, v.speed_sigma);
  EXPECT_EQ(w.coefficient_noise, v.coefficient_noise);
  EXPECT_EQ(w.coefficient_bound, v.coefficient_bound);
  EXPECT_EQ(w.residual_decay, v.residual_decay);
  EXPECT_EQ(w.residual_noise, v.residual_noise);
  EXPECT_EQ(w.fit_grid, v.fit_grid);
  EXPECT_EQ(w.fit_min_sd, v.fit_min_sd);
  const prior::ExampleBasedOptions &e = x.prior.example, &f = y.prior.example;
  EXPECT_EQ(e.leaf_size, f.leaf_size);
  EXPECT_EQ(e.descents, f.descents);
  EXPECT_EQ(e.tau, f.tau);
  EXPECT_EQ(e.kernel_floor, f.kernel_floor);
  EXPECT_EQ(e.kernel_relative, f.kernel_relative);
  EXPECT_EQ(e.max_distance, f.max_distance);
  EXPECT_EQ(e.beta, f.beta);
  EXPECT_EQ(e.joint_noise, f.joint_noise);
  EXPECT_EQ(e.root_translation_noise, f.root_translation_noise);
  EXPECT_EQ(e.root_rotation_noise, f.root_rotation_noise);
}

TEST(TrackingConfig, EverySettingReadsBackExactly) {
  const TrackingSettings unusual = Unusual();
  TrackingSettings read;  // every field different from `unusual`
  ParseTrackingSettings(TrackingSettingsYaml(unusual), "written", SettingsSource::kConfigFile,
                        &read);
  ExpectSame(read, unusual);
  // And back from a results file's text, whose inputs are skipped.
  TrackingSettings from_results;
  ParseTrackingSettings(
      "video: v.avi\ncamera: c.yaml\ninit: gt.h5\ninit_frame: 2\nfirst_frame: 1\nframes: 9\n" +
          TrackingSettingsYaml(unusual),
      "results", SettingsSource::kResultsFile, &from_results);
  ExpectSame(from_results, unusual);
}

TEST(TrackingConfig, InfinityIsWrittenAsYamlInfinity) {
  TrackingSettings s = Unusual();
  s.tracker.prior.example.max_distance = std::numeric_limits<double>::infinity();
  const std::string yaml = TrackingSettingsYaml(s);
  EXPECT_NE(yaml.find("max_distance: .inf"), std::string::npos) << yaml;
  TrackingSettings read;
  ParseTrackingSettings(yaml, "written", SettingsSource::kConfigFile, &read);
  EXPECT_TRUE(std::isinf(read.tracker.prior.example.max_distance));
}

TEST(TrackingConfig, KeysNotGivenKeepTheirValues) {
  TrackingSettings s = Unusual();
  ParseTrackingSettings(
      "particles: 40\n"
      "cues: [edge, ridge]\n"
      "constant_velocity:\n"
      "  right_leg: {position: 0.09}\n"
      "walking: {fit_grid: 11}\n",
      "partial.yaml", SettingsSource::kConfigFile, &s);
  TrackingSettings expected = Unusual();
  expected.tracker.num_particles = 40;
  // The cues named, with the weights they had: one per cue, for as many cues.
  expected.tracker.likelihood.cues = {{"edge", 1.0}, {"ridge", 0.25}};
  expected.tracker.prior.constant_velocity.right_leg.position = 0.09;
  expected.tracker.prior.walking.fit_grid = 11;
  ExpectSame(s, expected);
  // An empty file changes nothing.
  ParseTrackingSettings("", "empty.yaml", SettingsSource::kConfigFile, &s);
  ExpectSame(s, expected);
}

std::string ParseError(const std::string& text, SettingsSource kind = SettingsSource::kConfigFile,
                       const SettingsCheck& check = {}) {
  TrackingSettings s = Unusual();
  const InputError e = ErrorOf([&] { ParseTrackingSettings(text, "run.yaml", kind, &s, check); });
  ExpectSame(s, Unusual());  // nothing changed by a text that failed
  return e.what();
}

TEST(TrackingConfig, BadInputNamesTheLineAndWhatWasExpected) {
  EXPECT_EQ(ParseError("particles: 10\nparticle: 3\n"),
            "run.yaml:2: unknown key 'particle' (expected one of: body, particles, seed, "
            "partition_passes, annealing, resampling, islands, feature_sigmas, roi_margin_px, "
            "prior, prior_model, constant_velocity, walking, example, cues, cue_weights, edge, "
            "ridge, flow, likelihood_model, reinit, ground)");
  EXPECT_EQ(ParseError("particles: 10\nvideo: other.avi\n"),
            "run.yaml:2: 'video' is an input of the run, not a setting: give it on the command "
            "line");
  EXPECT_EQ(ParseError("particles: many\n"), "run.yaml:1: particles must be a number (got 'many')");
  EXPECT_EQ(ParseError("partition_passes: 2.5\n"),
            "run.yaml:1: partition_passes must be a whole number (got '2.5')");
  EXPECT_EQ(ParseError("seed: -4\n"), "run.yaml:1: seed must be a whole number >= 0 (got '-4')");
  EXPECT_EQ(ParseError("cues: \"\"\n"), "run.yaml:1: cues must not be empty");
  EXPECT_EQ(ParseError("resampling: {scheme: sometimes}\n"),
            "run.yaml:1: resampling: unknown resampling scheme 'sometimes' (valid: systematic, "
            "stratified, multinomial, residual)");
  EXPECT_EQ(ParseError("resampling:\n  ess_threshold: 2\n"),
            "run.yaml:2: resampling.ess_threshold must be in [0, 1] (a fraction of the particle "
            "count; got 2)");
  EXPECT_EQ(ParseError("constant_velocity:\n  neck: {position: 0.1, speed: 1}\n"),
            "run.yaml:2: constant_velocity.neck: unknown key 'speed' (expected one of: position, "
            "velocity)");
  EXPECT_EQ(ParseError("constant_velocity:\n  limit_policy: bounce\n"),
            "run.yaml:2: constant_velocity: unknown limit_policy 'bounce' (known: reflect, clamp)");
  EXPECT_EQ(ParseError("\nconstant_velocity:\n  left_arm: {velocity: -1}\n"),
            "run.yaml:3: constant-velocity options: left_arm.velocity must be finite and >= 0 "
            "(got -1)");
  EXPECT_EQ(ParseError("example: {leaf_size: 0}\n"),
            "run.yaml:1: example prior options: leaf_size must be >= 1 (got 0)");
  EXPECT_EQ(ParseError("feature_sigmas: 2\n"),
            "run.yaml:1: feature_sigmas must be a list (got '2')");
  EXPECT_EQ(ParseError("particles: [1\n").substr(0, 30), "run.yaml:2: YAML syntax error:");
}

TEST(TrackingConfig, TheCallersCheckIsReportedAtTheKeyThatBreaksIt) {
  const SettingsCheck check = [](const TrackingSettings& s) {
    if (s.tracker.num_particles % 2 == 1) throw InputError("particles must be even");
  };
  EXPECT_EQ(ParseError("seed: 3\nparticles: 7\n", SettingsSource::kConfigFile, check),
            "run.yaml:2: particles must be even");
}

TEST(TrackingConfig, AResultsFilesInputsAreSkipped) {
  TrackingSettings s = Unusual();
  ParseTrackingSettings(
      "video: a.avi\ncamera: c.yaml\ninit: g.h5\ninit_frame: 4\n"
      "first_frame: 2\nframes: 7\nparticles: 12\n",
      "results", SettingsSource::kResultsFile, &s);
  TrackingSettings expected = Unusual();
  expected.tracker.num_particles = 12;
  ExpectSame(s, expected);
}

}  // namespace
}  // namespace conetrack::tracker
