// Proxy feature tables: the Monte Carlo sample behind the normaliser Ẑ(θ). The same M proxies
// (common random numbers) are planned once in every environment; identical trajectories are
// merged with their multiplicities, so likelihood cost grows with the distinct trajectories.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ird/core/domain.hpp"
#include "ird/core/parallel.hpp"
#include "ird/io/json_reader.hpp"

namespace ird {

/// M proxies drawn uniformly from the proxy box with a recorded seed.
struct ProxySamples {
  std::uint64_t seed = 0;
  FeatureMatrix weights;  ///< M × k
  int size() const { return static_cast<int>(weights.rows()); }
};

/// Draws M proxies from `box` (sequentially from one generator seeded with `seed`).
ProxySamples sample_proxies(const Box& box, int count, std::uint64_t seed);

/// One environment's table: the distinct optimal trajectories over the proxies.
struct ProxyTable {
  std::string environment;                                      ///< the environment's name
  std::string fingerprint;                                      ///< of the environment it was built for
  std::vector<std::shared_ptr<const Trajectory>> trajectories;  ///< distinct, first-seen order
  FeatureMatrix features;                                       ///< distinct × k: φ of each distinct trajectory
  /// Per distinct trajectory: Environment::fixed_reward, the reward the planner optimises
  /// besides θ·φ (the arm's smoothness cost; 0 for the grid). Ẑ and the simulated designer
  /// score a trajectory by θ·φ + fixed_reward.
  std::vector<double> fixed_reward;
  std::vector<int> counts;      ///< multiplicity of each distinct trajectory (sums to M)
  std::vector<int> assignment;  ///< per proxy m: index of its trajectory
  /// Per distinct trajectory: the status of the plan that first found it. kInfeasible rows
  /// are left out of the normaliser by inference (docs/algorithms.md, "Infeasible plans").
  std::vector<PlanStatus> status;
  PlanCounts plan_counts;  ///< over the M proxies: each proxy counts with its trajectory's status
  int shared = 0;          ///< proxies share_plans re-planned when this table was built (not in files)
  int num_proxies() const { return static_cast<int>(assignment.size()); }
  int num_distinct() const { return static_cast<int>(counts.size()); }
};

/// Plans every proxy in every environment (in parallel; identical for any thread count; on the
/// calling thread alone when an environment lacks concurrent_planning()) and deduplicates as
/// it goes: besides the assignments, only distinct trajectories are kept, so memory grows with
/// the distinct trajectories, not with environments × M. Plans that did not converge or are
/// infeasible are kept with their status (ProxyTable::status, plan_counts). Throws InputError
/// for a plan without any trajectory (a walled-off grid goal). Then share_plans.
std::vector<ProxyTable> build_tables(const EnvironmentSet& envs, const ProxySamples& proxies,
                                     const Execution& execution = {});

/// build_tables without its share_plans: each proxy's own plan. A chunked build plans its
/// chunks with this and shares once they are joined, so that it equals build_tables.
std::vector<ProxyTable> plan_tables(const EnvironmentSet& envs, const ProxySamples& proxies,
                                    const Execution& execution = {});

/// How share_plans re-plans its proxies: `plans` given the (proxy, warm trajectory) items of a
/// round returns their plans in order, the same on every process that calls it (a chunked MPI
/// build splits them across ranks); empty: `here`, on this process's threads.
struct Replan {
  struct Item {
    int proxy;      ///< index into the proxies
    int warm_from;  ///< index of the table's trajectory to start from
  };
  std::function<std::vector<Plan>(const Environment&, const ProxySamples&, const ProxyTable&, const std::vector<Item>&)>
      plans;
  static std::vector<Plan> here(const Environment& env, const ProxySamples& proxies, const ProxyTable& table,
                                const std::vector<Item>& items, const Execution& execution);
};

/// False when every plan of the table is a global optimum (the grid's): nothing can beat them,
/// so there is nothing to share.
bool has_local_optima(const ProxyTable& table);

/// A table's proxies share their plans (docs/algorithms.md, "Shared plans"): a proxy whose plan
/// another trajectory of its table beats by more than 10⁻³ under the proxy's own objective
/// (θ·φ + fixed reward; infeasible trajectories excluded) is re-planned from the best such
/// trajectory (Environment::plan_from), and the new plan is kept where it beats the proxy's own;
/// in up to 3 rounds. Tables without local optima (has_local_optima) are left as they are.
/// Deterministic and independent of the thread count. Returns the number of re-plans.
int share_plans(const EnvironmentSet& envs, const ProxySamples& proxies, std::vector<ProxyTable>& tables,
                const Execution& execution = {}, const Replan& replan = {});

/// One line per table with plans that did not converge or are infeasible ("env-3: 12 of 10000
/// plans: 12 infeasible (left out of the normaliser)\n"); empty when every plan converged.
std::string tables_status_note(const std::vector<ProxyTable>& tables);

/// Tables file: {"format": "ird.proxy_tables", "proxy_seed", "proxies", "tables": [...]}.
json tables_json(const ProxySamples& proxies, const std::vector<ProxyTable>& tables);
/// Reads tables written by tables_json and checks them against `envs` (same names and
/// fingerprints, in order) and the proxy space; `where` names the file in errors.
std::pair<ProxySamples, std::vector<ProxyTable>> parse_tables(const json& j, const std::string& where,
                                                              const Domain& domain, const EnvironmentSet& envs);

/// True when `path` names a binary tables file (it ends in ".npz").
bool is_npz_path(const std::string& path);
/// Binary tables file (docs/formats.md, "Binary proxy tables"): the bytes of an .npz archive of
/// header.json (format "ird.proxy_tables_npz", version, seed, counts, the distinct trajectories
/// and their statuses), proxies.npy (M × k float64), assignment.npy (environments × M int32)
/// and features_E.npy (distinct × k float64) per environment E. NumPy reads it (numpy.load).
std::string tables_npz(const ProxySamples& proxies, const std::vector<ProxyTable>& tables);
/// Reads an archive written by tables_npz (or by numpy.savez in that layout) with the checks of
/// parse_tables: the header's shapes against the arrays', finite values, proxies inside the
/// proxy space, features equal to the environments' own, indices in range, the format version.
/// Throws InputError naming `where` (the file), the member and what is wrong.
std::pair<ProxySamples, std::vector<ProxyTable>> parse_tables_npz(std::string_view bytes, const std::string& where,
                                                                  const Domain& domain, const EnvironmentSet& envs);
/// The tables file at `path`, chosen by its extension: .npz binary, anything else JSON.
std::pair<ProxySamples, std::vector<ProxyTable>> read_tables_file(const std::string& path, const Domain& domain,
                                                                  const EnvironmentSet& envs);
/// The bytes of a tables file for `path` (.npz: binary; else JSON text).
std::string tables_file_bytes(const std::string& path, const ProxySamples& proxies,
                              const std::vector<ProxyTable>& tables);
/// Writes tables_file_bytes atomically (as write_json_file).
void write_tables_file(const std::string& path, const ProxySamples& proxies, const std::vector<ProxyTable>& tables);

}  // namespace ird
