#include "conetrack/io/tracking_config.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <limits>
#include <string_view>
#include <variant>

#include "conetrack/core/error.h"
#include "conetrack/io/results.h"
#include "file_util.h"
#include "yaml_util.h"

namespace conetrack::io {
namespace {

using internal::Describe;
using internal::YamlFields;

// The settings' keys, in the order of the header (and of EmitSettings).
constexpr std::array<std::string_view, 17> kSettingKeys = {
    "body",        "particles",        "seed",
    "prior",       "prior_model",      "cues",
    "cue_weights", "likelihood_model", "partition_passes",
    "islands",     "feature_sigmas",   "roi_margin_px",
    "annealing",   "resampling",       "constant_velocity",
    "walking",     "example"};
constexpr std::array<std::string_view, 6> kInputKeys = {"video",      "camera",      "init",
                                                        "init_frame", "first_frame", "frames"};

// The numeric fields of an options struct, by key, in the order written.
// One table per struct serves both reading and writing, so that the two
// cannot disagree on a name.
struct NumberField {
  std::string_view key;
  std::variant<double*, int*> value;
  bool allow_infinite = false;
};
using NumberFields = std::vector<NumberField>;

NumberFields AnnealingFields(TrackingSettings* s) {
  return {{"survival", &s->annealing_survival},
          {"diffusion", &s->annealing_diffusion},
          {"decay", &s->annealing_decay},
          {"final_survival", &s->final_survival}};
}

NumberFields WalkingFields(prior::PcaWalkingOptions* o) {
  return {{"translation_sigma", &o->translation_sigma},
          {"translation_velocity_sigma", &o->translation_velocity_sigma},
          {"rotation_sigma", &o->rotation_sigma},
          {"rotation_velocity_sigma", &o->rotation_velocity_sigma},
          {"phase_sigma", &o->phase_sigma},
          {"speed_sigma", &o->speed_sigma},
          {"coefficient_noise", &o->coefficient_noise},
          {"coefficient_bound", &o->coefficient_bound},
          {"residual_decay", &o->residual_decay},
          {"residual_noise", &o->residual_noise},
          {"fit_grid", &o->fit_grid},
          {"fit_min_sd", &o->fit_min_sd}};
}

NumberFields ExampleFields(prior::ExampleBasedOptions* o) {
  return {{"leaf_size", &o->leaf_size},
          {"descents", &o->descents},
          {"tau", &o->tau},
          {"kernel_floor", &o->kernel_floor},
          {"kernel_relative", &o->kernel_relative},
          {"max_distance", &o->max_distance, true},
          {"beta", &o->beta},
          {"joint_noise", &o->joint_noise},
          {"root_translation_noise", &o->root_translation_noise},
          {"root_rotation_noise", &o->root_rotation_noise}};
}

NumberFields DampingFields(prior::ConstantVelocityOptions* o) {
  return {{"velocity_damping", &o->velocity_damping},
          {"joint_velocity_damping", &o->joint_velocity_damping}};
}

prior::GroupSigmas* GroupSigmasOf(prior::ConstantVelocityOptions* o, int group) {
  // sigmas() returns a reference into *o, which is not const here.
  return const_cast<prior::GroupSigmas*>(&o->sigmas(static_cast<prior::DofGroup>(group)));
}

NumberFields SigmaFields(prior::GroupSigmas* g) {
  return {{"position", &g->position}, {"velocity", &g->velocity}};
}

constexpr std::array<prior::LimitPolicy, 2> kLimitPolicies = {prior::LimitPolicy::kReflect,
                                                              prior::LimitPolicy::kClamp};

std::string_view LimitPolicyName(prior::LimitPolicy policy) {
  return policy == prior::LimitPolicy::kClamp ? "clamp" : "reflect";
}

std::vector<std::string_view> KeysOf(const NumberFields& fields) {
  std::vector<std::string_view> keys;
  for (const NumberField& f : fields) keys.push_back(f.key);
  return keys;
}

// The shortest text that reads back to x; YAML's .inf for infinity.
std::string NumberText(double x) {
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return internal::FormatNumber(x);
}

class SettingsReader {
 public:
  SettingsReader(const std::string& source, SettingsSource kind) : fields_(source), kind_(kind) {}

  // Applies the keys of `root` one by one in the order of the header; after
  // each, `check` (if any) sees the settings so far, and an InputError it
  // throws is reported at that key's line.
  void Read(const YAML::Node& root, const SettingsCheck& check, TrackingSettings* s) const {
    if (!root.IsDefined() || root.IsNull()) return;  // an empty file changes nothing
    RejectInputs(root);
    std::vector<std::string_view> keys(kSettingKeys.begin(), kSettingKeys.end());
    if (kind_ == SettingsSource::kResultsFile)
      keys.insert(keys.end(), kInputKeys.begin(), kInputKeys.end());
    fields_.CheckMap(root, "", keys);
    for (std::string_view key : kSettingKeys) {
      if (!Given(root, key)) continue;
      const YAML::Node value = root[std::string(key)];
      Apply(key, root, value, s);
      if (!check) continue;
      try {
        check(*s);
      } catch (const InputError& e) {
        fields_.Fail(value, root, "", e.message());
      }
    }
  }

 private:
  void Apply(std::string_view key, const YAML::Node& root, const YAML::Node& value,
             TrackingSettings* s) const {
    if (key == "body") ReadText(root, key, true, &s->body);
    if (key == "particles") s->particles = Integer(value, root, "", key);
    if (key == "seed") s->seed = Seed(root);
    if (key == "prior") ReadText(root, key, false, &s->prior);
    if (key == "prior_model") ReadText(root, key, true, &s->prior_model);
    if (key == "cues") ReadText(root, key, false, &s->cues);
    if (key == "cue_weights") ReadText(root, key, false, &s->cue_weights);
    if (key == "likelihood_model") ReadText(root, key, false, &s->likelihood_model);
    if (key == "partition_passes") s->partition_passes = Integer(value, root, "", key);
    if (key == "islands") s->islands = Integer(value, root, "", key);
    if (key == "feature_sigmas") s->feature_sigmas = FeatureSigmas(root);
    if (key == "roi_margin_px")
      s->roi_margin_px = fields_.NumberValue(value, root, "", "roi_margin_px");
    if (key == "annealing") ReadNumbers(value, "annealing", AnnealingFields(s));
    if (key == "resampling") ReadResampling(value, &s->resampling);
    if (key == "constant_velocity") ReadConstantVelocity(value, &s->constant_velocity);
    if (key == "walking") {
      ReadNumbers(value, "walking", WalkingFields(&s->walking));
      CheckOptions(value, s->walking);
    }
    if (key == "example") {
      ReadNumbers(value, "example", ExampleFields(&s->example));
      CheckOptions(value, s->example);
    }
  }

  static bool Given(const YAML::Node& map, std::string_view key) {
    return map[std::string(key)].IsDefined();
  }

  void RejectInputs(const YAML::Node& root) const {
    if (kind_ == SettingsSource::kResultsFile || !root.IsMap()) return;
    for (std::string_view key : kInputKeys) {
      if (Given(root, key))
        fields_.Fail(root[std::string(key)], root, "",
                     fmt::format("'{}' is an input of the run, not a setting: give it on the "
                                 "command line",
                                 key));
    }
  }

  // A scalar, or a list of scalars joined with commas (cues: [edge, ridge]).
  void ReadText(const YAML::Node& map, std::string_view key, bool allow_empty,
                std::string* out) const {
    if (!Given(map, key)) return;
    const YAML::Node v = map[std::string(key)];
    std::string text;
    if (v.IsSequence()) {
      for (const YAML::Node& item : v) {
        if (!item.IsScalar())
          fields_.Fail(item, v, "",
                       fmt::format("{} must be a list of names (got {})", key, Describe(item)));
        text += (text.empty() ? "" : ",") + item.Scalar();
      }
    } else if (v.IsScalar()) {
      text = v.Scalar();
    } else if (!v.IsNull() || !allow_empty) {
      fields_.Fail(v, map, "", fmt::format("{} must be text (got {})", key, Describe(v)));
    }
    if (text.empty() && !allow_empty)
      fields_.Fail(v, map, "", fmt::format("{} must not be empty", key));
    *out = text;
  }

  int Integer(const YAML::Node& value, const YAML::Node& parent, const std::string& context,
              std::string_view key) const {
    const double x = fields_.NumberValue(value, parent, context, std::string(key));
    if (x != std::floor(x) || std::abs(x) > std::numeric_limits<int>::max())
      fields_.Fail(value, parent, context,
                   fmt::format("{} must be a whole number (got {})", key, Describe(value)));
    return static_cast<int>(x);
  }

  uint64_t Seed(const YAML::Node& root) const {
    const YAML::Node v = root["seed"];
    uint64_t seed = 0;
    const bool digits = v.IsScalar() && !v.Scalar().empty() &&
                        v.Scalar().find_first_not_of("0123456789") == std::string::npos;
    if (!digits || !YAML::convert<uint64_t>::decode(v, seed))
      fields_.Fail(v, root, "",
                   fmt::format("seed must be a whole number >= 0 (got {})", Describe(v)));
    return seed;
  }

  std::vector<double> FeatureSigmas(const YAML::Node& root) const {
    const YAML::Node v = root["feature_sigmas"];
    fields_.CheckSequence(v, root, "", "feature_sigmas");
    std::vector<double> sigmas;
    for (std::size_t i = 0; i < v.size(); ++i)
      sigmas.push_back(fields_.NumberValue(v[i], v, "", fmt::format("feature_sigmas[{}]", i)));
    return sigmas;
  }

  // A map of exactly the table's keys, the given ones read.
  void ReadNumbers(const YAML::Node& node, const std::string& context,
                   const NumberFields& table) const {
    fields_.CheckMap(node, context, KeysOf(table));
    ReadGivenNumbers(node, context, table);
  }

  // The table's keys that `node` gives, read (its other keys checked by the caller).
  void ReadGivenNumbers(const YAML::Node& node, const std::string& context,
                        const NumberFields& table) const {
    for (const NumberField& f : table) {
      if (!Given(node, f.key)) continue;
      const YAML::Node v = node[std::string(f.key)];
      if (double* const* d = std::get_if<double*>(&f.value))
        **d = fields_.NumberValue(v, node, context, std::string(f.key), f.allow_infinite);
      else
        *std::get<int*>(f.value) = Integer(v, node, context, f.key);
    }
  }

  void ReadResampling(const YAML::Node& node, filter::ResamplingPolicy* policy) const {
    fields_.CheckMap(node, "resampling", {"scheme", "ess_threshold"});
    if (Given(node, "scheme")) {
      std::string name;
      ReadText(node, "scheme", false, &name);
      try {
        policy->scheme = filter::ParseResamplingScheme(name);
      } catch (const InputError& e) {
        fields_.Fail(node["scheme"], node, "resampling", e.message());
      }
    }
    ReadGivenNumbers(node, "resampling", {{"ess_threshold", &policy->ess_threshold}});
    CheckOptions(node, *policy);
  }

  void ReadConstantVelocity(const YAML::Node& node, prior::ConstantVelocityOptions* o) const {
    std::vector<std::string_view> keys;
    for (int g = 0; g < prior::kNumDofGroups; ++g)
      keys.push_back(prior::DofGroupName(static_cast<prior::DofGroup>(g)));
    for (std::string_view key : KeysOf(DampingFields(o))) keys.push_back(key);
    keys.push_back("limit_policy");
    fields_.CheckMap(node, "constant_velocity", keys);
    for (int g = 0; g < prior::kNumDofGroups; ++g) {
      const std::string name(prior::DofGroupName(static_cast<prior::DofGroup>(g)));
      if (Given(node, name))
        ReadNumbers(node[name], "constant_velocity." + name, SigmaFields(GroupSigmasOf(o, g)));
    }
    ReadGivenNumbers(node, "constant_velocity", DampingFields(o));
    if (Given(node, "limit_policy")) ReadLimitPolicy(node, &o->limit_policy);
    CheckOptions(node, *o);
  }

  // By its name (LimitPolicyName).
  void ReadLimitPolicy(const YAML::Node& node, prior::LimitPolicy* policy) const {
    std::string name;
    ReadText(node, "limit_policy", false, &name);
    for (prior::LimitPolicy p : kLimitPolicies) {
      if (name == LimitPolicyName(p)) {
        *policy = p;
        return;
      }
    }
    fields_.Fail(
        node["limit_policy"], node, "constant_velocity",
        fmt::format("unknown limit_policy '{}' (known: {}, {})", name,
                    LimitPolicyName(kLimitPolicies[0]), LimitPolicyName(kLimitPolicies[1])));
  }

  // The options' own Check(), its message placed at the section's line.
  template <class Options>
  void CheckOptions(const YAML::Node& node, const Options& options) const {
    try {
      options.Check();
    } catch (const InputError& e) {
      fields_.Fail(node, "", e.message());
    }
  }

  YamlFields fields_;
  SettingsSource kind_;
};

void EmitNumbers(YAML::Emitter& out, const NumberFields& table) {
  for (const NumberField& f : table) {
    out << YAML::Key << std::string(f.key) << YAML::Value;
    if (double* const* d = std::get_if<double*>(&f.value))
      out << NumberText(**d);
    else
      out << *std::get<int*>(f.value);
  }
}

void EmitSettings(YAML::Emitter& out, TrackingSettings s) {  // a copy: the tables point into it
  out << YAML::Key << "body" << YAML::Value << s.body;
  out << YAML::Key << "particles" << YAML::Value << s.particles;
  out << YAML::Key << "seed" << YAML::Value << s.seed;
  out << YAML::Key << "prior" << YAML::Value << s.prior;
  out << YAML::Key << "prior_model" << YAML::Value << s.prior_model;
  out << YAML::Key << "cues" << YAML::Value << s.cues;
  out << YAML::Key << "cue_weights" << YAML::Value << s.cue_weights;
  out << YAML::Key << "likelihood_model" << YAML::Value << s.likelihood_model;
  out << YAML::Key << "partition_passes" << YAML::Value << s.partition_passes;
  out << YAML::Key << "islands" << YAML::Value << s.islands;
  out << YAML::Key << "feature_sigmas" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double sigma : s.feature_sigmas) out << NumberText(sigma);
  out << YAML::EndSeq;
  out << YAML::Key << "roi_margin_px" << YAML::Value << NumberText(s.roi_margin_px);
  out << YAML::Key << "annealing" << YAML::Value << YAML::Flow << YAML::BeginMap;
  EmitNumbers(out, AnnealingFields(&s));
  out << YAML::EndMap;
  out << YAML::Key << "resampling" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "scheme" << YAML::Value
      << std::string(filter::ResamplingSchemeName(s.resampling.scheme));
  out << YAML::Key << "ess_threshold" << YAML::Value << NumberText(s.resampling.ess_threshold);
  out << YAML::EndMap;
  out << YAML::Key << "constant_velocity" << YAML::Value << YAML::BeginMap;
  for (int g = 0; g < prior::kNumDofGroups; ++g) {
    out << YAML::Key << std::string(prior::DofGroupName(static_cast<prior::DofGroup>(g)))
        << YAML::Value << YAML::Flow << YAML::BeginMap;
    EmitNumbers(out, SigmaFields(GroupSigmasOf(&s.constant_velocity, g)));
    out << YAML::EndMap;
  }
  EmitNumbers(out, DampingFields(&s.constant_velocity));
  out << YAML::Key << "limit_policy" << YAML::Value
      << std::string(LimitPolicyName(s.constant_velocity.limit_policy));
  out << YAML::EndMap;
  out << YAML::Key << "walking" << YAML::Value << YAML::BeginMap;
  EmitNumbers(out, WalkingFields(&s.walking));
  out << YAML::EndMap;
  out << YAML::Key << "example" << YAML::Value << YAML::BeginMap;
  EmitNumbers(out, ExampleFields(&s.example));
  out << YAML::EndMap;
}

}  // namespace

void ParseTrackingSettings(const std::string& text, const std::string& source, SettingsSource kind,
                           TrackingSettings* settings, const SettingsCheck& check) {
  const YAML::Node root = internal::LoadYaml(text, source);
  TrackingSettings read = *settings;  // *settings changes only if the whole text is good
  SettingsReader(source, kind).Read(root, check, &read);
  *settings = std::move(read);
}

void ReadTrackingSettings(const std::filesystem::path& path, TrackingSettings* settings,
                          const SettingsCheck& check) {
  const std::string ext = internal::LowerExtension(path);
  if (ext == ".yaml" || ext == ".yml") {
    ParseTrackingSettings(internal::ReadTextFile(path, "tracking configuration"), path.string(),
                          SettingsSource::kConfigFile, settings, check);
  } else if (ext == ".h5" || ext == ".hdf5") {
    ParseTrackingSettings(ReadResultsConfig(path), path.string() + " (attribute config)",
                          SettingsSource::kResultsFile, settings, check);
  } else {
    throw InputError(path.string(), 0,
                     "a tracking configuration must be a .yaml/.yml file or a results file (.h5)");
  }
}

std::string TrackingSettingsYaml(const TrackingSettings& settings) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  EmitSettings(out, settings);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string TrackingConfigYaml(const TrackingInputs& inputs, const TrackingSettings& settings) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "video" << YAML::Value << inputs.video;
  out << YAML::Key << "camera" << YAML::Value << inputs.camera;
  out << YAML::Key << "init" << YAML::Value << inputs.init;
  out << YAML::Key << "init_frame" << YAML::Value << inputs.init_frame;
  out << YAML::Key << "first_frame" << YAML::Value << inputs.first_frame;
  out << YAML::Key << "frames" << YAML::Value << inputs.frames;
  EmitSettings(out, settings);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace conetrack::io
