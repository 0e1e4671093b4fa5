// Priors over the true weights θ. Both live on the proxy box: posterior samples are planned
// with, and planning is only well-defined inside the box.
#pragma once

#include "ird/core/common.hpp"
#include "ird/io/json_reader.hpp"

namespace ird {

struct Prior {
  enum class Kind { kUniform, kGaussian };
  Kind kind = Kind::kUniform;
  Box support;  ///< the proxy box
  Vector mean;  ///< Gaussian only, size k
  Vector sd;    ///< Gaussian only, size k, > 0

  static Prior uniform(const Box& box) { return {Kind::kUniform, box, {}, {}}; }
  /// Gaussian with independent coordinates, truncated to the box; throws InputError on sd ≤ 0.
  static Prior gaussian(const Box& box, const Vector& mean, const Vector& sd);

  /// Log density up to a constant; −∞ outside the support.
  double log_density(const Vector& theta) const;
  /// A draw from the prior (rejection from the Gaussian; uniform on the box), for chain starts.
  Vector sample(Rng& rng) const;
};

/// Reads {"kind": "uniform"} or {"kind": "gaussian", "mean": {...}, "sd": {...}}.
Prior parse_prior(const json& j, const std::string& where, const Box& box, const std::vector<std::string>& names);
json prior_json(const Prior& p, const std::vector<std::string>& names);

}  // namespace ird
