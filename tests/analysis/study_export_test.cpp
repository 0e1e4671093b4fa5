// The export reader: today's studio columns read exactly (CSV and JSON), factor columns,
// and every kind of bad input named by row and column.
#include <gtest/gtest.h>

#include "analysis/export_fixture.hpp"
#include "ird/analysis/study_export.hpp"
#include "ird/studies/study_measures.hpp"

namespace ird::analysis {
namespace {

using testing::csv;
using testing::participant;
using testing::Row;

std::string error_of(const std::string& text) {
  try {
    parse_study_csv(text, "export.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyExport, ReadsTheStudiosOwnCsv) {
  // A row written by the studio's exporter itself, so the reader follows today's columns.
  ird::ExportRow r;
  r.study = "s1";
  r.participant = "p-1";
  r.stage = "done";
  r.measures.condition = ird::DesignMode::kJoint;
  r.measures.position = 2;
  r.measures.started_ms = 1000;
  r.measures.submitted_ms = 61500;
  r.measures.total_seconds = 60.5;
  r.measures.runs_total = 7;
  r.regret.state = ird::RegretState::State::kDone;
  r.regret.score.nominal = 0.25;
  r.regret.score.augmented = 0.125;
  r.regret.score.risk_averse = 0.375;
  r.regret.score.sampler_status = "ok";
  r.likert = std::array<int, 6>{1, 2, 3, 4, 5, 6};
  r.proxies = json{{"format", "ird.proxies"}, {"note", "a, \"quoted\" value"}};
  ird::ExportRow pending = r;
  pending.participant = "p-2";
  pending.regret.state = ird::RegretState::State::kPending;
  pending.likert.reset();
  const std::string text = ird::export_csv({r, pending}, {"east", "west"}, {"road", "lava"});
  const StudyExport e = parse_study_csv(text, "study.csv");
  ASSERT_EQ(e.records.size(), 2u);
  EXPECT_TRUE(e.factor_names.empty());
  const StudyRecord& a = e.records[0];
  EXPECT_EQ(a.row, "row 2");
  EXPECT_EQ(a.participant, "p-1");
  EXPECT_EQ(a.condition, "joint");
  EXPECT_EQ(*a.total_seconds, 60.5);
  EXPECT_EQ(*a.runs_total, 7);
  EXPECT_EQ(*a.regret_nominal, 0.25);
  EXPECT_EQ(*a.regret_augmented, 0.125);
  EXPECT_EQ(*a.regret_risk_averse, 0.375);
  ASSERT_TRUE(a.likert);
  EXPECT_EQ((*a.likert)[5], 6);
  const StudyRecord& b = e.records[1];
  EXPECT_EQ(b.regret_state, "pending");
  EXPECT_FALSE(b.regret_nominal);
  EXPECT_FALSE(b.likert);

  // The studio's JSON export of the same rows reads the same.
  json doc = {{"format", "ird.study_export"}, {"rows", {ird::export_row_json(r), ird::export_row_json(pending)}}};
  const StudyExport j = parse_study_json(doc, "study.json");
  ASSERT_EQ(j.records.size(), 2u);
  EXPECT_EQ(j.records[0].row, "rows[0]");
  EXPECT_EQ(*j.records[0].regret_augmented, 0.125);
  EXPECT_EQ(*j.records[0].total_seconds, 60.5);
  EXPECT_EQ((*j.records[0].likert)[2], 3);
  EXPECT_EQ(j.records[1].regret_state, "pending");
  EXPECT_FALSE(j.records[1].likert);
}

TEST(StudyExport, ExtraColumnsAreFactors) {
  auto rows = participant("p1", 100, 200, 0.1, 0.3, 0.2, {{"num_envs", "3"}, {"feasible_size", "large"}});
  const StudyExport e = parse_study_csv(csv(rows, {"num_envs", "feasible_size"}), "x.csv");
  EXPECT_EQ(e.factor_names, (std::vector<std::string>{"num_envs", "feasible_size"}));
  EXPECT_EQ(e.records[1].factors.at("feasible_size"), "large");
  // seconds_<env>, runs_<env>, reversals_<feature> are the studio's, not factors.
  for (const auto& f : e.factor_names) EXPECT_EQ(f.find("seconds_"), std::string::npos);
  // A participant's free-text comment is the studio's column, not a factor.
  auto with_comment = rows;
  with_comment[0].factors["comment"] = "\"slow, but \"\"fine\"\"\"";  // as written in the CSV: quoted
  with_comment[1].factors["comment"] = "";
  const std::string commented = csv(with_comment, {"num_envs", "comment", "feasible_size"});
  const StudyExport c = parse_study_csv(commented, "c.csv");
  EXPECT_EQ(c.factor_names, (std::vector<std::string>{"num_envs", "feasible_size"}));
  EXPECT_EQ(c.records[0].factors.at("num_envs"), "3");
  EXPECT_EQ(c.records[1].factors.at("feasible_size"), "large");
  // LF line ends read the same as CRLF.
  std::string lf = csv(rows, {"num_envs", "feasible_size"});
  for (std::size_t p; (p = lf.find("\r\n")) != std::string::npos;) lf.erase(p, 1);
  EXPECT_EQ(parse_study_csv(lf, "x.csv").records.size(), 2u);
}

TEST(StudyExport, BadInputNamesRowAndColumn) {
  auto rows = participant("p1", 100, 200, 0.1, 0.3, 0.2);
  const std::string good = csv(rows);
  // A misspelt column: named, with the likely intended one.
  std::string bad = good;
  bad.replace(bad.find("total_seconds"), 13, "total_secnds");
  EXPECT_NE(error_of(bad).find("row 1: missing column total_seconds (is \"total_secnds\" a misspelling"),
            std::string::npos)
      << error_of(bad);
  // A missing column.
  bad = good;
  bad.replace(bad.find(",runs_total"), 11, "");
  EXPECT_NE(error_of(bad).find("missing column runs_total"), std::string::npos) << error_of(bad);
  // A non-numeric value.
  auto r2 = rows;
  r2[1].total_seconds = "12s";
  EXPECT_NE(error_of(csv(r2)).find("export.csv: row 3, column total_seconds: expected a number"), std::string::npos)
      << error_of(csv(r2));
  r2 = rows;
  r2[0].likert[3] = "9";
  EXPECT_NE(error_of(csv(r2)).find("row 2, column q4: expected an integer 1..7, got \"9\""), std::string::npos);
  r2 = rows;
  r2[0].likert[1] = "";
  EXPECT_NE(error_of(csv(r2)).find("row 2, column q2: empty although"), std::string::npos);
  // A bad condition.
  r2 = rows;
  r2[1].condition = "jointly";
  EXPECT_NE(error_of(csv(r2)).find("row 3, column condition: expected \"independent\" or \"joint\", got \"jointly\""),
            std::string::npos);
  // A participant listed twice for one condition.
  r2 = rows;
  r2.push_back(rows[0]);
  EXPECT_NE(error_of(csv(r2)).find("row 4, column participant: participant \"p1\" is listed twice for condition "
                                   "independent (first in row 2)"),
            std::string::npos)
      << error_of(csv(r2));
  // A factor whose level differs between a participant's rows, or is empty.
  auto f = participant("p1", 100, 200, 0.1, 0.3, 0.2, {{"num_envs", "3"}});
  f[1].factors["num_envs"] = "5";
  EXPECT_NE(error_of(csv(f, {"num_envs"})).find("row 3, column num_envs: participant \"p1\" has num_envs = \"5\""),
            std::string::npos);
  f[1].factors["num_envs"] = "";
  EXPECT_NE(error_of(csv(f, {"num_envs"})).find("row 3, column num_envs: expected a level"), std::string::npos);
  // A done regret without its value; a row of the wrong width; an unknown regret state.
  r2 = rows;
  r2[1].augmented = "";
  EXPECT_NE(error_of(csv(r2)).find("row 3, column regret_augmented: empty although regret_state is done"),
            std::string::npos);
  // Risk-averse regret is all or nothing: empty in one done row while another has it.
  r2 = rows;
  r2[1].risk_averse = "";
  EXPECT_NE(error_of(csv(r2)).find("row 3, column regret_risk_averse: empty although regret_state is done (row 2 has"),
            std::string::npos)
      << error_of(csv(r2));
  r2[0].risk_averse = "";
  EXPECT_EQ(error_of(csv(r2)), "");
  EXPECT_NE(error_of(good + "s1,p9\r\n").find("row 4: 2 fields, expected"), std::string::npos);
  r2 = rows;
  r2[0].regret_state = "finished";
  EXPECT_NE(error_of(csv(r2)).find("row 2, column regret_state"), std::string::npos);
  EXPECT_NE(error_of("").find("empty file"), std::string::npos);
  EXPECT_NE(error_of(good + "\"open").find("not closed"), std::string::npos);
}

TEST(StudyExport, BadJsonNamesTheField) {
  auto check = [](const json& doc, const std::string& expect) {
    try {
      parse_study_json(doc, "e.json");
      ADD_FAILURE() << "accepted: " << doc.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  };
  json row = {{"participant", "p"}, {"condition", "joint"}, {"total_seconds", 3},
              {"runs_total", 1},    {"regret", nullptr},    {"likert", nullptr}};
  check({{"format", "ird.weights"}, {"rows", json::array()}}, "format: expected \"ird.study_export\"");
  json r = row;
  r["total_seconds"] = "3";
  check({{"format", "ird.study_export"}, {"rows", {r}}}, "e.json: rows[0].total_seconds: expected a number");
  r = row;
  r["condition"] = "both";
  check({{"format", "ird.study_export"}, {"rows", {r}}}, "rows[0], column condition");
  r = row;
  r["likert"] = {{"q1", 1}};
  check({{"format", "ird.study_export"}, {"rows", {r}}}, "rows[0].likert.q2: missing");
  r = row;
  r.erase("runs_total");
  check({{"format", "ird.study_export"}, {"rows", {r}}}, "rows[0]: missing field runs_total");
}

}  // namespace
}  // namespace ird::analysis
