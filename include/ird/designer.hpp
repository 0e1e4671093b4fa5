// A simulated reward designer, Boltzmann-rational as the observation model says:
// independent: θ̃ᵢ ~ exp(β_d R(ξ*_θ̃ᵢ(Mᵢ); θ*)) in each environment; joint: one θ̃ for all,
// ~ Π_i exp(β_d R(ξ*_θ̃(Mᵢ); θ*)). The choice is made among a pool of candidate proxies drawn
// from the proxy space (its own seed, independent of the inference tables).
#pragma once

#include <cstdint>
#include <vector>

#include "ird/domain.hpp"

namespace ird {

struct DesignerOptions {
  double beta = 20.0;        ///< the designer's rationality β_d
  /// β_d for joint design; ≤ 0 means "same as beta". Humans find joint design harder (the
  /// paper's finding); a lower joint β models that, since a Boltzmann designer with equal β
  /// reproduces the desired behaviour in both conditions and the posteriors then coincide.
  double joint_beta = 0.0;
  int candidates = 2000;     ///< proxies the designer considers
  std::uint64_t seed = 2;
  int threads = 0;
  bool progress = true;
};

enum class DesignMode { kIndependent, kJoint };

/// Proxies chosen by the designer: one per environment (independent) or a single one (joint).
std::vector<Vector> simulate_designer(const Domain& domain, const EnvironmentSet& envs,
                                      const Vector& truth, DesignMode mode,
                                      const DesignerOptions& options);

}  // namespace ird
