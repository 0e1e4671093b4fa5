// Proxy tables as files: JSON (ird.proxy_tables) or, by the extension .npz, NumPy's archive of
// .npy arrays with a JSON header (ird.proxy_tables_npz; docs/formats.md, "Binary proxy tables").
#include <algorithm>
#include <cmath>
#include <limits>

#include "ird/io/npz.hpp"
#include "ird/io/text_file.hpp"
#include "ird/io/world_file.hpp"
#include "ird/tables/proxy_table.hpp"

namespace ird {

namespace {

constexpr int kNpzVersion = 1;
constexpr const char* kNpzFormat = "ird.proxy_tables_npz";
// The header holds the distinct trajectories, not the M-sized arrays: 256 MiB is far above
// what 10^7 proxies' tables need, and bounds what a forged archive can make us parse.
constexpr std::uint64_t kMaxHeaderBytes = 256ULL << 20;

std::string features_member(std::size_t e) { return "features_" + std::to_string(e) + ".npy"; }

std::string number_text(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

bool is_npz_path(const std::string& path) { return path.size() >= 4 && path.compare(path.size() - 4, 4, ".npz") == 0; }

std::string tables_npz(const ProxySamples& proxies, const std::vector<ProxyTable>& tables) {
  const std::int64_t m = proxies.size(), k = proxies.weights.cols(), n_env = static_cast<std::int64_t>(tables.size());
  // The header: everything but the arrays, the distinct trajectories in the domain's JSON.
  json ts = json::array();
  for (const auto& t : tables) {
    IRD_CHECK(t.num_proxies() == m, "a table of another proxy count");
    IRD_CHECK(static_cast<int>(t.fixed_reward.size()) == t.num_distinct(), "one fixed reward per trajectory");
    json trajs = json::array();
    for (int i = 0; i < t.num_distinct(); ++i)
      trajs.push_back({{"trajectory", t.trajectories[i]->to_json()},
                       {"fixed_reward", t.fixed_reward[i]},
                       {"status", plan_status_name(t.status[i])}});
    ts.push_back({{"environment", t.environment},
                  {"fingerprint", t.fingerprint},
                  {"plan_status", t.plan_counts.to_json()},
                  {"trajectories", trajs}});
  }
  const json header = {{"format", kNpzFormat}, {"version", kNpzVersion}, {"proxy_seed", proxies.seed},
                       {"proxies", m},         {"features", k},          {"tables", ts}};
  NpzWriter w;
  w.add_raw("header.json", header.dump() + "\n");
  w.add_array("proxies.npy", proxies.weights.data(), {m, k});
  std::vector<std::int32_t> assignment(static_cast<std::size_t>(n_env * m));
  for (std::int64_t e = 0; e < n_env; ++e)
    std::copy(tables[e].assignment.begin(), tables[e].assignment.end(), assignment.begin() + e * m);
  w.add_array("assignment.npy", assignment.data(), {n_env, m});
  for (std::size_t e = 0; e < tables.size(); ++e)
    w.add_array(features_member(e), tables[e].features.data(), {tables[e].features.rows(), k});
  return w.finish();
}

std::pair<ProxySamples, std::vector<ProxyTable>> parse_tables_npz(std::string_view bytes, const std::string& where,
                                                                  const Domain& domain, const EnvironmentSet& envs) {
  NpzReader z(bytes, where);
  const std::size_t n_env = envs.size();
  const int k = domain.num_features();
  // Exactly the members ird writes: a member ird does not know is an error, as an unknown
  // JSON field is.
  for (const std::string& name : z.names()) {
    bool known = name == "header.json" || name == "proxies.npy" || name == "assignment.npy";
    for (std::size_t e = 0; e < n_env && !known; ++e) known = name == features_member(e);
    if (!known)
      throw InputError(where + ": unexpected member \"" + name + "\" (expected header.json, proxies.npy, " +
                       "assignment.npy and features_0.npy .. features_" + std::to_string(n_env - 1) + ".npy)");
  }

  // The header.
  const std::string hw = where + " (header.json)";
  const std::string header_text = z.raw("header.json", kMaxHeaderBytes);
  json header;
  try {
    header = json::parse(header_text);
  } catch (const json::parse_error& e) {
    throw InputError(hw + ": not JSON: " + e.what());
  }
  ObjectReader r(header, hw);
  if (r.string("format") != kNpzFormat) throw InputError(r.path("format") + ": expected \"" + kNpzFormat + "\"");
  const json& version = r.required("version");
  if (!version.is_number_integer() || version.get<long>() != kNpzVersion)
    throw InputError(r.path("version") + ": format version " + version.dump() + "; this ird reads version " +
                     std::to_string(kNpzVersion) + " (rebuild the tables with this ird)");
  const json& seed = r.required("proxy_seed");
  if (!seed.is_number_unsigned()) throw InputError(r.path("proxy_seed") + ": expected a non-negative integer");
  const int m = static_cast<int>(r.integer("proxies", 1, 10000000));
  if (r.integer("features", 0, 1 << 20) != k)
    throw InputError(r.path("features") + ": expected " + std::to_string(k) + ", the domain's feature count");
  const json& ts = require_array(r.required("tables"), r.path("tables"));
  if (ts.size() != n_env)
    throw InputError(r.path("tables") + ": expected " + std::to_string(n_env) + " tables (one per environment), got " +
                     std::to_string(ts.size()));

  // The proxies: finite and inside the proxy space.
  ProxySamples proxies;
  proxies.seed = seed.get<std::uint64_t>();
  proxies.weights.resize(m, k);
  const std::string from_header = "from header.json: proxies " + std::to_string(m) + ", features " + std::to_string(k);
  z.read_doubles("proxies.npy", {m, k}, proxies.weights.data(), from_header);
  const Box& box = domain.proxy_space();
  for (int p = 0; p < m; ++p)
    for (int j = 0; j < k; ++j) {
      const double x = proxies.weights(p, j);
      if (!(x >= box.lower[j] && x <= box.upper[j]))
        throw InputError(where + ": proxies.npy[" + std::to_string(p) + ", " + std::to_string(j) + "]: " +
                         number_text(x) + (std::isfinite(x) ? " is outside the proxy space [" : " is not finite; [") +
                         number_text(box.lower[j]) + ", " + number_text(box.upper[j]) + "] expected");
    }
  std::vector<std::int32_t> assignment(static_cast<std::size_t>(n_env) * static_cast<std::size_t>(m));
  z.read_ints("assignment.npy", {static_cast<std::int64_t>(n_env), m}, assignment.data(),
              "from header.json: " + std::to_string(n_env) + " tables, proxies " + std::to_string(m));

  std::vector<ProxyTable> tables(n_env);
  for (std::size_t e = 0; e < n_env; ++e) {
    const std::string at = r.path("tables") + "[" + std::to_string(e) + "]";
    ObjectReader tr(ts[e], at);
    ProxyTable& t = tables[e];
    const Environment& env = *envs[e];
    t.environment = tr.string("environment");
    t.fingerprint = tr.string("fingerprint");
    if (t.environment != env.name() || t.fingerprint != fingerprint(env))
      throw InputError(tr.path("fingerprint") + ": table was built for environment \"" + t.environment +
                       "\" as it was then, not for \"" + env.name() + "\" as it is now; rebuild the tables");
    // The distinct trajectories, read by the environment, and their statuses.
    const json& trajs = require_array(tr.required("trajectories"), tr.path("trajectories"));
    const int d = static_cast<int>(trajs.size());
    if (d < 1 || d > m)
      throw InputError(tr.path("trajectories") + ": expected 1 to " + std::to_string(m) + " distinct trajectories");
    for (int i = 0; i < d; ++i) {
      ObjectReader rr(trajs[i], tr.path("trajectories") + "[" + std::to_string(i) + "]");
      t.trajectories.push_back(env.parse_trajectory(rr.required("trajectory"), rr.path("trajectory")));
      // The fixed reward (the arm's smoothness) as the environment computes it; the stored
      // one must agree, as in the JSON tables.
      const double fixed = env.fixed_reward(*t.trajectories.back());
      const double stored = require_number(rr.required("fixed_reward"), rr.path("fixed_reward"));
      if (std::fabs(stored - fixed) > 1e-9 * std::max(1.0, std::fabs(fixed)))
        throw InputError(rr.path("fixed_reward") + ": " + number_text(stored) +
                         " does not match the trajectory's fixed reward in \"" + env.name() + "\" (" +
                         number_text(fixed) + ")");
      t.fixed_reward.push_back(fixed);
      t.status.push_back(parse_plan_status(rr.string("status"), rr.path("status")));
      rr.finish();
    }
    // Their features: the environment's own φ of each trajectory, since the likelihood uses them.
    const std::string member = features_member(e);
    t.features.resize(d, k);
    z.read_doubles(member, {d, k}, t.features.data(),
                   "from header.json: " + std::to_string(d) + " trajectories in tables[" + std::to_string(e) +
                       "], features " + std::to_string(k));
    for (int i = 0; i < d; ++i) {
      const Vector phi = t.features.row(i).transpose();
      for (int j = 0; j < k; ++j)
        if (!std::isfinite(phi[j]))
          throw InputError(where + ": " + member + "[" + std::to_string(i) + ", " + std::to_string(j) +
                           "]: " + number_text(phi[j]) + " is not finite");
      if ((phi - env.features(*t.trajectories[i])).cwiseAbs().maxCoeff() > 1e-9)
        throw InputError(where + ": " + member + "[" + std::to_string(i) + "]: does not match the features of " +
                         tr.path("trajectories") + "[" + std::to_string(i) + "] in \"" + env.name() + "\"");
    }
    // Each proxy's trajectory index, and the counts they imply.
    t.assignment.assign(assignment.begin() + static_cast<std::ptrdiff_t>(e * m),
                        assignment.begin() + static_cast<std::ptrdiff_t>((e + 1) * m));
    t.counts.assign(d, 0);
    for (int p = 0; p < m; ++p) {
      const std::int32_t a = t.assignment[p];
      if (a < 0 || a >= d)
        throw InputError(where + ": assignment.npy[" + std::to_string(e) + ", " + std::to_string(p) +
                         "]: " + std::to_string(a) + " is not a trajectory index of tables[" + std::to_string(e) +
                         "] (0 to " + std::to_string(d - 1) + ")");
      t.counts[a] += 1;
    }
    for (int i = 0; i < d; ++i) {
      if (t.counts[i] == 0)
        throw InputError(where + ": assignment.npy[" + std::to_string(e) + "]: no proxy has trajectory " +
                         std::to_string(i) + " (each distinct trajectory is some proxy's optimum)");
      t.plan_counts.add(t.status[i], t.counts[i]);
    }
    // The summary is redundant (for readers of the file); it must agree with the trajectories.
    if (tr.required("plan_status") != t.plan_counts.to_json())
      throw InputError(tr.path("plan_status") + ": expected " + t.plan_counts.to_json().dump() +
                       ", the tally of the trajectories' statuses and the assignment");
    tr.finish();
  }
  r.finish();
  return {std::move(proxies), std::move(tables)};
}

std::string tables_file_bytes(const std::string& path, const ProxySamples& proxies,
                              const std::vector<ProxyTable>& tables) {
  return is_npz_path(path) ? tables_npz(proxies, tables) : tables_json(proxies, tables).dump(1) + "\n";
}

std::pair<ProxySamples, std::vector<ProxyTable>> read_tables_file(const std::string& path, const Domain& domain,
                                                                  const EnvironmentSet& envs) {
  if (is_npz_path(path)) return parse_tables_npz(read_binary_file(path, "a .npz archive"), path, domain, envs);
  return parse_tables(read_json_file(path), path, domain, envs);
}

void write_tables_file(const std::string& path, const ProxySamples& proxies, const std::vector<ProxyTable>& tables) {
  write_text_file(path, tables_file_bytes(path, proxies, tables));
}

}  // namespace ird
