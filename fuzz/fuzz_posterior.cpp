// Posterior files (ird.posterior), then planning with them (mean and risk-averse) on the grid.
#include "fuzz_support.hpp"
#include "ird/evaluation/posterior_planning.hpp"
#include "ird/io/formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const std::string path = fuzz::input_file(data, size);
  const World& w = fuzz::grid_world();
  const Domain& d = *w.domain;
  try {
    const PosteriorFile f = parse_posterior(read_json_file(path), path, d.feature_names(), d.proxy_space());
    const Vector mean = f.posterior.mean();
    IRD_CHECK(d.proxy_space().contains(mean), "posterior mean outside the proxy space");
    const Environment& env = *w.environments[0];
    RiskAverseOptions risk;
    risk.samples = 4;
    const Plan a = plan_with_mean(env, mean), b = plan_risk_averse(env, f.posterior.draws, mean, risk);
    IRD_CHECK(a.features.allFinite() && b.features.allFinite(), "posterior plans");
  } catch (const InputError&) {
  }
  return 0;
}
