// Field lists (ird/core/settings.hpp) to and from JSON. Reading is strict, as every ird file:
// a key the list does not name is an error, and a wrong type or a value outside the field's
// range is an error naming the JSON path and what was expected ("f.json: sampler.chains:
// expected an integer in [1, 1024], got 2000"). A missing key keeps the value already there
// (the struct's inline default, unless the caller started from other values).
#pragma once

#include <cstdint>
#include <string>

#include "ird/core/settings.hpp"
#include "ird/io/json_reader.hpp"

namespace ird {

/// Reads each listed field present in `r`'s object; leaves the others alone.
class JsonReadArchive {
 public:
  explicit JsonReadArchive(ObjectReader* r) : r_(r) {}

  template <class T>
  void Visit(const Field<T>& f) {
    if (const json* v = r_->optional(f.name)) *f.value = value_of(f, *v, r_->path(f.name));
  }

  template <class F>
  void Visit(const Section<F>& s) {
    const json* v = r_->optional(s.name);
    if (!v) return;
    ObjectReader sub(*v, r_->path(s.name));
    JsonReadArchive a(&sub);
    s.visit(&a);
    sub.finish();
  }

 private:
  template <class T>
  static T value_of(const Field<T>& f, const json& v, const std::string& where) {
    auto fail = [&]() -> InputError { return InputError(where + ": expected " + f.expected() + ", got " + v.dump()); };
    constexpr FieldType type = Field<T>::type();
    if constexpr (type == FieldType::kBoolean) {
      if (!v.is_boolean()) throw fail();
      return v.get<bool>();
    } else if constexpr (type == FieldType::kString) {
      if (!v.is_string()) throw fail();
      return v.get<std::string>();
    } else if constexpr (type == FieldType::kChoice) {
      if (v.is_string())
        for (const auto& [name, value] : f.options)
          if (v.get<std::string>() == name) return value;
      throw fail();
    } else if constexpr (type == FieldType::kSeed) {
      if (v.is_number_unsigned()) return v.get<std::uint64_t>();
      if (v.is_number_integer() && v.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(v.get<std::int64_t>());
      throw fail();
    } else if constexpr (type == FieldType::kInteger) {
      if (!v.is_number_integer()) throw fail();
      // In the literal's own signedness (a huge unsigned literal must not wrap), as a double:
      // exact well beyond int's range, so the comparison with the bounds is exact.
      const double x = v.is_number_unsigned() ? static_cast<double>(v.get<std::uint64_t>())
                                              : static_cast<double>(v.get<std::int64_t>());
      if (!f.limits.contains(x)) throw fail();
      return static_cast<T>(v.get<std::int64_t>());
    } else {
      if (!v.is_number()) throw fail();
      const double x = v.get<double>();
      if (!f.limits.contains(x)) throw fail();
      return x;
    }
  }

  ObjectReader* r_;
};

/// Writes every listed field (a choice as its name), in list order.
class JsonWriteArchive {
 public:
  explicit JsonWriteArchive(json* out) : out_(out) {}
  template <class T>
  void Visit(const Field<T>& f) {
    if constexpr (Field<T>::type() == FieldType::kChoice)
      (*out_)[f.name] = f.name_of(*f.value);
    else
      (*out_)[f.name] = *f.value;
  }
  template <class F>
  void Visit(const Section<F>& s) {
    json sub = json::object();
    JsonWriteArchive a(&sub);
    s.visit(&a);
    (*out_)[s.name] = std::move(sub);
  }

 private:
  json* out_;
};

/// Reads the fields of `s` present in `r`'s object, marking them read: fields the caller reads
/// by hand (a file's "format", a world's path) can share the object, and r.finish() then
/// rejects every key neither read.
template <class T>
void read_fields(ObjectReader& r, T& s) {
  JsonReadArchive a(&r);
  s.Serialize(&a);
}

/// Adds every field of `s` to the object `out`.
template <class T>
void write_fields(json& out, const T& s) {
  JsonWriteArchive a(&out);
  const_cast<T&>(s).Serialize(&a);  // the writer only reads through the pointers
}

/// Checks a struct read from `where`: field ranges (check_fields), then its own IsValid (for
/// relations between fields) when it has one. Throws InputError naming the field's JSON path.
template <class T>
void validate_settings(const T& s, const ObjectReader& r) {
  std::string error;
  bool ok = check_fields(s, &error);
  if constexpr (requires { s.IsValid(&error); }) ok = ok && s.IsValid(&error);
  if (!ok) throw InputError(r.path(error));
}

/// The settings object at `j` (`where` names it, e.g. "exp.json: sampler"): exactly T's
/// fields, each optional (missing: `base`'s value). Throws InputError naming the JSON path.
template <class T>
T read_settings(const json& j, const std::string& where, T base = T{}) {
  ObjectReader r(j, where);
  read_fields(r, base);
  r.finish();
  validate_settings(base, r);
  return base;
}

/// The settings as a JSON object, every field written.
template <class T>
json settings_json(const T& s) {
  json out = json::object();
  write_fields(out, s);
  return out;
}

}  // namespace ird
