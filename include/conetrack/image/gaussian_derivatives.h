// Scale-normalised Gaussian derivatives of a grey image, computed once per
// frame, and steering of them to any orientation at a point.
//
// Coordinates: x to the right, y down, (0, 0) the centre of the top-left
// pixel; pixel (col, row) has its centre at (x, y) = (col, row). An angle
// theta is measured from +x towards +y (i.e. clockwise on the screen).
//
// Maths. With the Gaussian g(u; s) = exp(-u^2 / (2 s^2)) / (sqrt(2 pi) s) and
// L = g(.; sigma) (x) g(.; sigma) * f the scale-space image, the stored basis is
//   f_x  = sigma^g1 L_x,   f_y  = sigma^g1 L_y,
//   f_xx = sigma^g2 L_xx,  f_xy = sigma^g2 L_xy,  f_yy = sigma^g2 L_yy,
// Lindeberg's gamma-normalised derivatives (Lindeberg, "Edge detection and
// ridge detection with automatic scale selection", IJCV 30(2), 1998), written
// with sigma (= sqrt(t)): sigma^gamma_n d^n <=> t^(gamma_n/2) d^n.
// Defaults g1 = 1, g2 = 2 (gamma = derivative order): then sigma^n d^n is
// dimensionless, so the responses are scale invariant (an image magnified by k
// gives, at scale k sigma, the same values), which is what a likelihood that
// compares responses of limbs of any image size needs. Scale *selection* needs
// other exponents (derived in tests/image/scale_selection_test.cc):
//   - blurred step edge of blur s_e: sigma^a |L_x| at the edge peaks at
//     sigma^2 = a s_e^2 / (1 - a); with a = 1 it grows monotonically (no
//     peak); a = 1/2 (Lindeberg's gamma_edge = 1/2) peaks at sigma = s_e;
//   - bright bar of width w: sigma^a |L_xx| at its centre peaks at
//     sigma = w / (2 sqrt(3 - a)); a = 2 gives sigma = w / 2, a = 3/2
//     (Lindeberg's gamma_ridge = 3/4) gives w / sqrt(6).
// Both exponents are options.
//
// Steering (Freeman & Adelson, "The design and use of steerable filters",
// PAMI 13(9), 1991): with the unit direction u = (cos theta, sin theta),
//   first derivative along u:   f_u  = cos f_x + sin f_y,
//   second derivative along u:  f_uu = cos^2 f_xx + 2 cos sin f_xy + sin^2 f_yy,
// exact for Gaussian derivatives, so no image is filtered per particle: the
// basis is sampled (bilinearly) and combined.
//
// Implementation: separable correlation (cv::sepFilter2D) with sampled
// Gaussian derivative kernels of radius ceil(4 sigma), border
// cv::BORDER_REFLECT. The sampled kernels are normalised so that the smoothing
// kernel sums to 1, the first-derivative kernel gives exactly 1 on the ramp
// u and the second-derivative kernel sums to 0 and gives exactly 2 on u^2;
// hence linear and quadratic images have exact derivatives away from borders.
// With an ROI, the image is filtered on the ROI grown by the largest kernel
// radius (clipped to the image, where the reflection is the whole image's),
// so results inside the ROI equal the whole-image results.
#pragma once

#include <opencv2/core.hpp>

#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include "conetrack/core/options.h"

namespace conetrack::image {

struct FeatureOptions {
  std::vector<double> sigmas = {1, 2, 4};  // px, each finite and in (0, 256]
  // Width or height 0 = whole image. Not in the table: a run-time value (the
  // region a caller needs this frame, e.g. around the particles), not a setting.
  cv::Rect roi;
  double gamma_first = 1.0;                 // exponent of sigma for f_x, f_y
  double gamma_second = 2.0;                // exponent of sigma for f_xx, f_xy, f_yy
  // Compute f_xx, f_xy, f_yy. The edge cue needs only the first derivatives;
  // skipping the second saves three of the five filterings per scale.
  bool second_order = true;
  // Scales (px) of the ridge cue's second derivatives, stored interleaved in
  // FrameFeatures::hessians (independent of `sigmas` and `second_order`:
  // ridges of limbs need larger scales than edges, and only f_xx, f_xy,
  // f_yy). Empty = none. Same bounds as sigmas.
  std::vector<double> ridge_sigmas;
  // Levels of the grey pyramid for the flow cue (FrameFeatures::levels),
  // >= 0 (0 = none); the whole image, not the ROI (the previous frame's
  // points of a particle can be anywhere).
  int pyramid_levels = 0;
  // Pre-smoothing of pyramid level 0 (px, Gaussian sigma), >= 0; sensor noise
  // in a temporal difference is halved at sigma ~1.
  double pyramid_sigma = 1.0;
  // The fields' table (core/options.h), all but roi.
  void VisitFields(OptionVisitor& v);
  // Throws InputError on no sigmas, a sigma not finite or outside (0, 256], a
  // negative ROI size or a non-finite gamma.
  void Check() const;
};

// Responses at one scale; each CV_32F of the ROI's size, element (r, c) is
// image pixel (roi.x + c, roi.y + r).
struct ScaleResponses {
  double sigma = 0;
  cv::Mat fx, fy, fxx, fxy, fyy;  // fxx, fxy, fyy empty unless second_order
};

struct SteeredResponse {
  double d1 = 0;  // first derivative along (cos theta, sin theta)
  double d2 = 0;  // second derivative along (cos theta, sin theta)
};

struct FrameFeatures {
  std::vector<ScaleResponses> scales;  // in the order of FeatureOptions::sigmas
  cv::Rect roi;                        // stored region, in image pixels
  cv::Size image_size;                 // size of the frame the features came from
  double gamma_first = 1.0;
  double gamma_second = 2.0;
  // The first derivatives of every scale interleaved, CV_32FC(2 S) of the
  // ROI's size: channels (f_x, f_y) of scale 0, then of scale 1, ... One
  // bilinear fetch of four neighbours then serves all scales, which is what
  // makes the per-particle edge samples cheap (likelihood/edge_cue.h).
  // Empty beyond CV_CN_MAX / 2 = 256 scales (OpenCV's channel limit; scale
  // selection studies use many).
  cv::Mat gradients;
  // Ridge scales (FeatureOptions::ridge_sigmas): per scale, CV_32FC3 of the
  // ROI's size with channels (f_xx, f_xy, f_yy) = sigma^g2 (L_xx, L_xy, L_yy).
  std::vector<double> ridge_sigmas;
  std::vector<cv::Mat> hessians;
  // Grey pyramid of the frame (FeatureOptions::pyramid_levels), CV_32FC1 of
  // the whole image: level 0 the image smoothed by pyramid_sigma, level l + 1
  // cv::pyrDown of level l. A pixel (x, y) of level 0 is (x / 2^l, y / 2^l)
  // of level l (pyrDown keeps pixel centres at 2 i). The flow cue reads the
  // levels of frame t and, from the tracker, of frame t - 1.
  std::vector<cv::Mat> levels;
  std::vector<cv::Mat> previous_levels;  // empty on the first frame

  // Steered responses at image point (x, y) for scale index `scale`;
  // std::nullopt when (x, y) is outside the stored region; d2 is NaN when the
  // second derivatives were not computed. Throws
  // InternalError (CONETRACK_CHECK) on a bad scale index.
  std::optional<SteeredResponse> SteerAt(std::size_t scale, double x, double y,
                                         double theta) const;
};

// Throws InputError on an empty image, an image that is not single-channel
// CV_8U or CV_32F, bad options or an ROI not inside the image.
FrameFeatures ComputeFrameFeatures(const cv::Mat& grey, const FeatureOptions& options);

// The grey pyramid of FrameFeatures::levels: `levels` >= 1 CV_32FC1 images
// (level 0 = grey smoothed by `sigma` px, 0 = unsmoothed; then cv::pyrDown).
std::vector<cv::Mat> GreyPyramid(const cv::Mat& grey, int levels, double sigma);

// Bilinear sample of a single-channel CV_32F `mat` at (x, y) in its own pixel
// coordinates (pixel centres at integers). std::nullopt when the point is
// outside [0, cols - 1] x [0, rows - 1] (or not finite). Throws InternalError
// on a mat that is not CV_32FC1.
std::optional<float> Sample(const cv::Mat& mat, double x, double y);

// The edge and ridge responses of the learned likelihood (Sidenbladh &
// Black, IJCV 2003, Sec. 5-6, and Sidenbladh's thesis, Ch. 5), for a limb
// boundary or axis of orientation theta in this header's convention (from +x
// towards +y, y down: the line runs along (cos theta, sin theta)):
//   f_e = sin(theta) f_x - cos(theta) f_y,
// the first derivative along the line's normal (sin theta, -cos theta), i.e.
// across the boundary. (The thesis writes sin f_x + cos f_y with theta
// counted the other way, y up; with theta -> -theta that is -f_e here, the
// same response up to the sign, which the edge cue drops, edge_cue.h.) And
//   f_r = |f_nn| - |f_tt|,
//   f_nn = sin^2 f_xx + cos^2 f_yy - 2 sin cos f_xy  (across the limb),
//   f_tt = cos^2 f_xx + sin^2 f_yy + 2 sin cos f_xy  (along the limb),
// the thesis's ridge response: an elongated bright or dark bar across which
// the second derivative is strong and along which it is weak responds; an
// edge (f_nn = 0 at its centre) or a blob (|f_nn| = |f_tt|) does not.
inline double EdgeResponse(double fx, double fy, double theta);
inline double RidgeResponse(double fxx, double fxy, double fyy, double theta);

// Steering formulas above, on already sampled basis values.
inline double SteerFirst(double fx, double fy, double theta);
inline double SteerSecond(double fxx, double fxy, double fyy, double theta);

// Correlation kernels of radius ceil(4 sigma) (size 2 r + 1, CV_64F column),
// order 0, 1 or 2, normalised as described above; un-normalised in sigma
// (i.e. plain derivatives). Exposed for tests.
cv::Mat GaussianDerivativeKernel(double sigma, int order);

}  // namespace conetrack::image

inline double conetrack::image::SteerFirst(double fx, double fy, double theta) {
  return std::cos(theta) * fx + std::sin(theta) * fy;
}

inline double conetrack::image::EdgeResponse(double fx, double fy, double theta) {
  return std::sin(theta) * fx - std::cos(theta) * fy;
}

inline double conetrack::image::RidgeResponse(double fxx, double fxy, double fyy,
                                              double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double across = s * s * fxx + c * c * fyy - 2 * s * c * fxy;
  const double along = c * c * fxx + s * s * fyy + 2 * s * c * fxy;
  return std::abs(across) - std::abs(along);
}

inline double conetrack::image::SteerSecond(double fxx, double fxy, double fyy,
                                            double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return c * c * fxx + 2 * c * s * fxy + s * s * fyy;
}
