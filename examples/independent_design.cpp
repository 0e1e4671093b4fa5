// Independent reward design through the library API, in the order a user would do it:
// load a training set, state one proxy per environment, build proxy tables, sample the
// posterior, and plan in a new environment with the posterior mean.
//
//   build/examples/independent_design [path/to/train5.json]
#include <iostream>

#include "ird/core/data_dir.hpp"
#include "ird/domains/builtin.hpp"
#include "ird/evaluation/posterior_planning.hpp"
#include "ird/inference/posterior.hpp"
#include "ird/io/world_file.hpp"

int main(int argc, char** argv) try {
  ird::register_builtin_domains();  // world files name their domain by kind ("grid")
  const std::string path = argc > 1 ? argv[1] : ird::data_dir() + "/examples/grid/train5.json";
  ird::World world = ird::read_world(path);
  const ird::Domain& domain = *world.domain;

  // The designer's proxies: here, each environment's tuned weights (road, grass, sand, water, lava).
  std::vector<ird::Vector> proxies;
  for (std::size_t i = 0; i < world.environments.size(); ++i) {
    ird::Vector w(5);
    w << -0.1, -0.3 - 0.05 * static_cast<double>(i), -0.5, -0.7, -0.9;
    proxies.push_back(w);
  }

  // Monte Carlo tables for Ẑ: 5000 proxies, planned once per environment.
  ird::ProxySamples samples = ird::sample_proxies(domain.proxy_space(), 5000, /*seed=*/1);
  auto tables = ird::build_tables(world.environments, samples);

  ird::SamplerOptions options;
  options.seed = 7;
  ird::SamplerResult result =
      ird::infer_posterior(domain, world.environments, tables, proxies, ird::DesignMode::kIndependent,
                           /*beta=*/20.0, ird::Prior::uniform(domain.proxy_space()), options);
  std::cout << result.summary.BriefReport() << "\n";

  // Plan in a fresh environment with the posterior mean.
  ird::Vector mean = result.posterior.mean(), sd = result.posterior.sd();
  for (int d = 0; d < domain.num_features(); ++d)
    std::cout << domain.feature_names()[d] << ": " << mean[d] << " ± " << sd[d] << "\n";
  ird::Rng rng(3);
  auto env = domain.random_environment(rng, "new");
  ird::Plan plan = ird::plan_with_mean(*env, mean);
  std::cout << "plan in a new environment: reward " << ird::reward(mean, plan.features) << ", "
            << plan.trajectory->to_json()["path"].size() << " cells\n";
  return result.is_success() ? 0 : 1;
} catch (const ird::InputError& e) {
  std::cerr << "error: " << e.what() << "\n";
  return 2;
}
