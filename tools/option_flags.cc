#include "option_flags.h"

#include <fmt/format.h>

#include <algorithm>

#include "conetrack/core/error.h"

namespace conetrack::tools {

std::string FlagOf(const std::string& path) {
  std::string flag = "--" + path;
  std::replace(flag.begin(), flag.end(), '.', '-');
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

void OptionFlags::AddField(CLI::App* cmd, const OptionInfo& info, const std::string& flag) {
  auto f = std::make_shared<Flag>(Flag{flag, info.path, info.value});
  const bool ranged = (info.kind == "number" || info.kind == "integer") && !info.range.IsAny();
  const std::string range = ranged ? ", " + info.range.Text(info.kind == "integer", false) : "";
  f->option = cmd->add_option(flag, f->value, info.help + range)->default_str(info.value);
  flags_.push_back(std::move(f));
}

void OptionFlags::Add(CLI::App* cmd, const OptionFields& defaults, const std::string& flag,
                      const std::string& path) {
  for (const OptionInfo& info : ListFields(defaults)) {
    if (info.path != path) continue;
    AddField(cmd, info, flag);
    return;
  }
  CONETRACK_CHECK(false, "no option '{}' for flag {}", path, flag);
}

void OptionFlags::AddAll(CLI::App* cmd, const OptionFields& defaults,
                         const std::vector<std::string>& skip) {
  for (const OptionInfo& info : ListFields(defaults))
    if (std::find(skip.begin(), skip.end(), info.path) == skip.end())
      AddField(cmd, info, FlagOf(info.path));
}

void OptionFlags::Apply(const OptionFields& fields) const {
  for (const auto& f : flags_) {
    if (f->option->count() == 0) continue;
    try {
      SetField(fields, f->path, f->value);
    } catch (const InputError& e) {
      const bool named = e.message().rfind(f->name, 0) == 0;  // the field said which flag
      throw InputError(named ? e.message() : fmt::format("{}: {}", f->name, e.message()));
    }
    if (check_ranges_) CheckField(fields, f->path, f->name);
  }
}

}  // namespace conetrack::tools
