// CSV as the studio's export and `ird study` write it and `ird analyze` reads it: RFC 4180
// (comma-separated, CRLF line ends, a field with a comma, quote, CR or LF quoted, quotes doubled).
#pragma once

#include <string>
#include <vector>

namespace ird {

/// One CSV field, quoted when needed.
std::string csv_field(const std::string& s);
/// One record: its fields, quoted when needed, and CRLF.
std::string csv_line(const std::vector<std::string>& fields);
/// The records of `text` (a UTF-8 byte order mark skipped; CRLF, LF or CR line ends). Strict: a
/// quote inside an unquoted field or an unclosed quoted field is an InputError naming `where`,
/// the row and the field.
std::vector<std::vector<std::string>> parse_csv(const std::string& text, const std::string& where);

}  // namespace ird
