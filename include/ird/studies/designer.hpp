// A simulated reward designer, Boltzmann-rational as the observation model says:
// independent: θ̃ᵢ ~ exp(β_d R(ξ*_θ̃ᵢ(Mᵢ); θ*)) in each environment; joint: one θ̃ for all,
// ~ Π_i exp(β_d R(ξ*_θ̃(Mᵢ); θ*)), with R(ξ; θ*) = θ*·φ(ξ) + the environment's fixed reward
// (ProxyTable::fixed_reward), the objective the planner maximises. The choice is made among a pool of candidate proxies
// drawn from the proxy space (its own seed, independent of the inference tables).
#pragma once

#include <cstdint>
#include <vector>

#include "ird/core/domain.hpp"
#include "ird/core/settings.hpp"
#include "ird/tables/proxy_table.hpp"

namespace ird {

struct DesignerOptions {
  static constexpr const char* kSettingsName = "DesignerOptions";
  double beta = 20.0;  ///< the designer's rationality β_d
  /// β_d for joint design; ≤ 0 means "same as beta". Humans find joint design harder (the
  /// paper's finding); a lower joint β models that, since a Boltzmann designer with equal β
  /// reproduces the desired behaviour in both conditions and the posteriors then coincide.
  double joint_beta = 0.0;
  int candidates = 2000;   ///< proxies the designer considers
  std::uint64_t seed = 2;  ///< seeds the candidate pool (not listed: the CLI's --seed, or derived)

  /// The field list (ird/core/settings.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("beta", beta)
                 .above(0)
                 .doc("the designer's rationality β_d")
                 .why("equal to the inference β, so the observation model matches the simulated designer"));
    a->Visit(field("joint_beta", joint_beta)
                 .at_least(0)
                 .doc("β_d for joint design; 0: the same as beta")
                 .why("no modelled difficulty unless asked; demo-harder-joint.json sets 4 = β/N (algorithms.md, "
                      "Simulated designer)"));
    a->Visit(field("candidates", candidates)
                 .range(1, 10000000)
                 .doc("candidate proxies the designer chooses among")
                 .why("a pool dense enough that most environments' desired path is among its optima"));
  }
};

enum class DesignMode { kIndependent, kJoint };

/// The designer's candidate pool, planned once in every environment; each design() call is
/// then arithmetic only, so many simulated designers are cheap.
class SimulatedDesigner {
 public:
  /// Throws InputError on invalid options or true weights outside the proxy space.
  SimulatedDesigner(const Domain& domain, const EnvironmentSet& envs, const Vector& truth,
                    const DesignerOptions& options, const Execution& execution = {});
  /// Proxies chosen by one designer: one per environment (independent) or one (joint).
  std::vector<Vector> design(DesignMode mode, Rng& rng) const;
  /// The candidate pool (candidates × k) and each candidate's true reward per environment
  /// (environments × candidates), the scores design() chooses by.
  const ProxySamples& pool() const { return pool_; }
  const Matrix& true_reward() const { return true_reward_; }

 private:
  DesignerOptions options_;
  ProxySamples pool_;
  Matrix true_reward_;  ///< environments × candidates: R(ξ*_candidate; θ*) = θ*·φ + fixed reward
};

/// One designer choosing with a generator seeded derive_seed(options.seed, "choices")
/// (convenience for the CLI).
std::vector<Vector> simulate_designer(const Domain& domain, const EnvironmentSet& envs, const Vector& truth,
                                      DesignMode mode, const DesignerOptions& options, const Execution& execution = {});

}  // namespace ird
