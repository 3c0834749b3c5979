// Private helpers of the io module for reading YAML with line-accurate
// errors: every failure is an InputError "<source>:<line>: <context>: <what>".
// yaml-cpp marks are 0-based; the lines reported here are 1-based.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace conetrack::io::internal {

// 1-based line of a node, 0 when the node has no position (e.g. a missing key).
int LineOf(const YAML::Node& node);

// Parses `text` into a document; a syntax error becomes an InputError with the
// line of the error.
YAML::Node LoadYaml(const std::string& text, const std::string& source);

// Reads fields of YAML maps for one source. `context` is the prefix of the
// message, e.g. "part 'left_shin'" (empty for the top level).
class YamlFields {
 public:
  explicit YamlFields(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& context,
                         const std::string& what) const;
  // Fails at `at`, or at `fallback` when `at` has no position.
  [[noreturn]] void Fail(const YAML::Node& at, const YAML::Node& fallback,
                         const std::string& context, const std::string& what) const;

  // `node` must be a map whose keys are all in `allowed`, each given once.
  void CheckMap(const YAML::Node& node, const std::string& context,
                std::initializer_list<std::string_view> allowed) const {
    CheckMap(node, context, std::vector<std::string_view>(allowed));
  }
  void CheckMap(const YAML::Node& node, const std::string& context,
                const std::vector<std::string_view>& allowed) const;
  // `node` (the value of `key` in a map at `parent`) must be a sequence.
  void CheckSequence(const YAML::Node& node, const YAML::Node& parent, const std::string& context,
                     std::string_view key) const;

  // True if `map` has `key` with a non-null value.
  static bool Has(const YAML::Node& map, std::string_view key);

  std::string String(const YAML::Node& map, const std::string& context, std::string_view key) const;
  double Number(const YAML::Node& map, const std::string& context, std::string_view key) const;
  std::optional<double> OptionalNumber(const YAML::Node& map, const std::string& context,
                                       std::string_view key) const;
  bool Bool(const YAML::Node& map, const std::string& context, std::string_view key,
            bool default_value) const;
  // [x, y, z], finite.
  Eigen::Vector3d Vector3(const YAML::Node& map, const std::string& context,
                          std::string_view key) const;
  // A scalar number (the node itself), finite unless `allow_infinite`.
  double NumberValue(const YAML::Node& value, const YAML::Node& parent, const std::string& context,
                     const std::string& what, bool allow_infinite = false) const;

 private:
  YAML::Node Require(const YAML::Node& map, const std::string& context, std::string_view key) const;

  std::string source_;
};

// "a, b, c".
std::string JoinNames(const auto& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

// How a scalar is shown in an error message: 'abc', or a description of a
// non-scalar node ("a list", "a map", "nothing").
std::string Describe(const YAML::Node& node);

}  // namespace conetrack::io::internal
