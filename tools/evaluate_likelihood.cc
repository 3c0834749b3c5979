// conetrack evaluate-likelihood: how well a learned likelihood model tells a
// true limb placement from perturbed ones (ROC AUC per cue), on labelled
// images and, with --sequences, on synthetic frames with the 3D cues.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "conetrack/experiment/labelled_images.h"
#include "conetrack/core/error.h"
#include "conetrack/core/progress.h"
#include "conetrack/io/body_model_io.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/likelihood_model_io.h"
#include "conetrack/io/video_source.h"
#include "conetrack/likelihood/cue_panel.h"
#include "conetrack/likelihood/discrimination.h"
#include "conetrack/likelihood/training.h"
#include "option_flags.h"

namespace conetrack::tools {
namespace {

namespace fs = std::filesystem;

struct EvaluateLikelihoodArgs {
  fs::path model;
  fs::path labels;
  fs::path images;
  int first = 2501;
  int count = 500;
  std::vector<fs::path> sequences;
  likelihood::DiscriminationOptions discrimination;  // perturb: from the two below
  int frame_step = 1;
  std::vector<double> shift_px{5.0, 20.0};     // min, max
  std::vector<double> rotate_deg{10.0, 30.0};  // min, max
  fs::path body;
  bool json = false;
};

const std::vector<std::string>& kImageCues = likelihood::LimbCueNames();
const std::vector<std::string>& kSequenceCues = likelihood::CuePanel::Names();

std::vector<likelihood::CueTrial> SequenceTrials(const fs::path& dir, int index,
                                                 const likelihood::DiscriminationOptions& options,
                                                 int frame_step, const likelihood::CuePanel& cues) {
  const io::GroundTruth gt = io::ReadGroundTruth(dir / "groundtruth.h5");
  std::vector<likelihood::CueTrial> trials;
  io::ForEachFeatureFrame(
      dir / "video.avi", cues.features(), [&](int row, image::FrameFeatures& frame) {
        if (row >= gt.NumFrames())
          throw InputError((dir / "video.avi").string(), 0,
                           "the video has more frames than groundtruth.h5");
        if (row < 1 || row % frame_step != 0) return;
        trials.push_back(likelihood::PoseTrial(
            cues, frame, gt.camera, gt.body_model, gt.poses.row(row).transpose(),
            gt.poses.row(row - 1).transpose(), options, index, row));
      });
  return trials;
}

nlohmann::json AucJson(const std::vector<std::string>& names,
                       const std::vector<likelihood::PairedAuc>& auc) {
  nlohmann::json j;
  for (size_t c = 0; c < names.size(); ++c) {
    const double v = auc[c].Auc();
    j[names[c]] = {{"auc", std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr)},
                   {"pairs", auc[c].num_pairs()}};
  }
  return j;
}

// The perturbations' ranges from --shift-px and --rotate-deg.
likelihood::PerturbOptions PerturbRanges(const EvaluateLikelihoodArgs& args) {
  const auto check = [](const std::vector<double>& range, const char* flag) {
    if (range.size() != 2 || !(range[0] >= 0) || !(range[1] >= range[0]) ||
        !std::isfinite(range[1]))
      throw InputError(fmt::format("{} takes MIN,MAX with 0 <= MIN <= MAX (got {})", flag,
                                   fmt::join(range, ",")));
  };
  check(args.shift_px, "--shift-px");
  check(args.rotate_deg, "--rotate-deg");
  likelihood::PerturbOptions perturb;
  perturb.min_shift_px = args.shift_px[0];
  perturb.max_shift_px = args.shift_px[1];
  perturb.min_angle_rad = args.rotate_deg[0] * std::numbers::pi / 180.0;
  perturb.max_angle_rad = args.rotate_deg[1] * std::numbers::pi / 180.0;
  return perturb;
}

// The AUCs of the 2D cues on the images and of the 3D cues on the sequences.
struct Evaluation {
  int num_images = 0, num_limbs = 0, num_frames = 0;
  std::vector<likelihood::PairedAuc> image_auc, sequence_auc;
};

// The trials of every limb of every image of `range`, in parallel.
std::vector<std::vector<likelihood::CueTrial>> ImageTrials(
    const experiment::LabelledRange& range, const likelihood::LikelihoodModel& model,
    const body::BodyModel& body_model, const likelihood::DiscriminationOptions& options) {
  const int n = static_cast<int>(range.images.size());
  std::vector<std::vector<likelihood::CueTrial>> trials(n);
  std::vector<std::string> errors(n);
  Progress progress("images", n, "images");
#pragma omp parallel for schedule(dynamic, 4)
  for (int i = 0; i < n; ++i) {
    try {
      trials[i] = likelihood::LimbTrials(
          experiment::ImageFeatures(range.images[i], model.Scales("edge"), model.Scales("ridge")),
          likelihood::LspLimbs(range.images[i].joints, body_model, {}), model, options,
          range.images[i].number);
    } catch (const Error& e) {
      errors[i] = e.what();
    }
#pragma omp critical(evaluate_progress)
    progress.Tick();
  }
  progress.Finish();
  for (const std::string& e : errors)
    if (!e.empty()) throw InputError(e);
  return trials;
}

void PrintJson(const EvaluateLikelihoodArgs& args, const Evaluation& e) {
  nlohmann::json j;
  j["model"] = args.model.string();
  j["image_range"] = {{"first", args.first}, {"count", args.count}};
  j["num_images"] = e.num_images;
  j["num_limbs"] = e.num_limbs;
  j["perturbations"] = args.discrimination.perturbations;
  j["shift_px"] = args.shift_px;
  j["rotate_deg"] = args.rotate_deg;
  j["auc_definition"] =
      "Mann-Whitney: P(true > perturbed) + 0.5 P(tie) over all (true, perturbed) pairs of the "
      "same limb (images) or frame (sequences)";
  j["images"] = AucJson(kImageCues, e.image_auc);
  if (!args.sequences.empty()) {
    j["num_frames"] = e.num_frames;
    j["sequences"] = AucJson(kSequenceCues, e.sequence_auc);
  }
  std::printf("%s\n", j.dump(2).c_str());
}

void PrintTable(const EvaluateLikelihoodArgs& args, const Evaluation& e) {
  std::printf(
      "evaluated %s on images %d..%d (%d images, %d limbs, %d perturbations each: shifted "
      "%g-%g px, rotated %g-%g degrees)\n",
      args.model.c_str(), args.first, args.first + args.count - 1, e.num_images, e.num_limbs,
      args.discrimination.perturbations, args.shift_px[0], args.shift_px[1], args.rotate_deg[0],
      args.rotate_deg[1]);
  std::printf(
      "ROC AUC = P(true > perturbed) + 0.5 P(tie), over (true, perturbed) pairs of a limb\n");
  std::printf("%-18s %8s %10s\n", "cue (images)", "AUC", "pairs");
  for (size_t c = 0; c < kImageCues.size(); ++c)
    std::printf("%-18s %8.4f %10lld\n", kImageCues[c].c_str(), e.image_auc[c].Auc(),
                static_cast<long long>(e.image_auc[c].num_pairs()));
  if (args.sequences.empty()) return;
  std::printf("%-18s %8s %10s   (%d frames)\n", "cue (sequences)", "AUC", "pairs", e.num_frames);
  for (size_t c = 0; c < kSequenceCues.size(); ++c)
    std::printf("%-18s %8.4f %10lld\n", kSequenceCues[c].c_str(), e.sequence_auc[c].Auc(),
                static_cast<long long>(e.sequence_auc[c].num_pairs()));
}

void RunEvaluateLikelihood(const EvaluateLikelihoodArgs& args) {
  if (args.frame_step < 1)
    throw InputError(fmt::format("--frame-step must be >= 1 (got {})", args.frame_step));
  likelihood::DiscriminationOptions options = args.discrimination;
  options.perturb = PerturbRanges(args);
  options.Check();
  auto model =
      std::make_shared<const likelihood::LikelihoodModel>(io::ReadLikelihoodModel(args.model));
  if (model->Scales("edge").empty() || model->Scales("ridge").empty())
    throw InputError(args.model.string(), 0, "the model needs edge and ridge histograms");
  for (const fs::path& dir : args.sequences)
    for (const char* name : {"groundtruth.h5", "video.avi"})
      if (!fs::exists(dir / name)) throw InputError((dir / name).string(), 0, "missing");
  std::optional<likelihood::CuePanel> cues;
  if (!args.sequences.empty()) cues.emplace(model, args.model.string());
  const experiment::LabelledRange range = experiment::ReadLabelledRange(args.labels, args.images, args.first, args.count);
  const body::BodyModel body_model =
      io::ReadBodyModel(args.body.empty() ? experiment::DefaultBodyModelPath() : args.body);

  Evaluation e;
  const auto trials = ImageTrials(range, *model, body_model, options);
  e.num_images = static_cast<int>(trials.size());
  for (const auto& t : trials) e.num_limbs += static_cast<int>(t.size());
  e.image_auc = likelihood::CueAucs(trials, kImageCues.size());
  std::vector<std::vector<likelihood::CueTrial>> sequence_trials;
  if (!args.sequences.empty()) {
    Progress progress("sequences", static_cast<int64_t>(args.sequences.size()), "sequences");
    for (size_t i = 0; i < args.sequences.size(); ++i) {
      sequence_trials.push_back(
          SequenceTrials(args.sequences[i], static_cast<int>(i), options, args.frame_step, *cues));
      e.num_frames += static_cast<int>(sequence_trials.back().size());
      progress.Tick();
    }
  }
  e.sequence_auc = likelihood::CueAucs(sequence_trials, kSequenceCues.size());
  if (args.json) {
    PrintJson(args, e);
  } else {
    PrintTable(args, e);
  }
}

}  // namespace

void AddEvaluateLikelihoodCommand(CLI::App& app) {
  auto args = std::make_shared<EvaluateLikelihoodArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate-likelihood",
      "Measure how well a likelihood model (train-likelihood) tells true limb placements\n"
      "from perturbed ones. Images: for each labelled image (--first .. --first + --count - 1,\n"
      "1-based CSV order) and each limb with both joints visible, the score of the true\n"
      "placement (likelihood/limb2d.h ScoreLimb) against --perturbations placements shifted\n"
      "by 5-20 px (--shift-px) in a random direction and rotated by 10-30 degrees\n"
      "(--rotate-deg; random sign) about the midpoint, for the cues placeholder_edge (the\n"
      "parametric edge model), edge (learned), ridge and edge+ridge. Sequences (--sequences,\n"
      "'conetrack synth' directories): per frame t >= 1, the true pose against poses with one\n"
      "limb's revolute DOFs moved by --rotate-deg (random signs) and the body shifted to\n"
      "project --shift-px away, scored by the 3D cues placeholder_edge, edge, ridge, flow\n"
      "(previous body: the true pose at t - 1) and the learned sums edge+ridge and\n"
      "edge+ridge+flow.\n"
      "AUC = P(true > perturbed) + 0.5 P(tie) over all (true, perturbed) pairs of the same\n"
      "limb (or frame); 0.5 is chance, 1 perfect. Small ranges (e.g. --shift-px 0.5,1\n"
      "--rotate-deg 1,2) measure how finely a cue places the body near the truth, which is\n"
      "what a tracker's search needs; on a render the edges and the flow tell the default\n"
      "ones apart perfectly.\n"
      "Example: conetrack evaluate-likelihood --model models/likelihood/default.h5\n"
      "  --labels $CONETRACK_DATA/images/lspet/joints.csv --first 2501 --count 500\n"
      "Fine, on a synthetic sequence only: ... --count 1 --sequences DIR --shift-px 0.5,1\n"
      "  --rotate-deg 1,2");
  cmd->add_option("--model", args->model, "Likelihood model (.h5)")->required();
  cmd->add_option("--labels", args->labels, "Joint labels CSV")->required();
  cmd->add_option("--images", args->images, "Image directory (default: the CSV's directory)");
  cmd->add_option("--first", args->first, "First image (1-based)")->capture_default_str();
  cmd->add_option("--count", args->count, "Number of images")->capture_default_str();
  cmd->add_option("--sequences", args->sequences, "Synthetic sequence directories");
  auto flags = std::make_shared<OptionFlags>();
  flags->Add(cmd, FieldsOf(args->discrimination), "--perturbations", "perturbations");
  cmd->add_option("--frame-step", args->frame_step, "Every n-th frame of the sequences")
      ->capture_default_str();
  cmd->add_option("--shift-px", args->shift_px,
                  "MIN,MAX: the perturbations' image shift (px), uniform in [MIN, MAX]")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--rotate-deg", args->rotate_deg,
                  "MIN,MAX: the perturbations' rotation (degrees), uniform in [MIN, MAX]")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--body", args->body, "Body model YAML (default: models/body/sidenbladh.yaml)");
  flags->Add(cmd, FieldsOf(args->discrimination), "--seed", "seed");
  cmd->add_flag("--json", args->json,
                "Print JSON: {model, image_range, num_images, num_limbs, perturbations,\n"
                "shift_px, rotate_deg, auc_definition, images: {CUE: {auc, pairs}}, num_frames, "
                "sequences: {...}}");
  cmd->callback([args, flags] {
    flags->Apply(FieldsOf(args->discrimination));
    RunEvaluateLikelihood(*args);
  });
}

}  // namespace conetrack::tools
