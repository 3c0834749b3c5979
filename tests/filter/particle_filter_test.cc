#include "conetrack/filter/particle_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "conetrack/filter/weights.h"

namespace conetrack::filter {
namespace {

// A two-DOF random walk whose "payload" is the pose itself: DOF k moves part
// k, so a partition can score one part alone.
class Walk final : public Dynamics {
 public:
  int LatentDim() const override { return 2; }
  int PoseDim() const override { return 2; }
  void ToPose(const Eigen::Ref<const Eigen::VectorXd>& latent,
              Eigen::Ref<Eigen::VectorXd> pose) const override {
    pose = latent;
  }
  void Propagate(Eigen::Ref<Eigen::VectorXd> latent, Rng& rng) const override {
    for (int k = 0; k < 2; ++k) latent[k] += rng.Normal();
  }
  void Diffuse(Eigen::Ref<Eigen::VectorXd> latent, const Eigen::VectorXd& scales,
               Rng& rng) const override {
    for (int k = 0; k < 2; ++k) latent[k] += scales[k] * rng.Normal();
  }
};

class PosePool final : public PayloadPool {
 public:
  explicit PosePool(int n) : current_(n, Eigen::Vector2d::Constant(NAN)), previous_(current_) {}
  void Project(const Eigen::Ref<const Eigen::VectorXd>& pose, int slot, int) override {
    current_[slot] = pose;
  }
  void Reproject(const Eigen::Ref<const Eigen::VectorXd>& before,
                 const Eigen::Ref<const Eigen::VectorXd>& after, int slot, int) override {
    // The filter's promise: the slot holds the payload of `before`.
    if (current_[slot] != Eigen::Vector2d(before)) stale_ = true;
    current_[slot] = after;
  }
  void Copy(int from, int to) override { current_[to] = current_[from]; }
  void KeepAsPrevious() override { current_.swap(previous_); }
  const Eigen::Vector2d& at(int slot) const { return current_[slot]; }
  const Eigen::Vector2d& previous(int slot) const { return previous_[slot]; }
  bool stale() const { return stale_; }

 private:
  std::vector<Eigen::Vector2d> current_, previous_;
  bool stale_ = false;
};

// Gaussian around (3, -2) for the parts asked for, plus a smoothness term to
// the ancestor's payload, so that a wrong ancestry changes the scores.
Weigher GaussianWeigher(const PosePool& pool) {
  return [&pool](int slot, int previous_slot, uint64_t parts) {
    const Eigen::Vector2d target(3.0, -2.0);
    double ll = 0.0;
    for (int k = 0; k < 2; ++k)
      if ((parts >> k) & 1) ll -= 0.5 * std::pow(pool.at(slot)[k] - target[k], 2);
    if (previous_slot >= 0)
      ll -= 0.1 * (pool.at(slot) - pool.previous(previous_slot)).squaredNorm();
    return ParticleScore{ll, 1 + previous_slot};
  };
}

std::vector<Partition> TwoPartitions() {
  return {{Eigen::Vector2d(1, 0), 1}, {Eigen::Vector2d(0, 1), 2}};
}

ParticleFilterOptions TestOptions() {
  ParticleFilterOptions options;
  options.num_particles = 40;
  options.seed = 5;
  options.partition_passes = 2;
  options.resampling.ess_threshold = 0.0;  // keep the final weights and order
  return options;
}

// An extension stage that runs `check` (which may inject) on chosen frames.
class CallbackStage final : public ExtensionStage {
 public:
  explicit CallbackStage(std::function<void(ParticleFilter&)> run) : run_(std::move(run)) {}
  std::string_view Name() const override { return "test"; }
  void Run(ParticleFilter& filter) override { run_(filter); }

 private:
  std::function<void(ParticleFilter&)> run_;
};

// Two particles that share a slot after the layers' resampling: the copy on
// write must give the injected one its own slot and leave the other's.
int ParticleSharingASlot(const ParticleFilter& f) {
  for (int i = 0; i < f.size(); ++i)
    for (int j = 0; j < f.size(); ++j)
      if (i != j && f.slot(i) == f.slot(j)) return i;
  return -1;
}

TEST(ParticleFilter, InjectedParticlesGetTheirOwnSlotAncestorScoreAndNormalisedWeight) {
  const Walk walk;
  PosePool pool(40);
  ParticleFilter f(TestOptions(), walk, pool, TwoPartitions(), /*keep_previous=*/true);
  const Weigher weigh = GaussianWeigher(pool);
  int checked = 0;
  Eigen::Vector2d injected_pose(5.0, 5.0);
  int injected_index = -1;
  f.AddStage(std::make_unique<CallbackStage>([&](ParticleFilter& filter) {
    if (filter.frame() != 2) return;
    const int i = ParticleSharingASlot(filter);
    ASSERT_GE(i, 0) << "the layers' resampling leaves no copies";
    int own = 0;  // a particle on another slot, replaced keeping its own ancestor
    while (own == i || filter.slot(own) == filter.slot(i)) ++own;
    const int ancestor = (i + 7) % filter.size();
    const int old_slot = filter.slot(i);
    std::vector<int> sharers;
    for (int j = 0; j < filter.size(); ++j)
      if (j != i && filter.slot(j) == old_slot) sharers.push_back(j);
    ASSERT_FALSE(sharers.empty());
    const Eigen::Vector2d shared_payload = pool.at(old_slot);
    const int ancestor_previous = filter.previous_slot(ancestor);
    const int own_previous = filter.previous_slot(own);
    const double own_log_weight = filter.particles().log_weights[own];
    filter.Inject({{i, injected_pose, ancestor}, {own, Eigen::Vector2d(-1.0, 0.5), -1}});
    injected_index = i;
    // Poses, payloads and slots.
    EXPECT_EQ(Eigen::Vector2d(filter.particles().poses.col(i)), injected_pose);
    EXPECT_EQ(pool.at(filter.slot(i)), injected_pose);
    EXPECT_EQ(pool.at(filter.slot(own)), Eigen::Vector2d(-1.0, 0.5));
    for (int j = 0; j < filter.size(); ++j) {
      if (j == i || j == own) continue;
      EXPECT_NE(filter.slot(j), filter.slot(i)) << j;
      EXPECT_NE(filter.slot(j), filter.slot(own)) << j;
    }
    for (const int j : sharers) {
      EXPECT_EQ(filter.slot(j), old_slot) << "the copies keep the shared slot";
      EXPECT_EQ(pool.at(filter.slot(j)), shared_payload);
    }
    // Ancestors: the named particle's, or the replaced particle's own.
    EXPECT_EQ(filter.previous_slot(i), ancestor_previous);
    EXPECT_EQ(filter.previous_slot(own), own_previous);
    // Scores with the full weigher; prior weights kept.
    EXPECT_EQ(filter.log_likelihoods()[i],
              weigh(filter.slot(i), ancestor_previous, ~uint64_t{0}).log_likelihood);
    EXPECT_EQ(filter.log_likelihoods()[own],
              weigh(filter.slot(own), own_previous, ~uint64_t{0}).log_likelihood);
    EXPECT_EQ(filter.particles().log_weights[own], own_log_weight);
    ++checked;
  }));
  f.Initialize(Eigen::Vector2d::Zero());
  int evaluations_before = 0;
  for (int t = 0; t < 4; ++t) {
    f.Predict();
    if (t == 3) {
      // The injected particle (not resampled away: no final resampling) is
      // the ancestor its successor is weighed against.
      EXPECT_EQ(pool.previous(f.previous_slot(injected_index)), injected_pose);
    }
    const StepRecord r = f.Update(weigh, {});
    if (t == 1) evaluations_before = r.evaluations;
    if (t == 2) {
      EXPECT_EQ(r.injected, 2);
      EXPECT_EQ(r.evaluations, evaluations_before + 2);
      EXPECT_NEAR(std::exp(LogSumExp(f.particles().log_weights)), 1.0, 1e-12);
      // Weights are prior (uniform after the last layer) times likelihood.
      const Eigen::VectorXd& ll = f.log_likelihoods();
      EXPECT_NEAR(f.particles().log_weights[injected_index] - f.particles().log_weights[0],
                  ll[injected_index] - ll[0], 1e-9);
    }
  }
  EXPECT_EQ(checked, 1);
  EXPECT_FALSE(pool.stale());
}

TEST(ParticleFilter, StagesRunInTheirOrderAndInjectIsRefusedOutsideThem) {
  const Walk walk;
  PosePool pool(10);
  ParticleFilterOptions options = TestOptions();
  options.num_particles = 10;
  ParticleFilter f(options, walk, pool, TwoPartitions(), false);
  f.Initialize(Eigen::Vector2d::Zero());
  EXPECT_THROW(f.Inject({{0, Eigen::Vector2d::Zero(), -1}}), InternalError);
  EXPECT_THROW(f.Update(GaussianWeigher(pool), {}), InternalError);  // no Predict
  f.AddStage(std::make_unique<CallbackStage>([](ParticleFilter& filter) {
    EXPECT_THROW(
        filter.Inject({{1, Eigen::Vector2d::Zero(), -1}, {1, Eigen::Vector2d::Zero(), -1}}),
        InternalError);
    EXPECT_THROW(filter.Inject({{10, Eigen::Vector2d::Zero(), -1}}), InternalError);
    EXPECT_THROW(filter.Inject({{0, Eigen::Vector3d::Zero(), -1}}), InternalError);
  }));
  f.Predict();
  const StepRecord r = f.Update(GaussianWeigher(pool), {});
  std::vector<std::string> names;
  for (const auto& [name, ms] : r.stage_ms) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"weight", "test", "estimate", "resample"}));
  EXPECT_EQ(r.injected, 0);
}

// Without a weigher (the prior alone) every score is 0 and no layer runs.
TEST(ParticleFilter, NoWeigherMeansUniformWeightsAndNoLayers) {
  const Walk walk;
  PosePool pool(30);
  ParticleFilterOptions options = TestOptions();
  options.num_particles = 30;
  ParticleFilter f(options, walk, pool, TwoPartitions(), false);
  f.Initialize(Eigen::Vector2d::Zero());
  for (int t = 0; t < 3; ++t) {
    f.Predict();
    const StepRecord r = f.Update({}, {});
    EXPECT_EQ(r.evaluations, 0);
    EXPECT_TRUE(r.annealing_betas.empty());
    EXPECT_NEAR(r.ess, 30.0, 1e-9);
  }
  EXPECT_GT(f.particles().poses.cwiseAbs().maxCoeff(), 0.0);  // propagated
}

// Copies are scored once per layer: the computed evaluations fall below the
// evaluations once the layers' resampling makes copies, and the scores of
// copies are exactly their original's.
TEST(ParticleFilter, CopiesAreScoredOnceAndGetTheirOriginalsScore) {
  const Walk walk;
  PosePool pool(40);
  ParticleFilter f(TestOptions(), walk, pool, TwoPartitions(), false);
  f.Initialize(Eigen::Vector2d::Zero());
  const Weigher weigh = GaussianWeigher(pool);
  for (int t = 0; t < 3; ++t) {
    f.Predict();
    const StepRecord r = f.Update(weigh, {});
    if (t > 0) {
      EXPECT_EQ(r.evaluations, 40 * f.LayersPerFrame());
      EXPECT_LT(r.computed_evaluations, r.evaluations);
      EXPECT_EQ(r.annealing_betas.size(), 4u);
    }
    for (int i = 0; i < f.size(); ++i)
      EXPECT_EQ(f.log_likelihoods()[i], weigh(f.slot(i), -1, ~uint64_t{0}).log_likelihood);
  }
  EXPECT_FALSE(pool.stale());
}

TEST(ParticleFilter, OptionsAreChecked) {
  ParticleFilterOptions o;
  o.num_particles = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = {};
  o.annealing_decay = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = {};
  o.final_survival = 1;
  EXPECT_THROW(o.Check(), InputError);
  o = {};
  o.Check();
}

}  // namespace
}  // namespace conetrack::filter
