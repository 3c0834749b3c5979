#include "conetrack/io/body_model_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "conetrack/core/error.h"
#include "file_util.h"
#include "yaml_util.h"

namespace conetrack::io {
namespace {

using internal::FormatNumber;
using internal::JoinNames;
using internal::LineOf;
using internal::YamlFields;

// Where the file defines each named thing, to attach a line to errors that
// BodyModel::Create raises.
struct DefinitionLines {
  std::map<std::string, int> parts, dofs, joints;
};

// Vectors within 1e-12 of unit length are kept bit for bit (see the header).
Eigen::Vector3d Normalised(const Eigen::Vector3d& v) {
  const double n = v.norm();
  if (std::abs(n - 1.0) <= 1e-12) return v;
  return v / n;
}

std::string NameList(const YAML::Node& items) {
  std::vector<std::string> names;
  for (const auto& item : items)
    if (item.IsMap() && item["name"].IsDefined() && item["name"].IsScalar())
      names.push_back(item["name"].Scalar());
  return JoinNames(names);
}

// "part 'torso'" when the item has a name, else "part #3".
std::string ItemContext(const YAML::Node& item, std::string_view kind, size_t index) {
  if (item.IsMap()) {
    const YAML::Node name = item["name"];
    if (name.IsDefined() && name.IsScalar() && !name.Scalar().empty())
      return fmt::format("{} '{}'", kind, name.Scalar());
  }
  return fmt::format("{} #{}", kind, index + 1);
}

double PositiveMm(const YamlFields& f, const YAML::Node& map, const std::string& context,
                  std::string_view key) {
  const double x = f.Number(map, context, key);
  if (!(x > 0))
    f.Fail(map[std::string(key)], map, context,
           fmt::format("{} must be > 0 mm (got {})", key, FormatNumber(x)));
  return x;
}

Eigen::Vector3d NonZeroDirection(const YamlFields& f, const YAML::Node& map,
                                 const std::string& context, std::string_view key) {
  const Eigen::Vector3d v = f.Vector3(map, context, key);
  if (v.norm() == 0.0)
    f.Fail(map[std::string(key)], map, context, fmt::format("{} must not be the zero vector", key));
  return Normalised(v);
}

Eigen::Vector3d ParseAxis(const YamlFields& f, const YAML::Node& dof, const std::string& context) {
  const YAML::Node axis = dof["axis"];
  if (!axis.IsDefined()) f.Fail(dof, context, "missing field 'axis'");
  if (axis.IsSequence()) return NonZeroDirection(f, dof, context, "axis");
  if (axis.IsScalar()) {
    std::string s = axis.Scalar();
    double sign = 1.0;
    if (!s.empty() && (s[0] == '-' || s[0] == '+')) {
      sign = s[0] == '-' ? -1.0 : 1.0;
      s = s.substr(1);
    }
    if (s == "x") return sign * Eigen::Vector3d::UnitX();
    if (s == "y") return sign * Eigen::Vector3d::UnitY();
    if (s == "z") return sign * Eigen::Vector3d::UnitZ();
  }
  f.Fail(axis, dof, context,
         fmt::format("axis must be x, y, z, -x, -y, -z or [x, y, z] (got {})",
                     internal::Describe(axis)));
}

body::DofType ParseDofType(const YamlFields& f, const YAML::Node& dof, const std::string& context) {
  if (!YamlFields::Has(dof, "type")) return body::DofType::kRevolute;
  const std::string type = f.String(dof, context, "type");
  if (type == "revolute") return body::DofType::kRevolute;
  if (type == "prismatic") return body::DofType::kPrismatic;
  if (type == "rotation_vector") return body::DofType::kRotationVector;
  f.Fail(dof["type"], dof, context,
         fmt::format("type must be revolute, prismatic or rotation_vector (got '{}')", type));
}

void ParseDofs(const YamlFields& f, const YAML::Node& part_node, const std::string& part_context,
               body::Part* part, body::BodyModel::Spec* spec, DefinitionLines* lines) {
  if (!YamlFields::Has(part_node, "dofs")) return;
  const YAML::Node dofs = part_node["dofs"];
  f.CheckSequence(dofs, part_node, part_context, "dofs");
  for (size_t k = 0; k < dofs.size(); ++k) {
    const YAML::Node d = dofs[k];
    const std::string anonymous =
        d.IsMap() && YamlFields::Has(d, "name")
            ? ItemContext(d, "DOF", k)
            : fmt::format("{}: {}", part_context, ItemContext(d, "DOF", k));
    f.CheckMap(d, anonymous, {"name", "type", "axis", "min", "max"});
    body::Dof dof;
    dof.name = f.String(d, anonymous, "name");
    const std::string context = fmt::format("DOF '{}'", dof.name);
    if (const auto it = lines->dofs.find(dof.name); it != lines->dofs.end())
      f.Fail(d["name"], d, "",
             fmt::format("DOF name '{}' is used twice (first at line {})", dof.name, it->second));
    lines->dofs[dof.name] = LineOf(d);
    dof.type = ParseDofType(f, d, context);
    dof.axis = ParseAxis(f, d, context);
    if (const auto min = f.OptionalNumber(d, context, "min")) dof.min = *min;
    if (const auto max = f.OptionalNumber(d, context, "max")) dof.max = *max;
    if (dof.min > dof.max)
      f.Fail(d["min"], d, context,
             fmt::format("min must be <= max (got min {}, max {})", FormatNumber(dof.min),
                         FormatNumber(dof.max)));
    part->dofs.push_back(static_cast<int>(spec->dofs.size()));
    spec->dofs.push_back(std::move(dof));
  }
}

void ParseParts(const YamlFields& f, const YAML::Node& root, body::BodyModel::Spec* spec,
                DefinitionLines* lines) {
  const YAML::Node parts = root["parts"];
  if (!parts.IsDefined()) f.Fail(root, "", "missing field 'parts'");
  f.CheckSequence(parts, root, "", "parts");
  if (parts.size() == 0) f.Fail(parts, root, "", "parts must list at least one part");
  std::map<std::string, int> index;
  for (size_t i = 0; i < parts.size(); ++i) {
    const YAML::Node p = parts[i];
    const std::string anonymous = ItemContext(p, "part", i);
    f.CheckMap(p, anonymous,
               {"name", "parent", "offset", "direction", "length", "radius_proximal",
                "radius_distal", "optional", "dofs"});
    body::Part part;
    part.name = f.String(p, anonymous, "name");
    const std::string context = fmt::format("part '{}'", part.name);
    if (const auto it = lines->parts.find(part.name); it != lines->parts.end())
      f.Fail(p["name"], p, "",
             fmt::format("part name '{}' is used twice (first at line {})", part.name, it->second));
    lines->parts[part.name] = LineOf(p);

    if (YamlFields::Has(p, "parent")) {
      const std::string parent = f.String(p, context, "parent");
      if (i == 0)
        f.Fail(
            p["parent"], p, context,
            fmt::format("the first part is the root and has no parent (got parent '{}')", parent));
      const auto it = index.find(parent);
      if (it == index.end()) {
        bool listed_later = false;
        for (size_t j = i; j < parts.size(); ++j) {
          const YAML::Node name = parts[j].IsMap() ? parts[j]["name"] : YAML::Node();
          listed_later =
              listed_later || (name.IsDefined() && name.IsScalar() && name.Scalar() == parent);
        }
        f.Fail(p["parent"], p, context,
               listed_later
                   ? fmt::format("parent '{}' must be listed before '{}'", parent, part.name)
                   : fmt::format("unknown parent part '{}' (the model has: {})", parent,
                                 NameList(parts)));
      }
      part.parent = it->second;
    } else if (i > 0) {
      f.Fail(p, context, "missing field 'parent' (only the first part, the root, has none)");
    }
    part.offset = f.Vector3(p, context, "offset");
    part.direction = NonZeroDirection(f, p, context, "direction");
    part.length = PositiveMm(f, p, context, "length");
    part.radius_proximal = PositiveMm(f, p, context, "radius_proximal");
    part.radius_distal = PositiveMm(f, p, context, "radius_distal");
    part.optional = f.Bool(p, context, "optional", false);
    ParseDofs(f, p, context, &part, spec, lines);
    index[part.name] = static_cast<int>(i);
    spec->parts.push_back(std::move(part));
  }
}

void ParseJoints(const YamlFields& f, const YAML::Node& root, body::BodyModel::Spec* spec,
                 DefinitionLines* lines) {
  const YAML::Node joints = root["joints"];
  if (!joints.IsDefined()) f.Fail(root, "", "missing field 'joints'");
  f.CheckSequence(joints, root, "", "joints");
  for (size_t k = 0; k < joints.size(); ++k) {
    const YAML::Node j = joints[k];
    const std::string anonymous = ItemContext(j, "joint", k);
    f.CheckMap(j, anonymous, {"name", "part", "at"});
    body::NamedJoint joint;
    joint.name = f.String(j, anonymous, "name");
    const std::string context = fmt::format("joint '{}'", joint.name);
    if (std::find(body::kJointNames.begin(), body::kJointNames.end(), joint.name) ==
        body::kJointNames.end())
      f.Fail(j["name"], j, "",
             fmt::format("unknown joint '{}' (expected one of the 15 HumanEva joints: {})",
                         joint.name, JoinNames(body::kJointNames)));
    if (const auto it = lines->joints.find(joint.name); it != lines->joints.end())
      f.Fail(j["name"], j, "",
             fmt::format("joint '{}' is given twice (first at line {})", joint.name, it->second));
    lines->joints[joint.name] = LineOf(j);

    const std::string part_name = f.String(j, context, "part");
    const auto part = std::find_if(spec->parts.begin(), spec->parts.end(),
                                   [&](const body::Part& p) { return p.name == part_name; });
    if (part == spec->parts.end())
      f.Fail(
          j["part"], j, context,
          fmt::format("unknown part '{}' (the model has: {})", part_name, NameList(root["parts"])));
    joint.part = static_cast<int>(part - spec->parts.begin());

    const YAML::Node at = j["at"];
    if (!at.IsDefined()) f.Fail(j, context, "missing field 'at'");
    if (at.IsSequence()) {
      joint.in_part = f.Vector3(j, context, "at");
    } else if (at.IsScalar() && at.Scalar() == "proximal") {
      joint.in_part = Eigen::Vector3d::Zero();
    } else if (at.IsScalar() && at.Scalar() == "distal") {
      joint.in_part = part->direction * part->length;
    } else {
      f.Fail(
          at, j, context,
          fmt::format("at must be proximal, distal or [x, y, z] (got {})", internal::Describe(at)));
    }
    spec->joints.push_back(std::move(joint));
  }
  for (std::string_view name : body::kJointNames)
    if (!lines->joints.count(std::string(name)))
      f.Fail(joints, root, "",
             fmt::format("joint '{}' is missing (joints must name all 15 HumanEva joints: {})",
                         name, JoinNames(body::kJointNames)));
}

// The line of the part, DOF or joint that a BodyModel::Create message names
// first ("part 'x'", "DOF name 'x'", "joint 'x'").
int LineOfMessage(const std::string& message, const DefinitionLines& lines) {
  const std::pair<const char*, const std::map<std::string, int>*> kinds[] = {
      {"part", &lines.parts}, {"DOF", &lines.dofs}, {"joint", &lines.joints}};
  size_t best = std::string::npos;
  int line = 0;
  for (const auto& [kind, table] : kinds) {
    for (const std::string& prefix : {std::string(kind) + " '", std::string(kind) + " name '"}) {
      const size_t pos = message.find(prefix);
      if (pos == std::string::npos || pos >= best) continue;
      const size_t start = pos + prefix.size(), end = message.find('\'', start);
      if (end == std::string::npos) continue;
      const auto it = table->find(message.substr(start, end - start));
      if (it == table->end()) continue;
      best = pos;
      line = it->second;
    }
  }
  return line;
}

// A YAML plain scalar when that is safe, else a double-quoted string.
std::string Quote(const std::string& s) {
  static const std::set<std::string> kReserved = {
      "null", "Null", "NULL", "true", "True", "TRUE", "false", "False", "FALSE",
      "yes",  "Yes",  "YES",  "no",   "No",   "NO",   "on",    "On",    "ON",
      "off",  "Off",  "OFF",  "y",    "Y",    "n",    "N",     "~"};
  const auto plain_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
  };
  const bool plain = !s.empty() &&
                     (std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_') &&
                     std::all_of(s.begin(), s.end(), plain_char) && !kReserved.count(s);
  if (plain) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string Vec(const Eigen::Vector3d& v) {
  return fmt::format("[{}, {}, {}]", FormatNumber(v.x()), FormatNumber(v.y()), FormatNumber(v.z()));
}

std::string AxisText(const Eigen::Vector3d& axis) {
  static const std::pair<const char*, Eigen::Vector3d> kNamed[] = {
      {"x", Eigen::Vector3d::UnitX()},   {"y", Eigen::Vector3d::UnitY()},
      {"z", Eigen::Vector3d::UnitZ()},   {"-x", -Eigen::Vector3d::UnitX()},
      {"-y", -Eigen::Vector3d::UnitY()}, {"-z", -Eigen::Vector3d::UnitZ()}};
  for (const auto& [name, v] : kNamed)
    if (axis == v) return name;
  return Vec(axis);
}

}  // namespace

void BodyModelReadOptions::VisitFields(OptionVisitor& v) {
  v.Number("height_mm", &height_mm, Range::AtLeast(0).Note("0 keeps the file's size"),
           "Scale the model to this standing height (mm, optional parts included); 0 keeps the "
           "file's size");
  BoolField(v, "optional_parts", &optional_parts,
            "Keep the optional parts (hands, feet) of the file");
}

// "height_mm must be finite and >= 0 (0 keeps the file's size; got x)".
void BodyModelReadOptions::Check() const { CheckFieldsOf(*this); }

body::BodyModel ParseBodyModelYaml(const std::string& text, const std::string& source_name) {
  const YamlFields f(source_name);
  const YAML::Node root = internal::LoadYaml(text, source_name);
  if (!root.IsDefined() || root.IsNull())
    throw InputError(source_name, 0, "the body model file is empty (expected name, parts, joints)");
  f.CheckMap(root, "", {"name", "parts", "joints"});
  body::BodyModel::Spec spec;
  spec.name = f.String(root, "", "name");
  DefinitionLines lines;
  ParseParts(f, root, &spec, &lines);
  ParseJoints(f, root, &spec, &lines);
  try {
    return body::BodyModel::Create(std::move(spec));
  } catch (const InputError& e) {
    throw WithFile(e, source_name, LineOfMessage(e.message(), lines));
  }
}

body::BodyModel ReadBodyModel(const std::filesystem::path& path,
                              const BodyModelReadOptions& options) {
  options.Check();
  const std::string source = path.string();
  body::BodyModel model =
      ParseBodyModelYaml(internal::ReadTextFile(path, "body model file"), source);
  try {
    if (options.height_mm > 0) model = model.ScaledToHeight(options.height_mm);
    if (!options.optional_parts) model = model.WithoutOptionalParts();
  } catch (const InputError& e) {
    throw WithFile(e, source);
  }
  return model;
}

std::string BodyModelToYaml(const body::BodyModel& model) {
  std::string out =
      "# conetrack body model (mm, radians); format: include/conetrack/io/body_model_io.h\n";
  out += fmt::format("name: {}\nparts:\n", Quote(model.name()));
  for (const body::Part& p : model.parts()) {
    out += fmt::format("  - name: {}\n", Quote(p.name));
    if (p.parent >= 0) out += fmt::format("    parent: {}\n", Quote(model.part(p.parent).name));
    out += fmt::format("    offset: {}\n", Vec(p.offset));
    out += fmt::format("    direction: {}\n", Vec(p.direction));
    out += fmt::format("    length: {}\n", FormatNumber(p.length));
    out += fmt::format("    radius_proximal: {}\n", FormatNumber(p.radius_proximal));
    out += fmt::format("    radius_distal: {}\n", FormatNumber(p.radius_distal));
    if (p.optional) out += "    optional: true\n";
    if (p.dofs.empty()) continue;
    out += "    dofs:\n";
    for (int j : p.dofs) {
      const body::Dof& d = model.dof(j);
      out += fmt::format("      - {{name: {}", Quote(d.name));
      if (d.type == body::DofType::kPrismatic) out += ", type: prismatic";
      if (d.type == body::DofType::kRotationVector) out += ", type: rotation_vector";
      out += fmt::format(", axis: {}", AxisText(d.axis));
      if (std::isfinite(d.min)) out += fmt::format(", min: {}", FormatNumber(d.min));
      if (std::isfinite(d.max)) out += fmt::format(", max: {}", FormatNumber(d.max));
      out += "}\n";
    }
  }
  out += "joints:\n";
  for (const body::NamedJoint& j : model.joints()) {
    const body::Part& p = model.part(j.part);
    std::string at = Vec(j.in_part);
    if (j.in_part == Eigen::Vector3d::Zero()) at = "proximal";
    if (j.in_part == p.direction * p.length) at = "distal";
    out += fmt::format("  - {{name: {}, part: {}, at: {}}}\n", Quote(j.name), Quote(p.name), at);
  }
  return out;
}

}  // namespace conetrack::io
