// Cost of the tracker's per-particle work and per-frame work on the synthetic
// 640 x 480 walking scene (testing/walking_scene.h), default TrackerOptions
// (edge cue): one EdgeCue::Score, forward kinematics + projection +
// likelihood, the frame features on the tracker's ROI and the whole image,
// and one Tracker::Step. `conetrack bench` reports the same figures on all
// threads; these run the per-particle ones on the calling thread.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/camera/cone_projection.h"
#include "conetrack/image/gaussian_derivatives.h"
#include "conetrack/likelihood/edge_cue.h"
#include "conetrack/likelihood/likelihood.h"
#include "conetrack/tracker/tracker.h"
#include "testing/walking_scene.h"

namespace conetrack::tracker {
namespace {

constexpr int kFrames = 8;

const testing::WalkingScene& Scene() {
  static const testing::WalkingScene* scene =
      new testing::WalkingScene(testing::MakeWalkingScene(kFrames));
  return *scene;
}

// The ROI the tracker computes frame 1's features in (1000 particles).
cv::Rect TrackerRoi() {
  static const cv::Rect roi = [] {
    const testing::WalkingScene& scene = Scene();
    Tracker tracker(scene.model, scene.camera, TrackerOptions{});
    tracker.Initialize(scene.poses[0]);
    tracker.Step(scene.frames[0]);
    return tracker.Step(scene.frames[1]).roi;
  }();
  return roi;
}

image::FeatureOptions DefaultFeatureOptions(const cv::Rect& roi) {
  const TrackerOptions options;
  image::FeatureOptions features;
  features.sigmas = options.feature_sigmas;
  features.second_order = likelihood::Likelihood(options.likelihood).NeedsSecondOrder();
  features.roi = roi;
  return features;
}

const image::FrameFeatures& Frame1Features() {
  static const image::FrameFeatures* features = new image::FrameFeatures(
      image::ComputeFrameFeatures(ToGrey(Scene().frames[1]), DefaultFeatureOptions(TrackerRoi())));
  return *features;
}

void BM_EdgeCueScore(benchmark::State& state) {
  const testing::WalkingScene& scene = Scene();
  const likelihood::EdgeCue cue(TrackerOptions{}.likelihood.edge);
  const camera::ProjectedBody body =
      camera::ProjectBody(scene.camera, *scene.model, body::ForwardKinematics(scene.poses[1]));
  const image::FrameFeatures& features = Frame1Features();
  const likelihood::CueContext context{scene.camera, body, nullptr, features};
  int samples = 0;
  for (auto _ : state) {
    const likelihood::CueScore score = cue.Score(context);
    benchmark::DoNotOptimize(score.log_ratio);
    samples = score.num_samples;
  }
  state.counters["samples"] = samples;
  state.counters["samples_per_s"] =
      benchmark::Counter(double(samples) * state.iterations(), benchmark::Counter::kIsRate);
  // Wall time per sample (printed with its unit, e.g. "28ns").
  state.counters["time_per_sample"] =
      benchmark::Counter(double(samples) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EdgeCueScore);

// What one particle costs in the tracker: FK + ProjectBody + Likelihood::Evaluate.
void BM_ProjectAndScore(benchmark::State& state) {
  const testing::WalkingScene& scene = Scene();
  const likelihood::Likelihood likelihood(TrackerOptions{}.likelihood);
  const image::FrameFeatures& features = Frame1Features();
  const Eigen::VectorXd q = scene.poses[1].values();
  std::vector<Eigen::Isometry3d> world_from_part;
  camera::ProjectedBody body;
  int samples = 0;
  for (auto _ : state) {
    body::ForwardKinematics(*scene.model, q, &world_from_part);
    camera::ProjectBody(scene.camera, *scene.model, world_from_part, &body);
    const likelihood::CueScore score =
        likelihood.Evaluate(likelihood::CueContext{scene.camera, body, nullptr, features});
    benchmark::DoNotOptimize(score.log_ratio);
    samples = score.num_samples;
  }
  state.counters["samples"] = samples;
  state.counters["evals_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ProjectAndScore);

// range(0): 0 = the tracker's ROI, 1 = the whole image.
void BM_FrameFeatures(benchmark::State& state) {
  const cv::Mat grey = ToGrey(Scene().frames[1]);
  const image::FeatureOptions options =
      DefaultFeatureOptions(state.range(0) == 0 ? TrackerRoi() : cv::Rect());
  for (auto _ : state) {
    const image::FrameFeatures features = image::ComputeFrameFeatures(grey, options);
    benchmark::DoNotOptimize(features.gradients.data);
  }
  const cv::Rect roi = state.range(0) == 0 ? TrackerRoi() : cv::Rect(0, 0, grey.cols, grey.rows);
  state.counters["roi_px"] = double(roi.area());
}
BENCHMARK(BM_FrameFeatures)->Arg(0)->Arg(1)->ArgName("whole")->Unit(benchmark::kMillisecond);

// One Tracker::Step (all OpenMP threads) on frames 1..; range(0) particles.
void BM_TrackerStep(benchmark::State& state) {
  const testing::WalkingScene& scene = Scene();
  TrackerOptions options;
  options.num_particles = static_cast<int>(state.range(0));
  std::unique_ptr<Tracker> tracker;
  int frame = 0;
  double evaluations = 0, features_ms = 0, particles_ms = 0;
  int64_t steps = 0;
  for (auto _ : state) {
    if (frame == 0) {
      state.PauseTiming();
      tracker = std::make_unique<Tracker>(scene.model, scene.camera, options);
      tracker->Initialize(scene.poses[0]);
      tracker->Step(scene.frames[0]);  // one layer: not representative
      frame = 1;
      state.ResumeTiming();
    }
    const StepResult r = tracker->Step(scene.frames[frame]);
    evaluations += r.evaluations;
    features_ms += r.features_ms;
    particles_ms += r.particles_ms;
    ++steps;
    frame = (frame + 1) % kFrames;
  }
  state.counters["evals_per_frame"] = evaluations / double(steps);
  state.counters["features_ms"] = features_ms / double(steps);
  state.counters["particles_ms"] = particles_ms / double(steps);
}
BENCHMARK(BM_TrackerStep)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace conetrack::tracker
