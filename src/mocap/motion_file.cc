#include "conetrack/mocap/motion_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "conetrack/core/error.h"
#include "conetrack/mocap/animation_file.h"
#include "conetrack/mocap/asf_amc.h"
#include "conetrack/mocap/bvh.h"
#include "text_reader.h"

namespace conetrack::mocap {

namespace fs = std::filesystem;

void MotionFileOptions::VisitFields(OptionVisitor& v) {
  v.Text(
      "asf", "ASF skeleton of an .amc file (default: the only .asf in its directory)",
      [this] { return asf.string(); }, [this](const std::string& text) { asf = text; },
      /*allow_empty=*/true);
  v.Number("amc_fps", &amc_fps, Range::Above(0),
           "Frame rate of an .amc file (Hz), which does not record it (the shared "
           "walk30_*/jog30_* files are 30 Hz, the others 120 Hz); ignored for .bvh");
}

void MotionFileOptions::Check() const {
  // Said without the table's "finite and" (tests/mocap/malformed_input_test pins it).
  if (!(amc_fps > 0) || !std::isfinite(amc_fps))
    throw InputError(fmt::format("amc_fps must be > 0 (got {})", amc_fps));
  CheckFieldsOf(*this, "motion file options");
}

fs::path FindAsfFor(const fs::path& amc, const fs::path& asf) {
  if (!asf.empty()) return asf;
  const fs::path dir = amc.parent_path().empty() ? fs::path(".") : amc.parent_path();
  std::vector<fs::path> found;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file() && internal::Lower(entry.path().extension().string()) == ".asf")
      found.push_back(entry.path());
  if (found.size() == 1) return found.front();
  std::sort(found.begin(), found.end());
  std::string names;
  for (const fs::path& p : found) {
    if (!names.empty()) names += ", ";
    names += p.filename().string();
  }
  throw InputError(amc.string(), 0,
                   found.empty()
                       ? fmt::format("no .asf skeleton in '{}'; give one (--asf)", dir.string())
                       : fmt::format("several .asf skeletons in '{}' ({}); choose one (--asf)",
                                     dir.string(), names));
}

Animation ReadAnimationFile(const fs::path& path, const MotionFileOptions& options) {
  options.Check();
  const std::string ext = internal::Lower(path.extension().string());
  if (ext == ".bvh") return ReadBvh(path);
  if (ext == ".amc") {
    if (!fs::exists(path))
      throw InputError(path.string(), 0, "cannot open AMC motion: no such file");
    const Skeleton skeleton = ReadAsf(FindAsfFor(path, options.asf));
    AmcOptions amc;
    amc.fps = options.amc_fps;
    return ReadAmc(path, skeleton, amc);
  }
  throw InputError(path.string(), 0,
                   fmt::format("unknown motion file type '{}': expected .amc or .bvh", ext));
}

JointTrajectories ToJointTrajectories(const Animation& animation) {
  const Skeleton& skeleton = animation.skeleton;
  JointTrajectories t;
  t.source = animation.source;
  t.family =
      skeleton.format == SkeletonFormat::kAsf ? SkeletonFamily::kCmuAsf : SkeletonFamily::kCmuBvh;
  t.fps = animation.fps;
  for (const Joint& joint : skeleton.joints) {
    t.names.push_back(joint.name);
    t.parents.push_back(joint.parent);
  }
  const Eigen::Matrix3d conetrack_from_mocap = ConetrackFromMocap();
  t.frames.reserve(animation.NumFrames());
  for (int f = 0; f < animation.NumFrames(); ++f) {
    // ASF: a bone's point is its distal end, the root's its origin (its bone
    // is zero); BVH joints have no bone, so end = origin (skeleton.h).
    const SkeletonPose pose = ForwardKinematics(skeleton, animation.values.col(f));
    t.frames.push_back(conetrack_from_mocap * pose.end_mm);
  }
  return t;
}

JointTrajectories ReadMotionFile(const fs::path& path, const MotionFileOptions& options) {
  return ToJointTrajectories(ReadAnimationFile(path, options));
}

}  // namespace conetrack::mocap
