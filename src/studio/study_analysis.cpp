#include "ird/studio/study_analysis.hpp"

#include <cmath>

#include "ird/analysis/analysis.hpp"
#include "ird/analysis/figures.hpp"
#include "ird/analysis/report.hpp"
#include "ird/studio/server.hpp"

namespace ird::studio {

namespace {

// The export as `ird analyze` reads it: the studio's CSV, parsed by the analysis reader.
struct Analysed {
  analysis::StudyExport data;
  analysis::StudyAnalysis analysis;
  std::vector<analysis::Figure> figures;
};

Analysed analyse(const StudyExport& x, const Project& p) {
  if (x.rows.empty())
    throw HttpError(409, "study " + x.id + " has no participants yet: add participant links (POST /api/admin/studies/" +
                             x.id + "/participants) and let them finish");
  Analysed a;
  a.data = analysis::parse_study_csv(export_csv(x.rows, p.environment_names(), p.features()), "study-" + x.id + ".csv");
  a.analysis = analysis::analyze_study(a.data);
  a.figures = analysis::study_figures(a.analysis);
  return a;
}

json number(const std::optional<double>& x) { return x && std::isfinite(*x) ? json(*x) : json(nullptr); }

}  // namespace

json study_analysis_reply(const StudyExport& x, const Project& p) {
  const Analysed a = analyse(x, p);
  // One entry per participant, in export order, with each condition's measures so far.
  json participants = json::array();
  std::map<std::string, std::size_t> index;
  for (const analysis::StudyRecord& r : a.data.records) {
    if (!index.count(r.participant)) {
      index[r.participant] = participants.size();
      participants.push_back({{"participant", r.participant}, {"stage", r.stage}, {"conditions", json::object()}});
    }
    participants[index[r.participant]]["conditions"][r.condition] = {
        {"total_seconds", number(r.total_seconds)},
        {"runs_total", number(r.runs_total)},
        {"regret_state", r.regret_state},
        {"regret_nominal", number(r.regret_nominal)},
        {"regret_augmented", number(r.regret_augmented)},
        {"regret_risk_averse", number(r.regret_risk_averse)},
        {"likert", r.likert ? json(*r.likert) : json(nullptr)},
        {"ease_of_use", r.likert ? json(analysis::ease_of_use(*r.likert)) : json(nullptr)}};
  }
  const int complete = static_cast<int>(a.analysis.participants.size());
  const bool ready = complete >= kAnalysisMinimumParticipants;
  json figures = json::array();
  std::vector<std::string> names;
  for (const auto& f : a.figures) {
    names.push_back(f.file);
    if (ready) figures.push_back({{"file", f.file}, {"caption", f.caption}, {"svg", f.svg}});
  }
  return {{"study", x.id},
          {"complete", complete},
          {"minimum", kAnalysisMinimumParticipants},
          {"participants", participants},
          {"analysis", ready ? analysis::analysis_json(a.analysis, names) : json(nullptr)},
          {"figures", figures}};
}

std::string study_report_html(const StudyExport& x, const Project& p) {
  const Analysed a = analyse(x, p);
  const int complete = static_cast<int>(a.analysis.participants.size());
  if (complete < kAnalysisMinimumParticipants)
    throw HttpError(409, "the report needs " + std::to_string(kAnalysisMinimumParticipants) +
                             " complete participants (both conditions submitted and scored); study " + x.id + " has " +
                             std::to_string(complete) + " so far");
  return analysis::report_html(a.analysis, a.figures);
}

}  // namespace ird::studio
