#include "conetrack/experiment/demo_job.h"

#include <spdlog/spdlog.h>

#include "conetrack/core/error.h"
#include "conetrack/core/timing.h"
#include "conetrack/experiment/evaluation_job.h"
#include "conetrack/experiment/synth_job.h"
#include "conetrack/experiment/track_job.h"

namespace conetrack::experiment {
namespace {

namespace fs = std::filesystem;

// The likelihood of one of the demo's runs, as `track --cues
// --likelihood-model`; null: track's default (the learned edge, ridge and flow).
struct DemoLikelihood {
  const char* name;
  const char* dir;
  const char* cues = nullptr;
  const char* model = nullptr;
};

DemoRun TrackAndEvaluate(const DemoOptions& o, const fs::path& sequence,
                         const DemoLikelihood& likelihood) {
  TrackJob track;
  const fs::path dir = o.out / likelihood.dir;
  track.video = sequence / "video.avi";
  track.camera = sequence / "camera.yaml";
  track.init = sequence / "groundtruth.h5";
  track.out = dir / "results.h5";
  track.overlay = dir / "overlay.mp4";
  track.csv = dir / "joints.csv";
  track.settings.tracker.num_particles = o.particles;
  track.settings.tracker.seed = o.seed;
  if (likelihood.cues) {
    SetField(FieldsOf(track.settings), "cues", likelihood.cues);
    SetField(FieldsOf(track.settings), "likelihood_model", likelihood.model);
  }
  fs::create_directories(dir);
  Timer timer;
  RunTrackJob(track);
  spdlog::info("tracked {} frames ({}) in {:.1f} s", o.frames, likelihood.name, timer.Seconds());
  DemoRun run{likelihood.name, dir, EvaluateFiles(track.out, track.init, eval::MetricsOptions{})};
  eval::WriteFramesCsv(run.evaluation, dir / "errors.csv");
  try {
    PlotErrors(dir / "errors.csv", dir / "errors.png");
  } catch (const InputError& error) {
    spdlog::warn("no plot: {}", error.what());
  }
  return run;
}

}  // namespace

void DemoOptions::VisitFields(OptionVisitor& v) {
  v.Integer("frames", &frames, Range::AtLeast(2), "Frames to render and track");
  v.Integer("particles", &particles, Range::Closed(1, 1000000), "Particles");
  v.Seed("seed", &seed, "Seed of the rendering and the tracker");
}

void DemoOptions::Check() const { CheckFieldsOf(*this); }

DemoResult RunDemo(const DemoOptions& o) {
  o.Check();
  SynthJob synth;
  synth.out = o.out / "sequence";
  synth.frames = o.frames;
  synth.seed = o.seed;
  spdlog::info("rendering {} frames into {}", o.frames, synth.out.string());
  RunSynthJob(synth);
  DemoResult result{synth.out, {}};
  for (const DemoLikelihood& l :
       {DemoLikelihood{"learned edge+ridge+flow", "track"},
        DemoLikelihood{"placeholder edge", "placeholder_edge", "edge", "placeholder"},
        DemoLikelihood{"prior only (no image)", "prior_only", "none", "placeholder"}})
    result.runs.push_back(TrackAndEvaluate(o, synth.out, l));
  return result;
}

}  // namespace conetrack::experiment
