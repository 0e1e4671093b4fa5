// Settings listed once (after Drake's `Serialize(Archive*)`). A settings struct keeps its
// defaults inline and lists its fields in one member template:
//
//   struct SamplerOptions {
//     int chains = 4;
//     template <class Archive> void Serialize(Archive* a) {
//       a->Visit(field("chains", chains).range(1, 1024).doc("independent chains").why("..."));
//       a->Visit(nested("risk_averse", risk, "risk-averse planning"));  // a struct with its own list
//       a->Visit(group("random", [this](auto* g) { g->Visit(field("rows", rows)...); }, "doc"));
//     }
//   };
//
// Every use of the settings is an archive that visits that list, so a field's name, default,
// range and doc exist once:
//   - JSON reading (strict: unknown keys, wrong types and out-of-range values are errors naming
//     the JSON path) and writing: ird/io/settings_json.hpp;
//   - validation of a struct built in code: check_fields() below (IsValid calls it);
//   - generic iteration (docs, bindings, forms): describe_fields() below gives each field's
//     name (its JSON path), type, default (the struct's inline default), range and doc;
//   - the CLI flags (CLI11): apps/ird/flags.hpp; the defaults table of docs/defaults.md:
//     `ird defaults --markdown` (a CTest test fails when the two differ).
//
// To add a setting: add the member with its inline default, add one `a->Visit(field(...))` line
// with its range, doc and why to the struct's Serialize, then run
// `scripts/defaults_doc.sh build/apps/ird` (regenerates docs/defaults.md's tables) and add the
// key to the file's JSON Schema in docs/schemas. A new settings struct also gets a
// kSettingsName and a line in apps/ird/settings_catalog.hpp.
// Execution settings (threads, progress) and derived seeds are not listed: they are not read
// from files.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "ird/core/common.hpp"

namespace ird {

/// Allowed values of a number: an interval, each end open, closed or absent. Every number is
/// also finite.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double x) const {
    return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  /// What a value must be, for messages: "an integer in [1, 1024]", "a number > 0",
  /// "a number in [0, 1)", "a finite number".
  std::string expected(bool integer) const;
};

/// The kinds of value a field holds (FieldInfo::type): integer (int), seed (a 64-bit unsigned
/// integer), number (double), boolean, string, choice (an enum written as one of its names).
enum class FieldType { kInteger, kSeed, kNumber, kBoolean, kString, kChoice };
const char* field_type_name(FieldType t);

/// One entry of a field list: the JSON key, the value it binds, its range, its doc.
template <class T>
struct Field {
  const char* name;
  T* value;
  Range limits;
  std::vector<std::pair<const char*, T>> options;  ///< choice fields: name of each value
  const char* summary = "";                        ///< one line: what it does (units)
  const char* reason = "";                         ///< why the default is what it is

  static constexpr FieldType type() {
    if constexpr (std::is_same_v<T, bool>)
      return FieldType::kBoolean;
    else if constexpr (std::is_same_v<T, std::uint64_t>)
      return FieldType::kSeed;
    else if constexpr (std::is_same_v<T, int>)
      return FieldType::kInteger;
    else if constexpr (std::is_same_v<T, double>)
      return FieldType::kNumber;
    else if constexpr (std::is_same_v<T, std::string>)
      return FieldType::kString;
    else {
      static_assert(std::is_enum_v<T>, "a field is an int, std::uint64_t, double, bool, string or enum");
      return FieldType::kChoice;
    }
  }

  /// Closed interval [lo, hi].
  Field&& range(double lo, double hi) && {
    limits.lo = lo;
    limits.hi = hi;
    return std::move(*this);
  }
  Field&& at_least(double lo) && {
    limits.lo = lo;
    limits.lo_open = false;
    return std::move(*this);
  }
  Field&& above(double lo) && {
    limits.lo = lo;
    limits.lo_open = true;
    return std::move(*this);
  }
  Field&& at_most(double hi) && {
    limits.hi = hi;
    limits.hi_open = false;
    return std::move(*this);
  }
  Field&& below(double hi) && {
    limits.hi = hi;
    limits.hi_open = true;
    return std::move(*this);
  }
  /// Choice fields: the name of each value, as written in files and on the command line.
  Field&& choices(std::vector<std::pair<const char*, T>> c) && {
    options = std::move(c);
    return std::move(*this);
  }
  Field&& doc(const char* text) && {
    summary = text;
    return std::move(*this);
  }
  Field&& why(const char* text) && {
    reason = text;
    return std::move(*this);
  }

  /// "" when `x` is allowed, else what was expected ("an integer in [1, 1024]").
  std::string expected() const;
  bool allows(const T& x) const;
  /// The name of a choice value ("?" if unlisted).
  const char* name_of(const T& x) const {
    for (const auto& [n, v] : options)
      if (v == x) return n;
    return "?";
  }
};

template <class T>
Field<T> field(const char* name, T& value) {
  Field<T> f{name, &value, {}, {}};
  if constexpr (std::is_same_v<T, int>) {
    f.limits.lo = std::numeric_limits<int>::min();
    f.limits.hi = std::numeric_limits<int>::max();
  }
  return f;
}

namespace detail {
std::string choices_text(const std::vector<std::string>& names);
}  // namespace detail

template <class T>
std::string Field<T>::expected() const {
  if constexpr (type() == FieldType::kBoolean)
    return "true or false";
  else if constexpr (type() == FieldType::kSeed)
    return "an integer in [0, 18446744073709551615]";
  else if constexpr (type() == FieldType::kString)
    return "a string";
  else if constexpr (type() == FieldType::kChoice) {
    std::vector<std::string> names;
    for (const auto& o : options) names.push_back(o.first);
    return detail::choices_text(names);
  } else {
    return limits.expected(type() == FieldType::kInteger);
  }
}

template <class T>
bool Field<T>::allows(const T& x) const {
  if constexpr (type() == FieldType::kInteger || type() == FieldType::kNumber)
    return limits.contains(static_cast<double>(x));
  else if constexpr (type() == FieldType::kChoice) {
    for (const auto& o : options)
      if (o.second == x) return true;
    return false;
  } else {
    return true;
  }
}

/// A named sub-object of a field list. `visit(archive)` visits its fields; `is_nested` marks a
/// struct with its own list (shown as one row in the docs), as opposed to a group of the same
/// struct's fields kept together in files (e.g. the grid's "random").
template <class F>
struct Section {
  const char* name;
  F visit;
  const char* summary;
  bool is_nested;
  const char* type_name;  ///< nested struct: its name, for the docs ("SamplerOptions")
  /// Nested struct: its own IsValid (relations between its fields), if it has one.
  std::function<bool(std::string*)> check;
};

/// A group of the struct's own fields under a key: `visit` is a generic lambda `[](auto* a)`.
template <class F>
Section<F> group(const char* name, F visit, const char* doc) {
  return {name, std::move(visit), doc, false, "", nullptr};
}

/// A struct with its own Serialize, under a key.
template <class S>
auto nested(const char* name, S& s, const char* doc) {
  auto visit = [&s](auto* a) { s.Serialize(a); };
  std::function<bool(std::string*)> check;
  if constexpr (requires(std::string * e) { s.IsValid(e); }) check = [&s](std::string* e) { return s.IsValid(e); };
  return Section<decltype(visit)>{name, visit, doc, true, S::kSettingsName, std::move(check)};
}

/// What a field list says about one field, for generic use (docs, bindings, forms).
struct FieldInfo {
  std::string name;  ///< JSON path inside the struct's object: "chains", "random.rows"
  FieldType type = FieldType::kNumber;
  json default_value;                ///< as written in JSON (a choice: its name)
  std::string expected;              ///< "an integer in [1, 1024]"
  Range range;                       ///< integer and number fields
  std::vector<std::string> choices;  ///< choice fields
  std::string doc;
  std::string why;
  std::string nested_type;  ///< non-empty for a row standing for a nested struct (expand = false)
};

namespace detail {

// Records each field of a list, with the values it currently holds.
class DescribeArchive {
 public:
  DescribeArchive(std::vector<FieldInfo>* out, std::string prefix, bool expand)
      : out_(out), prefix_(std::move(prefix)), expand_(expand) {}

  template <class T>
  void Visit(const Field<T>& f) {
    FieldInfo i;
    i.name = prefix_ + f.name;
    i.type = Field<T>::type();
    if constexpr (Field<T>::type() == FieldType::kChoice) {
      i.default_value = f.name_of(*f.value);
      for (const auto& o : f.options) i.choices.push_back(o.first);
    } else {
      i.default_value = *f.value;
    }
    i.expected = f.expected();
    i.range = f.limits;
    i.doc = f.summary;
    i.why = f.reason;
    out_->push_back(std::move(i));
  }

  template <class F>
  void Visit(const Section<F>& s) {
    if (s.is_nested && !expand_) {
      FieldInfo i;
      i.name = prefix_ + s.name;
      i.doc = s.summary;
      i.nested_type = s.type_name;
      out_->push_back(std::move(i));
      return;
    }
    DescribeArchive sub(out_, prefix_ + s.name + ".", expand_);
    s.visit(&sub);
  }

 private:
  std::vector<FieldInfo>* out_;
  std::string prefix_;
  bool expand_;
};

// Finds the first field whose value is outside its range.
class CheckArchive {
 public:
  explicit CheckArchive(std::string prefix) : prefix_(std::move(prefix)) {}
  template <class T>
  void Visit(const Field<T>& f) {
    if (!error.empty() || f.allows(*f.value)) return;
    std::string got;
    if constexpr (Field<T>::type() == FieldType::kChoice)
      got = std::to_string(static_cast<long>(*f.value));
    else if constexpr (Field<T>::type() == FieldType::kString || Field<T>::type() == FieldType::kBoolean)
      got = json(*f.value).dump();
    else
      got = json(*f.value).dump();
    error = prefix_ + f.name + ": expected " + f.expected() + ", got " + got;
  }
  template <class F>
  void Visit(const Section<F>& s) {
    if (!error.empty()) return;
    CheckArchive sub(prefix_ + s.name + ".");
    s.visit(&sub);
    error = sub.error;
    std::string e;
    if (error.empty() && s.check && !s.check(&e)) error = prefix_ + s.name + "." + e;
  }
  std::string error;

 private:
  std::string prefix_;
};

}  // namespace detail

/// Every field of `s` (with the values `s` holds: pass `T{}` for the defaults), in list order.
/// expand = false: a nested struct is one row (its nested_type names it) instead of its fields.
template <class T>
std::vector<FieldInfo> describe_fields(const T& s = T{}, bool expand = true) {
  std::vector<FieldInfo> out;
  detail::DescribeArchive a(&out, "", expand);
  const_cast<T&>(s).Serialize(&a);  // archives that only read never write through the pointers
  return out;
}

/// False (with "name: expected ..., got ..." in *error) when a field is outside its range or a
/// nested struct's IsValid fails ("sampler.samples: ...").
template <class T>
bool check_fields(const T& s, std::string* error) {
  detail::CheckArchive a("");
  const_cast<T&>(s).Serialize(&a);
  if (a.error.empty()) return true;
  if (error) *error = a.error;
  return false;
}

}  // namespace ird
