#include "conetrack/image/gaussian_derivatives.h"

#include "conetrack/core/error.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

namespace conetrack::image {

namespace {

constexpr double kMaxSigma = 256.0;

int KernelRadius(double sigma) { return static_cast<int>(std::ceil(4.0 * sigma)); }

cv::Mat Filter(const cv::Mat& src, const cv::Mat& kx, const cv::Mat& ky) {
  cv::Mat dst;
  cv::sepFilter2D(src, dst, CV_32F, kx, ky, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT);
  return dst;
}


// (f_x, f_y) of every scale as the channels of one mat (FrameFeatures::gradients).
cv::Mat InterleaveGradients(const std::vector<ScaleResponses>& scales) {
  std::vector<cv::Mat> channels;
  for (const ScaleResponses& r : scales) {
    channels.push_back(r.fx);
    channels.push_back(r.fy);
  }
  cv::Mat out;
  cv::merge(channels, out);
  return out;
}

// One separable filtering of the frame into *out: sepFilter2D's kernelX
// runs along x (columns), kernelY along y (rows).
struct FilterJob {
  cv::Mat kx, ky;
  cv::Mat* out;
};

// The filterings of the scales' responses (f_x, f_y, and f_xx, f_yy, f_xy
// with second_order; scales[i].sigma set) and of the ridge scales' Hessian
// channels (f_xx, f_xy, f_yy), each into its place.
std::vector<FilterJob> FilterJobs(const FeatureOptions& options,
                                  std::vector<ScaleResponses>* scales,
                                  std::vector<std::array<cv::Mat, 3>>* hessian_channels) {
  scales->resize(options.sigmas.size());
  hessian_channels->resize(options.ridge_sigmas.size());
  std::vector<FilterJob> jobs;
  for (std::size_t i = 0; i < options.sigmas.size(); ++i) {
    const double s = options.sigmas[i];
    ScaleResponses& r = (*scales)[i];
    r.sigma = s;
    const cv::Mat k0 = GaussianDerivativeKernel(s, 0);
    const cv::Mat d1 = GaussianDerivativeKernel(s, 1);
    const cv::Mat k1 = d1 * std::pow(s, options.gamma_first);
    jobs.push_back({k1, k0, &r.fx});
    jobs.push_back({k0, k1, &r.fy});
    if (options.second_order) {
      const double g2 = std::pow(s, options.gamma_second);
      const cv::Mat k2 = GaussianDerivativeKernel(s, 2) * g2;
      jobs.push_back({k2, k0, &r.fxx});
      jobs.push_back({k0, k2, &r.fyy});
      jobs.push_back({d1 * g2, d1, &r.fxy});  // f_xy: sigma^g2 (d_x)(d_y)
    }
  }
  for (std::size_t i = 0; i < options.ridge_sigmas.size(); ++i) {
    const double s = options.ridge_sigmas[i];
    const double norm = std::pow(s, options.gamma_second);
    const cv::Mat k0 = GaussianDerivativeKernel(s, 0);
    const cv::Mat k1 = GaussianDerivativeKernel(s, 1);
    const cv::Mat k2 = GaussianDerivativeKernel(s, 2) * norm;
    std::array<cv::Mat, 3>& h = (*hessian_channels)[i];
    jobs.push_back({k2, k0, &h[0]});
    jobs.push_back({k1 * norm, k1, &h[1]});
    jobs.push_back({k0, k2, &h[2]});
  }
  return jobs;
}

// Every job applied to src and cut to `local`, and `also()` (the pyramid),
// spread over the OpenMP threads: the filterings are independent and each
// is computed as alone, so the features are the same bit for bit whatever
// the thread count. Longest first (taps per pixel), so that two threads
// finish together; `also` goes first, it filters the whole image.
template <class Also>
void RunFilterJobs(const cv::Mat& src, const cv::Rect& local, std::vector<FilterJob> jobs,
                   Also&& also) {
  std::stable_sort(jobs.begin(), jobs.end(), [](const FilterJob& a, const FilterJob& b) {
    return a.kx.rows + a.ky.rows > b.kx.rows + b.ky.rows;
  });
  const int n = static_cast<int>(jobs.size());
  std::exception_ptr error;  // an exception must not leave the parallel region
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = -1; k < n; ++k) {
    try {
      if (k < 0) {
        also();
      } else {
        *jobs[k].out = Filter(src, jobs[k].kx, jobs[k].ky)(local).clone();
      }
    } catch (...) {
#pragma omp critical(conetrack_image_filter_jobs)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace

void FeatureOptions::VisitFields(OptionVisitor& v) {
  const Range sigma = Range::OpenClosed(0, kMaxSigma);
  v.Numbers("sigmas", &sigmas, sigma, "Scales of the derivatives (px), each in (0, 256]");
  // roi: not a setting (the header).
  v.Number("gamma_first", &gamma_first, Range::Any(),
           "Exponent of sigma normalising the first derivatives f_x, f_y");
  v.Number("gamma_second", &gamma_second, Range::Any(),
           "Exponent of sigma normalising the second derivatives f_xx, f_xy, f_yy");
  BoolField(v, "second_order", &second_order,
            "Compute the second derivatives at `sigmas` (the edge cue needs only the first)");
  v.Numbers("ridge_sigmas", &ridge_sigmas, sigma,
            "Scales of the ridge cue's second derivatives (px), each in (0, 256]; empty = none");
  v.Integer("pyramid_levels", &pyramid_levels, Range::Closed(0, 8),
            "Levels of the grey pyramid of the flow cue (0 = none)");
  v.Number("pyramid_sigma", &pyramid_sigma, Range::AtLeast(0),
           "Gaussian pre-smoothing of pyramid level 0 (px)");
}

void FeatureOptions::Check() const {
  if (sigmas.empty()) throw InputError("image features: sigmas must not be empty");
  CheckFieldsOf(*this, "image features");
  if (roi.width < 0 || roi.height < 0)
    throw InputError(fmt::format("image features: roi size must be >= 0 (got {} x {})", roi.width,
                                 roi.height));
}

cv::Mat GaussianDerivativeKernel(double sigma, int order) {
  CONETRACK_CHECK(std::isfinite(sigma) && sigma > 0, "sigma must be > 0 (got {})", sigma);
  CONETRACK_CHECK(order >= 0 && order <= 2, "order must be 0, 1 or 2 (got {})", order);
  const int r = KernelRadius(sigma);
  cv::Mat k(2 * r + 1, 1, CV_64F);
  const double s2 = sigma * sigma;
  // Correlation kernel k(i) = g^(n)(-i): out(x) = sum_i k(i) f(x + i).
  for (int i = -r; i <= r; ++i) {
    const double g = std::exp(-0.5 * i * i / s2);
    double v = g;
    if (order == 1) v = (i / s2) * g;                  // -g'(i) = g'(-i)
    if (order == 2) v = (i * i / s2 - 1.0) / s2 * g;  // g''(i)
    k.at<double>(i + r) = v;
  }
  if (order == 0) {
    k /= cv::sum(k)[0];
  } else if (order == 1) {
    double m = 0;
    for (int i = -r; i <= r; ++i) m += k.at<double>(i + r) * i;
    k /= m;  // ramp u -> 1
  } else {
    const double mean = cv::sum(k)[0] / k.rows;
    k -= mean;  // constant -> 0
    double m = 0;
    for (int i = -r; i <= r; ++i) m += k.at<double>(i + r) * i * i;
    k *= 2.0 / m;  // u^2 -> 2
  }
  return k;
}

FrameFeatures ComputeFrameFeatures(const cv::Mat& grey, const FeatureOptions& options) {
  options.Check();
  if (grey.empty()) throw InputError("image features: the image is empty");
  if (grey.type() != CV_8UC1 && grey.type() != CV_32FC1)
    throw InputError(fmt::format(
        "image features: the image must be single-channel CV_8U or CV_32F (got type {})",
        grey.type()));
  const cv::Rect whole(0, 0, grey.cols, grey.rows);
  const cv::Rect roi = options.roi.empty() ? whole : options.roi;
  if (roi.width <= 0 || roi.height <= 0 || (roi & whole) != roi)
    throw InputError(fmt::format("image features: roi ({}, {}, {} x {}) must be non-empty and inside "
                                 "the {} x {} image",
                                 roi.x, roi.y, roi.width, roi.height, grey.cols, grey.rows));

  int margin = 0;
  for (double s : options.sigmas) margin = std::max(margin, KernelRadius(s));
  for (double s : options.ridge_sigmas) margin = std::max(margin, KernelRadius(s));
  const cv::Rect grown =
      cv::Rect(roi.x - margin, roi.y - margin, roi.width + 2 * margin, roi.height + 2 * margin) &
      whole;
  cv::Mat src;  // a fresh float copy: filtering never reads outside `grown`
  grey(grown).convertTo(src, CV_32F);
  const cv::Rect local(roi.x - grown.x, roi.y - grown.y, roi.width, roi.height);

  FrameFeatures out;
  out.roi = roi;
  out.image_size = grey.size();
  out.gamma_first = options.gamma_first;
  out.gamma_second = options.gamma_second;
  std::vector<std::array<cv::Mat, 3>> hessian_channels;
  RunFilterJobs(src, local, FilterJobs(options, &out.scales, &hessian_channels), [&] {
    if (options.pyramid_levels > 0)
      out.levels = GreyPyramid(grey, options.pyramid_levels, options.pyramid_sigma);
  });
  if (2 * out.scales.size() <= CV_CN_MAX) out.gradients = InterleaveGradients(out.scales);
  out.ridge_sigmas = options.ridge_sigmas;
  for (const std::array<cv::Mat, 3>& channels : hessian_channels) {
    cv::Mat hessian;
    cv::merge(channels.data(), channels.size(), hessian);
    out.hessians.push_back(std::move(hessian));
  }
  return out;
}

std::vector<cv::Mat> GreyPyramid(const cv::Mat& grey, int levels, double sigma) {
  CONETRACK_CHECK(levels >= 1 && std::isfinite(sigma) && sigma >= 0,
                  "GreyPyramid: levels {} must be >= 1 and sigma {} >= 0", levels, sigma);
  CONETRACK_CHECK(!grey.empty() && grey.channels() == 1, "GreyPyramid: needs a grey image");
  std::vector<cv::Mat> out(levels);
  grey.convertTo(out[0], CV_32F);
  if (sigma > 0) {
    const cv::Mat k0 = GaussianDerivativeKernel(sigma, 0);
    out[0] = Filter(out[0], k0, k0);
  }
  for (int l = 1; l < levels; ++l) cv::pyrDown(out[l - 1], out[l], cv::Size(), cv::BORDER_REFLECT);
  return out;
}

std::optional<float> Sample(const cv::Mat& mat, double x, double y) {
  CONETRACK_CHECK(mat.type() == CV_32FC1, "Sample needs a CV_32FC1 mat (got type {})", mat.type());
  if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  if (mat.empty() || x < 0 || y < 0 || x > mat.cols - 1 || y > mat.rows - 1) return std::nullopt;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const int x1 = std::min(x0 + 1, mat.cols - 1), y1 = std::min(y0 + 1, mat.rows - 1);
  const double ax = x - x0, ay = y - y0;
  const float* r0 = mat.ptr<float>(y0);
  const float* r1 = mat.ptr<float>(y1);
  const double top = (1 - ax) * r0[x0] + ax * r0[x1];
  const double bottom = (1 - ax) * r1[x0] + ax * r1[x1];
  return static_cast<float>((1 - ay) * top + ay * bottom);
}

std::optional<SteeredResponse> FrameFeatures::SteerAt(std::size_t scale, double x, double y,
                                                      double theta) const {
  CONETRACK_CHECK(scale < scales.size(), "scale index {} out of range (have {})", scale,
                  scales.size());
  const ScaleResponses& s = scales[scale];
  const double lx = x - roi.x, ly = y - roi.y;
  const auto fx = Sample(s.fx, lx, ly);
  if (!fx) return std::nullopt;
  const double fy = *Sample(s.fy, lx, ly);
  if (s.fxx.empty()) {
    return SteeredResponse{SteerFirst(*fx, fy, theta), std::numeric_limits<double>::quiet_NaN()};
  }
  const double fxx = *Sample(s.fxx, lx, ly);
  const double fxy = *Sample(s.fxy, lx, ly);
  const double fyy = *Sample(s.fyy, lx, ly);
  return SteeredResponse{SteerFirst(*fx, fy, theta), SteerSecond(fxx, fxy, fyy, theta)};
}

}  // namespace conetrack::image
