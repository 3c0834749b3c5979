// Options as YAML: any options struct with a fields table (core/options.h)
// read from and written to YAML, so that a run's settings can be written
// once, shared and repeated. The tracking configuration (`track --config`)
// is one: the text of tracker::TrackingSettings, which a results file also
// keeps as its `config` attribute (io/results.h) after the run's inputs, so
// that `track --config old/results.h5` repeats a run.
//
// A field is a key; a Section is a map (written in flow style when it holds
// only scalars); numbers are written in their shortest form that reads back
// to the same value (.inf for infinity), seeds with all 64 bits, lists of
// numbers as flow sequences, text as a scalar (a text field also takes a
// list of scalars, joined with commas: cues: [edge, ridge]).
//
// Every key is optional: a key that is given replaces that field, the
// others keep their values. Unknown keys, values of the wrong kind and
// values out of the field's range are errors naming the file, the line and
// the field: "<source>:<line>: [<section>: ]<what>".
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "conetrack/core/options.h"

namespace conetrack::io {

struct OptionsYamlRules {
  // Keys accepted and ignored (a results file's inputs).
  std::vector<std::string> skip;
  // Keys that are an error with `reject_why` (inputs in a configuration file).
  std::vector<std::string> reject;
  std::string reject_why;
  // Called after each top-level key is read, so that an InputError it throws
  // (a rule between fields) is reported at that key's line.
  std::function<void()> after_each_key;
};

// Reads the keys of `text` (source: its name in errors) into `fields`.
// `fields` may be partly changed when it throws; the template below keeps
// the struct as it was.
void ReadOptionsYamlInto(const std::string& text, const std::string& source,
                         const OptionFields& fields, const OptionsYamlRules& rules = {});

// Reads over *options, which changes only when the whole text is good;
// `check` (if any) sees the options read so far after each key.
template <class Options>
void ReadOptionsYaml(const std::string& text, const std::string& source, Options* options,
                     OptionsYamlRules rules = {},
                     const std::function<void(const Options&)>& check = {}) {
  Options read = *options;
  if (check) rules.after_each_key = [&] { check(read); };
  ReadOptionsYamlInto(text, source, FieldsOf(read), rules);
  *options = std::move(read);
}

// Every field of `fields` as a YAML map, in the table's order.
std::string OptionsYaml(const OptionFields& fields);

// The text of a configuration file: a .yaml/.yml file (whose `inputs` keys
// are rejected: "'<key>' is an input of the run, not a setting: give it on
// the command line"), or a results file (.h5) whose `config` attribute is
// read (its `inputs` skipped). InputError naming the file otherwise.
struct ConfigText {
  std::string text;
  std::string source;
  OptionsYamlRules rules;
};
ConfigText ReadConfigText(const std::filesystem::path& path, const std::vector<std::string>& inputs);

}  // namespace conetrack::io
