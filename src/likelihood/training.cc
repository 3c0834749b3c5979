#include "conetrack/likelihood/training.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "conetrack/body/body_pose.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/core/error.h"

namespace conetrack::likelihood {
namespace {

struct LimbDefinition {
  const char* part;      // body model part
  const char* proximal;  // LSP joint ("hip_midpoint": the mean of both hips)
  const char* distal;
};

constexpr LimbDefinition kLimbs[] = {
    {"right_upper_arm", "right_shoulder", "right_elbow"},
    {"right_forearm", "right_elbow", "right_wrist"},
    {"left_upper_arm", "left_shoulder", "left_elbow"},
    {"left_forearm", "left_elbow", "left_wrist"},
    {"right_thigh", "right_hip", "right_knee"},
    {"right_shin", "right_knee", "right_ankle"},
    {"left_thigh", "left_hip", "left_knee"},
    {"left_shin", "left_knee", "left_ankle"},
};
constexpr LimbDefinition kTorsoAndHead[] = {
    {"torso", "hip_midpoint", "neck"},
    {"head", "neck", "head_top"},
};

// The labelled position of `name` (or the hip midpoint), false if not visible.
bool Joint(const JointPositions2d& joints, std::string_view name, Eigen::Vector2d* x) {
  if (name == "hip_midpoint") {
    const auto r = joints.find("right_hip");
    const auto l = joints.find("left_hip");
    if (r == joints.end() || l == joints.end()) return false;
    *x = 0.5 * (r->second + l->second);
    return true;
  }
  const auto it = joints.find(name);
  if (it == joints.end()) return false;
  *x = it->second;
  return true;
}

void AddScaled(std::vector<std::vector<float>>* into, size_t scale,
               const std::vector<float>& values) {
  if (into->size() <= scale) into->resize(scale + 1);
  (*into)[scale].insert((*into)[scale].end(), values.begin(), values.end());
}

void AppendAll(std::vector<std::vector<float>>* into, const std::vector<std::vector<float>>& from) {
  for (size_t s = 0; s < from.size(); ++s) AddScaled(into, s, from[s]);
}

// The largest x, y of level 0 whose point every level holds:
// x / 2^l <= cols_l - 1.
std::pair<double, double> CommonExtent(const std::vector<cv::Mat>& levels) {
  double max_x = levels[0].cols - 1.0, max_y = levels[0].rows - 1.0;
  for (size_t l = 0; l < levels.size(); ++l) {
    max_x = std::min(max_x, std::ldexp(levels[l].cols - 1.0, static_cast<int>(l)));
    max_y = std::min(max_y, std::ldexp(levels[l].rows - 1.0, static_cast<int>(l)));
  }
  CONETRACK_CHECK(max_x >= 0 && max_y >= 0, "empty pyramid level");
  return {max_x, max_y};
}

// Appends levels[l](x) - previous_levels[l](x + m) (x, m in px of level 0)
// to (*differences)[l] at every level that holds both points.
void AppendDifferences(const std::vector<cv::Mat>& levels,
                       const std::vector<cv::Mat>& previous_levels, const Eigen::Vector2d& x,
                       const Eigen::Vector2d& m, std::vector<std::vector<float>>* differences) {
  for (size_t l = 0; l < levels.size(); ++l) {
    const double f = std::ldexp(1.0, -static_cast<int>(l));
    const std::optional<float> a = image::Sample(levels[l], x.x() * f, x.y() * f);
    const std::optional<float> b =
        image::Sample(previous_levels[l], (x.x() + m.x()) * f, (x.y() + m.y()) * f);
    if (a && b) (*differences)[l].push_back(*a - *b);
  }
}

// Mean |f_e| over the boundary samples and all edge scales; -1 with none.
double MeanAbsEdge(const image::FrameFeatures& frame, const Limb2d& limb,
                   const LimbSampling& sampling) {
  const std::vector<std::vector<float>> r = EdgeResponses(frame, BoundarySamples(limb, sampling));
  double sum = 0.0;
  int64_t n = 0;
  for (const std::vector<float>& scale : r) {
    for (float f : scale) sum += std::abs(f);
    n += static_cast<int64_t>(scale.size());
  }
  return n > 0 ? sum / static_cast<double>(n) : -1.0;
}

Limb2d WithWidthScale(const Limb2d& limb, double k) {
  Limb2d out = limb;
  out.width_proximal *= k;
  out.width_distal *= k;
  return out;
}

LimbSample RandomSample(const cv::Rect& roi, double width, Rng& rng) {
  LimbSample s;
  s.x_px = Eigen::Vector2d(rng.Uniform(roi.x, roi.x + roi.width - 1),
                           rng.Uniform(roi.y, roi.y + roi.height - 1));
  s.theta = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  s.width_px = width;
  return s;
}

int OffCount(double per_on, int64_t on) {
  return static_cast<int>(std::lround(per_on * static_cast<double>(on)));
}

std::vector<float> Abs(std::vector<float> v) {
  for (float& f : v) f = std::abs(f);
  return v;
}

}  // namespace

void LimbOptions::VisitFields(OptionVisitor& v) {
  BoolField(v, "torso_and_head", &torso_and_head,
            "Also the torso (hip midpoint to neck) and the head (neck to head top)");
  v.Number("min_length_px", &min_length_px, Range::Above(0), "Skip limbs shorter than this (px)");
}

void LimbOptions::Check() const { CheckFieldsOf(*this, "limbs"); }

std::vector<NamedLimb> LspLimbs(const JointPositions2d& joints, const body::BodyModel& model,
                                const LimbOptions& options) {
  options.Check();
  std::vector<LimbDefinition> definitions(std::begin(kLimbs), std::end(kLimbs));
  if (options.torso_and_head)
    definitions.insert(definitions.end(), std::begin(kTorsoAndHead), std::end(kTorsoAndHead));
  std::vector<NamedLimb> limbs;
  for (const LimbDefinition& d : definitions) {
    const body::Part& part = model.part(model.RequirePart(d.part));
    Eigen::Vector2d proximal, distal;
    if (!Joint(joints, d.proximal, &proximal) || !Joint(joints, d.distal, &distal)) continue;
    NamedLimb named;
    named.name = d.part;
    named.limb.proximal = proximal;
    named.limb.distal = distal;
    const double length_px = named.limb.Length();
    if (!(length_px >= options.min_length_px)) continue;
    const double px_per_mm = length_px / part.length;
    named.limb.width_proximal = 2.0 * part.radius_proximal * px_per_mm;
    named.limb.width_distal = 2.0 * part.radius_distal * px_per_mm;
    limbs.push_back(named);
  }
  return limbs;
}

void WidthRefinement::VisitFields(OptionVisitor& v) {
  v.Number("min_scale", &min_scale, Range::Above(0), "Least width scale tried (times the model's)");
  v.Number("max_scale", &max_scale, Range::Above(0),
           "Largest width scale tried (>= min_scale)");
  v.Number("step", &step, Range::Above(0), "Step between the width scales tried");
}

void WidthRefinement::Check() const {
  CheckFieldsOf(*this, "width refinement");
  if (!(max_scale >= min_scale))
    throw InputError(fmt::format("width refinement: need 0 < min_scale <= max_scale (got {}, {})",
                                 min_scale, max_scale));
}

double BestWidthScale(const image::FrameFeatures& frame, const Limb2d& limb,
                      const LimbSampling& sampling, const WidthRefinement& refinement) {
  refinement.Check();
  sampling.Check();
  const int n = static_cast<int>(
      std::floor((refinement.max_scale - refinement.min_scale) / refinement.step + 1e-9));
  double best_k = 1.0, best = -1.0;
  for (int i = 0; i <= n; ++i) {
    const double k = refinement.min_scale + i * refinement.step;
    const double value = MeanAbsEdge(frame, WithWidthScale(limb, k), sampling);
    if (value > best || (value == best && value >= 0 && std::abs(k - 1) < std::abs(best_k - 1))) {
      best = value;
      best_k = k;
    }
  }
  return best < 0 ? 1.0 : best_k;
}

Limb2d RefineWidth(const image::FrameFeatures& frame, const Limb2d& limb,
                   const LimbSampling& sampling, const WidthRefinement& refinement) {
  return WithWidthScale(limb, BestWidthScale(frame, limb, sampling, refinement));
}

void SampleOptions::VisitFields(OptionVisitor& v) {
  v.Section("sampling", "The samples along each limb", FieldsOf(sampling), "limb sampling");
  BoolField(v, "refine_width", &refine_width,
            "Refine each limb's width to the strongest boundary edges (refinement)");
  v.Section("refinement", "The width scales tried when refine_width", FieldsOf(refinement),
            "width refinement");
  v.Number("off_per_on", &off_per_on, Range::Above(0), "Off samples per on sample");
}

void SampleOptions::Check() const {
  CheckFieldsOf(*this, "samples");
  sampling.Check();
  refinement.Check();
}

void TrainingSamples::Append(const TrainingSamples& other) {
  AppendAll(&edge_on, other.edge_on);
  AppendAll(&edge_off, other.edge_off);
  AppendAll(&edge_on_signed, other.edge_on_signed);
  AppendAll(&ridge_on, other.ridge_on);
  AppendAll(&ridge_off, other.ridge_off);
  AppendAll(&flow_on, other.flow_on);
  AppendAll(&flow_off_wrong_motion, other.flow_off_wrong_motion);
  AppendAll(&flow_off_static, other.flow_off_static);
  AppendAll(&flow_off_background, other.flow_off_background);
  num_images += other.num_images;
  num_limbs += other.num_limbs;
  num_flow_frames += other.num_flow_frames;
}

TrainingSamples CollectImageSamples(const image::FrameFeatures& frame,
                                    const std::vector<Limb2d>& limbs, const SampleOptions& options,
                                    Rng& rng) {
  options.Check();
  CONETRACK_CHECK(!frame.scales.empty(), "the features have no edge scales");
  CONETRACK_CHECK(!frame.ridge_sigmas.empty(), "the features have no ridge scales");
  CONETRACK_CHECK(frame.roi.width > 0 && frame.roi.height > 0, "empty feature region");
  const size_t num_edge = frame.scales.size();
  const size_t num_ridge = frame.ridge_sigmas.size();
  TrainingSamples out;
  out.num_images = 1;
  out.edge_on.resize(num_edge);
  out.edge_off.resize(num_edge);
  out.edge_on_signed.resize(num_edge);
  out.ridge_on.resize(num_ridge);
  out.ridge_off.resize(num_ridge);

  int64_t edge_points = 0, ridge_points = 0;
  std::vector<double> on_widths;
  for (const Limb2d& given : limbs) {
    const Limb2d limb = options.refine_width
                            ? RefineWidth(frame, given, options.sampling, options.refinement)
                            : given;
    const std::vector<LimbSample> boundary = BoundarySamples(limb, options.sampling);
    CONETRACK_CHECK(boundary.size() % 2 == 0, "odd number of boundary samples");
    const size_t half = boundary.size() / 2;
    // Outward sign: +f_e on the first boundary (normal +n), -f_e on the second.
    for (int side = 0; side < 2; ++side) {
      const std::vector<LimbSample> one(boundary.begin() + side * half,
                                        boundary.begin() + (side + 1) * half);
      std::vector<std::vector<float>> r = EdgeResponses(frame, one);
      CONETRACK_CHECK(r.size() == num_edge, "edge responses per scale");
      for (size_t s = 0; s < num_edge; ++s) {
        if (side == 1)
          for (float& f : r[s]) f = -f;
        AddScaled(&out.edge_on_signed, s, r[s]);
        AddScaled(&out.edge_on, s, Abs(r[s]));
      }
      edge_points += static_cast<int64_t>(r[0].size());
    }
    const std::vector<LimbSample> axis = AxisSamples(limb, options.sampling);
    const std::vector<std::vector<float>> ridge = RidgeResponses(frame, axis);
    CONETRACK_CHECK(ridge.size() == num_ridge, "ridge responses per scale");
    for (size_t s = 0; s < num_ridge; ++s) {
      AddScaled(&out.ridge_on, s, ridge[s]);
      ridge_points += static_cast<int64_t>(ridge[s].size());
    }
    for (const LimbSample& a : axis) on_widths.push_back(a.width_px);
    ++out.num_limbs;
  }

  std::vector<LimbSample> off(OffCount(options.off_per_on, edge_points));
  for (LimbSample& s : off) s = RandomSample(frame.roi, 1.0, rng);
  AppendAll(&out.edge_off, [&] {
    std::vector<std::vector<float>> r = EdgeResponses(frame, off);
    for (std::vector<float>& v : r) v = Abs(std::move(v));
    return r;
  }());

  if (!on_widths.empty() && ridge_points > 0) {
    std::vector<LimbSample> off_ridge(OffCount(options.off_per_on, ridge_points));
    for (LimbSample& s : off_ridge) {
      const int pick = rng.UniformInt(0, static_cast<int>(on_widths.size()) - 1);
      s = RandomSample(frame.roi, on_widths[pick], rng);
    }
    AppendAll(&out.ridge_off, RidgeResponses(frame, off_ridge));
  }
  return out;
}

void FlowSampleOptions::VisitFields(OptionVisitor& v) {
  v.Number("min_offset_mm", &min_offset_mm, Range::Above(0),
           "Least 3D offset of a wrong-motion previous body (mm)");
  v.Number("max_offset_mm", &max_offset_mm, Range::Above(0),
           "Largest 3D offset of a wrong-motion previous body (mm, >= min_offset_mm)");
  v.Number("dof_noise_rad", &dof_noise_rad, Range::AtLeast(0),
           "Sd of the noise on every revolute DOF of a wrong-motion previous body (rad)");
  v.Number("static_per_on", &static_per_on, Range::AtLeast(0),
           "Off samples from the static video per on sample");
  v.Number("static_shift_px", &static_shift_px, Range::AtLeast(0),
           "Carry each static-video off sample's previous-frame point by up to this many px "
           "(0: the same point in both frames)");
  v.Number("background_per_on", &background_per_on, Range::AtLeast(0),
           "Off samples from the sequence's own background per on sample (0: none)");
  v.Number("background_margin_px", &background_margin_px, Range::AtLeast(0),
           "Dilation of the body's footprints before the background samples (px of level 0, "
           "doubled per level)");
}

void FlowSampleOptions::Check() const {
  CheckFieldsOf(*this, "flow samples");
  if (!(max_offset_mm >= min_offset_mm))
    throw InputError(
        fmt::format("flow samples: need 0 < min_offset_mm <= max_offset_mm (got {}, {})",
                    min_offset_mm, max_offset_mm));
}

void CollectFlowSamples(const camera::Camera& camera, std::shared_ptr<const body::BodyModel> model,
                        const Eigen::VectorXd& pose_t, const Eigen::VectorXd& pose_previous,
                        const image::FrameFeatures& frame, const FlowCueOptions& flow_cue_options,
                        const FlowSampleOptions& options, Rng& rng, TrainingSamples* samples) {
  options.Check();
  CONETRACK_CHECK(samples != nullptr);
  CONETRACK_CHECK(!frame.levels.empty() && frame.previous_levels.size() == frame.levels.size(),
                  "flow samples need the levels of frames t and t - 1");
  const int num_levels = static_cast<int>(frame.levels.size());
  // The cue's responses do not depend on its model; a flat one per level
  // (one identical on and off sample).
  auto flat = std::make_shared<LikelihoodModel>();
  for (int l = 0; l < num_levels; ++l)
    flat->histograms.push_back(LearnHistogram("flow", l, MakeBinEdges(LearnOptions().flow_bins),
                                              {0.0f}, {0.0f}, SmoothingOptions()));
  const FlowCue cue(flow_cue_options, flat);

  const body::BodyPose now(model, pose_t);
  const body::BodyPose before(model, pose_previous);
  const camera::ProjectedBody body_t =
      camera::ProjectBody(camera, *model, body::ForwardKinematics(now));
  const camera::ProjectedBody body_before =
      camera::ProjectBody(camera, *model, body::ForwardKinematics(before));
  const CueContext on_context{camera, body_t, &body_before, frame, ~uint64_t{0}};
  const std::vector<std::vector<float>> on = cue.Responses(on_context);
  AppendAll(&samples->flow_on, on);

  // The wrong motion: a displaced, perturbed previous pose.
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(model->NumDofs());
  const Eigen::Vector3d direction =
      Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
  const Eigen::Vector3d offset =
      rng.Uniform(options.min_offset_mm, options.max_offset_mm) * direction;
  const std::vector<int>& translation = model->global_translation_dofs();
  for (size_t i = 0; i < translation.size() && i < 3; ++i) delta[translation[i]] = offset[i];
  for (int d = 0; d < model->NumDofs(); ++d)
    if (model->dof(d).type == body::DofType::kRevolute)
      delta[d] = rng.Normal(0.0, options.dof_noise_rad);
  const body::BodyPose wrong = before.Plus(delta).Clamped();
  const camera::ProjectedBody body_wrong =
      camera::ProjectBody(camera, *model, body::ForwardKinematics(wrong));
  const CueContext off_context{camera, body_t, &body_wrong, frame, ~uint64_t{0}};
  AppendAll(&samples->flow_off_wrong_motion, cue.Responses(off_context));
  ++samples->num_flow_frames;

  // Off (c) last, so that the draws above do not depend on it.
  if (!(options.background_per_on > 0) || on.empty()) return;
  const double margin = std::ldexp(options.background_margin_px, num_levels - 1);
  const cv::Mat mask = BodyMask(camera, {&body_t, &body_before}, frame.levels[0].size(), margin);
  const int count =
      static_cast<int>(std::lround(options.background_per_on * static_cast<double>(on[0].size())));
  CollectBackgroundDifferences(frame.levels, frame.previous_levels, mask, count, rng, samples);
}

cv::Mat BodyMask(const camera::Camera& camera,
                 const std::vector<const camera::ProjectedBody*>& bodies, cv::Size size,
                 double margin_px) {
  CONETRACK_CHECK(margin_px >= 0 && std::isfinite(margin_px),
                  "body mask: margin_px must be >= 0 (got {})", margin_px);
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  std::vector<Eigen::Vector2d> polygon;
  std::vector<cv::Point> points;
  for (const camera::ProjectedBody* body : bodies) {
    for (size_t p = 0; p < body->cones.size(); ++p) {
      if (!body->parts[p].in_front) continue;
      camera::FootprintPolygon(camera, body->cones[p], 32, &polygon);
      points.clear();
      for (const Eigen::Vector2d& v : polygon)
        points.emplace_back(static_cast<int>(std::lround(v.x())),
                            static_cast<int>(std::lround(v.y())));
      if (points.size() >= 3) cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{points}, 255);
    }
  }
  const int r = static_cast<int>(std::ceil(margin_px));
  if (r > 0)
    cv::dilate(mask, mask,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  return mask;
}

void CollectBackgroundDifferences(const std::vector<cv::Mat>& levels,
                                  const std::vector<cv::Mat>& previous_levels,
                                  const cv::Mat& body_mask, int count, Rng& rng,
                                  TrainingSamples* samples) {
  CONETRACK_CHECK(samples != nullptr);
  CONETRACK_CHECK(!levels.empty() && levels.size() == previous_levels.size(),
                  "background differences need two pyramids of the same depth");
  CONETRACK_CHECK(body_mask.type() == CV_8U && body_mask.size() == levels[0].size(),
                  "background differences: the mask must be CV_8U of level 0's size");
  if (samples->flow_off_background.size() < levels.size())
    samples->flow_off_background.resize(levels.size());
  const auto [max_x, max_y] = CommonExtent(levels);
  const int64_t max_draws = 50 * static_cast<int64_t>(std::max(count, 0));
  int found = 0;
  for (int64_t draw = 0; draw < max_draws && found < count; ++draw) {
    const double x = rng.Uniform(0.0, max_x), y = rng.Uniform(0.0, max_y);
    if (body_mask.at<uint8_t>(static_cast<int>(std::lround(y)), static_cast<int>(std::lround(x))))
      continue;
    ++found;
    AppendDifferences(levels, previous_levels, {x, y}, Eigen::Vector2d::Zero(),
                      &samples->flow_off_background);
  }
}

void CollectStaticDifferences(const std::vector<cv::Mat>& levels,
                              const std::vector<cv::Mat>& previous_levels, int count, Rng& rng,
                              TrainingSamples* samples, double max_shift_px) {
  CONETRACK_CHECK(samples != nullptr);
  CONETRACK_CHECK(max_shift_px >= 0 && std::isfinite(max_shift_px),
                  "static differences: max_shift_px must be >= 0 (got {})", max_shift_px);
  CONETRACK_CHECK(!levels.empty() && levels.size() == previous_levels.size(),
                  "static differences need two pyramids of the same depth");
  const auto [max_x, max_y] = CommonExtent(levels);
  if (samples->flow_off_static.size() < levels.size())
    samples->flow_off_static.resize(levels.size());
  for (int i = 0; i < count; ++i) {
    const double x = rng.Uniform(0.0, max_x), y = rng.Uniform(0.0, max_y);
    // No draw without a shift: the default keeps its random sequence.
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    if (max_shift_px > 0) {
      const double angle = rng.Uniform(0.0, 2.0 * std::numbers::pi);
      m = rng.Uniform(0.0, max_shift_px) * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    }
    AppendDifferences(levels, previous_levels, {x, y}, m, &samples->flow_off_static);
  }
}

void LearnOptions::VisitFields(OptionVisitor& v) {
  v.Section("edge_bins", "The bins of the edge cue's |f_e|", FieldsOf(edge_bins),
            "histogram bins");
  v.Section("ridge_bins", "The bins of the ridge cue's signed f_r", FieldsOf(ridge_bins),
            "histogram bins");
  v.Section("flow_bins", "The bins of the flow cue's grey-level differences", FieldsOf(flow_bins),
            "histogram bins");
  v.Section("smoothing", "The smoothing of every histogram", FieldsOf(smoothing),
            "histogram smoothing");
  v.Number("flow_on_outliers", &flow_on_outliers, Range::ClosedOpen(0, 1),
           "Share of the flow's on samples that are wrong-motion samples (a robust likelihood; "
           "0: none)");
}

void LearnOptions::Check() const {
  CheckFieldsOf(*this, "learning");
  edge_bins.Check();
  ridge_bins.Check();
  flow_bins.Check();
  smoothing.Check();
}

namespace {

// The samples of one scale or level; none where `v` has no entry for it.
const std::vector<float>& SamplesAt(const std::vector<std::vector<float>>& v, size_t level) {
  static const std::vector<float> kEmpty;
  return level < v.size() ? v[level] : kEmpty;
}

}  // namespace

std::vector<float> FlowOnSamples(const TrainingSamples& samples, size_t level, double outliers) {
  std::vector<float> out = SamplesAt(samples.flow_on, level);
  const std::vector<float>& wrong = SamplesAt(samples.flow_off_wrong_motion, level);
  if (!(outliers > 0) || wrong.empty()) return out;
  // e / (1 - e) wrong-motion samples per on sample, at even strides.
  const auto k = static_cast<size_t>(
      std::llround(outliers / (1.0 - outliers) * static_cast<double>(out.size())));
  out.reserve(out.size() + k);
  for (size_t i = 0; i < k; ++i) out.push_back(wrong[i * wrong.size() / k]);
  return out;
}

std::vector<float> FlowOffSamples(const TrainingSamples& samples, size_t level) {
  std::vector<float> off = SamplesAt(samples.flow_off_wrong_motion, level);
  for (const auto* source : {&samples.flow_off_static, &samples.flow_off_background}) {
    const std::vector<float>& more = SamplesAt(*source, level);
    off.insert(off.end(), more.begin(), more.end());
  }
  return off;
}

LikelihoodModel LearnModel(const TrainingSamples& samples, const std::vector<double>& edge_sigmas,
                           const std::vector<double>& ridge_sigmas, const LearnOptions& options) {
  options.Check();
  LikelihoodModel model;
  const auto learn = [&](const char* cue, double scale, const BinOptions& bins,
                         const std::vector<float>& on, const std::vector<float>& off) {
    if (on.empty() || off.empty())
      throw InputError(fmt::format("no {} {} samples at scale {:g}: nothing to learn from", cue,
                                   on.empty() ? "on" : "off", scale));
    model.histograms.push_back(
        LearnHistogram(cue, scale, MakeBinEdges(bins), on, off, options.smoothing));
  };
  for (size_t s = 0; s < edge_sigmas.size(); ++s)
    learn("edge", edge_sigmas[s], options.edge_bins, SamplesAt(samples.edge_on, s),
          SamplesAt(samples.edge_off, s));
  for (size_t s = 0; s < ridge_sigmas.size(); ++s)
    learn("ridge", ridge_sigmas[s], options.ridge_bins, SamplesAt(samples.ridge_on, s),
          SamplesAt(samples.ridge_off, s));
  for (size_t l = 0; l < samples.flow_on.size(); ++l)
    learn("flow", static_cast<double>(l), options.flow_bins,
          FlowOnSamples(samples, l, options.flow_on_outliers), FlowOffSamples(samples, l));
  return model;
}

SignedStatistics ComputeSignedStatistics(const std::vector<float>& values) {
  SignedStatistics s;
  s.count = static_cast<int64_t>(values.size());
  if (values.empty()) return s;
  double sum = 0.0;
  int64_t positive = 0;
  for (float v : values) {
    sum += v;
    positive += v > 0;
  }
  const double n = static_cast<double>(values.size());
  s.mean = sum / n;
  s.fraction_positive = static_cast<double>(positive) / n;
  double m2 = 0.0, m3 = 0.0;
  for (float v : values) {
    const double d = v - s.mean;
    m2 += d * d;
    m3 += d * d * d;
  }
  m2 /= n;
  m3 /= n;
  s.skewness = values.size() >= 3 && m2 > 0 ? m3 / std::pow(m2, 1.5) : 0.0;
  return s;
}

void PerturbOptions::VisitFields(OptionVisitor& v) {
  v.Number("min_shift_px", &min_shift_px, Range::AtLeast(0), "Least image shift (px)");
  v.Number("max_shift_px", &max_shift_px, Range::AtLeast(0), "Largest image shift (px)");
  v.Number("min_angle_rad", &min_angle_rad, Range::AtLeast(0), "Least rotation (rad)");
  v.Number("max_angle_rad", &max_angle_rad, Range::AtLeast(0), "Largest rotation (rad)");
}

void PerturbOptions::Check() const {
  CheckFieldsOf(*this, "perturbations");
  if (!(min_shift_px >= 0) || !(max_shift_px >= min_shift_px) || !std::isfinite(max_shift_px))
    throw InputError(
        fmt::format("perturbations: need 0 <= min_shift_px <= max_shift_px (got {}, {})",
                    min_shift_px, max_shift_px));
  if (!(min_angle_rad >= 0) || !(max_angle_rad >= min_angle_rad) || !std::isfinite(max_angle_rad))
    throw InputError(
        fmt::format("perturbations: need 0 <= min_angle_rad <= max_angle_rad (got {}, {})",
                    min_angle_rad, max_angle_rad));
}

Limb2d PerturbLimb(const Limb2d& limb, const PerturbOptions& options, Rng& rng) {
  options.Check();
  const double r = rng.Uniform(options.min_shift_px, options.max_shift_px);
  const double a = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  const double angle = rng.Uniform(options.min_angle_rad, options.max_angle_rad);
  const double sign = rng.Uniform() < 0.5 ? -1.0 : 1.0;
  return limb.Moved(r * Eigen::Vector2d(std::cos(a), std::sin(a)), sign * angle);
}

void PairedAuc::Add(double true_score, const std::vector<double>& perturbed_scores) {
  for (double p : perturbed_scores) {
    ++pairs_;
    if (true_score > p) {
      wins_ += 1.0;
    } else if (true_score == p) {
      wins_ += 0.5;
    }
  }
}

double PairedAuc::Auc() const {
  return pairs_ > 0 ? wins_ / static_cast<double>(pairs_) : std::nan("");
}

}  // namespace conetrack::likelihood
