// The study analysis of the admin page (docs/studio.md, "Results and analysis"): a study's
// export through the same library code as `ird analyze` (src/analysis; its CSV, read back by
// the analysis reader), so the page, its figures and the report download say exactly what the
// command says of the downloaded CSV. No HTTP here: the routes call these and reply.
#pragma once

#include <string>

#include "ird/studio/study.hpp"

namespace ird::studio {

/// Complete participants (both conditions submitted and scored) a study needs before its
/// analysis and report: the fewest for which a paired test has an error term.
constexpr int kAnalysisMinimumParticipants = 2;

/// {"study", "complete", "minimum", "participants": [{"participant", "stage", "conditions":
/// {condition: {"total_seconds", "runs_total", "regret_state", "regret_nominal",
/// "regret_augmented", "regret_risk_averse", "likert": [q1..q6] or null, "ease_of_use"}}}],
/// "analysis": the ird.analysis document, or null while fewer participants than the minimum
/// are complete, "figures": [{"file", "caption", "svg"}] (empty while "analysis" is null)}.
/// Numbers not yet available are null. HttpError 409 when the study has no participants.
json study_analysis_reply(const StudyExport& x, const Project& p);

/// The self-contained report.html of the study (as `ird analyze` writes it); HttpError 409
/// when fewer participants than the minimum are complete (or there are none).
std::string study_report_html(const StudyExport& x, const Project& p);

}  // namespace ird::studio
