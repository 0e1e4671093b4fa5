#include "ird/tables/proxy_table.hpp"
#include "ird/tables/table_chunks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <unordered_map>

#include "ird/core/parallel.hpp"
#include "ird/core/progress.hpp"
#include "ird/io/world_file.hpp"

namespace ird {

ProxySamples sample_proxies(const Box& box, int count, std::uint64_t seed) {
  if (count < 1) throw InputError("proxies: expected at least 1 proxy, got " + std::to_string(count));
  ProxySamples s;
  s.seed = seed;
  s.weights.resize(count, box.dim());
  Rng rng(seed);
  for (int m = 0; m < count; ++m) s.weights.row(m) = box.sample(rng).transpose();
  return s;
}

namespace {

// Distinct trajectories of one environment over a run of consecutive proxies, in first-seen
// order, with counts and each proxy's (local) index: planning keeps only distinct plans.
struct RunTable {
  std::unordered_map<std::string, int> index;  ///< key → position in `distinct`
  std::vector<Plan> distinct;
  std::vector<double> fixed_reward;  ///< per distinct plan: Environment::fixed_reward
  std::vector<int> counts;
  std::vector<int> assignment;  ///< per proxy of the run, in order
  void add(Plan plan, const Environment& env) {
    // A plan without any trajectory (a walled-off goal) has nothing a table could hold.
    if (!plan.trajectory) throw InputError("proxy tables: environment \"" + env.name() + "\": " + plan.message);
    auto [it, inserted] = index.try_emplace(plan.trajectory->key(), static_cast<int>(distinct.size()));
    if (inserted) {
      fixed_reward.push_back(env.fixed_reward(*plan.trajectory));
      distinct.push_back(std::move(plan));
      counts.push_back(0);
    }
    counts[it->second] += 1;
    assignment.push_back(it->second);
  }
};

// One environment's table, assembled from runs appended in proxy order. Appending runs in
// order gives exactly the table of one sequential pass: a trajectory is new to the table at
// its first proxy, which lies in the first run that holds it, where it is listed in order.
struct TableBuilder {
  ProxyTable table;
  std::unordered_map<std::string, int> index;
  std::vector<Vector> features;
  void append(RunTable& run) {
    std::vector<int> global(run.distinct.size());
    for (std::size_t i = 0; i < run.distinct.size(); ++i) {
      Plan& plan = run.distinct[i];
      auto [it, inserted] = index.try_emplace(plan.trajectory->key(), table.num_distinct());
      if (inserted) {
        table.trajectories.push_back(std::move(plan.trajectory));
        table.status.push_back(plan.status);
        table.fixed_reward.push_back(run.fixed_reward[i]);
        table.counts.push_back(0);
        features.push_back(std::move(plan.features));
      }
      table.counts[it->second] += run.counts[i];
      table.plan_counts.add(table.status[it->second], run.counts[i]);
      global[i] = it->second;
    }
    for (int local : run.assignment) table.assignment.push_back(global[local]);
    run = RunTable();  // free the run's plans now
  }
  ProxyTable finish(Eigen::Index k) {
    table.features.resize(static_cast<Eigen::Index>(features.size()), k);
    for (std::size_t i = 0; i < features.size(); ++i)
      table.features.row(static_cast<Eigen::Index>(i)) = features[i].transpose();
    return std::move(table);
  }
};

}  // namespace

std::vector<ProxyTable> plan_tables(const EnvironmentSet& envs, const ProxySamples& proxies,
                                    const Execution& execution) {
  const int n_env = static_cast<int>(envs.size()), m = proxies.size();
  const Eigen::Index k = proxies.weights.cols();
  std::vector<TableBuilder> builders(n_env);
  for (int e = 0; e < n_env; ++e) {
    builders[e].table.environment = envs[e]->name();
    builders[e].table.fingerprint = fingerprint(*envs[e]);
    builders[e].table.assignment.reserve(m);
  }
  Progress progress("planning proxies", static_cast<long>(n_env) * m, execution.progress);
  // A planner serialised by a global lock (Ipopt) plans on this thread only: threads would
  // wait for each other, and worker processes are not worth a fork() (docs/algorithms.md).
  bool concurrent = true;
  for (const auto& e : envs) concurrent = concurrent && e->concurrent_planning();
  // Chunks of one environment's consecutive proxies, planned in parallel and deduplicated as
  // they go; finished chunks are appended strictly in chunk order (a chunk that finishes
  // early waits in `pending`), so the tables do not depend on the thread count and only
  // distinct trajectories are ever kept.
  const int chunk = 256;  // amortise scheduling over a few hundred fast planner calls
  const int per_env = (m + chunk - 1) / chunk, n_chunks = n_env * per_env;
  std::vector<std::optional<RunTable>> pending(n_chunks);
  std::mutex merge_mutex;
  int next_to_append = 0;
  parallel_for(n_chunks, concurrent ? execution : execution.serial(), [&](int c) {
    const int e = c / per_env, lo = (c % per_env) * chunk, hi = std::min(lo + chunk, m);
    const Environment& env = *envs[e];
    std::unique_ptr<PlannerWorkspace> workspace = env.make_workspace();  // reused by the chunk's plans
    Vector theta(k);  // likewise: a row passed as a Vector would be a temporary allocated per plan
    RunTable run;
    for (int p = lo; p < hi; ++p) {
      theta = proxies.weights.row(p).transpose();
      run.add(env.plan(theta, workspace.get()), env);
      progress.advance();
    }
    std::lock_guard<std::mutex> lock(merge_mutex);
    pending[c] = std::move(run);
    for (; next_to_append < n_chunks && pending[next_to_append]; ++next_to_append) {
      builders[next_to_append / per_env].append(*pending[next_to_append]);
      pending[next_to_append].reset();
    }
  });
  IRD_CHECK(next_to_append == n_chunks, "proxy tables: a chunk was never appended");
  progress.finish();

  std::vector<ProxyTable> tables;
  tables.reserve(n_env);
  for (auto& b : builders) tables.push_back(b.finish(k));
  return tables;
}

namespace {

// A local planner's plan for θ_p can be beaten, under θ_p's own objective, by a trajectory the
// table already holds for another proxy (another basin of the same environment). Gains below
// this are within what the optimiser's stopping rule leaves (its tolerance is 1e-4 of merit),
// far below the regret differences studied (0.02 and more).
constexpr double kShareGain = 1e-3;
constexpr int kShareRounds = 3;  // each round can only raise objectives; 3 bound the cost

// One round of share_plans on one table: re-plans (Environment::plan_from the best other
// trajectory) the proxies that table beats by kShareGain, skipping a (proxy, trajectory) pair
// already tried, and keeps a new plan only where it beats the proxy's own (feasible first, then
// the objective; a tie keeps the own plan). Returns how many proxies were re-planned.
int share_round(const Environment& env, const ProxySamples& proxies, ProxyTable& t,
                std::vector<std::vector<std::string>>& tried, const Execution& execution, const Replan& replan) {
  const int m = proxies.size();
  std::vector<int> warm_from(m, -1);  // per proxy: the trajectory to start from, or -1
  parallel_for(m, execution.quiet(), [&](int p) {
    const Vector theta = proxies.weights.row(p).transpose();
    const Vector score = t.features * theta;
    const int own = t.assignment[p];
    const double own_objective = t.status[own] == PlanStatus::kInfeasible ? -std::numeric_limits<double>::infinity()
                                                                          : score[own] + t.fixed_reward[own];
    int best = -1;
    double best_objective = own_objective + kShareGain;
    for (int i = 0; i < t.num_distinct(); ++i) {
      if (t.status[i] == PlanStatus::kInfeasible || score[i] + t.fixed_reward[i] <= best_objective) continue;
      best = i;
      best_objective = score[i] + t.fixed_reward[i];
    }
    if (best >= 0 && std::find(tried[p].begin(), tried[p].end(), t.trajectories[best]->key()) == tried[p].end())
      warm_from[p] = best;
  });
  std::vector<Replan::Item> todo;
  for (int p = 0; p < m; ++p)
    if (warm_from[p] >= 0) todo.push_back({p, warm_from[p]});
  if (todo.empty()) return 0;
  std::vector<Plan> plans =
      replan.plans ? replan.plans(env, proxies, t, todo) : Replan::here(env, proxies, t, todo, execution);
  IRD_CHECK(plans.size() == todo.size(), "share_plans: one plan per re-planned proxy");
  std::vector<std::optional<Plan>> replanned(m);
  for (std::size_t i = 0; i < todo.size(); ++i) {
    const int p = todo[i].proxy, own = t.assignment[p];
    const Vector theta = proxies.weights.row(p).transpose();
    const bool own_feasible = t.status[own] != PlanStatus::kInfeasible,
               new_feasible = plans[i].status != PlanStatus::kInfeasible;
    const double own_objective = t.features.row(own).dot(theta) + t.fixed_reward[own],
                 new_objective = plans[i].features.dot(theta) + env.fixed_reward(*plans[i].trajectory);
    if (new_feasible > own_feasible || (new_feasible == own_feasible && new_objective > own_objective))
      replanned[p] = std::move(plans[i]);
  }
  // The table again, in proxy order, with the new plans: the same first-seen order and
  // multiplicities as if every proxy had planned this way at once.
  RunTable run;
  for (int p = 0; p < m; ++p) {
    if (warm_from[p] >= 0) tried[p].push_back(t.trajectories[warm_from[p]]->key());
    if (replanned[p]) {
      run.add(std::move(*replanned[p]), env);
    } else {
      const int a = t.assignment[p];
      run.add(Plan{t.trajectories[a], t.features.row(a).transpose(), t.status[a], {}}, env);
    }
  }
  TableBuilder builder;
  builder.table.environment = t.environment;
  builder.table.fingerprint = t.fingerprint;
  builder.append(run);
  const int shared = t.shared;
  t = builder.finish(t.features.cols());
  t.shared = shared;
  return static_cast<int>(todo.size());
}

}  // namespace

std::vector<Plan> Replan::here(const Environment& env, const ProxySamples& proxies, const ProxyTable& table,
                               const std::vector<Item>& items, const Execution& execution) {
  std::vector<Plan> plans(items.size());
  Progress progress("sharing plans in " + env.name(), static_cast<long>(items.size()), execution.progress);
  parallel_for(static_cast<int>(items.size()), env.concurrent_planning() ? execution : execution.serial(), [&](int i) {
    plans[i] = env.plan_from(proxies.weights.row(items[i].proxy).transpose(), *table.trajectories[items[i].warm_from]);
    progress.advance();
  });
  progress.finish();
  return plans;
}

bool has_local_optima(const ProxyTable& table) {
  return std::any_of(table.status.begin(), table.status.end(), [](PlanStatus s) { return s != PlanStatus::kOptimal; });
}

int share_plans(const EnvironmentSet& envs, const ProxySamples& proxies, std::vector<ProxyTable>& tables,
                const Execution& execution, const Replan& replan) {
  IRD_CHECK(tables.size() == envs.size(), "share_plans: one table per environment");
  int replanned = 0;
  for (std::size_t e = 0; e < envs.size(); ++e) {
    ProxyTable& t = tables[e];
    if (!has_local_optima(t)) continue;
    std::vector<std::vector<std::string>> tried(proxies.size());
    for (int round = 0; round < kShareRounds; ++round) {
      const int n = share_round(*envs[e], proxies, t, tried, execution, replan);
      replanned += n;
      t.shared += n;
      if (n == 0) break;
    }
  }
  return replanned;
}

std::vector<ProxyTable> build_tables(const EnvironmentSet& envs, const ProxySamples& proxies,
                                     const Execution& execution) {
  std::vector<ProxyTable> tables = plan_tables(envs, proxies, execution);
  share_plans(envs, proxies, tables, execution);
  return tables;
}

std::vector<ProxyTable> join_tables(std::vector<std::vector<ProxyTable>> parts) {
  IRD_CHECK(!parts.empty(), "join_tables: no parts");
  const std::size_t n_env = parts[0].size();
  const Eigen::Index k = n_env > 0 ? parts[0][0].features.cols() : 0;
  std::vector<TableBuilder> builders(n_env);
  for (std::size_t e = 0; e < n_env; ++e) {
    builders[e].table.environment = parts[0][e].environment;
    builders[e].table.fingerprint = parts[0][e].fingerprint;
  }
  for (auto& part : parts) {
    IRD_CHECK(part.size() == n_env, "join_tables: parts with different environments");
    for (std::size_t e = 0; e < n_env; ++e) {
      ProxyTable& t = part[e];
      IRD_CHECK(t.fingerprint == builders[e].table.fingerprint, "join_tables: parts of different environments");
      // The part as a run of plans, in its first-seen order: appending runs in order is exact.
      RunTable run;
      for (int i = 0; i < t.num_distinct(); ++i) {
        run.distinct.push_back(Plan{std::move(t.trajectories[i]), t.features.row(i).transpose(), t.status[i], {}});
        run.fixed_reward.push_back(t.fixed_reward[i]);
        run.counts.push_back(t.counts[i]);
      }
      run.assignment = std::move(t.assignment);
      builders[e].append(run);
    }
  }
  std::vector<ProxyTable> tables;
  tables.reserve(n_env);
  for (auto& b : builders) tables.push_back(b.finish(k));
  return tables;
}

std::string tables_status_note(const std::vector<ProxyTable>& tables) {
  std::string out;
  for (const auto& t : tables)
    if (!t.plan_counts.all_converged())
      out += t.environment + ": " + t.plan_counts.brief() +
             (t.plan_counts.infeasible ? " (infeasible ones are left out of the normaliser)" : "") + "\n";
  return out;
}

json tables_json(const ProxySamples& proxies, const std::vector<ProxyTable>& tables) {
  json w = json::array();
  for (int m = 0; m < proxies.size(); ++m) w.push_back(to_json_array(proxies.weights.row(m).transpose()));
  json ts = json::array();
  for (const auto& t : tables) {
    IRD_CHECK(static_cast<int>(t.fixed_reward.size()) == t.num_distinct(), "one fixed reward per trajectory");
    json trajs = json::array();
    for (int i = 0; i < t.num_distinct(); ++i)
      trajs.push_back({{"trajectory", t.trajectories[i]->to_json()},
                       {"features", to_json_array(t.features.row(i).transpose())},
                       {"fixed_reward", t.fixed_reward[i]},
                       {"count", t.counts[i]},
                       {"status", plan_status_name(t.status[i])}});
    ts.push_back({{"environment", t.environment},
                  {"fingerprint", t.fingerprint},
                  {"plan_status", t.plan_counts.to_json()},
                  {"trajectories", trajs},
                  {"assignment", t.assignment}});
  }
  return {{"format", "ird.proxy_tables"}, {"proxy_seed", proxies.seed}, {"proxies", w}, {"tables", ts}};
}

std::pair<ProxySamples, std::vector<ProxyTable>> parse_tables(const json& j, const std::string& where,
                                                              const Domain& domain, const EnvironmentSet& envs) {
  ObjectReader r(j, where);
  if (r.string("format") != "ird.proxy_tables") throw InputError(r.path("format") + ": expected \"ird.proxy_tables\"");
  const json& seed = r.required("proxy_seed");
  if (!seed.is_number_unsigned()) throw InputError(r.path("proxy_seed") + ": expected a non-negative integer");
  ProxySamples proxies;
  proxies.seed = seed.get<std::uint64_t>();
  const int k = domain.num_features();
  const json& w = require_array(r.required("proxies"), r.path("proxies"));
  if (w.empty()) throw InputError(r.path("proxies") + ": expected at least one proxy");
  const int m = static_cast<int>(w.size());
  proxies.weights.resize(m, k);
  for (int p = 0; p < m; ++p) {
    std::string at = r.path("proxies") + "[" + std::to_string(p) + "]";
    Vector theta = require_vector(w[p], at, k);
    check_in_box(theta, domain.proxy_space(), at);
    proxies.weights.row(p) = theta.transpose();
  }
  const json& ts = require_array(r.required("tables"), r.path("tables"));
  if (ts.size() != envs.size())
    throw InputError(r.path("tables") + ": expected " + std::to_string(envs.size()) +
                     " tables (one per environment), got " + std::to_string(ts.size()));
  std::vector<ProxyTable> tables(envs.size());
  for (std::size_t e = 0; e < envs.size(); ++e) {
    std::string at = r.path("tables") + "[" + std::to_string(e) + "]";
    ObjectReader tr(ts[e], at);
    ProxyTable& t = tables[e];
    t.environment = tr.string("environment");
    t.fingerprint = tr.string("fingerprint");
    if (t.environment != envs[e]->name() || t.fingerprint != fingerprint(*envs[e]))
      throw InputError(tr.path("fingerprint") + ": table was built for environment \"" + t.environment +
                       "\" as it was then, not for \"" + envs[e]->name() + "\" as it is now; rebuild the tables");
    const json& trajs = require_array(tr.required("trajectories"), tr.path("trajectories"));
    t.features.resize(static_cast<Eigen::Index>(trajs.size()), k);
    long total = 0;
    for (std::size_t i = 0; i < trajs.size(); ++i) {
      std::string ti = tr.path("trajectories") + "[" + std::to_string(i) + "]";
      ObjectReader rr(trajs[i], ti);
      t.trajectories.push_back(envs[e]->parse_trajectory(rr.required("trajectory"), rr.path("trajectory")));
      Vector phi = require_vector(rr.required("features"), rr.path("features"), k);
      // The stored features must be those of the stored trajectory: the likelihood uses them.
      if ((phi - envs[e]->features(*t.trajectories.back())).cwiseAbs().maxCoeff() > 1e-9)
        throw InputError(rr.path("features") + ": do not match the trajectory's features in \"" + envs[e]->name() +
                         "\"");
      t.features.row(static_cast<Eigen::Index>(i)) = phi.transpose();
      // Likewise the fixed reward, which files written before it was stored lack: then the
      // environment's value for the trajectory.
      const double fixed = envs[e]->fixed_reward(*t.trajectories.back());
      if (const json* f = rr.optional("fixed_reward")) {
        const double stored = require_number(*f, rr.path("fixed_reward"));
        if (std::fabs(stored - fixed) > 1e-9 * std::max(1.0, std::fabs(fixed)))
          throw InputError(rr.path("fixed_reward") + ": " + std::to_string(stored) +
                           " does not match the trajectory's fixed reward in \"" + envs[e]->name() + "\" (" +
                           std::to_string(fixed) + ")");
      }
      t.fixed_reward.push_back(fixed);
      t.counts.push_back(static_cast<int>(rr.integer("count", 1, m)));
      t.status.push_back(parse_plan_status(rr.string("status"), rr.path("status")));
      t.plan_counts.add(t.status.back(), t.counts.back());
      total += t.counts.back();
      rr.finish();
    }
    const json& assign = require_array(tr.required("assignment"), tr.path("assignment"));
    if (static_cast<int>(assign.size()) != m)
      throw InputError(tr.path("assignment") + ": expected one entry per proxy (" + std::to_string(m) + ")");
    std::vector<int> recount(trajs.size(), 0);
    for (int p = 0; p < m; ++p) {
      if (!assign[p].is_number_integer() || assign[p].get<long>() < 0 ||
          assign[p].get<long>() >= static_cast<long>(trajs.size()))
        throw InputError(tr.path("assignment") + "[" + std::to_string(p) + "]: expected a trajectory index");
      t.assignment.push_back(assign[p].get<int>());
      recount[t.assignment.back()] += 1;
    }
    if (recount != t.counts || total != m)
      throw InputError(tr.path("trajectories") + ": counts do not match the assignment");
    // The summary is redundant (for readers of the file); it must agree with the trajectories.
    if (tr.required("plan_status") != t.plan_counts.to_json())
      throw InputError(tr.path("plan_status") + ": expected " + t.plan_counts.to_json().dump() +
                       ", the tally of the trajectories' statuses and counts");
    tr.finish();
  }
  r.finish();
  return {std::move(proxies), std::move(tables)};
}

}  // namespace ird
