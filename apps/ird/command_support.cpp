#include "command_support.hpp"

#include <charconv>
#include <cmath>
#include <iostream>

#include "ird/io/formats.hpp"

namespace ird::cli {

const CLI::Validator kSeed(
    [](std::string& s) -> std::string {
      std::uint64_t x = 0;
      return parse_whole(s, x) ? "" : "expected an integer in [0, 18446744073709551615], got " + s;
    },
    "SEED");
const CLI::Validator kNonNegativeInteger(
    [](std::string& s) -> std::string {
      long x = 0;
      return parse_whole(s, x) && x >= 0 ? "" : "expected an integer >= 0, got " + s;
    },
    "NONNEGATIVE");
const CLI::Validator kPositiveNumber(
    [](std::string& s) -> std::string {
      double x = 0;
      return parse_whole(s, x) && std::isfinite(x) && x > 0 ? "" : "expected a finite number > 0, got " + s;
    },
    "POSITIVE");

void add_out(CLI::App& app, Common& c, bool required) {
  auto* o = app.add_option("-o,--out", c.out,
                           required ? "Output JSON file" : "Output JSON file (default or '-': standard output)");
  if (required) o->required();
}
void add_seed(CLI::App& app, Common& c) {
  app.add_option("--seed", c.seed, "Seed of every random choice")->check(kSeed)->capture_default_str();
}
void add_threads(CLI::App& app, Common& c) {
  app.add_option("--threads", c.threads, "Threads (0: all cores); results do not depend on it")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
}

std::string out_path(const Common& c) { return c.out.empty() ? "-" : c.out; }
void expect_out(OutputFiles& out, const Common& c) { out.expect(out_path(c), "--out"); }
void emit(OutputFiles& out, const Common& c, const json& j) { out.add(out_path(c), j.dump(1) + "\n", "--out"); }
Execution execution(const Common& c) { return {c.threads, true}; }

Vector read_weights(const std::string& path, const Domain& d) {
  return parse_weights(read_json_file(path), path, d.feature_names(), d.proxy_space());
}

std::vector<std::string> env_names(const World& w) {
  std::vector<std::string> n;
  for (const auto& e : w.environments) n.push_back(e->name());
  return n;
}

void add_proxies_flag(CLI::App& app, int& proxies, const std::string& help) {
  // Before 2026-12-20 `ird infer` named its designed-proxies file -p/--proxies: such a value
  // gets a message that says where the file goes now.
  const CLI::Validator count(
      [](std::string& s) -> std::string {
        long m = 0;
        if (parse_whole(s, m) && m >= 1 && m <= 10000000) return "";
        std::string error = "expected the number of proxies per table, an integer in [1, 10000000], got " + s;
        if (!parse_whole(s, m)) error += " (a designed proxies file is given with -d, --design)";
        return error;
      },
      "M");
  app.add_option("-m,--proxies", proxies, help)->check(count)->capture_default_str();
}

void add_table_flags(CLI::App& app, TableFlags& t) {
  app.add_option("-t,--tables", t.file, "Proxy tables file (default: from the cache, or built now and cached)");
  add_proxies_flag(app, t.size, "Proxies per table when building them");
  app.add_option("--cache-dir", t.cache_dir, "Folder of cached proxy tables")->capture_default_str();
  app.add_flag("--no-cache", t.no_cache, "Build the tables now and cache nothing");
}

std::vector<ProxyTable> load_or_build_tables(const TableFlags& t, const World& w, std::uint64_t seed, int threads) {
  std::vector<ProxyTable> tables;
  if (!t.file.empty()) {
    tables = read_tables_file(t.file, *w.domain, w.environments).second;
  } else {
    ProxySamples proxies = sample_proxies(w.domain->proxy_space(), t.size, seed);
    if (t.no_cache) {
      tables = build_tables(w.environments, proxies, {threads, true});
    } else {
      bool hit = false;
      tables = cached_tables(*w.domain, w.environments, proxies, {threads, true}, t.cache_dir, &hit);
      std::cerr << "proxy tables: " << (hit ? "loaded from the cache in " : "built and cached in ") << t.cache_dir
                << "\n";
    }
  }
  // A table with plans that did not converge or are infeasible says so.
  std::cerr << tables_status_note(tables);
  return tables;
}
}  // namespace ird::cli
