#include "conetrack/tracker/island_tracker.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <set>

#include "conetrack/core/error.h"
#include "conetrack/io/likelihood_model_io.h"
#include "testing/testing.h"
#include "testing/walking_scene.h"

namespace conetrack::tracker {
namespace {

const testing::WalkingScene& Scene() {
  static const testing::WalkingScene scene = testing::MakeWalkingScene(8);
  return scene;
}

TrackerOptions SmallOptions(int islands) {
  TrackerOptions options;
  options.num_particles = 200;
  options.seed = 11;
  options.islands = islands;
  return options;
}

template <typename T>
std::vector<StepResult> StepFrames(T* tracker, int frames) {
  const auto& scene = Scene();
  tracker->Initialize(scene.poses[0]);
  std::vector<StepResult> out;
  for (int t = 0; t < frames; ++t) out.push_back(tracker->Step(scene.frames[t]));
  return out;
}

TEST(IslandSeed, FirstIsTheSeedOthersDistinct) {
  EXPECT_EQ(IslandSeed(11, 0), 11u);
  std::set<uint64_t> seeds;
  for (int k = 0; k < 64; ++k) seeds.insert(IslandSeed(11, k));
  for (int k = 1; k < 64; ++k) seeds.insert(IslandSeed(12, k));
  EXPECT_EQ(seeds.size(), 64u + 63u);
}

// One island is the Tracker, bit for bit.
TEST(IslandTracker, OneIslandIsTheTracker) {
  const auto& scene = Scene();
  Tracker plain(scene.model, scene.camera, SmallOptions(1));
  IslandTracker islands(scene.model, scene.camera, SmallOptions(1));
  const std::vector<StepResult> a = StepFrames(&plain, 5);
  const std::vector<StepResult> b = StepFrames(&islands, 5);
  for (int t = 0; t < 5; ++t) {
    EXPECT_EQ(a[t].estimate.mean_pose, b[t].estimate.mean_pose) << t;
    EXPECT_EQ(a[t].estimate.mean_joints, b[t].estimate.mean_joints) << t;
    EXPECT_EQ(a[t].estimate.ess, b[t].estimate.ess) << t;
  }
  EXPECT_EQ(plain.particles().poses, islands.particles().poses);
}

// Three islands: island k is the Tracker of seed IslandSeed(11, k); the
// combined joints are their mean, and the particles all three sets with
// log-weights log(w~ / 3).
TEST(IslandTracker, IslandsAreTrackersOfTheirSeedsAndTheJointsTheirMean) {
  const auto& scene = Scene();
  IslandTracker islands(scene.model, scene.camera, SmallOptions(3));
  const std::vector<StepResult> combined = StepFrames(&islands, 4);
  std::vector<std::vector<StepResult>> each;
  for (int k = 0; k < 3; ++k) {
    TrackerOptions o = SmallOptions(1);
    o.seed = IslandSeed(11, k);
    Tracker t(scene.model, scene.camera, o);
    each.push_back(StepFrames(&t, 4));
    EXPECT_EQ(t.particles().poses, islands.island(k).particles().poses);
  }
  for (int t = 1; t < 4; ++t) {
    const body::Joints3d mean = (each[0][t].estimate.mean_joints + each[1][t].estimate.mean_joints +
                                 each[2][t].estimate.mean_joints) /
                                3.0;
    EXPECT_LT((combined[t].estimate.mean_joints - mean).cwiseAbs().maxCoeff(), 1e-9) << t;
    EXPECT_NE(each[0][t].estimate.mean_joints, each[1][t].estimate.mean_joints) << t;
    EXPECT_EQ(combined[t].evaluations,
              each[0][t].evaluations + each[1][t].evaluations + each[2][t].evaluations);
  }
  ASSERT_EQ(islands.particles().size(), 600);
  const Eigen::VectorXd w = islands.particles().log_weights.array().exp();
  EXPECT_NEAR(w.sum(), 1.0, 1e-9);
  EXPECT_EQ(islands.particles().poses.middleCols(200, 200), islands.island(1).particles().poses);
}

// The islands share each frame's features, computed once over the union of
// their ROIs; with the learned edge, ridge (second derivatives) and flow (the
// previous frame's levels) each island is still, bit for bit, the Tracker of
// its seed that computes its own.
TEST(IslandTracker, SharedFeaturesKeepEachIslandItsSeedsTracker) {
  const auto& scene = Scene();
  TrackerOptions options = SmallOptions(2);
  options.num_particles = 100;
  options.likelihood.cues = {{"edge", 1.0}, {"ridge", 1.0}, {"flow", 1.0}};
  options.likelihood.model = std::make_shared<const likelihood::LikelihoodModel>(
      io::ReadLikelihoodModel(testing::SourceDir() / "models" / "likelihood" / "default.h5"));
  IslandTracker islands(scene.model, scene.camera, options);
  const std::vector<StepResult> combined = StepFrames(&islands, 4);
  for (int k = 0; k < 2; ++k) {
    TrackerOptions o = options;
    o.islands = 1;
    o.seed = IslandSeed(11, k);
    Tracker t(scene.model, scene.camera, o);
    const std::vector<StepResult> alone = StepFrames(&t, 4);
    EXPECT_EQ(t.particles().poses, islands.island(k).particles().poses) << k;
    EXPECT_EQ(t.log_likelihoods(), islands.island(k).log_likelihoods()) << k;
    for (int f = 0; f < 4; ++f)
      EXPECT_EQ(combined[f].roi & alone[f].roi, alone[f].roi) << k << " " << f;
  }
}

StepResult Island(double ess, double x, double spread, double map_log_weight, double evidence) {
  StepResult r;
  r.estimate.ess = ess;
  r.estimate.mean_pose = Eigen::VectorXd::Zero(Scene().model->NumDofs());
  r.estimate.map_pose = Eigen::VectorXd::Constant(Scene().model->NumDofs(), x);
  r.estimate.map_index = 7;
  r.estimate.mean_joints.setZero();
  r.estimate.mean_joints.row(0).setConstant(x);
  r.estimate.joint_spread.setConstant(spread);
  r.map_log_weight = map_log_weight;
  r.log_evidence = evidence;
  r.evaluations = 10;
  return r;
}

// The mixture's statistics, by hand: islands at x = 0 and 6 mm with spreads 3
// and 4 mm give the mean 3 and the spread sqrt((9 + 9 + 16 + 9) / 2); ESS 10
// and 40 give 4 / (1/10 + 1/40) = 32; the MAP is the island whose MAP weight
// is higher; the evidence log((e^-2 + e^-4) / 2).
TEST(IslandTracker, CombinedStatisticsAreTheMixtures) {
  const std::vector<StepResult> r = {Island(10, 0, 3, -3.0, -2.0), Island(40, 6, 4, -1.0, -4.0)};
  const StepResult c = CombineIslandResults(*Scene().model, Scene().camera, r, 100);
  EXPECT_DOUBLE_EQ(c.estimate.mean_joints(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(c.estimate.mean_joints(1, 0), 0.0);
  EXPECT_NEAR(c.estimate.joint_spread[0], std::sqrt((9.0 + 9.0 + 16.0 + 9.0) / 2.0), 1e-12);
  EXPECT_NEAR(c.estimate.ess, 32.0, 1e-12);
  EXPECT_EQ(c.estimate.map_index, 107);
  EXPECT_EQ(c.estimate.map_pose, r[1].estimate.map_pose);
  EXPECT_NEAR(c.map_log_weight, -1.0 - std::log(2.0), 1e-12);
  EXPECT_NEAR(c.log_evidence, std::log((std::exp(-2.0) + std::exp(-4.0)) / 2.0), 1e-12);
  EXPECT_EQ(c.evaluations, 20);
}

TEST(IslandTracker, BitIdenticalForAnyThreadCount) {
  const auto& scene = Scene();
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  IslandTracker one(scene.model, scene.camera, SmallOptions(2));
  const std::vector<StepResult> a = StepFrames(&one, 4);
  omp_set_num_threads(2);
  IslandTracker two(scene.model, scene.camera, SmallOptions(2));
  const std::vector<StepResult> b = StepFrames(&two, 4);
  omp_set_num_threads(saved);
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(a[t].estimate.mean_pose, b[t].estimate.mean_pose) << t;
    EXPECT_EQ(a[t].estimate.mean_joints, b[t].estimate.mean_joints) << t;
  }
}

TEST(IslandTracker, RejectsIslandsOutOfRange) {
  const auto& scene = Scene();
  EXPECT_THROW(IslandTracker(scene.model, scene.camera, SmallOptions(0)), conetrack::InputError);
  EXPECT_THROW(IslandTracker(scene.model, scene.camera, SmallOptions(65)), conetrack::InputError);
}

}  // namespace
}  // namespace conetrack::tracker
