#include "conetrack/likelihood/training_report.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "conetrack/core/error.h"

namespace conetrack::likelihood {
namespace {

void CheckScales(const char* name, const std::vector<double>& sigmas) {
  if (sigmas.empty())
    throw InputError(fmt::format("likelihood training: {} needs at least one scale", name));
  for (size_t i = 0; i < sigmas.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (sigmas[i] == sigmas[j])
        throw InputError(
            fmt::format("likelihood training: {}: sigma {} is given twice", name, sigmas[i]));
}

}  // namespace

void TrainingRunOptions::VisitFields(OptionVisitor& v) {
  const Range sigma = Range::OpenClosed(0, 256);
  v.Numbers("edge_sigmas", &edge_sigmas, sigma, "Edge scales (px), each in (0, 256], distinct");
  v.Numbers("ridge_sigmas", &ridge_sigmas, sigma, "Ridge scales (px), each in (0, 256], distinct");
  v.Integer("flow_levels", &flow_levels, Range::Closed(1, 6), "Pyramid levels of the flow cue");
  v.Integer("flow_frame_step", &flow_frame_step, Range::AtLeast(1),
            "Use every n-th frame of each sequence for flow");
  // >= 0 (an infinite count is refused by flow.Check()).
  const Range count = Range::AtLeast(0).Infinite();
  v.Number("flow_static_per_on", &flow.static_per_on, count,
           "Flow: off samples from the static video per on sample (0: the wrong-motion ones only)");
  v.Number("flow_static_shift_px", &flow.static_shift_px, count,
           "Flow: carry each static-video off sample's previous-frame point by a random "
           "displacement of up to this many px (0: the same point in both frames)");
  v.Number("flow_background_per_on", &flow.background_per_on, count,
           "Flow: off samples per on sample from each training sequence's own background (points "
           "the true body covers in neither frame; the difference a limb placed on the background "
           "in both frames gets; 0: none)");
  v.Number("flow_on_outliers", &learn.flow_on_outliers, Range::ClosedOpen(0, 1),
           "Flow: share e of the on distribution taken by wrong-motion samples, p_on = (1 - e) "
           "p_true + e p_wrong (a robust likelihood: a limb in place whose previous pose is wrong "
           "is penalised at most about log 2e per sample; 0: none)");
  v.Number("off_per_on", &samples.off_per_on, Range::Above(0), "Off samples per on sample");
  v.Seed("seed", &seed, "Random seed");
}

void TrainingRunOptions::Check() const {
  CheckFieldsOf(*this, "likelihood training");
  CheckScales("edge_sigmas", edge_sigmas);
  CheckScales("ridge_sigmas", ridge_sigmas);
  limbs.Check();
  samples.Check();
  flow.Check();
  learn.Check();
}

namespace {

nlohmann::json CountsPerScale(const std::vector<double>& scales,
                              const std::vector<std::vector<float>>& on,
                              const std::vector<std::vector<float>>& off) {
  nlohmann::json j = nlohmann::json::array();
  for (size_t s = 0; s < scales.size(); ++s)
    j.push_back({{"scale", scales[s]},
                 {"num_on", s < on.size() ? on[s].size() : 0},
                 {"num_off", s < off.size() ? off[s].size() : 0}});
  return j;
}

// The flow's counts are those LearnModel learned from.
nlohmann::json FlowCounts(const TrainingSamples& samples, const LearnOptions& learn) {
  std::vector<double> levels;
  std::vector<std::vector<float>> on, off;
  for (size_t l = 0; l < samples.flow_on.size(); ++l) {
    levels.push_back(static_cast<double>(l));
    on.push_back(FlowOnSamples(samples, l, learn.flow_on_outliers));
    off.push_back(FlowOffSamples(samples, l));
  }
  return CountsPerScale(levels, on, off);
}

size_t SizeAt(const std::vector<std::vector<float>>& v, size_t l) {
  return l < v.size() ? v[l].size() : 0;
}

nlohmann::json FlowOffSources(const TrainingSamples& samples) {
  nlohmann::json flow_off = nlohmann::json::array();
  for (size_t l = 0; l < samples.flow_on.size(); ++l)
    flow_off.push_back({{"level", l},
                        {"wrong_motion", SizeAt(samples.flow_off_wrong_motion, l)},
                        {"static_video", SizeAt(samples.flow_off_static, l)},
                        {"sequence_background", SizeAt(samples.flow_off_background, l)}});
  return flow_off;
}

// The signed/absolute decision in words, with the numbers.
std::string SignedReason(const nlohmann::json& stats) {
  std::string numbers;
  for (const auto& s : stats)
    numbers += fmt::format("{}sigma {:g}: {:.3f} positive, skewness {:.3f}",
                           numbers.empty() ? "" : "; ", s["scale"].get<double>(),
                           s["fraction_positive"].get<double>(), s["skewness"].get<double>());
  return "outward-signed on-edge responses (" + numbers +
         "): a consistent polarity would put the fraction near 0 or 1; near 0.5 with small "
         "skewness the polarity between limb and background is not consistent, so the "
         "histograms are of |f_e|";
}

// The signed/absolute decision (training.h, edge_cue.h).
nlohmann::json SignedEdge(const TrainingSamples& samples, const std::vector<double>& edge_sigmas) {
  nlohmann::json stats = nlohmann::json::array();
  for (size_t s = 0; s < edge_sigmas.size(); ++s) {
    const SignedStatistics st = ComputeSignedStatistics(samples.edge_on_signed[s]);
    stats.push_back({{"scale", edge_sigmas[s]},
                     {"count", st.count},
                     {"fraction_positive", st.fraction_positive},
                     {"mean", st.mean},
                     {"skewness", st.skewness}});
  }
  return {{"statistics", stats},
          {"sign_convention",
           "f_e with the boundary normal pointing out of the limb (a limb brighter than the "
           "background gives f_e < 0)"},
          {"decision", "absolute"},
          {"reason", SignedReason(stats)}};
}

nlohmann::json Bins(const BinOptions& b) {
  return {{"min", b.min_response},
          {"max", b.max_response},
          {"linear_scale", b.linear_scale},
          {"num_bins", b.num_bins}};
}

}  // namespace

TrainingSamples CollectLabelledImageSamples(const image::FrameFeatures& frame,
                                            const JointPositions2d& joints,
                                            const body::BodyModel& model,
                                            const LimbOptions& limb_options,
                                            const SampleOptions& sample_options, uint64_t seed,
                                            int image_number) {
  std::vector<Limb2d> limbs;
  for (const NamedLimb& l : LspLimbs(joints, model, limb_options)) limbs.push_back(l.limb);
  Rng rng(seed, {1, static_cast<uint64_t>(image_number)});
  return CollectImageSamples(frame, limbs, sample_options, rng);
}

void CollectSequenceFlowSamples(const camera::Camera& camera,
                                const std::shared_ptr<const body::BodyModel>& model,
                                const Eigen::VectorXd& pose, const Eigen::VectorXd& previous,
                                const image::FrameFeatures& frame,
                                const std::vector<std::vector<cv::Mat>>& static_pyramids,
                                const FlowSampleOptions& options, uint64_t seed, int sequence,
                                int row, TrainingSamples* samples) {
  CONETRACK_CHECK(static_pyramids.size() >= 2);
  Rng rng(seed, {2, static_cast<uint64_t>(sequence), static_cast<uint64_t>(row)});
  const size_t before = samples->flow_on.empty() ? 0 : samples->flow_on[0].size();
  CollectFlowSamples(camera, model, pose, previous, frame, FlowCueOptions{}, options, rng, samples);
  const size_t on = samples->flow_on.empty() ? 0 : samples->flow_on[0].size() - before;
  const int pair = rng.UniformInt(0, static_cast<int>(static_pyramids.size()) - 2);
  CollectStaticDifferences(
      static_pyramids[pair + 1], static_pyramids[pair],
      static_cast<int>(std::lround(options.static_per_on * static_cast<double>(on))), rng, samples,
      options.static_shift_px);
}

std::string TrainingReportJson(const TrainingSamples& samples,
                               const std::vector<double>& edge_sigmas,
                               const std::vector<double>& ridge_sigmas,
                               const SampleOptions& sample_options,
                               const LearnOptions& learn_options) {
  nlohmann::json report;
  report["samples"] = {{"edge", CountsPerScale(edge_sigmas, samples.edge_on, samples.edge_off)},
                       {"ridge", CountsPerScale(ridge_sigmas, samples.ridge_on, samples.ridge_off)},
                       {"flow", FlowCounts(samples, learn_options)}};
  report["flow_off_sources"] = FlowOffSources(samples);
  report["signed_edge"] = SignedEdge(samples, edge_sigmas);
  report["options"] = {{"limb_sampling",
                        {{"spacing_px", sample_options.sampling.spacing_px},
                         {"min_samples", sample_options.sampling.min_samples},
                         {"max_samples", sample_options.sampling.max_samples}}},
                       {"edge_bins", Bins(learn_options.edge_bins)},
                       {"ridge_bins", Bins(learn_options.ridge_bins)},
                       {"flow_bins", Bins(learn_options.flow_bins)},
                       {"smoothing",
                        {{"pseudo_count", learn_options.smoothing.pseudo_count},
                         {"kernel_bins", learn_options.smoothing.kernel_bins}}}};
  return report.dump();
}

}  // namespace conetrack::likelihood
