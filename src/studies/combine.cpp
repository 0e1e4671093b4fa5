#include "ird/studies/combine.hpp"

#include "ird/inference/posterior.hpp"

namespace ird {

Plan Combined::plan_mean(const Environment& env) const { return plan_with_mean(env, mean); }

Plan Combined::plan_risk_averse(const Environment& env) const {
  return ird::plan_risk_averse(env, posterior.posterior.draws, mean, risk);
}

std::vector<Policy> Combined::policies() const {
  std::vector<Policy> out;
  if (mode == DesignMode::kJoint) {
    const Vector proxy = proxies.at(0);
    out.push_back({"nominal", [proxy](const Environment& e) { return e.plan(proxy); }, proxy});
    out.push_back({"augmented", [this](const Environment& e) { return plan_mean(e); }, mean});
  } else {
    out.push_back({"nominal", [this](const Environment& e) { return plan_mean(e); }, mean});
  }
  out.push_back({"risk_averse", [this](const Environment& e) { return plan_risk_averse(e); }});
  return out;
}

Combined combine_proxies(const CombineSetup& setup, const std::vector<Vector>& proxies, DesignMode mode) {
  IRD_CHECK(setup.domain && setup.training && setup.tables, "combine setup complete");
  const Domain& domain = *setup.domain;
  // The sampler's own check names the count; the box is checked here so the message says "proxy".
  for (const Vector& p : proxies) check_in_box(p, domain.proxy_space(), "combine: proxy");
  const Prior prior =
      setup.prior.support.dim() == domain.num_features() ? setup.prior : Prior::uniform(domain.proxy_space());
  Combined c;
  c.mode = mode;
  c.proxies = proxies;
  c.risk = setup.risk;
  c.posterior = infer_posterior(domain, *setup.training, *setup.tables, proxies, mode, setup.beta, prior, setup.sampler,
                                setup.joint_normaliser, setup.execution);
  c.mean = c.posterior.posterior.mean();
  return c;
}

}  // namespace ird
