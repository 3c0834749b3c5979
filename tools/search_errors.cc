// conetrack search-errors: is a tracking run's error the likelihood's or the
// search's? Per frame of a synthetic sequence, each 3D cue's log ratio of the
// true pose minus that of the run's estimate. Where the truth scores higher,
// the estimate is not the maximum of that likelihood: a tracker using it
// missed a better pose (a "search error", the term of the decoding
// literature). Where the estimate scores as well, the tracker found what the
// likelihood asks for and its remaining error is the model's.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.h"
#include "conetrack/core/error.h"
#include "conetrack/core/progress.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/likelihood_model_io.h"
#include "conetrack/io/results.h"
#include "conetrack/io/video_source.h"
#include "conetrack/likelihood/cue_panel.h"
#include "conetrack/likelihood/discrimination.h"
#include "conetrack/experiment/resources.h"
#include "conetrack/experiment/output_files.h"

namespace conetrack::tools {
namespace {

namespace fs = std::filesystem;

struct SearchErrorsArgs {
  fs::path results;
  fs::path sequence;
  std::string model = "default";
  std::string estimate = "map";
  fs::path csv;  // empty: <results dir>/<results stem>_search_errors.csv
  bool json = false;
};

// Per scored frame: the frame index and, per cue of likelihood::CuePanel::Names(),
// the truth's score minus the estimate's.
struct FrameDeltas {
  int64_t frame_index = 0;
  std::vector<double> delta;
};

void CheckSameDofs(const io::Results& results, const io::GroundTruth& gt,
                   const SearchErrorsArgs& args) {
  if (results.dof_names != gt.dof_names)
    throw InputError(
        args.results.string(), 0,
        fmt::format("its poses have the DOFs ({}) and the ground truth {} has ({})",
                    fmt::join(results.dof_names, ", "), (args.sequence / "groundtruth.h5").string(),
                    fmt::join(gt.dof_names, ", ")));
}

// The deltas of every frame r >= 1 that both files hold, with frame r - 1.
// The truth is scored with the sequence's body and camera and its own pose at
// r - 1 for the flow; the estimate with the run's body and camera and the
// estimate at r - 1 (a results file keeps no particle's own ancestor).
std::vector<FrameDeltas> ScoreFrames(const io::Results& results, const io::GroundTruth& gt,
                                     const likelihood::CuePanel& cues, const SearchErrorsArgs& args) {
  const Eigen::MatrixXd& estimates =
      args.estimate == "map" ? results.map_poses : results.mean_poses;
  const likelihood::SearchErrorScorer scorer(
      {gt.camera, gt.body_model, gt.frame_indices, gt.poses},
      {results.camera, results.body_model, results.frame_indices, estimates});
  std::vector<FrameDeltas> frames;
  Progress progress("frames", gt.NumFrames(), "frames");
  io::ForEachFeatureFrame(
      args.sequence / "video.avi", cues.features(), [&](int row, image::FrameFeatures& frame) {
        progress.Tick();
        if (auto delta = scorer.Deltas(cues, frame, row)) frames.push_back({row, std::move(*delta)});
      });
  progress.Finish();
  if (frames.empty())
    throw InputError(args.results.string(), 0,
                     fmt::format("no two consecutive frames are both in it and in {}",
                                 (args.sequence / "groundtruth.h5").string()));
  return frames;
}

// The deltas of cue `cue` over the frames, summarised.
likelihood::DeltaSummary Summarise(const std::vector<FrameDeltas>& frames, size_t cue) {
  std::vector<double> d;
  for (const FrameDeltas& f : frames) d.push_back(f.delta[cue]);
  return likelihood::SummarizeDeltas(std::move(d));
}

void WriteCsv(const std::vector<FrameDeltas>& frames, const fs::path& path) {
  std::ofstream out(path);
  out << "frame_index";
  for (const std::string& name : likelihood::CuePanel::Names()) out << ",delta_" << name;
  out << "\n";
  for (const FrameDeltas& f : frames) {
    out << f.frame_index;
    for (double x : f.delta) out << "," << fmt::format("{}", x);
    out << "\n";
  }
  if (!out) throw InputError(path.string(), 0, "could not be written");
}

nlohmann::json ToJson(const std::vector<FrameDeltas>& frames, const io::Results& results,
                      const SearchErrorsArgs& args, const fs::path& model) {
  nlohmann::json j;
  j["results"] = args.results.string();
  j["sequence"] = args.sequence.string();
  j["model"] = model.string();
  j["estimate"] = args.estimate;
  j["run_cues"] = results.cues;
  j["num_frames"] = frames.size();
  j["delta_definition"] = "log ratio of the true pose minus that of the estimate, per frame";
  const std::vector<std::string>& names = likelihood::CuePanel::Names();
  for (size_t c = 0; c < names.size(); ++c) {
    const likelihood::DeltaSummary s = Summarise(frames, c);
    j["cues"][names[c]] = {{"truth_higher", s.truth_higher},
                           {"fraction_truth_higher", static_cast<double>(s.truth_higher) /
                                                         static_cast<double>(frames.size())},
                           {"median_delta", s.median},
                           {"mean_delta", s.mean}};
  }
  return j;
}

void PrintTable(const std::vector<FrameDeltas>& frames, const io::Results& results,
                const SearchErrorsArgs& args) {
  std::printf(
      "%s against %s: %zu frames, the run's %s estimate (the run tracked with %s)\n",
      args.results.c_str(), args.sequence.c_str(), frames.size(), args.estimate.c_str(),
      results.cues.empty() ? "no cue" : fmt::format("{}", fmt::join(results.cues, ", ")).c_str());
  std::printf("delta = the cue's log ratio of the true pose minus that of the estimate\n");
  std::printf("%-18s %14s %14s %12s\n", "cue", "truth higher", "median delta", "mean delta");
  const std::vector<std::string>& names = likelihood::CuePanel::Names();
  for (size_t c = 0; c < names.size(); ++c) {
    const likelihood::DeltaSummary s = Summarise(frames, c);
    std::printf("%-18s %5d (%5.1f%%) %14.2f %12.2f\n", names[c].c_str(), s.truth_higher,
                100.0 * s.truth_higher / static_cast<double>(frames.size()), s.median, s.mean);
  }
  std::printf(
      "Truth higher in most frames, under the likelihood the run used: the tracker missed poses\n"
      "that likelihood prefers (search errors). About half or fewer: it found what the\n"
      "likelihood asks for, and the remaining error is the model's.\n");
}

void RunSearchErrors(const SearchErrorsArgs& args) {
  if (args.estimate != "map" && args.estimate != "mean")
    throw InputError(fmt::format("--estimate must be map or mean (got '{}')", args.estimate));
  for (const char* name : {"groundtruth.h5", "video.avi"})
    if (!fs::exists(args.sequence / name))
      throw InputError((args.sequence / name).string(), 0,
                       "missing (not a 'conetrack synth' directory?)");
  const fs::path model_path = experiment::LikelihoodModelPath(args.model);
  const io::Results results = io::ReadResults(args.results);
  const io::GroundTruth gt = io::ReadGroundTruth(args.sequence / "groundtruth.h5");
  CheckSameDofs(results, gt, args);
  const likelihood::CuePanel cues(
      std::make_shared<const likelihood::LikelihoodModel>(io::ReadLikelihoodModel(model_path)),
      model_path.string());
  const std::vector<FrameDeltas> frames = ScoreFrames(results, gt, cues, args);

  const fs::path csv = args.csv.empty() ? experiment::Beside(args.results, "_search_errors.csv") : args.csv;
  experiment::OutputFiles output(experiment::DirectoryOf(csv));
  output.Add(csv.filename().string());
  WriteCsv(frames, csv);
  output.Commit();
  if (args.json) {
    std::printf("%s\n", ToJson(frames, results, args, model_path).dump(2).c_str());
  } else {
    PrintTable(frames, results, args);
  }
  spdlog::info("per-frame deltas: {}", csv.string());
}

}  // namespace

void AddSearchErrorsCommand(CLI::App& app) {
  auto args = std::make_shared<SearchErrorsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "search-errors",
      "Tell a tracking run's search errors from its model errors. For every frame t >= 1 of\n"
      "a synthetic sequence (a 'conetrack synth' directory) that the results file holds with\n"
      "frame t - 1, scores the true pose and the run's estimate (the MAP particle, or\n"
      "--estimate mean) with the 3D cues placeholder_edge, edge, ridge, flow and the learned\n"
      "sums edge+ridge and edge+ridge+flow (unit weights; the flow against each one's own\n"
      "pose at t - 1), and prints per cue in how many frames the truth scores higher, and the\n"
      "median and mean of the difference. Read the row of the likelihood the run tracked\n"
      "with: if the truth wins in most frames, the tracker did not find the poses its\n"
      "likelihood prefers (more particles, passes or a better proposal would help); if it\n"
      "wins in about half or fewer, the tracker found them and a better likelihood is what\n"
      "would help. Frames are matched by frame index; the video's frame r is frame index r.\n"
      "Writes the per-frame differences as CSV (default: RESULTS_search_errors.csv beside\n"
      "RESULTS.h5).\n"
      "Example: conetrack search-errors out/track/results.h5 out/walk");
  cmd->add_option("results", args->results, "Results HDF5 of 'conetrack track'")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("sequence", args->sequence, "The sequence's 'conetrack synth' directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--model", args->model,
                  "Likelihood model with edge, ridge and flow histograms, or 'default' (the "
                  "shipped one)")
      ->capture_default_str();
  cmd->add_option("--estimate", args->estimate, "map (the highest-weight particle) or mean")
      ->capture_default_str();
  cmd->add_option("--csv", args->csv,
                  "Per-frame differences CSV (default: RESULTS_search_errors.csv beside RESULTS)");
  cmd->add_flag(
      "--json", args->json,
      "Print JSON: {results, sequence, model, estimate, run_cues, num_frames,\n"
      "delta_definition, cues: {CUE: {truth_higher, fraction_truth_higher, median_delta,\n"
      "mean_delta}}}");
  cmd->callback([args] { RunSearchErrors(*args); });
}

}  // namespace conetrack::tools
