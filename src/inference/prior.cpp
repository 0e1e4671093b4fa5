#include "ird/inference/prior.hpp"

#include <cmath>
#include <limits>

namespace ird {

Prior Prior::gaussian(const Box& box, const Vector& mean, const Vector& sd) {
  if (mean.size() != box.dim() || sd.size() != box.dim())
    throw InputError("prior: mean and sd must have " + std::to_string(box.dim()) + " entries");
  check_finite(mean, "prior: mean");
  check_finite(sd, "prior: sd");
  if ((sd.array() <= 0).any()) throw InputError("prior: sd: every entry must be positive");
  return {Kind::kGaussian, box, mean, sd};
}

double Prior::log_density(const Vector& theta) const {
  if (!support.contains(theta)) return -std::numeric_limits<double>::infinity();
  if (kind == Kind::kUniform) return 0.0;
  return -0.5 * ((theta - mean).array() / sd.array()).square().sum();
}

Vector Prior::sample(Rng& rng) const {
  if (kind == Kind::kUniform) return support.sample(rng);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int attempt = 0; attempt < 100000; ++attempt) {
    Vector theta(mean.size());
    for (Eigen::Index d = 0; d < theta.size(); ++d) theta[d] = mean[d] + sd[d] * normal(rng);
    if (support.contains(theta)) return theta;
  }
  // The Gaussian has almost no mass in the box: start uniformly instead (still valid).
  return support.sample(rng);
}

Prior parse_prior(const json& j, const std::string& where, const Box& box, const std::vector<std::string>& names) {
  ObjectReader r(j, where);
  std::string kind = r.string("kind");
  Prior p;
  if (kind == "uniform") {
    p = Prior::uniform(box);
  } else if (kind == "gaussian") {
    Vector mean = require_named_vector(r.required("mean"), r.path("mean"), names);
    Vector sd = require_named_vector(r.required("sd"), r.path("sd"), names);
    if ((sd.array() <= 0).any()) throw InputError(r.path("sd") + ": every entry must be positive");
    p = Prior::gaussian(box, mean, sd);
  } else {
    throw InputError(r.path("kind") + ": expected \"uniform\" or \"gaussian\", got \"" + kind + "\"");
  }
  r.finish();
  return p;
}

json prior_json(const Prior& p, const std::vector<std::string>& names) {
  if (p.kind == Prior::Kind::kUniform) return {{"kind", "uniform"}};
  return {{"kind", "gaussian"}, {"mean", named_vector(p.mean, names)}, {"sd", named_vector(p.sd, names)}};
}

}  // namespace ird
