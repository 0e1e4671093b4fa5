// Parse, then use: a world and weights (two files: the input split at its first NUL byte),
// then a plan in each of the first environments, checked against the features recomputed
// from the trajectory and against the trajectory read back from its own JSON.
#include <algorithm>
#include <memory>

#include "fuzz_support.hpp"
#include "ird/arm/arm_domain.hpp"
#include "ird/io/formats.hpp"

namespace {

// An arm plan costs seconds under ASan (the bundled seed's three plans took 12 CPU-s, over
// -timeout=10), and a world may ask for far more work (up to 1000 restarts and 10^5
// subproblems per penalty value): slow by request, not a hang. So an arm world plans its first
// environment only, re-read with the planner's work capped; its settings are still read as
// written (fuzz_world fuzzes that reader with them).
std::unique_ptr<ird::arm::ArmDomain> capped_arm(const ird::Domain& d) {
  if (d.kind() != "arm") return nullptr;
  ird::arm::ArmSpec spec = ird::arm::ArmDomain::parse_spec(d.to_json(), "domain");
  ird::arm::PlannerOptions& p = spec.planner;
  p.waypoints = std::min(p.waypoints, 12);
  p.collision_substeps = std::min(p.collision_substeps, 3);
  p.max_penalty_iterations = std::min(p.max_penalty_iterations, 2);
  p.max_convexify_iterations = std::min(p.max_convexify_iterations, 8);
  p.restarts = 0;
  p.exploration_starts = 0;
  p.infeasible_restarts = 0;
  return std::make_unique<ird::arm::ArmDomain>(spec);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const auto [world_text, weights_text] = fuzz::split_at_nul(data, size);
  const std::string world_path =
      fuzz::input_file(reinterpret_cast<const std::uint8_t*>(world_text.data()), world_text.size(), "world.json");
  const std::string weights_path =
      fuzz::input_file(reinterpret_cast<const std::uint8_t*>(weights_text.data()), weights_text.size(), "weights.json");
  try {
    World w = read_world(world_path);
    const Domain& d = *w.domain;
    const Vector theta = parse_weights(read_json_file(weights_path), weights_path, d.feature_names(), d.proxy_space());
    const auto arm = capped_arm(d);
    const std::size_t n = std::min<std::size_t>(w.environments.size(), arm ? 1 : 3);
    for (std::size_t e = 0; e < n; ++e) {
      std::unique_ptr<Environment> own;
      if (arm) own = arm->parse_environment(w.environments[e]->to_json(), "capped");
      const Environment& env = arm ? *own : *w.environments[e];
      const Plan p = env.plan(theta);
      IRD_CHECK(p.features.size() == d.num_features() && p.features.allFinite(), "plan features");
      IRD_CHECK((env.features(*p.trajectory) - p.features).cwiseAbs().maxCoeff() <= 1e-9, "features of the plan");
      const auto back = env.parse_trajectory(p.trajectory->to_json(), "plan");
      IRD_CHECK((env.features(*back) - p.features).cwiseAbs().maxCoeff() <= 1e-9, "plan read back");
    }
  } catch (const InputError&) {
  }
  return 0;
}
