// BVH (Biovision hierarchy) reading and writing. Format: Meredith & Maddock,
// "Motion capture file formats explained", Univ. Sheffield 2001, Sec. 2;
// the shared files: shared/data/README.md Sec. 2. The joint model and the
// forward kinematics are in skeleton.h (p_child = p_parent + W_parent OFFSET,
// W_child = W_parent R(c_1) R(c_2) R(c_3) in the listed channel order).
#pragma once

#include <filesystem>

#include "conetrack/core/options.h"
#include "conetrack/mocap/skeleton.h"

namespace conetrack::mocap {

struct BvhReadOptions {
  // Length of one file unit in mm (> 0). BVH does not record its unit; the
  // shared CMU BVH files are in cm.
  double mm_per_unit = 10.0;

  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h): mm_per_unit
  // Throws InputError "BVH mm_per_unit must be > 0 (got x)".
  void Check() const;
};

// Reads HIERARCHY (ROOT, JOINT, End Site, OFFSET, CHANNELS n with any of
// the six channel names in any order) and MOTION (Frames:, Frame Time:, one
// line of values per frame). fps = 1 / Frame Time, or the whole rate n whose
// 1/n rounds to Frame Time as printed (0.00833333 s: 120 Hz). End Sites become
// joints named "<parent>_end" without channels. Throws InputError(file, line, ...)
// on a missing file, a malformed hierarchy, a non-number, a frame line whose
// value count differs from the channel count, or fewer or more frame lines
// than Frames: says.
Animation ReadBvh(const std::filesystem::path& path, const BvhReadOptions& options = {});

struct BvhWriteOptions {
  // Length of one unit of the written file in mm (> 0), or 0: the skeleton's
  // own unit (Skeleton::mm_per_file_unit; cm for the shared BVH files, the
  // Acclaim unit for an ASF skeleton). Read the file back with the same
  // BvhReadOptions::mm_per_unit.
  double mm_per_unit = 0.0;
  // Digits after the decimal point of positions (file units) and angles (deg).
  int decimals = 6;

  void VisitFields(OptionVisitor& v);  // the fields' table: mm_per_unit, decimals
  // Throws InputError naming the field that is out of range.
  void Check() const;
};

// Writes `animation` as BVH whose forward kinematics equals the animation's
// (to the printed precision). A BVH skeleton is written as it was read (same
// joints, offsets and channels). An ASF skeleton becomes one BVH joint per
// bone, holding that bone's rotation L_j as CHANNELS 3 Zrotation Xrotation
// Yrotation, with OFFSET = the parent bone's direction * length; the root has
// Xposition Yposition Zposition Zrotation Xrotation Yrotation, and each leaf
// bone gets an End Site at its distal end (this is the layout of the shared
// CMU BVH files, README Sec. 2). Throws InputError naming the file when it
// cannot be written, or when an ASF bone other than the root has
// translation or length dofs (not expressible in this layout).
void WriteBvh(const std::filesystem::path& path, const Animation& animation,
              const BvhWriteOptions& options = {});

}  // namespace conetrack::mocap
