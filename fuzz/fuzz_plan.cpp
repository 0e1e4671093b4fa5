// Parse, then use: a world and weights (two files: the input split at its first NUL byte),
// then a plan in each of the first environments, checked against the features recomputed
// from the trajectory and against the trajectory read back from its own JSON.
#include "fuzz_support.hpp"
#include "ird/io/formats.hpp"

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
    for (std::size_t e = 0; e < std::min<std::size_t>(w.environments.size(), 3); ++e) {
      const Environment& env = *w.environments[e];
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
