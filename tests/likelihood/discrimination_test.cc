#include "conetrack/likelihood/discrimination.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <set>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/error.h"
#include "conetrack/likelihood/cue_panel.h"
#include "testing/walking_scene.h"

namespace conetrack::likelihood {
namespace {

constexpr int kFrames = 4;

const testing::WalkingScene& Scene() {
  static const testing::WalkingScene scene = testing::MakeWalkingScene(kFrames);
  return scene;
}

// Edge (1, 2, 4), ridge (2, 4, 8) and flow (levels 0, 1) histograms learned
// from normal draws: strong edges, bright ridges and small differences on
// the body, weak ones off it.
std::shared_ptr<const LikelihoodModel> Model(bool with_flow = true) {
  TrainingSamples s;
  Rng rng(3);
  s.edge_on.assign(3, {});
  s.edge_off.assign(3, {});
  s.ridge_on.assign(3, {});
  s.ridge_off.assign(3, {});
  if (with_flow) {
    s.flow_on.assign(2, {});
    s.flow_off_wrong_motion.assign(2, {});
  }
  for (int i = 0; i < 5000; ++i) {
    for (int k = 0; k < 3; ++k) {
      s.edge_on[k].push_back(static_cast<float>(std::abs(rng.Normal(0, 30))));
      s.edge_off[k].push_back(static_cast<float>(std::abs(rng.Normal(0, 4))));
      s.ridge_on[k].push_back(static_cast<float>(rng.Normal(10, 10)));
      s.ridge_off[k].push_back(static_cast<float>(rng.Normal(0, 5)));
    }
    for (size_t l = 0; l < s.flow_on.size(); ++l) {
      s.flow_on[l].push_back(static_cast<float>(rng.Normal(0, 3)));
      s.flow_off_wrong_motion[l].push_back(static_cast<float>(rng.Normal(0, 30)));
    }
  }
  return std::make_shared<const LikelihoodModel>(
      LearnModel(s, {1, 2, 4}, {2, 4, 8}, LearnOptions()));
}

cv::Mat Grey(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

// Frame t's features for the panel, with frame t - 1's pyramid.
image::FrameFeatures FrameFeaturesOf(const CuePanel& panel, int t) {
  image::FrameFeatures f = image::ComputeFrameFeatures(Grey(Scene().frames[t]), panel.features());
  f.previous_levels = image::ComputeFrameFeatures(Grey(Scene().frames[t - 1]), panel.features()).levels;
  return f;
}

TEST(CuePanel, NeedsEdgeRidgeAndFlowAndReadsTheModelsScales) {
  try {
    CuePanel panel(Model(false), "edges_only.h5");
    FAIL() << "a model without flow";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("edges_only.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("flow"), std::string::npos) << e.what();
  }
  const CuePanel panel(Model(), "m.h5");
  EXPECT_EQ(CuePanel::Names().size(), 6u);
  EXPECT_EQ(panel.features().sigmas, (std::vector<double>{1, 2, 4}));
  EXPECT_EQ(panel.features().ridge_sigmas, (std::vector<double>{2, 4, 8}));
  EXPECT_EQ(panel.features().pyramid_levels, 2);
  EXPECT_FALSE(panel.features().second_order);
}

TEST(CuePanel, TheSumsAreTheLearnedCuesAtUnitWeights) {
  const CuePanel panel(Model(), "m.h5");
  const auto& s = Scene();
  const std::vector<double> scores =
      ScorePose(panel, FrameFeaturesOf(panel, 2), s.camera, s.model, s.poses[2].values(),
                s.poses[1].values());
  ASSERT_EQ(scores.size(), 6u);
  EXPECT_DOUBLE_EQ(scores[4], scores[1] + scores[2]);
  EXPECT_DOUBLE_EQ(scores[5], scores[1] + scores[2] + scores[3]);
  for (double x : scores) EXPECT_TRUE(std::isfinite(x));
}

TEST(PerturbPose, MovesOneLimbChainAndShiftsThePelvisByThePixels) {
  const auto& s = Scene();
  PerturbOptions options;
  options.min_shift_px = options.max_shift_px = 10.0;
  options.min_angle_rad = 0.2;
  options.max_angle_rad = 0.3;
  const Eigen::VectorXd truth = s.poses[1].values();
  Eigen::Vector2d pelvis_px;
  ASSERT_TRUE(s.camera.Project(body::JointPositions(s.poses[1]).col(0), &pelvis_px));
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed);
    const Eigen::VectorXd moved = PerturbPose(s.camera, s.model, truth, options, rng);
    Eigen::Vector2d moved_px;
    ASSERT_TRUE(s.camera.Project(body::JointPositions(body::BodyPose(s.model, moved)).col(0),
                                 &moved_px));
    EXPECT_NEAR((moved_px - pelvis_px).norm(), 10.0, 0.1) << seed;
    // The revolute DOFs that changed are of one chain's parts, each by at most 0.3 rad.
    std::set<std::string> sides;
    for (int d = 0; d < s.model->NumDofs(); ++d) {
      if (s.model->dof(d).type != body::DofType::kRevolute || moved[d] == truth[d]) continue;
      EXPECT_LE(std::abs(moved[d] - truth[d]), 0.3 + 1e-9) << s.model->dof(d).name;
      const std::string part = s.model->part(s.model->dof(d).part).name;
      sides.insert(part.substr(0, part.find('_')) +
                   (part.find("arm") != std::string::npos ? "arm" : "leg"));
    }
    EXPECT_EQ(sides.size(), 1u) << seed;
  }
}

TEST(PoseTrial, TruthAgainstSeededPerturbationsAndTheEdgesTellThemApart) {
  const CuePanel panel(Model(), "m.h5");
  const auto& s = Scene();
  DiscriminationOptions options;
  options.perturbations = 6;
  std::vector<CueTrial> trials;
  for (int t = 1; t < kFrames; ++t) {
    const image::FrameFeatures frame = FrameFeaturesOf(panel, t);
    const CueTrial trial = PoseTrial(panel, frame, s.camera, s.model, s.poses[t].values(),
                                     s.poses[t - 1].values(), options, 0, t);
    EXPECT_EQ(trial.truth, ScorePose(panel, frame, s.camera, s.model, s.poses[t].values(),
                                     s.poses[t - 1].values()));
    ASSERT_EQ(trial.perturbed.size(), 6u);
    EXPECT_EQ(PoseTrial(panel, frame, s.camera, s.model, s.poses[t].values(),
                        s.poses[t - 1].values(), options, 0, t)
                  .perturbed,
              trial.perturbed);
    EXPECT_NE(PoseTrial(panel, frame, s.camera, s.model, s.poses[t].values(),
                        s.poses[t - 1].values(), options, 1, t)
                  .perturbed,
              trial.perturbed);
    trials.push_back(trial);
  }
  const std::vector<PairedAuc> auc = CueAucs({trials}, CuePanel::Names().size());
  ASSERT_EQ(auc.size(), 6u);
  EXPECT_EQ(auc[1].num_pairs(), 18);
  EXPECT_GT(auc[1].Auc(), 0.8);  // the learned edge cue
}

TEST(LimbTrials, ScoresEveryLimbAndItsSeededPerturbations) {
  const auto& s = Scene();
  const std::shared_ptr<const LikelihoodModel> model = Model();
  image::FeatureOptions features;
  features.sigmas = {1, 2, 4};
  features.ridge_sigmas = {2, 4, 8};
  features.second_order = false;
  const image::FrameFeatures frame = image::ComputeFrameFeatures(Grey(s.frames[2]), features);
  JointPositions2d joints;
  const body::Joints3d joints3d = body::JointPositions(s.poses[2]);
  for (int j = 0; j < body::kNumJoints; ++j) {
    Eigen::Vector2d px;
    if (s.camera.Project(joints3d.col(j), &px)) joints.emplace(std::string(body::kJointNames[j]), px);
  }
  const std::vector<NamedLimb> limbs = LspLimbs(joints, *s.model, {});
  ASSERT_EQ(limbs.size(), 8u);
  DiscriminationOptions options;
  options.perturbations = 5;
  const std::vector<CueTrial> trials = LimbTrials(frame, limbs, *model, options, 7);
  ASSERT_EQ(trials.size(), 8u);
  for (const CueTrial& t : trials) {
    ASSERT_EQ(t.truth.size(), LimbCueNames().size());
    EXPECT_DOUBLE_EQ(t.truth[3], t.truth[1] + t.truth[2]);
    EXPECT_EQ(t.perturbed.size(), 5u);
  }
  EXPECT_EQ(LimbTrials(frame, limbs, *model, options, 7)[3].perturbed, trials[3].perturbed);
  EXPECT_NE(LimbTrials(frame, limbs, *model, options, 8)[3].perturbed, trials[3].perturbed);
  EXPECT_GT(CueAucs({trials}, 4)[1].Auc(), 0.7);  // the learned edges find the true limbs
}

TEST(CueAucs, MannWhitneyOverTheTrialsOfAllGroups) {
  const CueTrial a{{1.0, 5.0}, {{0.0, 9.0}, {1.0, 9.0}, {2.0, 9.0}}};
  const CueTrial b{{3.0, 5.0}, {{0.0, 1.0}}};
  const std::vector<PairedAuc> auc = CueAucs({{a}, {b}}, 2);
  EXPECT_EQ(auc[0].num_pairs(), 4);
  EXPECT_DOUBLE_EQ(auc[0].Auc(), (1.0 + 0.5 + 0.0 + 1.0) / 4);
  EXPECT_DOUBLE_EQ(auc[1].Auc(), 1.0 / 4);
}

TEST(DiscriminationOptions, CountAndRangesAreChecked) {
  EXPECT_NO_THROW(DiscriminationOptions{}.Check());
  DiscriminationOptions none;
  none.perturbations = 0;
  EXPECT_THROW(none.Check(), InputError);
  DiscriminationOptions reversed;
  reversed.perturb.min_shift_px = 30;
  EXPECT_THROW(reversed.Check(), InputError);
}

TEST(SearchErrorScorer, TruthMinusEstimateWhereBothTracksHoldTheFrameAndTheOneBefore) {
  const CuePanel panel(Model(), "m.h5");
  const auto& s = Scene();
  Eigen::MatrixXd truth(kFrames, s.model->NumDofs()), moved = truth;
  for (int t = 0; t < kFrames; ++t) {
    truth.row(t) = s.poses[t].values().transpose();
    body::BodyPose off = s.poses[t];
    off.Set("global_tx", off.Get("global_tx") + 150.0);
    moved.row(t) = off.values().transpose();
  }
  const std::vector<int64_t> all = {0, 1, 2, 3};
  const ScoredTrack truth_track{s.camera, s.model, all, truth};
  const SearchErrorScorer same(truth_track, truth_track);
  const SearchErrorScorer beside(truth_track, {s.camera, s.model, all, moved});
  const std::vector<int64_t> gap = {0, 1, 3};
  const Eigen::MatrixXd gap_poses = truth.topRows(3);
  const SearchErrorScorer with_gap(truth_track, {s.camera, s.model, gap, gap_poses});
  for (int t = 1; t < kFrames; ++t) {
    const image::FrameFeatures frame = FrameFeaturesOf(panel, t);
    const auto zero = same.Deltas(panel, frame, t);
    ASSERT_TRUE(zero.has_value());
    ASSERT_EQ(zero->size(), CuePanel::Names().size());
    for (double d : *zero) EXPECT_EQ(d, 0.0);
    const auto delta = beside.Deltas(panel, frame, t);
    ASSERT_TRUE(delta.has_value());
    EXPECT_GT((*delta)[1], 0.0) << "frame " << t;  // the learned edges prefer the truth
    EXPECT_EQ(with_gap.Deltas(panel, frame, t).has_value(), t == 1) << "frame " << t;
  }
  EXPECT_FALSE(same.Deltas(panel, FrameFeaturesOf(panel, 1), 0).has_value());
}

TEST(SummarizeDeltas, TruthHigherMedianAndMean) {
  const DeltaSummary even = SummarizeDeltas({3, -1, 2, 0});
  EXPECT_EQ(even.truth_higher, 2);
  EXPECT_DOUBLE_EQ(even.median, 1.0);
  EXPECT_DOUBLE_EQ(even.mean, 1.0);
  const DeltaSummary odd = SummarizeDeltas({-5, 4, 1});
  EXPECT_EQ(odd.truth_higher, 2);
  EXPECT_DOUBLE_EQ(odd.median, 1.0);
  EXPECT_NEAR(odd.mean, 0.0, 1e-15);
  const DeltaSummary none = SummarizeDeltas({});
  EXPECT_EQ(none.truth_higher, 0);
  EXPECT_EQ(none.median, 0.0);
}

}  // namespace
}  // namespace conetrack::likelihood
