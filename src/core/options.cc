#include "conetrack/core/options.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "conetrack/core/error.h"

namespace conetrack {

Range Range::Infinite() const {
  Range r = *this;
  r.allow_infinite = true;
  return r;
}

Range Range::Note(std::string text) const {
  Range r = *this;
  r.note = std::move(text);
  return r;
}

bool Range::Contains(double x) const {
  if (std::isnan(x)) return false;
  if (std::isinf(x)) return allow_infinite && (x > 0 ? hi == kInf : lo == -kInf);
  return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
}

bool Range::IsAny() const { return lo == -kInf && hi == kInf && allow_infinite; }

std::string Range::Text(bool integer, bool say_finite) const {
  const bool has_lo = lo > -kInf, has_hi = hi < kInf;
  const std::string finite = integer || allow_infinite || !say_finite ? "" : "finite and ";
  if (has_lo && has_hi)
    return fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", NumberText(lo), NumberText(hi),
                       hi_open ? ")" : "]");
  if (has_lo) return fmt::format("{}{} {}", finite, lo_open ? ">" : ">=", NumberText(lo));
  if (has_hi) return fmt::format("{}{} {}", finite, hi_open ? "<" : "<=", NumberText(hi));
  return integer ? "a whole number" : (allow_infinite ? "a number" : "finite");
}

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) out.push_back(item);
  return out;
}

std::string NumberText(double x) {
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return fmt::format("{}", x);  // the shortest form that reads back to x
}

double ParseNumber(const std::string& text, std::string_view what) {
  if (text == ".inf" || text == "+.inf" || text == "inf") return Range::kInf;
  if (text == "-.inf" || text == "-inf") return -Range::kInf;
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size())
    throw InputError(fmt::format("{} must be a number (got '{}')", what, text));
  return x;
}

uint64_t ParseSeed(const std::string& text, std::string_view what) {
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  uint64_t seed = 0;
  if (digits) {
    std::istringstream in(text);
    in >> seed;
    if (!in.fail() && in.eof()) return seed;
  }
  throw InputError(fmt::format("{} must be a whole number >= 0 (got '{}')", what, text));
}

void ThrowUnknownChoice(std::string_view name, const std::string& text, const std::string& known) {
  throw InputError(fmt::format("unknown {} '{}' (known: {})", name, text, known));
}

void TextField(OptionVisitor& v, std::string_view name, std::string* value, std::string_view help,
               bool allow_empty) {
  v.Text(
      name, help, [value] { return *value; }, [value](const std::string& t) { *value = t; },
      allow_empty);
}

void BoolField(OptionVisitor& v, std::string_view name, bool* value, std::string_view help) {
  v.Text(
      name, help, [value] { return std::string(*value ? "true" : "false"); },
      [value, name](const std::string& t) {
        if (t != "true" && t != "false")
          throw InputError(fmt::format("{} must be true or false (got '{}')", name, t));
        *value = t == "true";
      });
}

namespace {

std::string Join(const std::string& prefix, std::string_view name) {
  return prefix.empty() ? std::string(name) : prefix + "." + std::string(name);
}

// Walks the fields keeping the dotted path (and, for range errors, the path
// below the innermost checked struct and that struct's context).
class PathVisitor : public OptionVisitor {
 public:
  void Section(std::string_view name, std::string_view, const OptionFields& fields,
               std::string_view context) override {
    const std::string path = path_, relative = relative_, ctx = context_;
    path_ = Join(path_, name);
    if (!context.empty()) {
      relative_.clear();
      context_ = std::string(context);
    } else {
      relative_ = Join(relative_, name);
    }
    fields(*this);
    path_ = path;
    relative_ = relative;
    context_ = ctx;
  }

 protected:
  std::string PathOf(std::string_view name) const { return Join(path_, name); }
  std::string LabelOf(std::string_view name, std::string_view label) const {
    return label.empty() ? Join(relative_, name) : std::string(label);
  }
  const std::string& context() const { return context_; }
  void set_context(std::string context) { context_ = std::move(context); }

 private:
  std::string path_, relative_, context_;
};

// Checks every field's range (CheckFields) or, given `only`, that one
// field's, reported under `label` with no context (CheckField).
class RangeChecker final : public PathVisitor {
 public:
  explicit RangeChecker(std::string_view context) { set_context(std::string(context)); }
  RangeChecker(std::string_view only, std::string label) : only_(only), label_(std::move(label)) {}
  void Number(std::string_view name, double* value, const Range& range, std::string_view,
              std::string_view label) override {
    if (Wanted(name)) Check(*value, range, false, Label(name, label));
  }
  void Integer(std::string_view name, int* value, const Range& range, std::string_view,
               std::string_view label) override {
    if (Wanted(name)) Check(*value, range, true, Label(name, label));
  }
  void Seed(std::string_view, uint64_t*, std::string_view) override {}
  void Numbers(std::string_view name, std::vector<double>* value, const Range& each,
               std::string_view) override {
    if (!Wanted(name)) return;
    for (std::size_t i = 0; i < value->size(); ++i)
      Check((*value)[i], each, false,
            only_.empty() ? fmt::format("{}[{}]", LabelOf(name, {}), i) : label_);
  }
  void Text(std::string_view, std::string_view, const std::function<std::string()>&,
            const std::function<void(const std::string&)>&, bool) override {}

 private:
  bool Wanted(std::string_view name) const { return only_.empty() || PathOf(name) == only_; }
  std::string Label(std::string_view name, std::string_view label) const {
    return only_.empty() ? LabelOf(name, label) : label_;
  }
  void Check(double x, const Range& range, bool integer, const std::string& label) const {
    if (range.Contains(x)) return;
    // A flag's finite value is out of the bounds: say those alone.
    const bool flag = !only_.empty();
    throw InputError(RangeError(flag ? "" : context(), label, range, integer, x,
                                !flag || !std::isfinite(x)));
  }
  std::string only_, label_;
};

std::string JoinNumbers(const std::vector<double>& values) {
  std::string out;
  for (double x : values) {
    if (!out.empty()) out += ',';
    out += NumberText(x);
  }
  return out;
}

class Lister final : public PathVisitor {
 public:
  std::vector<OptionInfo> fields;
  void Number(std::string_view name, double* value, const Range& range, std::string_view help,
              std::string_view) override {
    fields.push_back({PathOf(name), "number", std::string(help), NumberText(*value), range});
  }
  void Integer(std::string_view name, int* value, const Range& range, std::string_view help,
               std::string_view) override {
    fields.push_back({PathOf(name), "integer", std::string(help), std::to_string(*value), range});
  }
  void Seed(std::string_view name, uint64_t* value, std::string_view help) override {
    fields.push_back({PathOf(name), "seed", std::string(help), std::to_string(*value), {}});
  }
  void Numbers(std::string_view name, std::vector<double>* value, const Range& each,
               std::string_view help) override {
    fields.push_back({PathOf(name), "numbers", std::string(help), JoinNumbers(*value), each});
  }
  void Text(std::string_view name, std::string_view help, const std::function<std::string()>& get,
            const std::function<void(const std::string&)>&, bool) override {
    fields.push_back({PathOf(name), "text", std::string(help), get(), Range::Any()});
  }
};

class Setter final : public PathVisitor {
 public:
  Setter(std::string_view path, const std::string& text) : target_(path), text_(text) {}
  bool found = false;
  void Number(std::string_view name, double* value, const Range&, std::string_view,
              std::string_view) override {
    if (Hit(name)) *value = ParseNumber(text_, target_);
  }
  void Integer(std::string_view name, int* value, const Range&, std::string_view,
               std::string_view) override {
    if (!Hit(name)) return;
    const double x = ParseNumber(text_, target_);
    if (x != std::floor(x) || std::abs(x) > std::numeric_limits<int>::max())
      throw InputError(fmt::format("{} must be a whole number (got '{}')", target_, text_));
    *value = static_cast<int>(x);
  }
  void Seed(std::string_view name, uint64_t* value, std::string_view) override {
    if (Hit(name)) *value = ParseSeed(text_, target_);
  }
  void Numbers(std::string_view name, std::vector<double>* value, const Range&,
               std::string_view) override {
    if (!Hit(name)) return;
    value->clear();
    for (const std::string& item : SplitCommas(text_)) value->push_back(ParseNumber(item, target_));
  }
  void Text(std::string_view name, std::string_view, const std::function<std::string()>&,
            const std::function<void(const std::string&)>& set, bool allow_empty) override {
    if (!Hit(name)) return;
    if (text_.empty() && !allow_empty)
      throw InputError(fmt::format("{} must not be empty", target_));
    set(text_);
  }

 private:
  bool Hit(std::string_view name) {
    if (PathOf(name) != target_) return false;
    found = true;
    return true;
  }
  std::string target_;
  const std::string& text_;
};

}  // namespace

std::string RangeError(std::string_view context, const std::string& label, const Range& range,
                       bool integer, double x, bool say_finite) {
  const std::string got = range.note.empty()
                              ? fmt::format("(got {})", NumberText(x))
                              : fmt::format("({}; got {})", range.note, NumberText(x));
  return fmt::format("{}{}{} must be {} {}", context, context.empty() ? "" : ": ", label,
                     range.Text(integer, say_finite), got);
}

void CheckFields(const OptionFields& fields, std::string_view context) {
  RangeChecker checker(context);
  fields(checker);
}

void CheckField(const OptionFields& fields, std::string_view path, const std::string& label) {
  RangeChecker checker(path, label);
  fields(checker);
}

std::vector<OptionInfo> ListFields(const OptionFields& fields) {
  Lister lister;
  fields(lister);
  return std::move(lister.fields);
}

void SetField(const OptionFields& fields, std::string_view path, const std::string& text) {
  Setter setter(path, text);
  fields(setter);
  if (!setter.found) throw InputError(fmt::format("unknown option '{}'", path));
}

}  // namespace conetrack
