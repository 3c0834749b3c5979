// Command-line flags bound to fields of an options table (core/options.h):
// the flag's help is the field's, with its range and default, and a flag
// given sets its field after the defaults and a --config file were applied
// (flags win over the file, the file over the defaults).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "conetrack/core/options.h"

namespace conetrack::tools {

class OptionFlags {
 public:
  // Adds `flag` (e.g. "--particles") for the field `path` of `defaults` (the
  // command's defaults, whose value the help shows). InternalError for a
  // path the table does not have.
  void Add(CLI::App* cmd, const OptionFields& defaults, const std::string& flag,
           const std::string& path);
  // Sets the fields of the flags given, in the order they were added.
  // InputError "<flag>: <what>" on a value that does not parse.
  void Apply(const OptionFields& fields) const;

 private:
  struct Flag {
    std::string name, path, value;
    CLI::Option* option = nullptr;
  };
  std::vector<std::shared_ptr<Flag>> flags_;
};

}  // namespace conetrack::tools
