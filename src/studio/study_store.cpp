#include "study_store.hpp"

#include <chrono>

#include "ird/studio/server.hpp"

namespace ird::studio {

std::vector<std::string> study_schema() {
  return {
      // A study: its project, the hidden true weights (ird weights object) and the order.
      "CREATE TABLE IF NOT EXISTS studies (id TEXT PRIMARY KEY, title TEXT NOT NULL, project TEXT NOT NULL, "
      "truth TEXT NOT NULL, study_order TEXT NOT NULL, created_ms INTEGER NOT NULL)",
      // A participant: `token` is the link's capability, `id` the public name in exports;
      // `idx` the creation order in the study (decides a counterbalanced order); `current`
      // 0 or 1 while in stage "condition".
      "CREATE TABLE IF NOT EXISTS participants (token TEXT PRIMARY KEY, id TEXT NOT NULL UNIQUE, "
      "study TEXT NOT NULL REFERENCES studies(id), idx INTEGER NOT NULL, stage TEXT NOT NULL, "
      "current INTEGER NOT NULL DEFAULT 0, created_ms INTEGER NOT NULL)",
      "CREATE INDEX IF NOT EXISTS participants_by_study ON participants(study, idx)",
      // The log: start, slider, run, submit, questionnaire (server time, ms since the epoch).
      "CREATE TABLE IF NOT EXISTS study_events (id INTEGER PRIMARY KEY, participant TEXT NOT NULL, "
      "time_ms INTEGER NOT NULL, type TEXT NOT NULL, condition TEXT, environment TEXT, feature TEXT, value REAL, "
      "weights TEXT)",
      "CREATE INDEX IF NOT EXISTS study_events_by_participant ON study_events(participant, id)",
      // What a participant submitted per condition (an ird.proxies document) and its regret.
      "CREATE TABLE IF NOT EXISTS study_submissions (participant TEXT NOT NULL, condition TEXT NOT NULL, "
      "proxies TEXT NOT NULL, time_ms INTEGER NOT NULL, regret_state TEXT NOT NULL, regret TEXT, "
      "PRIMARY KEY (participant, condition))",
      // Likert answers Q1–Q6 (1..7) per condition.
      "CREATE TABLE IF NOT EXISTS study_answers (participant TEXT NOT NULL, condition TEXT NOT NULL, "
      "q1 INTEGER NOT NULL, q2 INTEGER NOT NULL, q3 INTEGER NOT NULL, q4 INTEGER NOT NULL, q5 INTEGER NOT NULL, "
      "q6 INTEGER NOT NULL, PRIMARY KEY (participant, condition))",
      // A study's own consent and instructions texts (a table of its own, so databases made
      // before it need no migration).
      "CREATE TABLE IF NOT EXISTS study_texts (study TEXT PRIMARY KEY REFERENCES studies(id), consent TEXT NOT NULL, "
      "instructions TEXT NOT NULL)",
      // A participant's optional comment, sent with the questionnaire.
      "CREATE TABLE IF NOT EXISTS study_comments (participant TEXT PRIMARY KEY, comment TEXT NOT NULL)",
  };
}

std::int64_t now_ms() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

void insert_study(Store& s, const StudyRow& study, const Project& p) {
  s.query("INSERT INTO studies (id, title, project, truth, study_order, created_ms) VALUES (?, ?, ?, ?, ?, ?)")
      .bind_all(study.id, study.title, study.project, p.weights_json(study.truth).dump(),
                std::string(order_name(study.order)), study.created_ms)
      .run();
  if (!study.consent.empty() || !study.instructions.empty())
    s.query("INSERT INTO study_texts (study, consent, instructions) VALUES (?, ?, ?)")
        .bind_all(study.id, study.consent, study.instructions)
        .run();
}

std::vector<std::string> study_ids(Store& s) {
  std::vector<std::string> ids;
  Statement& q = s.query("SELECT id FROM studies ORDER BY created_ms, id");
  while (q.step()) ids.push_back(q.text(0));
  return ids;
}

StudyRow load_study(const Studio& studio, Store& s, const std::string& id) {
  Statement& st = s.query("SELECT title, project, truth, study_order, created_ms FROM studies WHERE id = ?");
  st.bind_all(id);
  if (!st.step()) throw HttpError(404, "study: no study \"" + id.substr(0, 200) + "\"");
  StudyRow r;
  r.id = id;
  r.title = st.text(0);
  r.project = st.text(1);
  const Project& p = studio.project(r.project);
  r.truth = p.weights(json::parse(st.text(2)), "stored truth");
  r.order = parse_order(st.text(3), "stored order");
  r.created_ms = st.integer(4);
  Statement& t = s.query("SELECT consent, instructions FROM study_texts WHERE study = ?");
  t.bind_all(id);
  if (t.step()) {
    r.consent = t.text(0);
    r.instructions = t.text(1);
  }
  return r;
}

std::pair<long, long> participant_counts(Store& s, const std::string& study) {
  Statement& st = s.query("SELECT COUNT(*), COALESCE(SUM(stage = 'done'), 0) FROM participants WHERE study = ?");
  st.bind_all(study);
  st.step();
  return {static_cast<long>(st.integer(0)), static_cast<long>(st.integer(1))};
}

json create_participants(Store& s, const StudyRow& study, int count) {
  Statement& q = s.query("SELECT COALESCE(MAX(idx) + 1, 0) FROM participants WHERE study = ?");
  q.bind_all(study.id);
  q.step();
  const int first = static_cast<int>(q.integer(0));
  json list = json::array();
  for (int i = 0; i < count; ++i) {
    const std::string token = new_token(), id = "p-" + new_token().substr(0, 12);
    s.query("INSERT INTO participants (token, id, study, idx, stage, current, created_ms) VALUES (?, ?, ?, ?, ?, 0, ?)")
        .bind_all(token, id, study.id, first + i, std::string(stage_name(Stage::kInstructions)), now_ms())
        .run();
    const auto order = condition_order(study.order, first + i);
    list.push_back({{"id", id},
                    {"index", first + i},
                    {"link", "/study/" + token},
                    {"conditions", {mode_name(order[0]), mode_name(order[1])}}});
  }
  return list;
}

namespace {
ParticipantRow participant_from(Statement& st, StudyOrder order) {
  ParticipantRow r;
  r.token = st.text(0);
  r.id = st.text(1);
  r.study = st.text(2);
  r.index = static_cast<int>(st.integer(3));
  r.stage = parse_stage(st.text(4), "stored stage");
  r.current = static_cast<int>(st.integer(5));
  r.order = condition_order(order, r.index);
  return r;
}
}  // namespace

std::pair<ParticipantRow, StudyRow> load_participant(const Studio& studio, Store& s, const std::string& token) {
  Statement& st = s.query("SELECT token, id, study, idx, stage, current FROM participants WHERE token = ?");
  st.bind_all(token);
  if (!st.step()) throw HttpError(404, "participant: no participant with this link");
  ParticipantRow r = participant_from(st, StudyOrder::kIndependentFirst);
  StudyRow row = load_study(studio, s, r.study);
  r.order = condition_order(row.order, r.index);
  return {r, row};
}

std::vector<ParticipantRow> load_participants(Store& s, const StudyRow& study) {
  Statement& st =
      s.query("SELECT token, id, study, idx, stage, current FROM participants WHERE study = ? ORDER BY idx");
  st.bind_all(study.id);
  std::vector<ParticipantRow> out;
  while (st.step()) out.push_back(participant_from(st, study.order));
  return out;
}

void set_stage(Store& s, const std::string& token, Stage stage, int current) {
  s.query("UPDATE participants SET stage = ?, current = ? WHERE token = ?")
      .bind_all(std::string(stage_name(stage)), current, token)
      .run();
}

std::vector<StudyEvent> load_events(Store& s, const std::string& participant) {
  Statement& st = s.query(
      "SELECT type, time_ms, condition, environment, feature, value FROM study_events WHERE participant = ? ORDER BY "
      "id");
  st.bind_all(participant);
  std::vector<StudyEvent> log;
  while (st.step()) {
    StudyEvent e;
    e.type = parse_event_type(st.text(0), "stored event");
    e.time_ms = st.integer(1);
    if (!st.is_null(2)) e.condition = parse_mode(st.text(2), "stored event");
    e.environment = st.is_null(3) ? "" : st.text(3);
    e.feature = st.is_null(4) ? "" : st.text(4);
    e.value = st.is_null(5) ? 0.0 : st.real(5);
    log.push_back(std::move(e));
  }
  return log;
}

void log_event(Store& s, const std::string& participant, const StudyEvent& e, bool has_condition,
               const std::string& weights) {
  Statement& st = s.query(
      "INSERT INTO study_events (participant, time_ms, type, condition, environment, feature, value, weights) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  st.bind_all(participant, e.time_ms, std::string(event_type_name(e.type)));
  if (has_condition)
    st.bind(4, mode_name(e.condition));
  else
    st.bind_null(4);
  if (e.environment.empty())
    st.bind_null(5);
  else
    st.bind(5, e.environment);
  if (e.feature.empty())
    st.bind_null(6), st.bind_null(7);
  else
    st.bind(6, e.feature), st.bind(7, e.value);
  if (weights.empty())
    st.bind_null(8);
  else
    st.bind(8, weights);
  st.run();
}

int count_runs(Store& s, const std::string& participant, DesignMode c, const std::string& environment) {
  Statement& st = environment.empty()
                      ? s.query(
                            "SELECT COUNT(*) FROM study_events WHERE participant = ? AND type = 'run' AND "
                            "condition = ? AND environment IS NULL")
                      : s.query(
                            "SELECT COUNT(*) FROM study_events WHERE participant = ? AND type = 'run' AND "
                            "condition = ? AND environment = ?");
  st.bind_all(participant, mode_name(c));
  if (!environment.empty()) st.bind(3, environment);
  st.step();
  return static_cast<int>(st.integer(0));
}

void insert_submission(Store& s, const std::string& participant, DesignMode c, const std::string& proxies,
                       std::int64_t time_ms) {
  s.query(
       "INSERT INTO study_submissions (participant, condition, proxies, time_ms, regret_state) VALUES (?, ?, ?, ?, "
       "'pending')")
      .bind_all(participant, mode_name(c), proxies, time_ms)
      .run();
}

std::optional<SubmissionRow> load_submission(Store& s, const std::string& participant, DesignMode c) {
  Statement& q =
      s.query("SELECT proxies, regret_state, regret FROM study_submissions WHERE participant = ? AND condition = ?");
  q.bind_all(participant, mode_name(c));
  if (!q.step()) return std::nullopt;
  SubmissionRow r;
  r.proxies = q.text(0);
  r.regret_state = q.text(1);
  if (!q.is_null(2)) r.regret = json::parse(q.text(2));
  return r;
}

void set_regret(Store& s, const std::string& participant, DesignMode c, const std::string& state, const json& regret) {
  Statement& u =
      s.query("UPDATE study_submissions SET regret_state = ?, regret = ? WHERE participant = ? AND condition = ?");
  u.bind_all(state);
  if (regret.is_null())
    u.bind_null(2);
  else
    u.bind(2, regret.dump());
  u.bind(3, participant).bind(4, mode_name(c));
  u.run();
}

std::vector<std::pair<std::string, DesignMode>> unscored_submissions(Store& s) {
  std::vector<std::pair<std::string, DesignMode>> out;
  Statement& q = s.query(
      "SELECT participant, condition FROM study_submissions WHERE regret_state IN ('pending', 'running') "
      "ORDER BY time_ms");
  while (q.step()) out.emplace_back(q.text(0), parse_mode(q.text(1), "stored submission"));
  return out;
}

void insert_comment(Store& s, const std::string& participant, const std::string& comment) {
  s.query("INSERT INTO study_comments (participant, comment) VALUES (?, ?)").bind_all(participant, comment).run();
}

std::optional<std::string> load_comment(Store& s, const std::string& participant) {
  Statement& q = s.query("SELECT comment FROM study_comments WHERE participant = ?");
  q.bind_all(participant);
  if (!q.step()) return std::nullopt;
  return q.text(0);
}

void insert_answers(Store& s, const std::string& participant, DesignMode c, const std::array<int, 6>& x) {
  s.query("INSERT INTO study_answers (participant, condition, q1, q2, q3, q4, q5, q6) VALUES (?, ?, ?, ?, ?, ?, ?, ?)")
      .bind_all(participant, mode_name(c), x[0], x[1], x[2], x[3], x[4], x[5])
      .run();
}

std::optional<std::array<int, 6>> load_answers(Store& s, const std::string& participant, DesignMode c) {
  Statement& ans = s.query("SELECT q1, q2, q3, q4, q5, q6 FROM study_answers WHERE participant = ? AND condition = ?");
  ans.bind_all(participant, mode_name(c));
  if (!ans.step()) return std::nullopt;
  std::array<int, 6> q{};
  for (int i = 0; i < 6; ++i) q[static_cast<std::size_t>(i)] = static_cast<int>(ans.integer(i));
  return q;
}

}  // namespace ird::studio
