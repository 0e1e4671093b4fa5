#include "ird/core/common.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace ird {

Vector Box::sample(Rng& rng) const {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Vector theta(lower.size());
  for (Eigen::Index d = 0; d < theta.size(); ++d) theta[d] = lower[d] + unit(rng) * (upper[d] - lower[d]);
  return theta;
}

std::uint64_t derive_seed(std::uint64_t parent, std::string_view name, std::uint64_t index) {
  // An injective encoding of (parent, index, name) as 32-bit words (the length keeps "ab" + "c"
  // apart from "a" + "bc"), mixed by seed_seq into two words.
  std::vector<std::uint32_t> words{static_cast<std::uint32_t>(parent), static_cast<std::uint32_t>(parent >> 32),
                                   static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32),
                                   static_cast<std::uint32_t>(name.size())};
  for (std::size_t i = 0; i < name.size(); i += 4) {
    std::uint32_t w = 0;
    for (std::size_t b = 0; b < 4 && i + b < name.size(); ++b)
      w |= static_cast<std::uint32_t>(static_cast<unsigned char>(name[i + b])) << (8 * b);
    words.push_back(w);
  }
  std::seed_seq seq(words.begin(), words.end());
  std::uint32_t out[2];
  seq.generate(out, out + 2);
  return (static_cast<std::uint64_t>(out[1]) << 32) | out[0];
}

void check_finite(const Vector& v, const std::string& what) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw InputError(what + ": entry " + std::to_string(i) + " is not a finite number");
}

void check_in_box(const Vector& theta, const Box& box, const std::string& what) {
  if (theta.size() != box.lower.size())
    throw InputError(what + ": expected " + std::to_string(box.lower.size()) + " weights, got " +
                     std::to_string(theta.size()));
  check_finite(theta, what);
  for (Eigen::Index d = 0; d < theta.size(); ++d)
    if (theta[d] < box.lower[d] || theta[d] > box.upper[d]) {
      std::ostringstream os;
      os << what << ": weight " << d << " = " << theta[d] << " is outside the proxy space [" << box.lower[d] << ", "
         << box.upper[d] << "]";
      throw InputError(os.str());
    }
}

double log_sum_exp(const double* x, int n) {
  if (n <= 0) return -std::numeric_limits<double>::infinity();
  double m = x[0];
  for (int i = 1; i < n; ++i) m = std::max(m, x[i]);
  if (!std::isfinite(m)) return m;
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += std::exp(x[i] - m);
  return m + std::log(s);
}

std::string format_vector(const Vector& v) {
  std::ostringstream os;
  os << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << "]";
  return os.str();
}

}  // namespace ird
