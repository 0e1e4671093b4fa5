// A study's export: one row per participant and condition, with the measures derived from the
// event log, the submitted proxies, their regret and the questionnaire (study.hpp, StudyExport).
#include <cmath>

#include "ird/studio/server.hpp"
#include "ird/studio/study.hpp"
#include "study_store.hpp"

namespace ird::studio {

StudyExport StudyService::export_study(const std::string& id) {
  return studio_.store().read([&](Store& s) {
    const StudyRow study = load_study(studio_, s, id);
    const Project& p = studio_.project(study.project);
    StudyExport out;
    out.id = study.id;
    out.title = study.title;
    out.project = study.project;
    out.order = study.order;
    out.truth = p.weights_json(study.truth);
    for (const ParticipantRow& pr : load_participants(s, study)) {
      const auto measures = derive_measures(load_events(s, pr.token), pr.order, p.features(), p.default_weights());
      for (int k = 0; k < 2; ++k) {
        ExportRow row;
        row.study = study.id;
        row.participant = pr.id;
        row.participant_index = pr.index;
        row.stage = stage_name(pr.stage);
        row.measures = measures[static_cast<std::size_t>(k)];
        const DesignMode c = row.measures.condition;
        if (auto sub = load_submission(s, pr.token, c)) {
          row.proxies = json::parse(sub->proxies);
          for (auto st : {RegretState::State::kPending, RegretState::State::kRunning, RegretState::State::kDone,
                          RegretState::State::kFailed})
            if (sub->regret_state == regret_state_name(st)) row.regret.state = st;
          if (sub->regret) {
            const json& r = *sub->regret;
            auto num = [&r](const char* key) {
              return r.contains(key) && r[key].is_number() ? r[key].get<double>() : std::nan("");
            };
            if (row.regret.state == RegretState::State::kDone) {
              row.regret.score.nominal = num("nominal");
              row.regret.score.augmented = num("augmented");
              row.regret.score.risk_averse = num("risk_averse");
              row.regret.score.sampler_status = r.value("sampler_status", "");
            } else {
              row.regret.error = r.value("error", "");
            }
          }
        }
        row.likert = load_answers(s, pr.token, c);
        row.comment = load_comment(s, pr.token);
        out.rows.push_back(std::move(row));
      }
    }
    return out;
  });
}

}  // namespace ird::studio
