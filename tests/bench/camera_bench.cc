// Projection in the particle loop: per particle, every part's cone, its
// footprint pixels and occlusion tests of sampled points.
#include <benchmark/benchmark.h>

#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/camera/cone_projection.h"
#include "testing/body_fixtures.h"

namespace conetrack {
namespace {

struct BenchScene {
  std::shared_ptr<const body::BodyModel> model = testing::TestBody();
  camera::Camera camera =
      camera::Camera::FromFieldOfView(640, 480, 0.87, camera::LookAt({0, 3500, 1100}, {0, 0, 800}));
  std::vector<Eigen::Isometry3d> world_from_part;
  BenchScene() {
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(model->NumDofs(), -0.3, 0.3);
    q[model->RequireDof("global_tx")] = 0;
    q[model->RequireDof("global_ty")] = 0;
    q[model->RequireDof("global_tz")] = 900;
    body::ForwardKinematics(*model, q, &world_from_part);
  }
};

void BM_ProjectBody(benchmark::State& state) {
  const BenchScene scene;
  camera::ProjectedBody projected;
  for (auto _ : state) {
    camera::ProjectBody(scene.camera, *scene.model, scene.world_from_part, &projected);
    benchmark::DoNotOptimize(projected.parts.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ProjectBody);

void BM_FootprintPixels(benchmark::State& state) {
  const BenchScene scene;
  const camera::ProjectedBody projected =
      camera::ProjectBody(scene.camera, *scene.model, scene.world_from_part);
  camera::Footprint footprint;
  int64_t pixels = 0;
  for (auto _ : state) {
    for (const body::TruncatedCone& cone : projected.cones) {
      camera::FootprintPixels(scene.camera, cone, 32, static_cast<int>(state.range(0)), &footprint);
      pixels += static_cast<int64_t>(footprint.pixels.size());
    }
    benchmark::DoNotOptimize(footprint.pixels.data());
  }
  state.SetItemsProcessed(pixels);
}
BENCHMARK(BM_FootprintPixels)->Arg(1)->Arg(4);

void BM_IsOccluded(benchmark::State& state) {
  const BenchScene scene;
  const camera::ProjectedBody projected =
      camera::ProjectBody(scene.camera, *scene.model, scene.world_from_part);
  std::vector<std::pair<int, Eigen::Vector3d>> points;
  for (int part = 0; part < static_cast<int>(projected.cones.size()); ++part) {
    for (const camera::ConeBoundary& b : projected.parts[part].boundaries) {
      for (int i = 0; i <= 10; ++i)
        points.emplace_back(part, b.start_in_world + 0.1 * i * (b.end_in_world - b.start_in_world));
    }
  }
  int hidden = 0;
  for (auto _ : state) {
    for (const auto& [part, x] : points)
      hidden += camera::IsOccluded(projected, scene.camera, part, x);
  }
  benchmark::DoNotOptimize(hidden);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
}
BENCHMARK(BM_IsOccluded);

}  // namespace
}  // namespace conetrack
