// Study mode's service: what each admin and participant request does, on top of the storage
// (study_store.hpp). Every logged action is one transaction committed before its reply.
#include "ird/studio/study.hpp"

#include <algorithm>
#include <cmath>

#include "ird/io/formats.hpp"
#include "ird/studio/server.hpp"
#include "study_store.hpp"

namespace ird::studio {

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::kInstructions:
      return "instructions";
    case Stage::kCondition:
      return "condition";
    case Stage::kQuestionnaire:
      return "questionnaire";
    case Stage::kDone:
      return "done";
  }
  return "done";
}

Stage parse_stage(const std::string& s, const std::string& where) {
  for (Stage st : {Stage::kInstructions, Stage::kCondition, Stage::kQuestionnaire, Stage::kDone})
    if (s == stage_name(st)) return st;
  throw InputError(where + ": expected \"instructions\", \"condition\", \"questionnaire\" or \"done\", got \"" +
                   s.substr(0, 200) + "\"");
}

const std::vector<std::string>& likert_questions() {
  static const std::vector<std::string> q{
      "It was easy to complete [process].", "I had a harder time with [process].",
      "[process] was fast to complete.",    "[process] took fewer runs.",
      "[process] was frustrating.",         "I went back and forth between different slider values a lot on [process].",
  };
  return q;
}

// What is derived once per study or project and kept in memory: desired trajectories, test
// environments. Shared with the scoring jobs (which may outlive a request).
struct StudyService::Cache {
  std::mutex mutex;
  std::mutex desired_planning;                                         // held while desired trajectories are planned
  std::map<std::string, json> desired;                                 // study id → desired plans
  std::map<std::string, std::shared_ptr<const EnvironmentSet>> tests;  // project id → test environments
};

StudyService::StudyService(Studio& studio) : studio_(studio), cache_(std::make_shared<Cache>()) {}
StudyService::~StudyService() = default;

namespace {

void require_stage(const ParticipantRow& pr, Stage stage, const std::string& action) {
  if (pr.stage != stage)
    throw HttpError(409, action + ": not allowed in stage \"" + stage_name(pr.stage) + "\" (allowed in \"" +
                             stage_name(stage) + "\")");
}

json project_view(const Project& p) {
  json d = p.detail_json();
  return {{"kind", d["kind"]},
          {"features", d["features"]},
          {"proxy_space", d["proxy_space"]},
          {"environments", d["environments"]}};
}

json study_summary_json(Store& s, const StudyRow& study) {
  const auto [participants, completed] = participant_counts(s, study.id);
  return {{"study", study.id},
          {"title", study.title},
          {"project", study.project},
          {"order", order_name(study.order)},
          {"created_at", iso_time(study.created_ms)},
          {"participants", participants},
          {"completed", completed}};
}

// The environment of a slider or Run in condition `c`: -1 (joint: one slider set for all) or
// a training environment (independent).
std::string environment_in(const Project& p, int e, DesignMode c) {
  if (c == DesignMode::kJoint) {
    if (e >= 0) throw InputError("body.environment: expected null in the joint condition (one slider set for all)");
    return "";
  }
  if (e < 0) {
    std::string names;
    for (const auto& n : p.environment_names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError("body.environment: expected one of the training environments (" + names +
                     ") in the independent condition");
  }
  return p.world.environments[static_cast<std::size_t>(e)]->name();
}

// Where `given` differs from the sliders the log set (`logged`, in the same order): "" when
// equal, else e.g. "train-1.road: -0.5, the logged sliders say -0.6".
std::string differs_from_log(const Project& p, const std::vector<Vector>& given, const std::vector<Vector>& logged,
                             DesignMode c) {
  for (std::size_t i = 0; i < given.size() && i < logged.size(); ++i)
    for (int k = 0; k < given[i].size(); ++k)
      if (given[i][k] != logged[i][k])
        return (c == DesignMode::kJoint ? std::string("proxy") : p.world.environments[i]->name()) + "." +
               p.features()[static_cast<std::size_t>(k)] + ": " + number_text(given[i][k]) +
               ", the logged sliders say " + number_text(logged[i][k]);
  return "";
}

json score_json(const SubmissionScore& s, const Project& p) {
  auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  return {{"nominal", num(s.nominal)},
          {"augmented", num(s.augmented)},
          {"risk_averse", num(s.risk_averse)},
          {"posterior_mean", p.weights_json(s.posterior_mean)},
          {"sampler_status", s.sampler_status}};
}

}  // namespace

std::vector<std::string> truth_warnings(const Project& p, const Vector& truth) {
  std::vector<std::string> out;
  const Box& box = p.domain().proxy_space();
  for (int k = 0; k < truth.size(); ++k) {
    const double span = box.upper[k] - box.lower[k], margin = 0.05 * span;
    const bool low = truth[k] - box.lower[k] <= margin, high = box.upper[k] - truth[k] <= margin;
    if (low || high)
      out.push_back("truth." + p.features()[static_cast<std::size_t>(k)] + " = " + number_text(truth[k]) +
                    " is on the edge of the proxy space [" + number_text(box.lower[k]) + ", " +
                    number_text(box.upper[k]) +
                    "]: the posterior mean lies inside it, so even a perfect "
                    "independent design cannot reach zero regret");
  }
  return out;
}

// --- admin --------------------------------------------------------------------------------------
json StudyService::create(const NewStudy& in) {
  const Project& p = studio_.project(in.project);
  StudyRow study;
  study.id = "s-" + new_token().substr(0, 12);
  study.title = in.title;
  study.project = p.id;
  study.truth = in.truth;
  study.order = in.order;
  study.created_ms = now_ms();
  study.consent = in.consent;
  study.instructions = in.instructions;
  json participants = studio_.store().transaction([&](Store& s) {
    insert_study(s, study, p);
    return create_participants(s, study, in.participants);
  });
  return {{"study", study.id}, {"participants", participants}, {"warnings", truth_warnings(p, study.truth)}};
}

json StudyService::list() {
  json out = json::array();
  studio_.store().read([&](Store& s) {
    for (const auto& id : study_ids(s)) {
      try {
        out.push_back(study_summary_json(s, load_study(studio_, s, id)));
      } catch (const HttpError&) {
        // A study of a project this server does not load is left out.
      }
    }
  });
  return {{"studies", out}};
}

json StudyService::detail(const std::string& id) {
  return studio_.store().read([&](Store& s) {
    StudyRow study = load_study(studio_, s, id);
    const Project& p = studio_.project(study.project);
    json d = study_summary_json(s, study);
    d["truth"] = p.weights_json(study.truth);
    d["warnings"] = truth_warnings(p, study.truth);
    d["consent"] = study.consent;
    d["instructions"] = study.instructions;
    json list = json::array();
    for (const ParticipantRow& pr : load_participants(s, study)) {
      json regret = json::object();
      for (DesignMode c : pr.order)
        if (auto sub = load_submission(s, pr.token, c)) {
          json r = {{"state", sub->regret_state}};
          if (sub->regret) r.update(*sub->regret);
          regret[mode_name(c)] = r;
        }
      list.push_back({{"id", pr.id},
                      {"index", pr.index},
                      {"link", "/study/" + pr.token},
                      {"stage", stage_name(pr.stage)},
                      {"conditions", {mode_name(pr.order[0]), mode_name(pr.order[1])}},
                      {"current", pr.stage == Stage::kCondition ? json(mode_name(pr.condition())) : json(nullptr)},
                      {"regret", regret}});
    }
    d["participants"] = list;
    return d;
  });
}

json StudyService::add_participants(const std::string& id, int count) {
  json list =
      studio_.store().transaction([&](Store& s) { return create_participants(s, load_study(studio_, s, id), count); });
  return {{"study", id}, {"participants", list}};
}

// --- what a participant sees ---------------------------------------------------------------
// Desired trajectories: ξ*_θ* per training environment, with its features, never its reward.
json StudyService::desired(const StudyRow& study, const Project& p) {
  Cache& m = *cache_;
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    auto it = m.desired.find(study.id);
    if (it != m.desired.end()) return it->second;
  }
  // One thread plans, the others wait for its result (50 participants opening their links at
  // once must not plan the same trajectories 50 times).
  std::lock_guard<std::mutex> planning(m.desired_planning);
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    auto it = m.desired.find(study.id);
    if (it != m.desired.end()) return it->second;
  }
  json out = json::array();
  for (const auto& e : p.world.environments) {
    Plan plan = e->plan(study.truth);
    out.push_back({{"environment", e->name()},
                   {"trajectory", plan.trajectory ? plan.trajectory->to_json() : json(nullptr)},
                   {"status", plan_status_name(plan.status)},
                   {"features", p.weights_json(plan.features)}});
  }
  std::lock_guard<std::mutex> lock(m.mutex);
  m.desired[study.id] = out;
  return out;
}

// Plans the participant's desired trajectories (once per study) before a request takes the
// store's lock, so planning never holds up other participants' commits.
void StudyService::warm_desired(const std::string& token) {
  std::optional<StudyRow> study = studio_.store().read([&](Store& s) -> std::optional<StudyRow> {
    try {
      return load_participant(studio_, s, token).second;
    } catch (const HttpError&) {
      return std::nullopt;  // the request itself answers 404
    }
  });
  if (study) desired(*study, studio_.project(study->project));
}

json StudyService::participant_state(Store& s, const ParticipantRow& pr, const StudyRow& study) {
  const Project& p = studio_.project(study.project);
  json questions = json::array();
  for (std::size_t q = 0; q < likert_questions().size(); ++q)
    questions.push_back({{"id", "q" + std::to_string(q + 1)}, {"text", likert_questions()[q]}});
  json state = {{"participant", pr.id},
                {"stage", stage_name(pr.stage)},
                {"conditions", {mode_name(pr.order[0]), mode_name(pr.order[1])}},
                {"current", nullptr},
                {"position", nullptr},
                {"project", project_view(p)},
                {"desired", desired(study, p)},
                {"questions", questions},
                {"consent", study.consent.empty() ? json(nullptr) : json(study.consent)},
                {"instructions", study.instructions.empty() ? json(nullptr) : json(study.instructions)}};
  if (pr.stage == Stage::kCondition) {
    const DesignMode c = pr.condition();
    state["current"] = mode_name(c);
    state["position"] = pr.current + 1;
    const auto names = p.environment_names();
    const auto proxies = replay_proxies(load_events(s, pr.token), c, names, p.features(), p.default_weights());
    if (c == DesignMode::kJoint) {
      state["proxy"] = p.weights_json(proxies[0]);
      state["runs"] = count_runs(s, pr.token, c, "");
    } else {
      json px = json::object(), runs = json::object();
      for (std::size_t e = 0; e < names.size(); ++e) {
        px[names[e]] = p.weights_json(proxies[e]);
        runs[names[e]] = count_runs(s, pr.token, c, names[e]);
      }
      state["proxies"] = px;
      state["runs"] = runs;
    }
  }
  return state;
}

const Project& StudyService::project_of(const std::string& token) {
  const std::string project =
      studio_.store().read([&](Store& s) { return load_participant(studio_, s, token).second.project; });
  return studio_.project(project);
}

void StudyService::expect_stage(const std::string& token, Stage stage, const std::string& action) {
  const ParticipantRow pr = studio_.store().read([&](Store& s) { return load_participant(studio_, s, token).first; });
  require_stage(pr, stage, action);
}

json StudyService::state(const std::string& token) {
  warm_desired(token);
  return studio_.store().read([&](Store& s) {
    auto [pr, study] = load_participant(studio_, s, token);
    return participant_state(s, pr, study);
  });
}

json StudyService::start(const std::string& token, bool consented) {
  warm_desired(token);
  return studio_.store().transaction([&](Store& s) {
    auto [pr, study] = load_participant(studio_, s, token);
    require_stage(pr, Stage::kInstructions, "start");
    if (!study.consent.empty() && !consented)
      throw InputError("body.consent: this study asks for the participant's consent: expected true");
    StudyEvent e;
    e.type = StudyEvent::Type::kStart;
    e.time_ms = now_ms();
    log_event(s, token, e, false, "");
    pr.stage = Stage::kCondition;
    pr.current = 0;
    set_stage(s, token, pr.stage, pr.current);
    return participant_state(s, pr, study);
  });
}

void StudyService::slider(const std::string& token, const SliderEvent& ev) {
  studio_.store().transaction([&](Store& s) {
    auto [pr, study] = load_participant(studio_, s, token);
    require_stage(pr, Stage::kCondition, "events");
    const Project& p = studio_.project(study.project);
    StudyEvent e;
    e.type = StudyEvent::Type::kSlider;
    e.time_ms = now_ms();
    e.condition = pr.condition();
    e.environment = environment_in(p, ev.environment, e.condition);
    e.feature = p.features()[static_cast<std::size_t>(ev.feature)];
    e.value = ev.value;
    log_event(s, token, e, true, "");
  });
}

// Plans the given weights (default: the logged sliders) outside the store's lock, then logs
// the run; the reply has trajectories and features, never a reward.
json StudyService::run(const std::string& token, const StudyRun& request) {
  Store& store = studio_.store();
  auto [pr, study, proxies] = store.read([&](Store& s) {
    auto [participant, row] = load_participant(studio_, s, token);
    require_stage(participant, Stage::kCondition, "run");
    const Project& p = studio_.project(row.project);
    return std::make_tuple(participant, row,
                           replay_proxies(load_events(s, token), participant.condition(), p.environment_names(),
                                          p.features(), p.default_weights()));
  });
  const Project& p = studio_.project(study.project);
  const DesignMode c = pr.condition();
  const std::string env = environment_in(p, request.environment, c);
  const int e = request.environment;
  Vector w = proxies[static_cast<std::size_t>(c == DesignMode::kJoint ? 0 : e)];
  // A Run plans what the sliders show: weights, when sent, must be the logged sliders (so runs,
  // reversals and proxies in the export tell one story).
  std::string weights_text;
  if (request.weights) {
    const std::string diff = differs_from_log(p, {*request.weights}, {w}, c);
    if (!diff.empty())
      throw HttpError(409, "run: the weights differ from the sliders as logged (" + diff +
                               "); send each slider change as an event first");
    weights_text = p.weights_json(w).dump();
  }
  // One environment, or (joint) all of them; a participant's reply carries no reward.
  json plans = p.plan_runs(w, env.empty() ? -1 : e, false, studio_.execution());
  const int current = pr.current;
  const int runs = store.transaction([&](Store& s) {
    const ParticipantRow now = load_participant(studio_, s, token).first;
    if (now.stage != Stage::kCondition || now.current != current)
      throw HttpError(409, "run: the condition ended while planning");
    StudyEvent ev;
    ev.type = StudyEvent::Type::kRun;
    ev.time_ms = now_ms();
    ev.condition = c;
    ev.environment = env;
    log_event(s, token, ev, true, weights_text);
    return count_runs(s, token, c, env);
  });
  json counts = plan_counts_json(plans);
  return {{"runs", runs}, {"plans", std::move(plans)}, {"plan_status", std::move(counts)}};
}

json StudyService::submit(const std::string& token, const StudySubmission& sub) {
  warm_desired(token);
  json state = studio_.store().transaction([&](Store& s) {
    auto [pr, study] = load_participant(studio_, s, token);
    require_stage(pr, Stage::kCondition, "submit");
    const Project& p = studio_.project(study.project);
    if (sub.condition != pr.condition())
      throw HttpError(409, "submit: the current condition is \"" + mode_name(pr.condition()) + "\", not \"" +
                               mode_name(sub.condition) + "\"");
    const std::size_t expected = sub.condition == DesignMode::kJoint ? 1 : p.world.environments.size();
    if (sub.proxies.size() != expected)
      throw InputError("submit: expected " + std::to_string(expected) + " proxies, got " +
                       std::to_string(sub.proxies.size()));
    // The submission is what the logged slider events produced, nothing else.
    const auto logged =
        replay_proxies(load_events(s, token), sub.condition, p.environment_names(), p.features(), p.default_weights());
    const std::string diff = differs_from_log(p, sub.proxies, logged, sub.condition);
    if (!diff.empty())
      throw HttpError(409, "submit: the proxies differ from the sliders as logged (" + diff +
                               "); send each slider change as an event first");
    ProxySet set{sub.condition, sub.proxies};
    const std::int64_t t = now_ms();
    insert_submission(s, token, sub.condition, proxies_json(set, p.environment_names(), p.features()).dump(), t);
    StudyEvent e;
    e.type = StudyEvent::Type::kSubmit;
    e.time_ms = t;
    e.condition = sub.condition;
    log_event(s, token, e, true, "");
    if (pr.current == 0)
      pr.current = 1;
    else
      pr.stage = Stage::kQuestionnaire;
    set_stage(s, token, pr.stage, pr.current);
    return participant_state(s, pr, study);
  });
  queue_scoring(token, sub.condition);
  return state;
}

json StudyService::questionnaire(const std::string& token, const std::map<DesignMode, std::array<int, 6>>& answers,
                                 const std::string& comment) {
  warm_desired(token);
  return studio_.store().transaction([&](Store& s) {
    auto [pr, study] = load_participant(studio_, s, token);
    require_stage(pr, Stage::kQuestionnaire, "questionnaire");
    for (DesignMode c : pr.order) {
      auto it = answers.find(c);
      if (it == answers.end()) throw InputError("body.answers." + mode_name(c) + ": missing required field");
      for (int q : it->second)
        if (q < 1 || q > 7) throw InputError("body.answers." + mode_name(c) + ": expected answers from 1 to 7");
      insert_answers(s, token, c, it->second);
    }
    if (!comment.empty()) insert_comment(s, token, comment);
    StudyEvent e;
    e.type = StudyEvent::Type::kQuestionnaire;
    e.time_ms = now_ms();
    log_event(s, token, e, false, "");
    pr.stage = Stage::kDone;
    set_stage(s, token, pr.stage, pr.current);
    return participant_state(s, pr, study);
  });
}

// --- scoring ----------------------------------------------------------------------------------
std::shared_ptr<const EnvironmentSet> StudyService::test_environments(const Project& p) {
  std::lock_guard<std::mutex> lock(cache_->mutex);
  auto& slot = cache_->tests[p.id];
  if (!slot) {
    auto set = std::make_shared<EnvironmentSet>();
    Rng rng(p.study.seed);
    for (int t = 0; t < p.study.test_count; ++t)
      set->push_back(p.domain().random_environment(rng, "test-" + std::to_string(t + 1)));
    slot = set;
  }
  return slot;
}

// Queues the regret of one submission on the Studio's scoring worker (designers' Combines have
// their own); the result is written to the submission's row.
void StudyService::queue_scoring(const std::string& token, DesignMode c) {
  studio_.scoring_jobs().start(
      [this, token, c](JobProgress& progress) -> json {
        Store& store = studio_.store();
        auto [study, proxies_text] = store.read([&](Store& s) {
          StudyRow row = load_participant(studio_, s, token).second;
          auto sub = load_submission(s, token, c);
          if (!sub) throw InputError("scoring: submission missing");
          return std::make_pair(row, sub->proxies);
        });
        auto set_state = [&](const std::string& state, const json& regret) {
          store.transaction([&](Store& s) { set_regret(s, token, c, state, regret); });
        };
        try {
          set_state("running", nullptr);
          const Project& p = studio_.project(study.project);
          progress.set(0.05, "proxy tables");
          auto tables = studio_.tables(p);
          auto tests = test_environments(p);
          const ProxySet ps = parse_proxies(json::parse(proxies_text), "stored submission", p.environment_names(),
                                            p.features(), p.domain().proxy_space());
          ScoringSetup setup;
          setup.domain = &p.domain();
          setup.training = &p.world.environments;
          setup.tables = tables.get();
          setup.tests = tests.get();
          setup.beta = p.inference.beta;
          setup.sampler = p.inference.sampler;
          setup.risk = p.inference.risk;
          // One thread: scoring is never urgent, and the other cores serve participants' Runs.
          setup.execution = {1, false};
          progress.set(0.2, "inference and regret");
          const SubmissionScore score = score_submission(setup, study.truth, c, ps.proxies);
          set_state("done", score_json(score, p));
          return json::object();
        } catch (const std::exception& e) {
          set_state("failed", json{{"error", e.what()}});
          throw;
        }
      },
      "study:" + token + ":" + mode_name(c));  // one scoring per submission
}

void StudyService::resume_scoring() {
  for (const auto& [token, c] : studio_.store().read([](Store& s) { return unscored_submissions(s); }))
    queue_scoring(token, c);
}

}  // namespace ird::studio
