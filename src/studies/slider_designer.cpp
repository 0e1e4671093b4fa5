#include "ird/studies/slider_designer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace ird {

namespace {
// The studio's slider step (web/src/designer/sliders.js): a power of ten near 1/100 of the span.
double slider_step(double lo, double hi) { return std::pow(10.0, std::round(std::log10((hi - lo) / 100.0))); }

// What a person sees of one environment after a Run: whether the path is the desired one, how
// far from it it looks, and per feature the noticed difference current − desired (0: unnoticed).
struct Seen {
  bool matched = false;
  double distance = 0;
  Vector difference;
  Vector relative;  ///< |difference| / the feature's size in the two trajectories
};
}  // namespace

bool SliderDesignerOptions::IsValid(std::string* error) const { return check_fields(*this, error); }

SliderDesigner::SliderDesigner(const Domain& domain, const EnvironmentSet& envs, const Vector& truth,
                               const SliderDesignerOptions& options)
    : domain_(domain), envs_(envs), options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("slider designer: " + error);
  if (options.sliders_per_run > domain.num_features())
    throw InputError("slider designer: sliders_per_run: expected at most the " + std::to_string(domain.num_features()) +
                     " features");
  if (envs.empty()) throw InputError("slider designer: expected at least one training environment");
  check_in_box(truth, domain.proxy_space(), "slider designer: true weights");
  const Box& box = domain.proxy_space();
  initial_ = (box.lower + box.upper) / 2;
  resolution_.resize(box.dim());
  for (int f = 0; f < box.dim(); ++f) resolution_[f] = slider_step(box.lower[f], box.upper[f]);
  // The desired trajectories, shown to the participant as the paper did.
  for (const auto& e : envs) desired_.push_back(e->plan(truth));
}

SliderDesigner::RunView SliderDesigner::run(int e, const Vector& sliders) const {
  std::string bytes(static_cast<std::size_t>(sliders.size()) * sizeof(double), '\0');
  std::memcpy(bytes.data(), sliders.data(), bytes.size());
  auto key = std::make_pair(e, std::move(bytes));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = runs_.find(key); it != runs_.end()) {
      ++shared_;
      return it->second;
    }
  }
  // Planned outside the lock; two designers planning the same Run get the same plan.
  const Plan p = envs_[e]->plan(sliders);
  RunView v{p.features, envs_[e]->distance(*p.trajectory, *desired_[e].trajectory)};
  std::lock_guard<std::mutex> lock(mutex_);
  runs_.emplace(std::move(key), v);
  return v;
}

long SliderDesigner::runs_planned() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<long>(runs_.size());
}

long SliderDesigner::runs_shared() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return shared_;
}

SliderSession SliderDesigner::design(DesignMode condition, Rng& rng, std::vector<StudyEvent>& log,
                                     std::int64_t& clock_ms) const {
  const SliderDesignerOptions& o = options_;
  const Box& box = domain_.proxy_space();
  const auto& names = domain_.feature_names();
  const int k = domain_.num_features();
  const int n = static_cast<int>(envs_.size());
  const bool joint = condition == DesignMode::kJoint;
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  // Time (Keystroke-Level Model): a click is P + 2B; a drag is M + P + B + P + B (decide,
  // point at the handle, press, drag, release); a look at one environment is one M.
  const double click = o.point_seconds + 2 * o.button_seconds;
  const double drag = o.mental_seconds + 2 * o.point_seconds + 2 * o.button_seconds;
  auto wait = [&clock_ms](double seconds) { clock_ms += std::llround(seconds * 1000.0); };
  auto record = [&](StudyEvent::Type type, const std::string& env, const std::string& feature, double value) {
    StudyEvent e;
    e.type = type;
    e.time_ms = clock_ms;
    e.condition = condition;
    e.environment = env;
    e.feature = feature;
    e.value = value;
    log.push_back(std::move(e));
  };

  // Perception of one environment's plan against its desired trajectory (Weber-noisy).
  auto see = [&](int e, const RunView& p) {
    Seen s;
    const double d = p.distance;
    s.matched = d <= domain_.feasible_epsilon();
    s.distance = std::max(0.0, d * (1 + o.perception_noise * normal(rng)));
    s.difference = Vector::Zero(k);
    s.relative = Vector::Zero(k);
    for (int f = 0; f < k; ++f) {
      const double diff = p.features[f] - desired_[e].features[f];
      const double size = std::max(std::fabs(p.features[f]), std::fabs(desired_[e].features[f]));
      const double seen = diff * (1 + o.perception_noise * normal(rng));
      if (s.matched || size <= 0 || std::fabs(seen) <= o.perception_noise * size) continue;  // unnoticed
      s.difference[f] = seen;
      s.relative[f] = std::fabs(seen) / size;
    }
    return s;
  };

  // Slider state of one slider set: current values, and per slider the step and last direction.
  struct Sliders {
    Vector w, step, last;
  };
  auto fresh = [&] {
    Sliders s{initial_, (box.upper - box.lower) * o.initial_step, Vector::Zero(k)};
    return s;
  };
  // Drags slider f one step in direction dir (±1); a reversal shrinks the step first.
  auto move = [&](Sliders& s, int f, int dir, const std::string& env) {
    if (s.last[f] != 0 && s.last[f] != dir) s.step[f] *= o.step_shrink;
    s.step[f] = std::max(s.step[f], resolution_[f]);
    const double landed = s.w[f] + dir * s.step[f] * std::max(0.0, 1 + o.motor_noise * normal(rng));
    double v = box.lower[f] + std::round((landed - box.lower[f]) / resolution_[f]) * resolution_[f];
    if (v == s.w[f]) v += dir * resolution_[f];  // a drag moves the handle at least one notch
    v = std::clamp(v, box.lower[f], box.upper[f]);
    s.last[f] = dir;
    s.w[f] = v;
    wait(drag);
    record(StudyEvent::Type::kSlider, env, names[f], v);
  };
  // Sets the sliders to remembered values (the best seen) before submitting.
  auto restore = [&](Sliders& s, const Vector& target, const std::string& env) {
    for (int f = 0; f < k; ++f) {
      if (s.w[f] == target[f]) continue;
      s.w[f] = target[f];
      wait(drag);
      record(StudyEvent::Type::kSlider, env, names[f], target[f]);
    }
  };
  // Which sliders to move and which way, from what is seen in one environment: the noticed
  // discrepancies by the Luce choice rule, each pushed against its discrepancy (too much of a
  // feature: lower its weight). Nothing noticed: one random slider, random direction.
  auto adjust = [&](Sliders& s, const Seen& seen, const std::string& env) {
    std::vector<int> chosen;
    Vector weight = Vector::Zero(k);
    for (int f = 0; f < k; ++f) {
      if (seen.difference[f] == 0) continue;
      const int dir = seen.difference[f] > 0 ? -1 : 1;
      const bool movable = dir < 0 ? s.w[f] > box.lower[f] : s.w[f] < box.upper[f];
      if (movable) weight[f] = std::exp((seen.relative[f] - seen.relative.maxCoeff()) / o.choice_temperature);
    }
    for (int pick = 0; pick < o.sliders_per_run && weight.sum() > 0; ++pick) {
      std::discrete_distribution<int> luce(weight.data(), weight.data() + k);
      const int f = luce(rng);
      move(s, f, seen.difference[f] > 0 ? -1 : 1, env);
      weight[f] = 0;
      chosen.push_back(f);
    }
    if (!chosen.empty()) return true;
    std::vector<std::pair<int, int>> options;  // (feature, direction) that can move
    for (int f = 0; f < k; ++f) {
      if (s.w[f] > box.lower[f]) options.push_back({f, -1});
      if (s.w[f] < box.upper[f]) options.push_back({f, 1});
    }
    if (options.empty()) return false;
    const auto [f, dir] = options[std::uniform_int_distribution<int>(0, static_cast<int>(options.size()) - 1)(rng)];
    move(s, f, dir, env);
    return true;
  };

  SliderSession session;
  if (!joint) {
    // Independent: one environment at a time, each with its own sliders and budget.
    session.proxies.resize(n);
    for (int e = 0; e < n; ++e) {
      const std::string& env = envs_[e]->name();
      if (e > 0) wait(click);  // open the next environment
      wait(o.mental_seconds);  // look at its desired trajectory
      Sliders s = fresh();
      Vector best = s.w;
      double best_distance = std::numeric_limits<double>::infinity();
      bool matched = false;
      for (int runs = 1, stale = 0;; ++runs) {
        // Run, then look at the result.
        wait(click);
        record(StudyEvent::Type::kRun, env, "", 0);
        ++session.runs;
        wait(o.response_seconds + o.mental_seconds);
        const Seen seen = see(e, run(e, s.w));
        if (seen.matched) {
          best = s.w;
          matched = true;
          break;
        }
        if (seen.distance < best_distance) {
          best_distance = seen.distance;
          best = s.w;
          stale = 0;
        } else {
          ++stale;
        }
        if (runs >= o.max_runs_per_environment || stale >= o.patience) break;  // gives up
        if (!adjust(s, seen, env)) break;
      }
      restore(s, best, env);
      session.proxies[e] = best;
      session.matched += matched ? 1 : 0;
    }
  } else {
    // Joint: one slider set, every environment looked at after each Run; the designer works on
    // the environment that looks furthest from its desired trajectory.
    wait(n * o.mental_seconds);
    Sliders s = fresh();
    Vector best = s.w;
    int best_matched = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (int runs = 1, stale = 0;; ++runs) {
      wait(click);
      record(StudyEvent::Type::kRun, "", "", 0);
      ++session.runs;
      wait(o.response_seconds + n * o.mental_seconds);
      std::vector<Seen> seen;
      int matched = 0, focus = -1;
      double total = 0;
      for (int e = 0; e < n; ++e) {
        seen.push_back(see(e, run(e, s.w)));
        matched += seen.back().matched ? 1 : 0;
        total += seen.back().distance;
        if (!seen.back().matched && (focus < 0 || seen.back().distance > seen[focus].distance)) focus = e;
      }
      if (matched > best_matched || (matched == best_matched && total < best_distance)) {
        best_matched = matched;
        best_distance = total;
        best = s.w;
        stale = 0;
      } else {
        ++stale;
      }
      if (matched == n) break;
      if (runs >= n * o.max_runs_per_environment || stale >= o.patience) break;
      if (!adjust(s, seen[focus], "")) break;
    }
    restore(s, best, "");
    session.proxies = {best};
    session.matched = std::max(best_matched, 0);
  }
  wait(click);
  record(StudyEvent::Type::kSubmit, "", "", 0);
  return session;
}

}  // namespace ird
