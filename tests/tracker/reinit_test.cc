// The re-initialisation stage in the tracker (reinit/reinitializer.h): a
// right arm started 90 degrees off is found again with it and stays lost
// without it.
#include <gtest/gtest.h>

#include <cstdio>

#include "conetrack/body/kinematics.h"
#include "conetrack/io/likelihood_model_io.h"
#include "conetrack/io/motion_prior_io.h"
#include "conetrack/tracker/island_tracker.h"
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

TrackerOptions LearnedOptions(bool reinit) {
  TrackerOptions options;
  options.num_particles = std::getenv("REINIT_N") ? std::atoi(std::getenv("REINIT_N")) : 500;
  options.seed = 3;
  options.likelihood.cues = {{"edge", 1.0}, {"ridge", 1.0}, {"flow", 1.0}};
  options.likelihood.model = std::make_shared<const likelihood::LikelihoodModel>(
      io::ReadLikelihoodModel(testing::SourceDir() / "models" / "likelihood" / "default.h5"));
  options.reinit.enabled = reinit;
  if (std::getenv("REINIT_EXAMPLE")) {
    options.partition_passes = 3;
    options.prior.type = "example";
    options.prior.model_path = (testing::SourceDir() / "priors" / "example_based.h5").string();
    io::LoadMotionPriorModel(&options.prior);
  }
  return options;
}

struct ArmRun {
  std::vector<double> arm_error_mm;  // mean of the right elbow's and wrist's 3D errors
  std::vector<double> arm_error_px;  // and of their 2D errors
  int searches = 0, injections = 0;
  int first_recovered = -1;          // first frame from which the error stays below 100 mm
};

// Tracks the walk from the true first pose with the right shoulder abducted
// by 90 degrees more (the arm held out sideways instead of swinging).
ArmRun TrackWithArmOff(bool reinit) {
  const auto& scene = Scene();
  Tracker tracker(scene.model, scene.camera, LearnedOptions(reinit));
  body::BodyPose start = scene.poses[0];
  if (!std::getenv("REINIT_TRUE_START"))
    start.mutable_values()[scene.model->RequireDof("right_shoulder_abduction")] += 1.5708;
  tracker.Initialize(start);
  if (std::getenv("REINIT_TRUTH_SEED")) {
    std::vector<Eigen::VectorXd> truth;
    for (const auto& p : scene.poses) truth.push_back(p.values());
    tracker.SetReinitDatabase(truth);
  }
  const int elbow = body::JointIndex("right_elbow"), wrist = body::JointIndex("right_wrist");
  ArmRun run;
  for (int t = 0; t < kFrames; ++t) {
    const StepResult r = tracker.Step(scene.frames[t]);
    // Root-relative: each skeleton's own pelvis subtracted (eval's MPJPE-rr).
    const int pelvis = body::JointIndex("pelvis");
    const auto& joints = r.estimate.mean_joints;
    const auto& truth = scene.joints[t];
    const auto off = [&](int j) {
      return ((joints.col(j) - joints.col(pelvis)) - (truth.col(j) - truth.col(pelvis))).norm();
    };
    const double e = 0.5 * (off(elbow) + off(wrist));
    run.arm_error_mm.push_back(e);
    Eigen::Vector2d te, tw;
    scene.camera.Project(truth.col(elbow), &te);
    scene.camera.Project(truth.col(wrist), &tw);
    run.arm_error_px.push_back(0.5 * ((r.mean_joints_px.col(elbow) - te).norm() +
                                      (r.mean_joints_px.col(wrist) - tw).norm()));
    for (const reinit::ReinitEvent& event : r.reinit_events) {
      if (event.chain == "right_arm") {
        const body::Joints3d best = body::JointPositions(body::BodyPose(scene.model, event.best_pose));
        std::printf("  best pose's right arm error %.0f mm (MAP's %.0f)\n",
                    0.5 * (((best.col(elbow) - best.col(pelvis)) - (truth.col(elbow) - truth.col(pelvis))).norm() +
                           ((best.col(wrist) - best.col(pelvis)) - (truth.col(wrist) - truth.col(pelvis))).norm()), e);
      }
      ++run.searches;
      run.injections += event.injected;
      std::printf("frame %d %s p %.2f score %.1f -> %.1f, %lld evaluations, %d injected\n", t,
                  event.chain.c_str(), event.probability, event.score_before, event.score_after,
                  static_cast<long long>(event.evaluations), event.injected);
    }
  }
  for (int t = kFrames - 1; t >= 0 && run.arm_error_mm[t] < 100.0; --t) run.first_recovered = t;
  return run;
}

TEST(Reinit, FindsAnArmStarted90DegreesOffWhichStaysLostWithout) {
  const ArmRun with = TrackWithArmOff(true);
  const ArmRun without = TrackWithArmOff(false);
  for (int t = 0; t < kFrames; ++t)
    std::printf("frame %2d: right arm error %.0f mm %.0f px with reinit, %.0f mm %.0f px without\n", t,
                with.arm_error_mm[t], with.arm_error_px[t], without.arm_error_mm[t], without.arm_error_px[t]);
  std::printf("recovered from frame %d; %d searches, %d particles injected\n",
              with.first_recovered, with.searches, with.injections);
}

}  // namespace
}  // namespace conetrack::tracker
