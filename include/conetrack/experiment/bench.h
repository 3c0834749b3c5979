// The tracker's speed on a synthetic 640 x 480 walking sequence rendered in
// memory (the shipped body model walking, synth::WalkingGait, rendered by
// synth::Render over the shared video's first frame, or plain grey, with
// sensor noise): (a) particle likelihood evaluations per second, (b) feature
// computation time, (c) frame step time per particle count, and the peak
// memory of a long run. `conetrack bench` prints it; the performance report
// (docs/results/performance.md) is made from its JSON.
#pragma once

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "conetrack/core/options.h"
#include "conetrack/tracker/tracking_settings.h"

namespace conetrack::experiment {

struct BenchOptions {
  std::vector<int> particles_list = {500, 1000, 2000};  // (c), each in [1, 1e6]
  int frames = 10;          // rendered and tracked, >= 2
  int threads = 0;          // OpenMP threads; 0 = OpenMP's default
  double min_time_s = 0.5;  // of each timing loop of (a), and of (b) in total
  int eval_particles = 2000;
  int memory_frames = 0;  // of the memory run at 2000 particles; 0 = none
  uint64_t seed = 1;
  void VisitFields(OptionVisitor& v);
  void Check() const;
};

// Runs every figure with `settings` (body, prior, likelihood, annealing,
// features; its particle counts and seed are the bench's own) and returns
// them as one JSON object: machine, scene, likelihood, features, tracker,
// memory, targets. `config` names the settings' file in the report.
nlohmann::json RunBench(const BenchOptions& options, const tracker::TrackingSettings& settings,
                        const std::string& config);

// The report as a table.
void PrintBenchTable(const nlohmann::json& result, std::FILE* out);

}  // namespace conetrack::experiment
