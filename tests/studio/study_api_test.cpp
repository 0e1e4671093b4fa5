// Study routes over HTTP on loopback (a Studio in this process): the admin's studies, a whole
// participant flow, the stage machine (409), bad input (400), the access rules (401, 404),
// and a scan of every reply a participant receives for the hidden truth, its rewards and
// other participants' ids and tokens.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "ird/io/world_file.hpp"
#include "ird/studio/server.hpp"
#include "ird/studio/study.hpp"
#include "ird/studio/study_analysis.hpp"

// After ird's headers (Eigen): httplib.h pulls in <resolv.h>, whose `_res` macro breaks Eigen.
#include <httplib.h>

namespace ird::studio {
namespace {

namespace fs = std::filesystem;
const std::string kAdmin = "study-test-admin-token";

// A grid project with small inference settings, so scoring takes well under a second.
std::string write_project(const fs::path& dir) {
  const fs::path p = dir / "grid-small.json";
  std::ofstream(p) << json{{"format", "ird.project"},
                           {"id", "grid"},
                           {"title", "grid (small)"},
                           {"world", std::string(IRD_DATA_DIR) + "/examples/grid/train5.json"},
                           {"preview", {{"count", 1}, {"seed", 3}}},
                           {"inference",
                            {{"beta", 20},
                             {"proxies", 150},
                             {"seed", 1},
                             {"sampler", {{"chains", 2}, {"warmup", 200}, {"samples", 200}}},
                             {"risk_averse", {{"samples", 4}}}}},
                           {"study", {{"test_count", 4}, {"seed", 5}}}}
                          .dump();
  return p.string();
}

// Truth values that no slider, feature count or layout number of the flow below can equal.
json truth_json() {
  return {
      {"road", -0.1234567}, {"grass", -0.3456789}, {"sand", -0.5678912}, {"water", -0.7891234}, {"lava", -0.9123456}};
}

struct Reply {
  int status = 0;
  std::string body;
  json j;
};

class StudyApi : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ird-study-api-" + new_token().substr(0, 8));
    fs::create_directories(dir_);
    start();
    // The truth's rewards of the desired trajectories: never to be sent either.
    World w = read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json");
    const Vector t = require_named_vector(truth_json(), "truth", w.domain->feature_names());
    for (double x : t) secrets_.push_back(x);
    for (const auto& e : w.environments) secrets_.push_back(reward(t, e->plan(t).features));
  }
  void TearDown() override {
    stop();
    fs::remove_all(dir_);
  }
  void start() {
    StudioOptions o;
    o.port = 0;
    o.db = (dir_ / "studio.db").string();
    o.projects = {write_project(dir_)};
    o.web_dir = dir_.string();
    o.admin_token = kAdmin;
    o.http_threads = 8;
    o.quiet = true;
    if (const char* c = std::getenv("IRD_CACHE_DIR")) o.cache_dir = c;
    studio_ = std::make_unique<Studio>(o);
    port_ = studio_->bind();
    server_ = std::thread([this] { studio_->listen(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(60);
  }
  void stop() {
    client_.reset();
    studio_->stop();
    server_.join();
    studio_.reset();
  }

  Reply call(const std::string& method, const std::string& path, const std::string& body, const std::string& token) {
    httplib::Headers h;
    if (!token.empty()) h.emplace("Authorization", "Bearer " + token);
    httplib::Result r = method == "GET"      ? client_->Get(path.c_str(), h)
                        : method == "DELETE" ? client_->Delete(path.c_str(), h)
                                             : client_->Post(path.c_str(), h, body, "application/json");
    EXPECT_TRUE(r) << method << " " << path;
    if (!r) return {};
    Reply out{r->status, r->body, nullptr};
    if (r->get_header_value("Content-Type").rfind("application/json", 0) == 0) out.j = json::parse(r->body);
    if (r->status >= 400) {
      EXPECT_TRUE(out.j.is_object() && out.j.contains("error") && out.j["error"].is_string())
          << method << " " << path << " → " << r->status << " " << r->body;
    }
    return out;
  }
  Reply admin(const std::string& method, const std::string& path, const json& body = nullptr) {
    return call(method, path, body.is_null() ? "" : body.dump(), kAdmin);
  }
  // A participant's request: its reply is kept for the leak scan.
  Reply participant(const std::string& method, const std::string& path, const std::string& body = "") {
    Reply r = call(method, path, body, "");
    participant_replies_.push_back(r.body);
    return r;
  }
  Reply participant(const std::string& method, const std::string& path, const json& body) {
    return participant(method, path, body.dump());
  }

  // Creates a study with n participants; returns (study id, [(id, token)]).
  std::pair<std::string, std::vector<std::pair<std::string, std::string>>> create(int n, const std::string& order) {
    Reply r =
        admin("POST", "/api/admin/studies",
              {{"title", "t"}, {"project", "grid"}, {"truth", truth_json()}, {"order", order}, {"participants", n}});
    EXPECT_EQ(r.status, 201) << r.body;
    std::vector<std::pair<std::string, std::string>> people;
    for (const auto& p : r.j["participants"]) {
      const std::string link = p["link"];
      EXPECT_EQ(link.rfind("/study/", 0), 0u);
      people.emplace_back(p["id"], link.substr(7));
    }
    return {r.j["study"], people};
  }

  // Every number in every participant reply must differ from every secret; no key "truth" or
  // "reward"; no other participant's token or id in the text.
  void scan(const std::vector<std::string>& foreign) {
    std::function<void(const json&)> walk = [&](const json& j) {
      if (j.is_number()) {
        for (double s : secrets_)
          EXPECT_GT(std::abs(j.get<double>() - s), 1e-9) << "a participant reply carries a secret value " << s;
      } else if (j.is_object()) {
        for (const auto& [k, v] : j.items()) {
          EXPECT_NE(k, "truth");
          EXPECT_NE(k, "reward");
          EXPECT_NE(k, "regret");
          walk(v);
        }
      } else if (j.is_array()) {
        for (const auto& v : j) walk(v);
      }
    };
    ASSERT_FALSE(participant_replies_.empty());
    for (const auto& body : participant_replies_) {
      if (!body.empty()) walk(json::parse(body));
      for (const auto& f : foreign) EXPECT_EQ(body.find(f), std::string::npos) << "foreign id or token in " << body;
    }
  }

  // Waits (bounded) until every submission of the study is scored.
  json wait_scored(const std::string& study, int submissions) {
    for (int i = 0; i < 600; ++i) {
      Reply d = admin("GET", "/api/admin/studies/" + study);
      int done = 0;
      for (const auto& p : d.j["participants"])
        for (const auto& [c, r] : p["regret"].items()) done += r["state"] == "done" || r["state"] == "failed";
      if (done >= submissions) return d.j;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << "scoring did not finish in 60 s";
    return nullptr;
  }

  fs::path dir_;
  std::unique_ptr<Studio> studio_;
  std::thread server_;
  int port_ = 0;
  std::unique_ptr<httplib::Client> client_;
  std::vector<double> secrets_;
  std::vector<std::string> participant_replies_;
};

json slider(const json& env, const std::string& feature, double value) {
  return {{"type", "slider"}, {"environment", env}, {"feature", feature}, {"value", value}};
}

json all_weights(double v) { return {{"road", v}, {"grass", v}, {"sand", v}, {"water", v}, {"lava", v}}; }

TEST_F(StudyApi, EveryAdminRouteRejectsAMissingOrWrongToken) {
  auto [study, people] = create(1, "independent_first");
  const std::string participant_token = people[0].second;
  const std::vector<std::pair<std::string, std::string>> routes{
      {"POST", "/api/admin/studies"},
      {"GET", "/api/admin/studies"},
      {"GET", "/api/admin/studies/" + study},
      {"POST", "/api/admin/studies/" + study + "/participants"},
      {"GET", "/api/admin/studies/" + study + "/export?format=csv"},
      {"GET", "/api/admin/studies/" + study + "/export?format=json"},
      {"GET", "/api/admin/studies/" + study + "/analysis"},
      {"GET", "/api/admin/studies/" + study + "/report"},
      {"GET", "/api/admin/studies/no-such-study"}};
  for (const auto& [method, path] : routes)
    for (const std::string& token :
         {std::string(), std::string("wrong"), participant_token, kAdmin + "x", kAdmin.substr(0, kAdmin.size() - 1)}) {
      Reply r = call(method, path, json{{"count", 1}}.dump(), token);
      EXPECT_EQ(r.status, 401) << method << " " << path << " with \"" << token << "\"";
      EXPECT_EQ(r.body.find("-0.1234567"), std::string::npos);
    }
  // The study is unchanged: still one participant.
  EXPECT_EQ(admin("GET", "/api/admin/studies").j["studies"][0]["participants"], 1);
}

TEST_F(StudyApi, CreateValidatesItsInput) {
  const json good = {
      {"title", "t"}, {"project", "grid"}, {"truth", truth_json()}, {"order", "counterbalanced"}, {"participants", 2}};
  auto with = [&](const std::string& key, const json& value) {
    json b = good;
    if (value.is_discarded())
      b.erase(key);
    else
      b[key] = value;
    return b;
  };
  const json gone = json::value_t::discarded;
  json truth_out = truth_json();
  truth_out["road"] = 0.5;  // outside the proxy space [-1, -0.05]
  json truth_missing = truth_json();
  truth_missing.erase("lava");
  json truth_extra = truth_json();
  truth_extra["mud"] = -0.5;
  json truth_string = truth_json();
  truth_string["road"] = "-0.5";
  for (const json& bad :
       {with("order", "random"), with("order", gone), with("project", "nope"), with("truth", gone),
        with("truth", truth_out), with("truth", truth_missing), with("truth", truth_extra), with("truth", truth_string),
        with("participants", 1001), with("participants", -1), with("participants", 2.5), with("title", ""),
        with("title", std::string(201, 'x')), with("extra", 1)}) {
    Reply r = admin("POST", "/api/admin/studies", bad);
    EXPECT_EQ(r.status, 400) << bad.dump() << " → " << r.body;
  }
  // Not JSON, an array, a number too large for a double, a duplicate key.
  for (const std::string& raw : {std::string("{"), std::string("[]"), std::string("nope"),
                                 good.dump().replace(good.dump().find("-0.1234567"), 10, "1e999"),
                                 std::string(R"({"title": "a", "title": "b"})")}) {
    Reply r = call("POST", "/api/admin/studies", raw, kAdmin);
    EXPECT_EQ(r.status, 400) << raw << " → " << r.body;
  }
  EXPECT_EQ(admin("GET", "/api/admin/studies").j["studies"].size(), 0u);
  Reply ok = admin("POST", "/api/admin/studies", good);
  ASSERT_EQ(ok.status, 201) << ok.body;
  EXPECT_EQ(ok.j["participants"].size(), 2u);
  // Counterbalanced: the first participant does independent first, the second joint first.
  EXPECT_EQ(ok.j["participants"][0]["conditions"][0], "independent");
  EXPECT_EQ(ok.j["participants"][1]["conditions"][0], "joint");
  const std::string id = ok.j["study"];
  for (const json& bad : {json{{"count", 0}}, json{{"count", 1001}}, json{{"n", 2}}, json::object()})
    EXPECT_EQ(admin("POST", "/api/admin/studies/" + id + "/participants", bad).status, 400) << bad.dump();
  Reply more = admin("POST", "/api/admin/studies/" + id + "/participants", {{"count", 3}});
  EXPECT_EQ(more.status, 201);
  EXPECT_EQ(more.j["participants"].size(), 3u);
  EXPECT_EQ(more.j["participants"][0]["index"], 2);
  EXPECT_EQ(admin("POST", "/api/admin/studies/nope/participants", {{"count", 1}}).status, 404);
  EXPECT_EQ(admin("GET", "/api/admin/studies/" + id + "/export?format=xml").status, 400);
  EXPECT_EQ(admin("GET", "/api/admin/studies/" + id + "/export?format=csv&x=1").status, 400);
  EXPECT_EQ(admin("GET", "/api/admin/studies/nope/export?format=csv").status, 404);
  // Links are distinct 32-hex-digit tokens.
  std::set<std::string> tokens;
  for (const auto* list : {&ok.j["participants"], &more.j["participants"]})
    for (const auto& p : *list) {
      const std::string t = p["link"].get<std::string>().substr(7);
      EXPECT_EQ(t.size(), 32u);
      EXPECT_EQ(t.find_first_not_of("0123456789abcdef"), std::string::npos);
      tokens.insert(t);
    }
  EXPECT_EQ(tokens.size(), 5u);
}

// One participant through the whole protocol, every wrong-stage action on the way, bad input
// at each stage, another participant's state untouched, and the export at the end.
// An empty body (Content-Length: 0) to a route that takes one is a 400 naming what it expects
// (the questionnaire's is checked in the flow below; start takes an empty body).
TEST_F(StudyApi, AnEmptyBodyIsA400NamingWhatTheRouteExpects) {
  auto [study, people] = create(1, "independent_first");
  const std::string me = "/api/study/" + people[0].second;
  ASSERT_EQ(participant("POST", me + "/start").status, 200);  // to the condition stage
  const std::vector<std::pair<std::string, std::string>> routes = {
      {"/api/admin/studies", "\"title\""}, {"/api/admin/studies/" + study + "/participants", "\"count\""},
      {me + "/events", "\"slider\""},      {me + "/run", "\"environment\""},
      {me + "/submit", "\"condition\""},
  };
  for (const auto& [path, expected] : routes) {
    const Reply r = call("POST", path, "", path.rfind("/api/admin/", 0) == 0 ? kAdmin : "");
    EXPECT_EQ(r.status, 400) << path << ": " << r.body;
    const std::string error = r.j.is_object() ? r.j.value("error", "") : "";
    EXPECT_NE(error.find(expected), std::string::npos) << path << ": " << r.body;
    EXPECT_NE(error.find("empty body"), std::string::npos) << path << ": " << r.body;
  }
  // Nothing was changed by them: still one participant, in the first condition.
  EXPECT_EQ(admin("GET", "/api/admin/studies/" + study).j["participants"].size(), 1u);
  EXPECT_EQ(participant("GET", me).j["current"], "independent");
}

TEST_F(StudyApi, WholeParticipantFlowWithStagesValidationAndNoLeaks) {
  auto [study, people] = create(2, "independent_first");
  const std::string me = "/api/study/" + people[0].second;
  const std::string other = "/api/study/" + people[1].second;

  // Instructions: only GET and start.
  Reply s = participant("GET", me);
  ASSERT_EQ(s.status, 200) << s.body;
  EXPECT_EQ(s.j["stage"], "instructions");
  EXPECT_EQ(s.j["conditions"], json({"independent", "joint"}));
  EXPECT_EQ(s.j["desired"].size(), 5u);
  EXPECT_TRUE(s.j["desired"][0].contains("trajectory"));
  EXPECT_EQ(s.j["project"]["environments"].size(), 5u);
  EXPECT_EQ(s.j["questions"].size(), 6u);
  EXPECT_EQ(participant("POST", me + "/events", slider("train-1", "road", -0.5)).status, 409);
  EXPECT_EQ(participant("POST", me + "/run", json{{"environment", "train-1"}}).status, 409);
  EXPECT_EQ(participant("POST", me + "/submit", json{{"condition", "independent"}}).status, 409);
  EXPECT_EQ(participant("POST", me + "/questionnaire", json{{"answers", json::object()}}).status, 409);
  EXPECT_EQ(participant("POST", me + "/start", json{{"x", 1}}).status, 400);
  s = participant("POST", me + "/start");
  ASSERT_EQ(s.status, 200) << s.body;
  EXPECT_EQ(s.j["stage"], "condition");
  EXPECT_EQ(s.j["current"], "independent");
  EXPECT_EQ(s.j["proxies"].size(), 5u);
  EXPECT_EQ(participant("POST", me + "/start").status, 409);

  // Independent condition: bad events, then good ones.
  for (const json& bad :
       {slider(nullptr, "road", -0.5), slider("train-9", "road", -0.5), slider("train-1", "mud", -0.5),
        slider("train-1", "road", 0.0), slider("train-1", "road", -1.5),
        [] {
          json j = slider("train-1", "road", -0.5);
          j["value"] = "x";
          return j;
        }(),
        json{{"type", "click"}, {"environment", "train-1"}},
        [] {
          json j = slider("train-1", "road", -0.5);
          j["extra"] = 1;
          return j;
        }(),
        json::array()})
    EXPECT_EQ(participant("POST", me + "/events", bad).status, 400) << bad.dump();
  EXPECT_EQ(participant("POST", me + "/events",
                        std::string("{\"type\":\"slider\",\"environment\":\"train-1\","
                                    "\"feature\":\"road\",\"value\":NaN}"))
                .status,
            400);
  EXPECT_EQ(participant("POST", me + "/events",
                        std::string("{\"type\":\"slider\",\"environment\":\"train-1\","
                                    "\"feature\":\"road\",\"value\":1e999}"))
                .status,
            400);
  for (double v : {-0.3, -0.2, -0.6}) {
    Reply r = participant("POST", me + "/events", slider("train-1", "road", v));
    EXPECT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.j, json({{"ok", true}}));
  }
  EXPECT_EQ(participant("POST", me + "/run", json{{"environment", nullptr}}).status, 400);  // independent: a name
  EXPECT_EQ(participant("POST", me + "/run", json{{"environment", "train-1"}, {"weights", all_weights(0.5)}}).status,
            400);
  Reply run = participant("POST", me + "/run", json{{"environment", "train-1"}});
  ASSERT_EQ(run.status, 200) << run.body;
  EXPECT_EQ(run.j["runs"], 1);
  ASSERT_EQ(run.j["plans"].size(), 1u);
  EXPECT_EQ(run.j["plans"][0]["environment"], "train-1");
  EXPECT_FALSE(run.j["plans"][0].contains("reward"));
  EXPECT_EQ(participant("POST", me + "/run", json{{"environment", "train-1"}}).j["runs"], 2);
  // Issue 9, item 6: a Run's weights, when sent, are the sliders as logged; others are 409.
  const json train2 = participant("GET", me).j["proxies"]["train-2"];
  EXPECT_EQ(participant("POST", me + "/run", json{{"environment", "train-2"}, {"weights", all_weights(-0.4)}}).status,
            409);
  EXPECT_EQ(participant("POST", me + "/run", json{{"environment", "train-2"}, {"weights", train2}}).j["runs"], 1);
  s = participant("GET", me);
  EXPECT_EQ(s.j["proxies"]["train-1"]["road"], -0.6);  // replayed from the log
  EXPECT_EQ(s.j["runs"]["train-1"], 2);

  // The other participant is untouched, and its token cannot be used on my state.
  Reply o = call("GET", other, "", "");  // (not scanned: it is the other participant's own reply)
  EXPECT_EQ(o.j["stage"], "instructions");
  EXPECT_EQ(participant("GET", "/api/study/" + std::string(32, '0')).status, 404);
  EXPECT_EQ(participant("POST", "/api/study/" + std::string(32, '0') + "/start").status, 404);
  EXPECT_EQ(participant("GET", "/api/study/" + people[0].first).status, 404);  // the public id is no capability

  // Submit: wrong condition 409, bad proxies 400, then good.
  json proxies = json::object();
  for (int e = 1; e <= 5; ++e) proxies["train-" + std::to_string(e)] = all_weights(-0.5);
  EXPECT_EQ(participant("POST", me + "/submit", json{{"condition", "joint"}, {"proxy", all_weights(-0.5)}}).status,
            409);
  EXPECT_EQ(participant("POST", me + "/submit", json{{"condition", "both"}, {"proxies", proxies}}).status, 400);
  json missing = proxies;
  missing.erase("train-3");
  json extra = proxies;
  extra["train-9"] = all_weights(-0.5);
  json outside = proxies;
  outside["train-2"]["sand"] = -2;
  for (const json& p : {missing, extra, outside, json(all_weights(-0.5)), json::array()})
    EXPECT_EQ(participant("POST", me + "/submit", json{{"condition", "independent"}, {"proxies", p}}).status, 400)
        << p.dump();
  // Issue 9, item 6: in-range proxies that no slider events produced are refused (409): the
  // submission is what the logged sliders say (train-1's road is -0.6, the rest the middle).
  Reply wrong = participant("POST", me + "/submit", json{{"condition", "independent"}, {"proxies", proxies}});
  EXPECT_EQ(wrong.status, 409) << wrong.body;
  EXPECT_NE(wrong.body.find("logged"), std::string::npos) << wrong.body;
  proxies = participant("GET", me).j["proxies"];
  EXPECT_EQ(proxies["train-1"]["road"], -0.6);
  s = participant("POST", me + "/submit", json{{"condition", "independent"}, {"proxies", proxies}});
  ASSERT_EQ(s.status, 200) << s.body;
  EXPECT_EQ(s.j["stage"], "condition");
  EXPECT_EQ(s.j["current"], "joint");
  EXPECT_EQ(participant("POST", me + "/submit", json{{"condition", "independent"}, {"proxies", proxies}}).status, 409);

  // Joint: environment must be null; a run plans every environment.
  EXPECT_EQ(participant("POST", me + "/events", slider("train-1", "road", -0.5)).status, 400);
  EXPECT_EQ(participant("POST", me + "/events", slider(nullptr, "lava", -0.8)).status, 200);
  run = participant("POST", me + "/run", json{{"environment", nullptr}});
  ASSERT_EQ(run.status, 200) << run.body;
  EXPECT_EQ(run.j["plans"].size(), 5u);
  EXPECT_EQ(run.j["runs"], 1);
  s = participant("GET", me);
  EXPECT_EQ(s.j["proxy"]["lava"], -0.8);
  EXPECT_EQ(s.j["runs"], 1);
  EXPECT_EQ(participant("POST", me + "/submit", json{{"condition", "joint"}, {"proxies", proxies}}).status, 400);
  EXPECT_EQ(participant("POST", me + "/submit", json{{"condition", "joint"}, {"proxy", all_weights(-0.45)}}).status,
            409);
  s = participant("POST", me + "/submit", json{{"condition", "joint"}, {"proxy", participant("GET", me).j["proxy"]}});
  ASSERT_EQ(s.status, 200) << s.body;
  EXPECT_EQ(s.j["stage"], "questionnaire");
  EXPECT_EQ(participant("POST", me + "/run", json{{"environment", nullptr}}).status, 409);

  // Questionnaire: both conditions, q1..q6 integers in 1..7.
  json answers = {{"independent", {{"q1", 7}, {"q2", 1}, {"q3", 6}, {"q4", 5}, {"q5", 2}, {"q6", 3}}},
                  {"joint", {{"q1", 2}, {"q2", 6}, {"q3", 3}, {"q4", 2}, {"q5", 6}, {"q6", 7}}}};
  auto changed = [&](const std::string& c, const std::string& q, const json& v) {
    json a = answers;
    if (v.is_discarded())
      a[c].erase(q);
    else
      a[c][q] = v;
    return json{{"answers", a}};
  };
  const json gone = json::value_t::discarded;
  for (const json& bad :
       {changed("joint", "q1", 0), changed("joint", "q1", 8), changed("independent", "q6", 3.5),
        changed("joint", "q6", gone), changed("joint", "q7", 4), changed("joint", "q2", "5"),
        json{{"answers", {{"independent", answers["independent"]}}}}, json{{"answers", answers}, {"more", 1}}, [&] {
          json a = answers;
          a["both"] = answers["joint"];
          return json{{"answers", a}};
        }()})
    EXPECT_EQ(participant("POST", me + "/questionnaire", bad).status, 400) << bad.dump();
  Reply empty = participant("POST", me + "/questionnaire", std::string());  // Content-Length: 0
  EXPECT_EQ(empty.status, 400) << empty.body;
  EXPECT_NE(empty.j.value("error", "").find("\"answers\""), std::string::npos) << empty.body;
  EXPECT_NE(empty.j.value("error", "").find("empty body"), std::string::npos) << empty.body;
  s = participant("POST", me + "/questionnaire", json{{"answers", answers}});
  ASSERT_EQ(s.status, 200) << s.body;
  EXPECT_EQ(s.j["stage"], "done");
  for (const std::string a : {"/start", "/events", "/run", "/submit", "/questionnaire"})
    EXPECT_EQ(participant("POST", me + a, json{{"answers", answers}}).status, 409) << a;
  EXPECT_EQ(participant("GET", me).j["stage"], "done");

  // Nothing secret or foreign reached the participant.
  scan({people[1].first, people[1].second, study, kAdmin});

  // The admin sees the truth, the stages, and (once scored) the regret.
  json d = wait_scored(study, 2);
  EXPECT_EQ(d["truth"], truth_json());
  EXPECT_EQ(d["participants"][0]["stage"], "done");
  EXPECT_EQ(d["participants"][1]["stage"], "instructions");
  EXPECT_EQ(d["participants"][0]["regret"]["independent"]["state"], "done") << d.dump();
  EXPECT_TRUE(d["participants"][0]["regret"]["joint"]["nominal"].is_number());
  EXPECT_EQ(admin("GET", "/api/admin/studies").j["studies"][0]["completed"], 1);

  // Export: two rows per participant; the measures of the flow above.
  Reply csv = admin("GET", "/api/admin/studies/" + study + "/export?format=csv");
  ASSERT_EQ(csv.status, 200);
  int lines = 0;
  for (std::size_t i = csv.body.find("\r\n"); i != std::string::npos; i = csv.body.find("\r\n", i + 2)) ++lines;
  EXPECT_EQ(lines, 5);  // header + 2 participants × 2 conditions
  Reply ex = admin("GET", "/api/admin/studies/" + study + "/export?format=json");
  ASSERT_EQ(ex.status, 200);
  EXPECT_EQ(ex.j["format"], "ird.study_export");
  ASSERT_EQ(ex.j["rows"].size(), 4u);
  const json& ind = ex.j["rows"][0];
  EXPECT_EQ(ind["condition"], "independent");
  EXPECT_EQ(ind["runs_total"], 3);
  EXPECT_EQ(ind["runs"]["train-1"], 2);
  EXPECT_EQ(ind["slider_events"], 3);
  EXPECT_EQ(ind["reversals"]["train-1"]["road"], 1);  // -0.525 → -0.3 → -0.2 → -0.6
  EXPECT_EQ(ind["likert"]["q1"], 7);
  EXPECT_TRUE(ind["regret"]["nominal"].is_number());
  EXPECT_TRUE(ind["regret"]["augmented"].is_null());
  EXPECT_TRUE(ind["total_seconds"].is_number());
  const json& joint = ex.j["rows"][1];
  EXPECT_EQ(joint["condition"], "joint");
  EXPECT_EQ(joint["runs"]["joint"], 1);
  EXPECT_EQ(joint["proxies"]["proxy"]["lava"], -0.8);    // the logged slider
  EXPECT_EQ(joint["proxies"]["proxy"]["road"], -0.525);  // never moved: the middle
  EXPECT_TRUE(joint["regret"]["augmented"].is_number());
  EXPECT_TRUE(ex.j["rows"][2]["total_seconds"].is_null());
}

// The admin page's results: a row per participant as they finish, the analysis once two are
// complete (by the code of `ird analyze`, checked here against a paired t computed from the
// JSON export), the report; and the bad requests.
TEST_F(StudyApi, AnalysisAndReportOfTheCompleteParticipants) {
  // A participant through the whole study: one joint slider change (`lava`), one Run per
  // condition, the logged sliders submitted, then `answers`.
  auto finish = [&](const std::string& token, double lava, const json& answers) {
    const std::string me = "/api/study/" + token;
    ASSERT_EQ(participant("POST", me + "/start").status, 200);
    for (int part = 0; part < 2; ++part) {
      const json s = participant("GET", me).j;
      if (s["current"] == "independent") {
        ASSERT_EQ(participant("POST", me + "/run", json{{"environment", "train-1"}}).status, 200);
        ASSERT_EQ(
            participant("POST", me + "/submit", json{{"condition", "independent"}, {"proxies", s["proxies"]}}).status,
            200);
      } else {
        ASSERT_EQ(participant("POST", me + "/events", slider(nullptr, "lava", lava)).status, 200);
        ASSERT_EQ(participant("POST", me + "/run", json{{"environment", nullptr}}).status, 200);
        const json proxy = participant("GET", me).j["proxy"];
        ASSERT_EQ(participant("POST", me + "/submit", json{{"condition", "joint"}, {"proxy", proxy}}).status, 200);
      }
    }
    ASSERT_EQ(participant("POST", me + "/questionnaire", json{{"answers", answers}}).status, 200);
  };
  const json answers[2] = {{{"independent", {{"q1", 7}, {"q2", 1}, {"q3", 6}, {"q4", 5}, {"q5", 2}, {"q6", 3}}},
                            {"joint", {{"q1", 2}, {"q2", 6}, {"q3", 3}, {"q4", 2}, {"q5", 6}, {"q6", 7}}}},
                           {{"independent", {{"q1", 5}, {"q2", 3}, {"q3", 6}, {"q4", 6}, {"q5", 1}, {"q6", 2}}},
                            {"joint", {{"q1", 4}, {"q2", 4}, {"q3", 5}, {"q4", 3}, {"q5", 3}, {"q6", 4}}}}};
  auto ease = [](const json& q) {
    return (q["q1"].get<int>() + 8 - q["q2"].get<int>() + q["q3"].get<int>() + q["q4"].get<int>() + 8 -
            q["q5"].get<int>() + 8 - q["q6"].get<int>()) /
           6.0;
  };

  // Bad requests: an unknown study (404), a study without participants (409), a query (400).
  Reply r = admin("GET", "/api/admin/studies/no-such-study/analysis");
  EXPECT_EQ(r.status, 404) << r.body;
  EXPECT_NE(r.j["error"].get<std::string>().find("no study \"no-such-study\""), std::string::npos) << r.body;
  EXPECT_EQ(admin("GET", "/api/admin/studies/no-such-study/report").status, 404);
  auto [empty, nobody] = create(0, "independent_first");
  for (const std::string route : {"/analysis", "/report"}) {
    r = admin("GET", "/api/admin/studies/" + empty + route);
    EXPECT_EQ(r.status, 409) << route << ": " << r.body;
    EXPECT_NE(r.j["error"].get<std::string>().find("has no participants yet"), std::string::npos) << r.body;
  }
  auto [study, people] = create(3, "independent_first");
  r = admin("GET", "/api/admin/studies/" + study + "/analysis?format=csv");
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.j["error"].get<std::string>().find("unknown parameter \"format\""), std::string::npos) << r.body;

  // Nobody has finished: a row per participant, no analysis, no report.
  r = admin("GET", "/api/admin/studies/" + study + "/analysis");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.j["complete"], 0);
  EXPECT_EQ(r.j["minimum"], kAnalysisMinimumParticipants);
  ASSERT_EQ(r.j["participants"].size(), 3u);
  EXPECT_EQ(r.j["participants"][0]["stage"], "instructions");
  EXPECT_TRUE(r.j["participants"][0]["conditions"]["joint"]["total_seconds"].is_null());
  EXPECT_TRUE(r.j["analysis"].is_null());
  EXPECT_TRUE(r.j["figures"].empty());

  finish(people[0].second, -0.8, answers[0]);
  wait_scored(study, 2);
  r = admin("GET", "/api/admin/studies/" + study + "/analysis");
  EXPECT_EQ(r.j["complete"], 1);
  EXPECT_TRUE(r.j["analysis"].is_null());
  const json& first = r.j["participants"][0]["conditions"];
  EXPECT_EQ(first["independent"]["regret_state"], "done");
  EXPECT_TRUE(first["joint"]["regret_augmented"].is_number());
  EXPECT_EQ(first["joint"]["likert"], json({2, 6, 3, 2, 6, 7}));
  EXPECT_DOUBLE_EQ(first["joint"]["ease_of_use"].get<double>(), ease(answers[0]["joint"]));
  r = admin("GET", "/api/admin/studies/" + study + "/report");
  EXPECT_EQ(r.status, 409);
  EXPECT_NE(r.j["error"].get<std::string>().find("needs 2 complete participants"), std::string::npos) << r.body;
  EXPECT_NE(r.j["error"].get<std::string>().find("has 1 so far"), std::string::npos) << r.body;

  // Two complete: the analysis, its figures and the report.
  finish(people[1].second, -0.3, answers[1]);
  wait_scored(study, 4);
  r = admin("GET", "/api/admin/studies/" + study + "/analysis");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.j["complete"], 2);
  const json& a = r.j["analysis"];
  ASSERT_TRUE(a.is_object()) << r.body;
  EXPECT_EQ(a["format"], "ird.analysis");
  EXPECT_EQ(a["participants"], 2);
  ASSERT_EQ(a["excluded"].size(), 1u);  // the third participant, not started
  EXPECT_EQ(a["excluded"][0]["participant"], people[2].first);
  EXPECT_NE(a["excluded"][0]["why"].get<std::string>().find("not submitted (stage instructions)"), std::string::npos);
  ASSERT_FALSE(r.j["figures"].empty());
  EXPECT_EQ(r.j["figures"][0]["file"], "conditions.svg");
  EXPECT_EQ(r.j["figures"][0]["svg"].get<std::string>().rfind("<svg", 0), 0u);
  // Ease of use: the condition effect is the paired t² of the answers' means, computed here.
  const double d0 = ease(answers[0]["independent"]) - ease(answers[0]["joint"]);
  const double d1 = ease(answers[1]["independent"]) - ease(answers[1]["joint"]);
  const double mean = (d0 + d1) / 2, sd = std::abs(d0 - d1) / std::sqrt(2.0);
  const double t = mean / (sd / std::sqrt(2.0));
  int checked = 0;
  for (const auto& e : a["anova"])
    if (e["measure"] == "ease_of_use" && e["effect"] == "condition") {
      ASSERT_EQ(e["status"], "ok") << e.dump();
      EXPECT_NEAR(e["F"].get<double>(), t * t, 1e-9 * t * t);
      EXPECT_EQ(e["df2"], 1);
      ++checked;
    }
  EXPECT_EQ(checked, 1);
  EXPECT_NEAR(a["measures"]["ease_of_use"]["joint"]["mean"].get<double>(),
              (ease(answers[0]["joint"]) + ease(answers[1]["joint"])) / 2, 1e-12);
  // Time: the means of the JSON export's rows.
  Reply ex = admin("GET", "/api/admin/studies/" + study + "/export?format=json");
  double seconds = 0;
  for (const auto& row : ex.j["rows"])
    if (row["condition"] == "joint" && row["total_seconds"].is_number()) seconds += row["total_seconds"].get<double>();
  EXPECT_NEAR(a["measures"]["total_seconds"]["joint"]["mean"].get<double>(), seconds / 2, 1e-9);

  r = admin("GET", "/api/admin/studies/" + study + "/report");
  ASSERT_EQ(r.status, 200) << r.body;
  httplib::Headers h{{"Authorization", "Bearer " + kAdmin}};
  auto raw = client_->Get(("/api/admin/studies/" + study + "/report").c_str(), h);
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->get_header_value("Content-Type").rfind("text/html", 0), 0u);
  EXPECT_EQ(raw->get_header_value("Content-Disposition"), "attachment; filename=\"analysis-" + study + ".html\"");
  EXPECT_NE(r.body.find("<b>2</b> complete participants"), std::string::npos);
  EXPECT_NE(r.body.find("<svg"), std::string::npos);
  EXPECT_EQ(r.body.find("<script"), std::string::npos);
}

// Restarting the server on the same database keeps studies, stages, the log, and finishes
// scoring left unfinished.
TEST_F(StudyApi, StudiesSurviveARestart) {
  auto [study, people] = create(2, "counterbalanced");
  const std::string me = "/api/study/" + people[1].second;  // index 1: joint first
  ASSERT_EQ(participant("POST", me + "/start").j["current"], "joint");
  ASSERT_EQ(participant("POST", me + "/events", slider(nullptr, "grass", -0.7)).status, 200);
  json logged = participant("GET", me).j["proxy"];
  ASSERT_EQ(participant("POST", me + "/submit", json{{"condition", "joint"}, {"proxy", logged}}).status, 200);
  stop();
  start();
  Reply s = participant("GET", me);
  ASSERT_EQ(s.status, 200) << s.body;
  EXPECT_EQ(s.j["stage"], "condition");
  EXPECT_EQ(s.j["current"], "independent");
  EXPECT_EQ(s.j["position"], 2);
  json d = wait_scored(study, 1);
  EXPECT_EQ(d["participants"][1]["regret"]["joint"]["state"], "done") << d.dump();
  Reply ex = admin("GET", "/api/admin/studies/" + study + "/export?format=json");
  EXPECT_EQ(ex.j["rows"][2]["condition"], "joint");
  EXPECT_EQ(ex.j["rows"][2]["slider_events"], 1);
  EXPECT_EQ(ex.j["rows"][2]["position"], 1);
}

}  // namespace
}  // namespace ird::studio

namespace ird::studio {
namespace {

// Issue 9, item 7: a study's own consent and instructions pages, an optional comment after the
// questionnaire (stored and exported), and a warning for true weights on the proxy space's edge.
TEST_F(StudyApi, ConsentInstructionsCommentAndEdgeWarnings) {
  json edge = truth_json();
  edge["lava"] = -1.0;   // the proxy space's lower side
  edge["road"] = -0.06;  // within 5 % of its upper side (-0.05)
  Reply r = admin("POST", "/api/admin/studies",
                  {{"title", "t"},
                   {"project", "grid"},
                   {"truth", edge},
                   {"order", "independent_first"},
                   {"participants", 1},
                   {"consent", "I agree that my slider moves are recorded."},
                   {"instructions", "Make the robot avoid lava."}});
  ASSERT_EQ(r.status, 201) << r.body;
  ASSERT_EQ(r.j["warnings"].size(), 2u) << r.j.dump();
  EXPECT_NE(r.j["warnings"].dump().find("truth.lava"), std::string::npos);
  EXPECT_NE(r.j["warnings"].dump().find("truth.road"), std::string::npos);
  const std::string study = r.j["study"];
  EXPECT_EQ(admin("GET", "/api/admin/studies/" + study).j["warnings"].size(), 2u);
  // A truth inside the space: no warning.
  Reply inside = admin("POST", "/api/admin/studies",
                       {{"title", "t"}, {"project", "grid"}, {"truth", truth_json()}, {"order", "independent_first"}});
  EXPECT_EQ(inside.j["warnings"].size(), 0u);
  EXPECT_EQ(admin("POST", "/api/admin/studies",
                  {{"title", "t"},
                   {"project", "grid"},
                   {"truth", truth_json()},
                   {"order", "independent_first"},
                   {"consent", std::string(20001, 'x')}})
                .status,
            400);

  const std::string me = "/api/study/" + r.j["participants"][0]["link"].get<std::string>().substr(7);
  Reply s = participant("GET", me);
  EXPECT_EQ(s.j["consent"], "I agree that my slider moves are recorded.");
  EXPECT_EQ(s.j["instructions"], "Make the robot avoid lava.");
  EXPECT_EQ(participant("POST", me + "/start").status, 400);  // consent not given
  EXPECT_EQ(participant("POST", me + "/start", json{{"consent", false}}).status, 400);
  EXPECT_EQ(participant("POST", me + "/start", json{{"consent", "yes"}}).status, 400);
  ASSERT_EQ(participant("POST", me + "/start", json{{"consent", true}}).status, 200);
  for (int k = 0; k < 2; ++k) {
    s = participant("GET", me);
    json body = {{"condition", s.j["current"]}};
    if (s.j["current"] == "joint")
      body["proxy"] = s.j["proxy"];
    else
      body["proxies"] = s.j["proxies"];
    ASSERT_EQ(participant("POST", me + "/submit", body).status, 200);
  }
  json answers = {{"independent", {{"q1", 1}, {"q2", 2}, {"q3", 3}, {"q4", 4}, {"q5", 5}, {"q6", 6}}},
                  {"joint", {{"q1", 6}, {"q2", 5}, {"q3", 4}, {"q4", 3}, {"q5", 2}, {"q6", 1}}}};
  EXPECT_EQ(participant("POST", me + "/questionnaire", json{{"answers", answers}, {"comment", std::string(5001, 'c')}})
                .status,
            400);
  const std::string comment = "The joint sliders were hard, \"really\", to tune.";
  ASSERT_EQ(participant("POST", me + "/questionnaire", json{{"answers", answers}, {"comment", comment}}).status, 200);
  Reply ex = admin("GET", "/api/admin/studies/" + study + "/export?format=json");
  ASSERT_EQ(ex.j["rows"].size(), 2u);
  EXPECT_EQ(ex.j["rows"][0]["comment"], comment);
  Reply csv = admin("GET", "/api/admin/studies/" + study + "/export?format=csv");
  EXPECT_NE(csv.body.find("\"The joint sliders were hard, \"\"really\"\", to tune.\""), std::string::npos) << csv.body;
}

}  // namespace
}  // namespace ird::studio
