// The observation model of independent reward design (the paper's eq. "obs" and its Monte
// Carlo normaliser), with R(ξ; θ) = θ·φ(ξ) + f(ξ), f the environment's fixed reward (the reward
// the planner optimises besides θ·φ: the arm's smoothness cost, 0 for the grid):
//   log P(θ̃ᵢ | θ, Mᵢ) = β R(ξ*_θ̃ᵢ; θ) − log Ẑᵢ(θ),   Ẑᵢ(θ) = (1/M) Σ_m exp(β R(ξ*_θ_m; θ)).
// Each observation pairs the features of the proxy's optimum in its environment with that
// environment's proxy table. Independent design has one observation per environment with its
// own proxy; augmented joint design observes the one proxy in every environment.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "ird/core/common.hpp"
#include "ird/tables/proxy_table.hpp"

namespace ird {

/// How augmented joint design normalises its one proxy observed in every environment:
///   kProduct  Πᵢ Ẑᵢ(θ): the product of the per-environment observation models, each
///             normalised on its own (the paper's formula read literally);
///   kJoint    Ẑ_joint(θ) = (1/M) Σ_m exp(β θ·Σᵢ φᵢ(ξ*_θ_m)): the model normalised as one
///             distribution over the proxy, ∝ exp(β Σᵢ Rᵢ), as the Boltzmann joint designer
///             chooses (the tables share their M proxies, so this costs no planning); f summed
///             over the environments likewise.
enum class JointNormaliser { kProduct, kJoint };
/// "product" or "joint".
const char* joint_normaliser_name(JointNormaliser n);
/// Reads "product" or "joint"; throws InputError naming `where` otherwise.
JointNormaliser parse_joint_normaliser(const std::string& s, const std::string& where);

/// One observed proxy: φ of its optimal trajectory in environment `table`.
struct Observation {
  int table = 0;          ///< index of the environment's proxy table
  Vector proxy_features;  ///< φ(ξ*_θ̃) in that environment, size k
  /// f(ξ*_θ̃), the trajectory's fixed reward (Environment::fixed_reward): a constant in θ, so
  /// it shifts the log-likelihood but not the posterior.
  double proxy_fixed_reward = 0;
};

/// Sum of log-likelihoods of observations, evaluated allocation-free with a Workspace.
class LogLikelihood {
 public:
  /// Scratch space for one thread; create one per chain.
  struct Workspace {
    Vector scores;
  };

  /// Merges rows of identical features within each table (the likelihood depends only on φ).
  /// Rows whose plan is infeasible are left out, and Ẑ averages over the other proxies
  /// (docs/algorithms.md, "Infeasible plans"). Throws InputError on an observation whose table index or dimension is
  /// wrong, β ≤ 0, or a β so large that β·φ overflows, or a table whose every plan is infeasible. With kJoint the
  /// observations must be one per table (one proxy observed in every environment) and the tables must share their M
  /// proxies: the normaliser is then one "table" of the summed features Σᵢ φᵢ(ξ*_θ_m), used once.
  LogLikelihood(const std::vector<ProxyTable>& tables, const std::vector<Observation>& observations, double beta,
                JointNormaliser normaliser = JointNormaliser::kProduct);

  /// Σ_obs β (θ·φ_obs + f_obs) − Σ_tables uses·log Ẑ_table(θ) (kJoint: − log Ẑ_joint(θ)), θ of
  /// size k; Ẑ weighs each table row by exp(β f) of its trajectory (ProxyTable::fixed_reward).
  /// Evaluated by the vectorised kernel for this CPU (AVX2 or scalar, chosen at run time; the
  /// same bits either way: docs/algorithms.md, "The likelihood kernel").
  double operator()(const Vector& theta, Workspace& ws) const;
  /// The same value by the portable scalar kernel (for tests and benchmarks).
  double evaluate_scalar(const Vector& theta, Workspace& ws) const;
  /// The same value by a plain loop over std::exp and Eigen (the reference the kernels are
  /// tested against: equal to a few ulps, not bit for bit).
  double evaluate_reference(const Vector& theta, Workspace& ws) const;
  /// Points evaluate_group takes at once.
  static constexpr int kGroup = 4;
  /// values[c] = operator()(*thetas[c], ws) for c < count (1 ≤ count ≤ kGroup, every θ finite), bit for bit,
  /// in one pass over the atoms (docs/algorithms.md, "Chains advanced together").
  void evaluate_group(const Vector* const* thetas, int count, double* values, Workspace& ws) const;
  /// The same values by the portable scalar kernel, one point after the other.
  void evaluate_group_scalar(const Vector* const* thetas, int count, double* values, Workspace& ws) const;
  Workspace workspace() const {
    return {Vector(static_cast<Eigen::Index>(std::max<long>(kGroup * (stride_ + atoms_.cols()), atoms_.rows())))};
  }
  /// "avx2" or "scalar": the kernel operator() uses on this CPU.
  static const char* kernel_name();

  int dim() const { return static_cast<int>(atoms_.cols()); }
  double beta() const { return beta_; }
  /// Distinct feature vectors over all tables (the cost of one evaluation).
  int num_atoms() const { return static_cast<int>(atoms_.rows()); }
  /// Proxies of table t left out of Ẑ_t because their plan is infeasible.
  int excluded(int t) const { return excluded_[static_cast<std::size_t>(t)]; }

 private:
  double beta_;
  FeatureMatrix atoms_;        ///< β·φ of each distinct feature vector, all tables stacked
  Vector log_weights_;         ///< log(count / M) per atom
  std::vector<int> offsets_;   ///< table t's atoms are rows [offsets_[t], offsets_[t+1])
  std::vector<double> uses_;   ///< how many observations use table t
  std::vector<int> excluded_;  ///< per table: proxies with an infeasible plan
  Vector linear_;              ///< β Σ_obs φ_obs
  double constant_ = 0;        ///< β Σ_obs f_obs
  // The kernel's layout (structure of arrays): row j of atoms_soa_ is feature j of every atom,
  // each table's block padded to a multiple of 4 with zero features and log-weight −∞.
  std::vector<double> atoms_soa_, log_w_soa_;
  std::vector<int> begin_soa_, end_soa_;  ///< end_soa_[t]: one past table t's last real atom
  int stride_ = 0;
  void group(bool scalar, const Vector* const* thetas, int count, double* values, Workspace& ws) const;
};

}  // namespace ird
