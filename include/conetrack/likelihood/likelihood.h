// The likelihood of a particle: a weighted sum of cue log-ratios,
//   log p(I_t | pose) - log p(I_t | background) = sum_c w_c log r_c(I_t, pose),
// the cues treated as independent given the pose (Sidenbladh & Black, IJCV
// 2003, Eq. 11; Sidenbladh, Black & Fleet, ECCV 2000, Sec. 4). A weight w_c < 1
// flattens a cue (a temperature, as in annealed particle filtering, Deutscher
// et al., CVPR 2000), w_c = 0 switches it off. With no cues the likelihood is
// constant and the tracker follows the prior alone.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/likelihood/cue.h"
#include "conetrack/likelihood/edge_cue.h"
#include "conetrack/likelihood/flow_cue.h"
#include "conetrack/likelihood/histogram_model.h"
#include "conetrack/likelihood/ridge_cue.h"

namespace conetrack::likelihood {

struct CueSpec {
  std::string name = "edge";  // a name of KnownCueNames()
  double weight = 1.0;        // w_c, finite and >= 0
};

struct LikelihoodOptions {
  // The cues and their weights; each name at most once; empty = prior only.
  std::vector<CueSpec> cues = {CueSpec{}};
  // Options of the cues.
  EdgeCueOptions edge;
  RidgeCueOptions ridge;
  FlowCueOptions flow;
  // The learned statistics (histogram_model.h; io::ReadLikelihoodModel). Set:
  // "edge" scores with the learned edge histograms; null: with the
  // placeholder model (edge_cue.h). "ridge" and "flow" need it.
  std::shared_ptr<const LikelihoodModel> model;
  // Where `model` comes from, for configuration files: a file, "default"
  // (the shipped one) or "placeholder" (none); io::LoadLikelihoodModel reads it.
  std::string model_path = "placeholder";
  // The fields' table (core/options.h): cues ("edge,ridge,flow", or
  // "none"), cue_weights (one for all, or one per cue), likelihood_model
  // (model_path).
  void VisitFields(OptionVisitor& v);
  // Throws InputError for an unknown cue name (listing the known ones), a
  // repeated cue, a bad weight, bad options of a listed cue, or a learned
  // cue without a model (or whose histograms the model lacks).
  void Check() const;
  // The cue list alone: an unknown or repeated name, or a bad weight (what a
  // configuration file's `cues` and `cue_weights` keys can break before any
  // model is read).
  void CheckCues() const;
  // The cue list by name (weights kept: one for all, or per position when
  // the count is kept), and the weights as text (one, or one per cue).
  // InputError on an unknown cue or a bad weight or count.
  void SetCueNames(const std::vector<std::string>& names);
  void SetCueWeights(const std::vector<std::string>& weights);
};

// The cue `name` configured from `options`; InputError for an unknown name.
std::unique_ptr<Cue> CreateCue(const std::string& name, const LikelihoodOptions& options);

class Likelihood {
 public:
  explicit Likelihood(const LikelihoodOptions& options);  // calls options.Check()

  // sum_c w_c Score_c(context).log_ratio, and the total number of samples.
  // Thread-safe.
  CueScore Evaluate(const CueContext& context) const;
  double LogLikelihood(const CueContext& context) const { return Evaluate(context).log_ratio; }
  // Evaluate's terms part by part: entry p (of context.body.parts) holds
  // the weighted log ratio and the samples of part p's own samples, for the
  // parts of context.parts (the others 0), every part still occluding. Their
  // sum is Evaluate(context) up to rounding; a limb chain's score (the
  // failure detector's part scores, reinit/) is the sum over its parts. About
  // the cost of one Evaluate: the same samples, one occlusion test, a cue
  // call per part. Thread-safe.
  std::vector<CueScore> PartScores(const CueContext& context) const;

  int num_cues() const { return static_cast<int>(cues_.size()); }
  const Cue& cue(int i) const { return *cues_.at(i); }
  double weight(int i) const { return weights_.at(i); }
  // Names of the cues in order, e.g. {"edge"}.
  std::vector<std::string> CueNames() const;
  // Whether any cue reads second derivatives (image::FeatureOptions::second_order).
  bool NeedsSecondOrder() const;
  // Every cue's Cue::AddFeatureNeeds (the tracker's frame features).
  void AddFeatureNeeds(image::FeatureOptions* options) const;
  // Whether a cue reads the previous frame (the flow cue).
  bool NeedsPreviousFrame() const;

 private:
  // sum_c w_c Score_c(context) over the cues of nonzero weight.
  CueScore WeightedSum(const CueContext& context) const;

  std::vector<std::unique_ptr<Cue>> cues_;
  std::vector<double> weights_;
  // Of the occlusion test shared by the cues (Evaluate): the edge cue's; a
  // cue with another tolerance builds its own.
  double occlusion_tolerance_mm_;
};

}  // namespace conetrack::likelihood
