// Reading a text input (a CSV export) with the same bounds as read_json_file: a regular file
// over the limit is refused before reading, a pipe or device is cut off at the limit, and a NUL
// byte, which no text input has, ends the read at once (so `/dev/zero` fails at its first byte).
#pragma once

#include <cstdint>
#include <string>

#include "ird/io/json_reader.hpp"

namespace ird {

/// The whole text of `path`. Throws InputError naming the file when it is missing, a directory
/// ("expected `expected`"), larger than `max_bytes`, unreadable, or holds a NUL byte (its offset).
std::string read_text_file(const std::string& path, const std::string& expected,
                           std::uint64_t max_bytes = kMaxInputBytes);

/// The whole content of `path`, any bytes (a binary file), with the bounds and errors of
/// read_text_file but no NUL check.
std::string read_binary_file(const std::string& path, const std::string& expected,
                             std::uint64_t max_bytes = kMaxInputBytes);

}  // namespace ird
