#include "yaml_util.h"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "conetrack/core/error.h"

namespace conetrack::io::internal {

int LineOf(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

YAML::Node LoadYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                     fmt::format("YAML syntax error: {}", e.msg));
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                     fmt::format("cannot parse YAML: {}", e.msg));
  }
}

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return fmt::format("'{}'", node.Scalar());
}

void YamlFields::Fail(const YAML::Node& at, const std::string& context,
                      const std::string& what) const {
  throw InputError(source_, LineOf(at), context.empty() ? what : context + ": " + what);
}

void YamlFields::Fail(const YAML::Node& at, const YAML::Node& fallback, const std::string& context,
                      const std::string& what) const {
  Fail(LineOf(at) > 0 ? at : fallback, context, what);
}

void YamlFields::CheckMap(const YAML::Node& node, const std::string& context,
                          const std::vector<std::string_view>& allowed) const {
  if (!node.IsMap())
    Fail(node, context,
         fmt::format("expected a map with keys {} (got {})", JoinNames(allowed), Describe(node)));
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const YAML::Node& key = kv.first;
    if (!key.IsScalar()) Fail(key, node, context, "a key must be a plain name");
    const std::string& name = key.Scalar();
    bool known = false;
    for (std::string_view a : allowed) known = known || a == name;
    if (!known)
      Fail(key, node, context,
           fmt::format("unknown key '{}' (expected one of: {})", name, JoinNames(allowed)));
    if (!seen.insert(name).second)
      Fail(key, node, context, fmt::format("key '{}' is given twice", name));
  }
}

void YamlFields::CheckSequence(const YAML::Node& node, const YAML::Node& parent,
                               const std::string& context, std::string_view key) const {
  if (!node.IsSequence())
    Fail(node, parent, context, fmt::format("{} must be a list (got {})", key, Describe(node)));
}

bool YamlFields::Has(const YAML::Node& map, std::string_view key) {
  const YAML::Node v = map[std::string(key)];
  return v.IsDefined() && !v.IsNull();
}

YAML::Node YamlFields::Require(const YAML::Node& map, const std::string& context,
                               std::string_view key) const {
  const YAML::Node v = map[std::string(key)];
  if (!v.IsDefined()) Fail(map, context, fmt::format("missing field '{}'", key));
  if (v.IsNull()) Fail(v, map, context, fmt::format("field '{}' has no value", key));
  return v;
}

std::string YamlFields::String(const YAML::Node& map, const std::string& context,
                               std::string_view key) const {
  const YAML::Node v = Require(map, context, key);
  if (!v.IsScalar() || v.Scalar().empty())
    Fail(v, map, context, fmt::format("{} must be a name (got {})", key, Describe(v)));
  return v.Scalar();
}

double YamlFields::NumberValue(const YAML::Node& value, const YAML::Node& parent,
                               const std::string& context, const std::string& what,
                               bool allow_infinite) const {
  double x = 0.0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, x))
    Fail(value, parent, context,
         fmt::format("{} must be a number (got {})", what, Describe(value)));
  if (std::isnan(x) || (!allow_infinite && std::isinf(x)))
    Fail(value, parent, context,
         fmt::format("{} must be a finite number (got {})", what, Describe(value)));
  return x;
}

double YamlFields::Number(const YAML::Node& map, const std::string& context,
                          std::string_view key) const {
  return NumberValue(Require(map, context, key), map, context, std::string(key));
}

std::optional<double> YamlFields::OptionalNumber(const YAML::Node& map, const std::string& context,
                                                 std::string_view key) const {
  if (!Has(map, key)) return std::nullopt;
  return NumberValue(map[std::string(key)], map, context, std::string(key), true);
}

bool YamlFields::Bool(const YAML::Node& map, const std::string& context, std::string_view key,
                      bool default_value) const {
  if (!Has(map, key)) return default_value;
  const YAML::Node v = map[std::string(key)];
  bool b = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b))
    Fail(v, map, context, fmt::format("{} must be true or false (got {})", key, Describe(v)));
  return b;
}

Eigen::Vector3d YamlFields::Vector3(const YAML::Node& map, const std::string& context,
                                    std::string_view key) const {
  const YAML::Node v = Require(map, context, key);
  if (!v.IsSequence() || v.size() != 3)
    Fail(v, map, context,
         fmt::format("{} must be a list of 3 numbers [x, y, z] (got {})", key,
                     v.IsSequence() ? fmt::format("{} values", v.size()) : Describe(v)));
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = NumberValue(v[i], v, context, fmt::format("{}[{}]", key, i));
  return out;
}

}  // namespace conetrack::io::internal
