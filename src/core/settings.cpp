#include "ird/core/settings.hpp"

#include <charconv>
#include <cmath>

namespace ird {

namespace {
// Shortest text that reads back as x: 1 -> "1", 0.05 -> "0.05", 1e8 -> "100000000".
std::string number_text(double x) {
  if (x == std::floor(x) && std::abs(x) < 1e15) return std::to_string(static_cast<long long>(x));
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(x);
}
}  // namespace

std::string Range::expected(bool integer) const {
  const std::string what = integer ? "an integer" : "a number";
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return what + " in " + (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + (hi_open ? ")" : "]");
  if (has_lo) return what + (lo_open ? " > " : " >= ") + number_text(lo);
  if (has_hi) return what + (hi_open ? " < " : " <= ") + number_text(hi);
  return integer ? what : "a finite number";
}

const char* field_type_name(FieldType t) {
  switch (t) {
    case FieldType::kInteger:
      return "integer";
    case FieldType::kSeed:
      return "seed";
    case FieldType::kNumber:
      return "number";
    case FieldType::kBoolean:
      return "boolean";
    case FieldType::kString:
      return "string";
    case FieldType::kChoice:
      return "choice";
  }
  return "?";
}

namespace detail {
std::string choices_text(const std::vector<std::string>& names) {
  // "\"sco\" or \"nlp\"", "one of \"a\", \"b\", \"c\"".
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? (names.size() == 2 ? " or " : ", or ") : ", ";
    text += "\"" + names[i] + "\"";
  }
  return names.size() > 2 ? "one of " + text : text;
}
}  // namespace detail

}  // namespace ird
