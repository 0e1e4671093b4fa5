// Parse, then use: binary proxy tables (.npz, ird.proxy_tables_npz) of the bundled grid
// training set, then a short Metropolis run on them; tables it accepts also survive the JSON
// format and their own archive unchanged.
#include "fuzz_support.hpp"
#include "ird/core/parallel.hpp"
#include "ird/inference/posterior.hpp"
#include "ird/inference/prior.hpp"
#include "ird/tables/proxy_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ird;
  const std::string path = fuzz::input_file(data, size, "input.npz");
  const World& w = fuzz::grid_world();
  const Domain& d = *w.domain;
  try {
    auto [proxies, tables] = read_tables_file(path, d, w.environments);
    IRD_CHECK(tables.size() == w.environments.size(), "one table per environment");
    // What was accepted is written the same way again, in either format.
    auto [p2, t2] = parse_tables_npz(tables_npz(proxies, tables), path, d, w.environments);
    IRD_CHECK(tables_json(p2, t2) == tables_json(proxies, tables), "tables changed through their own archive");
    const Box& box = d.proxy_space();
    std::vector<Vector> designed(w.environments.size(), (box.lower + box.upper) / 2);
    SamplerOptions so;
    so.chains = 1;
    so.warmup = 20;
    so.samples = 20;
    so.thin = 1;
    Execution one;
    one.threads = 1;
    one.progress = false;
    const SamplerResult r = infer_posterior(d, w.environments, tables, designed, DesignMode::kIndependent, 20.0,
                                            Prior::uniform(box), so, JointNormaliser::kProduct, one);
    for (Eigen::Index i = 0; i < r.posterior.draws.rows(); ++i)
      IRD_CHECK(box.contains(r.posterior.draws.row(i).transpose()), "a draw outside the proxy space");
  } catch (const InputError&) {
  }
  return 0;
}
