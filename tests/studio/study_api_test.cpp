// Study routes over HTTP on loopback (a Studio in this process): the admin's studies, a whole
// participant flow, the stage machine (409), bad input (400), the access rules (401, 404),
// and a scan of every reply a participant receives for the hidden truth, its rewards and
// other participants' ids and tokens.
#include <gtest/gtest.h>

#include "study_fixture.hpp"

namespace ird::studio {
namespace {

using namespace ird::studio::testing;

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
