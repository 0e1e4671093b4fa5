#include "ird/studio/project.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>

#include "ird/core/data_dir.hpp"
#include "ird/core/parallel.hpp"
#include "ird/io/json_reader.hpp"
#include "ird/io/settings_json.hpp"

namespace ird::studio {

namespace {

// Extra for viewers: the grid's terrain letters ([{name, letter}]), so a layout's rows can be
// coloured by name. Other domains have none.
void add_terrains(json& j, const Domain& d) {
  const json spec = d.to_json();
  if (spec.contains("terrains")) j["terrains"] = spec["terrains"];
}

// What each feature means and its unit, for the sliders' notes: a weight multiplies the
// feature, and every feature of the bundled domains is a non-negative amount, so the low
// (negative) end of a slider means "avoid". The grid's features count a path's cells of each
// terrain; the arm's are the paper's four (docs/arm.md, "Features"), summed over waypoints.
json feature_info(const Domain& d) {
  static const std::map<std::string, std::pair<const char*, const char*>> arm = {
      {"head", {"closeness of the hand to the person's head", "RBF, per waypoint"}},
      {"torso", {"closeness of the hand to the person's torso", "RBF, per waypoint"}},
      {"vase", {"closeness of the hand to the vase", "RBF, per waypoint"}},
      {"table", {"distance of the hand from the table", "m, per waypoint"}}};
  json out = json::object();
  for (const auto& f : d.feature_names()) {
    std::string meaning = "the feature " + f, unit = "per unit";
    if (d.kind() == "grid") {
      meaning = "cells of " + f + " on the path";
      unit = "per cell";
    } else if (auto it = arm.find(f); d.kind() == "arm" && it != arm.end()) {
      meaning = it->second.first;
      unit = it->second.second;
    }
    out[f] = {{"meaning", meaning}, {"unit", unit}, {"low", "avoid"}, {"high", "don't mind"}};
  }
  return out;
}

// Features that cannot matter in an environment: a grid's terrains that no cell has. (The
// arm's scenes all hold the person, the vase and the table.)
json absent_features(const Domain& d, const Environment& e) {
  json absent = json::array();
  const json spec = d.to_json(), layout = e.to_json();
  if (d.kind() != "grid" || !spec.contains("terrains") || !layout.contains("rows")) return absent;
  std::string cells;
  for (const auto& row : layout["rows"]) cells += row.get<std::string>();
  for (const auto& t : spec["terrains"])
    if (cells.find(t.at("letter").get<std::string>()) == std::string::npos) absent.push_back(t.at("name"));
  return absent;
}

}  // namespace

int Project::environment_index(const std::string& name) const {
  for (std::size_t i = 0; i < world.environments.size(); ++i)
    if (world.environments[i]->name() == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> Project::environment_names() const {
  std::vector<std::string> names;
  for (const auto& e : world.environments) names.push_back(e->name());
  return names;
}

Vector Project::weights(const json& j, const std::string& where) const {
  if (!j.is_object()) throw InputError(where + ": expected an object of weights keyed by feature name");
  Vector w = require_named_vector(j, where, features());
  const Box& box = domain().proxy_space();
  for (int i = 0; i < w.size(); ++i)
    if (w[i] < box.lower[i] || w[i] > box.upper[i])
      throw InputError(where + "." + features()[static_cast<std::size_t>(i)] + ": expected a number in [" +
                       number_text(box.lower[i]) + ", " + number_text(box.upper[i]) + "] (the proxy space), got " +
                       number_text(w[i]));
  return w;
}

int Project::environment_field(ObjectReader& r) const {
  const json& e = r.required("environment");
  if (e.is_null()) return -1;
  std::string names;
  for (const auto& n : environment_names()) names += (names.empty() ? "" : ", ") + n;
  if (!e.is_string())
    throw InputError(r.path("environment") + ": expected a training environment's name (" + names +
                     ") or null (joint)");
  const int i = environment_index(e.get<std::string>());
  if (i < 0) {
    std::string name = e.get<std::string>();
    if (name.size() > 200) name = name.substr(0, 200) + "...";
    throw InputError(r.path("environment") + ": no environment \"" + name + "\" in project " + id +
                     " (expected one of: " + names + ", or null)");
  }
  return i;
}

std::string number_text(double x) {
  if (std::isnan(x)) return "NaN";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

SliderEvent parse_slider_event(const Project& p, const json& j, const std::string& where) {
  ObjectReader r(j, where);
  const std::string type = r.string("type");
  if (type != "slider") throw InputError(r.path("type") + ": expected \"slider\", got \"" + type.substr(0, 200) + "\"");
  SliderEvent ev;
  ev.environment = p.environment_field(r);
  const std::string feature = r.string("feature");
  const auto& names = p.features();
  const auto it = std::find(names.begin(), names.end(), feature);
  if (it == names.end())
    throw InputError(r.path("feature") + ": no feature \"" + feature.substr(0, 200) + "\" in project " + p.id);
  ev.feature = static_cast<int>(it - names.begin());
  ev.value = r.number("value");
  const Box& box = p.domain().proxy_space();
  if (!(ev.value >= box.lower[ev.feature] && ev.value <= box.upper[ev.feature]))
    throw InputError(r.path("value") + ": expected a number in [" + number_text(box.lower[ev.feature]) + ", " +
                     number_text(box.upper[ev.feature]) + "] (the proxy space of " + feature + "), got " +
                     number_text(ev.value));
  r.finish();
  return ev;
}

json Project::weights_json(const Vector& w) const { return named_vector(w, features()); }

json Project::plan_runs(const Vector& w, int e, bool with_reward, const Execution& execution) const {
  std::vector<const Environment*> which;
  bool concurrent = true;
  for (int i = 0; i < static_cast<int>(world.environments.size()); ++i)
    if (e < 0 || i == e) {
      which.push_back(world.environments[static_cast<std::size_t>(i)].get());
      concurrent = concurrent && which.back()->concurrent_planning();
    }
  std::vector<json> planned(which.size());
  auto plan_one = [&](int k) {
    const Environment& env = *which[static_cast<std::size_t>(k)];
    Plan plan = env.plan(w);
    json j = {{"environment", env.name()},
              {"trajectory", plan.trajectory ? plan.trajectory->to_json() : json(nullptr)},
              {"features", weights_json(plan.features)},
              {"status", plan_status_name(plan.status)},
              {"message", plan.message}};
    if (with_reward) {  // and the reward not under design (the arm's smoothness) the plan also maximised
      j["reward"] = reward(w, plan.features);
      j["fixed_reward"] = plan.trajectory ? json(env.fixed_reward(*plan.trajectory)) : json(nullptr);
    }
    planned[static_cast<std::size_t>(k)] = std::move(j);  // each plan in its own slot
  };
  const int n = static_cast<int>(which.size());
  const auto t0 = std::chrono::steady_clock::now();
  if (n > 0) plan_one(0);
  const bool slow = std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(2);
  if (n > 1) parallel_for(n - 1, concurrent && slow ? execution : execution.serial(), [&](int k) { plan_one(k + 1); });
  json plans = json::array();
  for (auto& x : planned) plans.push_back(std::move(x));
  return plans;
}

json plan_counts_json(const json& plans) {
  PlanCounts c;
  for (const auto& plan : plans) c.add(parse_plan_status(plan.at("status").get<std::string>(), "plan"));
  return c.to_json();
}

Vector Project::default_weights() const {
  const Box& box = domain().proxy_space();
  return (box.lower + box.upper) / 2;
}

json Project::summary_json() const {
  const Box& box = domain().proxy_space();
  json j = {{"id", id},
            {"title", title},
            {"kind", domain().kind()},
            {"features", features()},
            {"proxy_space", {{"lo", weights_json(box.lower)}, {"hi", weights_json(box.upper)}}},
            {"environments", environment_names()},
            {"feature_info", feature_info(domain())}};
  add_terrains(j, domain());
  return j;
}

json Project::detail_json() const {
  json j = summary_json();
  json envs = json::array(), previewed = json::array();
  for (const auto& e : world.environments)
    envs.push_back({{"name", e->name()}, {"layout", e->to_json()}, {"absent", absent_features(domain(), *e)}});
  for (const auto& e : previews) previewed.push_back({{"name", e->name()}, {"layout", e->to_json()}});
  j["environments"] = envs;
  j["previews"] = previewed;
  return j;
}

std::unique_ptr<Project> read_project(const std::string& path) {
  json j = read_json_file(path);
  ObjectReader r(j, path);
  if (r.string("format") != "ird.project") throw InputError(path + ": format: expected \"ird.project\"");
  auto p = std::make_unique<Project>();
  p->path = path;
  p->file = j;
  p->id = r.string("id");
  if (p->id.empty() || p->id.size() > 64 ||
      p->id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos)
    throw InputError(path + ": id: expected 1 to 64 characters of [a-z0-9_-], got \"" + p->id + "\"");
  p->title = r.string("title", p->id);
  // The world is relative to the project file.
  std::filesystem::path world = r.string("world");
  if (world.is_relative()) world = std::filesystem::path(path).parent_path() / world;
  p->world = read_world(world.lexically_normal().string());
  if (p->world.environments.empty()) throw InputError(path + ": world: has no environments");

  // Every other field comes from ProjectSettings' list.
  ProjectSettings settings;
  read_fields(r, settings);
  r.finish();
  validate_settings(settings, r);
  p->inference = settings.inference;
  p->study = settings.study;

  // Held-out previews: random environments of the domain, named so they cannot clash.
  Rng rng(settings.preview.seed);
  for (int i = 0; i < settings.preview.count; ++i)
    p->previews.push_back(p->domain().random_environment(rng, "preview-" + std::to_string(i + 1)));
  return p;
}

std::vector<std::string> bundled_projects() {
  const std::string dir = data_dir() + "/examples/studio/";
  return {dir + "grid.json", dir + "arm.json"};
}

}  // namespace ird::studio
