#include "ird/inference/posterior.hpp"

namespace ird {

std::vector<Observation> observe_proxies(const Domain& domain, const EnvironmentSet& envs,
                                         const std::vector<Vector>& proxies, DesignMode mode) {
  const std::size_t expected = mode == DesignMode::kJoint ? 1 : envs.size();
  if (proxies.size() != expected)
    throw InputError(std::string("proxies: ") + (mode == DesignMode::kJoint ? "joint" : "independent") +
                     " design expects " + std::to_string(expected) + " proxies, got " + std::to_string(proxies.size()));
  std::vector<Observation> obs;
  for (std::size_t e = 0; e < envs.size(); ++e) {
    const Vector& proxy = proxies[mode == DesignMode::kJoint ? 0 : e];
    check_in_box(proxy, domain.proxy_space(), "proxy for environment \"" + envs[e]->name() + "\"");
    Plan plan = envs[e]->plan(proxy);
    // The normaliser leaves infeasible plans out, so an observation must not be one.
    if (!plan.feasible())
      throw InputError("proxy for environment \"" + envs[e]->name() + "\": its plan is infeasible (" + plan.message +
                       "); the observation model needs a feasible plan, choose other weights");
    obs.push_back({static_cast<int>(e), std::move(plan.features), envs[e]->fixed_reward(*plan.trajectory)});
  }
  return obs;
}

SamplerResult infer_posterior(const Domain& domain, const EnvironmentSet& envs, const std::vector<ProxyTable>& tables,
                              const std::vector<Vector>& proxies, DesignMode mode, double beta, const Prior& prior,
                              const SamplerOptions& options, JointNormaliser normaliser, const Execution& execution) {
  if (tables.size() != envs.size()) throw InputError("inference: expected one proxy table per environment");
  LogLikelihood loglik(tables, observe_proxies(domain, envs, proxies, mode), beta,
                       mode == DesignMode::kJoint ? normaliser : JointNormaliser::kProduct);
  return sample_posterior(loglik, prior, options, execution);
}

}  // namespace ird
