#include "ird/studies/training_set.hpp"

#include <algorithm>
#include <set>

#include "ird/core/progress.hpp"
#include "ird/evaluation/evaluation.hpp"

namespace ird {

bool TrainingSetOptions::IsValid(std::string* error) const {
  if (!check_fields(*this, error)) return false;
  // Contradictory bounds would reject every set, slowly, for max_attempts sets.
  auto ordered = [error](double lo, double hi, const char* lo_name, const char* hi_name) {
    if (lo <= hi) return true;
    if (error)
      *error =
          std::string(lo_name) + ": expected at most " + hi_name + " (" + json(hi).dump() + "), got " + json(lo).dump();
    return false;
  };
  return ordered(min_feasible, max_feasible, "min_feasible", "max_feasible") &&
         ordered(min_intersection, max_intersection, "min_intersection", "max_intersection");
}

std::pair<EnvironmentSet, TrainingSetSummary> generate_training_set(const Domain& domain, const Vector& truth,
                                                                    const TrainingSetOptions& o,
                                                                    const EnvironmentSet* base,
                                                                    const Execution& execution) {
  std::string error;
  if (!o.IsValid(&error)) throw InputError("training set: " + error);
  if (o.features_present > domain.num_features())
    throw InputError("training set: features_present: expected 0 (any) or 1.." + std::to_string(domain.num_features()));
  const int fixed = base ? static_cast<int>(base->size()) : 0;
  if (fixed > o.count)
    throw InputError("training set: count: expected at least the " + std::to_string(fixed) + " given environments");
  check_in_box(truth, domain.proxy_space(), "training set: true weights");
  // The presence rules, where the domain reports presence.
  auto allowed = [&](const std::vector<bool>& present) {
    if (present.empty()) return true;
    const int shown = static_cast<int>(std::count(present.begin(), present.end(), true));
    if (!o.allow_all_features && shown == domain.num_features()) return false;
    return o.features_present == 0 || shown == o.features_present;
  };
  // Names of added environments continue after the given ones and never repeat theirs.
  std::set<std::string> taken;
  if (base)
    for (const auto& e : *base) taken.insert(e->name());
  auto fresh_name = [&](std::size_t index) {
    std::string name = "train-" + std::to_string(index + 1);
    while (taken.count(name)) name += "b";
    return name;
  };
  ProxySamples proxies = sample_proxies(domain.proxy_space(), o.proxies, derive_seed(o.seed, "proxies"));
  Rng rng(derive_seed(o.seed, "environments"));
  TrainingSetSummary summary;
  EnvironmentSet envs;
  long drawn = 0;  // environments planned, over every attempt
  for (summary.attempts = 1; summary.attempts <= o.max_attempts; ++summary.attempts) {
    // Rejection can take many minutes on the arm (every draw plans all proxies).
    Progress progress("training set, attempt " + std::to_string(summary.attempts) + " of " +
                          std::to_string(o.max_attempts) + ": environments accepted",
                      o.count, execution.progress);
    auto show = [&] {
      progress.set(static_cast<long>(envs.size()), "(" + std::to_string(drawn) + " environments planned)");
    };
    // Draw environments one at a time, rejecting single ones early (cheap) ...
    envs.clear();
    std::set<std::vector<bool>> shown;
    for (int b = 0; b < fixed; ++b) {
      const Environment& e = *(*base)[b];
      envs.push_back(domain.parse_environment(e.to_json(), "training set: given environment \"" + e.name() + "\""));
      shown.insert(e.features_present());
    }
    // Extending a set: the proxies right in every environment so far. A drawn environment that
    // would leave fewer than min_intersection of them is rejected at once, else hardly any
    // random additions would keep a small intersection non-empty.
    std::vector<bool> common;
    if (fixed > 0) {
      auto base_tables = build_tables(envs, proxies, execution.quiet());
      const FeasibleSets fs = feasible_sets(envs, base_tables, truth, domain.feasible_epsilon());
      common.assign(static_cast<std::size_t>(o.proxies), true);
      for (const auto& m : fs.member)
        for (int p = 0; p < o.proxies; ++p) common[p] = common[p] && m[p];
    }
    int guard = 0, alike_in_a_row = 0, disallowed_in_a_row = 0;
    // The dead-end tests below need room: at least 1000 draws per attempt.
    while (static_cast<int>(envs.size()) < o.count && guard++ < std::max(1100, 100 * o.count)) {
      auto env = domain.random_environment(rng, fresh_name(envs.size()));
      const std::vector<bool> present = env->features_present();
      if (!allowed(present)) {
        if (++disallowed_in_a_row >= 1000) {
          summary.message = "could not draw environments with the features asked for (features_present " +
                            std::to_string(o.features_present) + ", allow_all_features " +
                            (o.allow_all_features ? "true" : "false") + ") in 1000 draws";
          return {std::move(envs), summary};
        }
        continue;
      }
      disallowed_in_a_row = 0;
      // Only accepted environments claim their feature set: a rejected one must not block it.
      if (!o.allow_alike && !present.empty() && shown.count(present)) {
        // Every draw repeats a feature set already shown: there are not enough distinct ones.
        if (++alike_in_a_row >= 1000) {
          summary.message =
              "could not find " + std::to_string(o.count) + " environments that show different sets of features";
          return {std::move(envs), summary};
        }
        continue;
      }
      alike_in_a_row = 0;
      EnvironmentSet one;
      one.push_back(std::move(env));
      auto table = build_tables(one, proxies, execution.quiet());
      ++drawn;
      show();
      const FeasibleSets one_fs = feasible_sets(one, table, truth, domain.feasible_epsilon());
      const double f = one_fs.fraction[0];
      if (f < o.min_feasible || f > o.max_feasible) continue;
      if (!common.empty()) {
        std::vector<bool> kept(common.size());
        long left = 0;
        for (std::size_t p = 0; p < common.size(); ++p) left += (kept[p] = common[p] && one_fs.member[0][p]) ? 1 : 0;
        if (static_cast<double>(left) / o.proxies < o.min_intersection) continue;
        common = std::move(kept);
      }
      shown.insert(present);
      envs.push_back(std::move(one[0]));
      show();
    }
    if (static_cast<int>(envs.size()) < o.count) continue;
    // ... then the set as a whole, on its intersection.
    progress.finish();  // the whole set's build shows its own line
    auto tables = build_tables(envs, proxies, execution);
    FeasibleSets fs = feasible_sets(envs, tables, truth, domain.feasible_epsilon());
    summary.feasible = fs.fraction;
    summary.intersection = fs.intersection;
    if (fs.intersection >= o.min_intersection && fs.intersection <= o.max_intersection) {
      summary.success = true;
      return {std::move(envs), summary};
    }
  }
  summary.attempts = o.max_attempts;
  summary.message = "no set met the bounds in " + std::to_string(o.max_attempts) + " attempts";
  return {std::move(envs), summary};
}

}  // namespace ird
