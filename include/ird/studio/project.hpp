// A studio project (`ird.project` file): a domain with its training environments, the held-out
// environments previewed after Combine, and the inference and study settings.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ird/evaluation/posterior_planning.hpp"
#include "ird/inference/metropolis.hpp"
#include "ird/io/world_file.hpp"

namespace ird::studio {

/// How Combine infers a posterior: the observation model's β, the proxy tables' sample
/// (count, seed) and the sampler's settings.
struct InferenceSettings {
  static constexpr const char* kSettingsName = "InferenceSettings";
  double beta = 20;
  int proxies = 2000;
  std::uint64_t proxy_seed = 1;  ///< seed of the proxy sample (the tables' cache key)
  SamplerOptions sampler;        ///< the sampler (its seed is the file's "seed")
  RiskAverseOptions risk;        ///< risk-averse previews (the file's "risk_averse")

  /// The field list (ird/core/settings.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("beta", beta)
                 .above(0)
                 .doc("the observation model's rationality β")
                 .why("as the experiments: a fairly rational designer"));
    a->Visit(field("proxies", proxies)
                 .range(1, 10000000)
                 .doc("proxies M of the tables behind the normaliser Ẑ")
                 .why("the grid's 5 environments: 10,000 plans in about 0.5 s on 2 cores (studio.md); "
                      "the bundled arm project sets 200: 600 trajectory optimisations, about 12 s"));
    a->Visit(field("proxy_seed", proxy_seed)
                 .doc("seed of the proxy sample, part of the tables' cache key")
                 .why("reproducible"));
    a->Visit(field("seed", sampler.seed).doc("seed of the sampler's chains").why("reproducible"));
    a->Visit(nested("sampler", sampler, "the sampler's settings"));
    a->Visit(nested("risk_averse", risk, "the risk-averse previews"));
  }
};

/// The held-out environments previewed after Combine.
struct PreviewSettings {
  static constexpr const char* kSettingsName = "PreviewSettings";
  int count = 3;
  std::uint64_t seed = 11;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("count", count)
                 .range(0, 20)
                 .doc("held-out environments drawn at random from the domain")
                 .why("a few held-out environments, planned again on every Combine (not tuned)"));
    a->Visit(field("seed", seed).doc("seed of the draw").why("the same previews for every designer"));
  }
};

/// Study mode: how a participant's result is scored.
struct StudySettings {
  static constexpr const char* kSettingsName = "StudySettings";
  int test_count = 30;
  std::uint64_t seed = 5;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("test_count", test_count)
                 .range(1, 100000)
                 .doc("random test environments on which regret is computed")
                 .why("fewer than the paper's 100, to keep scoring short (not measured; the arm project sets 10)"));
    a->Visit(field("seed", seed).doc("seed of those test environments").why("the same test set for every participant"));
  }
};

/// Every setting of a project file besides its id, title and world.
struct ProjectSettings {
  static constexpr const char* kSettingsName = "ProjectSettings";
  PreviewSettings preview;
  InferenceSettings inference;
  StudySettings study;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(nested("preview", preview, "held-out environments previewed after Combine"));
    a->Visit(nested("inference", inference, "how Combine infers the posterior"));
    a->Visit(nested("study", study, "study mode: how a participant's result is scored"));
  }
};

struct Project {
  std::string id;  ///< [a-z0-9_-]+, unique among loaded projects
  std::string title;
  std::string path;         ///< the project file
  World world;              ///< training environments (world path relative to the file)
  EnvironmentSet previews;  ///< held-out environments drawn with preview.seed
  InferenceSettings inference;
  StudySettings study;  ///< test environments for a participant's regret
  json file;            ///< the project file as read

  const Domain& domain() const { return *world.domain; }
  const std::vector<std::string>& features() const { return world.domain->feature_names(); }
  /// Index of the training environment called `name`, or -1.
  int environment_index(const std::string& name) const;
  /// Names of the training environments, in order.
  std::vector<std::string> environment_names() const;
  /// Weights from an object keyed by feature name ({"road": -0.5, ...}): every feature exactly
  /// once, finite, inside the proxy space. Throws InputError naming `where`.
  Vector weights(const json& j, const std::string& where) const;
  /// The "environment" field of a request read by `r`: a training environment's name (its
  /// index) or null (-1: the joint slider set, every environment). Throws InputError naming
  /// the field and the environments.
  int environment_field(ObjectReader& r) const;
  /// Weights as an object keyed by feature name.
  json weights_json(const Vector& w) const;
  /// A Run's plans under `w`: in training environment `e`, or in every one (e < 0), as
  /// [{"environment", "trajectory" (null if there is none), "features", "status" (a
  /// plan_status_name), "message"(, "reward" under w if with_reward)}]. Several
  /// environments plan in parallel (as `execution` allows: the studio passes its pool) when the
  /// planner allows it and the first plan took long enough to pay for threads (arm: tens of
  /// ms; grid: µs, so serially).
  json plan_runs(const Vector& w, int e, bool with_reward, const Execution& execution = {}) const;
  /// The middle of the proxy space: a fresh session's sliders.
  Vector default_weights() const;
  /// {"id", "title", "kind", "features", "proxy_space": {"lo", "hi"}, "environments": [name...]}
  json summary_json() const;
  /// The summary with "environments": [{"name", "layout"}] and "previews": [{"name", "layout"}].
  json detail_json() const;
};

/// The shortest text that reads back as the same double ("-5e-324", not "-0.000000"), for
/// numbers quoted in messages.
std::string number_text(double x);

/// A slider change: {"type": "slider", "environment": name or null, "feature", "value"}.
struct SliderEvent {
  int environment = -1;  ///< training environment index; -1 for the joint slider set
  int feature = 0;       ///< index in the project's features
  double value = 0;      ///< inside the feature's side of the proxy space
};
/// Reads a slider event for project `p` (the designer's and the study's). Throws InputError
/// naming `where` and the field: unknown type, environment or feature, a value that is not a
/// finite number inside the proxy space, an unknown field.
SliderEvent parse_slider_event(const Project& p, const json& j, const std::string& where);

/// How the plans of plan_runs() went: PlanCounts::to_json() of their "status" fields.
json plan_counts_json(const json& plans);

/// Reads a project file; every error names the file and field (InputError).
std::unique_ptr<Project> read_project(const std::string& path);

/// The bundled projects: data_dir()/examples/studio/{grid,arm}.json.
std::vector<std::string> bundled_projects();

}  // namespace ird::studio
