// Options tables: one list of fields per options struct (name, member,
// help, range) from which everything that handles options is made: its
// Check(), the YAML reader and writer (io/options_yaml.h), the command-line
// flags and --help (tools), and the settings a results file records. A new
// option is one line in its struct's VisitFields; its default is the
// member's initialiser, written once (COLMAP's Options::Check(), with the
// field list of Boost.Describe-style reflection written by hand).
//
// A struct lists its fields by calling an OptionVisitor:
//
//   void ResamplingPolicy::VisitFields(OptionVisitor& v) {
//     ChoiceField(v, "scheme", &scheme, kSchemeNames, "How to resample");
//     v.Number("ess_threshold", &ess_threshold, Range::Closed(0, 1), "Resample when ...");
//   }
//
// and a visitor does one thing with every field: check its range, read it
// from YAML, write it, list it for --help, set it from a flag's text. Field
// paths are dotted ("annealing.survival"); a Section is a YAML map, either a
// member struct's own table or a group of the struct's own fields.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace conetrack {

// The values a number may take: an interval, open or closed at each end,
// finite unless allow_infinite. Text(): "in [0, 1]", ">= 1", "finite and > 0".
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool allow_infinite = false;
  std::string note;  // said after the range in errors: "(note; got x)"

  static Range Any() { return {}; }
  static Range AtLeast(double lo) { return Make(lo, kInf, false, false); }
  static Range Above(double lo) { return Make(lo, kInf, true, false); }
  static Range Closed(double lo, double hi) { return Make(lo, hi, false, false); }
  static Range Open(double lo, double hi) { return Make(lo, hi, true, true); }
  static Range OpenClosed(double lo, double hi) { return Make(lo, hi, true, false); }  // (lo, hi]
  static Range ClosedOpen(double lo, double hi) { return Make(lo, hi, false, true); }  // [lo, hi)
  static Range Make(double lo, double hi, bool lo_open, bool hi_open) {
    Range r;
    r.lo = lo;
    r.hi = hi;
    r.lo_open = lo_open;
    r.hi_open = hi_open;
    return r;
  }
  Range Infinite() const;              // the same, with +-infinity allowed
  Range Note(std::string text) const;  // the same, with a note

  bool Contains(double x) const;
  bool IsAny() const;
  // For a number field (`integer` false adds "finite and" to one-sided ranges).
  // say_finite false leaves out "finite and " (a flag's finite value out
  // of range: "--frames must be > 0", not "finite and > 0").
  std::string Text(bool integer, bool say_finite = true) const;

  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

class OptionVisitor {
 public:
  virtual ~OptionVisitor() = default;
  // `label` names the field in range errors when it is not the field's path
  // within its checked struct (e.g. "annealing survival").
  virtual void Number(std::string_view name, double* value, const Range& range,
                      std::string_view help, std::string_view label = {}) = 0;
  virtual void Integer(std::string_view name, int* value, const Range& range, std::string_view help,
                       std::string_view label = {}) = 0;
  // A seed: a whole number >= 0, all 64 bits kept (not through a double).
  virtual void Seed(std::string_view name, uint64_t* value, std::string_view help) = 0;
  // A list of numbers, each in `each`.
  virtual void Numbers(std::string_view name, std::vector<double>* value, const Range& each,
                       std::string_view help) = 0;
  // Text with its own form: get() gives it, set() parses it (InputError on
  // a bad value). In YAML a list of scalars is given to set() joined with
  // commas. allow_empty: "" is a value.
  virtual void Text(std::string_view name, std::string_view help,
                    const std::function<std::string()>& get,
                    const std::function<void(const std::string&)>& set,
                    bool allow_empty = false) = 0;
  // A map of fields. `context`: the struct's own Check() context (its range
  // errors read "<context>: <path below here> must be ..."), or empty for a
  // group of the enclosing struct's fields.
  virtual void Section(std::string_view name, std::string_view help,
                       const std::function<void(OptionVisitor&)>& fields,
                       std::string_view context = {}) = 0;
};

// The fields of an options struct, by reference: [&](OptionVisitor& v) {
// options.VisitFields(v); }.
using OptionFields = std::function<void(OptionVisitor&)>;

template <class Options>
OptionFields FieldsOf(Options& options) {
  return [&options](OptionVisitor& v) { options.VisitFields(v); };
}

// A text field of a std::string member.
void TextField(OptionVisitor& v, std::string_view name, std::string* value, std::string_view help,
               bool allow_empty = false);

// InputError "unknown <name> '<text>' (known: <known>)".
[[noreturn]] void ThrowUnknownChoice(std::string_view name, const std::string& text,
                                     const std::string& known);

// A yes/no field, written and read as true / false.
void BoolField(OptionVisitor& v, std::string_view name, bool* value, std::string_view help);

// An enumeration field by name: names lists (value, name) pairs.
template <class Enum, class Names>
void ChoiceField(OptionVisitor& v, std::string_view name, Enum* value, const Names& names,
                 std::string_view help);

// Every field's range (and list entries' ranges): InputError
// "[<context>: ]<label> must be <range> (got <value>)" for the first field
// out of range. `context` is that of the struct whose Check() this is.
void CheckFields(const OptionFields& fields, std::string_view context = {});
// The range of the one field `path` (of a list, each entry's), its error
// naming it `label` with no context: "<label> must be ... (got x)" (a flag's
// value is reported by the flag's name).
void CheckField(const OptionFields& fields, std::string_view path, const std::string& label);
// That error's text for the value x of the field `label`.
std::string RangeError(std::string_view context, const std::string& label, const Range& range,
                       bool integer, double x, bool say_finite = true);
template <class Options>
void CheckFieldsOf(const Options& options, std::string_view context = {}) {
  Options copy = options;  // the table points into its struct
  CheckFields(FieldsOf(copy), context);
}

// One field, as --help and the tests see it.
struct OptionInfo {
  std::string path;  // dotted
  std::string kind;  // "number", "integer", "seed", "numbers", "text"
  std::string help;
  std::string value;  // its current value as text (the YAML form)
  Range range;        // of a number, integer or list entry
};
std::vector<OptionInfo> ListFields(const OptionFields& fields);

// Sets the field `path` from text (a flag's value): numbers parsed
// strictly, lists comma-separated. InputError "<path>: ..." for an unknown
// path or a value that does not parse; the range is not checked (Check() is).
void SetField(const OptionFields& fields, std::string_view path, const std::string& text);

// A list field's text split at its commas: "a,b" -> {"a", "b"}; "" -> {}
// (the form flags and YAML give lists in, SetField).
std::vector<std::string> SplitCommas(const std::string& text);

// The shortest decimal text that reads back to x (".inf" for infinity).
std::string NumberText(double x);
// x parsed whole; InputError "<what> must be a number (got '<text>')".
double ParseNumber(const std::string& text, std::string_view what);
// A seed's digits, all 64 bits; InputError "<what> must be a whole number >=
// 0 (got '<text>')".
uint64_t ParseSeed(const std::string& text, std::string_view what);

template <class Enum, class Names>
void ChoiceField(OptionVisitor& v, std::string_view name, Enum* value, const Names& names,
                 std::string_view help) {
  v.Text(
      name, help,
      [value, &names] {
        for (const auto& [e, n] : names)
          if (e == *value) return std::string(n);
        return std::string("?");
      },
      [value, &names, name](const std::string& text) {
        std::string known;
        for (const auto& [e, n] : names) {
          if (text == n) {
            *value = e;
            return;
          }
          {
            if (!known.empty()) known += ", ";
            known += std::string(n);
          }
        }
        ThrowUnknownChoice(name, text, known);
      });
}

}  // namespace conetrack
