#include "conetrack/tracker/ground_contact.h"

#include <fmt/format.h>

#include <algorithm>

#include "conetrack/body/body_model.h"
#include "conetrack/core/error.h"

namespace conetrack::tracker {

void GroundContactOptions::VisitFields(OptionVisitor& v) {
  BoolField(v, "enabled", &enabled,
            "Keep the lower ankle near the floor (a prior factor against sliding along the line "
            "of sight)");
  v.Text(
      "floor_mm",
      "World z of the ankles' contact level (mm), or 'start': the start pose's lower ankle",
      [this] { return std::isnan(floor_mm) ? std::string("start") : NumberText(floor_mm); },
      [this](const std::string& text) {
        if (text == "start") {
          floor_mm = std::numeric_limits<double>::quiet_NaN();
          return;
        }
        const double value = ParseNumber(text, "ground.floor_mm ('start' or mm)");
        if (!std::isfinite(value))
          throw InputError(fmt::format(
              "ground.floor_mm must be 'start' or a finite number of mm (got '{}')", text));
        floor_mm = value;
      });
  v.Number("sigma_above_mm", &sigma_above_mm, Range::Above(0),
           "Spread of the lower ankle's height above the floor (mm)");
  v.Number("sigma_below_mm", &sigma_below_mm, Range::Above(0),
           "Spread of its depth below the floor (mm)");
}

void GroundContactOptions::Check() const { CheckFieldsOf(*this, "ground"); }

double LowestAnkleZ(const body::Joints3d& joints) {
  static const int left = body::JointIndex("left_ankle");
  static const int right = body::JointIndex("right_ankle");
  return std::min(joints(2, left), joints(2, right));
}

double GroundLogFactor(const body::Joints3d& joints, double floor_mm,
                       const GroundContactOptions& options) {
  if (!options.enabled) return 0.0;
  const double h = LowestAnkleZ(joints) - floor_mm;
  const double sigma = h >= 0 ? options.sigma_above_mm : options.sigma_below_mm;
  return -0.5 * (h / sigma) * (h / sigma);
}

}  // namespace conetrack::tracker
