// The settings of a tracking run (`conetrack track`, `demo`, `bench`): the
// body model file and the tracker's options, as a configuration file holds
// them (io/options_yaml.h; the grammar in docs/file_formats.md). Its
// defaults are the command's: those of TrackerOptions but for the
// likelihood, which is the learned edge + ridge + flow of the shipped model,
// and the failure detector, which is the shipped trained one (the library's
// defaults are the placeholder edge and the hand-set detector, since the
// library reads no files). Everything else a run chooses is a field of the options
// structs, each default written once, at its member.
#pragma once

#include <string>

#include "conetrack/core/options.h"
#include "conetrack/tracker/tracker.h"

namespace conetrack::tracker {

// The `body` value that takes the ground truth's (or a scene's) own model as
// it is, hands and feet included, where "" leaves them out: a benchmark
// sequence's body is fitted to its subject, so no shipped YAML is it.
inline constexpr const char* kGroundTruthBody = "ground-truth";

struct TrackingSettings {
  TrackingSettings();
  // Body model YAML; "" = the ground truth's model without hands and feet
  // (or the default body for a pose file); kGroundTruthBody = with them.
  std::string body;
  TrackerOptions tracker;
  // The fields' table: body, then TrackerOptions' (core/options.h).
  void VisitFields(OptionVisitor& v);
};

}  // namespace conetrack::tracker
