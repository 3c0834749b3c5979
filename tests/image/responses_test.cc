// The learned likelihood's image responses (gaussian_derivatives.h
// EdgeResponse, RidgeResponse) and the features the ridge and flow cues read
// (FrameFeatures::hessians, GreyPyramid).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "conetrack/core/error.h"
#include "conetrack/image/gaussian_derivatives.h"

namespace conetrack::image {
namespace {

constexpr double kPi = std::numbers::pi;

cv::Mat SmoothRandomImage(int size, double blur, unsigned seed) {
  cv::Mat noise(size, size, CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(), blur, blur, cv::BORDER_REFLECT);
  return smooth;
}

double MaxAbs(const cv::Mat& m) {
  double lo, hi;
  cv::minMaxLoc(m, &lo, &hi);
  return std::max(std::abs(lo), std::abs(hi));
}

// (a) Steering identity. dst(p) = src(c + Rot(theta) (p - c)): the direction
// (cos theta, sin theta) of the source is +x of the rotated image, and the
// normal (sin theta, -cos theta) across it, Rot(-theta) (sin, -cos) = (0, -1),
// is -y. So for a line along theta through c,
//   f_e = -f_y(rotated),   f_r = |f_yy(rotated)| - |f_xx(rotated)|,
// which EdgeResponse and RidgeResponse must give from the source's basis.
TEST(Responses, SteeredEdgeAndRidgeMatchFilteringTheRotatedImage) {
  const int n = 201;
  const double cx = 100, cy = 100, sigma = 3.0;
  const cv::Mat img = SmoothRandomImage(n, 4.0, 17);
  FeatureOptions options;
  options.sigmas = {sigma};
  options.roi = cv::Rect(95, 95, 11, 11);
  const FrameFeatures source = ComputeFrameFeatures(img, options);
  const ScaleResponses& b = source.scales[0];
  const int r = 5;  // the centre in the ROI
  const double fx = b.fx.at<float>(r, r), fy = b.fy.at<float>(r, r);
  const double fxx = b.fxx.at<float>(r, r), fxy = b.fxy.at<float>(r, r);
  const double fyy = b.fyy.at<float>(r, r);
  // Scales of the responses over the image, for relative tolerances.
  FeatureOptions whole = options;
  whole.roi = cv::Rect(48, 48, 105, 105);
  const FrameFeatures all = ComputeFrameFeatures(img, whole);
  const double range1 = std::max(MaxAbs(all.scales[0].fx), MaxAbs(all.scales[0].fy));
  const double range2 =
      std::max({MaxAbs(all.scales[0].fxx), MaxAbs(all.scales[0].fxy), MaxAbs(all.scales[0].fyy)});
  const double tol1 = 5e-3 * range1, tol2 = 5e-3 * range2;  // errors ~0.3%: bicubic warp
  double worst_edge = 0, worst_ridge = 0, wrong_edge = 0, wrong_ridge = 0;
  for (double theta : {0.0, 0.4, 0.9, 1.3, 2.1, 2.8, -0.6, -2.4, 4.0}) {
    const double c = std::cos(theta), s = std::sin(theta);
    const cv::Mat m =
        (cv::Mat_<double>(2, 3) << c, -s, cx - c * cx + s * cy, s, c, cy - s * cx - c * cy);
    cv::Mat rotated;
    cv::warpAffine(img, rotated, m, img.size(), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP,
                   cv::BORDER_REFLECT);
    const FrameFeatures direct = ComputeFrameFeatures(rotated, options);
    const ScaleResponses& d = direct.scales[0];
    const double edge_direct = -d.fy.at<float>(r, r);
    const double ridge_direct = std::abs(d.fyy.at<float>(r, r)) - std::abs(d.fxx.at<float>(r, r));
    const double edge = EdgeResponse(fx, fy, theta);
    const double ridge = RidgeResponse(fxx, fxy, fyy, theta);
    EXPECT_NEAR(edge, edge_direct, tol1) << "theta " << theta;
    EXPECT_NEAR(ridge, ridge_direct, tol2) << "theta " << theta;
    worst_edge = std::max(worst_edge, std::abs(edge - edge_direct) / range1);
    worst_ridge = std::max(worst_ridge, std::abs(ridge - ridge_direct) / range2);
    // A wrong orientation is far outside the tolerance.
    const double edge_wrong = EdgeResponse(fx, fy, theta + 0.3);
    const double ridge_wrong = RidgeResponse(fxx, fxy, fyy, theta + 0.3);
    wrong_edge = std::max(wrong_edge, std::abs(edge_wrong - edge_direct) / range1);
    wrong_ridge = std::max(wrong_ridge, std::abs(ridge_wrong - ridge_direct) / range2);
    EXPECT_GT(std::max(std::abs(edge_wrong - edge_direct) / tol1,
                       std::abs(ridge_wrong - ridge_direct) / tol2),
              2.0)
        << "theta " << theta;
  }
  EXPECT_GT(wrong_edge, 10 * worst_edge);
  EXPECT_GT(wrong_ridge, 10 * worst_ridge);
  RecordProperty("worst_edge_error_over_range", std::to_string(worst_edge));
  RecordProperty("worst_ridge_error_over_range", std::to_string(worst_ridge));
  RecordProperty("wrong_theta_edge_error_over_range", std::to_string(wrong_edge));
  RecordProperty("wrong_theta_ridge_error_over_range", std::to_string(wrong_ridge));
}

// (b) Bars, edges and blobs of known size. Image pixel (col, row) = (x, y);
// a line through the centre (kC, kC) along (cos theta, sin theta) has the
// signed normal coordinate d = (x - kC) sin theta - (y - kC) cos theta.
constexpr int kSize = 201;
constexpr double kC = 100;

double Normal(double x, double y, double theta) {
  return (x - kC) * std::sin(theta) - (y - kC) * std::cos(theta);
}

// Anti-aliased by a 1 px box across the bar: the length of [d - 1/2, d + 1/2]
// inside [-w/2, w/2].
cv::Mat Bar(double width, double theta) {
  cv::Mat img(kSize, kSize, CV_32F);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double d = std::abs(Normal(x, y, theta));
      const double cover = std::clamp(width / 2 + 0.5 - d, 0.0, 1.0);
      img.at<float>(y, x) = static_cast<float>(20 + 100 * cover);
    }
  return img;
}

// A step along the line (bright where d < 0), anti-aliased as the bar.
cv::Mat Step(double theta) {
  cv::Mat img(kSize, kSize, CV_32F);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double cover = std::clamp(0.5 - Normal(x, y, theta), 0.0, 1.0);
      img.at<float>(y, x) = static_cast<float>(20 + 100 * cover);
    }
  return img;
}

// A disc of diameter w at the centre, supersampled 8 x 8.
cv::Mat Blob(double diameter) {
  cv::Mat img(kSize, kSize, CV_32F);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      int inside = 0;
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) {
          const double u = x - kC + (i + 0.5) / 8 - 0.5, v = y - kC + (j + 0.5) / 8 - 0.5;
          inside += u * u + v * v <= diameter * diameter / 4;
        }
      img.at<float>(y, x) = static_cast<float>(20 + 100 * inside / 64.0);
    }
  return img;
}

// The bar blurred by a Gaussian of s_e, sampled at the pixel centres.
cv::Mat BlurredBar(double width, double theta, double blur) {
  cv::Mat img(kSize, kSize, CV_32F);
  const double k = 1.0 / (blur * std::sqrt(2.0));
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double d = Normal(x, y, theta);
      const double v = 0.5 * (std::erf((d + width / 2) * k) - std::erf((d - width / 2) * k));
      img.at<float>(y, x) = static_cast<float>(20 + 100 * v);
    }
  return img;
}

std::vector<double> Sweep(double from, double to, double step) {
  std::vector<double> out;
  for (double v = from; v <= to + 1e-9; v += step) out.push_back(v);
  return out;
}

// f_r at (x, y) over the ridge scales (FrameFeatures::hessians at a 1 x 1 ROI).
std::vector<double> RidgeOverScales(const cv::Mat& img, const std::vector<double>& sigmas, double x,
                                    double y, double theta) {
  FeatureOptions options;
  options.sigmas = {1.0};
  options.second_order = false;
  options.ridge_sigmas = sigmas;
  options.gamma_second = 2.0;
  options.roi = cv::Rect(static_cast<int>(x), static_cast<int>(y), 1, 1);
  const FrameFeatures f = ComputeFrameFeatures(img, options);
  std::vector<double> out;
  for (const cv::Mat& h : f.hessians) {
    const cv::Vec3f v = h.at<cv::Vec3f>(0, 0);
    out.push_back(RidgeResponse(v[0], v[1], v[2], theta));
  }
  return out;
}

std::string fmt_peak(double sigma, double step_ratio, double blob_ratio) {
  return "peak sigma " + std::to_string(sigma) + ", step/bar " + std::to_string(step_ratio) +
         ", blob/bar " + std::to_string(blob_ratio);
}

TEST(Responses, RidgeOfABarPeaksAtHalfItsWidthAndIgnoresEdgesAndBlobs) {
  const std::vector<double> sigmas = Sweep(1.0, 12.0, 0.25);
  for (double width : {6.0, 10.0, 16.0}) {
    for (double degrees : {0.0, 30.0, 75.0}) {
      SCOPED_TRACE("bar width " + std::to_string(width) + " at " + std::to_string(degrees) +
                   " degrees");
      const double theta = degrees * kPi / 180;
      const std::vector<double> bar = RidgeOverScales(Bar(width, theta), sigmas, kC, kC, theta);
      const auto peak = std::max_element(bar.begin(), bar.end());
      const double best_sigma = sigmas[peak - bar.begin()];
      EXPECT_NEAR(best_sigma, width / 2, 0.5);
      // A real peak inside the sweep, not its end.
      EXPECT_GT(*peak, bar.front());
      EXPECT_GT(*peak, bar.back());
      // At the matched scale w / 2: positive on the bar, weak on the centre
      // line of a step and at the centre of a disc of the bar's width.
      const std::vector<double> matched = {width / 2};
      const double on_bar = RidgeOverScales(Bar(width, theta), matched, kC, kC, theta)[0];
      const double on_step = RidgeOverScales(Step(theta), matched, kC, kC, theta)[0];
      const double on_blob = RidgeOverScales(Blob(width), matched, kC, kC, theta)[0];
      EXPECT_GT(on_bar, 0.0);
      EXPECT_LT(std::abs(on_step), 0.2 * on_bar);
      EXPECT_LT(std::abs(on_blob), 0.2 * on_bar);
      RecordProperty("bar_" + std::to_string(static_cast<int>(width)) + "_" +
                         std::to_string(static_cast<int>(degrees)),
                     fmt_peak(best_sigma, on_step / on_bar, on_blob / on_bar));
      // A wrong orientation (across the bar) responds negatively: the test
      // sees the sign of |f_nn| - |f_tt|.
      EXPECT_LT(RidgeOverScales(Bar(width, theta), matched, kC, kC, theta + kPi / 2)[0], 0.0);
    }
  }
}

TEST(Responses, EdgeOfABlurredBarPeaksAtTheBlurWithGammaOneHalf) {
  const double width = 24, blur = 2;
  const std::vector<double> sigmas = Sweep(0.8, 6.0, 0.05);
  for (double degrees : {0.0, 30.0, 75.0}) {
    SCOPED_TRACE("at " + std::to_string(degrees) + " degrees");
    const double theta = degrees * kPi / 180;
    const cv::Mat img = BlurredBar(width, theta, blur);
    // The boundary at +w/2 along the normal (sin theta, -cos theta), rounded
    // to a pixel; the response is read there by steering (bilinear).
    const double bx = kC + width / 2 * std::sin(theta), by = kC - width / 2 * std::cos(theta);
    FeatureOptions options;
    options.sigmas = sigmas;
    options.gamma_first = 0.5;
    options.second_order = false;
    options.roi = cv::Rect(static_cast<int>(bx) - 1, static_cast<int>(by) - 1, 3, 3);
    const FrameFeatures f = ComputeFrameFeatures(img, options);
    double best = -1, best_sigma = 0;
    for (std::size_t i = 0; i < sigmas.size(); ++i) {
      const cv::Mat& fx = f.scales[i].fx;
      const cv::Mat& fy = f.scales[i].fy;
      const double lx = bx - options.roi.x, ly = by - options.roi.y;
      const double e = std::abs(EdgeResponse(*Sample(fx, lx, ly), *Sample(fy, lx, ly), theta));
      if (e > best) best = e, best_sigma = sigmas[i];
    }
    EXPECT_NEAR(best_sigma, blur, 0.3);
    RecordProperty("edge_peak_" + std::to_string(static_cast<int>(degrees)),
                   std::to_string(best_sigma));
    EXPECT_GT(best_sigma, sigmas.front());
    EXPECT_LT(best_sigma, sigmas.back());
  }
}

// (c) The two paths to the second derivatives agree, and the ROI does not
// change them.
TEST(Responses, HessiansEqualTheSecondOrderScalesAndTheWholeImage) {
  const cv::Mat img = SmoothRandomImage(150, 1.5, 23);
  for (double gamma : {2.0, 1.5}) {
    FeatureOptions options;
    options.sigmas = {1.5, 3.0};
    options.ridge_sigmas = {3.0, 5.0};
    options.gamma_second = gamma;
    const FrameFeatures f = ComputeFrameFeatures(img, options);
    ASSERT_EQ(f.ridge_sigmas, options.ridge_sigmas);
    ASSERT_EQ(f.hessians.size(), 2u);
    ASSERT_EQ(f.hessians[0].type(), CV_32FC3);
    ASSERT_EQ(f.hessians[0].size(), img.size());
    std::vector<cv::Mat> channels;
    cv::split(f.hessians[0], channels);
    const ScaleResponses& s = f.scales[1];  // sigma 3
    EXPECT_LE(cv::norm(channels[0], s.fxx, cv::NORM_INF), 1e-5 * MaxAbs(s.fxx)) << gamma;
    EXPECT_LE(cv::norm(channels[1], s.fxy, cv::NORM_INF), 1e-5 * MaxAbs(s.fxy)) << gamma;
    EXPECT_LE(cv::norm(channels[2], s.fyy, cv::NORM_INF), 1e-5 * MaxAbs(s.fyy)) << gamma;
    // The other ridge scale is a different one.
    EXPECT_GT(cv::norm(f.hessians[1], f.hessians[0], cv::NORM_INF), 0.1 * MaxAbs(s.fxx));

    for (const cv::Rect roi :
         {cv::Rect(40, 30, 50, 60), cv::Rect(0, 0, 20, 150), cv::Rect(120, 140, 30, 10)}) {
      FeatureOptions o = options;
      o.roi = roi;
      const FrameFeatures part = ComputeFrameFeatures(img, o);
      ASSERT_EQ(part.hessians.size(), 2u);
      for (int i = 0; i < 2; ++i) {
        ASSERT_EQ(part.hessians[i].size(), roi.size());
        EXPECT_LE(cv::norm(part.hessians[i], f.hessians[i](roi), cv::NORM_INF),
                  1e-4 * (1 + MaxAbs(f.hessians[i].reshape(1))))
            << "roi " << roi << " ridge scale " << i;
      }
    }
  }
}

TEST(Responses, GreyPyramidLevels) {
  const cv::Mat flat(101, 64, CV_8U, cv::Scalar(77));
  const std::vector<cv::Mat> levels = GreyPyramid(flat, 4, 1.0);
  ASSERT_EQ(levels.size(), 4u);
  int w = 64, h = 101;
  for (const cv::Mat& level : levels) {
    EXPECT_EQ(level.type(), CV_32FC1);
    EXPECT_EQ(level.cols, w);
    EXPECT_EQ(level.rows, h);
    double lo, hi;
    cv::minMaxLoc(level, &lo, &hi);
    EXPECT_NEAR(lo, 77.0, 1e-3);
    EXPECT_NEAR(hi, 77.0, 1e-3);
    w = (w + 1) / 2;
    h = (h + 1) / 2;
  }
  // Level 0 is the image smoothed by sigma: a bright pixel spreads to its
  // neighbours, and sigma 0 leaves it alone.
  cv::Mat dot(21, 21, CV_32F, cv::Scalar(0));
  dot.at<float>(10, 10) = 100;
  EXPECT_LT(GreyPyramid(dot, 1, 1.0)[0].at<float>(10, 10), 25.0);
  EXPECT_GT(GreyPyramid(dot, 1, 1.0)[0].at<float>(10, 11), 5.0);
  EXPECT_EQ(GreyPyramid(dot, 1, 0.0)[0].at<float>(10, 10), 100.0f);
  // Through the features: the whole image, whatever the ROI.
  FeatureOptions options;
  options.pyramid_levels = 3;
  options.roi = cv::Rect(10, 20, 8, 8);
  const FrameFeatures f = ComputeFrameFeatures(flat, options);
  ASSERT_EQ(f.levels.size(), 3u);
  EXPECT_EQ(f.levels[0].size(), flat.size());
  EXPECT_EQ(f.levels[2].size(), cv::Size(16, 26));
}

TEST(Responses, FeatureOptionsRejectBadPyramidAndRidgeScales) {
  auto with = [](auto edit) {
    FeatureOptions o;
    edit(o);
    return o;
  };
  EXPECT_NO_THROW(with([](auto& o) { o.pyramid_levels = 8; }).Check());
  EXPECT_NO_THROW(with([](auto& o) { o.ridge_sigmas = {2, 4, 8}; }).Check());
  EXPECT_THROW(with([](auto& o) { o.pyramid_levels = -1; }).Check(), InputError);
  EXPECT_THROW(with([](auto& o) { o.pyramid_levels = 9; }).Check(), InputError);
  EXPECT_THROW(with([](auto& o) { o.ridge_sigmas = {2, 0}; }).Check(), InputError);
  EXPECT_THROW(with([](auto& o) { o.ridge_sigmas = {-1}; }).Check(), InputError);
  EXPECT_THROW(with([](auto& o) { o.ridge_sigmas = {std::nan("")}; }).Check(), InputError);
  EXPECT_THROW(with([](auto& o) { o.pyramid_sigma = -0.5; }).Check(), InputError);
}

}  // namespace
}  // namespace conetrack::image
