// Shared vocabulary of ird: vectors, the proxy box, errors, random generators.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ird {

/// JSON that keeps fields in insertion order, so files list features in the domain's order.
using json = nlohmann::ordered_json;

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
/// Row-major matrix: one row per trajectory, one column per feature.
using FeatureMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Every random operation takes one of these by reference; seeds are recorded in summaries.
using Rng = std::mt19937_64;

/// Bad user input (a file, a JSON field, a flag): the message names where and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The system failed, not the input (a full disk, a failed write to standard output): the
/// message names what failed and the system's reason. The CLI exits with code 3 (docs/cli.md).
class SystemError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Internal invariant: always on, aborts with a message (a bug, never user input).
#define IRD_CHECK(cond, msg)                                                                             \
  do {                                                                                                   \
    if (!(cond)) {                                                                                       \
      std::fprintf(stderr, "ird: internal error at %s:%d: %s (%s)\n", __FILE__, __LINE__, (msg), #cond); \
      std::abort();                                                                                      \
    }                                                                                                    \
  } while (0)

/// Axis-aligned box of weights: the proxy space, where planning is well-defined.
struct Box {
  Vector lower;  ///< size k
  Vector upper;  ///< size k, upper > lower elementwise

  int dim() const { return static_cast<int>(lower.size()); }
  bool contains(const Vector& theta) const {
    return theta.size() == lower.size() && (theta.array() >= lower.array()).all() &&
           (theta.array() <= upper.array()).all();
  }
  double volume() const { return (upper - lower).prod(); }
  /// Uniform draw inside the box.
  Vector sample(Rng& rng) const;
};

/// Seed of the stream (`name`, `index`) below `parent`: std::seed_seq (whose algorithm the C++
/// standard fixes, so every platform agrees) over the words of parent, index, the name's length
/// and its bytes. Streams are named by what they drive ("designer" i, then its "choices"), so
/// two different paths never share an input, and seeds are a tree that does not depend on the
/// thread count (docs/algorithms.md, "Seeds").
std::uint64_t derive_seed(std::uint64_t parent, std::string_view name, std::uint64_t index = 0);

/// Throws InputError naming `what` unless every entry is finite.
void check_finite(const Vector& v, const std::string& what);

/// Throws InputError naming `what` unless theta has `k` entries and lies in `box`.
void check_in_box(const Vector& theta, const Box& box, const std::string& what);

/// Numerically stable log(sum(exp(x))); -inf for an empty range.
double log_sum_exp(const double* x, int n);

/// Formats a vector as "[a, b, c]" for messages.
std::string format_vector(const Vector& v);

}  // namespace ird
