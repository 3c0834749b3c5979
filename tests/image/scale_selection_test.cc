// (c) Scale selection (Lindeberg, IJCV 1998), derived for sigma^a-normalised
// derivatives (a = gamma in sigma notation; Lindeberg's t^(gamma'/2) has a = gamma').
//
// Step edge f = H * g(s_e) (height 1): L_x(0; sigma) = 1 / sqrt(2 pi (s_e^2 + sigma^2)),
//   d/dsigma log(sigma^a L_x) = a / sigma - sigma / (s_e^2 + sigma^2) = 0
//   => sigma^2 = a s_e^2 / (1 - a)   (a < 1); for a >= 1 strictly increasing, no peak.
//   a = 1/2 (Lindeberg's gamma_edge) selects sigma = s_e; a = 1 (our default) selects none.
// Bar of width w (height 1): L_xx(0; sigma) = -w / (sqrt(2 pi) sigma^3) exp(-w^2 / (8 sigma^2)),
//   d/dsigma log(sigma^a |L_xx|) = (a - 3) / sigma + w^2 / (4 sigma^3) = 0
//   => sigma = w / (2 sqrt(3 - a)); a = 2 (our default) selects sigma = w / 2, and
//   a = 3/2 (Lindeberg's gamma_ridge = 3/4) selects w / sqrt(6).
// (The guess w / (2 sqrt 3) of the brief is a = 0, i.e. no normalisation.)
#include "conetrack/image/gaussian_derivatives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace conetrack::image {
namespace {

constexpr int kWidth = 301, kHeight = 5, kCentre = 150;

std::vector<double> SigmaGrid() {
  std::vector<double> s;
  for (double v = 1.0; v <= 14.0 + 1e-9; v += 0.05) s.push_back(v);
  return s;
}

// Responses at (kCentre, 2) over the sigma grid, for the given exponents.
FrameFeatures Responses(const cv::Mat& img, double gamma_first, double gamma_second) {
  FeatureOptions o;
  o.sigmas = SigmaGrid();
  o.roi = cv::Rect(kCentre, 2, 1, 1);
  o.gamma_first = gamma_first;
  o.gamma_second = gamma_second;
  return ComputeFrameFeatures(img, o);
}

cv::Mat Profile(double (*f)(double, double), double p) {
  cv::Mat img(kHeight, kWidth, CV_32F);
  for (int r = 0; r < kHeight; ++r)
    for (int c = 0; c < kWidth; ++c) img.at<float>(r, c) = static_cast<float>(100 * f(c - kCentre, p));
  return img;
}

double BlurredStep(double x, double se) { return 0.5 * std::erfc(-x / (se * std::sqrt(2.0))); }
double Bar(double x, double w) { return std::abs(x) <= w / 2 ? 1.0 : 0.0; }

double ArgMax(const FrameFeatures& f, bool second) {
  double best = -1, arg = 0;
  for (const auto& s : f.scales) {
    const double v = second ? -s.fxx.at<float>(0, 0) : std::abs(s.fx.at<float>(0, 0));
    if (v > best) best = v, arg = s.sigma;
  }
  return arg;
}

TEST(ScaleSelection, BlurredStepEdgePeaksAtDerivedScale) {
  const double se = 4.0;
  const cv::Mat img = Profile(&BlurredStep, se);
  for (double a : {0.25, 0.5, 0.75}) {
    const double expected = se * std::sqrt(a / (1 - a));  // 2.31, 4, 6.93
    const double got = ArgMax(Responses(img, a, 2.0), false);
    ::testing::Test::RecordProperty("edge_a" + std::to_string(a), std::to_string(got) + " vs " + std::to_string(expected));
    EXPECT_NEAR(got, expected, 0.1 * expected) << "a = " << a;
  }
  // a = 1/2 selects sigma = s_e (Lindeberg's edge normalisation) tightly.
  EXPECT_NEAR(ArgMax(Responses(img, 0.5, 2.0), false), se, 0.04 * se);
  // a = 1: sigma |L_x| increases monotonically towards 100 / sqrt(2 pi): no peak,
  // and follows the analytic value.
  const FrameFeatures f1 = Responses(img, 1.0, 2.0);
  double prev = 0;
  for (const auto& s : f1.scales) {
    const double v = s.fx.at<float>(0, 0);
    EXPECT_GT(v, prev) << "sigma " << s.sigma;
    prev = v;
    const double analytic = 100 * s.sigma / std::sqrt(2 * std::numbers::pi * (se * se + s.sigma * s.sigma));
    if (s.sigma >= 1.5) {
      EXPECT_NEAR(v, analytic, 0.01 * analytic) << "sigma " << s.sigma;
    }
  }
}

TEST(ScaleSelection, BrightBarRidgePeaksAtDerivedScale) {
  for (double w : {9.0, 15.0}) {
    const cv::Mat img = Profile(&Bar, w);
    for (double a : {2.0, 1.5}) {
      const double expected = w / (2 * std::sqrt(3 - a));  // a = 2: w / 2
      const FrameFeatures f = Responses(img, 1.0, a);
      ::testing::Test::RecordProperty("bar_w" + std::to_string(w) + "_a" + std::to_string(a),
                                      std::to_string(ArgMax(f, true)) + " vs " + std::to_string(expected));
      EXPECT_NEAR(ArgMax(f, true), expected, 0.1 * expected) << "w " << w << " a " << a;
      for (const auto& s : f.scales) {
        // Bright bar: negative second derivative across, none along it.
        if (s.sigma >= w / 6) {
          EXPECT_LT(s.fxx.at<float>(0, 0), 0) << "sigma " << s.sigma;
        }
        EXPECT_NEAR(s.fyy.at<float>(0, 0), 0, 1e-3);
        const double analytic = 100 * std::pow(s.sigma, a) * w /
                                (std::sqrt(2 * std::numbers::pi) * std::pow(s.sigma, 3)) *
                                std::exp(-w * w / (8 * s.sigma * s.sigma));
        if (s.sigma >= 3) {
          EXPECT_NEAR(-s.fxx.at<float>(0, 0), analytic, 0.03 * analytic + 1e-3) << "sigma " << s.sigma;
        }
      }
    }
  }
}

}  // namespace
}  // namespace conetrack::image
