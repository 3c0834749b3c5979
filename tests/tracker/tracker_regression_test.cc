// The tracker's results on the test scenes, bit for bit, against fixtures
// recorded before the particle filter moved out of tracker::Tracker into
// filter::ParticleFilter (tests/tracker/data/regression.txt, written at
// commit 3e73e56 by this test with CONETRACK_WRITE_FIXTURE=<path>). Each
// scenario exercises one part of the step: plain SIR, partitioned annealing
// with its copy-on-write bodies, the flow cue's ancestry through every
// resampling with the learned likelihood and a tempered final weighting,
// another resampling scheme, and islands sharing one features pass with the
// example-based prior on the body with hands and feet. Every double is
// compared exactly (written as C99 hex floats), at 1 and at 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "conetrack/io/likelihood_model_io.h"
#include "conetrack/io/motion_prior_io.h"
#include "conetrack/tracker/island_tracker.h"
#include "testing/testing.h"
#include "testing/walking_scene.h"

namespace conetrack::tracker {
namespace {

constexpr int kFrames = 6;

const testing::WalkingScene& Scene() {
  static const testing::WalkingScene scene = testing::MakeWalkingScene(kFrames);
  return scene;
}

struct Scenario {
  std::string name;
  std::function<TrackerOptions()> options;
  bool hands_and_feet = false;
};

TrackerOptions Base() {
  TrackerOptions options;
  options.num_particles = 150;
  options.seed = 7;
  return options;
}

TrackerOptions Learned(TrackerOptions options) {
  options.likelihood.cues = {{"edge", 1.0}, {"ridge", 1.0}, {"flow", 1.0}};
  options.likelihood.model = std::make_shared<const likelihood::LikelihoodModel>(
      io::ReadLikelihoodModel(testing::SourceDir() / "models" / "likelihood" / "default.h5"));
  return options;
}

std::vector<Scenario> Scenarios() {
  return {
      {"sir",
       [] {
         TrackerOptions o = Base();
         o.partition_passes = 0;
         o.resampling.ess_threshold = 1.0;
         return o;
       }},
      {"annealed", [] { return Base(); }},
      {"flow_tempered",
       [] {
         TrackerOptions o = Learned(Base());
         o.partition_passes = 2;
         o.final_survival = 0.3;
         return o;
       }},
      {"stratified_three_passes",
       [] {
         TrackerOptions o = Base();
         o.partition_passes = 3;
         o.resampling.scheme = filter::ResamplingScheme::kStratified;
         o.resampling.ess_threshold = 0.8;
         return o;
       }},
      {"islands_example_prior",
       [] {
         TrackerOptions o = Learned(Base());
         o.num_particles = 100;
         o.islands = 3;
         o.prior.type = "example";
         o.prior.model_path = (testing::SourceDir() / "priors" / "example_based.h5").string();
         io::LoadMotionPriorModel(&o.prior);
         return o;
       },
       /*hands_and_feet=*/true},
  };
}

std::string Hex(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", v);
  return buffer;
}

template <typename Matrix>
std::string HexAll(const Matrix& m) {
  std::string out;
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (i > 0) out += ' ';
    out += Hex(m.data()[i]);
  }
  return out;
}

// FNV-1a over the bytes of a matrix: the final particle set in one word.
template <typename Matrix>
uint64_t Fnv(const Matrix& m, uint64_t h = 1469598103934665603ull) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(m.data());
  for (size_t k = 0; k < sizeof(typename Matrix::Scalar) * size_t(m.size()); ++k)
    h = (h ^ bytes[k]) * 1099511628211ull;
  return h;
}

// One line per frame and quantity: "<scenario> <frame> <key> <values>".
std::vector<std::string> Run(const Scenario& scenario) {
  const auto& scene = Scene();
  const auto model = scenario.hands_and_feet ? scene.render_model : scene.model;
  IslandTracker tracker(model, scene.camera, scenario.options());
  const body::BodyPose first(model, scene.poses[0].values());
  const body::BodyPose second(model, scene.poses[1].values());
  tracker.Initialize(first.Plus(-second.Minus(first)), first);
  std::vector<std::string> lines;
  for (int t = 0; t < kFrames; ++t) {
    const StepResult r = tracker.Step(scene.frames[t]);
    const std::string at = scenario.name + " " + std::to_string(t) + " ";
    lines.push_back(at + "mean_pose " + HexAll(r.estimate.mean_pose));
    lines.push_back(at + "map_pose " + HexAll(r.estimate.map_pose));
    lines.push_back(at + "mean_joints " + HexAll(r.estimate.mean_joints));
    lines.push_back(at + "joint_spread " + HexAll(r.estimate.joint_spread));
    lines.push_back(at + "joints_px " + HexAll(r.mean_joints_px));
    lines.push_back(at + "scalars " + Hex(r.estimate.ess) + " " + Hex(r.log_evidence) + " " +
                    Hex(r.map_log_likelihood) + " " + Hex(r.map_log_weight) + " " +
                    Hex(r.final_beta) + " " + Hex(r.mean_samples) + " " +
                    std::to_string(r.estimate.map_index));
    lines.push_back(at + "counts " + std::to_string(r.evaluations) + " " +
                    std::to_string(r.computed_evaluations) + " " + std::to_string(r.resampled) +
                    " " + std::to_string(r.degenerate) + " " + std::to_string(r.roi.x) + " " +
                    std::to_string(r.roi.y) + " " + std::to_string(r.roi.width) + " " +
                    std::to_string(r.roi.height));
    Eigen::VectorXd betas = Eigen::Map<const Eigen::VectorXd>(
        r.annealing_betas.data(), static_cast<Eigen::Index>(r.annealing_betas.size()));
    lines.push_back(at + "betas " + HexAll(betas));
    const filter::ParticleSet& p = tracker.particles();
    lines.push_back(at + "particles " +
                    std::to_string(Fnv(p.log_weights, Fnv(p.poses, Fnv(p.latent)))));
  }
  return lines;
}

std::vector<std::string> RunAll() {
  std::vector<std::string> lines;
  for (const Scenario& s : Scenarios()) {
    const std::vector<std::string> more = Run(s);
    lines.insert(lines.end(), more.begin(), more.end());
  }
  return lines;
}

std::vector<std::string> ReadFixture() {
  std::ifstream in(testing::SourceDir() / "tests" / "tracker" / "data" / "regression.txt");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  return lines;
}

// The fixture holds the bits of the build configuration that wrote it (Release,
// -O3, -march=native on the development and CI machines); a sanitized build
// generates other code and other last bits, so there the two thread counts
// are compared with each other only.
#ifdef CONETRACK_SANITIZED
constexpr bool kCompareWithFixture = false;
#else
constexpr bool kCompareWithFixture = true;
#endif

TEST(TrackerRegression, ResultsOfTheTestScenesAreBitIdenticalToTheFixtureAtOneAndTwoThreads) {
  if (const char* path = std::getenv("CONETRACK_WRITE_FIXTURE")) {
    std::ofstream out(path);
    out << "# tests/tracker/tracker_regression_test.cc: one line per scenario, frame and quantity\n";
    for (const std::string& line : RunAll()) out << line << "\n";
    GTEST_SKIP() << "fixture written to " << path;
  }
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const std::vector<std::string> one = RunAll();
  omp_set_num_threads(2);
  const std::vector<std::string> two = RunAll();
  omp_set_num_threads(saved);
  ASSERT_EQ(one.size(), two.size());
  for (size_t k = 0; k < one.size(); ++k) ASSERT_EQ(one[k], two[k]) << "1 against 2 threads";
  if (!kCompareWithFixture) {
    std::printf("sanitized build: 1 and 2 threads agree; the fixture is the Release build's\n");
    return;
  }
  const std::vector<std::string> fixture = ReadFixture();
  ASSERT_FALSE(fixture.empty()) << "tests/tracker/data/regression.txt is missing";
  ASSERT_EQ(one.size(), fixture.size());
  int mismatches = 0;
  for (size_t k = 0; k < one.size() && mismatches <= 5; ++k) {
    EXPECT_EQ(one[k], fixture[k]);
    mismatches += one[k] != fixture[k];
  }
}

}  // namespace
}  // namespace conetrack::tracker
