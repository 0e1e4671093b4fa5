// Every settings struct with a field list, in the order docs/defaults.md shows them. A new
// settings struct gets a line here (and so a table in the docs).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ird/arm/arm_domain.hpp"
#include "ird/core/settings.hpp"
#include "ird/evaluation/posterior_planning.hpp"
#include "ird/grid/grid_domain.hpp"
#include "ird/inference/metropolis.hpp"
#include "ird/studies/designer.hpp"
#include "ird/studies/experiment.hpp"
#include "ird/studies/slider_designer.hpp"
#include "ird/studies/study_config.hpp"
#include "ird/studies/training_set.hpp"
#include "ird/studio/project.hpp"

namespace ird::cli {

struct SettingsEntry {
  std::string name;                                             ///< the struct's name
  std::string header;                                           ///< where it is declared
  std::string used;                                             ///< where it is read: files, commands
  std::function<std::vector<FieldInfo>(bool expand)> describe;  ///< its fields with their defaults
};

template <class T>
SettingsEntry settings_entry(std::string header, std::string used) {
  return {T::kSettingsName, std::move(header), std::move(used),
          [](bool expand) { return describe_fields(T{}, expand); }};
}

inline std::vector<SettingsEntry> settings_catalog() {
  return {
      settings_entry<grid::GridSpec>(
          "include/ird/grid/grid_domain.hpp",
          "JSON: a grid world's `domain` (besides `kind` and `terrains`); CLI: `generate --spec`"),
      settings_entry<arm::ArmSpec>("include/ird/arm/arm_domain.hpp", "JSON: an arm world's `domain` (besides `kind`)"),
      settings_entry<arm::PlannerOptions>("include/ird/arm/planner.hpp",
                                          "JSON: an arm world's `domain.planner`; docs/arm.md"),
      settings_entry<ExperimentConfig>(
          "include/ird/studies/experiment.hpp",
          "JSON: an `ird.experiment` file (besides `format`, `training`, `truth`, `prior`); CLI: "
          "`demo --seed`, `--test-count`, `--designers` replace the file's"),
      settings_entry<StudyConfig>(
          "include/ird/studies/study_config.hpp",
          "JSON: an `ird.study` file (besides `format`, `kind`, `training`, `truth`, `prior`, "
          "`models`, `joint_normalisers`, `slider`, `environments`, `features_per_environment`, "
          "`factorial`); CLI: `study`"),
      settings_entry<DesignerOptions>("include/ird/studies/designer.hpp",
                                      "JSON: an experiment's `designer`; CLI: `design`"),
      settings_entry<TrainingSetOptions>("include/ird/studies/training_set.hpp",
                                         "CLI: `generate --training` (`-n, --count` is `count`)"),
      settings_entry<SamplerOptions>("include/ird/inference/metropolis.hpp",
                                     "JSON: an experiment's `sampler`, a project's `inference.sampler`; CLI: `infer`"),
      settings_entry<RiskAverseOptions>(
          "include/ird/evaluation/posterior_planning.hpp",
          "JSON: an experiment's `risk_averse`, a project's `inference.risk_averse`; CLI: "
          "`evaluate --risk-averse-samples`, `--risk-averse-quantile`"),
      settings_entry<studio::ProjectSettings>("include/ird/studio/project.hpp",
                                              "JSON: an `ird.project` file (besides its `id`, `title` and `world`)"),
      settings_entry<studio::PreviewSettings>("include/ird/studio/project.hpp", "JSON: a project's `preview`"),
      settings_entry<studio::InferenceSettings>("include/ird/studio/project.hpp", "JSON: a project's `inference`"),
      settings_entry<studio::StudySettings>("include/ird/studio/project.hpp", "JSON: a project's `study`"),
      settings_entry<SliderDesignerOptions>("include/ird/studies/slider_designer.hpp",
                                            "JSON: a study file's `slider` (sources of each rule: docs/algorithms.md)"),
  };
}

}  // namespace ird::cli
