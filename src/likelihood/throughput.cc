#include "conetrack/likelihood/throughput.h"

#include <omp.h>

#include <vector>

#include "conetrack/body/kinematics.h"
#include "conetrack/core/timing.h"

namespace conetrack::likelihood {
namespace {

// Passes of `pass` (which returns the samples of one pass over the poses)
// until min_time_s.
template <class Pass>
Throughput Repeat(int n, double min_time_s, Pass pass) {
  Throughput t;
  Timer timer;
  do {
    t.samples += pass();
    t.evaluations += n;
  } while (timer.Seconds() < min_time_s);
  t.seconds = timer.Seconds();
  return t;
}

}  // namespace

ThroughputResult MeasureThroughput(const Likelihood& likelihood, const camera::Camera& camera,
                                   const body::BodyModel& model, const Eigen::MatrixXd& poses,
                                   const image::FrameFeatures& features,
                                   const camera::ProjectedBody* previous, double min_time_s) {
  const int n = static_cast<int>(poses.cols());
  std::vector<std::vector<Eigen::Isometry3d>> world_from_part(omp_get_max_threads());
  std::vector<camera::ProjectedBody> projected(n);
  std::vector<double> log_ratio(n, 0.0);
  const auto evaluate = [&](int i) {
    const CueScore score =
        likelihood.Evaluate(CueContext{camera, projected[i], previous, features});
    log_ratio[i] = score.log_ratio;
    return static_cast<int64_t>(score.num_samples);
  };
  ThroughputResult r;
  // The tracker's particle loop and schedule (filter/particle_filter.cc).
  r.full = Repeat(n, min_time_s, [&] {
    int64_t samples = 0;
#pragma omp parallel for schedule(dynamic, 16) reduction(+ : samples)
    for (int i = 0; i < n; ++i) {
      std::vector<Eigen::Isometry3d>& frames = world_from_part[omp_get_thread_num()];
      body::ForwardKinematics(model, poses.col(i), &frames);
      camera::ProjectBody(camera, model, frames, &projected[i]);
      samples += evaluate(i);
    }
    return samples;
  });
  for (const double v : log_ratio) r.full.checksum += v;
  r.likelihood_only = Repeat(n, min_time_s, [&] {
    int64_t samples = 0;
#pragma omp parallel for schedule(dynamic, 16) reduction(+ : samples)
    for (int i = 0; i < n; ++i) samples += evaluate(i);
    return samples;
  });
  for (const double v : log_ratio) r.likelihood_only.checksum += v;
  return r;
}

}  // namespace conetrack::likelihood
