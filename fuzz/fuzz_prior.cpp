// Priors ({"kind": "uniform"} or gaussian), then a few draws and their densities.
#include "fuzz_support.hpp"
#include "ird/inference/prior.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const std::string path = fuzz::input_file(data, size);
  for (const World* w : {&fuzz::grid_world(), &fuzz::arm_world()}) {
    const Domain& d = *w->domain;
    try {
      const Prior p = parse_prior(read_json_file(path), path, d.proxy_space(), d.feature_names());
      Rng rng(1);
      for (int i = 0; i < 4; ++i) {
        const Vector theta = p.sample(rng);
        IRD_CHECK(d.proxy_space().contains(theta), "prior draw outside the proxy space");
        IRD_CHECK(!std::isnan(p.log_density(theta)), "prior density is NaN");
      }
      parse_prior(prior_json(p, d.feature_names()), "prior", d.proxy_space(), d.feature_names());
    } catch (const InputError&) {
    }
  }
  return 0;
}
