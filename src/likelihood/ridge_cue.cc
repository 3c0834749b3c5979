#include "conetrack/likelihood/ridge_cue.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

#include "conetrack/core/error.h"
#include "conetrack/likelihood/occlusion.h"

namespace conetrack::likelihood {

namespace {

constexpr int kMaxSamplesPerAxis = 256;

// The rule of limb2d.h MatchedRidgeScale (the index of `sigmas`, increasing,
// nearest to width / 2 in log scale, ties to the smaller) as thresholds on the
// width: index i + 1 is nearer than i iff log(w / 2) > (log s_i + log s_{i+1})
// / 2, i.e. w > 2 sqrt(s_i s_{i+1}). Precomputed once, so that a point costs a
// few comparisons instead of a logarithm.
std::vector<double> WidthThresholds(const std::vector<double>& sigmas) {
  std::vector<double> thresholds;
  for (std::size_t i = 0; i + 1 < sigmas.size(); ++i)
    thresholds.push_back(2.0 * std::sqrt(sigmas[i] * sigmas[i + 1]));
  return thresholds;
}

int ScaleOfWidth(const std::vector<double>& thresholds, double width_px) {
  int index = 0;
  for (double t : thresholds) index += width_px > t;  // NaN or <= 0 width: the smallest
  return index;
}

// One ridge scale's interleaved (f_xx, f_xy, f_yy) as a raw array.
struct HessianImage {
  const float* data;
  size_t row_stride;  // floats
  int cols, rows;
  double max_x, max_y;  // cols - 1, rows - 1
  bool gather;          // every tap's index y * row_stride + 3 x + 2 fits an int (RidgeAt4)
};

// f_r (image/gaussian_derivatives.h RidgeResponse) from the bilinearly
// interpolated basis at (x, y), relative to the ROI; 0 outside it. (c, s) =
// (cos theta, sin theta) of the axis.
double RidgeAt(const HessianImage& h, double x, double y, double c, double s) {
  if (!(x >= 0 && y >= 0 && x <= h.max_x && y <= h.max_y)) return 0.0;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, h.cols - 1), y1 = std::min(y0 + 1, h.rows - 1);
  const double ax = x - x0, ay = y - y0;
  const float* r0 = h.data + y0 * h.row_stride;
  const float* r1 = h.data + y1 * h.row_stride;
  const float* p00 = r0 + 3 * x0;
  const float* p01 = r0 + 3 * x1;
  const float* p10 = r1 + 3 * x0;
  const float* p11 = r1 + 3 * x1;
  const double w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay);
  const double w10 = (1 - ax) * ay, w11 = ax * ay;
  double f[3];
  for (int ch = 0; ch < 3; ++ch)
    f[ch] = w00 * p00[ch] + w01 * p01[ch] + w10 * p10[ch] + w11 * p11[ch];
  const double fxx = f[0], fxy = f[1], fyy = f[2];
  const double across = s * s * fxx + c * c * fyy - 2 * s * c * fxy;
  const double along = c * c * fxx + s * s * fyy + 2 * s * c * fxy;
  return std::abs(across) - std::abs(along);
}

#if defined(__AVX2__) && defined(__FMA__)
// RidgeAt at four points of one scale, lane by lane the same operations (so
// the same doubles); a lane outside the ROI reads pixel (0, 0) and gives 0.
__m256d RidgeAt4(const HessianImage& h, __m256d x, __m256d y, double c_scalar, double s_scalar) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256d inside = _mm256_and_pd(
      _mm256_and_pd(_mm256_cmp_pd(x, zero, _CMP_GE_OQ), _mm256_cmp_pd(y, zero, _CMP_GE_OQ)),
      _mm256_and_pd(_mm256_cmp_pd(x, _mm256_set1_pd(h.max_x), _CMP_LE_OQ),
                    _mm256_cmp_pd(y, _mm256_set1_pd(h.max_y), _CMP_LE_OQ)));
  x = _mm256_and_pd(x, inside);
  y = _mm256_and_pd(y, inside);
  const __m128i one = _mm_set1_epi32(1);
  const __m128i x0 = _mm256_cvttpd_epi32(x), y0 = _mm256_cvttpd_epi32(y);
  const __m128i x1 = _mm_min_epi32(_mm_add_epi32(x0, one), _mm_set1_epi32(h.cols - 1));
  const __m128i y1 = _mm_min_epi32(_mm_add_epi32(y0, one), _mm_set1_epi32(h.rows - 1));
  const __m256d ax = x - _mm256_cvtepi32_pd(x0), ay = y - _mm256_cvtepi32_pd(y0);
  const __m128i stride = _mm_set1_epi32(static_cast<int>(h.row_stride));
  const __m128i r0 = _mm_mullo_epi32(y0, stride), r1 = _mm_mullo_epi32(y1, stride);
  const __m128i c0 = _mm_mullo_epi32(x0, _mm_set1_epi32(3));
  const __m128i c1 = _mm_mullo_epi32(x1, _mm_set1_epi32(3));
  const __m128i i00 = _mm_add_epi32(r0, c0), i01 = _mm_add_epi32(r0, c1);
  const __m128i i10 = _mm_add_epi32(r1, c0), i11 = _mm_add_epi32(r1, c1);
  // RidgeAt's expressions on four lanes (GCC contracts them as there).
  const __m256d one_d = _mm256_set1_pd(1.0);
  const __m256d w00 = (one_d - ax) * (one_d - ay), w01 = ax * (one_d - ay);
  const __m256d w10 = (one_d - ax) * ay, w11 = ax * ay;
  __m256d f[3];
  for (int ch = 0; ch < 3; ++ch) {
    const float* d = h.data + ch;
    const __m256d p00 = _mm256_cvtps_pd(_mm_i32gather_ps(d, i00, 4));
    const __m256d p01 = _mm256_cvtps_pd(_mm_i32gather_ps(d, i01, 4));
    const __m256d p10 = _mm256_cvtps_pd(_mm_i32gather_ps(d, i10, 4));
    const __m256d p11 = _mm256_cvtps_pd(_mm_i32gather_ps(d, i11, 4));
    f[ch] = w00 * p00 + w01 * p01 + w10 * p10 + w11 * p11;
  }
  const __m256d fxx = f[0], fxy = f[1], fyy = f[2];
  const __m256d c = _mm256_set1_pd(c_scalar), s = _mm256_set1_pd(s_scalar);
  const __m256d two = _mm256_set1_pd(2.0);
  const __m256d across = s * s * fxx + c * c * fyy - two * s * c * fxy;
  const __m256d along = c * c * fxx + s * s * fyy + two * s * c * fxy;
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m256d response = _mm256_andnot_pd(sign, across) - _mm256_andnot_pd(sign, along);
  return _mm256_and_pd(response, inside);
}
#endif

// responses[k] = RidgeAt(hessians[scales[k]], xs[k], ys[k], c, s) for k < n;
// with AVX2 four points at a time where four in a row share a scale (along
// an axis the width, so the scale, changes rarely).
void RidgeResponses(const std::array<HessianImage, RidgeCue::kMaxScales>& hessians, int n,
                    const int* scales, const double* xs, const double* ys, double c, double s,
                    double* responses) {
  int k = 0;
  while (k < n) {
#if defined(__AVX2__) && defined(__FMA__)
    const int scale = scales[k];
    if (k + 4 <= n && scales[k + 1] == scale && scales[k + 2] == scale && scales[k + 3] == scale &&
        hessians[scale].gather) {
      _mm256_storeu_pd(responses + k, RidgeAt4(hessians[scale], _mm256_loadu_pd(xs + k),
                                               _mm256_loadu_pd(ys + k), c, s));
      k += 4;
      continue;
    }
#endif
    responses[k] = RidgeAt(hessians[scales[k]], xs[k], ys[k], c, s);
    ++k;
  }
}

// GCC 12 cannot see that the first loop below writes the world points [0, n)
// before HiddenAlong reads [0, n) (a false -Wmaybe-uninitialized, as in the
// edge cue's ScoreBoundary); zeroing them would cost time per particle.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Moves the points k < n of the axis of `cone` that no candidate in
// `occluders` hides to the front of fractions, xs and ys (pixels relative to
// the ROI at roi_x, roi_y; zs the camera depths), in their order, and returns
// their number. The world point at fraction f is proximal + f (distal -
// proximal), as the axis's camera point; the answers are HiddenBy's, point by
// point (OcclusionTest::HiddenAlong).
int KeepVisible(const OcclusionTest& occlusion, uint64_t occluders, int n,
                const body::TruncatedCone& cone, double roi_x, double roi_y, const double* zs,
                std::array<double, kMaxSamplesPerAxis>* fractions,
                std::array<double, kMaxSamplesPerAxis>* xs,
                std::array<double, kMaxSamplesPerAxis>* ys) {
  static_assert(kMaxSamplesPerAxis <= OcclusionTest::kMaxRun);
  // Coordinate by coordinate, a loop the compiler vectorises.
  std::array<double, kMaxSamplesPerAxis> x_in_world, y_in_world, z_in_world;
  const Eigen::Vector3d& start = cone.proximal;
  const Eigen::Vector3d step = cone.distal - cone.proximal;
  for (int k = 0; k < n; ++k) {
    const double fraction = (*fractions)[k];
    x_in_world[k] = start.x() + fraction * step.x();
    y_in_world[k] = start.y() + fraction * step.y();
    z_in_world[k] = start.z() + fraction * step.z();
  }
  std::array<uint8_t, kMaxSamplesPerAxis> hidden;
  occlusion.HiddenAlong(occluders, n, xs->data(), ys->data(), roi_x, roi_y, zs, x_in_world.data(),
                        y_in_world.data(), z_in_world.data(), hidden.data());
  int kept = 0;
  for (int k = 0; k < n; ++k) {
    // Without a branch on `hidden` (unpredictable): a hidden point is
    // written and then overwritten by the next one kept.
    (*fractions)[kept] = (*fractions)[k];
    (*xs)[kept] = (*xs)[k];
    (*ys)[kept] = (*ys)[k];
    kept += hidden[k] ^ 1;
  }
  return kept;
}
#pragma GCC diagnostic pop

}  // namespace

void RidgeCueOptions::VisitFields(OptionVisitor& v) {
  v.Number("sample_spacing_px", &sample_spacing_px, Range::Above(0),
           "Target spacing of the points along an axis (px)");
  v.Integer("min_samples_per_axis", &min_samples_per_axis, Range::Closed(1, kMaxSamplesPerAxis),
            "Fewest points per axis");
  v.Integer("max_samples_per_axis", &max_samples_per_axis, Range::Closed(1, kMaxSamplesPerAxis),
            "Most points per axis");
  BoolField(v, "occlusion", &occlusion, "Leave out points hidden by other parts");
  v.Number("occlusion_tolerance_mm", &occlusion_tolerance_mm, Range::AtLeast(0),
           "Depth tolerance of the occlusion test (mm)");
  v.Number("table_step", &table_step, Range::Above(0),
           "Step of the learned model's lookup tables (grey levels)");
}

void RidgeCueOptions::Check() const {
  CheckFieldsOf(*this, "ridge cue");
  if (min_samples_per_axis > max_samples_per_axis)
    throw InputError(fmt::format(
        "ridge cue: need 1 <= min_samples_per_axis <= max_samples_per_axis <= {} (got {} and {})",
        kMaxSamplesPerAxis, min_samples_per_axis, max_samples_per_axis));
}

RidgeCue::RidgeCue(const RidgeCueOptions& options, std::shared_ptr<const LikelihoodModel> model)
    : options_(options), model_(std::move(model)) {
  options_.Check();
  if (model_ == nullptr) throw InputError("ridge cue: needs a likelihood model (got none)");
  scales_ = model_->Scales("ridge");
  if (scales_.empty()) throw InputError("ridge cue: the likelihood model has no ridge histograms");
  if (scales_.size() > kMaxScales)
    throw InputError(fmt::format("ridge cue: the likelihood model has {} ridge scales (at most {})",
                                 scales_.size(), kMaxScales));
  for (double scale : scales_) {
    const CueHistogram& h = *model_->Find("ridge", scale);
    const double range = h.bin_edges.back() - h.bin_edges.front();
    // RatioTable's bound, as an input error (the model and the step are the
    // user's).
    if (!(std::ceil(range / options_.table_step) + 1 <= (1 << 16)))
      throw InputError(fmt::format(
          "ridge cue: table_step {} is too fine for the ridge histogram at scale {} (range [{}, "
          "{}]; at most {} entries)",
          options_.table_step, scale, h.bin_edges.front(), h.bin_edges.back(), 1 << 16));
    tables_.emplace_back(h, options_.table_step);
  }
  width_thresholds_ = WidthThresholds(scales_);
}

void RidgeCue::AddFeatureNeeds(image::FeatureOptions* options) const {
  options->ridge_sigmas = scales_;
}

template <typename Visit>
void RidgeCue::ForEachPoint(const CueContext& context, Visit&& visit) const {
  if (!options_.occlusion) return ForEachPointWith(context, nullptr, visit);
  WithOcclusionTest(context, options_.occlusion_tolerance_mm, [&](const OcclusionTest& occlusion) {
    ForEachPointWith(context, &occlusion, visit);
    return 0;
  });
}

template <typename Visit>
void RidgeCue::ForEachPointWith(const CueContext& context, const OcclusionTest* occlusion,
                                Visit&& visit) const {
  const camera::Camera& camera = context.camera;
  const camera::ProjectedBody& body = context.body;
  const image::FrameFeatures& frame = context.frame;
  const int num_scales = static_cast<int>(scales_.size());
  CONETRACK_CHECK(
      frame.ridge_sigmas.size() == scales_.size() && frame.hessians.size() == scales_.size(),
      "ridge cue: features of {} ridge scales ({} hessians), the model has {}",
      frame.ridge_sigmas.size(), frame.hessians.size(), scales_.size());
  std::array<HessianImage, kMaxScales> hessians;  // no allocation per call
  for (int i = 0; i < num_scales; ++i) {
    CONETRACK_CHECK(std::abs(frame.ridge_sigmas[i] - scales_[i]) <= 1e-9,
                    "ridge cue: feature ridge scale {} is {}, the model's {}", i,
                    frame.ridge_sigmas[i], scales_[i]);
    const cv::Mat& h = frame.hessians[i];
    CONETRACK_CHECK(h.type() == CV_32FC3 && h.cols == frame.roi.width && h.rows == frame.roi.height,
                    "ridge cue: hessian {} must be CV_32FC3 of the ROI's size", i);
    hessians[i] =
        HessianImage{h.ptr<float>(0),
                     h.step1(),
                     h.cols,
                     h.rows,
                     static_cast<double>(h.cols - 1),
                     static_cast<double>(h.rows - 1),
                     double(h.rows) * double(h.step1()) <= double(std::numeric_limits<int>::max())};
  }

  const Eigen::Isometry3d& cam_from_world = camera.cam_from_world();
  const bool distortion = camera.has_distortion();
  const double fx = camera.fx(), fy = camera.fy();
  // Pixel relative to the features' origin: u - roi.x = (fx X + (cx - roi.x) Z) / Z.
  const double cx = camera.cx() - frame.roi.x, cy = camera.cy() - frame.roi.y;
  const double roi_x = frame.roi.x, roi_y = frame.roi.y;
  constexpr double kInfinity = std::numeric_limits<double>::infinity();

  for (int p = 0; p < static_cast<int>(body.parts.size()); ++p) {
    const camera::ProjectedCone& part = body.parts[p];
    if (!part.in_front || !part.has_boundaries || !((context.parts >> p) & 1)) continue;
    const body::TruncatedCone& cone = body.cones[p];
    const Eigen::Vector2d axis_px = part.axis_end_px - part.axis_start_px;
    const double length_px = axis_px.norm();
    const int n = std::clamp(static_cast<int>(std::lround(length_px / options_.sample_spacing_px)),
                             options_.min_samples_per_axis, options_.max_samples_per_axis);
    // theta = atan2(axis); (c, s) its cosine and sine (theta = 0 for an axis
    // of zero image length).
    const double c = length_px > 0 ? axis_px.x() / length_px : 1.0;
    const double s = length_px > 0 ? axis_px.y() / length_px : 0.0;
    // Width at chord fraction f: the two boundary chords' points at f,
    // their difference along the axis's normal (s, -c): linear in f.
    const camera::ConeBoundary& b0 = part.boundaries[0];
    const camera::ConeBoundary& b1 = part.boundaries[1];
    const Eigen::Vector2d gap_start = b0.start_px - b1.start_px;
    const Eigen::Vector2d gap_step = (b0.end_px - b1.end_px) - gap_start;
    const double width_start = s * gap_start.x() - c * gap_start.y();
    const double width_step = s * gap_step.x() - c * gap_step.y();

    const Eigen::Vector3d start_in_cam = cam_from_world * cone.proximal;
    const Eigen::Vector3d step_in_world = cone.distal - cone.proximal;
    const Eigen::Vector3d step_in_cam = cam_from_world.linear() * step_in_world;
    const double a_x = fx * start_in_cam.x() + cx * start_in_cam.z();
    const double b_x = fx * step_in_cam.x() + cx * step_in_cam.z();
    const double a_y = fy * start_in_cam.y() + cy * start_in_cam.z();
    const double b_y = fy * step_in_cam.y() + cy * step_in_cam.z();
    const double a_z = start_in_cam.z(), b_z = step_in_cam.z();

    // Only the candidates nearer than the axis's deeper end and (without
    // distortion, where the points lie on the chord axis_start_px ->
    // axis_end_px) whose box meets the chord's can hide a point.
    uint64_t occluders = 0;
    if (occlusion != nullptr && occlusion->Candidates(p) != 0) {
      const double max_depth = std::max(a_z, a_z + b_z);
      Eigen::AlignedBox2d chord(part.axis_start_px);
      chord.extend(part.axis_end_px);
      constexpr double kChordMarginPx = 1e-3;
      const Eigen::AlignedBox2d region =
          distortion ? Eigen::AlignedBox2d(Eigen::Vector2d::Constant(-kInfinity),
                                           Eigen::Vector2d::Constant(kInfinity))
                     : Eigen::AlignedBox2d(chord.min().array() - kChordMarginPx,
                                           chord.max().array() + kChordMarginPx);
      occluders = occlusion->CandidatesIn(p, region, max_depth);
    }

    // Three passes over the axis: every point's pixel and depth (without
    // distortion a branch-free loop the compiler vectorises), then the
    // occlusion filter over the run (OcclusionTest::HiddenAlong, only when
    // some candidate can hide a point), then the responses of the points
    // kept, in the order of the points.
    const double inv_n = 1.0 / n;
    std::array<double, kMaxSamplesPerAxis> fractions, xs, ys;  // pixels relative to the ROI
    std::array<double, kMaxSamplesPerAxis> zs;                 // camera depth
    if (distortion) {
      for (int k = 0; k < n; ++k) {
        const double fraction = (k + 0.5) * inv_n;
        const Eigen::Vector2d x_px = camera.ProjectFromCam(start_in_cam + fraction * step_in_cam);
        fractions[k] = fraction;
        xs[k] = x_px.x() - roi_x;
        ys[k] = x_px.y() - roi_y;
        zs[k] = a_z + fraction * b_z;
      }
    } else {
      for (int k = 0; k < n; ++k) {
        const double fraction = (k + 0.5) * inv_n;
        const double z = a_z + fraction * b_z;
        const double inv_z = 1.0 / z;
        fractions[k] = fraction;
        xs[k] = (a_x + fraction * b_x) * inv_z;
        ys[k] = (a_y + fraction * b_y) * inv_z;
        zs[k] = z;
      }
    }
    const int num_kept = occluders != 0 ? KeepVisible(*occlusion, occluders, n, cone, roi_x, roi_y,
                                                      zs.data(), &fractions, &xs, &ys)
                                        : n;
    std::array<int, kMaxSamplesPerAxis> scales;
    for (int k = 0; k < num_kept; ++k)
      scales[k] =
          ScaleOfWidth(width_thresholds_, std::abs(width_start + fractions[k] * width_step));
    std::array<double, kMaxSamplesPerAxis> responses;
    RidgeResponses(hessians, num_kept, scales.data(), xs.data(), ys.data(), c, s, responses.data());
    for (int k = 0; k < num_kept; ++k) visit(scales[k], responses[k]);
  }
}

CueScore RidgeCue::Score(const CueContext& context) const {
  double sum = 0;
  int num_samples = 0;
  ForEachPoint(context, [&](int scale, double response) {
    sum += tables_[scale].At(static_cast<float>(response));
    ++num_samples;
  });
  return CueScore{sum, num_samples};
}

std::vector<std::vector<float>> RidgeCue::Responses(const CueContext& context) const {
  std::vector<std::vector<float>> out(scales_.size());
  ForEachPoint(context, [&](int scale, double response) {
    out[scale].push_back(static_cast<float>(response));
  });
  return out;
}

}  // namespace conetrack::likelihood
