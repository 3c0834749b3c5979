#include "conetrack/likelihood/limb2d.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "conetrack/core/error.h"

namespace conetrack::likelihood {

double Limb2d::Theta() const {
  const Eigen::Vector2d d = distal - proximal;
  return std::atan2(d.y(), d.x());
}

Limb2d Limb2d::Moved(const Eigen::Vector2d& shift, double angle) const {
  const Eigen::Vector2d mid = 0.5 * (proximal + distal);
  const double c = std::cos(angle), s = std::sin(angle);
  const auto rotate = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - mid;
    return Eigen::Vector2d(mid.x() + c * d.x() - s * d.y() + shift.x(),
                           mid.y() + s * d.x() + c * d.y() + shift.y());
  };
  Limb2d out = *this;
  out.proximal = rotate(proximal);
  out.distal = rotate(distal);
  return out;
}

void LimbSampling::VisitFields(OptionVisitor& v) {
  v.Number("spacing_px", &spacing_px, Range::Above(0),
           "Distance between the samples along a limb (px)");
  v.Integer("min_samples", &min_samples, Range::Closed(1, 256),
            "Least samples along a limb (<= max_samples)");
  v.Integer("max_samples", &max_samples, Range::Closed(1, 256), "Most samples along a limb");
}

void LimbSampling::Check() const {
  CheckFieldsOf(*this, "limb sampling");
  if (min_samples > max_samples)
    throw InputError(fmt::format(
        "limb sampling: need 1 <= min_samples <= max_samples <= 256 (got {} and {})", min_samples,
        max_samples));
}

namespace {

int NumSamples(const Limb2d& limb, const LimbSampling& sampling) {
  return std::clamp(static_cast<int>(std::lround(limb.Length() / sampling.spacing_px)),
                    sampling.min_samples, sampling.max_samples);
}

// The limb's unit normal (sin theta, -cos theta) (header comment).
Eigen::Vector2d Normal(const Limb2d& limb) {
  const double theta = limb.Theta();
  return Eigen::Vector2d(std::sin(theta), -std::cos(theta));
}

// Points of the line at `offset` (in units of the local half width, +-1 the
// boundaries, 0 the axis) along the normal.
void AddLine(const Limb2d& limb, const LimbSampling& sampling, double offset,
             std::vector<LimbSample>* out) {
  const int n = NumSamples(limb, sampling);
  const Eigen::Vector2d normal = Normal(limb);
  const double theta = limb.Theta();
  for (int k = 0; k < n; ++k) {
    const double f = (k + 0.5) / n;
    const double width = (1 - f) * limb.width_proximal + f * limb.width_distal;
    const Eigen::Vector2d on_axis = (1 - f) * limb.proximal + f * limb.distal;
    out->push_back(LimbSample{on_axis + offset * 0.5 * width * normal, theta, width});
  }
}

// Bilinear sample of channel `channel` of a CV_32FC(n) mat in its own pixel
// coordinates; false outside [0, cols - 1] x [0, rows - 1].
bool SampleChannels(const cv::Mat& mat, double x, double y, int first, int count, float* out) {
  if (!(x >= 0 && y >= 0 && x <= mat.cols - 1 && y <= mat.rows - 1)) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, mat.cols - 1), y1 = std::min(y0 + 1, mat.rows - 1);
  const double ax = x - x0, ay = y - y0;
  const int ch = mat.channels();
  const float* r0 = mat.ptr<float>(y0);
  const float* r1 = mat.ptr<float>(y1);
  for (int c = first; c < first + count; ++c) {
    const double top = (1 - ax) * r0[x0 * ch + c] + ax * r0[x1 * ch + c];
    const double bottom = (1 - ax) * r1[x0 * ch + c] + ax * r1[x1 * ch + c];
    out[c - first] = static_cast<float>((1 - ay) * top + ay * bottom);
  }
  return true;
}

const CueHistogram& Need(const LikelihoodModel& model, std::string_view cue, double scale) {
  const CueHistogram* h = model.Find(cue, scale);
  if (h == nullptr)
    throw InputError(fmt::format("the likelihood model has no {} histogram at scale {}", cue,
                                 scale));
  return *h;
}

}  // namespace

std::vector<LimbSample> BoundarySamples(const Limb2d& limb, const LimbSampling& sampling) {
  sampling.Check();
  std::vector<LimbSample> out;
  AddLine(limb, sampling, +1.0, &out);
  AddLine(limb, sampling, -1.0, &out);
  return out;
}

std::vector<LimbSample> AxisSamples(const Limb2d& limb, const LimbSampling& sampling) {
  sampling.Check();
  std::vector<LimbSample> out;
  AddLine(limb, sampling, 0.0, &out);
  return out;
}

int MatchedRidgeScale(const std::vector<double>& ridge_sigmas, double width_px) {
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  const double target = std::log(std::max(width_px, 1e-9) / 2);
  for (int i = 0; i < static_cast<int>(ridge_sigmas.size()); ++i) {
    const double distance = std::abs(std::log(ridge_sigmas[i]) - target);
    // Ties to the smaller sigma.
    if (distance < best_distance ||
        (distance == best_distance && ridge_sigmas[i] < ridge_sigmas[best])) {
      best = i;
      best_distance = distance;
    }
  }
  return best;
}

std::vector<std::vector<float>> EdgeResponses(const image::FrameFeatures& frame,
                                              const std::vector<LimbSample>& samples) {
  const int num_scales = static_cast<int>(frame.scales.size());
  CONETRACK_CHECK(!frame.gradients.empty() && frame.gradients.channels() == 2 * num_scales,
                  "EdgeResponses: the features have no interleaved gradients");
  std::vector<std::vector<float>> out(num_scales);
  std::vector<float> g(2 * num_scales);
  for (const LimbSample& sample : samples) {
    if (!SampleChannels(frame.gradients, sample.x_px.x() - frame.roi.x,
                        sample.x_px.y() - frame.roi.y, 0, 2 * num_scales, g.data()))
      continue;
    for (int s = 0; s < num_scales; ++s)
      out[s].push_back(static_cast<float>(image::EdgeResponse(g[2 * s], g[2 * s + 1], sample.theta)));
  }
  return out;
}

std::vector<std::vector<float>> RidgeResponses(const image::FrameFeatures& frame,
                                               const std::vector<LimbSample>& samples) {
  std::vector<std::vector<float>> out(frame.hessians.size());
  float h[3];
  for (const LimbSample& sample : samples) {
    const int s = MatchedRidgeScale(frame.ridge_sigmas, sample.width_px);
    if (s < 0) continue;
    if (!SampleChannels(frame.hessians[s], sample.x_px.x() - frame.roi.x,
                        sample.x_px.y() - frame.roi.y, 0, 3, h))
      continue;
    out[s].push_back(static_cast<float>(image::RidgeResponse(h[0], h[1], h[2], sample.theta)));
  }
  return out;
}

LimbScore ScoreLimb(const image::FrameFeatures& frame, const Limb2d& limb,
                    const LikelihoodModel& model, const LimbSampling& sampling) {
  LimbScore score;
  const std::vector<std::vector<float>> edges = EdgeResponses(frame, BoundarySamples(limb, sampling));
  for (int s = 0; s < static_cast<int>(edges.size()); ++s) {
    const CueHistogram& h = Need(model, "edge", frame.scales[s].sigma);
    for (float e : edges[s]) score.edge += h.InterpolatedLogRatio(std::abs(e));
    score.edge_samples += static_cast<int>(edges[s].size());
  }
  const std::vector<std::vector<float>> ridges = RidgeResponses(frame, AxisSamples(limb, sampling));
  for (int s = 0; s < static_cast<int>(ridges.size()); ++s) {
    if (ridges[s].empty()) continue;
    const CueHistogram& h = Need(model, "ridge", frame.ridge_sigmas[s]);
    for (float r : ridges[s]) score.ridge += h.InterpolatedLogRatio(r);
    score.ridge_samples += static_cast<int>(ridges[s].size());
  }
  return score;
}

double PlaceholderEdgeScore(const image::FrameFeatures& frame, const Limb2d& limb,
                            const EdgeModelOptions& model, const LimbSampling& sampling) {
  EdgeCueOptions options;
  options.model = model;
  const EdgeCue cue(options);
  double score = 0;
  for (const std::vector<float>& scale : EdgeResponses(frame, BoundarySamples(limb, sampling))) {
    for (float e : scale) score += cue.SampleLogRatio(std::abs(e));
  }
  return score;
}

}  // namespace conetrack::likelihood
