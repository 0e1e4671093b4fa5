// Strict reading of JSON input: every error names the file and the JSON path of the field and
// says what was expected; unknown fields are errors (typos must not be silently ignored).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "ird/core/common.hpp"

namespace ird {

/// Most bytes read_json_file reads: 2 GiB, above the largest file the CLI writes within its
/// flags' ranges (tables of 10^7 proxies, about 1.2 GB) and below what would exhaust memory.
inline constexpr std::uint64_t kMaxInputBytes = 2ULL << 30;

/// Parses a file as JSON. Throws InputError naming the file: when it is missing or a directory,
/// larger than `max_bytes` (a regular file is refused before reading; a pipe or device is
/// parsed as it is read and refused after `max_bytes`), at the byte of a syntax error, at the
/// JSON path of a number too large for a double, or of a key repeated within one object (JSON
/// parsers disagree on which copy wins, so none does).
json read_json_file(const std::string& path, std::uint64_t max_bytes = kMaxInputBytes);

/// Writes JSON to a file (pretty-printed) atomically: a temporary file renamed into place, so
/// an existing file is never left half-written. Throws InputError when the path cannot be
/// opened or replaced (a directory, a missing folder), SystemError when writing to it fails
/// (a full disk).
void write_json_file(const std::string& path, const json& j);
/// Writes text (an SVG, a report) the same way, with the same errors.
void write_text_file(const std::string& path, const std::string& text);

/// View of one JSON object at a path, e.g. "train.json: environments[2]".
class ObjectReader {
 public:
  /// Throws unless `j` is an object.
  ObjectReader(const json& j, std::string where);
  /// Reads an object; checks that every field read was known (call finish() at the end).
  const json& required(const std::string& key);
  const json* optional(const std::string& key);
  /// Typed accessors (throw InputError naming the field on a wrong type or non-finite number).
  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  long integer(const std::string& key, long lo, long hi);
  long integer(const std::string& key, long fallback, long lo, long hi);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  bool boolean(const std::string& key, bool fallback);
  /// Path of a field, for nested readers and messages.
  std::string path(const std::string& key) const;
  const std::string& where() const { return where_; }
  /// Throws naming the first field that was present but never read.
  void finish() const;

 private:
  const json& j_;
  std::string where_;
  std::set<std::string> seen_;
};

/// Checks that `j` is an array; throws naming `where`.
const json& require_array(const json& j, const std::string& where);
/// A finite number; throws naming `where`.
double require_number(const json& j, const std::string& where);
/// An array of `n` finite numbers (n < 0: any length).
Vector require_vector(const json& j, const std::string& where, int n = -1);
/// An object mapping each name to a finite number, exactly the given names.
Vector require_named_vector(const json& j, const std::string& where, const std::vector<std::string>& names);
/// The inverse: {"name": value, ...}.
json named_vector(const Vector& v, const std::vector<std::string>& names);
json to_json_array(const Vector& v);

}  // namespace ird
