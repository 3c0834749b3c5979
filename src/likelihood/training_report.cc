#include "conetrack/likelihood/training_report.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <cmath>

#include "conetrack/core/error.h"

namespace conetrack::likelihood {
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
  report["samples"] = {
      {"edge", CountsPerScale(edge_sigmas, samples.edge_on, samples.edge_off)},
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
