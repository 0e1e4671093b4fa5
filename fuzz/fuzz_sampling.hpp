// "Then use" for proxy tables a harness has parsed: a short Metropolis run on them, whose
// draws must stay inside the proxy space (shared by the JSON and .npz table harnesses).
#pragma once

#include <vector>

#include "ird/core/common.hpp"
#include "ird/core/parallel.hpp"
#include "ird/inference/posterior.hpp"
#include "ird/inference/prior.hpp"
#include "ird/io/world_file.hpp"
#include "ird/tables/proxy_table.hpp"

namespace ird::fuzz {

inline void sample_briefly(const World& w, const std::vector<ProxyTable>& tables) {
  const Domain& d = *w.domain;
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
}

}  // namespace ird::fuzz
