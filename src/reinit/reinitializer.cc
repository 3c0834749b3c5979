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

void FailureDetectorOptions::VisitFields(OptionVisitor& v) {
  v.Number("bias", &bias, Range::Any(), "Logistic model of P(lost): the intercept");
  v.Number("score_weight", &score_weight, Range::Any(),
           "Its weight of the chain's log ratio per sample");
  v.Number("drop_weight", &drop_weight, Range::Any(),
           "Its weight of the drop below the chain's running median score");
  v.Number("spread_weight", &spread_weight, Range::Any(),
           "Its weight of log(1 + the end joint's 2D spread over the particles, px)");
  v.Number("ess_weight", &ess_weight, Range::Any(), "Its weight of ESS / N");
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
  const FailureDetectorOptions& o = options_;
  const double z = o.bias + o.score_weight * f.score_per_sample + o.drop_weight * f.drop +
                   o.spread_weight * std::log1p(f.end_spread_px) + o.ess_weight * f.ess_fraction;
  return 1.0 / (1.0 + std::exp(-z));
}

ChainFeatures FailureDetector::WithDrop(int chain, ChainFeatures f) const {
  const std::vector<double>& good = history_.at(chain).scores;
  f.drop = good.empty() ? 0.0 : Median(good) - f.score_per_sample;
  return f;
}

bool FailureDetector::Update(int chain, const ChainFeatures& f, double probability) {
  History& h = history_.at(chain);
  const bool lost_now = f.visible && probability > options_.threshold;
  h.lost.push_back(lost_now);
  if (static_cast<int>(h.lost.size()) > options_.window) h.lost.erase(h.lost.begin());
  if (!lost_now && f.visible) {
    h.scores.push_back(f.score_per_sample);
    if (static_cast<int>(h.scores.size()) > options_.median_frames)
      h.scores.erase(h.scores.begin());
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

void ReinitOptions::VisitFields(OptionVisitor& v) {
  v.Text(
      "mode", "Re-initialisation of lost limb chains: auto (detect and search) or off",
      [this] { return std::string(enabled ? "auto" : "off"); },
      [this](const std::string& text) {
        if (text != "auto" && text != "off") ThrowUnknownChoice("reinit mode", text, "auto, off");
        enabled = text == "auto";
      });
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
      features_(chains_.size()) {
  for (const body::LimbChain& chain : chains_) stages_.push_back(StagesOf(chain));
}

ChainFeatures Reinitializer::FeaturesOf(const filter::ParticleFilter& filter, int c, int map,
                                        const Eigen::VectorXd& weights) const {
  const body::LimbChain& chain = chains_[c];
  const ChainScore s =
      view_.Score(filter.particles().poses.col(map), chain.parts, filter.previous_slot(map));
  ChainFeatures f;
  f.visible = s.num_samples > 0;
  f.score_per_sample = f.visible ? s.log_ratio / s.num_samples : 0.0;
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
  return detector_.WithDrop(c, f);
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
                                     const std::vector<int>& dofs, const Bounds& bounds, int stage,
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
    if (static_cast<int>(seeds.size()) >= options_.pso.swarm_size / 2) break;
    Eigen::VectorXd x(dofs.size());
    for (std::size_t k = 0; k < dofs.size(); ++k) x[k] = s[dofs[k]];
    seeds.push_back(x);
  }
  const Rng rng(seed_, {0x5e1417ull, static_cast<uint64_t>(filter.frame()),
                        static_cast<uint64_t>(c), static_cast<uint64_t>(stage)});
  PsoResult r = MinimizePso(cost, bounds, options_.pso, rng, seeds);
  *pose = with(r.best_position);
  return r;
}

ReinitEvent Reinitializer::Search(const filter::ParticleFilter& filter, int c, int map,
                                  std::vector<Eigen::VectorXd>* poses) const {
  const body::LimbChain& chain = chains_[c];
  const Eigen::VectorXd map_pose = filter.particles().poses.col(map);
  const Eigen::VectorXd lower = model_.LowerLimits(), upper = model_.UpperLimits();
  const std::vector<Eigen::VectorXd> seeds = Seeds(c, map_pose);
  const auto box = [&](const std::vector<int>& dofs, const Eigen::VectorXd* around) {
    Bounds b{Eigen::VectorXd(dofs.size()), Eigen::VectorXd(dofs.size())};
    for (std::size_t k = 0; k < dofs.size(); ++k) {
      const int d = dofs[k];
      b.lower[k] = around ? std::max(lower[d], (*around)[d] - options_.refine_radius) : lower[d];
      b.upper[k] = around ? std::min(upper[d], (*around)[d] + options_.refine_radius) : upper[d];
    }
    return b;
  };
  ReinitEvent event;
  event.frame = filter.frame();
  event.chain = chain.name;
  event.score_before = view_.Score(map_pose, ~uint64_t{0}, -1).log_ratio;
  // Part by part from the shoulder or hip (Stages), then all the chain's
  // DOFs together in a box around that: each stage a search of 2-3 DOFs.
  Eigen::VectorXd pose = map_pose;
  int stage = 0;
  for (const Stage& s : stages_[c])
    event.evaluations +=
        SearchStage(filter, c, s.dofs, box(s.dofs, nullptr), stage++, seeds, &pose).evaluations;
  const Eigen::VectorXd coarse = pose;
  const PsoResult r =
      SearchStage(filter, c, chain.dofs, box(chain.dofs, &coarse), stage, {coarse}, &pose);
  event.evaluations += r.evaluations + 1;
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
  const Eigen::VectorXd log_w = filter.particles().log_weights + filter.log_likelihoods();
  const int map = MapIndex(log_w);
  const Eigen::VectorXd weights = filter::NormalizedLinearWeights(log_w);
  std::vector<int> replaceable;  // the particles to replace, lowest weight first (when needed)
  std::vector<filter::Injection> injections;
  std::vector<char> taken(filter.size(), 0);
  taken[map] = 1;
  const int per_chain =
      std::max(1, static_cast<int>(std::lround(options_.inject_fraction * filter.size())));
  for (int c = 0; c < static_cast<int>(chains_.size()); ++c) {
    if (std::find(options_.chains.begin(), options_.chains.end(), chains_[c].name) ==
        options_.chains.end())
      continue;
    features_[c] = FeaturesOf(filter, c, map, weights);
    const double p = detector_.Probability(features_[c]);
    if (!detector_.Update(c, features_[c], p)) {
      last_good_[c] = filter.particles().poses.col(map);
      continue;
    }
    std::vector<Eigen::VectorXd> poses;
    ReinitEvent event = Search(filter, c, map, &poses);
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
