// Command-line flags bound to fields of an options table (core/options.h):
// the flag's help is the field's, with its range and default, and a flag
// given sets its field after the defaults and a --config file were applied
// (flags win over the file, the file over the defaults). A value out of the
// field's range is an error naming the flag: "--frames must be > 0 (got 0)".
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/core/options.h"

namespace conetrack::tools {

// "--" and the path with '.' and '_' as '-': "annealing.final_survival" ->
// "--annealing-final-survival".
std::string FlagOf(const std::string& path);

class OptionFlags {
 public:
  // check_ranges: Apply checks each given flag's range and names the flag;
  // false leaves the ranges to the options' own Check() (whose errors name
  // the field, as a configuration file's do: track's settings).
  explicit OptionFlags(bool check_ranges = true) : check_ranges_(check_ranges) {}
  // Adds `flag` (e.g. "--particles") for the field `path` of `defaults` (the
  // command's defaults, whose value the help shows). InternalError for a
  // path the table does not have.
  void Add(CLI::App* cmd, const OptionFields& defaults, const std::string& flag,
           const std::string& path);
  // A flag FlagOf(path) for every field of `defaults` but those in `skip`.
  void AddAll(CLI::App* cmd, const OptionFields& defaults,
              const std::vector<std::string>& skip = {});
  // Sets the fields of the flags given, in the order they were added, and
  // checks each one's range. InputError "<flag>: <what>" on a value that
  // does not parse, "<flag> must be <range> (got x)" out of range.
  void Apply(const OptionFields& fields) const;

 private:
  struct Flag {
    std::string name, path, value;
    CLI::Option* option = nullptr;
  };
  void AddField(CLI::App* cmd, const OptionInfo& info, const std::string& flag);
  bool check_ranges_;
  std::vector<std::shared_ptr<Flag>> flags_;
};

}  // namespace conetrack::tools
