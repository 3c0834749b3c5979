// conetrack export: a tracked (results) or retargeted / synthetic (ground
// truth) motion as BVH, CSV or JSON, for Blender, spreadsheets and scripts.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "command.h"
#include "conetrack/core/error.h"
#include "conetrack/io/motion_export.h"
#include "conetrack/mocap/body_animation.h"
#include "conetrack/mocap/bvh.h"

namespace conetrack::tools {
namespace {

namespace fs = std::filesystem;

struct ExportArgs {
  fs::path input;
  fs::path bvh;
  fs::path csv;
  fs::path json;
};

int RunExport(const ExportArgs& args) {
  if (args.bvh.empty() && args.csv.empty() && args.json.empty())
    throw InputError("nothing to write: give --bvh, --csv and/or --json");
  const io::ExportedMotion m = io::ReadExportedMotion(args.input);
  if (!args.bvh.empty()) {
    mocap::WriteBvh(args.bvh, mocap::BodyAnimation(*m.model, m.poses, m.fps));
    std::printf("BVH:  %s (%zu frames at %.4g fps, cm, Y up)\n", args.bvh.c_str(), m.poses.size(), m.fps);
  }
  if (!args.csv.empty()) {
    io::WriteMotionCsv(args.csv, m);
    std::printf("CSV:  %s\n", args.csv.c_str());
  }
  if (!args.json.empty()) {
    io::WriteMotionJson(args.json, m);
    std::printf("JSON: %s\n", args.json.c_str());
  }
  return 0;
}

}  // namespace

void AddExportCommand(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a motion as BVH, CSV or JSON: the mean estimates of 'conetrack track' (results .h5) or\n"
      "a ground-truth / retargeted pose sequence ('conetrack synth', 'conetrack retarget').\n"
      "BVH: one joint per cone (named as the body model's parts), Y up, cm, channels\n"
      "Zrotation Xrotation Yrotation as in the CMU files; opens in Blender (File > Import >\n"
      "Motion Capture). CSV: one row per frame, every DOF then x,y,z (mm), u,v (px) per joint.\n"
      "JSON: the same, nested per frame.\n"
      "Example: conetrack export out/track/results.h5 --bvh out/track/motion.bvh");
  cmd->add_option("INPUT", args->input, "Results or ground-truth file (.h5)")->required();
  cmd->add_option("--bvh", args->bvh, "BVH file to write");
  cmd->add_option("--csv", args->csv, "CSV file to write");
  cmd->add_option("--json", args->json, "JSON file to write");
  cmd->callback([args] { RunExport(*args); });
}

}  // namespace conetrack::tools
