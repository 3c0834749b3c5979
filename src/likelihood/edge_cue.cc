#include "conetrack/likelihood/edge_cue.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "conetrack/core/error.h"
#include "conetrack/likelihood/occlusion.h"

namespace conetrack::likelihood {

namespace {

constexpr int kMaxSamplesPerBoundary = OcclusionTest::kMaxRun;

// The interleaved gradient mat (FrameFeatures::gradients) as a raw array, so
// that a point's taps are a few integer operations.
struct GradientImage {
  const float* data;
  size_t row_stride;  // floats
  int channels, cols, rows;
  double max_x, max_y;  // cols - 1, rows - 1
};

// The learned model's lookup tables of every scale, concatenated (scale s
// at values + s * stride), all from response 0 at the same step; a response
// e in [0, max_response] has entry round(e * inv_step) <= stride - 1.
struct LearnedTables {
  const float* values = nullptr;
  int stride = 0;
  float inv_step = 1;
  float At(int scale, float e) const {
    return values[scale * stride + static_cast<int>(e * inv_step + 0.5f)];
  }
};

// The responses of a point (AddResponses below) read bilinear taps; kScales
// > 0 fixes the number of scales at compile time (the unrolled common case),
// 0 reads it from the image.
// What AddResponses<kScales> adds to: a double, or for kScales = 3 float
// lanes whose sum is twice the responses' (eight with AVX2 and FMA, four with
// SSE; see there).
template <int kScales>
struct AccumulatorOf {
  using type = double;
};
double SumOf(double acc) { return acc; }
#if defined(__AVX2__) && defined(__FMA__)
struct Lanes {
  __m256 v = _mm256_setzero_ps();
};
template <>
struct AccumulatorOf<3> {
  using type = Lanes;
};
double SumOf(const Lanes& acc) {
  alignas(32) float lanes[8];
  _mm256_store_ps(lanes, acc.v);
  return 0.5 * (((double{lanes[0]} + lanes[1]) + (double{lanes[2]} + lanes[3])) +
                ((double{lanes[4]} + lanes[5]) + (double{lanes[6]} + lanes[7])));
}
#elif defined(__SSE2__)
struct Lanes {
  __m128 v = _mm_setzero_ps();
};
template <>
struct AccumulatorOf<3> {
  using type = Lanes;
};
double SumOf(const Lanes& acc) {
  alignas(16) float lanes[4];
  _mm_store_ps(lanes, acc.v);
  return 0.5 * ((double{lanes[0]} + lanes[1]) + (double{lanes[2]} + lanes[3]));
}
#endif
template <int kScales>
using Accumulator = typename AccumulatorOf<kScales>::type;

// The bilinear taps of a boundary's points, as structure of arrays so that
// their computation vectorises (PrepareTaps): point k reads the gradients at
// p00 = data + top[k], p01 = p00 + dx[k] (dx = 0 on the last column), p10 =
// data + bottom[k], p11 = p10 + dx[k], with weights w00..w11; inside[k] is
// false for a point outside the image (its other entries are then unused).
// Offsets in floats fit an int32 (ScoreWith checks the image's size).
struct TapRun {
  std::array<int32_t, kMaxSamplesPerBoundary> top, bottom, dx;
  std::array<float, kMaxSamplesPerBoundary> w00, w01, w10, w11;
  std::array<uint8_t, kMaxSamplesPerBoundary> inside;
};

// Entry k of *run for the point (x, y) (relative to the features' origin).
inline void PrepareTap(const GradientImage& g, int channels, double x, double y, int k,
                       TapRun* run) {
  const bool inside = x >= 0 && y >= 0 && x <= g.max_x && y <= g.max_y;
  run->inside[k] = inside;
  if (!inside) x = y = 0;  // any pixel: the entries are not read
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, g.cols - 1), y1 = std::min(y0 + 1, g.rows - 1);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  run->top[k] = y0 * static_cast<int>(g.row_stride) + x0 * channels;
  run->bottom[k] = y1 * static_cast<int>(g.row_stride) + x0 * channels;
  run->dx[k] = (x1 - x0) * channels;
  run->w00[k] = (1 - ax) * (1 - ay);
  run->w01[k] = ax * (1 - ay);
  run->w10[k] = (1 - ax) * ay;
  run->w11[k] = ax * ay;
}

// PrepareTap for the points k < n: with AVX2 four at a time, the same
// operations lane by lane (truncation, difference in double, rounding to
// float, products in float), so the same taps and weights bit for bit.
void PrepareTaps(const GradientImage& g, int channels, int n, const double* xs, const double* ys,
                 TapRun* run) {
  int k = 0;
#if defined(__AVX2__) && defined(__FMA__)
  const __m256d zero = _mm256_setzero_pd();
  const __m256d max_x = _mm256_set1_pd(g.max_x), max_y = _mm256_set1_pd(g.max_y);
  const __m128i one = _mm_set1_epi32(1), channels4 = _mm_set1_epi32(channels);
  const __m128i last_col = _mm_set1_epi32(g.cols - 1), last_row = _mm_set1_epi32(g.rows - 1);
  const __m128i stride = _mm_set1_epi32(static_cast<int>(g.row_stride));
  const __m128 ones = _mm_set1_ps(1.0f);
  for (; k + 4 <= n; k += 4) {
    const __m256d x = _mm256_loadu_pd(xs + k), y = _mm256_loadu_pd(ys + k);
    // Ordered comparisons: a NaN coordinate is outside, as in PrepareTap.
    const __m256d in = _mm256_and_pd(
        _mm256_and_pd(_mm256_cmp_pd(x, zero, _CMP_GE_OQ), _mm256_cmp_pd(y, zero, _CMP_GE_OQ)),
        _mm256_and_pd(_mm256_cmp_pd(x, max_x, _CMP_LE_OQ), _mm256_cmp_pd(y, max_y, _CMP_LE_OQ)));
    const int in_bits = _mm256_movemask_pd(in);
    for (int i = 0; i < 4; ++i) run->inside[k + i] = (in_bits >> i) & 1;
    const __m256d xc = _mm256_and_pd(x, in), yc = _mm256_and_pd(y, in);
    const __m128i x0 = _mm256_cvttpd_epi32(xc), y0 = _mm256_cvttpd_epi32(yc);
    const __m128i x1 = _mm_min_epi32(_mm_add_epi32(x0, one), last_col);
    const __m128i y1 = _mm_min_epi32(_mm_add_epi32(y0, one), last_row);
    const __m128 ax = _mm256_cvtpd_ps(_mm256_sub_pd(xc, _mm256_cvtepi32_pd(x0)));
    const __m128 ay = _mm256_cvtpd_ps(_mm256_sub_pd(yc, _mm256_cvtepi32_pd(y0)));
    const __m128i column = _mm_mullo_epi32(x0, channels4);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&run->top[k]),
                     _mm_add_epi32(_mm_mullo_epi32(y0, stride), column));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&run->bottom[k]),
                     _mm_add_epi32(_mm_mullo_epi32(y1, stride), column));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&run->dx[k]),
                     _mm_mullo_epi32(_mm_sub_epi32(x1, x0), channels4));
    const __m128 bx = _mm_sub_ps(ones, ax), by = _mm_sub_ps(ones, ay);
    _mm_storeu_ps(&run->w00[k], _mm_mul_ps(bx, by));
    _mm_storeu_ps(&run->w01[k], _mm_mul_ps(ax, by));
    _mm_storeu_ps(&run->w10[k], _mm_mul_ps(bx, ay));
    _mm_storeu_ps(&run->w11[k], _mm_mul_ps(ax, ay));
  }
#endif
  for (; k < n; ++k) PrepareTap(g, channels, xs[k], ys[k], k, run);
}

// Adds min(|c fx + s fy|, max_response) over the scales of the bilinearly
// interpolated gradients of point k of `run` to *sum; with learned tables,
// adds their log ratios of those responses instead.
template <int kScales>
void AddResponses(const GradientImage& g, const TapRun& run, int k, float c, float s,
                  float max_response, const LearnedTables* tables, Accumulator<kScales>* sum) {
  const int channels = kScales > 0 ? 2 * kScales : g.channels;
  const float* p00 = g.data + run.top[k];
  const float* p01 = p00 + run.dx[k];
  const float* p10 = g.data + run.bottom[k];
  const float* p11 = p10 + run.dx[k];
  const float w00 = run.w00[k], w01 = run.w01[k], w10 = run.w10[k], w11 = run.w11[k];
  float point_sum = 0;
#if defined(__AVX2__) && defined(__FMA__)
  if constexpr (std::is_same_v<Accumulator<kScales>, Lanes>) {
    // Six interleaved channels (x0 y0 x1 y1 x2 y2) per corner in one 8-wide
    // masked load (the two lanes past them are neither read nor faulted),
    // the bilinear sum by fused multiply-adds, then c fx + s fy by a pairwise
    // add within each 128-bit half.
    const __m256i six = _mm256_setr_epi32(-1, -1, -1, -1, -1, -1, 0, 0);
    __m256 f = _mm256_mul_ps(_mm256_set1_ps(w00), _mm256_maskload_ps(p00, six));
    f = _mm256_fmadd_ps(_mm256_set1_ps(w01), _mm256_maskload_ps(p01, six), f);
    f = _mm256_fmadd_ps(_mm256_set1_ps(w10), _mm256_maskload_ps(p10, six), f);
    f = _mm256_fmadd_ps(_mm256_set1_ps(w11), _mm256_maskload_ps(p11, six), f);
    const __m256 h = _mm256_mul_ps(f, _mm256_setr_ps(c, s, c, s, c, s, 0, 0));
    // Lanes (e0, e0, e1, e1 | e2, e2, 0, 0): twice the point's sum, added up
    // across the points and halved once per boundary (SumOf).
    const __m256 r = _mm256_add_ps(h, _mm256_permute_ps(h, _MM_SHUFFLE(2, 3, 0, 1)));
    const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    const __m256 e = _mm256_min_ps(_mm256_and_ps(r, abs_mask), _mm256_set1_ps(max_response));
    if (tables == nullptr) {
      sum->v = _mm256_add_ps(sum->v, e);
      return;
    }
    // Learned: lanes (e0, e0, e1, e1 | e2, e2, -, -) index tables 0, 0, 1,
    // 1, 2, 2; the last two lanes are masked out (gathered as 0).
    const __m256i index =
        _mm256_add_epi32(_mm256_cvttps_epi32(_mm256_fmadd_ps(e, _mm256_set1_ps(tables->inv_step),
                                                             _mm256_set1_ps(0.5f))),
                         _mm256_mullo_epi32(_mm256_setr_epi32(0, 0, 1, 1, 2, 2, 0, 0),
                                            _mm256_set1_epi32(tables->stride)));
    const __m256 looked_up = _mm256_mask_i32gather_ps(_mm256_setzero_ps(), tables->values, index,
                                                      _mm256_castsi256_ps(six), 4);
    sum->v = _mm256_add_ps(sum->v, looked_up);
    return;
  }
#elif defined(__SSE2__)
  if constexpr (std::is_same_v<Accumulator<kScales>, Lanes>) {
    // Six interleaved channels (x0 y0 x1 y1 | x2 y2): one 4-wide and one
    // 2-wide lane group per corner, then c fx + s fy by a pairwise add.
    const __m128 v00 = _mm_set1_ps(w00), v01 = _mm_set1_ps(w01);
    const __m128 v10 = _mm_set1_ps(w10), v11 = _mm_set1_ps(w11);
    auto low2 = [](const float* p) {
      return _mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(p)));
    };
    const __m128 f01 = _mm_add_ps(
        _mm_add_ps(_mm_mul_ps(v00, _mm_loadu_ps(p00)), _mm_mul_ps(v01, _mm_loadu_ps(p01))),
        _mm_add_ps(_mm_mul_ps(v10, _mm_loadu_ps(p10)), _mm_mul_ps(v11, _mm_loadu_ps(p11))));
    const __m128 f2 =
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(v00, low2(p00 + 4)), _mm_mul_ps(v01, low2(p01 + 4))),
                   _mm_add_ps(_mm_mul_ps(v10, low2(p10 + 4)), _mm_mul_ps(v11, low2(p11 + 4))));
    const __m128 cs = _mm_setr_ps(c, s, c, s);
    const __m128 h01 = _mm_mul_ps(f01, cs), h2 = _mm_mul_ps(f2, cs);
    // Lanes 0 and 2: c fx + s fy of scales 0 and 1; lane 0 of r2: scale 2.
    const __m128 r01 = _mm_add_ps(h01, _mm_shuffle_ps(h01, h01, _MM_SHUFFLE(2, 3, 0, 1)));
    const __m128 r2 = _mm_add_ps(h2, _mm_shuffle_ps(h2, h2, _MM_SHUFFLE(2, 3, 0, 1)));
    const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
    const __m128 cap = _mm_set1_ps(max_response);
    __m128 e01 = _mm_min_ps(_mm_and_ps(r01, abs_mask), cap);
    __m128 e2 = _mm_min_ps(_mm_and_ps(r2, abs_mask), cap);
    if (tables != nullptr) {
      alignas(16) float l01[4], l2[4];
      _mm_store_ps(l01, e01);
      _mm_store_ps(l2, e2);
      const float v0 = tables->At(0, l01[0]), v1 = tables->At(1, l01[2]);
      const float v2 = tables->At(2, l2[0]);
      e01 = _mm_setr_ps(v0, v0, v1, v1);
      e2 = _mm_setr_ps(v2, v2, 0.0f, 0.0f);
    }
    // Lanes (e0, e0, e1, e1) + (e2, e2, 0, 0): twice the point's sum, added
    // up across the points and halved once per boundary (SumLanes).
    sum->v = _mm_add_ps(sum->v, _mm_add_ps(e01, e2));
    return;
  }
#endif
  if constexpr (kScales > 0) {
    // Fixed-size, corner by corner: the compiler vectorises across channels.
    float f[2 * kScales];
    for (int ch = 0; ch < 2 * kScales; ++ch) f[ch] = w00 * p00[ch];
    for (int ch = 0; ch < 2 * kScales; ++ch) f[ch] += w01 * p01[ch];
    for (int ch = 0; ch < 2 * kScales; ++ch) f[ch] += w10 * p10[ch];
    for (int ch = 0; ch < 2 * kScales; ++ch) f[ch] += w11 * p11[ch];
    for (int i = 0; i < kScales; ++i) {
      const float e = std::min(std::abs(c * f[2 * i] + s * f[2 * i + 1]), max_response);
      point_sum += tables != nullptr ? tables->At(i, e) : e;
    }
  } else {
    for (int ch = 0; ch < channels; ch += 2) {
      const float fx = w00 * p00[ch] + w01 * p01[ch] + w10 * p10[ch] + w11 * p11[ch];
      const float fy =
          w00 * p00[ch + 1] + w01 * p01[ch + 1] + w10 * p10[ch + 1] + w11 * p11[ch + 1];
      const float e = std::min(std::abs(c * fx + s * fy), max_response);
      point_sum += tables != nullptr ? tables->At(ch / 2, e) : e;
    }
  }
  if constexpr (std::is_same_v<Accumulator<kScales>, double>) *sum += point_sum;
}

struct Sums {
  int num_points = 0;
  int num_outside = 0;        // points outside the features' region (e = 0)
  double response_sum = 0.0;  // sum of clipped |f_e| (learned: of their log ratios)
};

// GCC 12 cannot see that the first loop below writes xs, ys, zs [0, n) before
// HiddenAlong reads [0, n) (a false -Wmaybe-uninitialized once Score is
// inlined into WithOcclusionTest's lambda); zeroing 6 kB per boundary to
// quiet it would cost time in the particle loop.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// The points of one boundary (header comment). Without distortion the pixel
// of start + f (end - start) is (a + f b) / (c + f d) per coordinate, so a
// point costs one division; with distortion each point is projected exactly.
template <int kScales>
void ScoreBoundary(const camera::Camera& camera, const camera::ConeBoundary& boundary, int n,
                   const OcclusionTest* occlusion, uint64_t occluders, const GradientImage& grad,
                   const cv::Rect& roi, float max_response, const LearnedTables* tables,
                   Sums* sums) {
  const float c = static_cast<float>(boundary.normal_px.x());
  const float s = static_cast<float>(boundary.normal_px.y());
  const Eigen::Isometry3d& cam_from_world = camera.cam_from_world();
  const Eigen::Vector3d start_in_cam = cam_from_world * boundary.start_in_world;
  const Eigen::Vector3d step_in_cam =
      cam_from_world.linear() * (boundary.end_in_world - boundary.start_in_world);
  const Eigen::Vector3d step_in_world = boundary.end_in_world - boundary.start_in_world;
  const bool distortion = camera.has_distortion();
  // Pixel relative to the features' origin: u - roi.x = (fx X + (cx - roi.x) Z) / Z.
  const double fx = camera.fx(), fy = camera.fy();
  const double cx = camera.cx() - roi.x, cy = camera.cy() - roi.y;
  const double a_x = fx * start_in_cam.x() + cx * start_in_cam.z();
  const double b_x = fx * step_in_cam.x() + cx * step_in_cam.z();
  const double a_y = fy * start_in_cam.y() + cy * start_in_cam.z();
  const double b_y = fy * step_in_cam.y() + cy * step_in_cam.z();
  const double a_z = start_in_cam.z(), b_z = step_in_cam.z();
  const double inv_n = 1.0 / n;
  // Three passes: every point's pixel (without distortion a branch-free loop
  // the compiler vectorises), then the occlusion filter (only when some
  // candidate's box meets the chord), then the responses of the points kept,
  // so that the occlusion calls do not force the response loop's
  // accumulators to memory.
  std::array<double, kMaxSamplesPerBoundary> xs, ys;  // relative to the ROI
  std::array<double, kMaxSamplesPerBoundary> zs;      // camera depth
  if (distortion) {
    for (int k = 0; k < n; ++k) {
      const double fraction = (k + 0.5) * inv_n;
      const Eigen::Vector2d x_px = camera.ProjectFromCam(start_in_cam + fraction * step_in_cam);
      xs[k] = x_px.x() - roi.x;
      ys[k] = x_px.y() - roi.y;
      zs[k] = a_z + fraction * b_z;
    }
  } else {
    for (int k = 0; k < n; ++k) {
      const double fraction = (k + 0.5) * inv_n;
      const double z = a_z + fraction * b_z;
      const double inv_z = 1.0 / z;
      xs[k] = (a_x + fraction * b_x) * inv_z;
      ys[k] = (a_y + fraction * b_y) * inv_z;
      zs[k] = z;
    }
  }
  int num_points = n;
  if (occluders != 0) {
    // The points in the world, start + fraction * step coordinate by
    // coordinate (a loop the compiler vectorises), then which are hidden,
    // candidate by candidate over the run (OcclusionTest::HiddenAlong).
    std::array<double, kMaxSamplesPerBoundary> x_in_world, y_in_world, z_in_world;
    const Eigen::Vector3d& start = boundary.start_in_world;
    for (int k = 0; k < n; ++k) {
      const double fraction = (k + 0.5) * inv_n;
      x_in_world[k] = start.x() + fraction * step_in_world.x();
      y_in_world[k] = start.y() + fraction * step_in_world.y();
      z_in_world[k] = start.z() + fraction * step_in_world.z();
    }
    std::array<uint8_t, kMaxSamplesPerBoundary> hidden;
    occlusion->HiddenAlong(occluders, n, xs.data(), ys.data(), roi.x, roi.y, zs.data(),
                           x_in_world.data(), y_in_world.data(), z_in_world.data(), hidden.data());
    num_points = 0;
    for (int k = 0; k < n; ++k) {
      // Kept without a branch on `hidden` (unpredictable): a hidden point is
      // written and then overwritten by the next one kept.
      xs[num_points] = xs[k];
      ys[num_points] = ys[k];
      num_points += hidden[k] ^ 1;
    }
  }
  TapRun run;
  PrepareTaps(grad, kScales > 0 ? 2 * kScales : grad.channels, num_points, xs.data(), ys.data(),
              &run);
  Accumulator<kScales> acc{};  // zero
  int outside = 0;
  for (int k = 0; k < num_points; ++k) {
    if (!run.inside[k]) {
      ++outside;
      continue;
    }
    AddResponses<kScales>(grad, run, k, c, s, max_response, tables, &acc);
  }
  const double response_sum = SumOf(acc);
  sums->num_points += num_points;
  sums->num_outside += outside;
  sums->response_sum += response_sum;
}
#pragma GCC diagnostic pop

}  // namespace

void EdgeModelOptions::VisitFields(OptionVisitor& v) {
  v.Number("background_scale", &background_scale, Range::Above(0),
           "Mean |f_e| on the background, b_off (grey levels)", "model.background_scale");
  v.Number("boundary_scale", &boundary_scale, Range::Above(0),
           "Mean |f_e| on a limb boundary, b_on (> background_scale)", "model.boundary_scale");
  v.Number("max_response", &max_response, Range::Above(0), "Responses above are clipped",
           "model.max_response");
}

void EdgeModelOptions::Check() const {
  CheckFieldsOf(*this, "edge cue");
  if (!(boundary_scale > background_scale))
    throw InputError(
        fmt::format("edge cue: model.boundary_scale must be > model.background_scale = {} (got {})",
                    background_scale, boundary_scale));
}

void EdgeCueOptions::VisitFields(OptionVisitor& v) {
  v.Number("sample_spacing_px", &sample_spacing_px, Range::Above(0),
           "Target spacing of the points along a boundary (px)");
  v.Integer("min_samples_per_boundary", &min_samples_per_boundary,
            Range::Closed(1, kMaxSamplesPerBoundary), "Fewest points per boundary");
  v.Integer("max_samples_per_boundary", &max_samples_per_boundary,
            Range::Closed(1, kMaxSamplesPerBoundary), "Most points per boundary");
  BoolField(v, "occlusion", &occlusion, "Leave out points hidden by other parts");
  v.Number("occlusion_tolerance_mm", &occlusion_tolerance_mm, Range::AtLeast(0),
           "Depth tolerance of the occlusion test (mm)");
  v.Section("model", "The placeholder edge model (no learned model)", FieldsOf(model));
  v.Number("table_step", &table_step, Range::Above(0),
           "Step of the learned model's lookup tables (grey levels)");
}

void EdgeCueOptions::Check() const {
  CheckFieldsOf(*this, "edge cue");
  if (min_samples_per_boundary > max_samples_per_boundary)
    throw InputError(fmt::format(
        "edge cue: need 1 <= min_samples_per_boundary <= max_samples_per_boundary <= {} (got {} "
        "and {})",
        kMaxSamplesPerBoundary, min_samples_per_boundary, max_samples_per_boundary));
  model.Check();
}

EdgeCue::EdgeCue(const EdgeCueOptions& options) : options_(options) {
  options_.Check();
  const double b_off = options_.model.background_scale, b_on = options_.model.boundary_scale;
  log_ratio_at_zero_ = std::log(b_off / b_on);
  log_ratio_slope_ = 1.0 / b_off - 1.0 / b_on;
}

EdgeCue::EdgeCue(const EdgeCueOptions& options, std::shared_ptr<const LikelihoodModel> learned)
    : EdgeCue(options) {
  if (learned == nullptr) return;
  scales_ = learned->Scales("edge");
  if (scales_.empty()) throw InputError("edge cue: the likelihood model has no edge histograms");
  if (!(std::isfinite(options_.table_step) && options_.table_step > 0))
    throw InputError(fmt::format("edge cue: table_step must be > 0 (got {})", options_.table_step));
  std::vector<RatioTable> tables;
  for (double scale : scales_) {
    const CueHistogram& h = *learned->Find("edge", scale);
    if (h.bin_edges.front() != 0.0)
      throw InputError(
          fmt::format("edge cue: the edge histogram at scale {} starts at {}, not 0 "
                      "(the cue scores |f_e|)",
                      scale, h.bin_edges.front()));
    tables.emplace_back(h, options_.table_step);
    table_stride_ = std::max(table_stride_, static_cast<int>(tables.back().values().size()));
  }
  for (const RatioTable& table : tables) {
    std::vector<float> padded = table.values();
    padded.resize(table_stride_, table.values().back());
    table_values_.insert(table_values_.end(), padded.begin(), padded.end());
  }
  table_max_response_ = (table_stride_ - 1) * options_.table_step;
  learned_ = std::move(learned);
}

double EdgeCue::SampleLogRatio(double response, int scale) const {
  if (learned_ == nullptr)
    return log_ratio_at_zero_ + log_ratio_slope_ * std::min(response, options_.model.max_response);
  CONETRACK_CHECK(scale >= 0 && scale < static_cast<int>(scales_.size()),
                  "edge cue: scale index {} of {}", scale, scales_.size());
  const LearnedTables tables{table_values_.data(), table_stride_,
                             static_cast<float>(1.0 / options_.table_step)};
  return tables.At(scale,
                   std::min(static_cast<float>(response), static_cast<float>(table_max_response_)));
}

CueScore EdgeCue::Score(const CueContext& context) const {
  return WithOcclusionTest(
      context, options_.occlusion_tolerance_mm,
      [&](const OcclusionTest& occlusion) { return ScoreWith(context, occlusion); });
}

CueScore EdgeCue::ScoreWith(const CueContext& context, const OcclusionTest& occlusion) const {
  const camera::Camera& camera = context.camera;
  const camera::ProjectedBody& body = context.body;
  const image::FrameFeatures& frame = context.frame;
  const cv::Mat& grad = frame.gradients;
  CONETRACK_CHECK(!grad.empty() && grad.depth() == CV_32F &&
                      grad.channels() == 2 * static_cast<int>(frame.scales.size()),
                  "edge cue: the frame features have no interleaved gradients");
  const int num_scales = static_cast<int>(frame.scales.size());
  LearnedTables tables;
  if (learned_ != nullptr) {
    CONETRACK_CHECK(num_scales == static_cast<int>(scales_.size()),
                    "edge cue: features of {} scales, the learned model has {}", num_scales,
                    scales_.size());
    for (int i = 0; i < num_scales; ++i)
      CONETRACK_CHECK(std::abs(frame.scales[i].sigma - scales_[i]) <= 1e-9,
                      "edge cue: feature scale {} is {}, the learned model's {}", i,
                      frame.scales[i].sigma, scales_[i]);
    tables = {table_values_.data(), table_stride_, static_cast<float>(1.0 / options_.table_step)};
  }
  const LearnedTables* learned_tables = learned_ != nullptr ? &tables : nullptr;
  const float max_response =
      static_cast<float>(learned_ != nullptr ? table_max_response_ : options_.model.max_response);
  // TapRun's offsets are int32.
  CONETRACK_CHECK(grad.rows * grad.step1() < size_t{std::numeric_limits<int32_t>::max()},
                  "edge cue: gradient image of {} x {} too large", grad.cols, grad.rows);
  const GradientImage gradient_image{grad.ptr<float>(0),
                                     grad.step1(),
                                     grad.channels(),
                                     grad.cols,
                                     grad.rows,
                                     static_cast<double>(grad.cols - 1),
                                     static_cast<double>(grad.rows - 1)};

  // Camera depth of a world point: row z of cam_from_world.
  const Eigen::Vector3d cam_from_world_z = camera.cam_from_world().linear().row(2).transpose();
  const double cam_from_world_tz = camera.cam_from_world().translation().z();
  constexpr double kInfinity = std::numeric_limits<double>::infinity();

  Sums sums;
  for (int p = 0; p < static_cast<int>(body.parts.size()); ++p) {
    const camera::ProjectedCone& part = body.parts[p];
    if (!part.in_front || !part.has_boundaries || !((context.parts >> p) & 1)) continue;
    const uint64_t candidates = options_.occlusion ? occlusion.Candidates(p) : 0;
    for (const camera::ConeBoundary& boundary : part.boundaries) {
      const double length_px = (boundary.end_px - boundary.start_px).norm();
      const int n =
          std::clamp(static_cast<int>(std::lround(length_px / options_.sample_spacing_px)),
                     options_.min_samples_per_boundary, options_.max_samples_per_boundary);
      // Only the candidates nearer than the chord's deeper end can hide one
      // of its points, and, without distortion, where the points' pixels lie
      // on the chord start_px -> end_px, only those whose box meets the
      // chord's (the margin covers the rounding of the incremental
      // projection).
      uint64_t occluders = candidates;
      if (candidates != 0) {
        const double max_depth = std::max(cam_from_world_z.dot(boundary.start_in_world),
                                          cam_from_world_z.dot(boundary.end_in_world)) +
                                 cam_from_world_tz;
        Eigen::AlignedBox2d chord(boundary.start_px);
        chord.extend(boundary.end_px);
        constexpr double kChordMarginPx = 1e-3;
        const Eigen::AlignedBox2d region =
            camera.has_distortion() ? Eigen::AlignedBox2d(Eigen::Vector2d::Constant(-kInfinity),
                                                          Eigen::Vector2d::Constant(kInfinity))
                                    : Eigen::AlignedBox2d(chord.min().array() - kChordMarginPx,
                                                          chord.max().array() + kChordMarginPx);
        occluders = occlusion.CandidatesIn(p, region, max_depth);
      }
      if (num_scales == 3) {  // the tracker's default sigmas
        ScoreBoundary<3>(camera, boundary, n, &occlusion, occluders, gradient_image, frame.roi,
                         max_response, learned_tables, &sums);
      } else {
        ScoreBoundary<0>(camera, boundary, n, &occlusion, occluders, gradient_image, frame.roi,
                         max_response, learned_tables, &sums);
      }
    }
  }
  const int num_points = sums.num_points;
  const double response_sum = sums.response_sum;
  const int num_samples = num_points * num_scales;
  if (learned_ != nullptr) {
    // Points outside the region have e = 0 at every scale (header comment).
    double at_zero = 0;
    for (int i = 0; i < num_scales; ++i) at_zero += tables.At(i, 0.0f);
    return CueScore{response_sum + sums.num_outside * at_zero, num_samples};
  }
  return CueScore{num_samples * log_ratio_at_zero_ + log_ratio_slope_ * response_sum, num_samples};
}

}  // namespace conetrack::likelihood
