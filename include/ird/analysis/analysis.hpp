// The paper's analysis of a reward design study (docs/analysis.md): from an export's records
// to per-cell summaries, the mixed ANOVA, Tukey HSD over the cells, paired planned contrasts,
// Cronbach's α of the Likert scale and the regressions of time on feasible-set sizes; and the
// `ird.analysis` JSON of it. The figures and the report are in figures.hpp and report.hpp.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ird/analysis/statistics.hpp"
#include "ird/analysis/study_export.hpp"
#include "ird/core/common.hpp"

namespace ird::analysis {

/// The measures compared between conditions, in report order.
struct MeasureInfo {
  const char* name;   ///< "total_seconds", ... (the JSON's measure names)
  const char* label;  ///< for figures: "time (s)"
};
const std::vector<MeasureInfo>& study_measures();

/// Ease of use of one condition's answers Q1..Q6 (1..7): their mean with Q2, Q5 and Q6
/// (worded negatively) reversed as 8 − x.
double ease_of_use(const std::array<int, 6>& answers);

/// A participant with both conditions complete.
struct Participant {
  std::string id;
  std::vector<int> levels;  ///< level code per between factor (StudyAnalysis::factors)
  /// Per measure (study_measures() order): [0] independent, [1] joint.
  std::vector<std::array<double, 2>> values;
  bool rated = false;  ///< answered the questionnaire (else left out of ease_of_use and α only)
  std::array<std::array<int, 6>, 2> likert{};  ///< Q1..Q6 as answered, per condition (when rated)
  std::map<std::string, std::string> factors;  ///< every factor column as written
  /// Per training environment with both numbers in the export: its feasible-set size and the
  /// seconds spent on it in the independent condition (H3's points).
  std::vector<std::array<double, 2>> feasible_seconds;
  std::optional<double> intersection;  ///< the training set's intersection size, where given (H4)
};

/// Summaries of one cell of the between design (or the whole study: `level` empty).
struct CellSummary {
  std::map<std::string, std::string> level;  ///< factor → level
  std::array<Summary, 2> condition;          ///< independent, joint
  double relative_change = 0;                ///< (joint − independent) / joint; NaN if joint mean is 0
};

/// Tukey comparisons of one measure over the cells condition × between levels.
struct PosthocCell {
  std::map<std::string, std::string> level;  ///< "condition" and each between factor
};

struct MeasureAnalysis {
  std::string measure;
  CellSummary overall;
  std::vector<CellSummary> cells;  ///< one per observed between cell (empty without factors)
  std::vector<Effect> anova;       ///< mixed_anova
  std::vector<PosthocCell> posthoc_cells;
  Tukey posthoc;
  /// Paired independent − joint per level of each between factor; the first, `level` empty,
  /// over every participant.
  std::vector<std::pair<std::map<std::string, std::string>, PairedT>> contrasts;
};

/// A regression of a measure in one condition on a factor column.
struct RegressionResult {
  std::string measure, on, condition;
  Regression fit;
  std::vector<double> x, y;  ///< the points, for the scatter plot
};

struct StudyAnalysis {
  std::string source;
  std::vector<Participant> participants;                      ///< both conditions submitted and scored, in export order
  std::vector<std::pair<std::string, std::string>> excluded;  ///< participant, why
  std::vector<Factor> factors;                                ///< between factors of the design (≥ 2 levels each)
  std::vector<std::string> notes;                             ///< e.g. a factor column with one level, left out
  std::vector<MeasureAnalysis> measures;                      ///< study_measures() order
  std::map<std::string, Alpha> cronbach;                      ///< "independent", "joint", "pooled"
  std::vector<RegressionResult> regressions;
  double alpha_level = 0.05;  ///< significance level of the figures' stars
};

/// Choices of an analysis.
struct AnalysisOptions {
  /// The factor columns that are between-subject factors of the ANOVA, Tukey and contrasts;
  /// empty: every factor column. A column left out is still read (regressions use it).
  std::vector<std::string> factors;
  bool factors_given = false;  ///< false: every factor column (then `factors` is ignored)
  /// Throws InputError naming a listed column that is not a factor column of `data`.
  void check(const StudyExport& data) const;
};

/// Analyses an export. Participants missing a condition, a submit or a scored regret are
/// excluded and listed with the reason; one without the questionnaire is left out of
/// ease_of_use and Cronbach's α only (a note lists them). Factor levels are ordered
/// numerically when every level is a number, else as first seen.
StudyAnalysis analyze_study(const StudyExport& data, const AnalysisOptions& options = {});

/// The `ird.analysis` document (docs/formats.md; docs/schemas/analysis.schema.json); numbers
/// that a test could not produce are left out and the entry says why, never NaN.
/// `figures` lists the SVG files written beside it.
json analysis_json(const StudyAnalysis& a, const std::vector<std::string>& figures);

}  // namespace ird::analysis
