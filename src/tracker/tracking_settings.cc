#include "conetrack/tracker/tracking_settings.h"

namespace conetrack::tracker {

TrackingSettings::TrackingSettings() {
  tracker.likelihood.cues = {{"edge", 1.0}, {"ridge", 1.0}, {"flow", 1.0}};
  tracker.likelihood.model_path = "default";
  tracker.reinit.detector.model = "default";  // models/failure/default.h5
}

void TrackingSettings::VisitFields(OptionVisitor& v) {
  TextField(v, "body", &body,
            "Body model YAML; \"\" = the ground truth's model without hands and feet; "
            "ground-truth = with them",
            /*allow_empty=*/true);
  tracker.VisitFields(v);
}

}  // namespace conetrack::tracker
