// Forward kinematics of the 25-DOF body: the innermost step of every
// particle's likelihood evaluation.
#include <benchmark/benchmark.h>

#include "conetrack/body/kinematics.h"
#include "testing/body_fixtures.h"

namespace conetrack {
namespace {

void BM_ForwardKinematics(benchmark::State& state) {
  const auto model = testing::TestBody();
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(model->NumDofs(), -0.5, 0.5);
  std::vector<Eigen::Isometry3d> frames;
  for (auto _ : state) {
    body::ForwardKinematics(*model, q, &frames);
    benchmark::DoNotOptimize(frames.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ForwardKinematics);

void BM_JointsAndCones(benchmark::State& state) {
  const auto model = testing::TestBody();
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(model->NumDofs(), -0.5, 0.5);
  std::vector<Eigen::Isometry3d> frames;
  for (auto _ : state) {
    body::ForwardKinematics(*model, q, &frames);
    auto joints = body::JointPositions(*model, frames);
    auto cones = body::WorldCones(*model, frames);
    benchmark::DoNotOptimize(joints.data());
    benchmark::DoNotOptimize(cones.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_JointsAndCones);

}  // namespace
}  // namespace conetrack
