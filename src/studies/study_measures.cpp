#include "ird/studies/study_measures.hpp"

#include <charconv>
#include <cmath>
#include <ctime>
#include <limits>

#include "ird/evaluation/evaluation.hpp"
#include "ird/io/csv.hpp"
#include "ird/io/formats.hpp"

namespace ird {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int feature_index(const std::vector<std::string>& features, const std::string& name) {
  for (std::size_t i = 0; i < features.size(); ++i)
    if (features[i] == name) return static_cast<int>(i);
  return -1;
}

// Shortest text that reads back as the same double; "" for NaN (not available).
std::string number_text(double x) {
  if (!std::isfinite(x)) return "";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
}  // namespace

// --- names ------------------------------------------------------------------------------------
const char* order_name(StudyOrder o) {
  return o == StudyOrder::kIndependentFirst ? "independent_first" : "counterbalanced";
}

StudyOrder parse_order(const std::string& s, const std::string& where) {
  if (s == "independent_first") return StudyOrder::kIndependentFirst;
  if (s == "counterbalanced") return StudyOrder::kCounterbalanced;
  throw InputError(where + ": expected \"independent_first\" or \"counterbalanced\", got \"" + s + "\"");
}

std::array<DesignMode, 2> condition_order(StudyOrder order, int index) {
  if (order == StudyOrder::kCounterbalanced && index % 2 == 1) return {DesignMode::kJoint, DesignMode::kIndependent};
  return {DesignMode::kIndependent, DesignMode::kJoint};
}

const char* event_type_name(StudyEvent::Type t) {
  switch (t) {
    case StudyEvent::Type::kStart:
      return "start";
    case StudyEvent::Type::kSlider:
      return "slider";
    case StudyEvent::Type::kRun:
      return "run";
    case StudyEvent::Type::kSubmit:
      return "submit";
    case StudyEvent::Type::kQuestionnaire:
      return "questionnaire";
  }
  return "?";
}

StudyEvent::Type parse_event_type(const std::string& s, const std::string& where) {
  for (auto t : {StudyEvent::Type::kStart, StudyEvent::Type::kSlider, StudyEvent::Type::kRun, StudyEvent::Type::kSubmit,
                 StudyEvent::Type::kQuestionnaire})
    if (s == event_type_name(t)) return t;
  throw InputError(where + ": unknown event type \"" + s + "\"");
}

const char* regret_state_name(RegretState::State s) {
  switch (s) {
    case RegretState::State::kPending:
      return "pending";
    case RegretState::State::kRunning:
      return "running";
    case RegretState::State::kDone:
      return "done";
    case RegretState::State::kFailed:
      return "failed";
  }
  return "?";
}

// --- measures from the log ----------------------------------------------------------------------
std::array<ConditionMeasures, 2> derive_measures(const std::vector<StudyEvent>& log,
                                                 const std::array<DesignMode, 2>& order,
                                                 const std::vector<std::string>& features, const Vector& initial) {
  IRD_CHECK(initial.size() == static_cast<Eigen::Index>(features.size()), "initial sliders match the features");
  std::array<ConditionMeasures, 2> out;
  for (int p = 0; p < 2; ++p) {
    ConditionMeasures& m = out[p];
    m.condition = order[p];
    m.position = p + 1;

    // 1. The condition's span: condition 1 starts at the start event, condition 2 at
    //    condition 1's submit.
    for (const StudyEvent& e : log) {
      if (p == 0 && e.type == StudyEvent::Type::kStart && m.started_ms < 0) m.started_ms = e.time_ms;
      if (e.type == StudyEvent::Type::kSubmit && e.condition == order[0] && p == 1 && m.started_ms < 0)
        m.started_ms = e.time_ms;
      if (e.type == StudyEvent::Type::kSubmit && e.condition == m.condition && m.submitted_ms < 0)
        m.submitted_ms = e.time_ms;
    }
    m.total_seconds = (m.started_ms >= 0 && m.submitted_ms >= 0) ? (m.submitted_ms - m.started_ms) / 1000.0 : kNaN;
    if (m.submitted_ms < 0) m.unattributed_seconds = kNaN;

    // 2. One pass over the condition's actions: time gaps, runs, slider value sequences.
    // Gaps are summed in integer milliseconds (the log's unit) and divided once at the end, so
    // the export says 3.23 s, not 3.2299999999999995.
    std::int64_t previous = m.started_ms;
    std::int64_t unattributed_ms = 0;
    std::map<std::string, std::int64_t> env_ms;
    std::map<std::pair<std::string, int>, std::pair<double, int>> slider;  // (env, feature) → (last value, last sign)
    for (const StudyEvent& e : log) {
      if (e.condition != m.condition || (e.type != StudyEvent::Type::kSlider && e.type != StudyEvent::Type::kRun &&
                                         e.type != StudyEvent::Type::kSubmit))
        continue;
      if (m.submitted_ms >= 0 && e.time_ms > m.submitted_ms) continue;  // never happens under the stage rules
      const bool submit = e.type == StudyEvent::Type::kSubmit;
      if (previous >= 0 && m.submitted_ms >= 0) {
        const std::int64_t gap = e.time_ms - previous;
        if (submit || e.environment.empty())
          unattributed_ms += gap;
        else
          env_ms[e.environment] += gap;
      }
      previous = e.time_ms;
      if (submit) break;
      if (e.type == StudyEvent::Type::kRun) {
        ++m.runs_total;
        ++m.runs[e.environment];
        continue;
      }
      const int f = feature_index(features, e.feature);
      if (f < 0) throw InputError("study log: slider event names unknown feature \"" + e.feature + "\"");
      ++m.slider_events;
      auto [it, fresh] = slider.try_emplace({e.environment, f}, std::pair<double, int>{initial[f], 0});
      (void)fresh;
      auto& [last, sign] = it->second;
      const double d = e.value - last;
      const int s = d > 0 ? 1 : (d < 0 ? -1 : 0);
      int& count = m.reversals[e.environment][e.feature];
      if (s != 0) {
        if (sign != 0 && s != sign) {
          ++count;
          ++m.reversals_total;
        }
        sign = s;
      }
      last = e.value;
    }
    if (m.submitted_ms >= 0) {
      m.unattributed_seconds = static_cast<double>(unattributed_ms) / 1000.0;
      for (const auto& [env, ms] : env_ms) m.seconds[env] = static_cast<double>(ms) / 1000.0;
    }
  }
  return out;
}

std::vector<Vector> replay_proxies(const std::vector<StudyEvent>& log, DesignMode condition,
                                   const std::vector<std::string>& environments,
                                   const std::vector<std::string>& features, const Vector& initial) {
  const bool joint = condition == DesignMode::kJoint;
  std::vector<Vector> proxies(joint ? 1 : environments.size(), initial);
  for (const StudyEvent& e : log) {
    if (e.type != StudyEvent::Type::kSlider || e.condition != condition) continue;
    const int f = feature_index(features, e.feature);
    if (f < 0) continue;
    if (joint) {
      if (e.environment.empty()) proxies[0][f] = e.value;
      continue;
    }
    const int env = feature_index(environments, e.environment);
    if (env >= 0) proxies[env][f] = e.value;
  }
  return proxies;
}

// --- regret of a submission --------------------------------------------------------------------
SubmissionScore score_submission(const ScoringSetup& setup, const Vector& truth, DesignMode condition,
                                 const std::vector<Vector>& proxies) {
  IRD_CHECK(setup.domain && setup.training && setup.tables && setup.tests, "scoring setup complete");
  const Domain& domain = *setup.domain;
  const std::size_t expected = condition == DesignMode::kJoint ? 1 : setup.training->size();
  if (proxies.size() != expected)
    throw InputError("score_submission: " + mode_name(condition) + " expects " + std::to_string(expected) +
                     " proxies, got " + std::to_string(proxies.size()));
  for (const Vector& p : proxies) check_in_box(p, domain.proxy_space(), "score_submission: proxy");
  check_in_box(truth, domain.proxy_space(), "score_submission: truth");

  // 1. The posterior, by the studio's Combine pipeline: independent over one proxy per
  //    environment, augmented joint over one.
  CombineSetup cs;
  cs.domain = setup.domain;
  cs.training = setup.training;
  cs.tables = setup.tables;
  cs.beta = setup.beta;
  cs.prior = setup.prior;
  cs.sampler = setup.sampler;
  cs.risk = setup.risk;
  cs.joint_normaliser = setup.joint_normaliser;
  cs.execution = setup.execution.quiet();
  const Combined combined = combine_proxies(cs, proxies, condition);
  SubmissionScore score;
  score.posterior_mean = combined.mean;
  score.sampler_status = SamplerSummary::status_name(combined.posterior.summary.status);

  // 2. Regret of the condition's policies on the test environments.
  std::vector<Policy> policies = combined.policies();
  if (!setup.risk_averse) policies.pop_back();  // risk_averse is the last
  RegretReport report =
      evaluate_regret(*setup.tests, truth, policies, setup.execution.quiet(), setup.reference, setup.plans);
  const Vector r = report.mean();
  score.nominal = r[0];
  score.augmented = condition == DesignMode::kJoint ? r[1] : kNaN;
  score.risk_averse = setup.risk_averse ? r[r.size() - 1] : kNaN;
  score.reference_beaten = report.base_beaten();
  return score;
}

// --- export ------------------------------------------------------------------------------------
std::string iso_time(std::int64_t ms) {
  if (ms < 0) return "";
  const std::time_t secs = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms % 1000));
  return buf;
}

namespace {
bool submitted(const ExportRow& r) { return r.measures.submitted_ms >= 0; }
bool scored(const ExportRow& r) { return submitted(r) && r.regret.state == RegretState::State::kDone; }
}  // namespace

std::string export_csv(const std::vector<ExportRow>& rows, const std::vector<std::string>& environments,
                       const std::vector<std::string>& features) {
  // 1. Header: fixed columns, then one per environment or feature.
  std::vector<std::string> head{"study",    "participant", "participant_index", "stage",        "condition",
                                "position", "started_at",  "submitted_at",      "total_seconds"};
  for (const auto& e : environments) head.push_back("seconds_" + e);
  head.insert(head.end(), {"unattributed_seconds", "runs_total"});
  for (const auto& e : environments) head.push_back("runs_" + e);
  head.insert(head.end(), {"slider_events", "reversals_total"});
  for (const auto& f : features) head.push_back("reversals_" + f);
  head.insert(head.end(), {"regret_state", "regret_nominal", "regret_augmented", "regret_risk_averse", "sampler_status",
                           "q1", "q2", "q3", "q4", "q5", "q6", "proxies", "comment"});
  std::string out;
  auto line = [&out](const std::vector<std::string>& cells) { out += csv_line(cells); };
  line(head);

  // 2. One line per participant × condition.
  for (const ExportRow& r : rows) {
    const ConditionMeasures& m = r.measures;
    const bool joint = m.condition == DesignMode::kJoint;
    std::vector<std::string> c{r.study,
                               r.participant,
                               std::to_string(r.participant_index),
                               r.stage,
                               mode_name(m.condition),
                               std::to_string(m.position),
                               iso_time(m.started_ms),
                               iso_time(m.submitted_ms),
                               number_text(m.total_seconds)};
    for (const auto& e : environments) {
      auto it = m.seconds.find(e);
      c.push_back(!submitted(r) || joint ? "" : number_text(it == m.seconds.end() ? 0.0 : it->second));
    }
    c.push_back(number_text(m.unattributed_seconds));
    c.push_back(std::to_string(m.runs_total));
    for (const auto& e : environments) {
      auto it = m.runs.find(e);
      c.push_back(joint ? "" : std::to_string(it == m.runs.end() ? 0 : it->second));
    }
    c.push_back(std::to_string(m.slider_events));
    c.push_back(std::to_string(m.reversals_total));
    for (const auto& f : features) {
      int n = 0;
      for (const auto& [env, per] : m.reversals) {
        auto it = per.find(f);
        if (it != per.end()) n += it->second;
      }
      c.push_back(std::to_string(n));
    }
    c.push_back(submitted(r) ? regret_state_name(r.regret.state) : "");
    c.push_back(scored(r) ? number_text(r.regret.score.nominal) : "");
    c.push_back(scored(r) ? number_text(r.regret.score.augmented) : "");
    c.push_back(scored(r) ? number_text(r.regret.score.risk_averse) : "");
    c.push_back(scored(r) ? r.regret.score.sampler_status : "");
    for (int q = 0; q < 6; ++q) c.push_back(r.likert ? std::to_string((*r.likert)[q]) : "");
    c.push_back(r.proxies ? r.proxies->dump() : "");
    c.push_back(r.comment ? *r.comment : "");
    line(c);
  }
  return out;
}

json export_row_json(const ExportRow& r) {
  const ConditionMeasures& m = r.measures;
  json reversals = json::object();
  for (const auto& [env, per] : m.reversals) {
    json f = json::object();
    for (const auto& [name, n] : per) f[name] = n;
    reversals[env.empty() ? "joint" : env] = f;
  }
  json seconds = json::object();
  for (const auto& [env, s] : m.seconds) seconds[env] = s;
  json runs = json::object();
  for (const auto& [env, n] : m.runs) runs[env.empty() ? "joint" : env] = n;
  json regret = nullptr;
  if (submitted(r)) {
    regret = {{"state", regret_state_name(r.regret.state)}};
    if (r.regret.state == RegretState::State::kDone) {
      regret["nominal"] = number_or_null(r.regret.score.nominal);
      regret["augmented"] = number_or_null(r.regret.score.augmented);
      regret["risk_averse"] = number_or_null(r.regret.score.risk_averse);
      regret["sampler_status"] = r.regret.score.sampler_status;
    }
    if (r.regret.state == RegretState::State::kFailed) regret["error"] = r.regret.error;
  }
  json likert = nullptr;
  if (r.likert) {
    likert = json::object();
    for (int q = 0; q < 6; ++q) likert["q" + std::to_string(q + 1)] = (*r.likert)[q];
  }
  return {{"study", r.study},
          {"participant", r.participant},
          {"participant_index", r.participant_index},
          {"stage", r.stage},
          {"condition", mode_name(m.condition)},
          {"position", m.position},
          {"started_at", m.started_ms >= 0 ? json(iso_time(m.started_ms)) : json(nullptr)},
          {"submitted_at", m.submitted_ms >= 0 ? json(iso_time(m.submitted_ms)) : json(nullptr)},
          {"total_seconds", number_or_null(m.total_seconds)},
          {"seconds", seconds},
          {"unattributed_seconds", number_or_null(m.unattributed_seconds)},
          {"runs_total", m.runs_total},
          {"runs", runs},
          {"slider_events", m.slider_events},
          {"reversals_total", m.reversals_total},
          {"reversals", reversals},
          {"regret", regret},
          {"likert", likert},
          {"proxies", r.proxies ? *r.proxies : json(nullptr)},
          {"comment", r.comment ? json(*r.comment) : json(nullptr)}};
}

}  // namespace ird
