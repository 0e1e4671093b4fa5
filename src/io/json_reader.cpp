#include "ird/io/json_reader.hpp"
#include "ird/io/json_text.hpp"

#include "ird/io/output_files.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <sstream>

namespace ird {

namespace {

// At most `n` characters of `s` (an input quoted in a message), marked when cut.
std::string quote_prefix(const std::string& s, std::size_t n = 200) {
  return s.size() <= n ? s : s.substr(0, n) + "...";
}

// Where the parser is in a document, kept up to date by a parser callback: one frame per open
// object or array, for the JSON path in messages (e.g. "environments[2].start[0]") and for the
// keys already seen in each open object.
class JsonPosition {
 public:
  // Follows one parser event; throws InputError (naming `file` and the path) on a key that
  // repeats within its object: nlohmann keeps the last silently, which hides typos and merges.
  void follow(json::parse_event_t event, const json& parsed, const std::string& file) {
    switch (event) {
      case json::parse_event_t::object_start:
        stack_.push_back({false, 0, "", {}});
        break;
      case json::parse_event_t::array_start:
        stack_.push_back({true, 0, "", {}});
        break;
      case json::parse_event_t::key:
        if (!stack_.empty()) {
          Frame& f = stack_.back();
          f.key = parsed.get<std::string>();
          if (!f.keys.insert(f.key).second)
            throw InputError(file + ": " + path() + ": duplicate key \"" + quote_prefix(f.key) +
                             "\" (a key may appear only once in an object)");
        }
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!stack_.empty()) stack_.pop_back();
        [[fallthrough]];  // a finished object or array is a value of its parent
      case json::parse_event_t::value:
        if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
        break;
    }
  }
  // JSON path of the value being parsed, "" at the top level.
  std::string path() const {
    std::string p;
    for (const Frame& f : stack_) {
      if (f.array)
        p += "[" + std::to_string(f.index) + "]";
      else
        p += (p.empty() ? "" : ".") + quote_prefix(f.key);
    }
    return p;
  }

 private:
  struct Frame {
    bool array;
    long index;                  ///< arrays: index of the value being parsed
    std::string key;             ///< objects: key of the value being parsed
    std::set<std::string> keys;  ///< objects: every key so far
  };
  std::vector<Frame> stack_;
};

}  // namespace

namespace {

// A stream buffer over a file descriptor that hands out at most `cap` bytes, for inputs that
// are not regular files (pipes, devices): the parser reads as it goes, so a device that never
// ends (/dev/zero) fails at its first byte and an endless pipe stops at the cap.
class CappedInput : public std::streambuf {
 public:
  CappedInput(int fd, std::uint64_t cap) : fd_(fd), cap_(cap) {}
  bool hit_cap() const { return hit_cap_; }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (read_ >= cap_) {
      char probe;  // is there more than the cap?
      hit_cap_ = ::read(fd_, &probe, 1) > 0;
      return traits_type::eof();
    }
    const auto want = static_cast<std::size_t>(std::min<std::uint64_t>(sizeof buffer_, cap_ - read_));
    ssize_t got;
    do got = ::read(fd_, buffer_, want);
    while (got < 0 && errno == EINTR);
    if (got <= 0) return traits_type::eof();
    read_ += static_cast<std::uint64_t>(got);
    setg(buffer_, buffer_, buffer_ + got);
    return traits_type::to_int_type(*gptr());
  }

 private:
  int fd_;
  std::uint64_t cap_, read_ = 0;
  bool hit_cap_ = false;
  char buffer_[1 << 16];
};

std::string byte_limit(std::uint64_t bytes) {
  return std::to_string(bytes) + " bytes" +
         (bytes % (1ULL << 20) == 0 ? " (" + std::to_string(bytes >> 20) + " MiB)" : std::string());
}

}  // namespace

namespace {

// Runs `parse(follow)` with a parser callback that tracks the JSON path and refuses repeated
// keys, and turns nlohmann's errors into InputErrors naming `where` (quoting at most ~200
// characters of the input: nlohmann's message quotes the last token read, which can be all of it).
template <class Parse>
json parse_checked(const std::string& where, Parse&& parse) {
  JsonPosition at;
  auto follow = [&at, &where](int, json::parse_event_t event, json& parsed) {
    at.follow(event, parsed, where);
    return true;
  };
  try {
    return parse(follow);
  } catch (const json::parse_error& e) {
    throw InputError(where + ": malformed JSON at byte " + std::to_string(e.byte) + ": " + quote_prefix(e.what()));
  } catch (const json::out_of_range& e) {
    // A number literal too large for a double (e.g. 1e999): nlohmann refuses it while parsing.
    std::string what = e.what();
    auto open = what.find('\''), close = what.rfind('\'');
    std::string literal = open != std::string::npos && close > open ? what.substr(open + 1, close - open - 1) : what;
    std::string path = at.path();
    throw InputError(where + ": " + (path.empty() ? "" : path + ": ") + "expected a finite number, got " +
                     quote_prefix(literal));
  }
}

}  // namespace

json read_json_file(const std::string& path, std::uint64_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::is_directory(status)) throw InputError(path + ": is a directory, expected a JSON file");
  return parse_checked(path, [&](auto& follow) -> json {
    if (fs::is_regular_file(status)) {
      // A regular file: refuse it whole when it is too large, else read it at once.
      const std::uintmax_t size = fs::file_size(path, ec);
      if (!ec && size > max_bytes)
        throw InputError(path + ": is " + std::to_string(size) + " bytes, more than the " + byte_limit(max_bytes) +
                         " an input file may have");
      std::ifstream in(path, std::ios::binary);
      if (!in) throw InputError(path + ": cannot open file for reading");
      std::string text(static_cast<std::size_t>(ec ? 0 : size), '\0');
      in.read(text.data(), static_cast<std::streamsize>(text.size()));
      text.resize(static_cast<std::size_t>(in.gcount()));
      return json::parse(text, follow);
    }
    // A pipe or device: parse while reading, at most max_bytes.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(path + ": cannot open file for reading");
    struct Closer {
      int fd;
      ~Closer() { ::close(fd); }
    } closer{fd};
    CappedInput buffer(fd, max_bytes);
    std::istream in(&buffer);
    const std::string too_long = path + ": more than " + byte_limit(max_bytes) + ", the most an input may have";
    try {
      json parsed = json::parse(in, follow);
      if (buffer.hit_cap()) throw InputError(too_long);  // complete, but more follows
      return parsed;
    } catch (const json::parse_error&) {
      if (buffer.hit_cap()) throw InputError(too_long);
      throw;
    }
  });
}

json parse_json_text(const std::string& text, const std::string& where) {
  return parse_checked(where, [&](auto& follow) -> json { return json::parse(text, follow); });
}

void write_json_file(const std::string& path, const json& j) { write_text_file(path, j.dump(1) + "\n"); }

void write_text_file(const std::string& path, const std::string& text) {
  OutputFiles out;
  out.add(path, text, "");
  out.commit();
}

namespace {
std::string type_name(const json& j) { return j.type_name(); }
}  // namespace

ObjectReader::ObjectReader(const json& j, std::string where) : j_(j), where_(std::move(where)) {
  if (!j_.is_object()) throw InputError(where_ + ": expected a JSON object, got " + type_name(j_));
}

std::string ObjectReader::path(const std::string& key) const {
  // "file.json" + "a" -> "file.json: a"; "file.json: a" + "b" -> "file.json: a.b".
  return where_ + (where_.find(": ") == std::string::npos ? ": " : ".") + key;
}

const json& ObjectReader::required(const std::string& key) {
  auto it = j_.find(key);
  if (it == j_.end()) throw InputError(path(key) + ": missing required field");
  seen_.insert(key);
  return *it;
}

const json* ObjectReader::optional(const std::string& key) {
  auto it = j_.find(key);
  if (it == j_.end()) return nullptr;
  seen_.insert(key);
  return &*it;
}

double ObjectReader::number(const std::string& key) { return require_number(required(key), path(key)); }

double ObjectReader::number(const std::string& key, double fallback) {
  const json* v = optional(key);
  return v ? require_number(*v, path(key)) : fallback;
}

long ObjectReader::integer(const std::string& key, long lo, long hi) {
  const json& v = required(key);
  if (!v.is_number_integer()) throw InputError(path(key) + ": expected an integer, got " + quote_prefix(v.dump()));
  // Compare in the literal's own signedness: get<long>() would wrap a huge unsigned literal.
  bool in_range;
  if (v.is_number_unsigned()) {
    auto u = v.get<std::uint64_t>();
    in_range = hi >= 0 && u <= static_cast<std::uint64_t>(hi) && (lo <= 0 || u >= static_cast<std::uint64_t>(lo));
  } else {
    in_range = v.get<long>() >= lo && v.get<long>() <= hi;
  }
  if (!in_range)
    throw InputError(path(key) + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "], got " + v.dump());
  long x = v.get<long>();
  return x;
}

long ObjectReader::integer(const std::string& key, long fallback, long lo, long hi) {
  return j_.contains(key) ? integer(key, lo, hi) : fallback;
}

std::string ObjectReader::string(const std::string& key) {
  const json& v = required(key);
  if (!v.is_string()) throw InputError(path(key) + ": expected a string, got " + type_name(v));
  return v.get<std::string>();
}

std::string ObjectReader::string(const std::string& key, const std::string& fallback) {
  return j_.contains(key) ? string(key) : fallback;
}

bool ObjectReader::boolean(const std::string& key, bool fallback) {
  const json* v = optional(key);
  if (!v) return fallback;
  if (!v->is_boolean()) throw InputError(path(key) + ": expected true or false, got " + quote_prefix(v->dump()));
  return v->get<bool>();
}

void ObjectReader::finish() const {
  for (auto it = j_.begin(); it != j_.end(); ++it)
    if (!seen_.count(it.key())) throw InputError(path(quote_prefix(it.key())) + ": unknown field");
}

const json& require_array(const json& j, const std::string& where) {
  if (!j.is_array()) throw InputError(where + ": expected an array, got " + j.type_name());
  return j;
}

double require_number(const json& j, const std::string& where) {
  // JSON has no NaN or infinity (read_json_file rejects overflowing literals like 1e999, but
  // JSON built in memory may still hold them).
  if (!j.is_number()) throw InputError(where + ": expected a number, got " + j.dump());
  double x = j.get<double>();
  if (!std::isfinite(x)) throw InputError(where + ": expected a finite number, got " + j.dump());
  return x;
}

Vector require_vector(const json& j, const std::string& where, int n) {
  require_array(j, where);
  if (n >= 0 && static_cast<int>(j.size()) != n)
    throw InputError(where + ": expected " + std::to_string(n) + " numbers, got " + std::to_string(j.size()));
  Vector v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = require_number(j[i], where + "[" + std::to_string(i) + "]");
  return v;
}

Vector require_named_vector(const json& j, const std::string& where, const std::vector<std::string>& names) {
  if (j.is_array()) return require_vector(j, where, static_cast<int>(names.size()));
  ObjectReader r(j, where);
  Vector v(static_cast<Eigen::Index>(names.size()));
  for (std::size_t i = 0; i < names.size(); ++i) v[static_cast<Eigen::Index>(i)] = r.number(names[i]);
  r.finish();
  return v;
}

json named_vector(const Vector& v, const std::vector<std::string>& names) {
  json out = json::object();
  for (std::size_t i = 0; i < names.size(); ++i) out[names[i]] = v[static_cast<Eigen::Index>(i)];
  return out;
}

json to_json_array(const Vector& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

}  // namespace ird
