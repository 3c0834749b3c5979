#include "conetrack/io/motion_export.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "conetrack/core/error.h"
#include "conetrack/io/h5_store.h"
#include "conetrack/io/results.h"

namespace conetrack::io {
namespace {

namespace fs = std::filesystem;

std::vector<Eigen::VectorXd> Rows(const Eigen::MatrixXd& m) {
  std::vector<Eigen::VectorXd> rows;
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.emplace_back(m.row(i).transpose());
  return rows;
}

}  // namespace

ExportedMotion ReadExportedMotion(const fs::path& path) {
  if (!fs::exists(path)) throw InputError(path.string(), 0, "file does not exist");
  const std::string format = H5Reader(path).StringAttribute("/", "format");
  ExportedMotion m;
  if (format == kGroundTruthFormat) {
    GroundTruth gt = ReadGroundTruth(path);
    m = {"groundtruth",    gt.fps,         gt.body_model, gt.dof_names,
         gt.frame_indices, Rows(gt.poses), gt.joints3d,   gt.joints2d};
  } else {
    Results r = ReadResults(path);
    m = {"results",       r.fps,    r.body_model, r.dof_names, r.frame_indices, Rows(r.mean_poses),
         r.joints3d,      r.joints2d};
  }
  if (m.poses.empty()) throw InputError(path.string(), 0, "holds no frames");
  return m;
}

void WriteMotionCsv(const fs::path& path, const ExportedMotion& m) {
  std::ofstream out(path);
  if (!out) throw InputError(path.string(), 0, "cannot create the CSV file");
  out << "frame,time_s";
  for (const std::string& dof : m.dof_names) out << ',' << dof;
  for (std::string_view joint : body::kJointNames)
    for (const char* axis : {"x_mm", "y_mm", "z_mm", "u_px", "v_px"})
      out << ',' << joint << '_' << axis;
  out << '\n';
  out.precision(10);
  for (size_t f = 0; f < m.poses.size(); ++f) {
    out << m.frame_indices[f] << ',' << static_cast<double>(f) / m.fps;
    for (Eigen::Index d = 0; d < m.poses[f].size(); ++d) out << ',' << m.poses[f][d];
    for (int j = 0; j < body::kNumJoints; ++j)
      out << ',' << m.joints3d[f](0, j) << ',' << m.joints3d[f](1, j) << ','
          << m.joints3d[f](2, j) << ',' << m.joints2d[f](0, j) << ',' << m.joints2d[f](1, j);
    out << '\n';
  }
  if (!out) throw InputError(path.string(), 0, "error writing the CSV file");
}

void WriteMotionJson(const fs::path& path, const ExportedMotion& m) {
  nlohmann::json j;
  j["format"] = "conetrack.motion";
  j["source"] = m.kind;
  j["fps"] = m.fps;
  j["body_model"] = m.model->name();
  j["dof_names"] = m.dof_names;
  j["joint_names"] = std::vector<std::string>(body::kJointNames.begin(), body::kJointNames.end());
  j["units"] = {
      {"pose", "mm for global_t*, radians otherwise"}, {"joints3d", "mm"}, {"joints2d", "px"}};
  nlohmann::json frames = nlohmann::json::array();
  for (size_t f = 0; f < m.poses.size(); ++f) {
    nlohmann::json joints3d = nlohmann::json::array(), joints2d = nlohmann::json::array();
    for (int k = 0; k < body::kNumJoints; ++k) {
      joints3d.push_back({m.joints3d[f](0, k), m.joints3d[f](1, k), m.joints3d[f](2, k)});
      joints2d.push_back({m.joints2d[f](0, k), m.joints2d[f](1, k)});
    }
    frames.push_back(
        {{"frame", m.frame_indices[f]},
         {"pose", std::vector<double>(m.poses[f].data(), m.poses[f].data() + m.poses[f].size())},
         {"joints3d", joints3d},
         {"joints2d", joints2d}});
  }
  j["frames"] = frames;
  std::ofstream out(path);
  if (!out) throw InputError(path.string(), 0, "cannot create the JSON file");
  out << j.dump(1) << '\n';
}

}  // namespace conetrack::io
