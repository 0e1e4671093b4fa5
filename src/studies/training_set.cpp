#include "ird/studies/training_set.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <set>

#include "ird/core/progress.hpp"
#include "ird/evaluation/evaluation.hpp"

namespace ird {
namespace {

// A planned environment: all a candidate set needs of it is its feasible set, and a set's
// feasible sets are its environments' (feasible_sets works per environment), so each
// environment is planned once however many candidate sets it joins.
struct Drawn {
  std::unique_ptr<Environment> env;
  std::vector<bool> member;  // [proxy]: feasible here
  double fraction = 0;
  std::vector<bool> present;
};

Drawn plan_one(std::unique_ptr<Environment> env, const ProxySamples& proxies, const Vector& truth, double epsilon,
               const Execution& execution) {
  EnvironmentSet one;
  one.push_back(std::move(env));
  const auto tables = build_tables(one, proxies, execution);
  FeasibleSets fs = feasible_sets(one, tables, truth, epsilon);
  Drawn d{std::move(one[0]), std::move(fs.member[0]), fs.fraction[0], {}};
  d.present = d.env->features_present();
  return d;
}

std::vector<bool> both(const std::vector<bool>& a, const std::vector<bool>& b) {
  std::vector<bool> out(a.size());
  for (std::size_t p = 0; p < a.size(); ++p) out[p] = a[p] && b[p];
  return out;
}

double share(const std::vector<bool>& member) {
  return member.empty()
             ? 0
             : static_cast<double>(std::count(member.begin(), member.end(), true)) / static_cast<double>(member.size());
}

// Fractions in a message, to 4 significant digits (they are counts of proxies over thousands).
std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

std::string fractions_text(const std::vector<double>& f) {
  std::string out;
  for (double x : f) out += (out.empty() ? "" : ", ") + number(x);
  return out;
}

// How close a failed search came, for its message: the complete sets nearest each bound. (The
// pooled search cuts sets on their way below min_intersection, so there it sees only those
// above it.)
class Closest {
 public:
  void see(double intersection, const std::vector<double>& feasible, const TrainingSetOptions& o) {
    ++sets_;
    if (intersection > o.max_intersection && intersection < lowest_above_)
      lowest_above_ = intersection, feasible_above_ = feasible;
    if (intersection < o.min_intersection && intersection > highest_below_) highest_below_ = intersection;
  }
  std::string text(const TrainingSetOptions& o, long planned, long within) const {
    std::string out = "; " + std::to_string(planned) + " environments planned, " + std::to_string(within) +
                      " within the feasible bounds, " + std::to_string(sets_) + " complete sets tried";
    if (feasible_above_.size())
      out += "; the least intersection above max_intersection " + number(o.max_intersection) + " was " +
             number(lowest_above_) + " (feasible fractions " + fractions_text(feasible_above_) + ")";
    if (highest_below_ >= 0 && o.search == SetSearch::kSets)
      out += "; the greatest below min_intersection " + number(o.min_intersection) + " was " + number(highest_below_);
    return out;
  }

 private:
  long sets_ = 0;
  double lowest_above_ = 2, highest_below_ = -1;
  std::vector<double> feasible_above_;
};

}  // namespace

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
  const int need = o.count - fixed;  // environments to draw
  const double epsilon = domain.feasible_epsilon();
  // The presence rules, where the domain reports presence.
  auto allowed = [&](const std::vector<bool>& present) {
    if (present.empty()) return true;
    const int shown = static_cast<int>(std::count(present.begin(), present.end(), true));
    if (!o.allow_all_features && shown == domain.num_features()) return false;
    return o.features_present == 0 || shown == o.features_present;
  };
  auto alike = [&](const std::vector<bool>& present, const std::set<std::vector<bool>>& shown) {
    return !o.allow_alike && !present.empty() && shown.count(present);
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
  // The given environments, planned once: every candidate set contains them.
  std::vector<Drawn> given;
  std::set<std::vector<bool>> given_shown;
  std::vector<bool> given_common;  // the proxies right in every given environment (empty: none given)
  for (int b = 0; b < fixed; ++b) {
    const Environment& e = *(*base)[b];
    given.push_back(
        plan_one(domain.parse_environment(e.to_json(), "training set: given environment \"" + e.name() + "\""), proxies,
                 truth, epsilon, execution.quiet()));
    given_shown.insert(given.back().present);
    given_common = given_common.empty() ? given.back().member : both(given_common, given.back().member);
  }
  auto below_min = [&](const std::vector<bool>& common) { return share(common) < o.min_intersection; };
  TrainingSetSummary summary;
  Closest closest;
  long planned = 0, within = 0;  // environments planned, and within the feasible bounds
  // The presence rules on one draw: true (and counted) if it breaks them; 1000 such draws in a
  // row mean the rules cannot be met, and leave a message.
  int disallowed_in_a_row = 0;
  auto disallowed = [&](const Environment& env) {
    if (allowed(env.features_present())) {
      disallowed_in_a_row = 0;
      return false;
    }
    if (++disallowed_in_a_row >= 1000)
      summary.message = "could not draw environments with the features asked for (features_present " +
                        std::to_string(o.features_present) + ", allow_all_features " +
                        (o.allow_all_features ? "true" : "false") + ") in 1000 draws";
    return true;
  };
  // The set: copies of the given environments, then the drawn ones, named in order.
  auto result = [&](std::vector<Drawn*> drawn, bool success) {
    EnvironmentSet envs;
    summary.feasible.clear();
    std::vector<bool> common = given_common;
    for (auto& g : given) {
      envs.push_back(domain.parse_environment(g.env->to_json(), "training set"));
      summary.feasible.push_back(g.fraction);
    }
    for (Drawn* d : drawn) {
      json j = d->env->to_json();
      j["name"] = fresh_name(envs.size());
      envs.push_back(domain.parse_environment(j, "training set"));
      summary.feasible.push_back(d->fraction);
      common = common.empty() ? d->member : both(common, d->member);
    }
    summary.intersection = share(common);
    summary.success = success;
    if (!success) summary.message += closest.text(o, planned, within);
    return std::pair<EnvironmentSet, TrainingSetSummary>{std::move(envs), summary};
  };
  auto feasible_of = [&](const std::vector<Drawn*>& drawn) {
    std::vector<double> f;
    for (const auto& g : given) f.push_back(g.fraction);
    for (const Drawn* d : drawn) f.push_back(d->fraction);
    return f;
  };

  if (o.search == SetSearch::kPool && need > 0) {
    // Every environment within the feasible bounds joins the pool; each newcomer is tried in
    // every set of need pool environments that contains it (earlier sets were tried before),
    // in a fixed order, and the first set within the intersection bounds is taken.
    std::vector<Drawn> pool;
    pool.reserve(static_cast<std::size_t>(o.max_attempts));
    Progress progress("training set: environments planned", o.max_attempts, execution.progress);
    std::vector<Drawn*> chosen;
    std::set<std::vector<bool>> shown = given_shown;
    // Depth-first over pool[0, end) in increasing index; a partial set already below
    // min_intersection is cut, as more environments can only shrink the intersection.
    std::function<bool(std::size_t, const std::vector<bool>&)> extend = [&](std::size_t end,
                                                                            const std::vector<bool>& common) {
      if (static_cast<int>(chosen.size()) == need) {
        const double x = share(common);
        closest.see(x, feasible_of(chosen), o);
        return x >= o.min_intersection && x <= o.max_intersection;
      }
      for (std::size_t i = 0; i < end; ++i) {
        Drawn& d = pool[i];
        if (alike(d.present, shown)) continue;
        std::vector<bool> next = common.empty() ? d.member : both(common, d.member);
        if (below_min(next)) continue;
        chosen.push_back(&d);
        const bool claims = !o.allow_alike && !d.present.empty();  // then it was not shown yet
        if (claims) shown.insert(d.present);
        if (extend(i, next)) return true;
        chosen.pop_back();
        if (claims) shown.erase(d.present);
      }
      return false;
    };
    for (summary.attempts = 1; summary.attempts <= o.max_attempts; ++summary.attempts) {
      auto env = domain.random_environment(rng, "pool-" + std::to_string(planned + 1));
      if (disallowed(*env)) {
        if (!summary.message.empty()) return result({}, false);
        --summary.attempts;  // an attempt is an environment planned
        continue;
      }
      Drawn d = plan_one(std::move(env), proxies, truth, epsilon, execution.quiet());
      ++planned;
      progress.set(planned, "(" + std::to_string(pool.size()) + " in the pool)");
      if (d.fraction < o.min_feasible || d.fraction > o.max_feasible) continue;
      ++within;
      if (alike(d.present, given_shown)) continue;
      // Cut at once an environment that no set could keep above min_intersection.
      const std::vector<bool> start = given_common.empty() ? d.member : both(given_common, d.member);
      if (below_min(start)) continue;
      pool.push_back(std::move(d));
      Drawn& newest = pool.back();
      chosen.assign(1, &newest);
      shown = given_shown;
      if (!newest.present.empty()) shown.insert(newest.present);
      if (extend(pool.size() - 1, start)) {
        progress.finish();
        std::sort(chosen.begin(), chosen.end(), std::less<Drawn*>());  // in the order drawn
        return result(chosen, true);
      }
    }
    progress.finish();
    summary.attempts = o.max_attempts;
    summary.message = "no set of " + std::to_string(o.count) + " met the bounds (search pool)";
    std::vector<Drawn*> last;
    for (std::size_t i = pool.size() > static_cast<std::size_t>(need) ? pool.size() - need : 0; i < pool.size(); ++i)
      last.push_back(&pool[i]);
    return result(last, false);
  }

  std::vector<Drawn> set;
  for (summary.attempts = 1; summary.attempts <= o.max_attempts; ++summary.attempts) {
    // Rejection can take many minutes on the arm (every draw plans all proxies).
    Progress progress("training set, attempt " + std::to_string(summary.attempts) + " of " +
                          std::to_string(o.max_attempts) + ": environments accepted",
                      o.count, execution.progress);
    auto show = [&] {
      progress.set(static_cast<long>(fixed + set.size()), "(" + std::to_string(planned) + " environments planned)");
    };
    // Draw environments one at a time, rejecting single ones early (cheap) ...
    set.clear();
    std::set<std::vector<bool>> shown = given_shown;
    // Extending a set: the proxies right in every environment so far. A drawn environment that
    // would leave fewer than min_intersection of them is rejected at once, else hardly any
    // random additions would keep a small intersection non-empty.
    std::vector<bool> common = given_common;
    int guard = 0, alike_in_a_row = 0;
    // The dead-end tests below need room: at least 1000 draws per attempt.
    while (static_cast<int>(set.size()) < need && guard++ < std::max(1100, 100 * o.count)) {
      auto env = domain.random_environment(rng, fresh_name(fixed + set.size()));
      if (disallowed(*env)) {
        if (!summary.message.empty()) return result({}, false);
        continue;
      }
      // Only accepted environments claim their feature set: a rejected one must not block it.
      if (alike(env->features_present(), shown)) {
        // Every draw repeats a feature set already shown: there are not enough distinct ones.
        if (++alike_in_a_row >= 1000) {
          summary.message =
              "could not find " + std::to_string(o.count) + " environments that show different sets of features";
          return result({}, false);
        }
        continue;
      }
      alike_in_a_row = 0;
      Drawn d = plan_one(std::move(env), proxies, truth, epsilon, execution.quiet());
      ++planned;
      show();
      if (d.fraction < o.min_feasible || d.fraction > o.max_feasible) continue;
      ++within;
      if (fixed > 0) {
        std::vector<bool> kept = both(common, d.member);
        if (below_min(kept)) continue;
        common = std::move(kept);
      }
      shown.insert(d.present);
      set.push_back(std::move(d));
      show();
    }
    if (static_cast<int>(set.size()) < need) continue;
    progress.finish();
    // ... then the set as a whole, on its intersection.
    std::vector<Drawn*> drawn;
    for (auto& d : set) drawn.push_back(&d);
    std::vector<bool> all = given_common;
    for (const Drawn* d : drawn) all = all.empty() ? d->member : both(all, d->member);
    const double x = share(all);
    closest.see(x, feasible_of(drawn), o);
    if (x >= o.min_intersection && x <= o.max_intersection) return result(drawn, true);
  }
  summary.attempts = o.max_attempts;
  summary.message = "no set met the bounds in " + std::to_string(o.max_attempts) + " attempts";
  std::vector<Drawn*> last;
  for (auto& d : set) last.push_back(&d);
  return result(last, false);
}

}  // namespace ird
