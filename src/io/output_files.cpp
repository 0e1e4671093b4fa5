#include "ird/io/output_files.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "ird/core/common.hpp"

namespace ird {

namespace fs = std::filesystem;

namespace {

// "--out: cannot write PATH: WHY" (no flag: "cannot write PATH: WHY").
InputError cannot_write(const std::string& flag, const std::string& path, const std::string& why) {
  return InputError((flag.empty() ? "" : flag + ": ") + "cannot write " + path + ": " + why);
}

// The path was fine (it opened) but the system failed, e.g. a full disk: not bad input
// (SystemError, exit 3), with the system's reason.
SystemError write_failed(const std::string& flag, const std::string& path, int reason) {
  return SystemError((flag.empty() ? "" : flag + ": ") + "cannot write " + path +
                     ": write failed: " + (reason ? std::strerror(reason) : "unknown reason"));
}

}  // namespace

OutputFiles::OutputFiles(std::vector<std::pair<std::string, std::string>> inputs) : inputs_(std::move(inputs)) {}

OutputFiles::~OutputFiles() { remove_temporaries(); }

void OutputFiles::remove_temporaries() {
  for (Output& o : outputs_)
    if (!o.temporary.empty()) {
      std::error_code ignored;
      fs::remove(o.temporary, ignored);
      o.temporary.clear();
    }
}

OutputFiles::Output& OutputFiles::check(const std::string& path, const std::string& flag) {
  for (Output& o : outputs_)
    if (o.path == path) return o;
  Output o{path, path, flag, "", false, false, ""};
  if (path.empty()) throw cannot_write(flag, "\"\"", "expected a file name");
  if (path == "-") {
    o.device = true;
  } else {
    std::error_code ec;
    fs::path target(path);
    // A symbolic link: replace the file it points to, keep the link.
    if (fs::is_symlink(fs::symlink_status(target, ec))) target = fs::weakly_canonical(target, ec);
    o.target = target.string();
    const fs::file_status status = fs::status(target, ec);
    if (fs::is_directory(status)) throw cannot_write(flag, path, "it is a directory, expected a file");
    if (fs::exists(status)) {
      // A device or pipe (/dev/null, /dev/stdout) is written in place, never replaced.
      o.device = !fs::is_regular_file(status);
    } else {
      // Missing folders are created on commit, but a file where a folder must be is an error.
      for (fs::path up = target.parent_path(); !up.empty(); up = up.parent_path()) {
        const fs::file_status s = fs::status(up, ec);
        if (fs::exists(s)) {
          if (!fs::is_directory(s)) throw cannot_write(flag, path, up.string() + " is not a directory");
          break;
        }
        if (up == up.parent_path()) break;
      }
    }
    // Never overwrite what the command reads, nor write one file twice.
    if (!o.device && fs::exists(status)) {
      for (const auto& [input_flag, input] : inputs_)
        if (!input.empty() && input != "-" && fs::equivalent(input, target, ec))
          throw cannot_write(flag, path, "it is also an input (" + input_flag + "); write the output elsewhere");
    }
    const fs::path canonical = fs::weakly_canonical(target, ec);
    for (const Output& other : outputs_)
      if (!other.device && !o.device && fs::weakly_canonical(other.target, ec) == canonical)
        throw cannot_write(flag, path, "it is also the output of " + other.flag);
  }
  outputs_.push_back(std::move(o));
  return outputs_.back();
}

void OutputFiles::expect(const std::string& path, const std::string& flag) { check(path, flag); }

void OutputFiles::add(const std::string& path, std::string text, const std::string& flag) {
  Output& o = check(path, flag);
  o.text = std::move(text);
  o.added = true;
}

void OutputFiles::commit() {
  // 1. Every regular file to a temporary beside its target (same file system, so the rename
  //    below is atomic); a temporary name of our own (pid), so concurrent writers never collide.
  for (Output& o : outputs_) {
    if (!o.added || o.device) continue;
    const fs::path target(o.target);
    std::error_code ec;
    if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
    o.temporary = o.target + ".tmp." + std::to_string(::getpid());
    std::ofstream out(o.temporary, std::ios::binary);
    if (!out) {
      o.temporary.clear();
      remove_temporaries();
      throw cannot_write(o.flag, o.path, "cannot open a file there for writing");
    }
    errno = 0;
    out << o.text;
    out.close();
    if (!out) {
      const int reason = errno;
      remove_temporaries();
      throw write_failed(o.flag, o.path, reason);
    }
  }
  // 2. Devices and standard output, written in place: a failure here still replaces nothing.
  for (Output& o : outputs_) {
    if (!o.added || !o.device) continue;
    if (o.path == "-") {
      errno = 0;
      std::cout << o.text << std::flush;
      if (!std::cout) {
        const int reason = errno;
        remove_temporaries();
        throw write_failed(o.flag, "standard output", reason);
      }
      continue;
    }
    std::ofstream out(o.target, std::ios::binary);
    if (!out) {
      remove_temporaries();
      throw cannot_write(o.flag, o.path, "cannot open it for writing");
    }
    errno = 0;
    out << o.text;
    out.flush();
    if (!out) {
      const int reason = errno;
      remove_temporaries();
      throw write_failed(o.flag, o.path, reason);
    }
  }
  // 3. Rename the temporaries into place.
  std::string replaced;
  for (Output& o : outputs_) {
    if (o.temporary.empty()) continue;
    std::error_code ec;
    fs::rename(o.temporary, o.target, ec);
    if (ec) {
      remove_temporaries();
      throw cannot_write(o.flag, o.path,
                         "cannot replace the file: " + ec.message() +
                             (replaced.empty() ? "" : " (already replaced:" + replaced + ")"));
    }
    o.temporary.clear();
    replaced += " " + o.path;
  }
  for (Output& o : outputs_) o.added = false;
}

}  // namespace ird
