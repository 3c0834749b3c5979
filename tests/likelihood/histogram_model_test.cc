#include "conetrack/likelihood/histogram_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "conetrack/core/error.h"
#include "conetrack/core/random.h"

namespace conetrack::likelihood {
namespace {

// n draws of an exponential of mean `scale` (a half-Laplacian), seeded.
std::vector<float> Exponential(double scale, int n, uint64_t seed) {
  Rng rng(seed, {});
  std::vector<float> out(n);
  for (float& f : out) f = static_cast<float>(-scale * std::log(1.0 - rng.Uniform()));
  return out;
}

TEST(HistogramModel, BinEdgesAreUniformInAsinhWithExactEnds) {
  const BinOptions options{0.0, 150.0, 2.0, 64};
  const std::vector<double> edges = MakeBinEdges(options);
  ASSERT_EQ(edges.size(), 65u);
  EXPECT_EQ(edges.front(), 0.0);
  EXPECT_EQ(edges.back(), 150.0);
  const double du = std::asinh(150.0 / 2.0) / 64;
  for (int i = 0; i < 64; ++i) {
    EXPECT_LT(edges[i], edges[i + 1]);
    EXPECT_NEAR(std::asinh(edges[i + 1] / 2.0) - std::asinh(edges[i] / 2.0), du, 1e-12);
  }
  // Fine bins near 0, wide in the tail.
  EXPECT_LT(edges[1] - edges[0], 0.2);
  EXPECT_GT(edges[64] - edges[63], 10.0);
  // Signed range: symmetric about 0.
  const std::vector<double> signed_edges = MakeBinEdges({-100.0, 100.0, 1.0, 10});
  for (int i = 0; i <= 10; ++i) EXPECT_NEAR(signed_edges[i], -signed_edges[10 - i], 1e-9);
  EXPECT_THROW(MakeBinEdges({1.0, 1.0, 2.0, 64}), InputError);
  EXPECT_THROW(MakeBinEdges({0.0, 1.0, 0.0, 64}), InputError);
  EXPECT_THROW(MakeBinEdges({0.0, 1.0, 2.0, 1}), InputError);
}

TEST(HistogramModel, LearnsTheDensitiesAndTheRatioOfKnownDistributions) {
  // On: exponential of mean 20, off: of mean 4 (the placeholder edge model's
  // half-Laplacians, edge_cue.h): the learned log ratio must approach
  // log(4 / 20) + e (1/4 - 1/20) where both have samples.
  const std::vector<double> edges = MakeBinEdges({0.0, 150.0, 2.0, 64});
  const CueHistogram h = LearnHistogram("edge", 2.0, edges, Exponential(20, 200000, 1),
                                        Exponential(4, 200000, 2), SmoothingOptions{});
  h.CheckConsistent();
  double on_mass = 0, off_mass = 0;
  for (int b = 0; b < h.num_bins(); ++b) {
    on_mass += h.p_on[b] * (edges[b + 1] - edges[b]);
    off_mass += h.p_off[b] * (edges[b + 1] - edges[b]);
  }
  EXPECT_NEAR(on_mass, 1.0, 1e-12);
  EXPECT_NEAR(off_mass, 1.0, 1e-12);
  EXPECT_EQ(h.count_on.sum(), 200000);
  for (double e : {1.0, 3.0, 6.0, 10.0, 15.0}) {
    const double truth = std::log(4.0 / 20.0) + e * (0.25 - 0.05);
    EXPECT_NEAR(h.InterpolatedLogRatio(e), truth, 0.15) << "e = " << e;
    EXPECT_NEAR(h.p_on[h.BinOf(e)], std::exp(-e / 20) / 20, 0.1 * std::exp(-e / 20) / 20)
        << "e = " << e;
  }
  // Increasing where the data are (the ratio of these densities is).
  EXPECT_LT(h.InterpolatedLogRatio(2.0), h.InterpolatedLogRatio(8.0));
  EXPECT_LT(h.InterpolatedLogRatio(8.0), h.InterpolatedLogRatio(16.0));
}

TEST(HistogramModel, PseudoCountsKeepEveryRatioFinite) {
  const std::vector<double> edges = MakeBinEdges({0.0, 100.0, 2.0, 32});
  // No off sample above 3, no on sample below 50.
  const std::vector<float> on = {60, 70, 80};
  const std::vector<float> off = {0.5, 1, 2, 2.5};
  const CueHistogram h = LearnHistogram("edge", 1.0, edges, on, off, SmoothingOptions{1.0, 0.0});
  EXPECT_TRUE(h.log_ratio.allFinite());
  EXPECT_GT(h.LogRatio(70), 0);
  EXPECT_LT(h.LogRatio(1), 0);
  // Without pseudo-counts or smoothing empty bins give an infinite ratio.
  EXPECT_THROW(LearnHistogram("edge", 1.0, edges, on, off, SmoothingOptions{0.0, 0.0}),
               InputError);
  EXPECT_THROW(LearnHistogram("edge", 1.0, edges, {}, off, SmoothingOptions{}), InputError);
  EXPECT_THROW(LearnHistogram("edge", 1.0, edges, on, off, SmoothingOptions{-1.0, 0.0}),
               InputError);
}

TEST(HistogramModel, BinLookupClampsAndInterpolationIsLinearBetweenCentres) {
  CueHistogram h;
  h.cue = "ridge";
  h.scale = 4;
  h.bin_edges = {-2, -1, 0, 1, 2};
  h.log_ratio = Eigen::Vector4d(-1, 0, 2, 3);
  h.count_on = h.count_off = h.p_on = h.p_off = Eigen::Vector4d::Ones();
  EXPECT_EQ(h.BinOf(-5), 0);
  EXPECT_EQ(h.BinOf(-1.5), 0);
  EXPECT_EQ(h.BinOf(-1), 1);
  EXPECT_EQ(h.BinOf(0.5), 2);
  EXPECT_EQ(h.BinOf(7), 3);
  EXPECT_EQ(h.BinOf(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(h.InterpolatedLogRatio(-1.5), -1);  // a centre
  EXPECT_EQ(h.InterpolatedLogRatio(-3), -1);    // beyond the first centre
  EXPECT_EQ(h.InterpolatedLogRatio(9), 3);
  EXPECT_NEAR(h.InterpolatedLogRatio(0), 1.0, 1e-12);  // halfway between 0 and 2
  EXPECT_NEAR(h.InterpolatedLogRatio(1.0), 2.5, 1e-12);
  const RatioTable table(h, 0.01);
  for (double f = -2.5; f <= 2.5; f += 0.0137)
    EXPECT_NEAR(table.At(static_cast<float>(f)), h.InterpolatedLogRatio(f), 0.02) << f;
  EXPECT_EQ(table.At(std::numeric_limits<float>::quiet_NaN()), table.values().front());
  EXPECT_EQ(table.At(1e30f), table.values().back());
}

TEST(HistogramModel, ModelFindsHistogramsByCueAndScale) {
  LikelihoodModel model;
  for (double s : {4.0, 1.0, 2.0}) {
    CueHistogram h;
    h.cue = "edge";
    h.scale = s;
    model.histograms.push_back(h);
  }
  model.histograms.push_back(CueHistogram{"flow", 0.0, {}, {}, {}, {}, {}, {}});
  EXPECT_EQ(model.Scales("edge"), (std::vector<double>{1, 2, 4}));
  EXPECT_EQ(model.Scales("flow"), (std::vector<double>{0}));
  EXPECT_TRUE(model.Scales("ridge").empty());
  ASSERT_NE(model.Find("edge", 2.0), nullptr);
  EXPECT_EQ(model.Find("edge", 2.0)->scale, 2.0);
  EXPECT_EQ(model.Find("edge", 3.0), nullptr);
  EXPECT_EQ(model.Find("ridge", 2.0), nullptr);
}

}  // namespace
}  // namespace conetrack::likelihood
