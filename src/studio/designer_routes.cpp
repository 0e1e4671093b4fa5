// The designer's routes: each parses its request, calls the DesignerService and replies.
#include <charconv>

#include "http.hpp"
#include "ird/io/formats.hpp"
#include "ird/studio/designer.hpp"

namespace ird::studio {

namespace {
// The query parameter `wait` of GET /api/jobs/{id}: seconds from 0 to 5 (a waiting request holds
// one of the server's workers, so the wait is short; a client asks again).
double job_wait_seconds(const std::string& text) {
  double x = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, x);
  if (text.empty() || r.ec != std::errc() || r.ptr != end || !(x >= 0 && x <= 5))
    throw InputError("query parameter wait: expected a number of seconds from 0 to 5, got \"" + text.substr(0, 200) +
                     "\"");
  return x;
}
}  // namespace

void add_designer_routes(httplib::Server& http, Studio& studio) {
  DesignerService& d = studio.designer();
  using Req = const httplib::Request&;
  using Res = httplib::Response&;

  // Projects ------------------------------------------------------------------------------
  http.Get("/api/projects", [&d](Req, Res res) { send_json(res, d.projects()); });
  http.Get(R"(/api/projects/([^/]+))",
           [&studio](Req req, Res res) { send_json(res, studio.project(req.matches[1]).detail_json()); });

  // The goal: {"weights"} planned in every training environment, no session.
  http.Post(R"(/api/projects/([^/]+)/plan)", [&d, &studio](Req req, Res res) {
    const std::string id = req.matches[1];
    const Project& p = studio.project(id);
    const json body = read_body(req, R"({"weights": {feature: number}})");
    ObjectReader r(body, "body");
    const Vector w = p.weights(r.required("weights"), r.path("weights"));
    r.finish();
    send_json(res, d.plan_goal(id, w));
  });

  // Sessions ------------------------------------------------------------------------------
  http.Post("/api/sessions", [&d](Req req, Res res) {
    const json body = read_body(req, R"({"project": id})");
    ObjectReader r(body, "body");
    const std::string project = r.string("project");
    r.finish();
    send_json(res, d.create_session(project), 201);
  });
  http.Get(R"(/api/sessions/([^/]+))", [&d](Req req, Res res) { send_json(res, d.session_state(req.matches[1])); });

  // A slider change: stored and logged in one transaction, then "ok".
  http.Post(R"(/api/sessions/([^/]+)/events)", [&d](Req req, Res res) {
    const std::string id = req.matches[1];
    const json body = read_body(req, R"({"type": "slider", "environment": name or null, "feature", "value"})");
    d.slider(id, parse_slider_event(d.project_of(id), body, "body"));
    send_json(res, {{"ok", true}});
  });

  // Run: {"environment": name or null (joint), "weights" (optional)}.
  http.Post(R"(/api/sessions/([^/]+)/run)", [&d](Req req, Res res) {
    const std::string id = req.matches[1];
    const json body = read_body(req, R"({"environment": name or null, "weights" (optional)})");
    const Project& p = d.project_of(id);
    ObjectReader r(body, "body");
    const int e = p.environment_field(r);
    std::optional<Vector> weights;
    if (const json* w = r.optional("weights")) weights = p.weights(*w, r.path("weights"));
    r.finish();
    send_json(res, d.run(id, e, weights));
  });

  // Combine: {"mode": "independent" | "joint"} (joint: IRD-augmented), as a background job.
  http.Post(R"(/api/sessions/([^/]+)/combine)", [&d](Req req, Res res) {
    const std::string id = req.matches[1];
    const json body = read_body(req, R"({"mode": "independent" or "joint"})");
    ObjectReader r(body, "body");
    const DesignMode mode = parse_mode(r.string("mode"), r.path("mode"));
    r.finish();
    send_json(res, {{"job", d.combine(id, mode)}}, 202);
  });

  // A job's state; ?wait=S (seconds, 0 to 5) answers once the job is done or failed, or after S.
  http.Get(R"(/api/jobs/([^/]+))", [&studio](Req req, Res res) {
    double wait = 0;
    if (req.has_param("wait")) wait = job_wait_seconds(req.get_param_value("wait"));
    auto status = studio.jobs().status_text(req.matches[1], wait);
    if (!status) throw HttpError(404, "job: no job \"" + std::string(req.matches[1]).substr(0, 200) + "\"");
    send_json_text(res, std::move(*status));
  });

  http.Get(R"(/api/sessions/([^/]+)/export)",
           [&d](Req req, Res res) { send_json(res, d.export_session(req.matches[1])); });
  http.Post(R"(/api/sessions/([^/]+)/import)", [&d](Req req, Res res) {
    const std::string id = req.matches[1];
    send_json(res, d.import(id, read_body(req, "(an ird.weights, ird.proxies or ird.posterior file)"), "body"));
  });
}

}  // namespace ird::studio
