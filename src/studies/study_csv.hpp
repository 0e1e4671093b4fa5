// Internal to the study runner: the study's CSV for one designer model × joint normaliser,
// merged from its cells' CSVs, and the report's table of means per cell and condition.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "ird/studies/study_runner.hpp"

namespace ird {

/// The cells' rows (of model `m`, normaliser `n`, read from `cells_dir`) under the union of
/// their columns (cells may differ in their environments), then the factor columns, then the
/// training set's numbers: each environment's feasible-set size (feasible_fraction_<env>) and
/// the intersection's (intersection_fraction), which `ird analyze` regresses time on (H3, H4).
/// Appends the model's table of means to `report`.
std::string merged_csv(const std::vector<StudyCell>& cells, DesignerModel m, JointNormaliser n,
                       const std::filesystem::path& cells_dir, const std::vector<std::string>& factor_names,
                       const std::vector<std::string>& features, std::ostream& report);

}  // namespace ird
