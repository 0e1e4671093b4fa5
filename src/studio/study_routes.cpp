// Study mode's routes: each parses its request, calls the StudyService and replies. Admin
// routes check the token themselves as well as in the Studio's pre-routing check.
#include "http.hpp"
#include "ird/io/formats.hpp"
#include "ird/studio/study.hpp"
#include "ird/studio/study_analysis.hpp"

namespace ird::studio {

namespace {

constexpr int kMaxParticipantsPerRequest = 1000;  // the admin page offers 1..1000
constexpr std::size_t kMaxTitle = 200;
constexpr std::size_t kMaxText = 20000;    // consent and instructions: a few pages
constexpr std::size_t kMaxComment = 5000;  // a participant's comment

// An optional text field of at most `max` characters ("" when absent).
std::string text_field(ObjectReader& r, const std::string& key, std::size_t max) {
  const std::string t = r.string(key, "");
  if (t.size() > max) throw InputError(r.path(key) + ": expected at most " + std::to_string(max) + " characters");
  return t;
}

}  // namespace

void add_study_routes(httplib::Server& http, Studio& studio) {
  StudyService& service = studio.study();
  using Req = const httplib::Request&;
  using Res = httplib::Response&;
  auto admin = [&studio](Req req) { studio.require_admin(req.get_header_value("Authorization")); };

  // Admin ---------------------------------------------------------------------------------
  http.Post("/api/admin/studies", [&, admin](Req req, Res res) {
    admin(req);
    const json body =
        read_body(req, R"({"title", "project", "truth", "order", "participants", "consent", "instructions"})");
    ObjectReader r(body, "body");
    NewStudy in;
    in.title = r.string("title");
    if (in.title.empty() || in.title.size() > kMaxTitle)
      throw InputError("body.title: expected 1 to " + std::to_string(kMaxTitle) + " characters");
    in.project = r.string("project");
    const Project* p = nullptr;
    for (const auto& q : studio.projects())
      if (q->id == in.project) p = q.get();
    if (!p) throw InputError("body.project: no project \"" + in.project.substr(0, 200) + "\"");
    in.truth = p->weights(r.required("truth"), r.path("truth"));
    in.order = parse_order(r.string("order"), r.path("order"));
    in.participants = static_cast<int>(r.integer("participants", 0, 0, kMaxParticipantsPerRequest));
    in.consent = text_field(r, "consent", kMaxText);
    in.instructions = text_field(r, "instructions", kMaxText);
    r.finish();
    send_json(res, service.create(in), 201);
  });

  http.Get("/api/admin/studies", [&, admin](Req req, Res res) {
    admin(req);
    send_json(res, service.list());
  });

  http.Get(R"(/api/admin/studies/([^/]+))", [&, admin](Req req, Res res) {
    admin(req);
    send_json(res, service.detail(req.matches[1]));
  });

  http.Post(R"(/api/admin/studies/([^/]+)/participants)", [&, admin](Req req, Res res) {
    admin(req);
    const json body = read_body(req, R"({"count": number of participants})");
    ObjectReader r(body, "body");
    const int count = static_cast<int>(r.integer("count", 1, kMaxParticipantsPerRequest));
    r.finish();
    send_json(res, service.add_participants(req.matches[1], count), 201);
  });

  http.Get(R"(/api/admin/studies/([^/]+)/export)", [&, admin](Req req, Res res) {
    admin(req);
    const std::string format = req.has_param("format") ? req.get_param_value("format") : "json";
    if (format != "csv" && format != "json")
      throw InputError("format: expected \"csv\" or \"json\", got \"" + format.substr(0, 200) + "\"");
    for (const auto& [key, value] : req.params)
      if (key != "format")
        throw InputError("query: unknown parameter \"" + key.substr(0, 200) + "\" (expected format)");
    const StudyExport x = service.export_study(req.matches[1]);
    const Project& p = studio.project(x.project);
    if (format == "csv") {
      res.status = 200;
      res.set_header("Content-Disposition", "attachment; filename=\"study-" + x.id + ".csv\"");
      res.set_content(export_csv(x.rows, p.environment_names(), p.features()), "text/csv; charset=utf-8");
      return;
    }
    json rows = json::array();
    for (const auto& row : x.rows) rows.push_back(export_row_json(row));
    send_json(res, {{"format", "ird.study_export"},
                    {"study",
                     {{"id", x.id},
                      {"title", x.title},
                      {"project", x.project},
                      {"order", order_name(x.order)},
                      {"truth", x.truth}}},
                    {"environments", p.environment_names()},
                    {"features", p.features()},
                    {"rows", rows}});
  });

  // The analysis of the complete participants by the library code of `ird analyze`
  // (docs/analysis.md): a row per participant and condition, the ird.analysis document, the
  // figures; and the report. No query parameters.
  auto no_params = [](Req req) {
    for (const auto& [key, value] : req.params)
      throw InputError("query: unknown parameter \"" + key.substr(0, 200) + "\" (this route takes none)");
  };
  http.Get(R"(/api/admin/studies/([^/]+)/analysis)", [&, admin, no_params](Req req, Res res) {
    admin(req);
    no_params(req);
    const StudyExport x = service.export_study(req.matches[1]);
    send_json(res, study_analysis_reply(x, studio.project(x.project)));
  });

  http.Get(R"(/api/admin/studies/([^/]+)/report)", [&, admin, no_params](Req req, Res res) {
    admin(req);
    no_params(req);
    const StudyExport x = service.export_study(req.matches[1]);
    const std::string html = study_report_html(x, studio.project(x.project));
    res.status = 200;
    res.set_header("Content-Disposition", "attachment; filename=\"analysis-" + x.id + ".html\"");
    res.set_content(html, "text/html; charset=utf-8");
  });

  // Participant ---------------------------------------------------------------------------
  http.Get(R"(/api/study/([^/]+))", [&](Req req, Res res) { send_json(res, service.state(req.matches[1])); });

  http.Post(R"(/api/study/([^/]+)/start)", [&](Req req, Res res) {
    const std::string token = req.matches[1];
    service.expect_stage(token, Stage::kInstructions, "start");
    bool consented = false;  // an empty body, {} or {"consent": true}
    if (!req.body.empty()) {
      const json body = read_body(req, R"({"consent": true or false})");
      ObjectReader r(body, "body");
      consented = r.boolean("consent", false);
      r.finish();
    }
    send_json(res, service.start(token, consented));
  });

  // A slider change of the current condition: logged and committed, then "ok".
  http.Post(R"(/api/study/([^/]+)/events)", [&](Req req, Res res) {
    const std::string token = req.matches[1];
    service.expect_stage(token, Stage::kCondition, "events");
    const json body = read_body(req, R"({"type": "slider", "environment": name or null, "feature", "value"})");
    service.slider(token, parse_slider_event(service.project_of(token), body, "body"));
    send_json(res, {{"ok", true}});
  });

  // Run: {"environment": name (independent) or null (joint), "weights" (optional)}.
  http.Post(R"(/api/study/([^/]+)/run)", [&](Req req, Res res) {
    const std::string token = req.matches[1];
    service.expect_stage(token, Stage::kCondition, "run");
    const json body = read_body(req, R"({"environment": name or null, "weights" (optional)})");
    const Project& p = service.project_of(token);
    ObjectReader r(body, "body");
    StudyRun run;
    run.environment = p.environment_field(r);
    if (const json* w = r.optional("weights")) run.weights = p.weights(*w, r.path("weights"));
    r.finish();
    send_json(res, service.run(token, run));
  });

  // Submit: {"condition", "proxies": {environment: weights}} or {"condition", "proxy"} (joint).
  http.Post(R"(/api/study/([^/]+)/submit)", [&](Req req, Res res) {
    const std::string token = req.matches[1];
    service.expect_stage(token, Stage::kCondition, "submit");
    const json body = read_body(
        req, R"({"condition", "proxies": {environment: weights}} or {"condition": "joint", "proxy": weights})");
    const Project& p = service.project_of(token);
    ObjectReader r(body, "body");
    StudySubmission sub;
    sub.condition = parse_mode(r.string("condition"), r.path("condition"));
    if (sub.condition == DesignMode::kJoint) {
      sub.proxies.push_back(p.weights(r.required("proxy"), r.path("proxy")));
    } else {
      const json& px = r.required("proxies");
      if (!px.is_object()) throw InputError(r.path("proxies") + ": expected an object {environment: weights}");
      for (const auto& [name, w] : px.items())
        if (p.environment_index(name) < 0)
          throw InputError(r.path("proxies") + ": no environment \"" + name.substr(0, 200) + "\" in project " + p.id);
      for (const auto& name : p.environment_names()) {
        if (!px.contains(name)) throw InputError(r.path("proxies") + ": missing environment \"" + name + "\"");
        sub.proxies.push_back(p.weights(px.at(name), r.path("proxies") + "." + name));
      }
    }
    r.finish();
    send_json(res, service.submit(token, sub));
  });

  // Questionnaire: {"answers": {"independent": {"q1".."q6"}, "joint": {...}}}, integers 1..7.
  http.Post(R"(/api/study/([^/]+)/questionnaire)", [&](Req req, Res res) {
    const std::string token = req.matches[1];
    service.expect_stage(token, Stage::kQuestionnaire, "questionnaire");
    const json body = read_body(req, R"({"answers": {"independent": {"q1".."q6"}, "joint": {"q1".."q6"}}, "comment"})");
    ObjectReader r(body, "body");
    ObjectReader a(r.required("answers"), r.path("answers"));
    std::map<DesignMode, std::array<int, 6>> answers;
    for (DesignMode c : {DesignMode::kIndependent, DesignMode::kJoint}) {
      ObjectReader one(a.required(mode_name(c)), a.path(mode_name(c)));
      auto& q = answers[c];
      for (int i = 0; i < 6; ++i)
        q[static_cast<std::size_t>(i)] = static_cast<int>(one.integer("q" + std::to_string(i + 1), 1, 7));
      one.finish();
    }
    a.finish();
    const std::string comment = text_field(r, "comment", kMaxComment);
    r.finish();
    send_json(res, service.questionnaire(token, answers, comment));
  });

  // A restarted server finishes the scoring a stopped one left pending or running.
  service.resume_scoring();
}

}  // namespace ird::studio
