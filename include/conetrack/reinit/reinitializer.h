// Failure detection and re-initialisation of lost limb chains: a filter
// extension stage (filter/particle_filter.h) run after the weighting.
//
// Why: a particle filter whose particles have all left a fast limb never
// proposes it again, although the likelihood scores the true pose higher
// (the benchmark's arm motions lose both arms by frame 31-50). The hand
// trackers this follows detect a tracking failure from the fit's alignment
// and then search the pose afresh with particle swarm optimisation
// (Oikonomidis, Kyriazis & Argyros, BMVC 2011; Qian et al., CVPR 2014;
// Tagliasacchi et al., SGP 2015).
//
// Per frame and limb chain (body/limb_chains.h) the stage:
//  1. scores the chain of the frame's MAP particle (its part scores,
//     likelihood::Likelihood::PartScores, summed over the chain) and forms
//     the detector's features (ChainFeatures);
//  2. FailureDetector: a logistic model of P(lost | features), with a
//     k-of-n rule over the last frames (hysteresis against single bad frames);
//  3. for a lost chain: PSO (pso.h) over the chain's DOFs within their joint
//     limits, part by part from the shoulder or hip and then all together
//     near that result, the rest of the body at the MAP pose, maximising the
//     whole body's log ratio on this frame without the flow cue (whose
//     previous pose, the ancestor's, is the lost one); the swarm is seeded
//     with the chain's last pose judged good, the MAP's and the caller's
//     database poses, and uniform draws;
//  4. when the swarm's best beats the MAP's log ratio by min_gain, its best
//     distinct poses replace the lowest-weight particles through
//     ParticleFilter::Inject, which weighs them with the full likelihood
//     like every other particle.
//
// Probabilistic meaning: this is a heuristic restart, not an importance-
// corrected mixture proposal. The injected particles keep the prior
// log-weight of the particles they replace and are weighed by the
// likelihood alone; the proposal density of the swarm is not divided out.
// Between re-initialisations the filter is the plain SIR / annealed filter.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "conetrack/body/limb_chains.h"
#include "conetrack/core/options.h"
#include "conetrack/filter/particle_filter.h"
#include "conetrack/reinit/pso.h"

namespace conetrack::reinit {

struct ChainScore {
  double log_ratio = 0.0;  // of the chain's parts
  int num_samples = 0;
};

// What the stage asks of its tracker about the frame being weighed.
// Thread-safe: Score is called from the PSO's parallel loop.
class TrackerView {
 public:
  virtual ~TrackerView() = default;
  // The log ratio of the parts `parts` of `pose` on the current frame, with
  // the previous frame's body of `previous_slot` for the flow cue (-1: none).
  virtual ChainScore Score(const Eigen::VectorXd& pose, uint64_t parts,
                           int previous_slot) const = 0;
  // Joint `joint` (kJointNames index) of the body in slot `slot` (px).
  virtual Eigen::Vector2d JointPx(int slot, int joint) const = 0;
  // The latent state `latent` moved to show `pose` (MotionPrior::WithPose).
  virtual Eigen::VectorXd LatentWithPose(const Eigen::VectorXd& latent,
                                         const Eigen::VectorXd& pose) const = 0;
};

// The detector's features of one chain on one frame.
struct ChainFeatures {
  double score_per_sample = 0.0;  // the MAP's chain log ratio / its samples
  double drop = 0.0;              // running median of score_per_sample (past frames) - it
  double relative_score = 0.0;    // score_per_sample - the torso chain's (image contrast out)
  double distal_score = 0.0;      // log ratio per sample of the parts below the chain's first
                                  // (forearm and hand, shin and foot): the end a chain loses
  double probe_gain = 0.0;        // log ratio (whole body, no flow) by which a small swarm
                                  // over the chain's DOFs beats the MAP pose (>= 0)
  int num_samples = 0;            // the chain's samples
  double sample_fraction = 1.0;   // num_samples / its running median (past frames)
  double end_spread_px = 0.0;     // weighted 2D spread of the chain's end joint
  double ess_fraction = 1.0;      // ESS / N of the frame's weights
  bool visible = true;            // the chain had samples
  // The logistic model's inputs, in kChainFeatureNames order (the spread as
  // log(1 + px): a lost chain's particles spread by tens to hundreds of px).
  Eigen::VectorXd Vector() const;
};
inline constexpr std::array<const char*, 8> kChainFeatureNames = {
    "score_per_sample", "drop",           "relative_score",    "distal_score",
    "sample_fraction",  "log_probe_gain", "log_end_spread_px", "ess_fraction"};

struct FailureDetectorOptions {
  // P(lost) = 1 / (1 + exp(-z)), z = bias + weights . ChainFeatures::Vector().
  // `model` names a trained detector (conetrack train-failure; "default": the
  // shipped models/failure/default.h5) whose bias and weights replace these
  // when the run's settings are read (experiment/run_settings.h); "none"
  // keeps them. The library's defaults, set by hand: a chain is judged lost
  // when its pixels score below the background's on average (log ratio per
  // sample below 0.1), sooner when its score dropped against its median.
  std::string model = "none";
  double bias = 0.5;
  double score_weight = -5.0;
  double drop_weight = 2.0;
  double relative_weight = 0.0;
  double distal_weight = 0.0;
  double samples_weight = 0.0;
  double probe_weight = 0.0;
  double spread_weight = 0.0;
  double ess_weight = 0.0;
  // The probe of the probe_gain feature: a swarm of probe_swarm particles for
  // probe_generations generations per stage of the chain's search (0: no
  // probe, the feature 0). Its cost is small beside a frame's particles x
  // layers: 8 x 5 x 2-3 stages = 80-120 scorings a chain.
  int probe_swarm = 8;
  int probe_generations = 5;
  // P(lost) above this on lost_frames of the last window frames: lost.
  double threshold = 0.5;
  int lost_frames = 2;
  int window = 3;
  // Frames of the running median of a chain's scores.
  int median_frames = 15;
  // The weights in kChainFeatureNames order.
  Eigen::VectorXd Weights() const;
  void SetWeights(const Eigen::VectorXd& weights);
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

class FailureDetector {
 public:
  FailureDetector(const FailureDetectorOptions& options, int num_chains);
  // P(lost | features).
  double Probability(const ChainFeatures& f) const;
  // The features with `drop` and `sample_fraction` from the chain's history.
  ChainFeatures WithHistory(int chain, ChainFeatures f) const;
  // Records the frame's probability; returns whether the chain is lost now
  // (k of n); a visible frame's score joins the running median.
  bool Update(int chain, const ChainFeatures& f, double probability);
  // Forgets the chain's recent judgements (after a re-initialisation).
  void Reset(int chain);

 private:
  struct History {
    std::vector<char> lost;       // the last `window` judgements
    std::vector<double> scores;   // the last median_frames visible frames' scores
    std::vector<double> samples;  // and their sample counts
  };
  FailureDetectorOptions options_;
  std::vector<History> history_;
};

// off: no stage; detect: the detector runs and its judgements are recorded
// (the training runs of `conetrack train-failure`), no search; auto: detect
// and search.
enum class ReinitMode { kOff, kDetect, kAuto };

struct ReinitOptions {
  ReinitMode mode = ReinitMode::kOff;  // tracker::TrackerOptions::reinit
  FailureDetectorOptions detector;
  PsoOptions pso = DefaultPso();
  // Share of the particles a re-initialised chain replaces, in (0, 1).
  double inject_fraction = 0.1;
  // The search's best must beat the MAP's log ratio by this much.
  double min_gain = 2.0;
  // Half-width of the last search's box around the part-by-part result.
  double refine_radius = 0.3;
  // The chains watched and re-initialised (body/limb_chains.h names). The
  // arms by default: the legs of a walker have a left/right swap that one
  // frame's evidence does not resolve, and the torso (the global pose) is
  // left to the filter (not yet re-initialised).
  std::vector<std::string> chains = {"left_arm", "right_arm"};
  static PsoOptions DefaultPso();
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

// The detector's judgement of one chain on one frame.
struct ChainJudgement {
  bool watched = false;  // in ReinitOptions::chains (else the rest is unset)
  ChainFeatures features;
  double probability = 0.0;  // P(lost | features)
  bool lost = false;         // the k-of-n verdict
};

struct ReinitEvent {
  int64_t frame = 0;
  std::string chain;
  double probability = 0.0;     // P(lost) of the frame
  double score_before = 0.0;    // the MAP's log ratio (whole body, no flow)
  double score_after = 0.0;     // the swarm's best, likewise
  int64_t evaluations = 0;      // pose scorings of the search
  int injected = 0;             // particles replaced (0: the swarm found nothing better)
  Eigen::VectorXd best_pose;    // the MAP pose with the swarm's best chain
};

class Reinitializer final : public filter::ExtensionStage {
 public:
  // `view` and `model` must outlive the stage. database: chain seeds (full
  // poses of `model`; e.g. the example prior's snippets), may be empty.
  Reinitializer(const ReinitOptions& options, const body::BodyModel& model,
                const TrackerView& view, uint64_t seed,
                std::vector<Eigen::VectorXd> database = {});
  std::string_view Name() const override { return "reinit"; }
  void Run(filter::ParticleFilter& filter) override;
  // Full poses of the model whose chains seed the swarm (e.g. the example
  // prior's motion capture), replacing the constructor's.
  void SetDatabase(std::vector<Eigen::VectorXd> database) { database_ = std::move(database); }
  // The last Run's events (one per chain searched) and every chain's judgement.
  const std::vector<ReinitEvent>& events() const { return events_; }
  const std::vector<ChainJudgement>& judgements() const { return judgements_; }
  const std::vector<body::LimbChain>& chains() const { return chains_; }

 private:
  ChainFeatures FeaturesOf(const filter::ParticleFilter& filter, int chain, int map,
                           const Eigen::VectorXd& weights, double torso_per_sample,
                           double map_score) const;
  // One search of a chain, part by part from its root: each part's DOFs that
  // move its cone (and its parent's twist, which moves it); then all the
  // chain's DOFs near that result. Every stage scores the whole body.
  struct Stage {
    std::vector<int> dofs;
  };
  std::vector<Stage> StagesOf(const body::LimbChain& chain) const;
  PsoResult SearchStage(const filter::ParticleFilter& filter, int chain, const PsoOptions& pso,
                        const std::vector<int>& dofs, const Bounds& bounds, int stage,
                        const std::vector<Eigen::VectorXd>& seed_poses,
                        Eigen::VectorXd* pose) const;
  // map_score: the MAP's whole-body log ratio without flow (Run's).
  ReinitEvent Search(const filter::ParticleFilter& filter, int chain, int map, double map_score,
                     std::vector<Eigen::VectorXd>* poses) const;
  std::vector<Eigen::VectorXd> Seeds(int chain, const Eigen::VectorXd& map_pose) const;
  // The DOFs' joint limits; and those within refine_radius of `around`.
  Bounds FullBox(const std::vector<int>& dofs) const;
  Bounds RefineBox(const std::vector<int>& dofs, const Eigen::VectorXd& around) const;
  // The probe_gain feature of chain c (and its evaluations).
  void Probe(const filter::ParticleFilter& filter, int chain, int map, double map_score,
             ChainFeatures* f) const;
  PsoOptions probe_pso_;

  ReinitOptions options_;
  const body::BodyModel& model_;
  const TrackerView& view_;
  uint64_t seed_;
  std::vector<Eigen::VectorXd> database_;
  std::vector<body::LimbChain> chains_;
  std::vector<std::vector<Stage>> stages_;  // per chain
  std::vector<uint64_t> distal_parts_;      // per chain: its parts but the first
  FailureDetector detector_;
  std::vector<Eigen::VectorXd> last_good_;  // per chain: the MAP pose when last judged good
  std::vector<ReinitEvent> events_;
  std::vector<ChainJudgement> judgements_;
};

}  // namespace conetrack::reinit
