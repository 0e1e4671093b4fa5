// The admin's analysis of a study over HTTP: results, the analysis of the complete
// participants and its report (the same as `ird analyze` on the export), and their errors.
#include <gtest/gtest.h>

#include "study_fixture.hpp"

namespace ird::studio {
namespace {

using namespace ird::studio::testing;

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

}  // namespace
}  // namespace ird::studio
