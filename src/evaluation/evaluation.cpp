#include "ird/evaluation/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "ird/core/parallel.hpp"
#include "ird/core/progress.hpp"

namespace ird {

double mean_of_finite(const Eigen::Ref<const Vector>& v) {
  double sum = 0;
  int n = 0;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i])) sum += v[i], ++n;
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

Vector RegretReport::mean() const {
  Vector m(regret.cols());
  for (Eigen::Index p = 0; p < regret.cols(); ++p) m[p] = mean_of_finite(regret.col(p));
  return m;
}

Vector RegretReport::sd() const {
  Vector m = mean(), out(regret.cols());
  for (Eigen::Index p = 0; p < regret.cols(); ++p) {
    double ss = 0;
    int n = 0;
    for (Eigen::Index t = 0; t < regret.rows(); ++t)
      if (std::isfinite(regret(t, p))) ss += (regret(t, p) - m[p]) * (regret(t, p) - m[p]), ++n;
    out[p] = n ? std::sqrt(ss / std::max(1, n - 1)) : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

std::vector<PlanCounts> RegretReport::plan_counts() const {
  std::vector<PlanCounts> c(policies.size());
  for (const auto& row : status)
    for (std::size_t p = 0; p < row.size(); ++p) c[p].add(row[p]);
  return c;
}

PlanCounts RegretReport::planned_counts() const {
  PlanCounts c;
  for (PlanStatus s : planned_status) c.add(s);
  return c;
}

int RegretReport::reference_improved() const {
  return static_cast<int>(((reference - planned).array() > 1e-9).count());  // NaN compares false
}

int RegretReport::base_beaten() const {
  int n = 0;
  for (Eigen::Index t = 0; t < reference.size(); ++t)
    n += reference[t] - base[t] > 1e-9 || (std::isnan(base[t]) && std::isfinite(reference[t]));
  return n;
}

// --- shared plans -----------------------------------------------------------------------------
PolicyPlanCache::Entry PolicyPlanCache::plan(const Environment& env, const Vector& weights) {
  std::string bytes(static_cast<std::size_t>(weights.size()) * sizeof(double), '\0');
  if (weights.size() > 0) std::memcpy(bytes.data(), weights.data(), bytes.size());
  auto key = std::make_pair(&env, std::move(bytes));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = entries_.find(key); it != entries_.end()) {
      ++hits_;
      return it->second;
    }
  }
  // Planned outside the lock; two threads planning the same key get the same plan.
  const Plan p = env.plan(weights);
  Entry e;
  e.status = p.status;
  e.features = p.features;
  e.has_trajectory = p.trajectory != nullptr;
  e.fixed_reward = p.trajectory ? env.fixed_reward(*p.trajectory) : 0.0;
  std::lock_guard<std::mutex> lock(mutex_);
  ++misses_;
  entries_.emplace(std::move(key), e);
  return e;
}

long PolicyPlanCache::hits() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hits_;
}

long PolicyPlanCache::misses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return misses_;
}

double RegretReference::planner_gap() const {
  Vector gap = Vector::Constant(best.size(), std::numeric_limits<double>::quiet_NaN());
  for (Eigen::Index t = 0; t < best.size(); ++t)
    if (std::isfinite(best[t]) && std::isfinite(planned[t])) gap[t] = best[t] - planned[t];
  return mean_of_finite(gap);
}

int RegretReference::improved() const {
  int n = 0;
  for (Eigen::Index t = 0; t < best.size(); ++t)
    n += best[t] - planned[t] > 1e-9 || (std::isnan(planned[t]) && std::isfinite(best[t]));
  return n;
}

RegretReference regret_reference(const EnvironmentSet& tests, const Vector& truth, const EnvironmentSet* searched,
                                 const Execution& execution) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  IRD_CHECK(!searched || searched->size() == tests.size(), "one searched environment per test environment");
  const auto rows = static_cast<Eigen::Index>(tests.size());
  RegretReference r;
  r.planned = Vector::Constant(rows, kNaN);
  r.searched = Vector::Constant(rows, kNaN);
  r.best = Vector::Constant(rows, kNaN);
  r.planned_status.assign(tests.size(), PlanStatus::kInfeasible);
  r.searched_status.assign(tests.size(), PlanStatus::kInfeasible);
  bool concurrent = true;
  for (const auto& e : tests) concurrent = concurrent && e->concurrent_planning();
  if (searched)
    for (const auto& e : *searched) concurrent = concurrent && e->concurrent_planning();
  Progress bar("planning the regret reference", static_cast<long>(tests.size()), execution.progress);
  parallel_for(static_cast<int>(tests.size()), concurrent ? execution : execution.serial(), [&](int t) {
    // Both plans judged by the test environment: θ*·φ plus its fixed reward.
    const Environment& env = *tests[t];
    auto judge = [&](const Plan& p) {
      return p.feasible() && p.trajectory ? reward(truth, env.features(*p.trajectory)) + env.fixed_reward(*p.trajectory)
                                          : kNaN;
    };
    const Plan own = env.plan(truth);
    r.planned_status[t] = own.status;
    r.planned[t] = own.feasible() ? reward(truth, own.features) + env.fixed_reward(*own.trajectory) : kNaN;
    double best = r.planned[t];
    if (searched) {
      const Plan s = (*searched)[t]->plan(truth);
      r.searched_status[t] = s.status;
      r.searched[t] = judge(s);
      if (std::isfinite(r.searched[t]) && !(r.searched[t] <= best)) best = r.searched[t];
    }
    r.best[t] = best;
    bar.advance();
  });
  bar.finish();
  return r;
}

RegretReport evaluate_regret(const EnvironmentSet& tests, const Vector& truth, const std::vector<Policy>& policies,
                             const Execution& execution, const RegretReference* reference, PolicyPlanCache* cache) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  IRD_CHECK(!reference || static_cast<std::size_t>(reference->best.size()) == tests.size(),
            "one reference per test environment");
  RegretReport report;
  for (const auto& p : policies) report.policies.push_back(p.name);
  const auto rows = static_cast<Eigen::Index>(tests.size()), cols = static_cast<Eigen::Index>(policies.size());
  report.planned.resize(rows);
  report.reference.resize(rows);
  report.base.resize(rows);
  report.regret.resize(rows, cols);
  report.status.assign(tests.size(), std::vector<PlanStatus>(policies.size()));
  report.planned_status.assign(tests.size(), PlanStatus::kOptimal);
  Progress bar("evaluating regret", static_cast<long>(tests.size()), execution.progress);
  bool concurrent = true;
  for (const auto& e : tests) concurrent = concurrent && e->concurrent_planning();
  parallel_for(static_cast<int>(tests.size()), concurrent ? execution : execution.serial(), [&](int t) {
    const Environment& env = *tests[t];
    // Rewards first; the reference is the best feasible plan, the planner's under θ* or a
    // policy's. A trajectory is judged by θ*·φ plus the reward terms not under design (the
    // arm's smoothness), the objective the planner maximises under θ*. An infeasible plan has
    // no reward to compare (NaN).
    auto judge = [&](const Plan& p) {
      return p.feasible() ? reward(truth, p.features) + env.fixed_reward(*p.trajectory) : kNaN;
    };
    Vector achieved(cols);
    for (Eigen::Index p = 0; p < cols; ++p) {
      const Policy& policy = policies[static_cast<std::size_t>(p)];
      if (cache && policy.weights.size() > 0) {
        // The same arithmetic as judge() on the plan itself.
        const PolicyPlanCache::Entry e = cache->plan(env, policy.weights);
        report.status[t][static_cast<std::size_t>(p)] = e.status;
        achieved[p] =
            e.status != PlanStatus::kInfeasible && e.has_trajectory ? reward(truth, e.features) + e.fixed_reward : kNaN;
        continue;
      }
      Plan plan = policy.plan(env);
      report.status[t][static_cast<std::size_t>(p)] = plan.status;
      achieved[p] = judge(plan);
    }
    double planned = 0, best = 0;
    if (reference) {
      planned = reference->planned[t];
      report.planned_status[t] = reference->planned_status[t];
      best = reference->best[t];
    } else {
      Plan own = env.plan(truth);
      report.planned_status[t] = own.status;
      planned = best = judge(own);
    }
    report.base[t] = best;
    for (Eigen::Index p = 0; p < cols; ++p)
      if (std::isfinite(achieved[p]) && !(achieved[p] <= best)) best = achieved[p];  // also replaces a NaN best
    report.planned[t] = planned;
    report.reference[t] = best;
    report.regret.row(t) = (best - achieved.array()).matrix().transpose();
    bar.advance();
  });
  bar.finish();
  return report;
}

json regret_status_json(const RegretReport& r, const std::vector<std::string>& rows) {
  IRD_CHECK(rows.size() == r.status.size(), "one name per row");
  json per = json::array();
  const auto counts = r.plan_counts();
  for (std::size_t p = 0; p < r.policies.size(); ++p) {
    json c = counts[p].to_json();
    json row = {{"policy", r.policies[p]}};
    row.update(c);
    per.push_back(row);
  }
  json plans = json::array();
  auto note = [&](std::size_t t, const json& policy, PlanStatus s) {
    if (s == PlanStatus::kNotConverged || s == PlanStatus::kInfeasible)
      plans.push_back({{"environment", rows[t]}, {"policy", policy}, {"status", plan_status_name(s)}});
  };
  for (std::size_t t = 0; t < r.status.size(); ++t) {
    note(t, nullptr, r.planned_status[t]);
    for (std::size_t p = 0; p < r.policies.size(); ++p) note(t, r.policies[p], r.status[t][p]);
  }
  return {{"policies", per}, {"planned", r.planned_counts().to_json()}, {"plans", plans}};
}

std::string regret_status_note(const RegretReport& r) {
  std::string out;
  const auto counts = r.plan_counts();
  for (std::size_t p = 0; p < r.policies.size(); ++p)
    if (!counts[p].all_converged())
      out += r.policies[p] + ": " + counts[p].brief() +
             (counts[p].infeasible ? " (infeasible plans have no regret and are left out of its mean)" : "") + "\n";
  const PlanCounts own = r.planned_counts();
  if (!own.all_converged())
    out += "planner under the true weights: " + own.brief() +
           (own.infeasible ? " (regret there is measured against the best feasible policy plan)" : "") + "\n";
  return out;
}

FeasibleSets feasible_sets(const EnvironmentSet& envs, const std::vector<ProxyTable>& tables, const Vector& truth,
                           double epsilon) {
  IRD_CHECK(envs.size() == tables.size(), "one table per environment");
  FeasibleSets out;
  const int m = tables.empty() ? 0 : tables[0].num_proxies();
  std::vector<bool> all(m, true);
  for (std::size_t e = 0; e < envs.size(); ++e) {
    Plan desired = envs[e]->plan(truth);
    if (!desired.trajectory)
      throw InputError("feasible sets: environment \"" + envs[e]->name() + "\": " + desired.message);
    std::vector<bool> ok_traj(tables[e].num_distinct());
    for (int i = 0; i < tables[e].num_distinct(); ++i)
      ok_traj[i] = envs[e]->distance(*desired.trajectory, *tables[e].trajectories[i]) <= epsilon;
    std::vector<bool> member(m);
    long count = 0;
    for (int p = 0; p < m; ++p) {
      member[p] = ok_traj[tables[e].assignment[p]];
      count += member[p];
      all[p] = all[p] && member[p];
    }
    out.fraction.push_back(m ? static_cast<double>(count) / m : 0);
    out.member.push_back(std::move(member));
  }
  long both = 0;
  for (bool b : all) both += b;
  out.intersection = m ? static_cast<double>(both) / m : 0;
  return out;
}

}  // namespace ird
