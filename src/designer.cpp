#include "ird/designer.hpp"

#include <cmath>

#include "ird/proxy_table.hpp"

namespace ird {

std::vector<Vector> simulate_designer(const Domain& domain, const EnvironmentSet& envs,
                                      const Vector& truth, DesignMode mode,
                                      const DesignerOptions& o) {
  if (!(o.beta > 0) || !std::isfinite(o.beta)) throw InputError("designer: beta: expected a positive number");
  if (!std::isfinite(o.joint_beta)) throw InputError("designer: joint_beta: expected a finite number");
  if (o.candidates < 1) throw InputError("designer: candidates: expected >= 1");
  check_in_box(truth, domain.proxy_space(), "designer: true weights");
  // The designer's candidates, planned in every environment.
  ProxySamples pool = sample_proxies(domain.proxy_space(), o.candidates, o.seed);
  auto tables = build_tables(envs, pool, {o.threads, o.progress});
  // True reward R_im of candidate m's optimum in environment i.
  Matrix r(static_cast<Eigen::Index>(envs.size()), o.candidates);
  for (std::size_t e = 0; e < envs.size(); ++e)
    for (int m = 0; m < o.candidates; ++m)
      r(static_cast<Eigen::Index>(e), m) = reward(truth, tables[e].features.row(tables[e].assignment[m]).transpose());
  // Draw one candidate with probability ∝ exp(β_d · score), stably.
  Rng rng(derive_seed(o.seed, 1));
  const double beta = mode == DesignMode::kJoint && o.joint_beta > 0 ? o.joint_beta : o.beta;
  auto choose = [&](const Vector& score) {
    Vector w = (beta * (score.array() - score.maxCoeff())).exp();
    std::discrete_distribution<int> pick(w.data(), w.data() + w.size());
    return Vector(pool.weights.row(pick(rng)).transpose());
  };
  std::vector<Vector> proxies;
  if (mode == DesignMode::kJoint) {
    proxies.push_back(choose(r.colwise().sum().transpose()));
  } else {
    for (Eigen::Index e = 0; e < r.rows(); ++e) proxies.push_back(choose(r.row(e).transpose()));
  }
  return proxies;
}

}  // namespace ird
