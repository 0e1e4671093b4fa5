#include "ird/io/world_file.hpp"

#include <cstdio>
#include <map>
#include <mutex>
#include <set>

namespace ird {

namespace {

struct DomainKinds {
  std::mutex mutex;
  std::map<std::string, DomainFactory> factories;
};

DomainKinds& domain_registry() {
  static DomainKinds kinds;
  return kinds;
}

}  // namespace

void register_domain_kind(const std::string& kind, DomainFactory factory) {
  DomainKinds& k = domain_registry();
  std::lock_guard<std::mutex> lock(k.mutex);
  k.factories[kind] = factory;
}

std::vector<std::string> domain_kinds() {
  DomainKinds& k = domain_registry();
  std::lock_guard<std::mutex> lock(k.mutex);
  std::vector<std::string> kinds;
  for (const auto& [kind, factory] : k.factories) kinds.push_back(kind);
  return kinds;
}

std::shared_ptr<const Domain> make_domain(const json& spec, const std::string& where) {
  ObjectReader r(spec, where);
  const std::string kind = r.string("kind");
  DomainFactory factory = nullptr;
  std::string expected;
  {
    DomainKinds& k = domain_registry();
    std::lock_guard<std::mutex> lock(k.mutex);
    if (auto it = k.factories.find(kind); it != k.factories.end()) factory = it->second;
    for (const auto& entry : k.factories) expected += (expected.empty() ? "\"" : ", \"") + entry.first + "\"";
  }
  if (factory) return factory(spec, where);
  if (expected.empty())  // a program that forgot the registration, not bad input
    throw std::logic_error(
        "no domain kinds are registered: call ird::register_builtin_domains() "
        "(ird/domains/builtin.hpp) at start");
  throw InputError(r.path("kind") + ": unknown domain \"" + kind + "\" (expected one of " + expected + ")");
}

World parse_world(const json& j, const std::string& where) {
  ObjectReader r(j, where);
  std::string format = r.string("format", "ird.environments");
  if (format != "ird.environments")
    throw InputError(r.path("format") + ": expected \"ird.environments\", got \"" + format + "\"");
  World w;
  w.domain = make_domain(r.required("domain"), r.path("domain"));
  const json& envs = require_array(r.required("environments"), r.path("environments"));
  if (envs.empty()) throw InputError(r.path("environments") + ": expected at least one environment");
  std::set<std::string> names;
  for (std::size_t i = 0; i < envs.size(); ++i) {
    std::string at = r.path("environments") + "[" + std::to_string(i) + "]";
    w.environments.push_back(w.domain->parse_environment(envs[i], at));
    if (!names.insert(w.environments.back()->name()).second)
      throw InputError(at + ".name: \"" + w.environments.back()->name() + "\" is used twice");
  }
  r.finish();
  return w;
}

World read_world(const std::string& path) { return parse_world(read_json_file(path), path); }

json world_json(const Domain& domain, const EnvironmentSet& environments) {
  json envs = json::array();
  for (const auto& e : environments) envs.push_back(e->to_json());
  return {{"format", "ird.environments"}, {"domain", domain.to_json()}, {"environments", envs}};
}

std::string fingerprint(const Environment& env) {
  // FNV-1a over the dump of to_json(), whose fields come in a fixed order.
  std::string text = env.to_json().dump();
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace ird
