#include "ird/studies/training_set.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <set>

#include "ird/core/progress.hpp"
#include "ird/evaluation/evaluation.hpp"
#include "ird/tables/table_cache.hpp"

namespace ird {
namespace {

// Which proxies of the sample are feasible, as bits: the pooled search intersects many sets.
struct ProxyBits {
  std::vector<std::uint64_t> words;
  int size = 0;

  static ProxyBits of(const std::vector<bool>& member) {
    ProxyBits b;
    b.size = static_cast<int>(member.size());
    b.words.assign((member.size() + 63) / 64, 0);
    for (std::size_t p = 0; p < member.size(); ++p)
      if (member[p]) b.words[p / 64] |= std::uint64_t{1} << (p % 64);
    return b;
  }
  /// this ∧ other, into out (sized alike: no allocation in the search).
  void both(const ProxyBits& other, ProxyBits& out) const {
    out.size = size;
    out.words.resize(words.size());
    for (std::size_t w = 0; w < words.size(); ++w) out.words[w] = words[w] & other.words[w];
  }
  double share() const {
    long n = 0;
    for (std::uint64_t w : words) n += std::popcount(w);
    return size ? static_cast<double>(n) / size : 0;
  }
};

// A planned environment: all a candidate set needs of it is its feasible set, and a set's
// feasible sets are its environments' (feasible_sets works per environment), so each
// environment is planned once however many candidate sets it joins.
struct Drawn {
  std::unique_ptr<Environment> env;
  ProxyBits member;  // feasible here
  double fraction = 0;
  std::vector<bool> present;
};

Drawn plan_one(const Domain& domain, std::unique_ptr<Environment> env, const ProxySamples& proxies, const Vector& truth,
               double epsilon, const Execution& execution, const std::string& cache_dir) {
  EnvironmentSet one;
  one.push_back(std::move(env));
  const auto tables = cache_dir.empty() ? build_tables(one, proxies, execution)
                                        : cached_tables(domain, one, proxies, execution, cache_dir);
  FeasibleSets fs = feasible_sets(one, tables, truth, epsilon);
  Drawn d{std::move(one[0]), ProxyBits::of(fs.member[0]), fs.fraction[0], {}};
  d.present = d.env->features_present();
  return d;
}

// The proxies right in every one of `sets` (and in `start`, unless it is empty).
ProxyBits all_of(const ProxyBits& start, const std::vector<const Drawn*>& sets) {
  ProxyBits out = start;
  for (const Drawn* d : sets) {
    if (out.words.empty())
      out = d->member;
    else
      out.both(d->member, out);
  }
  return out;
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
// pooled search, and a set search with given environments, cut sets on their way below
// min_intersection, so they see only those above it.)
class Closest {
 public:
  /// `feasible()` gives the set's fractions, asked for only when they are kept.
  template <class Fractions>
  void see(double intersection, const Fractions& feasible, const TrainingSetOptions& o) {
    ++sets_;
    if (intersection > o.max_intersection && intersection < lowest_above_)
      lowest_above_ = intersection, feasible_above_ = feasible();
    if (intersection < o.min_intersection && intersection > highest_below_) highest_below_ = intersection;
  }
  std::string text(const TrainingSetOptions& o, long planned, long within) const {
    std::string out = "; " + std::to_string(planned) + " environments planned, " + std::to_string(within) +
                      " within the feasible bounds, " + std::to_string(sets_) +
                      (sets_ == 1 ? " complete set tried" : " complete sets tried");
    if (!feasible_above_.empty())
      out += "; the least intersection above max_intersection " + number(o.max_intersection) + " was " +
             number(lowest_above_) + " (feasible fractions " + fractions_text(feasible_above_) + ")";
    if (highest_below_ >= 0)
      out += "; the greatest below min_intersection " + number(o.min_intersection) + " was " + number(highest_below_);
    return out;
  }

 private:
  long sets_ = 0;
  double lowest_above_ = 2, highest_below_ = -1;
  std::vector<double> feasible_above_;
};

// C(n, k), saturating at `cap` (the pooled search's bound on its candidate sets).
double choose(long n, long k, double cap) {
  double c = 1;
  for (long i = 0; i < k; ++i) {
    c = c * static_cast<double>(n - i) / static_cast<double>(i + 1);
    if (c > cap) return cap + 1;
  }
  return c;
}

// The pooled search's limit on candidate sets over a whole run (C(max_attempts, count − given)):
// about a minute of intersections; beyond it the search, not the planning, would decide the time.
constexpr double kMaxPoolSets = 1e9;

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
                                                                    const Execution& execution,
                                                                    const std::string& cache_dir) {
  std::string error;
  if (!o.IsValid(&error)) throw InputError("training set: " + error);
  if (o.features_present > domain.num_features())
    throw InputError("training set: features_present: expected 0 (any) or 1.." + std::to_string(domain.num_features()));
  const int fixed = base ? static_cast<int>(base->size()) : 0;
  if (fixed > o.count)
    throw InputError("training set: count: expected at least the " + std::to_string(fixed) + " given environments");
  check_in_box(truth, domain.proxy_space(), "training set: true weights");
  const int need = o.count - fixed;  // environments to draw
  const bool pooled = o.search == SetSearch::kPool && need > 0;
  if (pooled && choose(o.max_attempts, need, kMaxPoolSets) > kMaxPoolSets)
    throw InputError("training set: search pool: max_attempts " + std::to_string(o.max_attempts) + " with " +
                     std::to_string(need) + " environments to draw allows more than 1e9 candidate sets; expected a " +
                     "lower max_attempts or count");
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
  auto plan = [&](std::unique_ptr<Environment> env) {
    return plan_one(domain, std::move(env), proxies, truth, epsilon, execution.quiet(), cache_dir);
  };
  // The given environments, planned once: every candidate set contains them.
  std::vector<Drawn> given;
  std::set<std::vector<bool>> given_shown;
  for (int b = 0; b < fixed; ++b) {
    const Environment& e = *(*base)[b];
    given.push_back(
        plan(domain.parse_environment(e.to_json(), "training set: given environment \"" + e.name() + "\"")));
    given_shown.insert(given.back().present);
  }
  std::vector<const Drawn*> given_ptrs;
  for (const auto& g : given) given_ptrs.push_back(&g);
  const ProxyBits given_common = all_of({}, given_ptrs);  // no words: nothing given
  auto below_min = [&](const ProxyBits& common) { return common.share() < o.min_intersection; };
  auto feasible_of = [&](std::vector<const Drawn*> drawn) {
    std::sort(drawn.begin(), drawn.end(), std::less<const Drawn*>());  // in the order drawn
    std::vector<double> f;
    for (const auto& g : given) f.push_back(g.fraction);
    for (const Drawn* d : drawn) f.push_back(d->fraction);
    return f;
  };
  TrainingSetSummary summary;
  Closest closest;
  long planned = 0, within = 0;  // environments planned, and within the feasible bounds
  // The presence rules on one draw: true if it breaks them; 1000 such draws in a row mean the
  // rules cannot be met, and leave a message.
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
  const std::string alike_message =
      "could not find " + std::to_string(o.count) + " environments that show different sets of features";
  // The environments returned: copies of the given ones, then `drawn`, named in order. On
  // success the summary's fractions are theirs; on failure they stay the last complete set's.
  auto result = [&](std::vector<const Drawn*> drawn, bool success) {
    std::sort(drawn.begin(), drawn.end(), std::less<const Drawn*>());
    EnvironmentSet envs;
    for (const auto& g : given) envs.push_back(domain.parse_environment(g.env->to_json(), "training set"));
    for (const Drawn* d : drawn) {
      json j = d->env->to_json();
      j["name"] = fresh_name(envs.size());
      envs.push_back(domain.parse_environment(j, "training set"));
    }
    if (success) {
      summary.feasible = feasible_of(drawn);
      summary.intersection = all_of(given_common, drawn).share();
    }
    summary.success = success;
    if (!success) summary.message += closest.text(o, planned, within);
    return std::pair<EnvironmentSet, TrainingSetSummary>{std::move(envs), summary};
  };
  // A complete candidate set: seen, and whether it meets the intersection bounds.
  auto judge = [&](const std::vector<const Drawn*>& drawn, double x) {
    closest.see(
        x, [&] { return feasible_of(drawn); }, o);
    if (!pooled) summary.feasible = feasible_of(drawn), summary.intersection = x;  // the last complete set's
    return x >= o.min_intersection && x <= o.max_intersection;
  };

  if (pooled) {
    // Every environment within the feasible bounds joins the pool; each newcomer is tried in
    // every set of need pool environments that contains it (earlier sets were tried before),
    // depth-first, and the first set within the intersection bounds is taken.
    std::vector<Drawn> pool;
    pool.reserve(static_cast<std::size_t>(o.max_attempts));  // pointers into it stay valid
    Progress progress("training set: environments planned", o.max_attempts, execution.progress);
    std::vector<const Drawn*> chosen;
    std::set<std::vector<bool>> shown;
    std::vector<ProxyBits> partial(static_cast<std::size_t>(need) + 1);  // [depth]: the set so far
    // Sets of pool[0, end) in decreasing index below the ones chosen; a partial set already
    // below min_intersection is cut, as more environments can only shrink the intersection.
    std::function<bool(std::size_t)> extend = [&](std::size_t end) {
      const std::size_t depth = chosen.size();
      if (static_cast<int>(depth) == need) return judge(chosen, partial[depth].share());
      for (std::size_t i = 0; i < end; ++i) {
        const Drawn& d = pool[i];
        if (alike(d.present, shown)) continue;
        partial[depth].both(d.member, partial[depth + 1]);
        if (below_min(partial[depth + 1])) continue;
        chosen.push_back(&d);
        const bool claims = !o.allow_alike && !d.present.empty();  // then it was not shown yet
        if (claims) shown.insert(d.present);
        if (extend(i)) return true;
        chosen.pop_back();
        if (claims) shown.erase(d.present);
      }
      return false;
    };
    int alike_in_a_row = 0;
    for (summary.attempts = 1; summary.attempts <= o.max_attempts; ++summary.attempts) {
      auto env = domain.random_environment(rng, "pool-" + std::to_string(planned + 1));
      // Presence is known before planning: a draw the rules or the given ones exclude is
      // not an attempt.
      const bool ruled_out = disallowed(*env);
      if (!summary.message.empty()) return result({}, false);
      const bool repeats_given = alike(env->features_present(), given_shown);
      if (ruled_out || repeats_given) {
        if (repeats_given && ++alike_in_a_row >= 1000) {
          summary.message = alike_message;
          return result({}, false);
        }
        --summary.attempts;
        continue;
      }
      alike_in_a_row = 0;
      Drawn d = plan(std::move(env));
      ++planned;
      progress.set(planned, "(" + std::to_string(pool.size()) + " in the pool)");
      if (d.fraction < o.min_feasible || d.fraction > o.max_feasible) continue;
      ++within;
      // Cut at once an environment that no set could keep above min_intersection.
      if (given_common.words.empty())
        partial[1] = d.member;
      else
        given_common.both(d.member, partial[1]);
      if (below_min(partial[1])) continue;
      pool.push_back(std::move(d));
      chosen.assign(1, &pool.back());
      shown = given_shown;
      if (!pool.back().present.empty()) shown.insert(pool.back().present);
      if (extend(pool.size() - 1)) {
        progress.finish();
        return result(chosen, true);
      }
    }
    progress.finish();
    summary.attempts = o.max_attempts;
    summary.message = "no set of " + std::to_string(o.count) + " met the bounds (search pool)";
    return result({}, false);
  }

  std::vector<Drawn> set;
  auto set_ptrs = [&] {
    std::vector<const Drawn*> p;
    for (const auto& d : set) p.push_back(&d);
    return p;
  };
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
    ProxyBits common = given_common;
    int guard = 0, alike_in_a_row = 0;
    disallowed_in_a_row = 0;
    // The dead-end tests below need room: at least 1000 draws per attempt.
    while (static_cast<int>(set.size()) < need && guard++ < std::max(1100, 100 * o.count)) {
      auto env = domain.random_environment(rng, fresh_name(fixed + set.size()));
      if (disallowed(*env)) {
        if (!summary.message.empty()) return result(set_ptrs(), false);
        continue;
      }
      // Only accepted environments claim their feature set: a rejected one must not block it.
      if (alike(env->features_present(), shown)) {
        // Every draw repeats a feature set already shown: there are not enough distinct ones.
        if (++alike_in_a_row >= 1000) {
          summary.message = alike_message;
          return result(set_ptrs(), false);
        }
        continue;
      }
      alike_in_a_row = 0;
      Drawn d = plan(std::move(env));
      ++planned;
      show();
      if (d.fraction < o.min_feasible || d.fraction > o.max_feasible) continue;
      ++within;
      if (fixed > 0) {
        ProxyBits kept;
        common.both(d.member, kept);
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
    if (judge(set_ptrs(), all_of(given_common, set_ptrs()).share())) return result(set_ptrs(), true);
  }
  summary.attempts = o.max_attempts;
  summary.message = "no set met the bounds in " + std::to_string(o.max_attempts) + " attempts";
  return result(set_ptrs(), false);
}

}  // namespace ird
