#include "conetrack/io/options_yaml.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <string_view>

#include "conetrack/core/error.h"
#include "conetrack/io/results.h"
#include "file_util.h"
#include "yaml_util.h"

namespace conetrack::io {
namespace {

using internal::Describe;
using internal::YamlFields;

std::string Join(const std::string& prefix, std::string_view name) {
  return prefix.empty() ? std::string(name) : prefix + "." + std::string(name);
}

// The keys of one level of a table (a Section's own fields, not deeper).
class KeyLister final : public OptionVisitor {
 public:
  std::vector<std::string> keys;
  bool has_sections = false;
  void Number(std::string_view n, double*, const Range&, std::string_view,
              std::string_view) override {
    keys.emplace_back(n);
  }
  void Integer(std::string_view n, int*, const Range&, std::string_view,
               std::string_view) override {
    keys.emplace_back(n);
  }
  void Seed(std::string_view n, uint64_t*, std::string_view) override { keys.emplace_back(n); }
  void Numbers(std::string_view n, std::vector<double>*, const Range&, std::string_view) override {
    keys.emplace_back(n);
  }
  void Text(std::string_view n, std::string_view, const std::function<std::string()>&,
            const std::function<void(const std::string&)>&, bool) override {
    keys.emplace_back(n);
  }
  void Section(std::string_view n, std::string_view, const OptionFields&,
               std::string_view) override {
    keys.emplace_back(n);
    has_sections = true;
  }
};

// Reads one map: `node` at `path` ("" for the top level); range errors name
// the field by its path below the innermost checked struct (`relative`) with
// that struct's `context`.
class YamlReader final : public OptionVisitor {
 public:
  YamlReader(const YamlFields& yaml, YAML::Node node, std::string path, std::string relative,
             std::string context, const OptionsYamlRules* rules)
      : yaml_(yaml),
        node_(std::move(node)),
        path_(std::move(path)),
        relative_(std::move(relative)),
        context_(std::move(context)),
        rules_(rules) {}

  void Read(const OptionFields& fields) {
    if (!node_.IsDefined() || node_.IsNull()) return;  // nothing given changes nothing
    KeyLister lister;
    fields(lister);
    std::vector<std::string_view> allowed(lister.keys.begin(), lister.keys.end());
    if (rules_) {
      RejectInputs();
      for (const std::string& k : rules_->skip) allowed.push_back(k);
    }
    yaml_.CheckMap(node_, path_, allowed);
    fields(*this);
  }

  void Number(std::string_view name, double* value, const Range& range, std::string_view,
              std::string_view label) override {
    const YAML::Node v = Given(name);
    if (!v) return;
    const double x = yaml_.NumberValue(v, node_, path_, std::string(name), range.allow_infinite);
    CheckRange(v, x, range, false, name, label);
    *value = x;
    After(v);
  }
  void Integer(std::string_view name, int* value, const Range& range, std::string_view,
               std::string_view label) override {
    const YAML::Node v = Given(name);
    if (!v) return;
    const double x = yaml_.NumberValue(v, node_, path_, std::string(name));
    if (x != std::floor(x) || std::abs(x) > std::numeric_limits<int>::max())
      Fail(v, fmt::format("{} must be a whole number (got {})", name, Describe(v)));
    CheckRange(v, x, range, true, name, label);
    *value = static_cast<int>(x);
    After(v);
  }
  void Seed(std::string_view name, uint64_t* value, std::string_view) override {
    const YAML::Node v = Given(name);
    if (!v) return;
    try {
      *value = ParseSeed(v.IsScalar() ? v.Scalar() : std::string(), name);
    } catch (const InputError&) {
      Fail(v, fmt::format("{} must be a whole number >= 0 (got {})", name, Describe(v)));
    }
    After(v);
  }
  void Numbers(std::string_view name, std::vector<double>* value, const Range& each,
               std::string_view) override {
    const YAML::Node v = Given(name);
    if (!v) return;
    yaml_.CheckSequence(v, node_, path_, name);
    std::vector<double> read;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string what = fmt::format("{}[{}]", name, i);
      const double x = yaml_.NumberValue(v[i], v, path_, what, each.allow_infinite);
      CheckRange(v[i], x, each, false, what, {});
      read.push_back(x);
    }
    *value = std::move(read);
    After(v);
  }
  void Text(std::string_view name, std::string_view, const std::function<std::string()>&,
            const std::function<void(const std::string&)>& set, bool allow_empty) override {
    const YAML::Node v = Given(name);
    if (!v) return;
    const std::string text = TextOf(v, name, allow_empty);
    try {
      set(text);
    } catch (const InputError& e) {
      Fail(v, e.message());
    }
    After(v);
  }
  void Section(std::string_view name, std::string_view, const OptionFields& fields,
               std::string_view context) override {
    const YAML::Node v = Given(name);
    if (!v) return;
    const bool checked = !context.empty();
    YamlReader(yaml_, v, Join(path_, name), checked ? "" : Join(relative_, name),
               checked ? std::string(context) : context_, nullptr)
        .Read(fields);
    After(v);
  }

 private:
  YAML::Node Given(std::string_view name) const {
    const YAML::Node v = node_[std::string(name)];
    return v.IsDefined() ? v : YAML::Node(YAML::NodeType::Undefined);
  }

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& what) const {
    yaml_.Fail(at, node_, path_, what);
  }

  void CheckRange(const YAML::Node& at, double x, const Range& range, bool integer,
                  std::string_view name, std::string_view label) const {
    if (range.Contains(x)) return;
    const std::string field = label.empty() ? Join(relative_, name) : std::string(label);
    yaml_.Fail(at, node_, "", RangeError(context_, field, range, integer, x));
  }

  // A scalar, or a list of scalars joined with commas.
  std::string TextOf(const YAML::Node& v, std::string_view name, bool allow_empty) const {
    std::string text;
    if (v.IsSequence()) {
      for (const YAML::Node& item : v) {
        if (!item.IsScalar())
          yaml_.Fail(item, v, path_,
                     fmt::format("{} must be a list of names (got {})", name, Describe(item)));
        {
          if (!text.empty()) text += ',';
          text += item.Scalar();
        }
      }
    } else if (v.IsScalar()) {
      text = v.Scalar();
    } else if (!v.IsNull() || !allow_empty) {
      yaml_.Fail(v, node_, path_, fmt::format("{} must be text (got {})", name, Describe(v)));
    }
    if (text.empty() && !allow_empty)
      yaml_.Fail(v, node_, path_, fmt::format("{} must not be empty", name));
    return text;
  }

  void RejectInputs() const {
    if (!node_.IsMap()) return;
    for (const std::string& key : rules_->reject)
      if (node_[key].IsDefined())
        yaml_.Fail(node_[key], node_, path_, fmt::format("'{}' {}", key, rules_->reject_why));
  }

  // The caller's rule after a top-level key, reported at its line.
  void After(const YAML::Node& at) const {
    if (!rules_ || !rules_->after_each_key) return;
    try {
      rules_->after_each_key();
    } catch (const InputError& e) {
      yaml_.Fail(at, node_, "", e.message());
    }
  }

  const YamlFields& yaml_;
  YAML::Node node_;
  std::string path_, relative_, context_;
  const OptionsYamlRules* rules_;  // the top level's only
};

class YamlWriter final : public OptionVisitor {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}
  void Number(std::string_view name, double* value, const Range&, std::string_view,
              std::string_view) override {
    Key(name) << NumberText(*value);
  }
  void Integer(std::string_view name, int* value, const Range&, std::string_view,
               std::string_view) override {
    Key(name) << *value;
  }
  void Seed(std::string_view name, uint64_t* value, std::string_view) override {
    Key(name) << *value;
  }
  void Numbers(std::string_view name, std::vector<double>* value, const Range&,
               std::string_view) override {
    Key(name) << YAML::Flow << YAML::BeginSeq;
    for (double x : *value) out_ << NumberText(x);
    out_ << YAML::EndSeq;
  }
  void Text(std::string_view name, std::string_view, const std::function<std::string()>& get,
            const std::function<void(const std::string&)>&, bool) override {
    Key(name) << get();
  }
  void Section(std::string_view name, std::string_view, const OptionFields& fields,
               std::string_view) override {
    KeyLister lister;
    fields(lister);
    Key(name);
    if (!lister.has_sections) out_ << YAML::Flow;
    out_ << YAML::BeginMap;
    fields(*this);
    out_ << YAML::EndMap;
  }

 private:
  YAML::Emitter& Key(std::string_view name) {
    return out_ << YAML::Key << std::string(name) << YAML::Value;
  }
  YAML::Emitter& out_;
};

}  // namespace

void ReadOptionsYamlInto(const std::string& text, const std::string& source,
                         const OptionFields& fields, const OptionsYamlRules& rules) {
  const YAML::Node root = internal::LoadYaml(text, source);
  const YamlFields yaml(source);
  YamlReader(yaml, root, "", "", "", &rules).Read(fields);
}

std::string OptionsYaml(const OptionFields& fields) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  YamlWriter writer(out);
  fields(writer);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

ConfigText ReadConfigText(const std::filesystem::path& path,
                          const std::vector<std::string>& inputs) {
  const std::string ext = internal::LowerExtension(path);
  ConfigText config;
  if (ext == ".yaml" || ext == ".yml") {
    config.text = internal::ReadTextFile(path, "tracking configuration");
    config.source = path.string();
    config.rules.reject = inputs;
    config.rules.reject_why = "is an input of the run, not a setting: give it on the command line";
  } else if (ext == ".h5" || ext == ".hdf5") {
    config.text = ReadResultsConfig(path);
    config.source = path.string() + " (attribute config)";
    config.rules.skip = inputs;
  } else {
    throw InputError(path.string(), 0,
                     "a tracking configuration must be a .yaml/.yml file or a results file (.h5)");
  }
  return config;
}

}  // namespace conetrack::io
