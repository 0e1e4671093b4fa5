#include "ird/tables/table_cache.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "ird/io/world_file.hpp"

namespace ird {

namespace {
void fnv(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
}
}  // namespace

std::string table_cache_key(const Domain& domain, const EnvironmentSet& envs, const ProxySamples& proxies) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  // How tables are built, part of the key: bump it when build_tables or a planner changes what
  // it returns for the same inputs, so a cache never serves the old tables as the new.
  const std::string build = "tables 5: the arm's raced screened starts";
  fnv(h, build.data(), build.size());
  const std::string spec = domain.to_json().dump();
  fnv(h, spec.data(), spec.size());
  for (const auto& e : envs) {
    const std::string f = fingerprint(*e);
    fnv(h, f.data(), f.size());
  }
  fnv(h, &proxies.seed, sizeof proxies.seed);
  const long m = proxies.size(), k = proxies.weights.cols();
  fnv(h, &m, sizeof m);
  fnv(h, proxies.weights.data(), sizeof(double) * static_cast<std::size_t>(m * k));
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string default_table_cache_dir() {
  if (const char* d = std::getenv("IRD_CACHE_DIR"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/ird";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/ird";
  return ".ird-cache";
}

std::vector<ProxyTable> cached_tables(const Domain& domain, const EnvironmentSet& envs, const ProxySamples& proxies,
                                      const Execution& execution, const std::string& dir, bool* hit) {
  // Binary (.npz): loading 10^5 proxies' tables takes milliseconds, not the JSON's second.
  // A cache written before the binary format (tables-KEY.json, the same key) is read once and
  // turned into the binary file, so an upgrade does not replan (minutes for the arm).
  const std::string stem = dir + "/tables-" + table_cache_key(domain, envs, proxies);
  const std::string path = stem + ".npz", old_json = stem + ".json";
  for (const std::string& file : {path, old_json}) {
    if (!std::filesystem::exists(file)) continue;
    try {
      auto loaded = read_tables_file(file, domain, envs);
      if (loaded.first.weights == proxies.weights) {
        if (file == old_json) {
          write_tables_file(path, loaded.first, loaded.second);
          std::error_code ec;
          std::filesystem::remove(old_json, ec);  // a stale copy left behind costs only disk
        }
        if (hit) *hit = true;
        return std::move(loaded.second);
      }
    } catch (const InputError& e) {
      std::cerr << "ird: note: rebuilding a cached table that did not load (" << e.what() << ")\n";
    }
  }
  if (hit) *hit = false;
  auto tables = build_tables(envs, proxies, execution);
  write_tables_file(path, proxies, tables);
  return tables;
}

}  // namespace ird
