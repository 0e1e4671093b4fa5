// Proxy tables cached on disk: planning every proxy is the expensive step (minutes for the
// arm), so tables are kept under a key of everything they depend on, and a second inference
// on the same environments plans nothing.
#pragma once

#include <string>

#include "ird/tables/proxy_table.hpp"

namespace ird {

/// Key of a table set: FNV-1a (hex) over the domain's settings, each environment's
/// fingerprint, and the proxies (seed, count and every weight's bits).
std::string table_cache_key(const Domain& domain, const EnvironmentSet& envs, const ProxySamples& proxies);

/// Where tables are cached: $IRD_CACHE_DIR, else $XDG_CACHE_HOME/ird, else $HOME/.cache/ird.
std::string default_table_cache_dir();

/// The tables for (envs, proxies): read from `dir`/tables-KEY.npz (binary tables) when present and valid,
/// else built and written there (atomically). A cache file that fails to load (edited,
/// truncated) is rebuilt, with a note on stderr. `hit` (if given) tells which happened.
std::vector<ProxyTable> cached_tables(const Domain& domain, const EnvironmentSet& envs, const ProxySamples& proxies,
                                      const Execution& execution, const std::string& dir, bool* hit = nullptr);

}  // namespace ird
