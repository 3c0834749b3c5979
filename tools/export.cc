// conetrack export: a tracked (results) or retargeted / synthetic (ground
// truth) motion as BVH, CSV or JSON, for Blender, spreadsheets and scripts.
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "conetrack/core/error.h"
#include "conetrack/io/ground_truth.h"
#include "conetrack/io/h5_store.h"
#include "conetrack/io/results.h"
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

// What any of the two inputs holds: per frame a pose and its joints.
struct Motion {
  std::string kind;  // "results" or "groundtruth"
  double fps = 0.0;
  std::shared_ptr<const body::BodyModel> model;
  std::vector<std::string> dof_names;
  std::vector<int64_t> frame_indices;
  std::vector<Eigen::VectorXd> poses;
  std::vector<body::Joints3d> joints3d;
  std::vector<io::Joints2d> joints2d;
};

std::vector<Eigen::VectorXd> Rows(const Eigen::MatrixXd& m) {
  std::vector<Eigen::VectorXd> rows;
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.emplace_back(m.row(i).transpose());
  return rows;
}

Motion ReadMotion(const ExportArgs& args) {
  if (!fs::exists(args.input)) throw InputError(args.input.string(), 0, "file does not exist");
  const std::string format = io::H5Reader(args.input).StringAttribute("/", "format");
  Motion m;
  if (format == io::kGroundTruthFormat) {
    io::GroundTruth gt = io::ReadGroundTruth(args.input);
    m = {"groundtruth", gt.fps,         gt.body_model,      gt.dof_names,
         gt.frame_indices, Rows(gt.poses), gt.joints3d, gt.joints2d};
  } else {
    io::Results r = io::ReadResults(args.input);
    m = {"results", r.fps, r.body_model, r.dof_names, r.frame_indices, Rows(r.mean_poses), r.joints3d,
         r.joints2d};
  }
  if (m.poses.empty()) throw InputError(args.input.string(), 0, "holds no frames");
  return m;
}

void WriteCsv(const fs::path& path, const Motion& m) {
  std::ofstream out(path);
  if (!out) throw InputError(path.string(), 0, "cannot create the CSV file");
  out << "frame,time_s";
  for (const std::string& dof : m.dof_names) out << ',' << dof;
  for (std::string_view joint : body::kJointNames)
    for (const char* axis : {"x_mm", "y_mm", "z_mm", "u_px", "v_px"}) out << ',' << joint << '_' << axis;
  out << '\n';
  out.precision(10);
  for (size_t f = 0; f < m.poses.size(); ++f) {
    out << m.frame_indices[f] << ',' << static_cast<double>(f) / m.fps;
    for (Eigen::Index d = 0; d < m.poses[f].size(); ++d) out << ',' << m.poses[f][d];
    for (int j = 0; j < body::kNumJoints; ++j) {
      out << ',' << m.joints3d[f](0, j) << ',' << m.joints3d[f](1, j) << ',' << m.joints3d[f](2, j) << ','
          << m.joints2d[f](0, j) << ',' << m.joints2d[f](1, j);
    }
    out << '\n';
  }
  if (!out) throw InputError(path.string(), 0, "error writing the CSV file");
}

void WriteJson(const fs::path& path, const Motion& m) {
  nlohmann::json j;
  j["format"] = "conetrack.motion";
  j["source"] = m.kind;
  j["fps"] = m.fps;
  j["body_model"] = m.model->name();
  j["dof_names"] = m.dof_names;
  j["joint_names"] = std::vector<std::string>(body::kJointNames.begin(), body::kJointNames.end());
  j["units"] = {{"pose", "mm for global_t*, radians otherwise"}, {"joints3d", "mm"}, {"joints2d", "px"}};
  nlohmann::json frames = nlohmann::json::array();
  for (size_t f = 0; f < m.poses.size(); ++f) {
    nlohmann::json joints3d = nlohmann::json::array(), joints2d = nlohmann::json::array();
    for (int k = 0; k < body::kNumJoints; ++k) {
      joints3d.push_back({m.joints3d[f](0, k), m.joints3d[f](1, k), m.joints3d[f](2, k)});
      joints2d.push_back({m.joints2d[f](0, k), m.joints2d[f](1, k)});
    }
    frames.push_back({{"frame", m.frame_indices[f]},
                      {"pose", std::vector<double>(m.poses[f].data(), m.poses[f].data() + m.poses[f].size())},
                      {"joints3d", joints3d},
                      {"joints2d", joints2d}});
  }
  j["frames"] = frames;
  std::ofstream out(path);
  if (!out) throw InputError(path.string(), 0, "cannot create the JSON file");
  out << j.dump(1) << '\n';
}

int RunExport(const ExportArgs& args) {
  if (args.bvh.empty() && args.csv.empty() && args.json.empty())
    throw InputError("nothing to write: give --bvh, --csv and/or --json");
  const Motion m = ReadMotion(args);
  if (!args.bvh.empty()) {
    mocap::WriteBvh(args.bvh, mocap::BodyAnimation(*m.model, m.poses, m.fps));
    std::printf("BVH:  %s (%zu frames at %.4g fps, cm, Y up)\n", args.bvh.c_str(), m.poses.size(), m.fps);
  }
  if (!args.csv.empty()) {
    WriteCsv(args.csv, m);
    std::printf("CSV:  %s\n", args.csv.c_str());
  }
  if (!args.json.empty()) {
    WriteJson(args.json, m);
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
