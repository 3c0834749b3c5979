// conetrack train-likelihood: learns the edge, ridge and flow likelihood
// histograms from LSP-labelled images and synthetic sequences
// (experiment/likelihood_training_job.h).
#include <cstdio>
#include <filesystem>

#include "command.h"
#include "conetrack/experiment/likelihood_training_job.h"
#include "option_flags.h"

namespace conetrack::tools {

namespace fs = std::filesystem;

namespace {

struct TrainArgs {
  experiment::LikelihoodTrainingJob job;
  bool json = false;
};

void PrintTable(const fs::path& out, const experiment::LikelihoodTrainingResult& r) {
  std::printf("trained %s from %d images (%d limbs), %d flow frames, in %.1f s\n", out.c_str(),
              r.num_images, r.num_limbs, r.num_flow_frames, r.seconds);
  std::printf("%-6s %8s %10s %10s\n", "cue", "scale", "on", "off");
  for (const likelihood::CueHistogram& h : r.model.histograms)
    std::printf("%-6s %8g %10.0f %10.0f\n", h.cue.c_str(), h.scale, h.count_on.sum(),
                h.count_off.sum());
  for (const auto& s : r.manifest["signed_edge"]["statistics"])
    std::printf("signed edge at sigma %g: fraction > 0 = %.3f, skewness = %.3f (%lld samples)\n",
                s["scale"].get<double>(), s["fraction_positive"].get<double>(),
                s["skewness"].get<double>(), static_cast<long long>(s["count"].get<int64_t>()));
  for (const std::string& p : r.plots) std::printf("plot: %s\n", p.c_str());
}

void Report(const fs::path& out, const experiment::LikelihoodTrainingResult& r, bool json) {
  if (!json) return PrintTable(out, r);
  nlohmann::json j = r.manifest;
  j["out"] = out.string();
  j["plots"] = r.plots;
  std::printf("%s\n", j.dump(2).c_str());
}

}  // namespace

void AddTrainLikelihoodCommand(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  experiment::LikelihoodTrainingJob& job = args->job;
  CLI::App* cmd = app.add_subcommand(
      "train-likelihood",
      "Learn the likelihood histograms p_on / p_off of the edge, ridge and flow cues\n"
      "(Sidenbladh & Black, IJCV 2003; likelihood/training.h) and write them as a model HDF5.\n"
      "Edge and ridge: from LSP-labelled images (--labels joints.csv, images --first ..\n"
      "--first + --count - 1 in file order, 1-based): the 8 limbs whose two joints are visible,\n"
      "widths from the body model's radii scaled to the image length; on-edge |f_e| at the\n"
      "limb boundaries at every --edge-sigmas scale, off-edge at random points and\n"
      "orientations of the same image; on-ridge f_r on the limb axes at the ridge scale matched\n"
      "to the width, off-ridge at random points. Flow: from synthetic sequences ('conetrack\n"
      "synth' directories, --sequences): motion-compensated differences with the true\n"
      "previous pose (on), with a wrong previous pose and in a static-camera video (off);\n"
      "without --sequences the model has no flow histograms (a warning).\n"
      "Reports per cue and scale the sample counts and the statistics of the outward-signed\n"
      "edge responses (why the edge model is of |f_e|); the model's manifest records them.\n"
      "Example: conetrack train-likelihood --labels $CONETRACK_DATA/images/lspet/joints.csv\n"
      "  --count 2500 --sequences seq1 seq2 --out default.h5 --plots plots");
  cmd->add_option("--labels", job.labels, "Joint labels CSV (io/joint_labels.h)")->required();
  cmd->add_option("--images", job.images, "Image directory (default: the CSV's directory)");
  cmd->add_option("--first", job.first, "First image (1-based, in CSV order)")
      ->capture_default_str();
  cmd->add_option("--count", job.count, "Number of images")->capture_default_str();
  cmd->add_option("--sequences", job.sequences, "Synthetic sequence directories (for flow)");
  cmd->add_option("--static-video", job.static_video,
                  "Static-camera video for off-flow samples (default: "
                  "$CONETRACK_DATA/video/vtest.avi)");
  cmd->add_option("--out", job.out, "Model file to write (.h5)")->required();
  cmd->add_option("--plots", job.plots,
                  "Directory for one PNG per cue (scripts/plot_likelihood.py, /usr/bin/python3)");
  cmd->add_option("--body", job.body, "Body model YAML (default: models/body/sidenbladh.yaml)");
  auto flags = std::make_shared<OptionFlags>();
  flags->AddAll(cmd, FieldsOf(job.options), {"flow_static_shift_px"});
  flags->Add(cmd, FieldsOf(job.options), "--flow-static-shift", "flow_static_shift_px");
  cmd->add_flag("--refine-width", job.options.samples.refine_width,
                "Refine each limb's width (scale in [0.6, 1.6]) to the strongest boundary edges");
  cmd->add_flag("--torso-and-head", job.options.limbs.torso_and_head,
                "Also train on the torso (hip midpoint to neck) and the head (neck to head top)");
  cmd->add_flag("--json", args->json, "Print the manifest (with counts) as JSON");
  cmd->callback([args, cmd, flags] {
    experiment::LikelihoodTrainingJob job = args->job;
    flags->Apply(FieldsOf(job.options));
    job.command_line = CommandLine(*cmd);
    Report(job.out, experiment::RunLikelihoodTraining(job), args->json);
  });
}

std::string CommandLine(const CLI::App& cmd) {
  std::string line = "conetrack " + cmd.get_name();
  for (const CLI::Option* o : cmd.get_options()) {
    if (o->count() == 0 || o->get_name() == "--help") continue;
    line += " " + o->get_name();
    for (const std::string& r : o->results()) line += " " + r;
  }
  return line;
}

}  // namespace conetrack::tools
