// The paper's study end to end on one training set: a simulated designer picks proxies
// (independently and jointly), inference yields the independent and augmented-joint
// posteriors, and every method is judged by regret on random test environments.
#pragma once

#include <cstdint>
#include <string>

#include "ird/core/ranks.hpp"
#include "ird/core/settings.hpp"
#include "ird/evaluation/evaluation.hpp"
#include "ird/evaluation/posterior_planning.hpp"
#include "ird/inference/posterior.hpp"
#include "ird/io/world_file.hpp"

namespace ird {

struct ExperimentConfig {
  static constexpr const char* kSettingsName = "ExperimentConfig";
  Vector truth;        ///< θ*, inside the proxy space (read by hand: keyed by the domain's features)
  double beta = 20.0;  ///< the observation model's β (inference)
  /// Augmented joint's normaliser (docs/algorithms.md, "Likelihood").
  JointNormaliser joint_normaliser = JointNormaliser::kProduct;
  DesignerOptions designer;  ///< the simulated designer (its β, candidates)
  int designers = 10;        ///< simulated participants; regret is pooled over them
  int proxies = 10000;       ///< M, Monte Carlo proxies per environment for Ẑ
  int test_count = 100;      ///< T random test environments
  Prior prior;               ///< default: uniform on the proxy space (read by hand, as truth)
  SamplerOptions sampler;
  RiskAverseOptions risk;  ///< the file's "risk_averse"
  std::uint64_t seed = 1;  ///< master seed; every stage derives its own stream by name from it

  /// The field list (ird/core/settings.hpp): every field of an ird.experiment file but its
  /// format, training, truth and prior.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("beta", beta)
                 .above(0)
                 .doc("the observation model's rationality β (inference)")
                 .why("a fairly rational designer"));
    a->Visit(
        field("joint_normaliser", joint_normaliser)
            .choices({{"product", JointNormaliser::kProduct}, {"joint", JointNormaliser::kJoint}})
            .doc("augmented joint's normaliser: the product of the environments' Ẑᵢ, or one Ẑ over the summed features")
            .why("product: the paper's Πᵢ P(θ̃ | θ, Mᵢ) taken literally, what ird always did (docs/algorithms.md, "
                 "Likelihood)"));
    a->Visit(
        field("designers", designers)
            .range(1, 100000)
            .doc("simulated participants; regret is pooled over them")
            .why("one designer's draw makes the comparison noisy across seeds (algorithms.md, Simulated designer); "
                 "the paper averaged 30 participants, 10 keep the demo at about 2 s"));
    a->Visit(nested("designer", designer, "the simulated designer"));
    a->Visit(field("proxies", proxies)
                 .range(1, 10000000)
                 .doc("M, Monte Carlo proxies per environment for Ẑ")
                 .why("Ẑ's Monte Carlo error small, and tables cost only seconds"));
    a->Visit(field("test_count", test_count)
                 .range(1, 1000000)
                 .doc("random test environments for regret")
                 .why("the paper's 100 random test environments"));
    a->Visit(nested("sampler", sampler, "the Metropolis sampler"));
    a->Visit(nested("risk_averse", risk, "risk-averse planning with the posterior"));
    a->Visit(field("seed", seed).doc("master seed; every stage derives its own seed from it").why("reproducible"));
  }
};

/// An experiment file {"format": "ird.experiment", "training": "world.json", ...}: the
/// training world is loaded (relative to the file's folder) and the rest read against its
/// features. Fields missing take ExperimentConfig's defaults.
struct ExperimentFile {
  std::string training_path;
  World training;
  ExperimentConfig config;
};
ExperimentFile read_experiment(const std::string& path);
json experiment_json(const ExperimentConfig& c, const std::vector<std::string>& names, const std::string& training);

/// What one simulated participant designed and what inference made of it.
struct DesignerRun {
  std::vector<Vector> independent_proxies;  ///< one per training environment
  Vector joint_proxy;
  SamplerResult independent;
  SamplerResult augmented;
};

struct ExperimentResult {
  std::vector<DesignerRun> designers;
  FeasibleSets feasible;                                         ///< of the training set under θ*
  RegretReport regret;                                           ///< rows: (designer, test environment), designer-major
  std::vector<std::string> test_names;                           ///< the test environments, in order
  std::vector<std::pair<std::string, PlanCounts>> table_status;  ///< per training environment: its proxy table's plans
  double wall_seconds = 0;
};

/// Runs the study; the seed fixes every random choice; identical for any thread count.
/// `ranks`: under MPI, the proxy tables (chunks of proxies) and the regret evaluation (test
/// environments, t on rank t mod size) are split across the ranks; every rank designs and
/// infers (cheap, and the same everywhere), rank 0 returns the whole result, the same as one
/// process's, and the other ranks a result without regret.
ExperimentResult run_experiment(const World& training, const ExperimentConfig& config, const Execution& execution = {},
                                const Ranks& ranks = single_process());

/// Results file {"format": "ird.experiment_result", ...}.
json experiment_result_json(const ExperimentResult& r, const World& training, const ExperimentConfig& c);

/// How often, and by how much, a policy's plan beat the planner's own plan under θ*:
/// {"beaten_fraction", "mean_shortfall"} (both 0 for an exact planner).
json regret_reference_json(const RegretReport& r);

/// Text table of regret mean ± sd per method.
std::string regret_table(const RegretReport& r);

}  // namespace ird
