// API tests of the studio's designer routes and admin auth, in process: a Studio on port 0 in
// a thread, driven by httplib::Client. Bad input of every kind must get a JSON error with the
// right status; sessions must survive a restart on the same database; a Run must equal
// `ird plan` for the same weights (two paths agreeing).
#include <gtest/gtest.h>

#include "studio_fixture.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sqlite3.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using ird::json;
using namespace ird::testing;

namespace {

TEST(StudioProjects, ListAndDetail) {
  TempDir tmp;
  Server s((tmp.path / "db").string(), {kData + "/examples/studio/grid.json", kData + "/examples/studio/arm.json"});
  Reply r = get(s.client(), "/api/projects");
  ASSERT_EQ(r.status, 200) << r.raw;
  ASSERT_EQ(r.body["projects"].size(), 2u);
  const json& g = r.body["projects"][0];
  EXPECT_EQ(g["id"], "grid");
  EXPECT_EQ(g["kind"], "grid");
  EXPECT_EQ(g["features"], json::parse(R"(["road","grass","sand","water","lava"])"));
  EXPECT_EQ(g["proxy_space"]["lo"]["road"], -1.0);
  EXPECT_EQ(g["proxy_space"]["hi"]["lava"], -0.05);
  EXPECT_EQ(g["environments"].size(), 5u);
  EXPECT_EQ(g["terrains"][0], json({{"name", "road"}, {"letter", "r"}}));
  EXPECT_FALSE(r.body["projects"][1].contains("terrains"));
  EXPECT_TRUE(g["environments"][0].is_string());
  EXPECT_EQ(r.body["projects"][1]["kind"], "arm");

  Reply d = get(s.client(), "/api/projects/grid");
  ASSERT_EQ(d.status, 200) << d.raw;
  ASSERT_EQ(d.body["environments"].size(), 5u);
  EXPECT_TRUE(d.body["environments"][0]["layout"].contains("rows"));
  EXPECT_EQ(d.body["previews"].size(), 3u);
  EXPECT_TRUE(d.body["previews"][0].contains("layout"));
  expect_error(get(s.client(), "/api/projects/nope"), 404, "nope");
  expect_error(get(s.client(), "/api/nothing-here"), 404);
}

TEST(StudioSessions, CreateAndBadInput) {
  TempDir tmp;
  Server s((tmp.path / "db").string());
  auto& c = s.client();
  Reply r = post(c, "/api/sessions", json{{"project", "grid"}});
  ASSERT_EQ(r.status, 201) << r.raw;
  const std::string id = r.body["session"];
  EXPECT_EQ(id.size(), 32u);
  EXPECT_EQ(r.body["project"], "grid");
  EXPECT_EQ(r.body["proxies"].size(), 5u);
  EXPECT_EQ(r.body["runs"]["train-1"], 0);
  EXPECT_EQ(r.body["joint_runs"], 0);
  EXPECT_EQ(r.body["joint"]["road"], -0.525);  // the middle of the proxy space
  EXPECT_EQ(get(c, "/api/sessions/" + id).body, r.body);

  expect_error(post(c, "/api/sessions", std::string("{\"project\": ")), 400, "malformed JSON");
  expect_error(post(c, "/api/sessions", std::string("")), 400);
  expect_error(post(c, "/api/sessions", std::string("[1, 2]")), 400, "object");
  expect_error(post(c, "/api/sessions", std::string(R"({"project": "grid", "project": "arm"})")), 400, "duplicate");
  expect_error(post(c, "/api/sessions", json{{"project", 5}}), 400, "project");
  expect_error(post(c, "/api/sessions", json{{"project", "grid"}, {"extra", 1}}), 400, "extra");
  expect_error(post(c, "/api/sessions", json{{"project", "nope"}}), 404, "nope");
  expect_error(post(c, "/api/sessions", json::object()), 400, "project");
  // Bodies over the bound never reach the handler.
  expect_error(post(c, "/api/sessions", std::string((8 << 20) + 1, ' ')), 413, "too large");
  // A body just under the bound is read (and refused for what it is).
  expect_error(post(c, "/api/sessions", std::string((8 << 20) - 1, ' ')), 400, "malformed");
  expect_error(get(c, "/api/sessions/0123456789abcdef0123456789abcdef"), 404, "session");
}

TEST(StudioEvents, SliderUpdatesTheProxyAndBadInputIsRefused) {
  TempDir tmp;
  Server s((tmp.path / "db").string());
  auto& c = s.client();
  const std::string id = new_session(c);
  const std::string path = "/api/sessions/" + id + "/events";
  auto event = [](json env, json feature, json value) {
    return json{{"type", "slider"}, {"environment", env}, {"feature", feature}, {"value", value}};
  };
  Reply ok = post(c, path, event("train-2", "sand", -0.3));
  ASSERT_EQ(ok.status, 200) << ok.raw;
  EXPECT_EQ(ok.body, json({{"ok", true}}));
  ASSERT_EQ(post(c, path, event(nullptr, "lava", -0.9)).status, 200);
  json state = get(c, "/api/sessions/" + id).body;
  EXPECT_EQ(state["proxies"]["train-2"]["sand"], -0.3);
  EXPECT_EQ(state["proxies"]["train-1"]["sand"], -0.525);
  EXPECT_EQ(state["joint"]["lava"], -0.9);

  expect_error(post(c, path, event("train-9", "sand", -0.3)), 400, "train-9");
  expect_error(post(c, path, event(3, "sand", -0.3)), 400, "environment");
  expect_error(post(c, path, event("train-1", "mud", -0.3)), 400, "mud");
  expect_error(post(c, path, event("train-1", "sand", "NaN")), 400, "value");
  expect_error(post(c, path, event("train-1", "sand", "-0.3")), 400, "value");
  expect_error(
      post(c, path, std::string(R"({"type": "slider", "environment": null, "feature": "sand", "value": 1e999})")), 400,
      "value");
  expect_error(
      post(c, path, std::string(R"({"type": "slider", "environment": null, "feature": "sand", "value": NaN})")), 400,
      "malformed");
  expect_error(post(c, path, event("train-1", "sand", 0.5)), 400, "proxy space");
  expect_error(post(c, path, event("train-1", "sand", -1.01)), 400, "proxy space");
  expect_error(post(c, path, json{{"type", "drag"}, {"environment", nullptr}, {"feature", "sand"}, {"value", -0.3}}),
               400, "type");
  expect_error(post(c, path, json{{"type", "slider"}, {"feature", "sand"}, {"value", -0.3}}), 400, "environment");
  expect_error(post(c, "/api/sessions/nope/events", event("train-1", "sand", -0.3)), 404, "session");
  // Nothing was changed by the refused events.
  EXPECT_EQ(get(c, "/api/sessions/" + id).body, state);
}

TEST(StudioRun, CountsRunsAndEqualsIrdPlan) {
  TempDir tmp;
  Server s((tmp.path / "db").string());
  auto& c = s.client();
  const std::string id = new_session(c);
  const json w = grid_weights(-0.1, -0.35, -0.5, -0.7, -0.95);
  Reply one = post(c, "/api/sessions/" + id + "/run", json{{"environment", "train-3"}, {"weights", w}});
  ASSERT_EQ(one.status, 200) << one.raw;
  EXPECT_EQ(one.body["runs"], 1);
  ASSERT_EQ(one.body["plans"].size(), 1u);
  EXPECT_EQ(one.body["plans"][0]["environment"], "train-3");
  EXPECT_EQ(post(c, "/api/sessions/" + id + "/run", json{{"environment", "train-3"}, {"weights", w}}).body["runs"], 2);
  Reply joint = post(c, "/api/sessions/" + id + "/run", json{{"environment", nullptr}, {"weights", w}});
  ASSERT_EQ(joint.status, 200) << joint.raw;
  EXPECT_EQ(joint.body["runs"], 1);
  ASSERT_EQ(joint.body["plans"].size(), 5u);
  json state = get(c, "/api/sessions/" + id).body;
  EXPECT_EQ(state["runs"]["train-3"], 2);
  EXPECT_EQ(state["runs"]["train-1"], 0);
  EXPECT_EQ(state["joint_runs"], 1);
  EXPECT_EQ(state["proxies"]["train-3"], w);  // a run keeps its weights as the panel's proxy
  EXPECT_EQ(state["joint"], w);

  // The same weights through `ird plan`: identical trajectories, features and rewards.
  const fs::path wfile = tmp.path / "w.json", out = tmp.path / "plans.json";
  std::ofstream(wfile) << json{{"format", "ird.weights"}, {"weights", w}}.dump();
  const std::string cmd = std::string(IRD_CLI) + " plan -w " + kData + "/examples/grid/train5.json --weights " +
                          wfile.string() + " -o " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  json cli = json::parse(slurp(out));
  ASSERT_EQ(cli["plans"].size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const json& a = joint.body["plans"][i];
    const json& b = cli["plans"][i];
    EXPECT_EQ(a["environment"], b["environment"]);
    EXPECT_EQ(a["trajectory"], b["trajectory"]) << i;
    EXPECT_EQ(a["features"], b["features"]) << i;
    EXPECT_DOUBLE_EQ(a["reward"].get<double>(), b["reward"].get<double>()) << i;
    EXPECT_EQ(a["fixed_reward"], b["fixed_reward"]) << i;
  }
  EXPECT_EQ(one.body["plans"][0]["trajectory"], cli["plans"][2]["trajectory"]);

  // Without weights: the stored proxy.
  Reply stored = post(c, "/api/sessions/" + id + "/run", json{{"environment", "train-3"}});
  EXPECT_EQ(stored.body["plans"][0]["trajectory"], cli["plans"][2]["trajectory"]);

  const std::string path = "/api/sessions/" + id + "/run";
  json outside = w;
  outside["lava"] = 0.2;
  expect_error(post(c, path, json{{"environment", "train-1"}, {"weights", outside}}), 400, "lava");
  json missing = w;
  missing.erase("road");
  expect_error(post(c, path, json{{"environment", "train-1"}, {"weights", missing}}), 400, "road");
  json extra = w;
  extra["mud"] = -0.5;
  expect_error(post(c, path, json{{"environment", "train-1"}, {"weights", extra}}), 400, "mud");
  json text = w;
  text["sand"] = "inf";
  expect_error(post(c, path, json{{"environment", "train-1"}, {"weights", text}}), 400, "sand");
  expect_error(post(c, path,
                    std::string(R"({"environment": "train-1", "weights": {"road": -0.1, "grass": -0.35, )"
                                R"("sand": -1e400, "water": -0.7, "lava": -0.95}})")),
               400, "sand");
  expect_error(post(c, path, json{{"environment", "train-1"}, {"weights", json::array({-0.1, -0.2})}}), 400, "weights");
  expect_error(post(c, path, json{{"environment", "lab"}, {"weights", w}}), 400, "lab");
  expect_error(post(c, "/api/sessions/nope/run", json{{"environment", nullptr}, {"weights", w}}), 404);
  EXPECT_EQ(get(c, "/api/sessions/" + id).body["runs"]["train-1"], 0);
}

TEST(StudioCombine, JobExportImport) {
  TempDir tmp;
  Server s((tmp.path / "db").string());
  auto& c = s.client();
  const std::string id = new_session(c);
  // Every panel gets a proxy near the paper's truth.
  const char* envs[] = {"train-1", "train-2", "train-3", "train-4", "train-5"};
  for (const char* e : envs)
    ASSERT_EQ(post(c, "/api/sessions/" + id + "/run",
                   json{{"environment", e}, {"weights", grid_weights(-0.1, -0.35, -0.5, -0.7, -0.95)}})
                  .status,
              200);
  // No posterior yet: export has only the proxies.
  json before = get(c, "/api/sessions/" + id + "/export").body;
  EXPECT_FALSE(before.contains("posterior"));
  EXPECT_EQ(before["proxies"]["format"], "ird.proxies");
  EXPECT_EQ(before["proxies"]["mode"], "independent");
  EXPECT_EQ(before["joint"]["mode"], "joint");

  expect_error(post(c, "/api/sessions/" + id + "/combine", json{{"mode", "augmented"}}), 400, "mode");
  expect_error(post(c, "/api/sessions/" + id + "/combine", json{{"mode", 1}}), 400, "mode");
  expect_error(post(c, "/api/sessions/" + id + "/combine", json{{"method", "independent"}}), 400, "mode");
  expect_error(post(c, "/api/sessions/nope/combine", json{{"mode", "independent"}}), 404);
  expect_error(get(c, "/api/jobs/nope"), 404, "job");
  expect_error(get(c, "/api/jobs/nope?wait=1"), 404, "job");

  Reply started = post(c, "/api/sessions/" + id + "/combine", json{{"mode", "independent"}});
  ASSERT_EQ(started.status, 202) << started.raw;
  const std::string job = started.body["job"];
  // ?wait: seconds from 0 to 5, else a 400 naming it.
  for (const char* bad : {"abc", "-1", "5.5", "nan", "", "1s"})
    expect_error(get(c, "/api/jobs/" + job + "?wait=" + bad), 400, "query parameter wait");
  // Long-polling the job: each reply is its state (done at the latest when the wait ends).
  json polled = json::object();
  for (int i = 0; i < 60 && polled.value("state", "") != "done"; ++i) {
    Reply r = get(c, "/api/jobs/" + job + "?wait=5");
    ASSERT_EQ(r.status, 200) << r.raw;
    polled = r.body;
  }
  EXPECT_EQ(polled["state"], "done");
  json done = wait_job(c, started.body["job"]);
  ASSERT_EQ(done["state"], "done") << done.dump();
  const json& result = done["result"];
  EXPECT_EQ(result["posterior"]["format"], "ird.posterior");
  EXPECT_EQ(result["posterior"]["mode"], "independent");
  ASSERT_EQ(result["marginals"].size(), 5u);
  const json& m = result["marginals"][0];
  EXPECT_EQ(m["feature"], "road");
  EXPECT_EQ(m["histogram"]["edges"].size(), m["histogram"]["counts"].size() + 1);
  long total = 0;
  for (const auto& n : m["histogram"]["counts"]) total += n.get<long>();
  // The reply leaves the draws out (export has them): their count is what the histogram shows.
  EXPECT_FALSE(result["posterior"].contains("draws"));
  EXPECT_EQ(total, result["posterior"]["draw_count"].get<long>());
  ASSERT_EQ(result["previews"].size(), 3u);
  EXPECT_TRUE(result["previews"][0]["layout"].contains("rows"));
  EXPECT_TRUE(result["previews"][0]["mean"].contains("trajectory"));
  EXPECT_TRUE(result["previews"][0]["risk_averse"]["features"].contains("lava"));

  json exported = get(c, "/api/sessions/" + id + "/export").body;
  EXPECT_EQ(exported["posterior"]["draws"].size(), result["posterior"]["draw_count"].get<std::size_t>());
  EXPECT_EQ(exported["posterior"]["summary"], result["posterior"]["summary"]);
  EXPECT_EQ(exported["weights"]["format"], "ird.weights");
  EXPECT_NEAR(exported["weights"]["weights"]["road"].get<double>(), m["mean"].get<double>(), 1e-12);

  // Augmented joint on the joint slider set.
  Reply aug = post(c, "/api/sessions/" + id + "/combine", json{{"mode", "joint"}});
  ASSERT_EQ(aug.status, 202);
  EXPECT_EQ(wait_job(c, aug.body["job"])["result"]["posterior"]["mode"], "joint");

  // One Combine per session at a time: a second while the first is queued or running is
  // refused (a client cannot fill the queue ahead of other sessions); after it, it is accepted.
  Reply first = post(c, "/api/sessions/" + id + "/combine", json{{"mode", "independent"}});
  ASSERT_EQ(first.status, 202);
  expect_error(post(c, "/api/sessions/" + id + "/combine", json{{"mode", "joint"}}), 409, "still");
  EXPECT_EQ(wait_job(c, first.body["job"])["state"], "done");
  Reply again = post(c, "/api/sessions/" + id + "/combine", json{{"mode", "joint"}});
  ASSERT_EQ(again.status, 202);
  EXPECT_EQ(wait_job(c, again.body["job"])["state"], "done");

  // Import into a fresh session: the posterior, weights (joint sliders), proxies (panels).
  const std::string other = new_session(c);
  const std::string imp = "/api/sessions/" + other + "/import";
  ASSERT_EQ(post(c, imp, exported["posterior"]).status, 200);
  EXPECT_EQ(get(c, "/api/sessions/" + other + "/export").body["posterior"], exported["posterior"]);
  Reply wr = post(c, imp, exported["weights"]);
  ASSERT_EQ(wr.status, 200) << wr.raw;
  EXPECT_EQ(wr.body["joint"], exported["weights"]["weights"]);
  Reply pr = post(c, imp, exported["proxies"]);
  ASSERT_EQ(pr.status, 200) << pr.raw;
  EXPECT_EQ(pr.body["proxies"]["train-4"], grid_weights(-0.1, -0.35, -0.5, -0.7, -0.95));
  expect_error(post(c, imp, json{{"format", "ird.plans"}}), 400, "format");
  expect_error(post(c, imp, json{{"weights", grid_weights(-0.1, -0.35, -0.5, -0.7, -0.95)}}), 400, "format");
  json bad = exported["weights"];
  bad["weights"]["road"] = 3;
  expect_error(post(c, imp, bad), 400, "proxy space");
  json bad_posterior = exported["posterior"];
  bad_posterior["features"] = json::array({"a"});
  expect_error(post(c, imp, bad_posterior), 400);
  expect_error(post(c, "/api/sessions/nope/import", exported["weights"]), 404);
}

TEST(StudioAdmin, EveryAdminRouteNeedsTheToken) {
  TempDir tmp;
  Server s((tmp.path / "db").string());
  auto& c = s.client();
  for (const std::string path : {"/api/admin/studies", "/api/admin/studies/x", "/api/admin/studies/x/export?format=csv",
                                 "/api/admin/anything", "/api/admin"}) {
    expect_error(get(c, path), 401, "token");
    expect_error(get(c, path, {{"Authorization", "Bearer wrong"}}), 401, "token");
    expect_error(get(c, path, {{"Authorization", kToken}}), 401, "token");  // no "Bearer "
    expect_error(post(c, path, std::string("{}")), 401, "token");
  }
  // With the token the request reaches routing (a study route, or 404 for none).
  Reply r = get(c, "/api/admin/anything", {{"Authorization", "Bearer " + kToken}});
  EXPECT_NE(r.status, 401) << r.raw;
  EXPECT_TRUE(r.body.is_object()) << r.raw;
}

TEST(StudioStatic, PagesAndNoPathEscape) {
  TempDir tmp;
  const fs::path web = tmp.path / "web";
  fs::create_directories(web / "assets");
  std::ofstream(web / "index.html") << "<p>index";
  std::ofstream(web / "admin.html") << "<p>admin";
  std::ofstream(web / "study.html") << "<p>study";
  std::ofstream(web / "assets" / "app.js") << "export {};";
  std::ofstream(tmp.path / "secret.txt") << "SECRET";
  fs::create_directories(tmp.path / "webx");
  std::ofstream(tmp.path / "webx" / "index.html") << "SECRET";
  Server s((tmp.path / "db").string(), {kData + "/examples/studio/grid.json"}, web.string());
  auto& c = s.client();
  auto body = [&](const std::string& p) {
    auto r = c.Get(p);
    return r ? std::to_string(r->status) + " " + r->body : std::string("no reply");
  };
  EXPECT_EQ(body("/"), "200 <p>index");
  EXPECT_EQ(body("/index.html"), "200 <p>index");
  EXPECT_EQ(body("/admin"), "200 <p>admin");
  EXPECT_EQ(body("/study/0123abcd"), "200 <p>study");
  EXPECT_EQ(body("/assets/app.js"), "200 export {};");
  EXPECT_EQ(c.Get("/assets/app.js")->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  for (const std::string p :
       {"/../secret.txt", "/assets/../../secret.txt", "/%2e%2e/secret.txt", "/assets/%2e%2e/%2e%2e/secret.txt",
        "/%2E%2E/secret.txt", "/..%2fsecret.txt", "/assets/..%2F..%2Fsecret.txt", "/../webx/index.html",
        "/./index.html", "/study/../../secret.txt", "/nothing.js", "/assets", "/%00"}) {
    Reply r = get(c, p);
    EXPECT_EQ(r.status, 404) << p << ": " << r.raw;
    EXPECT_EQ(r.raw.find("SECRET"), std::string::npos) << p;
    expect_error(r, 404);
  }
}

TEST(StudioStore, SessionsSurviveARestart) {
  TempDir tmp;
  const std::string db = (tmp.path / "studio.db").string();
  std::string id;
  json state;
  {
    Server s(db);
    id = new_session(s.client());
    auto& c = s.client();
    ASSERT_EQ(post(c, "/api/sessions/" + id + "/events",
                   json{{"type", "slider"}, {"environment", "train-4"}, {"feature", "water"}, {"value", -0.8}})
                  .status,
              200);
    ASSERT_EQ(post(c, "/api/sessions/" + id + "/run", json{{"environment", "train-1"}}).status, 200);
    ASSERT_EQ(post(c, "/api/sessions/" + id + "/run", json{{"environment", nullptr}}).status, 200);
    ASSERT_EQ(post(c, "/api/sessions/" + id + "/run", json{{"environment", nullptr}}).status, 200);
    state = get(c, "/api/sessions/" + id).body;
  }
  Server again(db);
  json after = get(again.client(), "/api/sessions/" + id).body;
  EXPECT_EQ(after, state);
  EXPECT_EQ(after["proxies"]["train-4"]["water"], -0.8);
  EXPECT_EQ(after["runs"]["train-1"], 1);
  EXPECT_EQ(after["joint_runs"], 2);
}

TEST(StudioStore, TransactionsRollBackOnError) {
  TempDir tmp;
  ird::studio::Store store((tmp.path / "t.db").string(), {"CREATE TABLE IF NOT EXISTS t (x INTEGER)"});
  store.transaction([](ird::studio::Store& s) { s.query("INSERT INTO t (x) VALUES (?)").bind_all(1).run(); });
  EXPECT_THROW(store.transaction([](ird::studio::Store& s) {
    s.query("INSERT INTO t (x) VALUES (?)").bind_all(2).run();
    throw std::runtime_error("boom");
  }),
               std::runtime_error);
  const auto count = store.read([](ird::studio::Store& s) {
    auto& q = s.query("SELECT COUNT(*), SUM(x) FROM t");
    q.step();
    return std::make_pair(q.integer(0), q.integer(1));
  });
  EXPECT_EQ(count.first, 1);
  EXPECT_EQ(count.second, 1);
  // Nested transactions join the outer one.
  store.transaction([](ird::studio::Store& s) {
    s.transaction([](ird::studio::Store& t) { t.query("INSERT INTO t (x) VALUES (?)").bind_all(5).run(); });
  });
  EXPECT_EQ(store.read([](ird::studio::Store& s) {
    auto& q = s.query("SELECT COUNT(*) FROM t");
    q.step();
    return q.integer(0);
  }),
            2);
  EXPECT_THROW(ird::studio::Store("/nonexistent-dir/x.db", {}), ird::InputError);
}

TEST(StudioProjects, BadProjectFilesAreInputErrors) {
  TempDir tmp;
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(tmp.path / name) << text;
    return (tmp.path / name).string();
  };
  const std::string world = kData + "/examples/grid/train5.json";
  EXPECT_THROW(ird::studio::read_project(
                   write("a.json", R"({"format": "ird.project", "id": "Bad Id", "world": ")" + world + "\"}")),
               ird::InputError);
  EXPECT_THROW(
      ird::studio::read_project(write("b.json", R"({"format": "ird.project", "id": "b", "world": "missing.json"})")),
      ird::InputError);
  EXPECT_THROW(ird::studio::read_project(write("c.json", R"({"format": "ird.project", "id": "c", "world": ")" + world +
                                                             R"(", "inference": {"beta": -1}})")),
               ird::InputError);
  EXPECT_THROW(ird::studio::read_project(
                   write("d.json", R"({"format": "ird.project", "id": "d", "world": ")" + world + R"(", "typo": 1})")),
               ird::InputError);
  auto ok =
      ird::studio::read_project(write("e.json", R"({"format": "ird.project", "id": "e", "world": ")" + world + "\"}"));
  EXPECT_EQ(ok->title, "e");
  EXPECT_EQ(ok->previews.size(), 3u);
  // Two projects with one id.
  ird::studio::StudioOptions o;
  o.db = ":memory:";
  o.quiet = true;
  o.build_tables_at_start = false;
  o.projects = {write("f.json", R"({"format": "ird.project", "id": "same", "world": ")" + world + "\"}"),
                write("g.json", R"({"format": "ird.project", "id": "same", "world": ")" + world + "\"}")};
  EXPECT_THROW(ird::studio::Studio{o}, ird::InputError);
}

TEST(StudioCommand, BadFlagsExitWithTwo) {
  TempDir tmp;
  auto code = [&](const std::string& args) {
    const std::string cmd = std::string(IRD_CLI) + " studio " + args + " --db " + (tmp.path / "x.db").string() + " >" +
                            (tmp.path / "out").string() + " 2>" + (tmp.path / "err").string();
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(code("--port 70000"), 2);
  EXPECT_NE(slurp(tmp.path / "err").find("--port"), std::string::npos) << slurp(tmp.path / "err");
  EXPECT_EQ(code("--port -1"), 2);
  EXPECT_EQ(code("--port 80x"), 2);
  EXPECT_EQ(code("--bogus"), 2);
  EXPECT_EQ(code("--project /nonexistent.json"), 2);
  EXPECT_EQ(code("--web /nonexistent-dir"), 2);
  EXPECT_EQ(code("--host ''"), 2);
  std::ofstream(tmp.path / "bad.json") << R"({"format": "ird.project", "id": "x"})";
  EXPECT_EQ(code("--port 0 --project " + (tmp.path / "bad.json").string()), 2);
  EXPECT_NE(slurp(tmp.path / "err").find("world"), std::string::npos) << slurp(tmp.path / "err");
  EXPECT_EQ(slurp(tmp.path / "out"), "");  // no URL before the server can serve
  // Not an address of this machine: refused before any proxy table is built (a studio that
  // cannot listen once built its tables, minutes for the arm under ASan, before exiting).
  const fs::path cache = tmp.path / "cache";
  EXPECT_EQ(code("--port 0 --host 203.0.113.9 --cache-dir " + cache.string()), 2);
  EXPECT_TRUE(!fs::exists(cache) || fs::is_empty(cache)) << "a table build ran";
  // A port another studio holds: refused (httplib's default SO_REUSEPORT would share it).
  ird::studio::StudioOptions o;
  o.db = ":memory:";
  o.quiet = true;
  o.build_tables_at_start = false;
  o.port = 0;
  ird::studio::Studio holder(o);
  const int port = holder.bind();
  EXPECT_EQ(code("--port " + std::to_string(port) + " --cache-dir " + cache.string()), 2);
  EXPECT_NE(slurp(tmp.path / "err").find("in use"), std::string::npos) << slurp(tmp.path / "err");
  EXPECT_TRUE(!fs::exists(cache) || fs::is_empty(cache)) << "a table build ran";
}

TEST(StudioProjects, DefaultIsTheBundledGridAndArm) {
  ird::studio::StudioOptions o;
  o.db = ":memory:";
  o.quiet = true;
  o.build_tables_at_start = false;
  ird::studio::Studio studio(o);
  ASSERT_EQ(studio.projects().size(), 2u);
  EXPECT_EQ(studio.projects()[0]->id, "grid");
  EXPECT_EQ(studio.projects()[1]->id, "arm");
  EXPECT_EQ(studio.projects()[1]->world.environments.size(), 3u);
  EXPECT_EQ(studio.projects()[1]->inference.proxies, 200);
  EXPECT_TRUE(studio.admin_token_generated() || std::getenv("IRD_STUDIO_ADMIN_TOKEN"));
  // Found through ird::data_dir(): build/share/ird, whose web/ links to the source tree's.
  EXPECT_EQ(std::filesystem::weakly_canonical(studio.web_dir()),
            std::filesystem::weakly_canonical(kData + "/web/dist"));
}

}  // namespace
