#include "ird/inference/likelihood.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "lse_kernel.hpp"

namespace ird {

namespace {
// β·φ must be finite, or every evaluation is inf − inf = NaN; the message names beta, the
// setting to change.
void require_finite_scaled(bool finite, double beta, const std::string& what) {
  if (finite) return;
  std::ostringstream m;
  m << "likelihood: beta: " << beta << " times the features of " << what << " is not finite; expected a smaller beta";
  throw InputError(m.str());
}

bool infeasible_row(const ProxyTable& t, int row) {
  return !t.status.empty() && t.status[static_cast<std::size_t>(row)] == PlanStatus::kInfeasible;
}

// The fixed reward of a table's row (0 for tables made without one, e.g. by hand in tests).
double fixed_of(const ProxyTable& t, int row) {
  return t.fixed_reward.empty() ? 0.0 : t.fixed_reward[static_cast<std::size_t>(row)];
}

// Rows of identical features merge into one atom whose weight is Σ count·exp(β·fixed): the
// fixed reward does not depend on θ, so exp(β(θ·φ + f₁)) c₁ + exp(β(θ·φ + f₂)) c₂ =
// exp(βθ·φ)(c₁e^{βf₁} + c₂e^{βf₂}). Summed relative to the largest β·fixed so far (no
// overflow), so with the grid's fixed reward 0 the weight is exactly what it was without it.
struct AtomWeight {
  double top = 0;  // the largest β·fixed added
  double sum = 0;  // Σ count·exp(β·fixed − top)
  void add(double count, double beta_fixed) {
    if (sum == 0) {
      top = beta_fixed, sum = count;
    } else if (beta_fixed > top) {
      sum = sum * std::exp(top - beta_fixed) + count, top = beta_fixed;
    } else {
      sum += count * std::exp(beta_fixed - top);
    }
  }
  /// log(Σ count·exp(β·fixed) / n), rounded as log(count / n) was before fixed rewards.
  double log_weight(double n) const { return top + std::log(sum / n); }
};
using MergedRows = std::map<std::vector<double>, AtomWeight>;

// Ẑ_joint's sample: per proxy m, Σ_t φ_t(ξ*_θ_m) and Σ_t fixed_t, merged into distinct rows. A
// proxy whose plan is infeasible in any environment is left out; *used counts the others.
MergedRows summed_features(const std::vector<ProxyTable>& tables, Eigen::Index k, double beta, long* used) {
  const int m_count = tables[0].num_proxies();
  for (std::size_t t = 0; t < tables.size(); ++t)
    if (tables[t].num_proxies() != m_count)
      throw InputError("likelihood: joint_normaliser \"joint\": expected tables over the same proxies, table " +
                       std::to_string(t) + " has " + std::to_string(tables[t].num_proxies()) + " proxies, table 0 " +
                       std::to_string(m_count));
  MergedRows merged;
  std::vector<double> sum(static_cast<std::size_t>(k));
  *used = 0;
  for (int m = 0; m < m_count; ++m) {
    bool feasible = true;
    for (const auto& t : tables) feasible = feasible && !infeasible_row(t, t.assignment[m]);
    if (!feasible) continue;
    std::fill(sum.begin(), sum.end(), 0.0);
    double fixed = 0;
    for (const auto& t : tables) {
      for (Eigen::Index d = 0; d < k; ++d) sum[static_cast<std::size_t>(d)] += t.features(t.assignment[m], d);
      fixed += fixed_of(t, t.assignment[m]);
    }
    merged[sum].add(1.0, beta * fixed);
    ++*used;
  }
  return merged;
}
}  // namespace

const char* joint_normaliser_name(JointNormaliser n) { return n == JointNormaliser::kJoint ? "joint" : "product"; }

JointNormaliser parse_joint_normaliser(const std::string& s, const std::string& where) {
  if (s == "product") return JointNormaliser::kProduct;
  if (s == "joint") return JointNormaliser::kJoint;
  throw InputError(where + ": expected \"product\" or \"joint\", got \"" + s + "\"");
}

LogLikelihood::LogLikelihood(const std::vector<ProxyTable>& tables, const std::vector<Observation>& observations,
                             double beta, JointNormaliser normaliser)
    : beta_(beta) {
  if (!(beta > 0) || !std::isfinite(beta)) throw InputError("likelihood: beta: expected a positive finite number");
  if (tables.empty()) throw InputError("likelihood: expected at least one proxy table");
  const Eigen::Index k = tables[0].features.cols();
  // Merge identical feature rows per table (kJoint: of the summed features, one block);
  // std::map keeps a deterministic order.
  std::vector<std::vector<double>> rows;
  std::vector<double> logw;
  offsets_.push_back(0);
  // Infeasible plans are left out: Ẑ averages over the proxies whose plan is feasible
  // (docs/algorithms.md, "Infeasible plans"); excluded() reports how many per table.
  auto add_block = [&](const MergedRows& merged, long feasible, const std::string& what) {
    if (feasible == 0) throw InputError("likelihood: " + what + ", so the normaliser has no sample");
    for (const auto& [f, weight] : merged) {
      rows.push_back(f);
      logw.push_back(weight.log_weight(static_cast<double>(feasible)));
    }
    offsets_.push_back(static_cast<int>(rows.size()));
  };
  for (const auto& t : tables) {
    IRD_CHECK(t.status.empty() || static_cast<int>(t.status.size()) == t.num_distinct(), "one status per trajectory");
    IRD_CHECK(t.fixed_reward.empty() || static_cast<int>(t.fixed_reward.size()) == t.num_distinct(),
              "one fixed reward per trajectory");
    for (int i = 0; i < t.num_distinct(); ++i)
      require_finite_scaled(std::isfinite(beta * fixed_of(t, i)), beta,
                            "a proxy table's trajectory (its fixed reward)");
    long infeasible = 0;
    for (int i = 0; i < t.num_distinct(); ++i)
      if (infeasible_row(t, i)) infeasible += t.counts[i];
    excluded_.push_back(static_cast<int>(infeasible));
  }
  const bool joint = normaliser == JointNormaliser::kJoint;
  if (joint) {
    long used = 0;
    const auto merged = summed_features(tables, k, beta, &used);
    add_block(merged, used,
              "joint_normaliser \"joint\": all " + std::to_string(tables[0].num_proxies()) +
                  " proxies plan infeasibly in some environment");
  } else {
    for (const auto& t : tables) {
      MergedRows merged;
      long feasible = 0;
      for (int i = 0; i < t.num_distinct(); ++i) {
        if (infeasible_row(t, i)) continue;
        std::vector<double> f(t.features.row(i).data(), t.features.row(i).data() + k);
        merged[f].add(static_cast<double>(t.counts[i]), beta * fixed_of(t, i));
        feasible += t.counts[i];
      }
      add_block(merged, feasible,
                "proxy table of environment \"" + t.environment + "\": all " + std::to_string(t.num_proxies()) +
                    " proxies plan infeasibly");
    }
  }
  atoms_.resize(static_cast<Eigen::Index>(rows.size()), k);
  log_weights_.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (Eigen::Index d = 0; d < k; ++d) atoms_(static_cast<Eigen::Index>(i), d) = beta * rows[i][d];
    log_weights_[static_cast<Eigen::Index>(i)] = logw[i];
  }
  require_finite_scaled(atoms_.allFinite(), beta, "a proxy table's trajectory");
  uses_.assign(offsets_.size() - 1, 0.0);
  std::vector<int> observed(tables.size(), 0);
  linear_ = Vector::Zero(k);
  for (std::size_t o = 0; o < observations.size(); ++o) {
    const auto& obs = observations[o];
    if (obs.table < 0 || obs.table >= static_cast<int>(tables.size()))
      throw InputError("likelihood: observation " + std::to_string(o) + ": no such table");
    if (obs.proxy_features.size() != k)
      throw InputError("likelihood: observation " + std::to_string(o) + ": expected " + std::to_string(k) +
                       " features");
    check_finite(obs.proxy_features, "likelihood: observation " + std::to_string(o));
    ++observed[obs.table];
    if (!joint) uses_[obs.table] += 1.0;
    require_finite_scaled((beta * obs.proxy_features).allFinite(), beta, "observation " + std::to_string(o));
    linear_ += beta * obs.proxy_features;
    if (!std::isfinite(obs.proxy_fixed_reward))
      throw InputError("likelihood: observation " + std::to_string(o) + ": fixed reward: expected a finite number");
    constant_ += beta * obs.proxy_fixed_reward;
  }
  require_finite_scaled(linear_.allFinite(), beta, "the observations together");
  // Ẑ_joint normalises one proxy seen in every environment: exactly one observation per table.
  if (joint) {
    for (std::size_t t = 0; t < tables.size(); ++t)
      if (observed[t] != 1)
        throw InputError(
            "likelihood: joint_normaliser \"joint\": expected one observation per table (one proxy "
            "observed in every environment), table " +
            std::to_string(t) + " has " + std::to_string(observed[t]));
    uses_[0] = 1.0;
  }
  // The kernel's padded structure of arrays.
  const int n_tables = static_cast<int>(offsets_.size()) - 1;
  begin_soa_.push_back(0);
  for (int t = 0; t < n_tables; ++t) {
    end_soa_.push_back(begin_soa_.back() + (offsets_[t + 1] - offsets_[t]));
    begin_soa_.push_back(begin_soa_.back() + (offsets_[t + 1] - offsets_[t] + 3) / 4 * 4);
  }
  stride_ = begin_soa_.back();
  atoms_soa_.assign(static_cast<std::size_t>(k * stride_), 0.0);
  log_w_soa_.assign(static_cast<std::size_t>(stride_), -std::numeric_limits<double>::infinity());
  for (int t = 0; t < n_tables; ++t)
    for (int i = offsets_[t]; i < offsets_[t + 1]; ++i) {
      const int col = begin_soa_[t] + (i - offsets_[t]);
      for (Eigen::Index d = 0; d < k; ++d) atoms_soa_[static_cast<std::size_t>(d * stride_ + col)] = atoms_(i, d);
      log_w_soa_[static_cast<std::size_t>(col)] = log_weights_[i];
    }
}

namespace {
detail::LseProblem problem(const std::vector<double>& atoms, const std::vector<double>& log_w,
                           const std::vector<int>& begin, const std::vector<double>& uses, const std::vector<int>& end,
                           int k, int stride) {
  return {atoms.data(), log_w.data(), begin.data(), uses.data(), end.data(), static_cast<int>(uses.size()), k, stride};
}
}  // namespace

void LogLikelihood::group(bool scalar, const Vector* const* thetas, int count, double* values, Workspace& ws) const {
  static const detail::LseGroupKernel kernel = detail::lse_group_kernel();
  IRD_CHECK(count >= 1 && count <= kGroup, "evaluate_group: 1 to kGroup points");
  static_assert(kGroup == detail::kGroup);
  const double* th[kGroup];
  for (int c = 0; c < count; ++c) th[c] = thetas[c]->data();
  double lse[kGroup];
  (scalar ? &detail::lse_group_scalar : kernel)(
      problem(atoms_soa_, log_w_soa_, begin_soa_, uses_, end_soa_, dim(), stride_), th, count, ws.scores.data(), lse);
  // As operator() does, point by point.
  for (int c = 0; c < count; ++c) values[c] = constant_ + linear_.dot(*thetas[c]) - lse[c];
}

void LogLikelihood::evaluate_group(const Vector* const* thetas, int count, double* values, Workspace& ws) const {
  group(false, thetas, count, values, ws);
}

void LogLikelihood::evaluate_group_scalar(const Vector* const* thetas, int count, double* values, Workspace& ws) const {
  group(true, thetas, count, values, ws);
}

double LogLikelihood::operator()(const Vector& theta, Workspace& ws) const {
  static const detail::LseKernel kernel = detail::lse_kernel();
  return constant_ + linear_.dot(theta) -
         kernel(problem(atoms_soa_, log_w_soa_, begin_soa_, uses_, end_soa_, dim(), stride_), theta.data(),
                ws.scores.data());
}

double LogLikelihood::evaluate_scalar(const Vector& theta, Workspace& ws) const {
  return constant_ + linear_.dot(theta) -
         detail::lse_scalar(problem(atoms_soa_, log_w_soa_, begin_soa_, uses_, end_soa_, dim(), stride_), theta.data(),
                            ws.scores.data());
}

const char* LogLikelihood::kernel_name() { return detail::lse_kernel_name(); }

double LogLikelihood::evaluate_reference(const Vector& theta, Workspace& ws) const {
  // All tables' scores in one matrix-vector product, then a log-sum-exp per table.
  Eigen::Ref<Vector> scores = ws.scores.head(atoms_.rows());
  scores.noalias() = atoms_ * theta;
  scores += log_weights_;
  double value = constant_ + linear_.dot(theta);
  for (std::size_t t = 0; t + 1 < offsets_.size(); ++t) {
    if (uses_[t] == 0.0) continue;
    value -= uses_[t] * log_sum_exp(ws.scores.data() + offsets_[t], offsets_[t + 1] - offsets_[t]);
  }
  return value;
}

}  // namespace ird
