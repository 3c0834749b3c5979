// Render time of synth::Render on one core (OpenMP limited to one thread),
// 640 x 480, for a walking frame seen by the sequence camera (the body about
// 300 px tall) and by a camera framing one pose (about 460 px tall).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/synth/renderer.h"
#include "conetrack/synth/scene.h"
#include "conetrack/synth/walking.h"
#include "testing/body_fixtures.h"

namespace conetrack::synth {
namespace {

// range(0): supersampling; range(1): 0 = the whole walk in view, 1 = one pose framed.
void BM_Render640x480OneThread(benchmark::State& state) {
  const auto model = testing::TestBody();
  const WalkingGait gait(model, WalkingOptions{});
  const std::vector<body::BodyPose> walk = gait.Sequence(30.0, 60);
  const std::vector<body::BodyPose> framed = {walk[20]};
  const camera::Camera camera = CameraForSequence(state.range(1) == 0 ? walk : framed, SequenceCameraOptions{});
  const std::vector<Eigen::Isometry3d> frames = body::ForwardKinematics(walk[20]);
  const Appearance appearance = Appearance::Default(*model);
  RenderOptions options;
  options.supersampling = static_cast<int>(state.range(0));
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  for (auto _ : state) {
    Rendering r = Render(camera, *model, frames, cv::Mat(), appearance, options, 1);
    benchmark::DoNotOptimize(r.image.data);
  }
  omp_set_num_threads(threads);
}
BENCHMARK(BM_Render640x480OneThread)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"ss", "framed"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace conetrack::synth
