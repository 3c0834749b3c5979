#include "conetrack/image/gaussian_derivatives.h"

#include "conetrack/core/error.h"

#include <gtest/gtest.h>
#include <omp.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <numbers>

namespace conetrack::image {
namespace {

cv::Mat SmoothRandomImage(int w, int h, double blur, unsigned seed) {
  cv::Mat noise(h, w, CV_32F);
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

// (a) Steering identity: the derivative of the image rotated so that its x axis
// is the direction (cos theta, sin theta) of the original, R(p) = I(c + Rot(theta)(p - c)),
// equals the steered derivative of the original at c.
TEST(GaussianDerivatives, SteeringMatchesFilteringTheRotatedImage) {
  const int n = 161;
  const cv::Mat img = SmoothRandomImage(n, n, 3.0, 7);
  const double cx = 80, cy = 80, sigma = 2.0;
  FeatureOptions opt;
  opt.sigmas = {sigma};
  const FrameFeatures ff = ComputeFrameFeatures(img, opt);
  const double range1 = 2 * std::max(MaxAbs(ff.scales[0].fx), MaxAbs(ff.scales[0].fy));
  const double range2 = 2 * std::max({MaxAbs(ff.scales[0].fxx), MaxAbs(ff.scales[0].fxy),
                                      MaxAbs(ff.scales[0].fyy)});
  double worst1 = 0, worst2 = 0;
  for (double theta : {0.3, 0.7, 1.2, 2.0, 2.9, -1.0, 4.0}) {
    const double c = std::cos(theta), s = std::sin(theta);
    // dst(p) = src(M p) with M = [Rot | c - Rot c].
    cv::Mat m = (cv::Mat_<double>(2, 3) << c, -s, cx - c * cx + s * cy, s, c, cy - s * cx - c * cy);
    cv::Mat rotated;
    cv::warpAffine(img, rotated, m, img.size(), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP,
                   cv::BORDER_REFLECT);
    FeatureOptions ro = opt;
    ro.roi = cv::Rect(70, 70, 21, 21);
    const FrameFeatures fr = ComputeFrameFeatures(rotated, ro);
    const auto steered = ff.SteerAt(0, cx, cy, theta);
    const auto direct = fr.SteerAt(0, cx, cy, 0.0);
    ASSERT_TRUE(steered && direct);
    worst1 = std::max(worst1, std::abs(steered->d1 - direct->d1) / range1);
    worst2 = std::max(worst2, std::abs(steered->d2 - direct->d2) / range2);
    EXPECT_NEAR(steered->d1, direct->d1, 0.02 * range1) << "theta " << theta;
    EXPECT_NEAR(steered->d2, direct->d2, 0.02 * range2) << "theta " << theta;
    // The test has teeth: a rotation by the opposite angle would differ.
    const auto wrong = ff.SteerAt(0, cx, cy, -theta);
    EXPECT_GT(std::abs(wrong->d1 - direct->d1) + std::abs(wrong->d2 - direct->d2), 0.0);
  }
  RecordProperty("worst_d1_error_over_range", std::to_string(worst1));
  RecordProperty("worst_d2_error_over_range", std::to_string(worst2));
}

TEST(GaussianDerivatives, SteerAtAxesGivesBasis) {
  const cv::Mat img = SmoothRandomImage(60, 50, 2.0, 3);
  const FrameFeatures ff = ComputeFrameFeatures(img, {});
  const auto& s = ff.scales[1];
  const auto a0 = ff.SteerAt(1, 20, 30, 0.0);
  const auto a90 = ff.SteerAt(1, 20, 30, std::numbers::pi / 2);
  const auto a45 = ff.SteerAt(1, 20, 30, std::numbers::pi / 4);
  ASSERT_TRUE(a0 && a90 && a45);
  EXPECT_NEAR(a0->d1, s.fx.at<float>(30, 20), 1e-4);
  EXPECT_NEAR(a0->d2, s.fxx.at<float>(30, 20), 1e-4);
  EXPECT_NEAR(a90->d1, s.fy.at<float>(30, 20), 1e-4);
  EXPECT_NEAR(a90->d2, s.fyy.at<float>(30, 20), 1e-4);
  EXPECT_NEAR(a45->d2,
              0.5 * s.fxx.at<float>(30, 20) + s.fxy.at<float>(30, 20) + 0.5 * s.fyy.at<float>(30, 20),
              1e-4);
}

// (b) Linear ramp and quadratic: analytic derivatives times sigma^gamma.
TEST(GaussianDerivatives, RampAndQuadraticAreExactAwayFromBorders) {
  const int w = 120, h = 100;
  const double x0 = 60, y0 = 50;
  const double a = 0.04, b = 0.015, c = -0.03, gx = 3, gy = -5;
  cv::Mat ramp(h, w, CV_32F), quad(h, w, CV_32F);
  for (int r = 0; r < h; ++r)
    for (int q = 0; q < w; ++q) {
      const double x = q - x0, y = r - y0;
      ramp.at<float>(r, q) = static_cast<float>(gx * x + gy * y + 500);
      quad.at<float>(r, q) = static_cast<float>(0.5 * a * x * x + b * x * y + 0.5 * c * y * y + 100);
    }
  FeatureOptions opt;
  opt.sigmas = {1.0, 2.5, 4.0};
  const FrameFeatures fr = ComputeFrameFeatures(ramp, opt);
  const FrameFeatures fq = ComputeFrameFeatures(quad, opt);
  for (std::size_t i = 0; i < opt.sigmas.size(); ++i) {
    const double s = opt.sigmas[i];
    const int rad = static_cast<int>(std::ceil(4 * s));
    for (int r = rad; r < h - rad; r += 7)
      for (int q = rad; q < w - rad; q += 7) {
        const double x = q - x0, y = r - y0;
        const auto& R = fr.scales[i];
        const auto& Q = fq.scales[i];
        EXPECT_NEAR(R.fx.at<float>(r, q), gx * s, 2e-3 * s);
        EXPECT_NEAR(R.fy.at<float>(r, q), gy * s, 2e-3 * s);
        EXPECT_NEAR(R.fxx.at<float>(r, q), 0, 2e-3 * s * s);
        EXPECT_NEAR(R.fxy.at<float>(r, q), 0, 2e-3 * s * s);
        EXPECT_NEAR(R.fyy.at<float>(r, q), 0, 2e-3 * s * s);
        EXPECT_NEAR(Q.fx.at<float>(r, q), (a * x + b * y) * s, 1e-3 * s);
        EXPECT_NEAR(Q.fy.at<float>(r, q), (b * x + c * y) * s, 1e-3 * s);
        EXPECT_NEAR(Q.fxx.at<float>(r, q), a * s * s, 1e-4 * s * s);
        EXPECT_NEAR(Q.fxy.at<float>(r, q), b * s * s, 1e-4 * s * s);
        EXPECT_NEAR(Q.fyy.at<float>(r, q), c * s * s, 1e-4 * s * s);
      }
  }
}

TEST(GaussianDerivatives, GammaOptionScalesResponses) {
  const cv::Mat img = SmoothRandomImage(50, 40, 2.0, 11);
  FeatureOptions o1;
  o1.sigmas = {3.0};
  FeatureOptions o2 = o1;
  o2.gamma_first = 0.5;
  o2.gamma_second = 1.5;
  const auto f1 = ComputeFrameFeatures(img, o1), f2 = ComputeFrameFeatures(img, o2);
  const double k1 = std::pow(3.0, -0.5);
  EXPECT_NEAR(f2.scales[0].fx.at<float>(20, 25), k1 * f1.scales[0].fx.at<float>(20, 25), 1e-3);
  EXPECT_NEAR(f2.scales[0].fxy.at<float>(20, 25), k1 * f1.scales[0].fxy.at<float>(20, 25), 1e-3);
  EXPECT_NEAR(f2.scales[0].fyy.at<float>(20, 25), k1 * f1.scales[0].fyy.at<float>(20, 25), 1e-3);
}

// (d) ROI results equal whole-image results inside the ROI (interior ROI and
// ROIs touching the image border).
TEST(GaussianDerivatives, RoiEqualsWholeImageInsideRoi) {
  cv::Mat img(100, 120, CV_8U);
  cv::RNG rng(5);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  FeatureOptions opt;
  const FrameFeatures whole = ComputeFrameFeatures(img, opt);
  EXPECT_EQ(whole.roi, cv::Rect(0, 0, 120, 100));
  for (const cv::Rect roi : {cv::Rect(30, 20, 40, 30), cv::Rect(0, 60, 50, 40),
                             cv::Rect(100, 0, 20, 7), cv::Rect(5, 5, 1, 1)}) {
    FeatureOptions o = opt;
    o.roi = roi;
    const FrameFeatures part = ComputeFrameFeatures(img, o);
    EXPECT_EQ(part.roi, roi);
    ASSERT_EQ(part.scales.size(), whole.scales.size());
    for (std::size_t i = 0; i < part.scales.size(); ++i) {
      const auto& p = part.scales[i];
      const auto& q = whole.scales[i];
      ASSERT_EQ(p.fx.size(), roi.size());
      const cv::Mat* pm[] = {&p.fx, &p.fy, &p.fxx, &p.fxy, &p.fyy};
      const cv::Mat* qm[] = {&q.fx, &q.fy, &q.fxx, &q.fxy, &q.fyy};
      for (int k = 0; k < 5; ++k) {
        EXPECT_LE(cv::norm(*pm[k], (*qm[k])(roi), cv::NORM_INF), 1e-3 * (1 + MaxAbs(*qm[k])))
            << "roi " << roi << " scale " << i << " basis " << k;
      }
    }
    // Steering by image coordinates agrees too.
    const auto a = part.SteerAt(2, roi.x + 0.3, roi.y + 0.6 * (roi.height - 1), 0.8);
    const auto b = whole.SteerAt(2, roi.x + 0.3, roi.y + 0.6 * (roi.height - 1), 0.8);
    if (roi.width > 1) {
      ASSERT_TRUE(a && b);
      EXPECT_NEAR(a->d1, b->d1, 1e-3 * (1 + std::abs(b->d1)));
      EXPECT_NEAR(a->d2, b->d2, 1e-3 * (1 + std::abs(b->d2)));
    }
    EXPECT_FALSE(part.SteerAt(0, roi.x - 0.5, roi.y, 0.0));
    EXPECT_FALSE(part.SteerAt(0, roi.x, roi.y + roi.height - 1 + 0.01, 0.0));
  }
}

// (e) Bilinear sampling is exact on a linear image; outside gives no value.
TEST(Sample, ExactOnLinearImageAndFlagsOutside) {
  cv::Mat m(7, 9, CV_32F);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) m.at<float>(r, c) = static_cast<float>(2 * c + 3 * r + 1);
  for (auto [x, y] : {std::pair{3.25, 4.75}, {0.0, 0.0}, {8.0, 6.0}, {7.9, 0.1}, {8.0, 2.5}}) {
    const auto v = Sample(m, x, y);
    ASSERT_TRUE(v) << x << "," << y;
    EXPECT_NEAR(*v, 2 * x + 3 * y + 1, 1e-5);
  }
  EXPECT_FALSE(Sample(m, -0.01, 0));
  EXPECT_FALSE(Sample(m, 0, -0.01));
  EXPECT_FALSE(Sample(m, 8.01, 0));
  EXPECT_FALSE(Sample(m, 0, 6.01));
  EXPECT_FALSE(Sample(m, std::nan(""), 1));
  EXPECT_FALSE(Sample(m, 1, std::numeric_limits<double>::infinity()));
  // Bilinear, not nearest: a non-linear image at a half-pixel gives the mean.
  cv::Mat q = (cv::Mat_<float>(2, 2) << 0, 1, 4, 9);
  EXPECT_NEAR(*Sample(q, 0.5, 0.5), 3.5, 1e-6);
  cv::Mat bytes(3, 3, CV_8U, cv::Scalar(1));
  EXPECT_THROW(Sample(bytes, 1, 1), InternalError);
}

TEST(FeatureOptions, CheckRejectsBadOptions) {
  EXPECT_NO_THROW(FeatureOptions{}.Check());
  auto bad = [](auto edit) {
    FeatureOptions o;
    edit(o);
    return o;
  };
  EXPECT_THROW(bad([](auto& o) { o.sigmas.clear(); }).Check(), InputError);
  EXPECT_THROW(bad([](auto& o) { o.sigmas = {1, 0}; }).Check(), InputError);
  EXPECT_THROW(bad([](auto& o) { o.sigmas = {-2}; }).Check(), InputError);
  EXPECT_THROW(bad([](auto& o) { o.sigmas = {std::nan("")}; }).Check(), InputError);
  EXPECT_THROW(bad([](auto& o) { o.sigmas = {300}; }).Check(), InputError);
  EXPECT_THROW(bad([](auto& o) { o.roi = cv::Rect(0, 0, -1, 5); }).Check(), InputError);
  EXPECT_THROW(bad([](auto& o) { o.gamma_first = std::nan(""); }).Check(), InputError);
  EXPECT_THROW(bad([](auto& o) { o.gamma_second = INFINITY; }).Check(), InputError);

  const cv::Mat grey(20, 30, CV_8U, cv::Scalar(9));
  EXPECT_THROW(ComputeFrameFeatures(cv::Mat(), {}), InputError);
  EXPECT_THROW(ComputeFrameFeatures(cv::Mat(20, 30, CV_8UC3), {}), InputError);
  EXPECT_THROW(ComputeFrameFeatures(cv::Mat(20, 30, CV_64F), {}), InputError);
  EXPECT_THROW(ComputeFrameFeatures(grey, bad([](auto& o) { o.roi = cv::Rect(25, 0, 10, 5); })),
               InputError);
  EXPECT_THROW(ComputeFrameFeatures(grey, bad([](auto& o) { o.roi = cv::Rect(-1, 0, 10, 5); })),
               InputError);
  EXPECT_THROW(ComputeFrameFeatures(grey, bad([](auto& o) { o.sigmas.clear(); })), InputError);
  const FrameFeatures ff = ComputeFrameFeatures(grey, {});
  EXPECT_THROW(ff.SteerAt(3, 1, 1, 0), InternalError);
  // A constant image has zero derivatives everywhere (border included).
  EXPECT_LE(MaxAbs(ff.scales[2].fx), 1e-4);
  EXPECT_LE(MaxAbs(ff.scales[2].fyy), 1e-4);
}

}  // namespace
}  // namespace conetrack::image

namespace conetrack::image {
namespace {

TEST(FrameFeatures, InterleavedGradientsHoldEveryScalesFirstDerivatives) {
  cv::Mat grey(60, 80, CV_8UC1);
  cv::randu(grey, 0, 255);
  FeatureOptions options;
  options.roi = cv::Rect(10, 5, 40, 30);
  options.second_order = false;
  const FrameFeatures f = ComputeFrameFeatures(grey, options);
  ASSERT_EQ(f.gradients.channels(), 6);
  ASSERT_EQ(f.gradients.size(), options.roi.size());
  EXPECT_TRUE(f.scales[0].fxx.empty());
  std::vector<cv::Mat> channels;
  cv::split(f.gradients, channels);
  for (int s = 0; s < 3; ++s) {
    EXPECT_EQ(cv::norm(channels[2 * s], f.scales[s].fx, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(channels[2 * s + 1], f.scales[s].fy, cv::NORM_INF), 0.0);
  }
  const auto steered = f.SteerAt(1, 20.5, 12.25, 0.3);
  ASSERT_TRUE(steered.has_value());
  EXPECT_TRUE(std::isnan(steered->d2));
}

// ComputeFrameFeatures spreads its filterings over the OpenMP threads: every
// response must still be its own filtering (the kernels of the header, on the
// whole image), bit for bit, and in its own place, whatever the thread count.
TEST(FrameFeatures, EachResponseIsItsOwnFilteringForAnyThreadCount) {
  cv::Mat grey(72, 96, CV_8UC1);
  cv::randu(grey, 0, 255);
  FeatureOptions options;
  options.second_order = true;
  options.ridge_sigmas = {2.0, 4.0};
  options.pyramid_levels = 2;
  cv::Mat src;
  grey.convertTo(src, CV_32F);
  const auto filtered = [&](const cv::Mat& kx, const cv::Mat& ky) {
    cv::Mat dst;
    cv::sepFilter2D(src, dst, CV_32F, kx, ky, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT);
    return dst;
  };
  const auto same = [](const cv::Mat& a, const cv::Mat& b) {
    return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
  };
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    const FrameFeatures f = ComputeFrameFeatures(grey, options);
    ASSERT_EQ(f.scales.size(), options.sigmas.size());
    for (const ScaleResponses& r : f.scales) {
      const double s = r.sigma, g1 = std::pow(s, options.gamma_first),
                   g2 = std::pow(s, options.gamma_second);
      const cv::Mat k0 = GaussianDerivativeKernel(s, 0), k1 = GaussianDerivativeKernel(s, 1),
                    k2 = GaussianDerivativeKernel(s, 2);
      EXPECT_TRUE(same(r.fx, filtered(k1 * g1, k0))) << threads << " threads, sigma " << s;
      EXPECT_TRUE(same(r.fy, filtered(k0, k1 * g1))) << threads << " threads, sigma " << s;
      EXPECT_TRUE(same(r.fxx, filtered(k2 * g2, k0))) << threads << " threads, sigma " << s;
      EXPECT_TRUE(same(r.fyy, filtered(k0, k2 * g2))) << threads << " threads, sigma " << s;
      EXPECT_TRUE(same(r.fxy, filtered(k1 * g2, k1))) << threads << " threads, sigma " << s;
    }
    ASSERT_EQ(f.hessians.size(), options.ridge_sigmas.size());
    for (std::size_t i = 0; i < f.hessians.size(); ++i) {
      const double s = options.ridge_sigmas[i], g2 = std::pow(s, options.gamma_second);
      const cv::Mat k0 = GaussianDerivativeKernel(s, 0), k1 = GaussianDerivativeKernel(s, 1),
                    k2 = GaussianDerivativeKernel(s, 2);
      std::vector<cv::Mat> h;
      cv::split(f.hessians[i], h);
      ASSERT_EQ(h.size(), 3u);
      EXPECT_TRUE(same(h[0], filtered(k2 * g2, k0))) << threads << " threads, ridge sigma " << s;
      EXPECT_TRUE(same(h[1], filtered(k1 * g2, k1))) << threads << " threads, ridge sigma " << s;
      EXPECT_TRUE(same(h[2], filtered(k0, k2 * g2))) << threads << " threads, ridge sigma " << s;
    }
    const std::vector<cv::Mat> pyramid =
        GreyPyramid(grey, options.pyramid_levels, options.pyramid_sigma);
    ASSERT_EQ(f.levels.size(), pyramid.size());
    for (std::size_t l = 0; l < pyramid.size(); ++l)
      EXPECT_TRUE(same(f.levels[l], pyramid[l])) << threads << " threads, level " << l;
  }
  omp_set_num_threads(saved);
}

}  // namespace
}  // namespace conetrack::image
