// Checks that hold for every settings struct with a field list (ird/core/settings.hpp), written
// once and run per struct: non-default values survive write -> read, every bound of every
// field is enforced by the JSON reader with an error naming the JSON path, wrong types and
// unknown keys are rejected.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ird/core/settings.hpp"
#include "ird/io/settings_json.hpp"

namespace ird::testing {

// Sets every field to an allowed value other than its current one.
class ChangeArchive {
 public:
  template <class T>
  void Visit(const Field<T>& f) {
    constexpr FieldType type = Field<T>::type();
    T& v = *f.value;
    if constexpr (type == FieldType::kBoolean)
      v = !v;
    else if constexpr (type == FieldType::kString)
      v += "x";
    else if constexpr (type == FieldType::kSeed)
      v = v + 12345;
    else if constexpr (type == FieldType::kChoice) {
      for (const auto& o : f.options)
        if (o.second != v) {
          v = o.second;
          break;
        }
    } else {
      // Up by one (or a little) if allowed, else down: a value inside the range, != before.
      const double step = type == FieldType::kInteger ? 1.0 : std::max(1e-3, std::abs(static_cast<double>(v)) * 0.01);
      const double up = static_cast<double>(v) + step, down = static_cast<double>(v) - step;
      v = static_cast<T>(f.limits.contains(up) ? up : down);
      ++changed;
    }
  }
  template <class F>
  void Visit(const Section<F>& s) {
    s.visit(this);
  }
  int changed = 0;
};

// Values just outside each finite bound of each number field: {JSON path, value, expected}.
struct Violation {
  std::string path;
  json value;
  std::string expected;
};
class ViolationArchive {
 public:
  explicit ViolationArchive(std::vector<Violation>* out, std::string prefix = "")
      : out_(out), prefix_(std::move(prefix)) {}
  template <class T>
  void Visit(const Field<T>& f) {
    constexpr FieldType type = Field<T>::type();
    const std::string path = prefix_ + f.name;
    if constexpr (type == FieldType::kInteger || type == FieldType::kNumber) {
      const Range& r = f.limits;
      const bool integer = type == FieldType::kInteger;
      auto outside = [&](double bound, bool open, double dir) {
        // An open bound itself is outside; a closed one: the next integer, or a bit beyond.
        double x = open ? bound : bound + dir * (integer ? 1.0 : std::max(1e-6, std::abs(bound) * 1e-6));
        out_->push_back({path, integer ? json(static_cast<std::int64_t>(x)) : json(x), f.expected()});
      };
      if (std::isfinite(r.lo)) outside(r.lo, r.lo_open, -1);
      if (std::isfinite(r.hi)) outside(r.hi, r.hi_open, +1);
      // A wrong type: a string where a number belongs.
      out_->push_back({path, json("3"), f.expected()});
      if (integer) out_->push_back({path, json(1.5), f.expected()});
    } else if constexpr (type == FieldType::kSeed) {
      out_->push_back({path, json(-1), f.expected()});
    } else if constexpr (type == FieldType::kBoolean) {
      out_->push_back({path, json(1), f.expected()});
    } else if constexpr (type == FieldType::kChoice) {
      out_->push_back({path, json("no-such-choice"), f.expected()});
    } else {
      out_->push_back({path, json(1), f.expected()});
    }
  }
  template <class F>
  void Visit(const Section<F>& s) {
    ViolationArchive sub(out_, prefix_ + s.name + ".");
    s.visit(&sub);
  }

 private:
  std::vector<Violation>* out_;
  std::string prefix_;
};

// Sets a value at a dotted path in a JSON object, creating objects on the way.
inline void set_path(json& j, const std::string& path, const json& value) {
  json* at = &j;
  std::size_t start = 0;
  for (std::size_t dot; (dot = path.find('.', start)) != std::string::npos; start = dot + 1)
    at = &(*at)[path.substr(start, dot - start)];
  (*at)[path.substr(start)] = value;
}

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

/// Every check above for settings struct T (whose fields must each have a changeable value).
template <class T>
void check_settings_struct(const T& defaults = T{}) {
  SCOPED_TRACE(T::kSettingsName);
  // 1. Round trip of non-default values; the defaults read from {} are the struct's.
  T changed = defaults;
  ChangeArchive change;
  changed.Serialize(&change);
  const json written = settings_json(changed);
  EXPECT_NE(written, settings_json(defaults));
  const T read = read_settings<T>(written, "t.json");
  EXPECT_EQ(settings_json(read), written);
  EXPECT_EQ(settings_json(read_settings<T>(json::object(), "t.json")), settings_json(T{}));
  std::vector<FieldInfo> info = describe_fields(read), want = describe_fields(changed);
  ASSERT_EQ(info.size(), want.size());
  for (std::size_t i = 0; i < info.size(); ++i) EXPECT_EQ(info[i].default_value, want[i].default_value) << info[i].name;
  // 2. Every bound and type, with the JSON path and the expected text in the message.
  std::vector<Violation> violations;
  ViolationArchive v(&violations);
  changed.Serialize(&v);
  ASSERT_FALSE(violations.empty());
  for (const Violation& bad : violations) {
    json j = json::object();
    set_path(j, bad.path, bad.value);
    const std::string e = error_of([&] { read_settings<T>(j, "t.json"); });
    EXPECT_EQ(e, "t.json: " + bad.path + ": expected " + bad.expected + ", got " + bad.value.dump());
  }
  // 3. Unknown keys, at the top and in every section.
  EXPECT_EQ(error_of([] {
              read_settings<T>(json{{"no_such_field", 1}}, "t.json");
            }),
            "t.json: no_such_field: unknown field");
  for (const FieldInfo& f : describe_fields(defaults)) {
    const auto dot = f.name.rfind('.');
    if (dot == std::string::npos) continue;
    json j = json::object();
    set_path(j, f.name.substr(0, dot) + ".typo", 1);
    EXPECT_EQ(error_of([&] { read_settings<T>(j, "t.json"); }),
              "t.json: " + f.name.substr(0, dot) + ".typo: unknown field");
  }
}

}  // namespace ird::testing
