// The re-initialisation stage in the tracker (reinit/reinitializer.h): a
// right arm started 90 degrees off is found again with it within a few
// frames, and stays far off without it for many more.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>

#include "conetrack/body/kinematics.h"
#include "conetrack/io/likelihood_model_io.h"
#include "conetrack/io/motion_prior_io.h"
#include "conetrack/tracker/tracker.h"
#include "testing/testing.h"
#include "testing/walking_scene.h"

namespace conetrack::tracker {
namespace {

constexpr int kFrames = 40;

const testing::WalkingScene& Scene() {
  static const testing::WalkingScene scene = testing::MakeWalkingScene(kFrames);
  return scene;
}

// A setting that tracks this walk when started from the true pose: the
// learned edge, ridge and flow likelihood, the example-based prior, three
// passes of partitioned annealing.
TrackerOptions WalkOptions(bool reinit) {
  TrackerOptions options;
  options.num_particles = 1000;
  options.seed = 3;
  options.partition_passes = 3;
  options.prior.type = "example";
  options.prior.model_path = (testing::SourceDir() / "priors" / "example_based.h5").string();
  io::LoadMotionPriorModel(&options.prior);
  options.likelihood.cues = {{"edge", 1.0}, {"ridge", 1.0}, {"flow", 1.0}};
  options.likelihood.model = std::make_shared<const likelihood::LikelihoodModel>(
      io::ReadLikelihoodModel(testing::SourceDir() / "models" / "likelihood" / "default.h5"));
  options.reinit.mode = reinit ? reinit::ReinitMode::kAuto : reinit::ReinitMode::kOff;
  return options;
}

struct ArmRun {
  std::vector<double> error_mm;  // mean root-relative 3D error of the right elbow and wrist
  std::vector<Eigen::VectorXd> poses;
  std::vector<reinit::ReinitEvent> events;
};

// Tracks `frames` frames of the walk from the true first pose with the right
// shoulder abducted by 90 degrees more (the arm held out sideways).
ArmRun TrackWithArmOff(bool reinit, int frames = kFrames) {
  const auto& scene = Scene();
  Tracker tracker(scene.model, scene.camera, WalkOptions(reinit));
  body::BodyPose start = scene.poses[0];
  start.mutable_values()[scene.model->RequireDof("right_shoulder_abduction")] += 1.5708;
  tracker.Initialize(start);
  const int pelvis = body::JointIndex("pelvis");
  ArmRun run;
  for (int t = 0; t < frames; ++t) {
    const StepResult r = tracker.Step(scene.frames[t]);
    const auto& joints = r.estimate.mean_joints;
    const auto& truth = scene.joints[t];
    const auto off = [&](const char* name) {
      const int j = body::JointIndex(name);
      return ((joints.col(j) - joints.col(pelvis)) - (truth.col(j) - truth.col(pelvis))).norm();
    };
    run.error_mm.push_back(0.5 * (off("right_elbow") + off("right_wrist")));
    run.poses.push_back(r.estimate.mean_pose);
    run.events.insert(run.events.end(), r.reinit_events.begin(), r.reinit_events.end());
  }
  return run;
}

// Recovered: from frame 3 on, the arm within 80 mm (the target for
// elbows and wrists; about a forearm's width at this distance). The k-of-n
// rule needs 2 lost frames, so frame 1 is the first a search can run; 3
// allows one more. Measured: 13 mm at frame 1, at most 57 mm after. Without
// the stage the example prior pulls the arm back by itself, but slowly
// (540 mm at frame 1, 219 mm at frame 15, below 80 mm only from frame 34).
TEST(Reinit, FindsAnArmStarted90DegreesOffWhichStaysLostWithout) {
  const ArmRun with = TrackWithArmOff(true);
  const ArmRun without = TrackWithArmOff(false);
  for (int t = 0; t < kFrames; ++t)
    std::printf("frame %2d: right arm %.0f mm with re-initialisation, %.0f mm without\n", t,
                with.error_mm[t], without.error_mm[t]);
  for (const reinit::ReinitEvent& e : with.events)
    std::printf("search at frame %lld, %s: P(lost) %.2f, log ratio %.1f -> %.1f, %lld "
                "evaluations, %d injected\n",
                static_cast<long long>(e.frame), e.chain.c_str(), e.probability, e.score_before,
                e.score_after, static_cast<long long>(e.evaluations), e.injected);
  ASSERT_FALSE(with.events.empty());
  EXPECT_EQ(with.events.front().chain, "right_arm");
  EXPECT_LE(with.events.front().frame, 2);
  EXPECT_GT(with.events.front().injected, 0);
  for (int t = 3; t < kFrames; ++t) EXPECT_LT(with.error_mm[t], 80.0) << "frame " << t;
  EXPECT_TRUE(without.events.empty());
  for (int t = 1; t <= 15; ++t) EXPECT_GT(without.error_mm[t], 150.0) << "frame " << t;
}

// The stage's searches run their costs in parallel: the track is the same
// bits for 1 and 2 threads.
TEST(Reinit, ResultsAreBitIdenticalForAnyThreadCount) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const ArmRun one = TrackWithArmOff(true, 4);
  omp_set_num_threads(2);
  const ArmRun two = TrackWithArmOff(true, 4);
  omp_set_num_threads(threads);
  ASSERT_FALSE(one.events.empty());
  ASSERT_EQ(one.events.size(), two.events.size());
  for (std::size_t k = 0; k < one.events.size(); ++k) {
    EXPECT_EQ(one.events[k].score_after, two.events[k].score_after);
    EXPECT_EQ(one.events[k].evaluations, two.events[k].evaluations);
  }
  for (std::size_t t = 0; t < one.poses.size(); ++t) EXPECT_EQ(one.poses[t], two.poses[t]) << t;
}

}  // namespace
}  // namespace conetrack::tracker
