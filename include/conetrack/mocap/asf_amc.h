// Acclaim ASF skeletons and AMC motions, as the CMU Graphics Lab database
// writes them (shared/data/README.md Sec. 1). The joint model and the
// forward kinematics are in skeleton.h.
//
// ASF sections read: `:units` (mass, ignored; length L: 1 unit = 25.4 / L mm,
// so CMU's 0.45 gives 56.444 mm, and L = 1 if absent; angle deg|rad, deg if
// absent), `:root` (order, axis, position, orientation), `:bonedata`
// (begin/end blocks with id, name, direction, length, axis a b c ORDER, dof
// (any of rx ry rz tx ty tz l), limits, and the optional bodymass/cofmass,
// ignored), `:hierarchy`.
// Other sections (`:version`, `:name`, `:documentation`, ...) are skipped.
// Directions are normalised (CMU writes unit vectors to 6 digits). The three
// `axis` numbers go with the letters of ORDER in turn, and the rotations are
// applied in that order (XYZ: C = Rz(c) Ry(b) Rx(a)).
//
// AMC: optional `:FULLY-SPECIFIED`, `:DEGREES` or `:RADIANS` (default: the
// ASF's angle unit), then per frame a line with the frame number (consecutive)
// and one line `name v1 v2 ...` for every bone with degrees of freedom, its
// values in `dof` order (the root's in `order` order), in any line order.
// Bones without dof have no line. The file does not record its frame rate.
#pragma once

#include <filesystem>

#include "conetrack/core/options.h"
#include "conetrack/mocap/skeleton.h"

namespace conetrack::mocap {

// Reads an ASF. The joints are "root" then the bones, depth first in the
// order :hierarchy lists the children. Throws InputError(file, line, ...)
// on a missing file or malformed input: a non-number, a bone in :hierarchy
// that is not in :bonedata, a bone not connected to the root, a dof/limits
// count mismatch, an unknown keyword.
Skeleton ReadAsf(const std::filesystem::path& path);

struct AmcOptions {
  // Frames per second (> 0): AMC files do not record it. The shared
  // walk30_*/jog30_* files are 30 Hz, the other CMU files 120 Hz.
  double fps = 120.0;

  void VisitFields(OptionVisitor& v);  // the fields' table (core/options.h): fps
  // Throws InputError "AMC options: fps must be finite and > 0 (got x)".
  void Check() const;
};

// Reads the frames of an AMC for `skeleton` (from its ASF). Throws
// InputError(file, line, ...) on a missing file, a bone not in the
// skeleton, a value count that differs from the bone's dof, a non-number, a
// frame missing bones (also a frame truncated at the end of the file),
// non-consecutive frame numbers, or no frames.
Animation ReadAmc(const std::filesystem::path& path, const Skeleton& skeleton,
                  const AmcOptions& options = {});

}  // namespace conetrack::mocap
