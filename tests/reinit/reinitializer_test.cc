#include "conetrack/reinit/reinitializer.h"

#include <gtest/gtest.h>

#include "conetrack/core/error.h"

namespace conetrack::reinit {
namespace {

ChainFeatures Scoring(double per_sample) {
  ChainFeatures f;
  f.score_per_sample = per_sample;
  return f;
}

TEST(FailureDetector, ProbabilityFallsWithTheChainsScoreAndRisesWithItsDrop) {
  const FailureDetector detector(FailureDetectorOptions{}, 1);
  EXPECT_GT(detector.Probability(Scoring(-0.5)), 0.9);
  EXPECT_LT(detector.Probability(Scoring(1.0)), 0.05);
  EXPECT_GT(detector.Probability(Scoring(-0.1)), detector.Probability(Scoring(0.2)));
  ChainFeatures dropped = Scoring(0.3);
  dropped.drop = 0.8;
  EXPECT_GT(detector.Probability(dropped), detector.Probability(Scoring(0.3)));
}

// The drop is against the median of the chain's recent scores, whatever the
// verdicts (so that the features do not depend on the detector's weights):
// one bad frame barely moves it, a run of them does.
TEST(FailureDetector, DropIsAgainstTheRunningMedianOfTheChainsScores) {
  FailureDetector detector(FailureDetectorOptions{}, 2);
  for (const double s : {0.5, 0.7, 0.6}) detector.Update(0, Scoring(s), 0.0);
  EXPECT_DOUBLE_EQ(detector.WithHistory(0, Scoring(0.2)).drop, 0.4);  // median 0.6
  detector.Update(0, Scoring(-3.0), 1.0);
  EXPECT_DOUBLE_EQ(detector.WithHistory(0, Scoring(0.2)).drop, 0.4);  // upper median of 4: 0.6
  for (int k = 0; k < 3; ++k) detector.Update(0, Scoring(-3.0), 1.0);
  EXPECT_DOUBLE_EQ(detector.WithHistory(0, Scoring(0.2)).drop, -3.2);  // 4 of 7 at -3
  ChainFeatures hidden = Scoring(-9.0);
  hidden.visible = false;  // a chain without samples says nothing
  detector.Update(0, hidden, 1.0);
  EXPECT_DOUBLE_EQ(detector.WithHistory(0, Scoring(0.2)).drop, -3.2);
  EXPECT_EQ(detector.WithHistory(1, Scoring(0.2)).drop, 0.0);  // no history
}

// sample_fraction: the chain's samples against the median of its past
// frames' (an arm gone behind the torso, or out of the image, has few).
TEST(FailureDetector, SampleFractionIsAgainstTheRunningMedianOfTheSamples) {
  FailureDetector detector(FailureDetectorOptions{}, 1);
  ChainFeatures f = Scoring(0.5);
  EXPECT_EQ(detector.WithHistory(0, f).sample_fraction, 1.0);  // no history
  for (const int n : {400, 380, 420}) {
    f.num_samples = n;
    detector.Update(0, f, 0.0);
  }
  f.num_samples = 100;
  EXPECT_DOUBLE_EQ(detector.WithHistory(0, f).sample_fraction, 0.25);
}

TEST(FailureDetector, LostOnKOfTheLastNFramesAndResetForgets) {
  FailureDetectorOptions options;
  options.lost_frames = 2;
  options.window = 3;
  FailureDetector detector(options, 1);
  EXPECT_FALSE(detector.Update(0, Scoring(0), 0.9));  // one bad frame is not enough
  EXPECT_FALSE(detector.Update(0, Scoring(0), 0.1));
  EXPECT_TRUE(detector.Update(0, Scoring(0), 0.9));   // 2 of the last 3
  EXPECT_TRUE(detector.Update(0, Scoring(0), 0.9));   // 2 of 3: the first fell out
  EXPECT_TRUE(detector.Update(0, Scoring(0), 0.1));   // still 2 of 3
  EXPECT_FALSE(detector.Update(0, Scoring(0), 0.1));  // 1 of 3
  ChainFeatures hidden = Scoring(0);
  hidden.visible = false;                             // no samples: no judgement
  EXPECT_FALSE(detector.Update(0, hidden, 0.99));
  EXPECT_FALSE(detector.Update(0, Scoring(0), 0.9));
  EXPECT_TRUE(detector.Update(0, Scoring(0), 0.9));
  detector.Reset(0);
  EXPECT_FALSE(detector.Update(0, Scoring(0), 0.9));
}

TEST(ReinitOptions, CheckNamesWhatIsWrong) {
  const ReinitOptions defaults;
  EXPECT_NO_THROW(defaults.Check());
  ReinitOptions window;
  window.detector.lost_frames = 4;
  EXPECT_THROW(window.Check(), InputError);
  ReinitOptions threshold;
  threshold.detector.threshold = 1.0;
  EXPECT_THROW(threshold.Check(), InputError);
  ReinitOptions chains;
  chains.chains = {"left_arm", "tail"};
  try {
    chains.Check();
    ADD_FAILURE() << "an unknown chain was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tail"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace conetrack::reinit
