// Training sets that are not trivially solved (the paper: "rejection sampling ... avoiding
// environment sets that would be trivially-solved"): sets of random environments are drawn
// until their feasible sets under the true weights fall within bounds.
#pragma once

#include <cstdint>

#include "ird/core/domain.hpp"
#include "ird/core/parallel.hpp"
#include "ird/core/settings.hpp"

namespace ird {

/// How candidate sets are formed. kSets: each attempt draws count new environments (the
/// paper's rejection sampling). kPool: every environment within the feasible bounds joins a
/// pool, and after each one every set of the pool that contains it is a candidate, so one
/// planned environment serves many candidate sets (for domains where planning is dear).
enum class SetSearch { kSets, kPool };

struct TrainingSetOptions {
  static constexpr const char* kSettingsName = "TrainingSetOptions";
  int count = 5;                     ///< environments in the set
  int proxies = 2000;                ///< proxies for the feasible-set estimate
  double max_feasible = 0.5;         ///< reject an environment solved by more than half the proxies
  double min_feasible = 0.002;       ///< ... or one whose desired path almost no proxy finds
  double max_intersection = 0.05;    ///< reject sets where one proxy is too easily right everywhere
  double min_intersection = 0.0005;  ///< ... or where joint design is (nearly) impossible
  bool allow_alike = false;          ///< allow two environments that show the same set of terrains
  /// The paper: "not all the features are present in a single environment". Off, an
  /// environment may show every feature (the features-per-environment study's 5/5 cell).
  bool allow_all_features = false;
  int features_present = 0;  ///< 0: any number; else exactly this many in every environment
  SetSearch search = SetSearch::kSets;
  int max_attempts = 200;
  std::uint64_t seed =
      1;  ///< not listed (the CLI's --seed); streams derive_seed(seed, "proxies"), (seed, "environments")

  /// The field list (ird/core/settings.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("count", count)
                 .range(1, 1000000)
                 .doc("environments in the set")
                 .why("the paper's training sets have 5 environments"));
    a->Visit(
        field("proxies", proxies)
            .range(1, 10000000)
            .doc("proxies for the feasible-set estimates")
            .why("feasible fractions to a resolution of 0.0005 (1 of 2000) at a small cost per candidate environment"));
    a->Visit(field("max_feasible", max_feasible)
                 .range(0, 1)
                 .doc("reject an environment above this feasible fraction")
                 .why("an environment that more than half of all proxies solve is trivial"));
    a->Visit(field("min_feasible", min_feasible)
                 .range(0, 1)
                 .doc("reject an environment below this feasible fraction")
                 .why("one that almost no proxy solves (4 of 2000) is nearly impossible to design for"));
    a->Visit(field("max_intersection", max_intersection)
                 .range(0, 1)
                 .doc("reject a set above this feasible-set intersection")
                 .why("one proxy must not be too easily right everywhere, or joint design is trivial"));
    a->Visit(field("min_intersection", min_intersection)
                 .range(0, 1)
                 .doc("reject a set below this feasible-set intersection")
                 .why("joint design must be possible: at least 1 of 2000 proxies right everywhere"));
    a->Visit(field("allow_alike", allow_alike)
                 .doc("allow two environments that show the same set of terrains")
                 .why("as in the paper, no two training environments show the same terrains"));
    a->Visit(field("allow_all_features", allow_all_features)
                 .doc("allow an environment that shows every feature")
                 .why("the paper: \"not all the features are present in a single environment\" (the features study's "
                      "5/5 cell needs it)"));
    a->Visit(field("features_present", features_present)
                 .range(0, 1000)
                 .doc("0: any number of features; else exactly this many in every environment")
                 .why("any, as in the paper; the features-per-environment study sets it per cell"));
    a->Visit(field("search", search)
                 .choices({{"sets", SetSearch::kSets}, {"pool", SetSearch::kPool}})
                 .doc("sets: each attempt draws count new environments; pool: search every set of the environments "
                      "drawn so far")
                 .why("sets: the paper's rejection sampling, cheap enough on the grid; pool for the arm, where a set's "
                      "environments cost minutes to plan (docs/algorithms.md, Training sets)"));
    a->Visit(field("max_attempts", max_attempts)
                 .range(1, 1000000)
                 .doc("give up after this many sets (with search pool: this many environments planned)")
                 .why("enough for the default bounds (a few attempts suffice), a bound on the time otherwise"));
  }
  /// Ranges, and min <= max for both pairs of bounds.
  bool IsValid(std::string* error) const;
};

struct TrainingSetSummary {
  bool success = false;
  std::string message;           ///< why it failed, and how close it came
  int attempts = 0;              ///< sets drawn (search pool: environments planned)
  std::vector<double> feasible;  ///< per environment of the accepted set
  double intersection = 0;
};

/// Draws a training set by rejection; on failure after max_attempts returns the last set
/// (search pool: the given environments only) with success = false (a status, not an
/// exception) and a message saying how close the attempts came. Each environment is planned
/// once: a set's feasible sets are those of its environments, found when each was drawn.
/// With `base`, the set starts from copies of those environments (kept as they are, their
/// feature sets claimed) and only the remaining count − base.size() are drawn; the
/// intersection bounds apply to the whole set. The presence rules (allow_all_features,
/// features_present) apply where the domain reports which features an environment shows
/// (Environment::features_present). With `cache_dir`, each environment's tables are kept
/// there (ird/tables/table_cache.hpp), so a second search with the same seed and proxies,
/// e.g. with other bounds, plans nothing it planned before.
std::pair<EnvironmentSet, TrainingSetSummary> generate_training_set(const Domain& domain, const Vector& truth,
                                                                    const TrainingSetOptions& options,
                                                                    const EnvironmentSet* base = nullptr,
                                                                    const Execution& execution = {},
                                                                    const std::string& cache_dir = {});

}  // namespace ird
