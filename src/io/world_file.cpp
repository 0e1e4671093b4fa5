#include "ird/io/world_file.hpp"

#include <cstdio>
#include <set>

#include "ird/arm/arm_domain.hpp"
#include "ird/grid/grid_domain.hpp"

namespace ird {

std::shared_ptr<const Domain> make_domain(const json& spec, const std::string& where) {
  ObjectReader r(spec, where);
  std::string kind = r.string("kind");
  if (kind == "grid") return std::make_shared<grid::GridDomain>(grid::GridDomain::parse_spec(spec, where), where);
  if (kind == "arm") return std::make_shared<arm::ArmDomain>(arm::ArmDomain::parse_spec(spec, where), where);
  throw InputError(r.path("kind") + ": unknown domain \"" + kind + "\" (expected \"grid\" or \"arm\")");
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
