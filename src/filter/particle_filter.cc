#include "conetrack/filter/particle_filter.h"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "conetrack/core/error.h"
#include "conetrack/core/timing.h"
#include "conetrack/filter/weights.h"

namespace conetrack::filter {
namespace {

// Particles per chunk of the particle loops' dynamic schedule: particles
// differ in cost (occlusion tests) and the machines' cores are shared, so a
// thread that finishes early takes more work instead of waiting at the
// barrier; each particle's result does not depend on the thread that computes
// it (header comment).
constexpr int kChunk = 16;

// Times one named stage into record->stage_ms.
class StageTimer {
 public:
  StageTimer(std::string name, StepRecord* record) : name_(std::move(name)), record_(record) {}
  ~StageTimer() { record_->stage_ms.emplace_back(std::move(name_), 1e3 * timer_.Seconds()); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  std::string name_;
  StepRecord* record_;
  Timer timer_;
};

}  // namespace

void ParticleFilterOptions::VisitFields(OptionVisitor& v) {
  v.Integer("particles", &num_particles, Range::Closed(1, 1000000), "Number of particles N");
  v.Seed("seed", &seed, "Seed of every random stream");
  v.Integer("partition_passes", &partition_passes, Range::Closed(0, 10),
            "Passes over the body's partitions per frame (annealing layers); 0 = plain SIR",
            "partition passes");
  v.Section("annealing", "The partitioned annealing layers", [this](OptionVisitor& a) {
    a.Number("survival", &annealing_survival, Range::Open(0, 1),
             "Target ESS / N of each layer (the layer's beta keeps it)", "annealing survival");
    a.Number("diffusion", &annealing_diffusion, Range::Above(0),
             "Diffusion of the second pass, times the prior's one-frame spread",
             "annealing diffusion");
    a.Number("decay", &annealing_decay, Range::OpenClosed(0, 1),
             "Factor of the diffusion per further pass", "annealing decay");
    a.Number("final_survival", &final_survival, Range::ClosedOpen(0, 1),
             "Target ESS / N of the final weighting; 0 = the plain weight (beta 1)",
             "final survival");
  });
  v.Section("resampling", "When and how to resample after the final weighting",
            FieldsOf(resampling));
}

void ParticleFilterOptions::Check() const { CheckFieldsOf(*this); }

double StepRecord::StageMs(std::string_view name) const {
  double ms = 0.0;
  for (const auto& [stage, t] : stage_ms)
    if (stage == name) ms += t;
  return ms;
}

ParticleFilter::ParticleFilter(const ParticleFilterOptions& options, const Dynamics& dynamics,
                               PayloadPool& pool, std::vector<Partition> partitions,
                               bool keep_previous)
    : options_((options.Check(), options)),
      dynamics_(dynamics),
      pool_(pool),
      partitions_(std::move(partitions)),
      max_threads_(std::max(1, omp_get_max_threads())),
      keep_previous_(keep_previous) {
  const int n = options_.num_particles;
  particles_.Resize(dynamics_.LatentDim(), dynamics_.PoseDim(), n);
  log_likelihoods_ = Eigen::VectorXd::Zero(n);
  log_factors_ = Eigen::VectorXd::Zero(n);
  num_samples_ = Eigen::VectorXi::Zero(n);
  slot_.resize(n);
  std::iota(slot_.begin(), slot_.end(), 0);
  slot_scratch_.resize(n);
  slot_used_.resize(n);
  pose_before_.assign(max_threads_, Eigen::VectorXd::Zero(dynamics_.PoseDim()));
  same_as_.resize(n);
  std::iota(same_as_.begin(), same_as_.end(), 0);
  same_as_scratch_.resize(n);
  if (keep_previous_) {
    previous_slot_.resize(n);
    previous_index_.resize(n);
    previous_index_scratch_.resize(n);
    selected_.resize(n);
  }
}

void ParticleFilter::Initialize(const Eigen::VectorXd& latent) {
  CONETRACK_CHECK(latent.size() == particles_.latent_dim(), "latent state of size {}, expected {}",
                  latent.size(), particles_.latent_dim());
  Eigen::VectorXd pose(particles_.num_dofs());
  dynamics_.ToPose(latent, pose);
  for (int i = 0; i < size(); ++i) {
    particles_.latent.col(i) = latent;
    particles_.poses.col(i) = pose;
  }
  particles_.SetUniformWeights();
  has_previous_ = false;
  frame_ = 0;
  initialized_ = true;
  predicted_ = false;
}

void ParticleFilter::AddStage(std::unique_ptr<ExtensionStage> stage) {
  CONETRACK_CHECK(stage != nullptr, "AddStage: no stage");
  stages_.push_back(std::move(stage));
}

int ParticleFilter::slot(int i) const {
  CONETRACK_CHECK(i >= 0 && i < size(), "particle {} of {}", i, size());
  return slot_[i];
}

int ParticleFilter::previous_slot(int i) const {
  CONETRACK_CHECK(i >= 0 && i < size(), "particle {} of {}", i, size());
  return PreviousSlotOf(i);
}

int ParticleFilter::PreviousSlotOf(int i) const {
  return has_previous_ ? previous_slot_[previous_index_[i]] : -1;
}

void ParticleFilter::Predict() {
  CONETRACK_CHECK(initialized_, "ParticleFilter::Predict before Initialize");
  CONETRACK_CHECK(!predicted_, "ParticleFilter::Predict twice without Update");
  // The payloads of frame t - 1 (in the order of its last weighting) become
  // the previous ones, particle i's ancestor's at selected_[i] (the final
  // resampling of t - 1); the pool's current storage is t - 2's, which the
  // projection below overwrites.
  has_previous_ = keep_previous_ && frame_ > 0;
  if (has_previous_) {
    pool_.KeepAsPrevious();
    previous_slot_.swap(slot_);
    previous_index_.swap(selected_);
  }
  // Every particle draws its own noise (or, on the first frame, nothing is
  // known about which are copies): all are weighed, each projected afresh
  // into a slot of its own.
  std::iota(same_as_.begin(), same_as_.end(), 0);
  std::iota(slot_.begin(), slot_.end(), 0);
  if (frame_ > 0) Propagate();
  ProjectAll();
  predicted_ = true;
}

void ParticleFilter::Propagate() {
  const int n = size();
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(max_threads_)
  for (int i = 0; i < n; ++i) {
    Rng rng(options_.seed, {static_cast<uint64_t>(frame_), static_cast<uint64_t>(i), 0});
    dynamics_.Propagate(particles_.latent.col(i), rng);
    dynamics_.ToPose(particles_.latent.col(i), particles_.poses.col(i));
  }
}

void ParticleFilter::ProjectAll() {
  const int n = size();
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(max_threads_)
  for (int i = 0; i < n; ++i)
    pool_.Project(particles_.poses.col(i), slot_[i], omp_get_thread_num());
}

int ParticleFilter::Weigh(const Weigher& weigh, uint64_t parts) {
  const int n = size();
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(max_threads_)
  for (int i = 0; i < n; ++i) {
    if (same_as_[i] != i) continue;
    const ParticleScore score = weigh(slot_[i], PreviousSlotOf(i), parts);
    log_likelihoods_[i] = score.log_likelihood;
    log_factors_[i] = score.log_factor;
    num_samples_[i] = score.num_samples;
  }
  // A copy of particle same_as_[i] < i has its payload, so its score.
  int computed = 0;
  for (int i = 0; i < n; ++i) {
    const int j = same_as_[i];
    computed += j == i;
    log_likelihoods_[i] = log_likelihoods_[j];
    log_factors_[i] = log_factors_[j];
    num_samples_[i] = num_samples_[j];
  }
  has_factors_ = (log_factors_.array() != 0.0).any();
  return computed;
}

Eigen::VectorXd ParticleFilter::FactoredLogWeights() const {
  if (!has_factors_) return particles_.log_weights;
  return particles_.log_weights + log_factors_;
}

void ParticleFilter::UnshareSlots() {
  const int n = size();
  std::fill(slot_used_.begin(), slot_used_.end(), 0);
  copy_from_.clear();
  sharing_.clear();
  for (int i = 0; i < n; ++i) {
    if (slot_used_[slot_[i]]) {
      copy_from_.push_back(slot_[i]);
      sharing_.push_back(i);
    } else {
      slot_used_[slot_[i]] = 1;
    }
  }
  int free_slot = 0;
  for (const int i : sharing_) {
    while (slot_used_[free_slot]) ++free_slot;
    slot_used_[free_slot] = 1;
    slot_[i] = free_slot;
  }
  const int num_copies = static_cast<int>(sharing_.size());
#pragma omp parallel for schedule(static) num_threads(max_threads_)
  for (int k = 0; k < num_copies; ++k) pool_.Copy(copy_from_[k], slot_[sharing_[k]]);
}

void ParticleFilter::DiffuseAndReproject(const Partition& partition, double scale, int layer) {
  const int n = size();
  std::iota(same_as_.begin(), same_as_.end(), 0);  // each draws its own noise
  UnshareSlots();  // each particle's payload is reprojected in its own slot
  const Eigen::VectorXd dof_scales = scale * partition.dofs;
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(max_threads_)
  for (int i = 0; i < n; ++i) {
    // The particle's payload is that of its pose before the diffusion
    // (projected, then resampled with it): Reproject may redo only what moved.
    const int thread = omp_get_thread_num();
    Eigen::VectorXd& before = pose_before_[thread];
    before = particles_.poses.col(i);
    Rng rng(options_.seed, {static_cast<uint64_t>(frame_), static_cast<uint64_t>(i),
                            static_cast<uint64_t>(layer)});
    dynamics_.Diffuse(particles_.latent.col(i), dof_scales, rng);
    dynamics_.ToPose(particles_.latent.col(i), particles_.poses.col(i));
    pool_.Reproject(before, particles_.poses.col(i), slot_[i], thread);
  }
}

double ParticleFilter::ResampleLayer(int layer) {
  const int n = size();
  const Eigen::VectorXd prior = FactoredLogWeights();
  const double beta = AnnealingBeta(prior, log_likelihoods_, options_.annealing_survival * n);
  const Eigen::VectorXd log_weights =
      NormalizeLogWeights(prior + beta * log_likelihoods_).log_normalized;
  Rng rng(options_.seed,
          {static_cast<uint64_t>(frame_), kResamplingStream, static_cast<uint64_t>(layer)});
  const std::vector<int> indices = Resample(options_.resampling.scheme, log_weights, n, rng);
  particles_.Select(indices);
  // The payloads follow the selection: slots, not payloads.
  for (int i = 0; i < n; ++i) slot_scratch_[i] = slot_[indices[i]];
  slot_.swap(slot_scratch_);
  // Particles selected from the same particle (or from copies of one) are
  // copies of each other until the next diffusion: same_as_[i] is the first.
  first_copy_.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    const int origin = same_as_[indices[i]];
    if (first_copy_[origin] < 0) first_copy_[origin] = i;
    same_as_scratch_[i] = first_copy_[origin];
  }
  same_as_.swap(same_as_scratch_);
  // The ancestors at t - 1 follow the selection too.
  if (has_previous_) {
    for (int i = 0; i < n; ++i) previous_index_scratch_[i] = previous_index_[indices[i]];
    previous_index_.swap(previous_index_scratch_);
  }
  return beta;
}

void ParticleFilter::PartitionedLayers(const Weigher& weigh, StepRecord* record) {
  int layer = 0;
  for (int pass = 0; pass < options_.partition_passes; ++pass) {
    for (const Partition& partition : partitions_) {
      ++layer;
      if (pass > 0) {
        DiffuseAndReproject(
            partition, options_.annealing_diffusion * std::pow(options_.annealing_decay, pass - 1),
            layer);
      }
      record->computed_evaluations += Weigh(weigh, partition.parts);
      record->evaluations += size();
      record->annealing_betas.push_back(ResampleLayer(layer));
    }
  }
}

void ParticleFilter::Weight(const Weigher& weigh, StepRecord* record) {
  if (!weigh) {
    log_likelihoods_.setZero();
    log_factors_.setZero();
    has_factors_ = false;
    num_samples_.setZero();
    return;
  }
  if (frame_ > 0) PartitionedLayers(weigh, record);
  record->computed_evaluations += Weigh(weigh, ~uint64_t{0});
  record->evaluations += size();
}

StepRecord ParticleFilter::Update(const Weigher& weigh, const Estimator& estimate) {
  CONETRACK_CHECK(predicted_, "ParticleFilter::Update without Predict");
  predicted_ = false;
  StepRecord record;
  record.frame = frame_;
  {
    StageTimer t("weight", &record);
    Weight(weigh, &record);
  }
  weigh_ = &weigh;
  record_ = &record;
  for (const auto& stage : stages_) {
    StageTimer t(std::string(stage->Name()), &record);
    stage->Run(*this);
  }
  weigh_ = nullptr;
  record_ = nullptr;
  record.mean_samples = num_samples_.cast<double>().mean();
  {
    StageTimer t("estimate", &record);
    EstimateStage(estimate, &record);
  }
  {
    StageTimer t("resample", &record);
    ResampleStage(&record);
  }
  ++frame_;
  return record;
}

void ParticleFilter::EstimateStage(const Estimator& estimate, StepRecord* record) {
  const Eigen::VectorXd prior = FactoredLogWeights();
  record->final_beta = options_.final_survival > 0 ? AnnealingBeta(prior, log_likelihoods_,
                                                                   options_.final_survival * size())
                                                   : 1.0;
  const NormalizedWeights normalized =
      NormalizeLogWeights(prior + record->final_beta * log_likelihoods_);
  particles_.log_weights = normalized.log_normalized;
  record->log_evidence = normalized.log_evidence;
  record->degenerate = normalized.degenerate;
  record->ess = EffectiveSampleSize(particles_.log_weights);
  if (estimate) estimate(particles_);
}

void ParticleFilter::ResampleStage(StepRecord* record) {
  if (ShouldResample(options_.resampling, record->ess, size())) {
    Rng rng(options_.seed, {static_cast<uint64_t>(frame_), kResamplingStream});
    std::vector<int> indices =
        Resample(options_.resampling.scheme, particles_.log_weights, size(), rng);
    particles_.Select(indices);
    if (keep_previous_) selected_.swap(indices);
    record->resampled = true;
  } else if (keep_previous_) {
    std::iota(selected_.begin(), selected_.end(), 0);
  }
}

int ParticleFilter::FreeSlotFor(int i, std::vector<int>* references) {
  std::vector<int>& refs = *references;
  if (refs[slot_[i]] == 1) return slot_[i];
  const int free_slot = static_cast<int>(std::find(refs.begin(), refs.end(), 0) - refs.begin());
  CONETRACK_CHECK(free_slot < size(), "no free slot for particle {}", i);
  --refs[slot_[i]];
  refs[free_slot] = 1;
  return free_slot;
}

void ParticleFilter::Inject(const std::vector<Injection>& injections) {
  CONETRACK_CHECK(weigh_ != nullptr && record_ != nullptr,
                  "ParticleFilter::Inject outside an extension stage");
  const int n = size();
  std::vector<char> replaced(n, 0);
  std::vector<int> ancestors(injections.size(), -1);
  for (size_t k = 0; k < injections.size(); ++k) {
    const Injection& in = injections[k];
    CONETRACK_CHECK(in.index >= 0 && in.index < n, "Inject: particle {} of {}", in.index, n);
    CONETRACK_CHECK(!replaced[in.index], "Inject: particle {} twice", in.index);
    CONETRACK_CHECK(in.ancestor >= -1 && in.ancestor < n, "Inject: ancestor {} of {}", in.ancestor,
                    n);
    CONETRACK_CHECK(in.latent.size() == particles_.latent_dim(),
                    "Inject: latent state of size {}, expected {}", in.latent.size(),
                    particles_.latent_dim());
    replaced[in.index] = 1;
    // Read before any particle changes: an ancestor may itself be replaced.
    if (has_previous_) ancestors[k] = previous_index_[in.ancestor < 0 ? in.index : in.ancestor];
  }
  // A replaced particle's copies keep its payload and score: the first of
  // them stands for the others from now on.
  for (int i = 0; i < n; ++i) {
    const int j = same_as_[i];
    if (!replaced[i] && j != i && replaced[j]) {
      same_as_[i] = i;
      for (int l = i + 1; l < n; ++l)
        if (same_as_[l] == j && !replaced[l]) same_as_[l] = i;
    }
  }
  std::vector<int> references(n, 0);
  for (int i = 0; i < n; ++i) ++references[slot_[i]];
  for (size_t k = 0; k < injections.size(); ++k) {
    const int i = injections[k].index;
    particles_.latent.col(i) = injections[k].latent;
    dynamics_.ToPose(particles_.latent.col(i), particles_.poses.col(i));
    slot_[i] = FreeSlotFor(i, &references);
    same_as_[i] = i;
    if (has_previous_) previous_index_[i] = ancestors[k];
  }
  const int count = static_cast<int>(injections.size());
  const Weigher& weigh = *weigh_;
#pragma omp parallel for schedule(dynamic, 1) num_threads(max_threads_)
  for (int k = 0; k < count; ++k) {
    const int i = injections[k].index;
    pool_.Project(particles_.poses.col(i), slot_[i], omp_get_thread_num());
    const ParticleScore score =
        weigh ? weigh(slot_[i], PreviousSlotOf(i), ~uint64_t{0}) : ParticleScore{};
    log_likelihoods_[i] = score.log_likelihood;
    log_factors_[i] = score.log_factor;
    num_samples_[i] = score.num_samples;
  }
  has_factors_ = (log_factors_.array() != 0.0).any();
  record_->injected += count;
  if (weigh) {
    record_->evaluations += count;
    record_->computed_evaluations += count;
  }
}

}  // namespace conetrack::filter
