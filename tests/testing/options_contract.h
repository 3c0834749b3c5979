// The options-table contract (core/options.h), for every options struct
// with a VisitFields: each field has help text, a value out of its range is
// refused by the struct's own Check(), and YAML -> options -> YAML gives
// every field back exactly with values no default has. Header-only; a test
// that uses it links conetrack::io (the YAML).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "conetrack/core/error.h"
#include "conetrack/core/options.h"
#include "conetrack/io/options_yaml.h"

namespace conetrack::testing {

// A value inside `range` that differs from `x` (and from the usual round
// defaults), for the round trip.
inline double UnusualInside(const Range& range, double x, bool integer) {
  const bool lo = std::isfinite(range.lo), hi = std::isfinite(range.hi);
  // Inside a two-sided range, 3/8 of the way; else above the default by
  // half of it (so that fields ordered by their defaults stay ordered).
  double y = lo && hi           ? range.lo + 0.375 * (range.hi - range.lo)
             : std::isfinite(x) ? x + std::max(0.5 * std::abs(x), 1.0) + 0.125
                                : (lo ? range.lo : 0.0) + 1.625;
  if (integer) y = std::ceil(y);
  if (y == x) y = integer ? y + 1 : 0.5 * (y + (hi ? range.hi : y + 2));
  return y;
}

// A value just outside the range (the first bound found), or NaN if none.
inline double Outside(const Range& range, bool integer) {
  if (std::isfinite(range.lo)) return range.lo_open ? range.lo : range.lo - (integer ? 1 : 0.5);
  if (std::isfinite(range.hi)) return range.hi_open ? range.hi : range.hi + (integer ? 1 : 0.5);
  return NAN;
}

inline bool Numeric(const OptionInfo& f) { return f.kind == "number" || f.kind == "integer"; }

// `defaults` must pass Check(); `what` names the struct in failures.
template <class Options>
void ExpectOptionsContract(const Options& defaults, const std::string& what) {
  SCOPED_TRACE(what);
  Options options = defaults;
  const std::vector<OptionInfo> fields = ListFields(FieldsOf(options));
  ASSERT_FALSE(fields.empty());
  // Help for every field.
  for (const OptionInfo& f : fields) EXPECT_FALSE(f.help.empty()) << f.path;
  // Every bound is enforced by Check(), at that field.
  int bounded = 0;
  for (const OptionInfo& f : fields) {
    if (!Numeric(f)) continue;
    const double bad = Outside(f.range, f.kind == "integer");
    if (std::isnan(bad)) continue;
    ++bounded;
    Options broken = defaults;
    SetField(FieldsOf(broken), f.path, NumberText(bad));
    try {
      broken.Check();
      ADD_FAILURE() << f.path << " = " << bad << " passed Check()";
    } catch (const InputError& e) {
      EXPECT_NE(e.message().find("must be"), std::string::npos) << f.path << ": " << e.message();
    }
  }
  EXPECT_GT(bounded, 0);
  // The round trip, every number changed to an unusual value inside its range.
  for (const OptionInfo& f : fields) {
    if (Numeric(f)) {
      SetField(
          FieldsOf(options), f.path,
          NumberText(UnusualInside(f.range, ParseNumber(f.value, f.path), f.kind == "integer")));
    } else if (f.kind == "seed") {
      SetField(FieldsOf(options), f.path, "18446744073709551557");
    } else if (f.kind == "numbers") {
      SetField(FieldsOf(options), f.path, "1.5,0.30000000000000004");
    }
  }
  options.Check();  // the unusual values are in range
  const std::string yaml = io::OptionsYaml(FieldsOf(options));
  Options read = defaults;
  io::ReadOptionsYaml(yaml, "written", &read);
  EXPECT_EQ(io::OptionsYaml(FieldsOf(read)), yaml);
  const std::vector<OptionInfo> changed = ListFields(FieldsOf(options));
  const std::vector<OptionInfo> back = ListFields(FieldsOf(read));
  ASSERT_EQ(changed.size(), back.size());
  int differs_from_default = 0;
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].value, changed[i].value) << back[i].path;
    differs_from_default += changed[i].value != fields[i].value;
  }
  EXPECT_GT(differs_from_default, 0);
}

}  // namespace conetrack::testing
