// What the `ird` subcommands share: the common flags (--out, --seed, --threads), flag checks
// whose messages say what was expected, where proxy tables come from (a file, the cache, or
// planning now), and settings checks that name a field by its flag.
#pragma once

#include <CLI/CLI.hpp>
#include <cctype>
#include <cstdint>
#include <string>
#include <vector>

#include "flags.hpp"
#include "ird/core/domain.hpp"
#include "ird/core/parallel.hpp"
#include "ird/io/output_files.hpp"
#include "ird/io/world_file.hpp"
#include "ird/tables/proxy_table.hpp"
#include "ird/tables/table_cache.hpp"

namespace ird::cli {

// Flags most commands share; each command's state lives in a shared_ptr captured by its run
// function, since CLI11 writes flag values into it during parsing.
struct Common {
  std::string out;
  std::uint64_t seed = 1;
  int threads = 0;
};

// Flag checks whose messages say what was expected. CLI11's NonNegativeNumber and
// PositiveNumber print their range with the largest double written out in full, and an unsigned
// option silently wraps "-1" (or saturates on overflow), so seeds are checked here too.
// CLI::Range lets NaN through (every comparison with NaN is false), so every double flag takes
// one of the number checks below, which reject "nan" and "inf".
extern const CLI::Validator kSeed;
extern const CLI::Validator kNonNegativeInteger;
extern const CLI::Validator kPositiveNumber;

void add_out(CLI::App& app, Common& c, bool required = false);
void add_seed(CLI::App& app, Common& c);
void add_threads(CLI::App& app, Common& c);

// A command's outputs are written together at its end (OutputFiles::commit), so a command
// that fails leaves every output as it was; each is checked before the work starts.
std::string out_path(const Common& c);
void expect_out(OutputFiles& out, const Common& c);
void emit(OutputFiles& out, const Common& c, const json& j);
// How a command runs: its --threads, progress on stderr when that is a terminal.
Execution execution(const Common& c);

Vector read_weights(const std::string& path, const Domain& d);
std::vector<std::string> env_names(const World& w);

// Checks settings before any work, naming a field by its flag ("samples: ..." is reported as
// "--samples: ...").
template <class T>
void check_flags(const T& settings, const std::string& command, const FlagOptions& flags = {}) {
  std::string error;
  if (settings.IsValid(&error)) return;
  // The field the message starts with, and every field with a compound name it mentions (a
  // whole word: "min_feasible ... max_feasible"), become their flags.
  auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; };
  for (const FieldInfo& f : describe_fields(settings)) {
    const std::string flag = flag_name(flags.prefix + f.name);
    for (std::size_t at = error.find(f.name); at != std::string::npos; at = error.find(f.name, at + 1)) {
      const std::size_t end = at + f.name.size();
      if ((at > 0 && (word(error[at - 1]) || error[at - 1] == '-')) || (end < error.size() && word(error[end])))
        continue;
      if (at > 0 && f.name.find('_') == std::string::npos) continue;
      error.replace(at, f.name.size(), flag);
      at += flag.size() - 1;
    }
  }
  throw InputError(command + ": " + error);
}

// The number of proxies per table, M: `-m, --proxies`, the name of the same setting in every
// settings file ("proxies") and in the field-list flags of `ird generate` and `ird demo`.
void add_proxies_flag(CLI::App& app, int& proxies, const std::string& help);

// Where a command's proxy tables come from: a file, the on-disk cache, or planning now.
struct TableFlags {
  std::string file;
  int size = 10000;
  std::string cache_dir = default_table_cache_dir();
  bool no_cache = false;
};
void add_table_flags(CLI::App& app, TableFlags& t);
std::vector<ProxyTable> load_or_build_tables(const TableFlags& t, const World& w, std::uint64_t seed, int threads);

}  // namespace ird::cli
