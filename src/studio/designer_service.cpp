// The designer's service: what each designer request does, on top of the storage
// (designer_store.hpp) and the library's Combine pipeline (ird/studies/combine.hpp).
#include "ird/studio/designer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "designer_store.hpp"
#include "ird/core/parallel.hpp"
#include "ird/io/formats.hpp"
#include "ird/studio/server.hpp"

namespace ird::studio {

namespace {

json session_json(const SessionRow& s) {
  const Project& p = *s.project;
  json proxies = json::object(), runs = json::object();
  for (std::size_t e = 0; e < s.proxies.size(); ++e) {
    const std::string& name = p.world.environments[e]->name();
    proxies[name] = p.weights_json(s.proxies[e]);
    runs[name] = s.runs[e];
  }
  return {{"session", s.id}, {"project", p.id},           {"proxies", proxies}, {"joint", p.weights_json(s.joint)},
          {"runs", runs},    {"joint_runs", s.joint_runs}};
}

json plan_json(const Project& p, const Plan& plan) {
  return {{"trajectory", plan.trajectory ? plan.trajectory->to_json() : json(nullptr)},
          {"features", p.weights_json(plan.features)},
          {"status", plan_status_name(plan.status)},
          {"message", plan.message}};
}

// Per-feature histogram of posterior draws over the proxy space (20 equal bins).
json marginals_json(const Project& p, const PosteriorSamples& post) {
  const Box& box = p.domain().proxy_space();
  const Vector mean = post.mean(), sd = post.sd();
  const int bins = 20;
  json out = json::array();
  for (int k = 0; k < p.domain().num_features(); ++k) {
    std::vector<double> edges(bins + 1);
    std::vector<long> counts(bins, 0);
    const double lo = box.lower[k], hi = box.upper[k], width = (hi - lo) / bins;
    for (int b = 0; b <= bins; ++b) edges[static_cast<std::size_t>(b)] = lo + b * width;
    for (Eigen::Index i = 0; i < post.draws.rows(); ++i) {
      const int b = std::clamp(static_cast<int>(std::floor((post.draws(i, k) - lo) / width)), 0, bins - 1);
      ++counts[static_cast<std::size_t>(b)];
    }
    out.push_back({{"feature", p.features()[static_cast<std::size_t>(k)]},
                   {"mean", mean[k]},
                   {"sd", sd[k]},
                   {"histogram", {{"edges", edges}, {"counts", counts}}}});
  }
  return out;
}

}  // namespace

json DesignerService::projects() const {
  json list = json::array();
  for (const auto& p : studio_.projects()) list.push_back(p->summary_json());
  return {{"projects", list}};
}

json DesignerService::plan_goal(const std::string& project, const Vector& weights) const {
  json plans = studio_.project(project).plan_runs(weights, -1, false, studio_.execution());
  json counts = plan_counts_json(plans);
  return {{"plans", std::move(plans)}, {"plan_status", std::move(counts)}};
}

json DesignerService::create_session(const std::string& project) {
  const Project& p = studio_.project(project);
  const std::string id = new_token();
  return studio_.store().transaction([&](Store& s) {
    insert_session(s, id, p);
    return session_json(load_session(studio_, s, id));
  });
}

json DesignerService::session_state(const std::string& id) {
  return studio_.store().read([&](Store& s) { return session_json(load_session(studio_, s, id)); });
}

const Project& DesignerService::project_of(const std::string& id) {
  return *studio_.store().read([&](Store& s) { return load_session(studio_, s, id); }).project;
}

void DesignerService::slider(const std::string& id, const SliderEvent& ev) {
  studio_.store().transaction([&](Store& s) {
    SessionRow session = load_session(studio_, s, id);
    const Project& p = *session.project;
    Vector& w = ev.environment < 0 ? session.joint : session.proxies[static_cast<std::size_t>(ev.environment)];
    w[ev.feature] = ev.value;
    save_slider(s, session, ev.environment, w);
    log_session_event(s, id, "slider",
                      ev.environment < 0 ? "" : p.world.environments[static_cast<std::size_t>(ev.environment)]->name(),
                      p.features()[static_cast<std::size_t>(ev.feature)], ev.value, "");
  });
}

json DesignerService::run(const std::string& id, int e, const std::optional<Vector>& weights) {
  Store& store = studio_.store();
  SessionRow session = store.read([&](Store& s) { return load_session(studio_, s, id); });
  const Project& p = *session.project;
  const Vector w = weights ? *weights : e < 0 ? session.joint : session.proxies[static_cast<std::size_t>(e)];
  // Plan outside the store's lock (an arm plan takes milliseconds to tens of them).
  json plans = p.plan_runs(w, e, true, studio_.execution());
  const int runs = store.transaction([&](Store& s) {
    SessionRow now = load_session(studio_, s, id);
    const int n = count_run(s, now, e, w);
    log_session_event(s, id, "run", e < 0 ? "" : p.world.environments[static_cast<std::size_t>(e)]->name(), "", 0,
                      p.weights_json(w).dump());
    return n;
  });
  json counts = plan_counts_json(plans);
  return {{"runs", runs}, {"plans", std::move(plans)}, {"plan_status", std::move(counts)}};
}

std::string DesignerService::combine(const std::string& id, DesignMode mode) {
  SessionRow session = studio_.store().read([&](Store& s) { return load_session(studio_, s, id); });
  std::vector<Vector> proxies = mode == DesignMode::kIndependent ? session.proxies : std::vector<Vector>{session.joint};
  const Project* p = session.project;
  Studio* studio = &studio_;
  return studio_.jobs().start(
      [studio, p, id, mode, proxies](JobProgress& progress) {
        // 1. The project's proxy tables (built once, shared by every session). The build
        //    reports no progress of its own; the stage says how long it has run.
        const auto t0 = std::chrono::steady_clock::now();
        while (!studio->tables_ready_within(*p, 0.25)) {
          const long waited =
              static_cast<long>(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          progress.set(0.02, "building the project's proxy tables (once per project; " +
                                 std::to_string(p->inference.proxies) + " proxies, " + std::to_string(waited) +
                                 " s so far)");
        }
        auto tables = studio->tables(*p);
        // 2. The posterior, by the library's Combine pipeline (the same as study scoring).
        progress.set(0.4, "sampling the posterior");
        CombineSetup setup;
        setup.domain = &p->domain();
        setup.training = &p->world.environments;
        setup.tables = tables.get();
        setup.beta = p->inference.beta;
        setup.sampler = p->inference.sampler;
        setup.risk = p->inference.risk;
        setup.execution = studio->execution();
        const Combined combined = combine_proxies(setup, proxies, mode);
        json posterior = posterior_json(combined.posterior, mode, p->inference.beta, p->features());
        // 3. Plans under the posterior mean and risk-averse plans in the held-out previews: two
        //    plans per preview, planned at once on the studio's pool when the domain's planner
        //    allows it (each plan is the same whatever the threads), then listed in order.
        progress.set(0.7, "planning previews");
        const std::size_t n = p->previews.size();
        std::vector<Plan> planned(2 * n);
        bool concurrent = true;
        for (const auto& e : p->previews) concurrent = concurrent && e->concurrent_planning();
        parallel_for(static_cast<int>(2 * n), concurrent ? studio->execution() : studio->execution().serial(),
                     [&](int k) {
                       const Environment& env = *p->previews[static_cast<std::size_t>(k / 2)];
                       planned[static_cast<std::size_t>(k)] =
                           k % 2 == 0 ? combined.plan_mean(env) : combined.plan_risk_averse(env);
                     });
        json previews = json::array();
        PlanCounts preview_counts;
        for (std::size_t i = 0; i < n; ++i) {
          const Environment& env = *p->previews[i];
          const Plan& with_mean = planned[2 * i];
          const Plan& risk_averse = planned[2 * i + 1];
          preview_counts.add(with_mean.status);
          preview_counts.add(risk_averse.status);
          previews.push_back({{"environment", env.name()},
                              {"layout", env.to_json()},
                              {"mean", plan_json(*p, with_mean)},
                              {"risk_averse", plan_json(*p, risk_averse)}});
        }
        // How the planner fared: the proxy tables per training environment, the previews.
        json table_status = json::object();
        for (const auto& t : *tables) table_status[t.environment] = t.plan_counts.to_json();
        json plan_status = {{"proxy_tables", table_status}, {"previews", preview_counts.to_json()}};
        const std::string packed = pack_posterior(posterior.dump());
        studio->store().transaction([&](Store& s) { save_posterior(s, id, packed); });
        // The reply leaves out the draws (the bulk of the document; export has them).
        json brief = posterior;
        brief["draw_count"] = brief.contains("draws") ? brief["draws"].size() : 0;
        brief.erase("draws");
        return json{{"posterior", brief},
                    {"marginals", marginals_json(*p, combined.posterior.posterior)},
                    {"previews", previews},
                    {"plan_status", plan_status}};
      },
      id);
}

json DesignerService::export_session(const std::string& id) {
  std::string stored;
  SessionRow s = studio_.store().read([&](Store& st) {
    SessionRow row = load_session(studio_, st, id);
    stored = load_posterior(st, id);
    return row;
  });
  const Project& p = *s.project;
  json out = json::object();
  if (!stored.empty()) {
    json posterior = json::parse(stored);
    PosteriorFile f = parse_posterior(posterior, "stored posterior", p.features(), p.domain().proxy_space());
    out["weights"] = weights_json(f.posterior.mean(), p.features());
    out["posterior"] = posterior;
  }
  out["proxies"] = proxies_json({DesignMode::kIndependent, s.proxies}, p.environment_names(), p.features());
  out["joint"] = proxies_json({DesignMode::kJoint, {s.joint}}, p.environment_names(), p.features());
  return out;
}

json DesignerService::import(const std::string& id, const json& body, const std::string& where) {
  return studio_.store().transaction([&](Store& s) {
    SessionRow session = load_session(studio_, s, id);
    const Project& p = *session.project;
    const Box& box = p.domain().proxy_space();
    const json* format = body.is_object() && body.contains("format") ? &body["format"] : nullptr;
    const std::string f = format && format->is_string() ? format->get<std::string>() : "";
    if (f == "ird.posterior") {
      parse_posterior(body, where, p.features(), box);
      save_posterior(s, id, pack_posterior(body.dump()));
    } else if (f == "ird.weights") {
      session.joint = parse_weights(body, where, p.features(), box);
      save_proxies(s, session);
    } else if (f == "ird.proxies") {
      ProxySet set = parse_proxies(body, where, p.environment_names(), p.features(), box);
      if (set.mode == DesignMode::kIndependent)
        session.proxies = set.proxies;
      else
        session.joint = set.proxies.at(0);
      save_proxies(s, session);
    } else {
      throw InputError(where + ".format: expected \"ird.posterior\", \"ird.weights\" or \"ird.proxies\"");
    }
    log_session_event(s, id, "import", "", "", 0, "");
    return session_json(load_session(studio_, s, id));
  });
}

}  // namespace ird::studio
