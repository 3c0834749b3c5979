#include "conetrack/io/pose_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "conetrack/core/error.h"
#include "conetrack/core/math.h"
#include "file_util.h"
#include "yaml_util.h"

namespace conetrack::io {
namespace {

using internal::FormatNumber;

struct NamedValue {
  std::string name;
  double value = 0.0;
  int line = 0;
};

std::vector<std::string> DofNames(const body::BodyModel& model) {
  std::vector<std::string> names;
  for (const body::Dof& d : model.dofs()) names.push_back(d.name);
  return names;
}

bool IsAngle(const body::Dof& dof) { return dof.type != body::DofType::kPrismatic; }

AngleUnit ParseUnits(const std::string& units, const std::string& source, int line) {
  if (units == "radians") return AngleUnit::kRadians;
  if (units == "degrees") return AngleUnit::kDegrees;
  throw InputError(source, line, fmt::format("units must be radians or degrees (got '{}')", units));
}

body::BodyPose BuildPose(const std::vector<NamedValue>& values, AngleUnit units,
                         const std::string& source, std::shared_ptr<const body::BodyModel> model) {
  body::BodyPose pose(model);
  for (const NamedValue& v : values) {
    const int i = model->DofIndex(v.name);
    if (i < 0)
      throw InputError(source, v.line,
                       fmt::format("unknown DOF '{}' (the model '{}' has: {})", v.name,
                                   model->name(), internal::JoinNames(DofNames(*model))));
    const bool degrees = units == AngleUnit::kDegrees && IsAngle(model->dof(i));
    pose.mutable_values()[i] = degrees ? DegToRad(v.value) : v.value;
  }
  return pose;
}

body::BodyPose ParseYaml(const std::string& text, const std::string& source,
                         std::shared_ptr<const body::BodyModel> model) {
  const internal::YamlFields f(source);
  const YAML::Node root = internal::LoadYaml(text, source);
  if (!root.IsDefined() || root.IsNull())
    throw InputError(source, 0, "the pose file is empty (expected units and pose)");
  f.CheckMap(root, "", {"units", "pose"});
  const AngleUnit units =
      ParseUnits(f.String(root, "", "units"), source, internal::LineOf(root["units"]));
  const YAML::Node pose = root["pose"];
  if (!pose.IsDefined()) f.Fail(root, "", "missing field 'pose' (a map from DOF name to value)");
  if (!pose.IsMap())
    f.Fail(pose, root, "",
           fmt::format("pose must be a map from DOF name to value (got {})",
                       internal::Describe(pose)));
  std::vector<NamedValue> values;
  std::set<std::string> seen;
  for (const auto& kv : pose) {
    if (!kv.first.IsScalar()) f.Fail(kv.first, pose, "pose", "a key must be a DOF name");
    const std::string name = kv.first.Scalar();
    if (!seen.insert(name).second)
      f.Fail(kv.first, pose, "pose", fmt::format("DOF '{}' is given twice", name));
    values.push_back({name, f.NumberValue(kv.second, pose, "pose", fmt::format("DOF '{}'", name)),
                      internal::LineOf(kv.first)});
  }
  return BuildPose(values, units, source, std::move(model));
}

// Line of the n-th (0-based) occurrence of "key" in JSON text.
int LineOfJsonKey(const std::string& text, const std::string& key, int occurrence = 0) {
  const std::string needle = nlohmann::json(key).dump();
  size_t pos = text.find(needle);
  for (int k = 0; k < occurrence && pos != std::string::npos; ++k) pos = text.find(needle, pos + 1);
  if (pos == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

body::BodyPose ParseJson(const std::string& text, const std::string& source,
                         std::shared_ptr<const body::BodyModel> model) {
  using Json = nlohmann::json;
  std::vector<std::set<std::string>> open_objects;
  Json doc;
  try {
    doc = Json::parse(text, [&](int, Json::parse_event_t event, Json& parsed) {
      if (event == Json::parse_event_t::object_start) open_objects.emplace_back();
      if (event == Json::parse_event_t::object_end && !open_objects.empty())
        open_objects.pop_back();
      if (event == Json::parse_event_t::key && !open_objects.empty()) {
        const std::string key = parsed.get<std::string>();
        if (!open_objects.back().insert(key).second)
          throw InputError(source, LineOfJsonKey(text, key, 1),
                           fmt::format("key '{}' is given twice", key));
      }
      return true;
    });
  } catch (const Json::parse_error& e) {
    const int line = 1 + static_cast<int>(std::count(
                             text.begin(), text.begin() + std::min(e.byte, text.size()), '\n'));
    // nlohmann's text: "[json.exception.parse_error.101] parse error at line L, column C: <what>".
    const std::string what = e.what();
    const size_t colon = what.find(": ", what.find("parse error"));
    throw InputError(source, line,
                     fmt::format("JSON syntax error: {}",
                                 colon == std::string::npos ? what : what.substr(colon + 2)));
  }
  if (!doc.is_object())
    throw InputError(source, 1, "expected a JSON object with keys units and pose");
  for (const auto& [key, value] : doc.items())
    if (key != "units" && key != "pose")
      throw InputError(source, LineOfJsonKey(text, key),
                       fmt::format("unknown key '{}' (expected one of: units, pose)", key));
  if (!doc.contains("units") || !doc["units"].is_string())
    throw InputError(source, LineOfJsonKey(text, "units"),
                     "field 'units' must be given as \"radians\" or \"degrees\"");
  const AngleUnit units =
      ParseUnits(doc["units"].get<std::string>(), source, LineOfJsonKey(text, "units"));
  if (!doc.contains("pose") || !doc["pose"].is_object())
    throw InputError(source, LineOfJsonKey(text, "pose"),
                     "field 'pose' must be an object from DOF name to value");
  std::vector<NamedValue> values;
  for (const auto& [name, value] : doc["pose"].items()) {
    const int line = LineOfJsonKey(text, name);
    if (!value.is_number())
      throw InputError(source, line,
                       fmt::format("pose: DOF '{}' must be a number (got {})", name, value.dump()));
    const double x = value.get<double>();
    if (!std::isfinite(x))
      throw InputError(source, line, fmt::format("pose: DOF '{}' must be finite", name));
    values.push_back({name, x, line});
  }
  return BuildPose(values, units, source, std::move(model));
}

}  // namespace

PoseFormat PoseFormatForPath(const std::filesystem::path& path) {
  const std::string ext = internal::LowerExtension(path);
  if (ext == ".yaml" || ext == ".yml") return PoseFormat::kYaml;
  if (ext == ".json") return PoseFormat::kJson;
  throw InputError(path.string(), 0,
                   fmt::format("unknown pose file extension '{}' (use .yaml, .yml or .json)", ext));
}

body::BodyPose ParsePose(const std::string& text, PoseFormat format, const std::string& source_name,
                         std::shared_ptr<const body::BodyModel> model) {
  CONETRACK_CHECK(model != nullptr, "ParsePose needs a body model");
  return format == PoseFormat::kYaml ? ParseYaml(text, source_name, std::move(model))
                                     : ParseJson(text, source_name, std::move(model));
}

body::BodyPose ReadPose(const std::filesystem::path& path,
                        std::shared_ptr<const body::BodyModel> model) {
  const PoseFormat format = PoseFormatForPath(path);
  return ParsePose(internal::ReadTextFile(path, "pose file"), format, path.string(),
                   std::move(model));
}

std::string PoseToText(const body::BodyPose& pose, PoseFormat format, AngleUnit units) {
  const body::BodyModel& model = pose.model();
  const bool degrees = units == AngleUnit::kDegrees;
  const auto value = [&](int i) {
    const double v = pose.values()[i];
    return degrees && IsAngle(model.dof(i)) ? RadToDeg(v) : v;
  };
  const char* units_name = degrees ? "degrees" : "radians";
  if (format == PoseFormat::kJson) {
    nlohmann::ordered_json doc;
    doc["units"] = units_name;
    doc["pose"] = nlohmann::ordered_json::object();
    for (int i = 0; i < model.NumDofs(); ++i) doc["pose"][model.dof(i).name] = value(i);
    return doc.dump(2) + "\n";
  }
  std::string out =
      fmt::format("# conetrack pose of body model '{}' (prismatic DOFs in mm)\n", model.name());
  out += fmt::format("units: {}\npose:\n", units_name);
  for (int i = 0; i < model.NumDofs(); ++i)
    out +=
        fmt::format("  {}: {}\n", nlohmann::json(model.dof(i).name).dump(), FormatNumber(value(i)));
  return out;
}

void WritePose(const std::filesystem::path& path, const body::BodyPose& pose, AngleUnit units) {
  internal::WriteTextFile(path, PoseToText(pose, PoseFormatForPath(path), units));
}

}  // namespace conetrack::io
