#include "conetrack/reinit/reinitializer.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "conetrack/core/error.h"
#include "conetrack/filter/weights.h"

namespace conetrack::reinit {
namespace {

double Median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), mid, x.end());
  return *mid;
}

// The index of the largest entry (the first on ties).
int MapIndex(const Eigen::VectorXd& w) {
  int best = 0;
  for (int i = 1; i < w.size(); ++i)
    if (w[i] > w[best]) best = i;
  return best;
}

// Every index but `keep`, in ascending log_w (ties by index).
std::vector<int> AscendingWeights(const Eigen::VectorXd& log_w, int keep) {
  std::vector<int> order(log_w.size());
  std::iota(order.begin(), order.end(), 0);
  order.erase(order.begin() + keep);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return log_w[a] < log_w[b] || (log_w[a] == log_w[b] && a < b);
  });
  return order;
}

}  // namespace

Eigen::VectorXd ChainFeatures::Vector() const {
  Eigen::VectorXd x(static_cast<int>(kChainFeatureNames.size()));
  x << score_per_sample, drop, relative_score, distal_score, sample_fraction,
      std::log1p(probe_gain), std::log1p(end_spread_px), ess_fraction;
  return x;
}

Eigen::VectorXd FailureDetectorOptions::Weights() const {
  Eigen::VectorXd w(static_cast<int>(kChainFeatureNames.size()));
  w << score_weight, drop_weight, relative_weight, distal_weight, samples_weight, probe_weight,
      spread_weight, ess_weight;
  return w;
}

void FailureDetectorOptions::SetWeights(const Eigen::VectorXd& w) {
  CONETRACK_CHECK(w.size() == static_cast<int>(kChainFeatureNames.size()),
                  "failure detector: weights of the wrong size");
  score_weight = w[0];
  drop_weight = w[1];
  relative_weight = w[2];
  distal_weight = w[3];
  samples_weight = w[4];
  probe_weight = w[5];
  spread_weight = w[6];
  ess_weight = w[7];
}

void FailureDetectorOptions::VisitFields(OptionVisitor& v) {
  TextField(v, "model", &model,
            "Trained detector (conetrack train-failure): default (the shipped one), none (the "
            "weights below) or an .h5 path; a model's bias and weights replace those below");
  v.Number("bias", &bias, Range::Any(), "Logistic model of P(lost): the intercept");
  v.Number("score_weight", &score_weight, Range::Any(),
           "Its weight of the chain's log ratio per sample");
  v.Number("drop_weight", &drop_weight, Range::Any(),
           "Its weight of the drop below the chain's running median score");
  v.Number("relative_weight", &relative_weight, Range::Any(),
           "Its weight of the chain's score per sample less the torso's");
  v.Number("distal_weight", &distal_weight, Range::Any(),
           "Its weight of the score per sample of the chain's parts below its first");
  v.Number("samples_weight", &samples_weight, Range::Any(),
           "Its weight of the chain's samples over their running median");
  v.Number("probe_weight", &probe_weight, Range::Any(),
           "Its weight of log(1 + the probe's gain over the MAP's log ratio)");
  v.Number("spread_weight", &spread_weight, Range::Any(),
           "Its weight of log(1 + the end joint's 2D spread over the particles, px)");
  v.Number("ess_weight", &ess_weight, Range::Any(), "Its weight of ESS / N");
  v.Integer("probe_swarm", &probe_swarm, Range::Closed(0, 1000),
            "Particles of the probe's swarm (the probe_gain feature; 0: no probe)");
  v.Integer("probe_generations", &probe_generations, Range::Closed(1, 1000),
            "Generations of each probe stage");
  v.Number("threshold", &threshold, Range::Open(0, 1), "P(lost) above which a frame is lost");
  v.Integer("lost_frames", &lost_frames, Range::Closed(1, 100),
            "Lost frames among the last `window` that make a chain lost");
  v.Integer("window", &window, Range::Closed(1, 100), "Frames of the k-of-n rule");
  v.Integer("median_frames", &median_frames, Range::Closed(1, 1000),
            "Good frames of a chain's running median score");
}

void FailureDetectorOptions::Check() const {
  CheckFieldsOf(*this, "failure detector");
  if (lost_frames > window)
    throw InputError(fmt::format("failure detector: lost_frames ({}) must be <= window ({})",
                                 lost_frames, window));
}

FailureDetector::FailureDetector(const FailureDetectorOptions& options, int num_chains)
    : options_((options.Check(), options)), history_(num_chains) {}

double FailureDetector::Probability(const ChainFeatures& f) const {
  const double z = options_.bias + options_.Weights().dot(f.Vector());
  return 1.0 / (1.0 + std::exp(-z));
}

ChainFeatures FailureDetector::WithHistory(int chain, ChainFeatures f) const {
  const History& h = history_.at(chain);
  f.drop = h.scores.empty() ? 0.0 : Median(h.scores) - f.score_per_sample;
  const double usual = h.samples.empty() ? 0.0 : Median(h.samples);
  f.sample_fraction = usual > 0 ? f.num_samples / usual : 1.0;
  return f;
}

bool FailureDetector::Update(int chain, const ChainFeatures& f, double probability) {
  History& h = history_.at(chain);
  const bool lost_now = f.visible && probability > options_.threshold;
  h.lost.push_back(lost_now);
  if (static_cast<int>(h.lost.size()) > options_.window) h.lost.erase(h.lost.begin());
  // Every visible frame joins the median, whatever the verdict: the features
  // must not depend on the detector's weights, or a model trained on runs of
  // one detector would see other features under another (train-failure).
  if (f.visible) {
    h.scores.push_back(f.score_per_sample);
    h.samples.push_back(f.num_samples);
    if (static_cast<int>(h.scores.size()) > options_.median_frames) {
      h.scores.erase(h.scores.begin());
      h.samples.erase(h.samples.begin());
    }
  }
  return std::count(h.lost.begin(), h.lost.end(), 1) >= options_.lost_frames;
}

void FailureDetector::Reset(int chain) { history_.at(chain).lost.clear(); }

PsoOptions ReinitOptions::DefaultPso() {
  PsoOptions o;
  // A few hundred chain scorings a search: a small share of a frame's
  // particles x layers (1,000 x 13 at the defaults).
  o.swarm_size = 30;
  o.generations = 30;
  o.stagnation_generations = 8;
  return o;
}

namespace {
constexpr std::array<std::pair<ReinitMode, const char*>, 3> kReinitModeNames = {
    {{ReinitMode::kAuto, "auto"}, {ReinitMode::kDetect, "detect"}, {ReinitMode::kOff, "off"}}};
}  // namespace

void ReinitOptions::VisitFields(OptionVisitor& v) {
  ChoiceField(v, "mode", &mode, kReinitModeNames,
              "Re-initialisation of lost limb chains: auto (detect and search), detect (record "
              "the detector's judgements only) or off");
  v.Number("inject_fraction", &inject_fraction, Range::Open(0, 1),
           "Share of the particles a re-initialised chain replaces");
  v.Number("min_gain", &min_gain, Range::AtLeast(0),
           "Log ratio by which the swarm's best must beat the estimate's chain");
  v.Number("refine_radius", &refine_radius, Range::Above(0),
           "Half-width of the final search's box around the part-by-part result (rad, mm)");
  v.Text(
      "chains", "Chains watched and re-initialised, comma separated (left_arm, right_arm, "
      "left_leg, right_leg)",
      [this] { return fmt::format("{}", fmt::join(chains, ",")); },
      [this](const std::string& text) { chains = SplitCommas(text); });
  v.Section("detector", "The failure detector", FieldsOf(detector));
  v.Section("pso", "The particle swarm of a search", FieldsOf(pso));
}

void ReinitOptions::Check() const {
  CheckFieldsOf(*this, "reinit");
  for (const std::string& name : chains)
    if (name != "left_arm" && name != "right_arm" && name != "left_leg" && name != "right_leg")
      ThrowUnknownChoice("reinit chain", name, "left_arm, right_arm, left_leg, right_leg");
  detector.Check();
  pso.Check();
}

Reinitializer::Reinitializer(const ReinitOptions& options, const body::BodyModel& model,
                             const TrackerView& view, uint64_t seed,
                             std::vector<Eigen::VectorXd> database)
    : options_((options.Check(), options)),
      model_(model),
      view_(view),
      seed_(seed),
      database_(std::move(database)),
      chains_(body::LimbChains(model)),
      detector_(options.detector, static_cast<int>(chains_.size())),
      last_good_(chains_.size()),
      judgements_(chains_.size()) {
  probe_pso_ = options_.pso;
  probe_pso_.swarm_size = std::max(2, options_.detector.probe_swarm);
  probe_pso_.generations = options_.detector.probe_generations;
  probe_pso_.stagnation_generations = options_.detector.probe_generations;
  for (const body::LimbChain& chain : chains_) {
    stages_.push_back(StagesOf(chain));
    distal_parts_.push_back(chain.parts & (chain.parts - 1));  // the lowest part (the root) off
  }
}

namespace {
double PerSample(const ChainScore& s) {
  return s.num_samples > 0 ? s.log_ratio / s.num_samples : 0.0;
}
}  // namespace

ChainFeatures Reinitializer::FeaturesOf(const filter::ParticleFilter& filter, int c, int map,
                                        const Eigen::VectorXd& weights, double torso_per_sample,
                                        double map_score) const {
  const body::LimbChain& chain = chains_[c];
  const ChainScore s =
      view_.Score(filter.particles().poses.col(map), chain.parts, filter.previous_slot(map));
  ChainFeatures f;
  f.visible = s.num_samples > 0;
  f.num_samples = s.num_samples;
  f.score_per_sample = PerSample(s);
  f.relative_score = f.score_per_sample - torso_per_sample;
  f.distal_score = PerSample(
      view_.Score(filter.particles().poses.col(map), distal_parts_[c], filter.previous_slot(map)));
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d square = Eigen::Vector2d::Zero();
  for (int i = 0; i < filter.size(); ++i) {
    const Eigen::Vector2d px = view_.JointPx(filter.slot(i), chain.end_joint);
    if (!px.allFinite()) continue;
    mean += weights[i] * px;
    square += weights[i] * px.cwiseProduct(px);
  }
  f.end_spread_px = std::sqrt(std::max(0.0, (square - mean.cwiseProduct(mean)).sum()));
  f.ess_fraction = 1.0 / (weights.squaredNorm() * filter.size());
  if (options_.detector.probe_swarm > 0) Probe(filter, c, map, map_score, &f);
  return detector_.WithHistory(c, f);
}

std::vector<Eigen::VectorXd> Reinitializer::Seeds(int c, const Eigen::VectorXd& map_pose) const {
  std::vector<Eigen::VectorXd> seeds;
  if (last_good_[c].size() > 0) seeds.push_back(last_good_[c]);
  seeds.push_back(map_pose);
  seeds.insert(seeds.end(), database_.begin(), database_.end());
  return seeds;
}

namespace {

// Whether DOF d turns its part about the part's own cone axis: a truncated
// cone is symmetric about its axis, so such a twist moves none of the part's
// image (only its children's).
bool IsTwist(const body::BodyModel& model, int d) {
  const body::Dof& dof = model.dof(d);
  return dof.type == body::DofType::kRevolute &&
         std::abs(dof.axis.dot(model.part(dof.part).direction)) > 0.99;
}

}  // namespace

std::vector<Reinitializer::Stage> Reinitializer::StagesOf(const body::LimbChain& chain) const {
  // Parents come before their children in a model, so part order is chain
  // order. A part's twist is searched with its child, whose image it moves;
  // a part without DOFs (a rigid hand) moves with its parent's stage.
  std::vector<Stage> stages;
  std::vector<int> carried;
  for (int p = 0; p < model_.NumParts(); ++p) {
    if (!((chain.parts >> p) & 1)) continue;
    Stage stage{carried};
    carried.clear();
    for (const int d : model_.part(p).dofs) (IsTwist(model_, d) ? carried : stage.dofs).push_back(d);
    if (!stage.dofs.empty()) stages.push_back(stage);
  }
  return stages;
}

PsoResult Reinitializer::SearchStage(const filter::ParticleFilter& filter, int c,
                                     const PsoOptions& pso, const std::vector<int>& dofs,
                                     const Bounds& bounds, int stage,
                                     const std::vector<Eigen::VectorXd>& seed_poses,
                                     Eigen::VectorXd* pose) const {
  const auto with = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd p = *pose;
    for (std::size_t k = 0; k < dofs.size(); ++k) p[dofs[k]] = x[k];
    return p;
  };
  // The search scores by this frame's evidence alone (previous slot -1): the
  // flow cue compares with the ancestor's previous pose, which for a lost
  // chain is the wrong one, and so penalises every pose but the lost one.
  // The whole body is scored, not the chain alone: a limb laid over another
  // part's boundary hides that part's samples (occlusion), so it cannot
  // take the same edge twice, which a chain's own score would let it.
  const CostFn cost = [&](const Eigen::VectorXd& x) {
    return -view_.Score(with(x), ~uint64_t{0}, -1).log_ratio;
  };
  std::vector<Eigen::VectorXd> seeds;
  for (const Eigen::VectorXd& s : seed_poses) {
    if (static_cast<int>(seeds.size()) >= std::max(1, pso.swarm_size / 2)) break;
    Eigen::VectorXd x(dofs.size());
    for (std::size_t k = 0; k < dofs.size(); ++k) x[k] = s[dofs[k]];
    seeds.push_back(x);
  }
  const Rng rng(seed_, {0x5e1417ull, static_cast<uint64_t>(filter.frame()),
                        static_cast<uint64_t>(c), static_cast<uint64_t>(stage)});
  PsoResult r = MinimizePso(cost, bounds, pso, rng, seeds);
  *pose = with(r.best_position);
  return r;
}

// The probe: the search's part-by-part stages with a small swarm (their own
// random streams, stage ids from 100). Each stage's swarm holds the MAP's
// values of its DOFs, so the gain is >= 0; a lost chain's true pose scores
// above the MAP's (the likelihood is right; the filter's particles have left
// it), and a few dozen scorings often find poses near it.
void Reinitializer::Probe(const filter::ParticleFilter& filter, int c, int map, double map_score,
                          ChainFeatures* f) const {
  const Eigen::VectorXd map_pose = filter.particles().poses.col(map);
  const std::vector<Eigen::VectorXd> seeds = Seeds(c, map_pose);
  Eigen::VectorXd pose = map_pose;
  double best = map_score;
  int stage = 100;
  for (const Stage& s : stages_[c]) {
    const PsoResult r =
        SearchStage(filter, c, probe_pso_, s.dofs, FullBox(s.dofs), stage++, seeds, &pose);
    best = std::max(best, -r.best_cost);
  }
  f->probe_gain = best - map_score;
}

Bounds Reinitializer::FullBox(const std::vector<int>& dofs) const {
  Bounds b{Eigen::VectorXd(dofs.size()), Eigen::VectorXd(dofs.size())};
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    b.lower[k] = model_.dof(dofs[k]).min;
    b.upper[k] = model_.dof(dofs[k]).max;
  }
  return b;
}

Bounds Reinitializer::RefineBox(const std::vector<int>& dofs, const Eigen::VectorXd& around) const {
  Bounds b = FullBox(dofs);
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    b.lower[k] = std::max(b.lower[k], around[dofs[k]] - options_.refine_radius);
    b.upper[k] = std::min(b.upper[k], around[dofs[k]] + options_.refine_radius);
  }
  return b;
}

ReinitEvent Reinitializer::Search(const filter::ParticleFilter& filter, int c, int map,
                                  double map_score, std::vector<Eigen::VectorXd>* poses) const {
  const body::LimbChain& chain = chains_[c];
  const Eigen::VectorXd map_pose = filter.particles().poses.col(map);
  const std::vector<Eigen::VectorXd> seeds = Seeds(c, map_pose);
  ReinitEvent event;
  event.frame = filter.frame();
  event.chain = chain.name;
  event.score_before = map_score;
  // Part by part from the shoulder or hip (Stages), then all the chain's
  // DOFs together in a box around that: each stage a search of 2-3 DOFs.
  Eigen::VectorXd pose = map_pose;
  int stage = 0;
  for (const Stage& s : stages_[c])
    event.evaluations +=
        SearchStage(filter, c, options_.pso, s.dofs, FullBox(s.dofs), stage++, seeds, &pose)
            .evaluations;
  const Eigen::VectorXd coarse = pose;
  const PsoResult r = SearchStage(filter, c, options_.pso, chain.dofs,
                                  RefineBox(chain.dofs, coarse), stage, {coarse}, &pose);
  event.evaluations += r.evaluations + 1;  // + the MAP's scoring (map_score, shared by the chains)
  event.score_after = -r.best_cost;
  event.best_pose = pose;
  if (!(event.score_after >= event.score_before + options_.min_gain)) return event;
  // The final stage's personal bests, best first.
  std::vector<int> order(r.personal_best_costs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return r.personal_best_costs[a] < r.personal_best_costs[b];
  });
  for (const int i : order) {
    if (!(-r.personal_best_costs[i] >= event.score_before + options_.min_gain)) break;
    Eigen::VectorXd p = coarse;
    for (std::size_t k = 0; k < chain.dofs.size(); ++k)
      p[chain.dofs[k]] = r.personal_bests(static_cast<int>(k), i);
    poses->push_back(p);
  }
  return event;
}

void Reinitializer::Run(filter::ParticleFilter& filter) {
  events_.clear();
  // Prior weight x likelihood: the weights the estimate stage will use.
  const Eigen::VectorXd log_w =
      filter.particles().log_weights + filter.log_factors() + filter.log_likelihoods();
  const int map = MapIndex(log_w);
  const Eigen::VectorXd weights = filter::NormalizedLinearWeights(log_w);
  std::vector<int> replaceable;  // the particles to replace, lowest weight first (when needed)
  std::vector<filter::Injection> injections;
  std::vector<char> taken(filter.size(), 0);
  taken[map] = 1;
  const int per_chain =
      std::max(1, static_cast<int>(std::lround(options_.inject_fraction * filter.size())));
  // The torso chain (chains_[0], body/limb_chains.h) is the image's contrast
  // reference of the relative_score feature.
  const double torso = PerSample(
      view_.Score(filter.particles().poses.col(map), chains_[0].parts, filter.previous_slot(map)));
  // The MAP's whole-body log ratio without flow, which the probe and the
  // search must beat.
  const double map_score =
      view_.Score(filter.particles().poses.col(map), ~uint64_t{0}, -1).log_ratio;
  for (int c = 0; c < static_cast<int>(chains_.size()); ++c) {
    if (std::find(options_.chains.begin(), options_.chains.end(), chains_[c].name) ==
        options_.chains.end())
      continue;
    ChainJudgement& j = judgements_[c];
    j.watched = true;
    j.features = FeaturesOf(filter, c, map, weights, torso, map_score);
    j.probability = detector_.Probability(j.features);
    j.lost = detector_.Update(c, j.features, j.probability);
    if (!j.lost) {
      last_good_[c] = filter.particles().poses.col(map);
      continue;
    }
    if (options_.mode != ReinitMode::kAuto) continue;
    const double p = j.probability;
    std::vector<Eigen::VectorXd> poses;
    ReinitEvent event = Search(filter, c, map, map_score, &poses);
    event.probability = p;
    if (replaceable.empty()) replaceable = AscendingWeights(log_w, map);
    for (const int i : replaceable) {
      if (event.injected >= per_chain || poses.empty()) break;
      if (taken[i]) continue;
      taken[i] = 1;
      const Eigen::VectorXd& pose = poses[event.injected % poses.size()];
      injections.push_back({i, view_.LatentWithPose(filter.particles().latent.col(map), pose), map});
      ++event.injected;
    }
    if (event.injected > 0) detector_.Reset(c);
    events_.push_back(event);
  }
  if (!injections.empty()) filter.Inject(injections);
}

}  // namespace conetrack::reinit
