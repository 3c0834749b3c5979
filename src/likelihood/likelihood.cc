#include "conetrack/likelihood/likelihood.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "conetrack/core/error.h"
#include "conetrack/likelihood/occlusion.h"

namespace conetrack::likelihood {

std::vector<std::string> KnownCueNames() { return {"edge", "ridge", "flow"}; }

namespace {

void CheckCueName(const std::string& name) {
  const std::vector<std::string> known = KnownCueNames();
  if (std::find(known.begin(), known.end(), name) == known.end()) {
    throw InputError(fmt::format("unknown cue '{}' (known: {})", name, fmt::join(known, ", ")));
  }
}

}  // namespace

void LikelihoodOptions::CheckCues() const {
  std::set<std::string> seen;
  for (const CueSpec& spec : cues) {
    CheckCueName(spec.name);
    if (!seen.insert(spec.name).second)
      throw InputError(fmt::format("cue '{}' is listed twice", spec.name));
    if (!(std::isfinite(spec.weight) && spec.weight >= 0))
      throw InputError(
          fmt::format("cue '{}': weight must be finite and >= 0 (got {})", spec.name, spec.weight));
  }
}

namespace {

bool SameWeights(const std::vector<CueSpec>& cues) {
  for (const CueSpec& c : cues)
    if (c.weight != cues.front().weight) return false;
  return true;
}

}  // namespace

void LikelihoodOptions::VisitFields(OptionVisitor& v) {
  v.Text(
      "cues", "Likelihood cues, comma-separated, from edge, ridge, flow; none = the prior alone",
      [this] {
        std::string names;
        for (const CueSpec& c : cues) {
          if (!names.empty()) names += ',';
          names += c.name;
        }
        return names.empty() ? std::string("none") : names;
      },
      [this](const std::string& text) {
        SetCueNames(text == "none" ? std::vector<std::string>{} : SplitCommas(text));
      });
  v.Text(
      "cue_weights", "Weight (temperature) of the cues, >= 0: one for all, or one per cue",
      [this] {
        if (cues.empty() || SameWeights(cues))
          return NumberText(cues.empty() ? 1.0 : cues[0].weight);
        std::string weights;
        for (const CueSpec& c : cues) {
          if (!weights.empty()) weights += ',';
          weights += NumberText(c.weight);
        }
        return weights;
      },
      [this](const std::string& text) { SetCueWeights(SplitCommas(text)); });
  v.Section("edge", "The edge cue's sampling and placeholder model", FieldsOf(edge), "edge cue");
  v.Section("ridge", "The ridge cue's sampling", FieldsOf(ridge), "ridge cue");
  v.Section("flow", "The flow cue's sampling", FieldsOf(flow), "flow cue");
  TextField(v, "likelihood_model", &model_path,
            "Learned likelihood model (.h5), default (the shipped one) or placeholder (the edge "
            "cue's parametric model, no ridge or flow)");
}

void LikelihoodOptions::SetCueNames(const std::vector<std::string>& names) {
  std::vector<CueSpec> next;
  for (std::size_t i = 0; i < names.size(); ++i) {
    // The weights follow: one for all stays one for all, one per cue stays
    // per position when the count is kept.
    double weight = cues.empty() ? 1.0 : cues[0].weight;
    if (!SameWeights(cues)) {
      if (cues.size() != names.size())
        throw InputError(
            fmt::format("--cue-weights: {} weights for {} cues (give one for all, or one per cue)",
                        cues.size(), names.size()));
      weight = cues[i].weight;
    }
    next.push_back({names[i], weight});
  }
  const std::vector<CueSpec> before = std::exchange(cues, next);
  try {
    CheckCues();
  } catch (...) {
    cues = before;
    throw;
  }
}

void LikelihoodOptions::SetCueWeights(const std::vector<std::string>& texts) {
  std::vector<double> weights;
  for (const std::string& t : texts) {
    const double w = ParseNumber(t, "--cue-weights: a weight");
    if (!(std::isfinite(w) && w >= 0))
      throw InputError(fmt::format("--cue-weights: a weight must be finite and >= 0 (got {})", t));
    weights.push_back(w);
  }
  if (weights.size() != 1 && weights.size() != cues.size())
    throw InputError(
        fmt::format("--cue-weights: {} weights for {} cues (give one for all, or one per cue)",
                    weights.size(), cues.size()));
  for (std::size_t i = 0; i < cues.size(); ++i)
    cues[i].weight = weights.size() == 1 ? weights[0] : weights[i];
}

void LikelihoodOptions::Check() const {
  CheckCues();
  for (const CueSpec& spec : cues) {
    if (spec.name == "edge") edge.Check();
    if (spec.name == "ridge") ridge.Check();
    if (spec.name == "flow") flow.Check();
    if (spec.name != "edge" && model == nullptr)
      throw InputError(
          fmt::format("cue '{}' needs a learned likelihood model (--likelihood-model; "
                      "only the edge cue has a placeholder)",
                      spec.name));
  }
}

std::unique_ptr<Cue> CreateCue(const std::string& name, const LikelihoodOptions& options) {
  CheckCueName(name);
  if (name == "ridge") return std::make_unique<RidgeCue>(options.ridge, options.model);
  if (name == "flow") return std::make_unique<FlowCue>(options.flow, options.model);
  // With a learned model the edge cue scores its histograms, else the
  // placeholder model (edge_cue.h).
  return std::make_unique<EdgeCue>(options.edge, options.model);
}

Likelihood::Likelihood(const LikelihoodOptions& options)
    : occlusion_tolerance_mm_(options.edge.occlusion_tolerance_mm) {
  options.Check();
  for (const CueSpec& spec : options.cues) {
    cues_.push_back(CreateCue(spec.name, options));
    weights_.push_back(spec.weight);
  }
}

CueScore Likelihood::WeightedSum(const CueContext& context) const {
  CueScore total;
  for (std::size_t i = 0; i < cues_.size(); ++i) {
    if (weights_[i] == 0) continue;
    const CueScore score = cues_[i]->Score(context);
    total.log_ratio += weights_[i] * score.log_ratio;
    total.num_samples += score.num_samples;
  }
  return total;
}

CueScore Likelihood::Evaluate(const CueContext& context) const {
  // One occlusion test for every cue (cue.h CueContext::occlusion) when more
  // than one scores: the same answers as one each. A local object, as in
  // occlusion.h WithOcclusionTest (not a std::optional, measured slower).
  const int scoring = static_cast<int>(
      std::count_if(weights_.begin(), weights_.end(), [](double w) { return w != 0; }));
  if (scoring < 2 || context.occlusion != nullptr) return WeightedSum(context);
  const OcclusionTest shared(context.body, context.camera, occlusion_tolerance_mm_, context.parts);
  CueContext with_occlusion = context;
  with_occlusion.occlusion = &shared;
  return WeightedSum(with_occlusion);
}

std::vector<CueScore> Likelihood::PartScores(const CueContext& context) const {
  std::vector<CueScore> parts(context.body.parts.size());
  // One occlusion test of all the scored parts, which each part's scoring
  // reads (occlusion.h WithOcclusionTest: a test of more targets gives the
  // same answers): the samples and their visibility are Evaluate's.
  const OcclusionTest shared(context.body, context.camera, occlusion_tolerance_mm_, context.parts);
  CueContext one = context;
  if (one.occlusion == nullptr) one.occlusion = &shared;
  for (std::size_t p = 0; p < parts.size() && p < 64; ++p) {
    if (!((context.parts >> p) & 1)) continue;
    one.parts = uint64_t{1} << p;
    parts[p] = WeightedSum(one);
  }
  return parts;
}

std::vector<std::string> Likelihood::CueNames() const {
  std::vector<std::string> names;
  for (const auto& cue : cues_) names.emplace_back(cue->Name());
  return names;
}

bool Likelihood::NeedsSecondOrder() const {
  return std::any_of(cues_.begin(), cues_.end(),
                     [](const auto& cue) { return cue->NeedsSecondOrder(); });
}

void Likelihood::AddFeatureNeeds(image::FeatureOptions* options) const {
  for (const auto& cue : cues_) cue->AddFeatureNeeds(options);
}

bool Likelihood::NeedsPreviousFrame() const {
  return std::any_of(cues_.begin(), cues_.end(),
                     [](const auto& cue) { return cue->NeedsPreviousFrame(); });
}

}  // namespace conetrack::likelihood
