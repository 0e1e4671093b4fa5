// Reading a study export: the studio's CSV or its JSON (`ird.study_export`), today's columns
// (docs/studio.md, "Export"), into one record per participant × condition. Any column that is
// not one of the studio's names a between-subject factor (num_envs, feasible_size, ...).
// Every error names the file, the row (CSV: the record number, the header being row 1; JSON:
// rows[i]) and the column, and says what was expected.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ird/core/common.hpp"

namespace ird::analysis {

/// One participant × condition of an export.
struct StudyRecord {
  std::string row;           ///< where it came from, for messages: "row 3" or "rows[1]"
  std::string participant;   ///< the participant's public id
  std::string condition;     ///< "independent" or "joint"
  std::string stage;         ///< the participant's stage at export
  std::string regret_state;  ///< "", "pending", "running", "done", "failed"
  std::optional<double> total_seconds, runs_total;
  std::optional<double> regret_nominal, regret_augmented, regret_risk_averse;
  std::optional<std::array<int, 6>> likert;    ///< Q1..Q6, each 1..7, all or none
  std::map<std::string, std::string> factors;  ///< between-subject factor → level (as written)
  /// Per environment, where the export has them: seconds spent (`seconds_<env>`; JSON
  /// "seconds") and the fraction of proxies feasible for the truth (`feasible_fraction_<env>`;
  /// JSON "feasible_fraction": the environment's feasible-set size, which simulated studies
  /// write).
  std::map<std::string, double> seconds, feasible;
  std::optional<double> intersection;  ///< fraction feasible in every environment (`intersection_fraction`)
};

/// The records of an export, in file order, and the factor columns in column order.
struct StudyExport {
  std::string source;  ///< the file name, for messages and the report
  std::vector<std::string> factor_names;
  std::vector<StudyRecord> records;
};

/// Parses the CSV export (RFC 4180; CRLF or LF line ends). `where` names the file in errors.
/// Throws InputError on a missing fixed column, a bad number, a Likert answer outside 1..7 or
/// incomplete, a condition other than independent/joint, a participant listed twice for one
/// condition, a factor level that is empty or differs between a participant's two rows.
StudyExport parse_study_csv(const std::string& text, const std::string& where);
/// The JSON export (`{"format": "ird.study_export", "rows": [...]}`), with the same checks;
/// a row's fields beyond the studio's are its factors (strings or numbers).
StudyExport parse_study_json(const json& doc, const std::string& where);
/// Reads a file by parse_study_csv / parse_study_json; InputError naming the file if unreadable.
StudyExport read_study_csv(const std::string& path);
StudyExport read_study_json(const std::string& path);

/// The fixed columns of the studio's CSV export (all required); the per-environment and
/// per-feature ones (seconds_*, runs_*, reversals_*, and feasible_fraction_* where written)
/// are recognised by their prefixes, and `comment` (a participant's free text, where the studio
/// writes it) and `intersection_fraction` are known but optional.
const std::vector<std::string>& studio_export_columns();

}  // namespace ird::analysis
