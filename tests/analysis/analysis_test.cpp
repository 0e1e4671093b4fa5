// The analysis of an export: which measure is which, exclusions, factors, the JSON, the
// figures and the report, each checked against the statistics computed directly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <regex>

#include "analysis/export_fixture.hpp"
#include "ird/analysis/analysis.hpp"
#include "ird/analysis/figures.hpp"
#include "ird/analysis/report.hpp"

namespace ird::analysis {
namespace {

using testing::csv;
using testing::participant;
using testing::Row;

const MeasureAnalysis& measure(const StudyAnalysis& a, const std::string& name) {
  for (const auto& m : a.measures)
    if (m.measure == name) return m;
  throw std::runtime_error("no measure " + name);
}

const Effect& effect(const MeasureAnalysis& m, const std::string& name) {
  for (const auto& e : m.anova)
    if (e.name == name) return e;
  throw std::runtime_error("no effect " + name);
}

// n participants with seeded random measures; joint slower and worse by `shift`.
std::vector<Row> random_study(int n, double shift, std::uint64_t seed,
                              const std::vector<std::pair<std::string, std::vector<std::string>>>& factors = {}) {
  Rng rng(seed);
  std::normal_distribution<double> z(0, 1);
  std::vector<Row> rows;
  for (int i = 0; i < n; ++i) {
    std::map<std::string, std::string> f;
    for (const auto& [name, levels] : factors) f[name] = levels[i % levels.size()];
    const double t = 200 + 30 * z(rng), r = 0.5 + 0.1 * z(rng);
    auto p = participant("p" + std::to_string(i), t, t + shift * 60 + 20 * z(rng), r, r + shift * 0.2 + 0.05 * z(rng),
                         r + shift * 0.1 + 0.05 * z(rng), f);
    rows.insert(rows.end(), p.begin(), p.end());
  }
  return rows;
}

TEST(Analysis, MeasuresAreTheStudiosColumns) {
  std::vector<Row> rows;
  for (auto p : {participant("a", 100, 300, 0.1, 0.5, 0.3), participant("b", 200, 260, 0.2, 0.4, 0.35),
                 participant("c", 150, 400, 0.15, 0.6, 0.2)})
    rows.insert(rows.end(), p.begin(), p.end());
  const StudyAnalysis a = analyze_study(parse_study_csv(csv(rows), "x.csv"));
  ASSERT_EQ(a.participants.size(), 3u);
  EXPECT_TRUE(a.excluded.empty());
  const auto& time = measure(a, "total_seconds").overall;
  EXPECT_NEAR(time.condition[0].mean, 150, 1e-12);
  EXPECT_NEAR(time.condition[1].mean, (300 + 260 + 400) / 3.0, 1e-12);
  EXPECT_NEAR(time.relative_change, (320 - 150) / 320.0, 1e-12);
  // IRD-augmented: joint's augmented against independent's nominal.
  const auto& aug = measure(a, "regret_augmented").overall;
  EXPECT_NEAR(aug.condition[0].mean, 0.15, 1e-12);
  EXPECT_NEAR(aug.condition[1].mean, (0.3 + 0.35 + 0.2) / 3, 1e-12);
  EXPECT_NEAR(measure(a, "regret_nominal").overall.condition[1].mean, 0.5, 1e-12);
  // Ease of use: Q2, Q5, Q6 reversed. Independent 5,3,5,4,2,3 → 5,5,5,4,6,5; joint 3,5,2,3,5,6 → 3,3,2,3,3,2.
  EXPECT_NEAR(measure(a, "ease_of_use").overall.condition[0].mean, 5, 1e-12);
  EXPECT_NEAR(measure(a, "ease_of_use").overall.condition[1].mean, 16 / 6.0, 1e-12);
  // The condition effect of each measure is the paired t² of its columns; runs (5 in every
  // row) and ease of use (the same answers in every row) have no variance, so no test.
  int tested = 0;
  for (const auto& m : a.measures) {
    const Effect& e = effect(m, "condition");
    const PairedT& t = m.contrasts[0].second;
    if (m.measure == "runs_total" || m.measure == "ease_of_use") {
      EXPECT_FALSE(e.ok) << m.measure;
      EXPECT_NE(e.why.find("no variation"), std::string::npos) << m.measure << ": " << e.why;
      continue;
    }
    ASSERT_TRUE(e.ok) << m.measure << ": " << e.why;
    EXPECT_NEAR(e.F, t.t * t.t, 1e-9 * e.F) << m.measure;
    EXPECT_NEAR(e.p, t.p, 1e-12) << m.measure;
    ++tested;
  }
  EXPECT_EQ(tested, 4);
}

TEST(Analysis, RiskAverseRegretMayBeAbsentFromTheWholeStudy) {
  // A study that did not plan risk-averse (the arm study file): every other measure as with it.
  auto rows = random_study(8, 1, 4);
  auto without = rows;
  for (auto& r : without) r.risk_averse = "";
  const StudyAnalysis a = analyze_study(parse_study_csv(csv(rows), "with.csv"));
  const StudyAnalysis b = analyze_study(parse_study_csv(csv(without), "without.csv"));
  EXPECT_EQ(b.participants.size(), 8u);
  EXPECT_TRUE(b.excluded.empty());
  for (const char* m : {"total_seconds", "regret_nominal", "regret_augmented"}) {  // runs: all alike here
    EXPECT_EQ(effect(measure(a, m), "condition").F, effect(measure(b, m), "condition").F) << m;
    EXPECT_TRUE(effect(measure(b, m), "condition").ok) << m;
  }
  ASSERT_TRUE(effect(measure(a, "regret_risk_averse"), "condition").ok);
  const Effect& none = effect(measure(b, "regret_risk_averse"), "condition");
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.why.find("no risk-averse regret in this export"), std::string::npos) << none.why;
  EXPECT_EQ(measure(b, "regret_risk_averse").overall.condition[0].n, 0);
}

TEST(Analysis, IncompleteParticipantsAreListedNotDropped) {
  auto rows = random_study(4, 1, 1);
  // Answers that differ between participants (the fixture's are all alike, so ease of use
  // would have no variance and no test); the ease of use of each, computed here.
  std::vector<double> ease_ind, ease_joint;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int v = static_cast<int>(i / 2) + 1, joint = rows[i].condition == "joint";
    rows[i].likert = {std::to_string(v + 2 * joint),       std::to_string(7 - v),    std::to_string(v), "4",
                      std::to_string(1 + joint + (i % 3)), std::to_string(v + joint)};
    double sum = 0;
    for (int q = 0; q < 6; ++q) {
      const int x = std::stoi(rows[i].likert[q]);
      sum += (q == 1 || q == 4 || q == 5) ? 8 - x : x;
    }
    (joint ? ease_joint : ease_ind).push_back(sum / 6);
  }
  auto pending = participant("pending", 100, 200, 0.1, 0.2, 0.15);
  pending[1].regret_state = "running";
  pending[1].nominal = pending[1].augmented = pending[1].risk_averse = "";
  auto half = participant("half", 100, 200, 0.1, 0.2, 0.15);
  half.pop_back();
  auto unanswered = participant("quiet", 100, 200, 0.1, 0.2, 0.15);
  unanswered[0].likert = unanswered[1].likert = {"", "", "", "", "", ""};
  auto unsubmitted = participant("slow", 100, 200, 0.1, 0.2, 0.15);
  unsubmitted[1].total_seconds = "";
  unsubmitted[1].regret_state = unsubmitted[1].nominal = unsubmitted[1].augmented = unsubmitted[1].risk_averse = "";
  unsubmitted[1].stage = "condition";
  for (const auto* p : {&pending, &half, &unanswered, &unsubmitted}) rows.insert(rows.end(), p->begin(), p->end());
  const StudyAnalysis a = analyze_study(parse_study_csv(csv(rows), "x.csv"));
  // "quiet" is scored: in every measure but ease of use (a note says so).
  EXPECT_EQ(a.participants.size(), 5u);
  ASSERT_EQ(a.excluded.size(), 3u);
  EXPECT_EQ(a.excluded[0].first, "pending");
  EXPECT_NE(a.excluded[0].second.find("joint regret not scored (regret_state running)"), std::string::npos);
  EXPECT_NE(a.excluded[1].second.find("no joint row"), std::string::npos);
  EXPECT_NE(a.excluded[2].second.find("joint not submitted (stage condition)"), std::string::npos);
  ASSERT_EQ(a.notes.size(), 1u);
  EXPECT_NE(a.notes[0].find("left out of ease_of_use and Cronbach's alpha only: quiet"), std::string::npos);
  EXPECT_EQ(measure(a, "total_seconds").overall.condition[0].n, 5);
  EXPECT_EQ(measure(a, "ease_of_use").overall.condition[0].n, 4);
  // Ease of use over the four who answered: the paired t of the values computed above.
  const Effect& ease = effect(measure(a, "ease_of_use"), "condition");
  ASSERT_TRUE(ease.ok) << ease.why;
  EXPECT_EQ(ease.df2, 3);
  const PairedT t = paired_t(ease_ind, ease_joint);
  EXPECT_NEAR(ease.F, t.t * t.t, 1e-9 * ease.F);
  EXPECT_NEAR(measure(a, "ease_of_use").overall.condition[1].mean, summarize(ease_joint).mean, 1e-12);
  // Time keeps "quiet": its condition effect has five participants.
  EXPECT_EQ(effect(measure(a, "total_seconds"), "condition").df2, 4);
  EXPECT_EQ(a.cronbach.at("pooled").n, 8);
  EXPECT_EQ(a.cronbach.at("joint").n, 4);
  EXPECT_TRUE(a.cronbach.at("pooled").ok) << a.cronbach.at("pooled").why;
  const json j = analysis_json(a, {});
  EXPECT_EQ(j["participants"], 5);
  EXPECT_EQ(j["excluded"].size(), 3u);
  EXPECT_EQ(j["excluded"][1]["participant"], "half");
}

TEST(Analysis, TooSmallIsReportedNeverNaN) {
  const StudyAnalysis a = analyze_study(parse_study_csv(csv(participant("only", 100, 200, 0.1, 0.2, 0.15)), "x.csv"));
  const json j = analysis_json(a, {"conditions.svg"});
  const std::string text = j.dump();
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  int untestable = 0;
  for (const auto& e : j["anova"]) {
    EXPECT_EQ(e["status"], "not_testable");
    EXPECT_FALSE(e.contains("F"));
    EXPECT_FALSE(e["why"].get<std::string>().empty());
    ++untestable;
  }
  EXPECT_EQ(untestable, 6);
  EXPECT_TRUE(j["measures"]["total_seconds"]["independent"]["sem"].is_null());
  // One respondent per condition: no α; pooled over both conditions there are two.
  EXPECT_TRUE(j["likert"]["cronbach_alpha"]["independent"].is_null());
  EXPECT_NE(j["likert"]["not_testable"]["independent"].get<std::string>().find("fewer than 2"), std::string::npos);
  EXPECT_EQ(j["likert"]["n"]["pooled"], 2);
  // Every figure and the report are still written for an empty study.
  const StudyAnalysis none = analyze_study(StudyExport{"empty.csv", {}, {}});
  EXPECT_EQ(none.participants.size(), 0u);
  EXPECT_FALSE(study_figures(none).empty());
  EXPECT_NE(report_html(none, study_figures(none)).find("not testable"), std::string::npos);
}

TEST(Analysis, FactorsLevelsContrastsAndPosthoc) {
  auto rows = random_study(18, 1, 2, {{"num_envs", {"9", "3", "10"}}, {"site", {"lab"}}});
  const StudyAnalysis a = analyze_study(parse_study_csv(csv(rows, {"num_envs", "site"}), "x.csv"));
  ASSERT_EQ(a.factors.size(), 1u);                                             // site has one level: a note, no factor
  EXPECT_EQ(a.factors[0].levels, (std::vector<std::string>{"3", "9", "10"}));  // numeric order
  ASSERT_EQ(a.notes.size(), 1u);
  EXPECT_NE(a.notes[0].find("site"), std::string::npos);
  const MeasureAnalysis& m = measure(a, "total_seconds");
  std::vector<std::string> names;
  for (const auto& e : m.anova) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"condition", "num_envs", "condition:num_envs"}));
  for (const auto& e : m.anova) EXPECT_TRUE(e.ok) << e.name << ": " << e.why;
  EXPECT_EQ(effect(m, "condition").df2, 18 - 3);
  EXPECT_EQ(effect(m, "num_envs").df1, 2);
  // Tukey over 2 conditions × 3 levels: 15 pairs; contrasts overall + per level.
  ASSERT_TRUE(m.posthoc.ok);
  EXPECT_EQ(m.posthoc.pairs.size(), 15u);
  EXPECT_EQ(m.posthoc_cells[0].level.at("condition"), "independent");
  EXPECT_EQ(m.posthoc_cells[3].level.at("condition"), "joint");
  EXPECT_EQ(m.posthoc_cells[4].level.at("num_envs"), "9");
  ASSERT_EQ(m.contrasts.size(), 4u);
  EXPECT_EQ(m.contrasts[2].first.at("num_envs"), "9");
  EXPECT_EQ(m.contrasts[2].second.n, 6);
  // Each contrast is the paired t of that level's participants, computed here.
  std::vector<double> u, v;
  for (const auto& p : a.participants)
    if (p.factors.at("num_envs") == "9") {
      u.push_back(p.values[0][0]);
      v.push_back(p.values[0][1]);
    }
  EXPECT_NEAR(m.contrasts[2].second.t, paired_t(u, v).t, 1e-12);
  // Per-cell summaries, one per level.
  ASSERT_EQ(m.cells.size(), 3u);
  EXPECT_EQ(m.cells[2].level.at("num_envs"), "10");
  EXPECT_EQ(m.cells[2].condition[0].n, 6);
  const auto figures = study_figures(a);
  std::vector<std::string> files;
  for (const auto& f : figures) files.push_back(f.file);
  EXPECT_EQ(files, (std::vector<std::string>{"conditions.svg", "cells.svg", "sweep_num_envs.svg"}));
}

TEST(Analysis, RegressionsOnFeasibleSetColumns) {
  auto rows =
      random_study(12, 1, 4, {{"feasible_size", {"12", "40", "25", "33"}}, {"intersection_size", {"large", "small"}}});
  const StudyAnalysis a = analyze_study(parse_study_csv(csv(rows, {"feasible_size", "intersection_size"}), "x.csv"));
  ASSERT_EQ(a.regressions.size(), 2u);
  const RegressionResult& r = a.regressions[0];
  EXPECT_EQ(r.on, "feasible_size");
  EXPECT_EQ(r.condition, "independent");
  std::vector<double> x, y;
  for (const auto& p : a.participants) {
    x.push_back(std::stod(p.factors.at("feasible_size")));
    y.push_back(p.values[0][0]);
  }
  ASSERT_TRUE(r.fit.ok);
  EXPECT_NEAR(r.fit.slope, linear_regression(x, y).slope, 1e-12);
  EXPECT_EQ(r.fit.n, 12);
  // A categorical column cannot be regressed on: said so.
  EXPECT_FALSE(a.regressions[1].fit.ok);
  EXPECT_NE(a.regressions[1].fit.why.find("not numeric"), std::string::npos);
  const auto figures = study_figures(a);
  int scatters = 0;
  for (const auto& f : figures) scatters += f.file == "scatter_feasible_size.svg";
  EXPECT_EQ(scatters, 1);
}

// Simulated studies write each environment's feasible-set size and the intersection's: H3 is
// then fitted per participant × environment (the paper's F(1, 568)) and H4 on the intersection,
// and those columns are numbers of the training set, not factors.
TEST(Analysis, RegressionsOnTheTrainingSetsNumbers) {
  std::vector<Row> rows;
  std::vector<double> x3, y3, x4, y4;
  for (int i = 0; i < 8; ++i) {
    auto p = participant("p" + std::to_string(i), 100 + 7 * i, 150 + 11 * (i % 3), 0.1, 0.3, 0.2);
    const double fa = 0.05 + 0.02 * i, fb = 0.4 - 0.03 * (i % 4), both = 0.01 * (1 + i % 4);
    for (Row& r : p) {
      r.factors = {{"feasible_fraction_a", std::to_string(fa)},
                   {"feasible_fraction_b", std::to_string(fb)},
                   {"intersection_fraction", std::to_string(both)}};
    }
    // The fixture's independent rows spend 40 s in a and 50 s in b.
    x3.insert(x3.end(), {std::stod(std::to_string(fa)), std::stod(std::to_string(fb))});
    y3.insert(y3.end(), {40, 50});
    x4.push_back(std::stod(std::to_string(both)));
    y4.push_back(150 + 11 * (i % 3));
    rows.insert(rows.end(), p.begin(), p.end());
  }
  const StudyExport e =
      parse_study_csv(csv(rows, {"feasible_fraction_a", "feasible_fraction_b", "intersection_fraction"}), "x.csv");
  EXPECT_TRUE(e.factor_names.empty()) << "feasible_fraction_<env> and intersection_fraction are not factors";
  ASSERT_EQ(e.records.size(), 16u);
  EXPECT_EQ(e.records[0].seconds.at("b"), 50);
  const StudyAnalysis a = analyze_study(e);
  ASSERT_EQ(a.regressions.size(), 2u);
  const RegressionResult& h3 = a.regressions[0];
  EXPECT_EQ(h3.on, "feasible_fraction");
  EXPECT_EQ(h3.condition, "independent");
  ASSERT_TRUE(h3.fit.ok) << h3.fit.why;
  EXPECT_EQ(h3.fit.n, 16);  // 8 participants × 2 environments
  const Regression want3 = linear_regression(x3, y3);
  EXPECT_NEAR(h3.fit.slope, want3.slope, 1e-9);
  EXPECT_NEAR(h3.fit.F, want3.F, 1e-9);
  const RegressionResult& h4 = a.regressions[1];
  EXPECT_EQ(h4.on, "intersection_fraction");
  EXPECT_EQ(h4.condition, "joint");
  ASSERT_TRUE(h4.fit.ok) << h4.fit.why;
  EXPECT_EQ(h4.fit.n, 8);
  EXPECT_NEAR(h4.fit.slope, linear_regression(x4, y4).slope, 1e-9);
  // Not a number in the CSV: an error naming the row and the column.
  {
    std::vector<Row> bad = rows;
    bad[3].factors["feasible_fraction_b"] = "much";
    try {
      parse_study_csv(csv(bad, {"feasible_fraction_a", "feasible_fraction_b", "intersection_fraction"}), "x.csv");
      ADD_FAILURE() << "a feasible fraction that is not a number was read";
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find("x.csv: row 5, column feasible_fraction_b"), std::string::npos)
          << err.what();
    }
  }
  // Given for some participants only: said so, not fitted on a subset.
  rows[0].factors["intersection_fraction"] = rows[1].factors["intersection_fraction"] = "";
  rows[2].factors["feasible_fraction_a"] = rows[2].factors["feasible_fraction_b"] = "";
  const StudyAnalysis partial = analyze_study(
      parse_study_csv(csv(rows, {"feasible_fraction_a", "feasible_fraction_b", "intersection_fraction"}), "x.csv"));
  ASSERT_EQ(partial.regressions.size(), 2u);
  EXPECT_FALSE(partial.regressions[0].fit.ok);
  EXPECT_NE(partial.regressions[0].fit.why.find("some participants only"), std::string::npos);
  EXPECT_FALSE(partial.regressions[1].fit.ok);
  // The JSON export carries the same numbers.
  json doc = {{"format", "ird.study_export"}, {"rows", json::array()}};
  for (const StudyRecord& r : e.records) {
    auto num = [](const std::optional<double>& x) { return x ? json(*x) : json(nullptr); };
    json row = {{"participant", r.participant},
                {"condition", r.condition},
                {"total_seconds", *r.total_seconds},
                {"runs_total", *r.runs_total},
                {"regret",
                 {{"state", "done"},
                  {"nominal", num(r.regret_nominal)},
                  {"augmented", num(r.regret_augmented)},
                  {"risk_averse", num(r.regret_risk_averse)}}},
                {"likert", nullptr},
                {"seconds", r.seconds},
                {"feasible_fraction", r.feasible},
                {"intersection_fraction", *r.intersection}};
    doc["rows"].push_back(row);
  }
  const StudyExport from_json = parse_study_json(doc, "x.json");
  EXPECT_TRUE(from_json.factor_names.empty());
  EXPECT_EQ(from_json.records[3].feasible, e.records[3].feasible);
  EXPECT_EQ(from_json.records[3].intersection, e.records[3].intersection);
  doc["rows"][2]["feasible_fraction"] = {{"a", "much"}};
  EXPECT_THROW(
      {
        try {
          parse_study_json(doc, "x.json");
        } catch (const InputError& err) {
          EXPECT_NE(std::string(err.what()).find("x.json: rows[2].feasible_fraction.a"), std::string::npos)
              << err.what();
          throw;
        }
      },
      InputError);
}

TEST(Analysis, FactorsOptionChoosesTheDesign) {
  // feasible_size differs for every participant: as a factor every cell would be empty.
  std::vector<std::string> sizes;
  for (int i = 0; i < 12; ++i) sizes.push_back(std::to_string(10 + 3 * i));
  auto rows = random_study(12, 1, 8, {{"num_envs", {"3", "5"}}, {"feasible_size", sizes}});
  const StudyExport e = parse_study_csv(csv(rows, {"num_envs", "feasible_size"}), "x.csv");
  const StudyAnalysis all = analyze_study(e);
  EXPECT_FALSE(effect(measure(all, "total_seconds"), "condition").ok);
  EXPECT_NE(effect(measure(all, "total_seconds"), "condition").why.find("empty cell"), std::string::npos);
  AnalysisOptions o;
  o.factors_given = true;
  o.factors = {"num_envs"};
  const StudyAnalysis chosen = analyze_study(e, o);
  ASSERT_EQ(chosen.factors.size(), 1u);
  EXPECT_TRUE(effect(measure(chosen, "total_seconds"), "condition:num_envs").ok);
  ASSERT_EQ(chosen.regressions.size(), 1u);
  EXPECT_TRUE(chosen.regressions[0].fit.ok);
  EXPECT_NE(chosen.notes.at(0).find("feasible_size is not a factor"), std::string::npos);
  o.factors = {"num_env"};
  EXPECT_THROW(analyze_study(e, o), InputError);
}

TEST(Figures, StarBracketOnlyWhenSignificant) {
  // Strong effect: joint takes much longer; none: both conditions from the same draws.
  const StudyAnalysis strong = analyze_study(parse_study_csv(csv(random_study(20, 3, 5)), "x.csv"));
  const StudyAnalysis none = analyze_study(parse_study_csv(csv(random_study(20, 0, 5)), "x.csv"));
  ASSERT_LT(effect(measure(strong, "total_seconds"), "condition").p, 0.05);
  const std::string s = study_figures(strong)[0].svg;
  EXPECT_NE(s.find("<path d='M"), std::string::npos);
  EXPECT_NE(s.find(">***</text>"), std::string::npos);
  int significant = 0;
  for (const auto& m : none.measures) significant += effect(m, "condition").ok && effect(m, "condition").p < 0.05;
  const std::string n = study_figures(none)[0].svg;
  int brackets = 0;
  for (std::size_t p = 0; (p = n.find("<path d='M", p)) != std::string::npos; ++p) ++brackets;
  EXPECT_EQ(brackets, significant);
  EXPECT_EQ(s.rfind("<svg", 0), 0u);
  EXPECT_NE(s.find("</svg>"), std::string::npos);
}

// The bars drawn: one per measure × condition, each labelled with its cell's mean, and within
// a panel (one axis from 0) each bar's height proportional to its mean.
TEST(Figures, BarsAreTheMeansToScale) {
  const StudyAnalysis a = analyze_study(parse_study_csv(csv(random_study(12, 1, 9)), "x.csv"));
  const std::string svg = study_figures(a)[0].svg;
  const std::regex bar(
      "<rect x='[^']+' y='[^']+' width='[^']+' height='([^']+)' fill='[^']+'><title>(independent|joint): "
      "([^ ]+) ± [^(]+\\(n = ([0-9]+)\\)</title>");
  std::vector<double> heights, labels;
  std::vector<std::string> conditions;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), bar); it != std::sregex_iterator(); ++it) {
    heights.push_back(std::stod((*it)[1]));
    conditions.push_back((*it)[2]);
    labels.push_back(std::stod((*it)[3]));
    EXPECT_EQ(std::stoi((*it)[4]), 12);
  }
  // Panels in order: time, runs, the three regrets, ease of use; independent then joint.
  ASSERT_EQ(heights.size(), 12u);
  const std::vector<std::pair<int, int>> panels{{0, 2}, {2, 4}, {4, 10}, {10, 12}};
  for (int i = 0; i < 12; ++i) {
    const Summary& s = a.measures[i / 2].overall.condition[i % 2];
    EXPECT_EQ(conditions[i], i % 2 ? "joint" : "independent");
    EXPECT_NEAR(labels[i], s.mean, 5e-3 * std::abs(s.mean)) << i;  // printed to 3 digits
  }
  int compared = 0;
  for (const auto& [from, to] : panels)
    for (int i = from + 1; i < to; ++i) {
      const double mi = a.measures[i / 2].overall.condition[i % 2].mean,
                   m0 = a.measures[from / 2].overall.condition[0].mean;
      EXPECT_NEAR(heights[i] / heights[from], mi / m0, 1e-4 * mi / m0) << "bar " << i;
      ++compared;
    }
  EXPECT_EQ(compared, 8);
}

TEST(Report, SelfContainedAndComplete) {
  auto rows = random_study(10, 1, 6, {{"num_features", {"2", "3"}}});
  const StudyAnalysis a = analyze_study(parse_study_csv(csv(rows, {"num_features"}), "x.csv"));
  const auto figures = study_figures(a);
  const std::string html = report_html(a, figures);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(html.find("href="), std::string::npos);
  int svgs = 0;
  for (std::size_t p = 0; (p = html.find("<svg", p)) != std::string::npos; ++p) ++svgs;
  EXPECT_EQ(svgs, static_cast<int>(figures.size()));
  for (const char* section : {"Mixed ANOVA", "Planned contrasts", "Tukey HSD", "Cronbach", "@media print"})
    EXPECT_NE(html.find(section), std::string::npos) << section;
  EXPECT_NE(html.find("condition:num_features"), std::string::npos);
}

}  // namespace
}  // namespace ird::analysis
