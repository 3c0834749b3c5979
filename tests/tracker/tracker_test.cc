#include "conetrack/tracker/tracker.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <array>
#include <algorithm>
#include <map>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "conetrack/body/kinematics.h"
#include "conetrack/camera/joint_projection.h"
#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/core/random.h"
#include "conetrack/eval/metrics.h"
#include "conetrack/io/likelihood_model_io.h"
#include "conetrack/io/motion_prior_io.h"
#include "conetrack/likelihood/flow_cue.h"
#include "conetrack/tracker/island_tracker.h"
#include "testing/testing.h"
#include "testing/walking_scene.h"

namespace conetrack::tracker {
namespace {

constexpr int kFrames = 60;

const testing::WalkingScene& Scene() {
  static const testing::WalkingScene scene = testing::MakeWalkingScene(kFrames);
  return scene;
}

struct Track {
  std::vector<body::Joints3d> joints;
  std::vector<Eigen::Matrix<double, 2, body::kNumJoints>> joints_px;
  std::vector<Eigen::VectorXd> poses;
  std::vector<double> ess;
  std::vector<double> final_beta;
  double mean_samples = 0;
};

// Tracks the scene with options.islands filters (island_tracker.h; one island
// is exactly a Tracker) of `model` (default: the scene's, without hands and feet).
Track RunTracker(const TrackerOptions& options, int frames = kFrames,
                 std::shared_ptr<const body::BodyModel> model = nullptr) {
  const auto& scene = Scene();
  if (!model) model = scene.model;
  IslandTracker tracker(model, scene.camera, options);
  // The true first pose, and the velocity of the first two frames.
  const body::BodyPose first(model, scene.poses[0].values());
  const body::BodyPose second(model, scene.poses[1].values());
  tracker.Initialize(first.Plus(-second.Minus(first)), first);
  Track track;
  for (int t = 0; t < frames; ++t) {
    const StepResult r = tracker.Step(scene.frames[t]);
    track.joints.push_back(r.estimate.mean_joints);
    track.joints_px.push_back(r.mean_joints_px);
    track.poses.push_back(r.estimate.mean_pose);
    track.ess.push_back(r.estimate.ess);
    track.final_beta.push_back(r.final_beta);
    track.mean_samples += r.mean_samples / frames;
  }
  return track;
}

// Means over the frames of eval's root-relative MPJPE (mm) and 2D joint
// error (px) against the scene's truth.
struct MeanErrors {
  double root_relative_mm = 0;
  double error_2d_px = 0;
};
MeanErrors ErrorsOf(const Track& track) {
  const auto& scene = Scene();
  MeanErrors mean;
  const double n = static_cast<double>(track.joints.size());
  for (std::size_t t = 0; t < track.joints.size(); ++t) {
    camera::Joints2d truth_px;
    for (int j = 0; j < body::kNumJoints; ++j) {
      Eigen::Vector2d px;
      EXPECT_TRUE(scene.camera.Project(scene.joints[t].col(j), &px));
      truth_px.col(j) = px;
    }
    const eval::FrameErrors e = eval::ComputeFrameErrors(
        static_cast<int64_t>(t), track.joints[t], scene.joints[t], track.joints_px[t], truth_px,
        eval::MetricsOptions{});
    mean.root_relative_mm += e.mpjpe_root_relative_mm / n;
    mean.error_2d_px += e.error_2d_px / n;
  }
  return mean;
}

TrackerOptions TestOptions() {
  TrackerOptions options;
  options.num_particles = 300;
  options.seed = 11;
  return options;
}

// The image evidence fixes the projection: tracked from the true first pose
// and velocity, the edge likelihood keeps the 15 joints' mean 2D error (px)
// within 25 px (measured 11.9 px at seed 11; 11-22 px over seeds 11-15), and
// the prior alone drifts to at least twice that (34.5-35.9 px). 25 px is
// about a limb's width in this view: a tracker whose limbs leave their image
// limbs exceeds it.
TEST(Tracker, EdgeLikelihoodKeepsTheProjectionAndThePriorAloneDrifts) {
  const Track with = RunTracker(TestOptions());
  TrackerOptions off = TestOptions();
  off.likelihood.cues.clear();
  const Track without = RunTracker(off);
  const double error_with = ErrorsOf(with).error_2d_px;
  const double error_without = ErrorsOf(without).error_2d_px;
  std::printf("2D joint error: likelihood on %.1f px, off %.1f px; %.0f samples/eval\n",
              error_with, error_without, with.mean_samples);
  EXPECT_LT(error_with, 25.0);
  EXPECT_GE(error_without, 2.0 * error_with);
  EXPECT_GT(with.mean_samples, 100);
}

// The tracking issue's acceptance test in 3D, with the settings the README
// gives for it ("Tracking accuracy"): the body with hands and feet (the
// rendered walker has them), the example-based prior and the learned edge,
// ridge and flow likelihood shipped in the tree, 1,000 particles, 3
// annealing passes, and 5 independent islands averaged (island_tracker.h).
// With the likelihood on, mean root-relative MPJPE below 35 mm; with the
// prior alone (same prior, same islands, no cue) at least twice as large.
// Measured on this scene, seeds 11-20: 25.30-28.71 mm tracked (26.65 at
// seed 11), 59.26-59.85 mm prior alone, ratios 2.07-2.36. 35 mm is under an
// upper arm's radius (40-50 mm): a track whose limbs leave the place of their
// true cones exceeds it. Why the islands: one filter settles on one of the
// depth modes the edges leave open, and its error changes from seed to seed
// (29.39-36.49 mm, ratios 1.64-2.04, on seeds 11-20 with one island). With
// the placeholder edge and the constant-velocity prior (300 particles,
// default options) the 3D error is not even below the prior alone's (seeds
// 11-15: 73.6-154.8 mm against 90.3-93.6): the edges fix the joints'
// projections (the 2D test above) but hardly their depth.
TrackerOptions Tracking3dOptions() {
  TrackerOptions options = TestOptions();
  options.num_particles = 1000;
  options.partition_passes = 3;
  options.islands = 5;
  options.prior.type = "example";
  options.prior.model_path = (testing::SourceDir() / "priors" / "example_based.h5").string();
  io::LoadMotionPriorModel(&options.prior);
  options.likelihood.cues = {{"edge", 1.0}, {"ridge", 1.0}, {"flow", 1.0}};
  options.likelihood.model = std::make_shared<const likelihood::LikelihoodModel>(
      io::ReadLikelihoodModel(testing::SourceDir() / "models" / "likelihood" / "default.h5"));
  return options;
}

TEST(Tracker, LearnedLikelihoodTracksTheWalkIn3dAndThePriorAloneIsTwiceAsFar) {
  const auto& body = Scene().render_model;  // with hands and feet
  const Track with = RunTracker(Tracking3dOptions(), kFrames, body);
  TrackerOptions off = Tracking3dOptions();
  off.likelihood.cues.clear();
  const Track without = RunTracker(off, kFrames, body);
  const double error_with = ErrorsOf(with).root_relative_mm;
  const double error_without = ErrorsOf(without).root_relative_mm;
  std::printf(
      "root-relative MPJPE: likelihood on %.2f mm, prior alone %.2f mm (ratio %.2f); "
      "2D %.2f px against %.2f px\n",
      error_with, error_without, error_without / error_with, ErrorsOf(with).error_2d_px,
      ErrorsOf(without).error_2d_px);
  EXPECT_LT(error_with, 35.0);
  EXPECT_GE(error_without, 2.0 * error_with);
}

TEST(Tracker, ResultsAreBitIdenticalForAnyThreadCount) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const Track one = RunTracker(TestOptions(), 8);
  omp_set_num_threads(2);
  const Track two = RunTracker(TestOptions(), 8);
  omp_set_num_threads(3);
  const Track three = RunTracker(TestOptions(), 8);
  omp_set_num_threads(saved);
  for (int t = 0; t < 8; ++t) {
    EXPECT_EQ(one.poses[t], two.poses[t]) << "frame " << t;
    EXPECT_EQ(one.poses[t], three.poses[t]) << "frame " << t;
    EXPECT_EQ(one.ess[t], two.ess[t]);
  }
}

// Copies of a resampled particle are scored once per layer
// (StepResult::computed_evaluations): on frames with layers many are copies,
// and every particle's log-likelihood of the last Step is exactly that of its
// own projected body.
TEST(Tracker, CopiesOfAParticleGetItsScore) {
  const auto& scene = Scene();
  Tracker tracker(scene.model, scene.camera, TestOptions());
  tracker.Initialize(scene.poses[0]);
  tracker.Step(scene.frames[0]);
  for (int t = 1; t < 3; ++t) {
    const StepResult r = tracker.Step(scene.frames[t]);
    const image::FeatureOptions features_options = [&] {
      image::FeatureOptions o;
      o.sigmas = tracker.options().feature_sigmas;
      o.roi = r.roi;
      return o;
    }();
    const image::FrameFeatures features =
        image::ComputeFrameFeatures(ToGrey(scene.frames[t]), features_options);
    EXPECT_EQ(r.evaluations, 300 * tracker.LayersPerFrame());
    // Pass 1's six layers and the first of pass 0 diffuse or propagate: all
    // computed; pass 0's five others and the final weighting: copies found.
    EXPECT_GE(r.computed_evaluations, 7 * 300);
    EXPECT_LT(r.computed_evaluations, r.evaluations - 300);
    int mismatches = 0;
    for (int i = 0; i < 300; ++i) {
      const double own = tracker.likelihood().LogLikelihood(
          likelihood::CueContext{scene.camera, tracker.projected(i), nullptr, features});
      mismatches += own != tracker.log_likelihoods()[i];
    }
    EXPECT_EQ(mismatches, 0) << "frame " << t;
  }
}

// The ground-contact factor (ground_contact.h) is the untempered factor of
// every score that moves the feet: after the final weighting a particle's
// log-likelihood is the likelihood's and its factor log g of its lower ankle
// above the start pose's.
TEST(Tracker, GroundContactFactorIsEveryParticlesUntemperedFactor) {
  const auto& scene = Scene();
  TrackerOptions options = TestOptions();
  options.ground.enabled = true;
  options.ground.sigma_above_mm = 30;
  Tracker tracker(scene.model, scene.camera, options);
  tracker.Initialize(scene.poses[0]);
  const double floor = LowestAnkleZ(body::JointPositions(scene.poses[0]));
  tracker.Step(scene.frames[0]);
  const StepResult r = tracker.Step(scene.frames[1]);
  image::FeatureOptions features_options;
  features_options.sigmas = tracker.options().feature_sigmas;
  features_options.roi = r.roi;
  const image::FrameFeatures features =
      image::ComputeFrameFeatures(ToGrey(scene.frames[1]), features_options);
  int mismatches = 0, off_floor = 0;
  for (int i = 0; i < 300; ++i) {
    const camera::ProjectedBody& body = tracker.projected(i);
    const double factor = GroundLogFactor(body.joints_in_world, floor, options.ground);
    off_floor += factor < -1e-6;
    const double own = tracker.likelihood().LogLikelihood(
        likelihood::CueContext{scene.camera, body, nullptr, features});
    mismatches += own != tracker.log_likelihoods()[i];
    mismatches += factor != tracker.filter().log_factors()[i];
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(off_floor, 0);  // the factor is not 0 everywhere: the check means something
}

// The factor moves the track: with the floor given 150 mm above or below
// the start pose's ankles and a tight spread, the tracked lower ankle follows
// it, where without the factor it stays near the true one.
TEST(Tracker, GroundContactFactorPullsTheAnklesToTheFloor) {
  const auto& scene = Scene();
  constexpr int kFramesTracked = 15;
  const double start_floor = LowestAnkleZ(body::JointPositions(scene.poses[0]));
  const auto lower_ankle = [&](double floor_offset) {
    TrackerOptions options = TestOptions();
    options.ground.enabled = std::isfinite(floor_offset);
    options.ground.floor_mm = start_floor + (options.ground.enabled ? floor_offset : 0.0);
    options.ground.sigma_above_mm = options.ground.sigma_below_mm = 10;
    double sum = 0;
    for (const body::Joints3d& j : RunTracker(options, kFramesTracked).joints)
      sum += LowestAnkleZ(j) / kFramesTracked;
    return sum;
  };
  double truth = 0;
  for (int t = 0; t < kFramesTracked; ++t)
    truth += LowestAnkleZ(body::JointPositions(scene.poses[t])) / kFramesTracked;
  const double without = lower_ankle(std::numeric_limits<double>::quiet_NaN()),
               up = lower_ankle(150), down = lower_ankle(-150);
  // Measured at seed 11: truth 125.7, without 143.6, up 262.0, down 45.6 mm.
  EXPECT_LT(std::abs(without - truth), 50.0) << without << " vs truth " << truth;
  EXPECT_GT(up, without + 75.0) << up << " vs " << without;
  EXPECT_LT(down, without - 50.0) << down << " vs " << without;
}

// The flow statistics of the walk at pyramid levels 0 and 1, learned from
// frames 30-44 (not those the tests below track): on = the motion-
// compensated differences with the true previous body, off = with the true
// previous body displaced sideways by 200 mm.
std::shared_ptr<const likelihood::LikelihoodModel> FlowModel() {
  static const std::shared_ptr<const likelihood::LikelihoodModel> model = [] {
    const auto& scene = Scene();
    likelihood::BinOptions bins;
    bins.min_response = -255;
    bins.max_response = 255;
    const std::vector<double> edges = likelihood::MakeBinEdges(bins);
    auto flat = std::make_shared<likelihood::LikelihoodModel>();
    for (int l = 0; l < 2; ++l)
      flat->histograms.push_back(likelihood::LearnHistogram("flow", l, edges, {0.0f}, {0.0f},
                                                            likelihood::SmoothingOptions{}));
    const likelihood::FlowCue sampler(likelihood::FlowCueOptions{}, flat);
    auto grey = [&](int t) {
      cv::Mat g;
      cv::cvtColor(scene.frames[t], g, cv::COLOR_BGR2GRAY);
      return g;
    };
    auto project = [&](const body::BodyPose& pose) {
      return camera::ProjectBody(scene.camera, *scene.model, body::ForwardKinematics(pose));
    };
    std::vector<std::vector<float>> on(2), off(2);
    const Eigen::Vector3d side = scene.camera.cam_from_world().linear().row(0).transpose();
    for (int t = 30; t < 45; ++t) {
      image::FeatureOptions options;
      options.second_order = false;
      sampler.AddFeatureNeeds(&options);
      image::FrameFeatures features = image::ComputeFrameFeatures(grey(t), options);
      features.previous_levels = image::GreyPyramid(grey(t - 1), 2, options.pyramid_sigma);
      const camera::ProjectedBody body = project(scene.poses[t]);
      const camera::ProjectedBody previous = project(scene.poses[t - 1]);
      auto append = [](const std::vector<std::vector<float>>& from,
                       std::vector<std::vector<float>>* to) {
        for (int l = 0; l < 2; ++l) (*to)[l].insert((*to)[l].end(), from[l].begin(), from[l].end());
      };
      append(sampler.Responses({scene.camera, body, &previous, features}), &on);
      for (double sign : {-1.0, 1.0}) {
        body::BodyPose moved = scene.poses[t - 1];
        const auto& dofs = moved.model().global_translation_dofs();
        for (int k = 0; k < 3; ++k) moved.mutable_values()[dofs[k]] += sign * 200.0 * side[k];
        const camera::ProjectedBody wrong = project(moved);
        append(sampler.Responses({scene.camera, body, &wrong, features}), &off);
      }
    }
    auto learned = std::make_shared<likelihood::LikelihoodModel>();
    for (int l = 0; l < 2; ++l)
      learned->histograms.push_back(
          likelihood::LearnHistogram("flow", l, edges, on[l], off[l], likelihood::SmoothingOptions{}));
    return std::shared_ptr<const likelihood::LikelihoodModel>(learned);
  }();
  return model;
}

TrackerOptions FlowOptions() {
  TrackerOptions options = TestOptions();
  options.likelihood.cues = {{"flow", 1.0}};
  options.likelihood.model = FlowModel();
  return options;
}

// The flow cue alone (each particle's previous body its ancestor's, so that
// the motion from there to the particle's pose is what is compensated) keeps
// the tracker on the walk over 15 frames clearly better than the prior alone
// from the same start, seed and particles: mean 2D joint error measured
// 5.0 px at seed 11 (3.8-7.9 px over seeds 11-15), the prior alone 13.9-14.2
// px. (Previous bodies of other particles, which are close to each other,
// would track about as well: the tests below check the ancestry exactly.)
TEST(Tracker, FlowLikelihoodAloneTracksBetterThanThePrior) {
  constexpr int kFlowFrames = 15;
  const Track with = RunTracker(FlowOptions(), kFlowFrames);
  TrackerOptions off = TestOptions();
  off.likelihood.cues.clear();
  const Track without = RunTracker(off, kFlowFrames);
  const double error_with = ErrorsOf(with).error_2d_px;
  const double error_without = ErrorsOf(without).error_2d_px;
  std::printf("2D joint error over %d frames: flow %.1f px, prior only %.1f px; %.0f samples/eval\n",
              kFlowFrames, error_with, error_without, with.mean_samples);
  EXPECT_LT(error_with, 0.75 * error_without);
  EXPECT_GT(with.mean_samples, 100);
}

TEST(Tracker, FlowResultsAreBitIdenticalForAnyThreadCount) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const Track one = RunTracker(FlowOptions(), 6);
  omp_set_num_threads(2);
  const Track two = RunTracker(FlowOptions(), 6);
  omp_set_num_threads(saved);
  for (int t = 0; t < 6; ++t) {
    EXPECT_EQ(one.poses[t], two.poses[t]) << "frame " << t;
    EXPECT_EQ(one.ess[t], two.ess[t]);
  }
}

// Plain SIR (no layers): particle i of frame t + 1 was propagated from
// particle i after frame t's final resampling, so its previous body is that
// particle's projection, bit for bit; and every particle's log-likelihood is
// the flow cue's score with that previous body. On the first frame there is
// none.
TEST(Tracker, PreviousBodyIsTheAncestorsAfterTheFinalResampling) {
  const auto& scene = Scene();
  TrackerOptions options = FlowOptions();
  options.partition_passes = 0;
  Tracker tracker(scene.model, scene.camera, options);
  tracker.Initialize(scene.poses[0].Plus(-scene.poses[1].Minus(scene.poses[0])), scene.poses[0]);
  tracker.Step(scene.frames[0]);
  EXPECT_EQ(tracker.previous_body(0), nullptr);
  int resampled = 0;
  for (int t = 1; t < 5; ++t) {
    const Eigen::MatrixXd ancestors = tracker.particles().poses;  // after t - 1's resampling
    const StepResult r = tracker.Step(scene.frames[t]);
    resampled += r.resampled;
    int mismatches = 0;
    for (int i = 0; i < options.num_particles; ++i) {
      const camera::ProjectedBody* previous = tracker.previous_body(i);
      ASSERT_NE(previous, nullptr);
      std::vector<Eigen::Isometry3d> expected;
      body::ForwardKinematics(*scene.model, ancestors.col(i), &expected);
      ASSERT_EQ(previous->world_from_part.size(), expected.size());
      for (std::size_t p = 0; p < expected.size(); ++p)
        mismatches += previous->world_from_part[p].matrix() != expected[p].matrix();
    }
    EXPECT_EQ(mismatches, 0) << "frame " << t;
  }
  EXPECT_GT(resampled, 1);  // the final selection reorders the particles
}

// Through the partitioned layers: with no final resampling (ESS threshold
// 0) the particles of projected(i) are those of particles(), and each one's
// root translation velocity is a tag of its lineage: the layers' diffusion
// moves poses only (ConstantVelocity::Diffuse; the translation is
// unbounded, so no limit flips it), so it is the velocity its ancestor a
// (after frame t - 1) was given by Propagate with particle a's stream of
// frame t. The previous body must be that ancestor's, bit for bit.
TEST(Tracker, PreviousBodyIsTheAncestorsThroughThePartitionedLayers) {
  const auto& scene = Scene();
  TrackerOptions options = FlowOptions();
  options.resampling.ess_threshold = 0;
  Tracker tracker(scene.model, scene.camera, options);
  tracker.Initialize(scene.poses[0].Plus(-scene.poses[1].Minus(scene.poses[0])), scene.poses[0]);
  tracker.Step(scene.frames[0]);
  const int n = options.num_particles, dofs = scene.model->NumDofs();
  const auto& translation = scene.model->global_translation_dofs();
  auto tag = [&](const Eigen::VectorXd& latent) {
    return Eigen::Vector3d(latent[dofs + translation[0]], latent[dofs + translation[1]],
                           latent[dofs + translation[2]]);
  };
  for (int t = 1; t < 4; ++t) {
    const filter::ParticleSet before = tracker.particles();
    std::map<std::array<double, 3>, int> ancestor_of_tag;
    for (int a = 0; a < n; ++a) {
      Rng rng(options.seed, {static_cast<uint64_t>(t), static_cast<uint64_t>(a), 0});
      const Eigen::Vector3d v = tag(tracker.motion_prior().Propagate(before.latent.col(a), rng));
      ancestor_of_tag[{v[0], v[1], v[2]}] = a;
    }
    ASSERT_EQ(static_cast<int>(ancestor_of_tag.size()), n);  // the tags are distinct
    const StepResult r = tracker.Step(scene.frames[t]);
    ASSERT_FALSE(r.resampled);
    int untagged = 0, mismatches = 0, moved = 0;
    std::vector<Eigen::Isometry3d> expected;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d v = tag(tracker.particles().latent.col(k));
      const auto found = ancestor_of_tag.find({v[0], v[1], v[2]});
      if (found == ancestor_of_tag.end()) {
        ++untagged;
        continue;
      }
      const int a = found->second;
      moved += a != k;
      body::ForwardKinematics(*scene.model, before.poses.col(a), &expected);
      const camera::ProjectedBody* previous = tracker.previous_body(k);
      ASSERT_NE(previous, nullptr);
      for (std::size_t p = 0; p < expected.size(); ++p)
        mismatches += previous->world_from_part[p].matrix() != expected[p].matrix();
    }
    EXPECT_EQ(untagged, 0) << "frame " << t;
    EXPECT_EQ(mismatches, 0) << "frame " << t;
    EXPECT_GT(moved, n / 2) << "frame " << t;  // the layers' selections reorder the particles
  }
}

// With the partitioned layers every particle's log-likelihood of the last
// Step is the likelihood of its own projected body with its previous body
// (copies of a particle within a layer share both), and frames after the
// first have one.
TEST(Tracker, FlowScoresAreThoseOfTheParticlesPreviousBodies) {
  const auto& scene = Scene();
  Tracker tracker(scene.model, scene.camera, FlowOptions());
  tracker.Initialize(scene.poses[0].Plus(-scene.poses[1].Minus(scene.poses[0])), scene.poses[0]);
  const StepResult first = tracker.Step(scene.frames[0]);
  EXPECT_EQ(first.mean_samples, 0.0);  // no previous frame: the flow cue scores nothing
  for (int t = 1; t < 4; ++t) {
    const StepResult r = tracker.Step(scene.frames[t]);
    EXPECT_GT(r.mean_samples, 100);
    image::FeatureOptions feature_options;
    feature_options.sigmas = tracker.options().feature_sigmas;
    feature_options.roi = r.roi;
    tracker.likelihood().AddFeatureNeeds(&feature_options);
    image::FrameFeatures features =
        image::ComputeFrameFeatures(ToGrey(scene.frames[t]), feature_options);
    features.previous_levels = image::GreyPyramid(ToGrey(scene.frames[t - 1]),
                                                  feature_options.pyramid_levels,
                                                  feature_options.pyramid_sigma);
    int mismatches = 0;
    for (int i = 0; i < tracker.particles().size(); ++i) {
      const double own = tracker.likelihood().LogLikelihood(likelihood::CueContext{
          scene.camera, tracker.projected(i), tracker.previous_body(i), features});
      mismatches += own != tracker.log_likelihoods()[i];
    }
    EXPECT_EQ(mismatches, 0) << "frame " << t;
  }
}

TEST(Tracker, FirstFrameEstimateIsTheInitialPose) {
  const auto& scene = Scene();
  Tracker tracker(scene.model, scene.camera, TestOptions());
  tracker.Initialize(scene.poses[0]);
  const StepResult r = tracker.Step(scene.frames[0]);
  EXPECT_LT((r.estimate.mean_pose - scene.poses[0].values()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(r.estimate.ess, 300, 1e-6);  // identical particles, identical weights
  EXPECT_FALSE(r.degenerate);
  EXPECT_GT(r.roi.area(), 0);
  EXPECT_LT(r.roi.area(), 640 * 480);
}

// The final weighting's temperature (TrackerOptions::final_survival): by
// default beta_f = 1 and the edge likelihood leaves few particles carrying
// the estimate (ESS < N / 2 on at least 8 of 10 frames); with a survival of
// 0.5 every frame keeps half of them, at a beta_f below 1 on as many.
TEST(Tracker, FinalSurvivalKeepsHalfOfTheParticles) {
  const Track plain = RunTracker(TestOptions(), 10);
  TrackerOptions options = TestOptions();
  options.final_survival = 0.5;
  const Track tempered = RunTracker(options, 10);
  int low_ess = 0, below_one = 0;
  for (int t = 0; t < 10; ++t) {
    EXPECT_EQ(plain.final_beta[t], 1.0) << "frame " << t;
    low_ess += plain.ess[t] < 0.5 * options.num_particles;
    EXPECT_GE(tempered.ess[t], 0.5 * options.num_particles * (1 - 1e-9)) << "frame " << t;
    EXPECT_GT(tempered.final_beta[t], 0.0) << "frame " << t;
    EXPECT_LE(tempered.final_beta[t], 1.0) << "frame " << t;
    below_one += tempered.final_beta[t] < 1.0;
  }
  EXPECT_GE(low_ess, 8);
  EXPECT_GE(below_one, 8);  // the tempered run's frames are other frames, but as peaked
}

TEST(Tracker, RejectsBadInput) {
  const auto& scene = Scene();
  TrackerOptions options = TestOptions();
  options.num_particles = 0;
  EXPECT_THROW(Tracker(scene.model, scene.camera, options), InputError);
  options = TestOptions();
  options.prior.type = "no-such-prior";
  EXPECT_THROW(Tracker(scene.model, scene.camera, options), InputError);
  for (double bad : {-0.1, 1.0}) {
    options = TestOptions();
    options.final_survival = bad;
    EXPECT_THROW(Tracker(scene.model, scene.camera, options), InputError) << bad;
  }
  Tracker tracker(scene.model, scene.camera, TestOptions());
  body::BodyPose outside = scene.poses[0];
  outside.Set("right_knee", 3.0);
  EXPECT_THROW(tracker.Initialize(outside), InputError);
  tracker.Initialize(scene.poses[0]);
  EXPECT_THROW(tracker.Step(cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(0))), InputError);
  EXPECT_THROW(tracker.Step(cv::Mat(480, 640, CV_32FC1, cv::Scalar::all(0))), InputError);
}

// The filter's extension point (filter/particle_filter.h) in the tracker: a
// stage that injects the true pose of frame 3 into the ten particles of
// lowest likelihood, with the MAP particle's ancestor. Each injected particle
// gets its own projected body (the true pose's, bit for bit), the MAP
// particle's previous body, and the likelihood of the two under the flow
// cue; the final weights are normalised over all particles and the truth
// outweighs the median particle.
class InjectTruth final : public filter::ExtensionStage {
 public:
  InjectTruth(const Tracker& tracker, body::BodyPose truth, int frame)
      : tracker_(tracker), truth_(std::move(truth)), frame_(frame) {}
  std::string_view Name() const override { return "inject-truth"; }
  void Run(filter::ParticleFilter& filter) override {
    if (filter.frame() != frame_) return;
    const Eigen::VectorXd& ll = filter.log_likelihoods();
    std::vector<int> order(ll.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return ll[a] < ll[b]; });
    ancestor = order.back();
    ancestor_previous = tracker_.previous_body(ancestor);
    Rng rng(1, {2, 3});
    const Eigen::VectorXd latent = tracker_.motion_prior().Init(truth_, rng);
    std::vector<filter::Injection> injections;
    for (int k = 0; k < 10; ++k) {
      injections.push_back({order[k], latent, ancestor});
      injected.push_back(order[k]);
    }
    filter.Inject(injections);
  }
  std::vector<int> injected;
  int ancestor = -1;
  const camera::ProjectedBody* ancestor_previous = nullptr;

 private:
  const Tracker& tracker_;
  body::BodyPose truth_;
  int frame_;
};

TEST(Tracker, AnExtensionStageInjectsParticlesWithTheirBodiesAncestorsAndWeights) {
  const auto& scene = Scene();
  TrackerOptions options = FlowOptions();
  options.likelihood.cues = {{"edge", 1.0}, {"flow", 1.0}};
  options.likelihood.model = std::make_shared<const likelihood::LikelihoodModel>(
      io::ReadLikelihoodModel(testing::SourceDir() / "models" / "likelihood" / "default.h5"));
  options.resampling.ess_threshold = 0;  // the final weights stay to be read
  Tracker tracker(scene.model, scene.camera, options);
  auto stage = std::make_unique<InjectTruth>(tracker, scene.poses[3], 3);
  InjectTruth& inject = *stage;
  tracker.AddStage(std::move(stage));
  tracker.Initialize(scene.poses[0].Plus(-scene.poses[1].Minus(scene.poses[0])), scene.poses[0]);
  StepResult r;
  for (int t = 0; t <= 3; ++t) r = tracker.Step(scene.frames[t]);
  ASSERT_EQ(inject.injected.size(), 10u);
  EXPECT_EQ(r.injected, 10);
  EXPECT_EQ(r.evaluations, options.num_particles * tracker.LayersPerFrame() + 10);
  ASSERT_NE(inject.ancestor_previous, nullptr);

  image::FeatureOptions feature_options;
  feature_options.sigmas = tracker.options().feature_sigmas;
  feature_options.roi = r.roi;
  tracker.likelihood().AddFeatureNeeds(&feature_options);
  image::FrameFeatures features = image::ComputeFrameFeatures(ToGrey(scene.frames[3]), feature_options);
  features.previous_levels = image::GreyPyramid(
      ToGrey(scene.frames[2]), feature_options.pyramid_levels, feature_options.pyramid_sigma);
  const camera::ProjectedBody truth_body = [&] {
    std::vector<Eigen::Isometry3d> world_from_part;
    body::ForwardKinematics(*scene.model, scene.poses[3].values(), &world_from_part);
    return camera::ProjectBody(scene.camera, *scene.model, world_from_part);
  }();
  std::vector<const camera::ProjectedBody*> bodies;
  for (const int i : inject.injected) {
    EXPECT_EQ(Eigen::VectorXd(tracker.particles().poses.col(i)), scene.poses[3].values());
    const camera::ProjectedBody& body = tracker.projected(i);
    bodies.push_back(&body);
    for (int p = 0; p < scene.model->NumParts(); ++p) {
      EXPECT_EQ(body.world_from_part[p].matrix(), truth_body.world_from_part[p].matrix());
      EXPECT_EQ(body.parts[p].bbox.min(), truth_body.parts[p].bbox.min());
    }
    EXPECT_EQ(tracker.previous_body(i), inject.ancestor_previous) << i;
    const double own = tracker.likelihood().LogLikelihood(likelihood::CueContext{
        scene.camera, body, inject.ancestor_previous, features});
    EXPECT_EQ(own, tracker.log_likelihoods()[i]) << i;
  }
  // Ten slots of their own, none shared with another particle.
  for (int j = 0; j < tracker.particles().size(); ++j) {
    for (size_t k = 0; k < bodies.size(); ++k) {
      if (j == inject.injected[k]) continue;
      EXPECT_NE(&tracker.projected(j), bodies[k]);
    }
  }
  const Eigen::VectorXd& w = tracker.particles().log_weights;
  EXPECT_NEAR(std::exp(LogSumExp(w)), 1.0, 1e-9);
  std::vector<double> sorted(w.data(), w.data() + w.size());
  std::sort(sorted.begin(), sorted.end());
  EXPECT_GT(w[inject.injected[0]], sorted[sorted.size() / 2]);
}

}  // namespace
}  // namespace conetrack::tracker
