// An `ird.study` file: which of the paper's studies, its training set, θ*, the designers and
// how their submissions are scored. The scalar settings and the nested ones (sampler,
// risk-averse, Boltzmann designer, generator) are read and written by their field lists
// (ird/core/settings.hpp); the lists of cells, the models, the truth and the prior by hand.
// Format: docs/formats.md ("ird.study"); defaults: docs/defaults.md.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ird/core/settings.hpp"
#include "ird/evaluation/posterior_planning.hpp"
#include "ird/inference/likelihood.hpp"
#include "ird/inference/metropolis.hpp"
#include "ird/inference/prior.hpp"
#include "ird/io/world_file.hpp"
#include "ird/studies/designer.hpp"
#include "ird/studies/slider_designer.hpp"
#include "ird/studies/study_measures.hpp"
#include "ird/studies/training_set.hpp"

namespace ird {

/// Which of the paper's studies.
enum class StudyKind { kMain, kEnvironments, kFeatures, kFactorial };
/// "main", "environments", "features", "factorial".
const char* study_kind_name(StudyKind k);

/// How a simulated designer works: tuning sliders, or one Boltzmann draw from a pool.
enum class DesignerModel { kSlider, kBoltzmann };
/// "slider" or "boltzmann".
const char* designer_model_name(DesignerModel m);

struct StudyConfig {
  StudyKind kind = StudyKind::kMain;
  std::string training_path;  ///< the main training set (its file, for the record)
  World training;             ///< the main training set; its domain draws the test environments
  Vector truth;               ///< θ*, inside the proxy space
  int designers = 30;         ///< simulated participants per cell (the paper's main study: 30)
  std::vector<DesignerModel> models{DesignerModel::kSlider, DesignerModel::kBoltzmann};
  std::vector<JointNormaliser> joint_normalisers{JointNormaliser::kProduct};
  StudyOrder order = StudyOrder::kIndependentFirst;
  double beta = 20.0;    ///< the observation model's β (scoring)
  int proxies = 10000;   ///< M per environment for Ẑ
  int test_count = 100;  ///< test environments (one set for every cell)
  Prior prior;           ///< default: uniform on the proxy space
  SamplerOptions sampler;
  RiskAverseOptions risk;
  SliderDesignerOptions slider;
  DesignerOptions boltzmann;                              ///< β, joint β and candidates of the Boltzmann designer
  TrainingSetOptions generator;                           ///< bounds of generated training sets (count set per cell)
  std::vector<int> environments{3, 5, 7, 9};              ///< kind environments
  std::vector<int> features_per_environment{2, 3, 4, 5};  ///< kind features
  int factorial_samples = 40;                             ///< kind factorial: training sets sampled before the split
  std::uint64_t seed = 1;                                 ///< master seed; every stream is derived from it by name
  bool risk_averse_regret = true;                         ///< plan risk-averse on the test environments and score it
  /// Domain settings merged (RFC 7396) over the training domain's for planning the regret
  /// reference under θ* in every test environment, e.g. {"planner": {"restarts": 49}} for the
  /// best of 50 starts; {}: the reference is the domain's own plan (and any better plan compared).
  json reference_domain = json::object();
  std::shared_ptr<const Domain> reference;  ///< the merged domain; null when reference_domain is {}

  static constexpr const char* kSettingsName = "StudyConfig";
  /// The field list: every field of an ird.study file but its format, kind, training, truth,
  /// prior, models, joint_normalisers, slider, environments, features_per_environment,
  /// factorial and reference_domain (read by hand: lists, or checked against the training domain).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("designers", designers)
                 .range(1, 100000)
                 .doc("simulated designers per cell")
                 .why("the paper's main study had 30 participants"));
    a->Visit(field("order", order)
                 .choices({{"independent_first", StudyOrder::kIndependentFirst},
                           {"counterbalanced", StudyOrder::kCounterbalanced}})
                 .doc("which condition each designer does first")
                 .why("the paper's grid study had every participant design independently first"));
    a->Visit(field("beta", beta)
                 .above(0)
                 .doc("the observation model's β for scoring")
                 .why("as ExperimentConfig: scoring as in `ird demo` and the studio"));
    a->Visit(field("proxies", proxies)
                 .range(1, 10000000)
                 .doc("M, proxies per environment for Ẑ")
                 .why("as ExperimentConfig"));
    a->Visit(field("test_count", test_count)
                 .range(1, 1000000)
                 .doc("random test environments for regret (one set for every cell)")
                 .why("the paper's 100 random test environments"));
    a->Visit(nested("sampler", sampler, "the Metropolis sampler"));
    a->Visit(nested("risk_averse", risk, "risk-averse planning with the posterior"));
    a->Visit(nested("boltzmann", boltzmann, "the Boltzmann designer"));
    a->Visit(nested("generator", generator, "the generator of the sweeps' training sets (its count is set per cell)"));
    a->Visit(field("seed", seed).doc("master seed; every stream is derived from it by name").why("reproducible"));
    a->Visit(field("risk_averse_regret", risk_averse_regret)
                 .doc("plan risk-averse with each posterior on the test environments and report its regret")
                 .why("the grid study reports it; the paper's arm study did not, and it costs S + 1 plans per "
                      "environment"));
  }
};

/// Reads an `ird.study` file: the main training set (relative to the file's folder) and the
/// rest checked against its domain. Throws InputError naming the file and field on an unknown
/// kind, a setting out of range, or a cell the domain cannot have (more features per
/// environment than it has, more environments than distinct feature sets allow).
StudyConfig read_study_config(const std::string& path);
/// How many distinct non-empty feature sets of k features an environment may show (exactly
/// `present` of them when present > 0; all k only when `allow_all`): the most environments a
/// training set can have when no two may show the same set.
long distinct_feature_sets(int k, int present, bool allow_all);
/// The config as an `ird.study` document (training given by `training`).
json study_config_json(const StudyConfig& c, const std::string& training);

}  // namespace ird
