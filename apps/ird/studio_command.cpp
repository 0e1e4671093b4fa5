#include "studio_command.hpp"

#include <charconv>
#include <filesystem>
#include <iostream>

#include "ird/studio/server.hpp"
#include "ird/studio/store.hpp"

namespace ird::cli {

namespace {

// As in command_support.cpp: whole-string integers, so "8080x" or "-1" are refused with a message.
const CLI::Validator kPort(
    [](std::string& s) -> std::string {
      int x = -1;
      auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
      return ec == std::errc() && end == s.data() + s.size() && x >= 0 && x <= 65535
                 ? ""
                 : "expected an integer in [0, 65535] (0: any free port), got " + s;
    },
    "PORT");
const CLI::Validator kNonEmpty(
    [](std::string& s) -> std::string { return s.empty() ? "expected a non-empty value" : ""; }, "TEXT");

}  // namespace

Command add_studio(CLI::App& app) {
  auto o = std::make_shared<studio::StudioOptions>();
  app.add_option("--port", o->port, "TCP port (0: any free port, printed)")->check(kPort)->capture_default_str();
  app.add_option("--host", o->host, "Address to listen on (default loopback: the studio has no TLS or accounts)")
      ->check(kNonEmpty)
      ->capture_default_str();
  app.add_option("--db", o->db, "SQLite database of sessions and studies (created if missing)")
      ->check(kNonEmpty)
      ->capture_default_str();
  app.add_option("--project", o->projects, "Project file (ird.project; repeatable; default: the bundled grid and arm)")
      ->check(CLI::ExistingFile);
  app.add_option("--web", o->web_dir, "Folder of the built front end (default: web/dist in the bundled data folder)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--cache-dir", o->cache_dir, "Folder of cached proxy tables (default: as the other commands)");
  auto backup = std::make_shared<std::string>();
  app.add_option("--backup", *backup,
                 "Write a consistent copy of --db to this file and exit, without serving (SQLite's online "
                 "backup: safe while a server uses the database)")
      ->check(kNonEmpty);
  return [o, backup] {
    if (!backup->empty()) {
      if (!std::filesystem::is_regular_file(o->db)) throw InputError("--db " + o->db + ": no such database");
      studio::Store(o->db, {}).backup(*backup);
      std::cerr << "ird studio: " << o->db << " copied to " << *backup << "\n";
      return;
    }
    // The database is a regular file (or a new one): SQLite would open a device too, and put
    // its -wal and -shm files beside it. Nor may it be a project file the studio reads.
    if (o->db != ":memory:") {
      namespace fs = std::filesystem;
      std::error_code ec;
      const fs::file_status st = fs::status(o->db, ec);
      if (fs::exists(st) && !fs::is_regular_file(st))
        throw InputError("--db " + o->db + ": expected a database file, got " +
                         (fs::is_directory(st) ? "a directory" : "a device or pipe"));
      for (const auto& project : o->projects)
        if (fs::exists(st) && fs::equivalent(project, o->db, ec))
          throw InputError("--db " + o->db + ": is also a --project file; give the database its own file");
    }
    const int code = studio::run_studio(*o);
    if (code != 0) std::exit(code);
  };
}

}  // namespace ird::cli
