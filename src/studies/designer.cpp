#include "ird/studies/designer.hpp"

#include <cmath>

namespace ird {

SimulatedDesigner::SimulatedDesigner(const Domain& domain, const EnvironmentSet& envs, const Vector& truth,
                                     const DesignerOptions& o, const Execution& execution)
    : options_(o) {
  if (!(o.beta > 0) || !std::isfinite(o.beta)) throw InputError("designer: beta: expected a positive number");
  if (!(o.joint_beta >= 0) || !std::isfinite(o.joint_beta))
    throw InputError("designer: joint_beta: expected a finite number >= 0 (0: same as beta)");
  if (o.candidates < 1) throw InputError("designer: candidates: expected >= 1");
  check_in_box(truth, domain.proxy_space(), "designer: true weights");
  // Plan the candidates in every environment once; keep each one's true reward θ*·φ + f, the
  // objective the planner maximises (f the environment's fixed reward, e.g. the arm's smoothness).
  pool_ = sample_proxies(domain.proxy_space(), o.candidates, o.seed);
  auto tables = build_tables(envs, pool_, execution);
  true_reward_.resize(static_cast<Eigen::Index>(envs.size()), o.candidates);
  for (std::size_t e = 0; e < envs.size(); ++e)
    for (int m = 0; m < o.candidates; ++m) {
      const int row = tables[e].assignment[m];
      true_reward_(static_cast<Eigen::Index>(e), m) =
          reward(truth, tables[e].features.row(row).transpose()) + tables[e].fixed_reward[row];
    }
}

std::vector<Vector> SimulatedDesigner::design(DesignMode mode, Rng& rng) const {
  const bool joint = mode == DesignMode::kJoint;
  const double beta = joint && options_.joint_beta > 0 ? options_.joint_beta : options_.beta;
  // One candidate with probability ∝ exp(β_d · score), shifted by the maximum for stability.
  auto choose = [&](const Vector& score) {
    Vector w = (beta * (score.array() - score.maxCoeff())).exp();
    std::discrete_distribution<int> pick(w.data(), w.data() + w.size());
    return Vector(pool_.weights.row(pick(rng)).transpose());
  };
  std::vector<Vector> proxies;
  if (joint) {
    proxies.push_back(choose(true_reward_.colwise().sum().transpose()));
  } else {
    for (Eigen::Index e = 0; e < true_reward_.rows(); ++e) proxies.push_back(choose(true_reward_.row(e).transpose()));
  }
  return proxies;
}

std::vector<Vector> simulate_designer(const Domain& domain, const EnvironmentSet& envs, const Vector& truth,
                                      DesignMode mode, const DesignerOptions& options, const Execution& execution) {
  Rng rng(derive_seed(options.seed, "choices"));
  return SimulatedDesigner(domain, envs, truth, options, execution).design(mode, rng);
}

}  // namespace ird
