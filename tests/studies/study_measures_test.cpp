// Study measures from hand-built logs (answers worked out by hand in the comments, or by a
// second method), CSV quoting read back by a small RFC 4180 reader, and scoring checked
// against regret computed directly with the planner.
#include "ird/studies/study_measures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ird/io/csv.hpp"
#include "ird/io/world_file.hpp"

namespace ird {
namespace {

using Type = StudyEvent::Type;
const std::vector<std::string> kFeatures{"road", "grass"};

Vector initial() { return Vector::Constant(2, -0.5); }

StudyEvent ev(Type t, std::int64_t ms, DesignMode c = DesignMode::kIndependent, std::string env = "",
              std::string feature = "", double value = 0) {
  return {t, ms, c, std::move(env), std::move(feature), value};
}

// Independent first: A gets 3 slider moves (up, up, down: one reversal) and a run, B one move
// and two runs; then joint with one feature moved down, up, down (two reversals).
std::vector<StudyEvent> hand_log() {
  const auto I = DesignMode::kIndependent, J = DesignMode::kJoint;
  return {ev(Type::kStart, 1000),
          ev(Type::kSlider, 3000, I, "A", "road", -0.3),
          ev(Type::kSlider, 4000, I, "A", "road", -0.2),
          ev(Type::kSlider, 5500, I, "A", "road", -0.6),
          ev(Type::kRun, 6000, I, "A"),
          ev(Type::kSlider, 9000, I, "B", "grass", -0.9),
          ev(Type::kRun, 10000, I, "B"),
          ev(Type::kRun, 10500, I, "B"),
          ev(Type::kSubmit, 12000, I),
          ev(Type::kSlider, 13000, J, "", "road", -0.6),
          ev(Type::kSlider, 14000, J, "", "road", -0.4),
          ev(Type::kSlider, 14500, J, "", "road", -0.45),
          ev(Type::kRun, 16000, J),
          ev(Type::kSubmit, 20000, J),
          ev(Type::kQuestionnaire, 25000)};
}

TEST(StudyOrder, IndependentFirstAlwaysCounterbalancedAlternates) {
  for (int i = 0; i < 4; ++i) {
    auto a = condition_order(StudyOrder::kIndependentFirst, i);
    EXPECT_EQ(a[0], DesignMode::kIndependent);
    EXPECT_EQ(a[1], DesignMode::kJoint);
    auto b = condition_order(StudyOrder::kCounterbalanced, i);
    EXPECT_EQ(b[0], i % 2 ? DesignMode::kJoint : DesignMode::kIndependent);
    EXPECT_NE(b[0], b[1]);
  }
  EXPECT_THROW(parse_order("random", "order"), InputError);
  EXPECT_THROW(parse_mode("Joint", "condition"), InputError);
  EXPECT_EQ(parse_mode("joint", "c"), DesignMode::kJoint);
}

TEST(StudyMeasures, HandBuiltLog) {
  auto m = derive_measures(hand_log(), condition_order(StudyOrder::kIndependentFirst, 0), kFeatures, initial());
  const ConditionMeasures& ind = m[0];
  EXPECT_EQ(ind.condition, DesignMode::kIndependent);
  EXPECT_EQ(ind.position, 1);
  EXPECT_EQ(ind.started_ms, 1000);
  EXPECT_EQ(ind.submitted_ms, 12000);
  EXPECT_DOUBLE_EQ(ind.total_seconds, 11.0);
  // A: gaps ending at 3000, 4000, 5500, 6000 → 2 + 1 + 1.5 + 0.5; B: 3 + 1 + 0.5; submit gap 1.5.
  EXPECT_DOUBLE_EQ(ind.seconds.at("A"), 5.0);
  EXPECT_DOUBLE_EQ(ind.seconds.at("B"), 4.5);
  EXPECT_EQ(ind.seconds.size(), 2u);
  EXPECT_DOUBLE_EQ(ind.unattributed_seconds, 1.5);
  EXPECT_EQ(ind.runs_total, 3);
  EXPECT_EQ(ind.runs.at("A"), 1);
  EXPECT_EQ(ind.runs.at("B"), 2);
  EXPECT_EQ(ind.slider_events, 4);
  // A/road: -0.5 → -0.3 → -0.2 → -0.6: up, up, down = 1; B/grass: one move down = 0.
  EXPECT_EQ(ind.reversals.at("A").at("road"), 1);
  EXPECT_EQ(ind.reversals.at("B").at("grass"), 0);
  EXPECT_EQ(ind.reversals_total, 1);

  const ConditionMeasures& joint = m[1];
  EXPECT_EQ(joint.condition, DesignMode::kJoint);
  EXPECT_EQ(joint.position, 2);
  EXPECT_EQ(joint.started_ms, 12000);  // condition 1's submit
  EXPECT_DOUBLE_EQ(joint.total_seconds, 8.0);
  EXPECT_TRUE(joint.seconds.empty());  // joint actions have no environment
  EXPECT_DOUBLE_EQ(joint.unattributed_seconds, 8.0);
  EXPECT_EQ(joint.runs_total, 1);
  EXPECT_EQ(joint.runs.at(""), 1);
  // road: -0.5 → -0.6 → -0.4 → -0.45: down, up, down = 2.
  EXPECT_EQ(joint.reversals.at("").at("road"), 2);
  EXPECT_EQ(joint.reversals_total, 2);
}

TEST(StudyMeasures, CounterbalancedJointFirstAndUnfinished) {
  const auto I = DesignMode::kIndependent, J = DesignMode::kJoint;
  std::vector<StudyEvent> log{ev(Type::kStart, 0), ev(Type::kRun, 500, J), ev(Type::kSubmit, 2000, J),
                              ev(Type::kSlider, 2600, I, "A", "grass", -0.1)};
  auto m = derive_measures(log, condition_order(StudyOrder::kCounterbalanced, 1), kFeatures, initial());
  EXPECT_EQ(m[0].condition, J);
  EXPECT_DOUBLE_EQ(m[0].total_seconds, 2.0);
  EXPECT_EQ(m[1].condition, I);
  EXPECT_EQ(m[1].started_ms, 2000);
  EXPECT_EQ(m[1].submitted_ms, -1);
  EXPECT_TRUE(std::isnan(m[1].total_seconds));
  EXPECT_TRUE(std::isnan(m[1].unattributed_seconds));
  EXPECT_EQ(m[1].slider_events, 1);
}

TEST(StudyMeasures, RepeatedValuesDoNotBreakADirection) {
  const auto I = DesignMode::kIndependent;
  // -0.5 → -0.4 → -0.4 → -0.4 → -0.3 (one direction) → -0.3 → -0.8 (one reversal).
  std::vector<StudyEvent> log{ev(Type::kStart, 0)};
  for (double v : {-0.4, -0.4, -0.4, -0.3, -0.3, -0.8}) log.push_back(ev(Type::kSlider, 10, I, "A", "road", v));
  log.push_back(ev(Type::kSubmit, 20, I));
  auto m = derive_measures(log, condition_order(StudyOrder::kIndependentFirst, 0), kFeatures, initial());
  EXPECT_EQ(m[0].reversals.at("A").at("road"), 1);
  EXPECT_EQ(m[0].slider_events, 6);
}

// Second method for reversals: interior strict local extrema of the value sequence with
// consecutive duplicates removed; for time, Σ per environment + unattributed = total.
TEST(StudyMeasures, RandomLogsMatchLocalExtremaAndTimeAddsUp) {
  std::mt19937_64 rng(7);
  const std::vector<std::string> envs{"A", "B", "C"};
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<StudyEvent> log{ev(Type::kStart, 100)};
    std::int64_t t = 100;
    std::map<std::pair<std::string, std::string>, std::vector<double>> seq;
    const int n = static_cast<int>(rng() % 30);
    for (int i = 0; i < n; ++i) {
      t += static_cast<std::int64_t>(rng() % 3000);
      const std::string env = envs[rng() % 3];
      if (rng() % 4 == 0) {
        log.push_back(ev(Type::kRun, t, DesignMode::kIndependent, env));
        continue;
      }
      const std::string f = kFeatures[rng() % 2];
      const double v = -1.0 + 0.1 * static_cast<double>(rng() % 10);  // coarse: repeats happen
      log.push_back(ev(Type::kSlider, t, DesignMode::kIndependent, env, f, v));
      auto& s = seq[{env, f}];
      if (s.empty()) s.push_back(-0.5);
      s.push_back(v);
    }
    log.push_back(ev(Type::kSubmit, t + 50, DesignMode::kIndependent));
    auto m = derive_measures(log, condition_order(StudyOrder::kIndependentFirst, 0), kFeatures, initial())[0];
    int expected_total = 0;
    for (auto& [key, values] : seq) {
      std::vector<double> u;
      for (double v : values)
        if (u.empty() || u.back() != v) u.push_back(v);
      int extrema = 0;
      for (std::size_t i = 1; i + 1 < u.size(); ++i) extrema += (u[i] > u[i - 1]) == (u[i] > u[i + 1]);
      EXPECT_EQ(m.reversals.at(key.first).at(key.second), extrema);
      expected_total += extrema;
    }
    EXPECT_EQ(m.reversals_total, expected_total);
    double sum = m.unattributed_seconds;
    for (auto& [env, s] : m.seconds) sum += s;
    EXPECT_NEAR(sum, m.total_seconds, 1e-9);
    EXPECT_DOUBLE_EQ(m.total_seconds, (t + 50 - 100) / 1000.0);
  }
}

TEST(StudyMeasures, UnknownFeatureIsAnInputError) {
  std::vector<StudyEvent> log{ev(Type::kStart, 0), ev(Type::kSlider, 1, DesignMode::kIndependent, "A", "lava", 0)};
  EXPECT_THROW(derive_measures(log, condition_order(StudyOrder::kIndependentFirst, 0), kFeatures, initial()),
               InputError);
}

TEST(StudyMeasures, ReplayKeepsTheLastValuePerEnvironmentAndCondition) {
  auto p = replay_proxies(hand_log(), DesignMode::kIndependent, {"A", "B", "C"}, kFeatures, initial());
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[0][0], -0.6);
  EXPECT_DOUBLE_EQ(p[0][1], -0.5);
  EXPECT_DOUBLE_EQ(p[1][1], -0.9);
  EXPECT_DOUBLE_EQ(p[2][0], -0.5);
  auto j = replay_proxies(hand_log(), DesignMode::kJoint, {"A", "B", "C"}, kFeatures, initial());
  ASSERT_EQ(j.size(), 1u);
  EXPECT_DOUBLE_EQ(j[0][0], -0.45);
  EXPECT_DOUBLE_EQ(j[0][1], -0.5);
}

// A strict RFC 4180 reader (quoted fields, doubled quotes, CRLF), to read exports back.
std::vector<std::vector<std::string>> read_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string cell;
  bool quoted = false, in_quotes = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      EXPECT_TRUE(cell.empty()) << "quote inside an unquoted field";
      in_quotes = quoted = true;
    } else if (c == ',') {
      rows.back().push_back(cell);
      cell.clear();
      quoted = false;
    } else if (c == '\r') {
      EXPECT_EQ(text[i + 1], '\n');
      rows.back().push_back(cell);
      cell.clear();
      quoted = false;
      ++i;
      rows.emplace_back();
    } else {
      cell += c;
    }
  }
  (void)quoted;
  EXPECT_FALSE(in_quotes);
  EXPECT_TRUE(rows.back().empty() && cell.empty()) << "last line must end with CRLF";
  rows.pop_back();
  return rows;
}

TEST(StudyExport, CsvFieldQuoting) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field(""), "");
}

TEST(StudyExport, IsoTime) {
  EXPECT_EQ(iso_time(0), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(iso_time(1700000000123), "2023-11-14T22:13:20.123Z");
  EXPECT_EQ(iso_time(-1), "");
}

TEST(StudyExport, CsvRoundTripsThroughAStrictReader) {
  const std::vector<std::string> envs{"A", "B, \"the\" second"};
  auto m = derive_measures(hand_log(), condition_order(StudyOrder::kIndependentFirst, 0), kFeatures, initial());
  std::vector<ExportRow> rows;
  for (int c = 0; c < 2; ++c) {
    ExportRow r;
    r.study = "s,1";
    r.participant = "p1";
    r.stage = "done";
    r.measures = m[c];
    r.proxies = json{{"format", "ird.proxies"}, {"mode", "joint"}, {"proxy", {{"road", -0.45}, {"grass", -0.5}}}};
    r.regret.state = RegretState::State::kDone;
    r.regret.score.nominal = 0.25;
    r.regret.score.augmented = c == 0 ? std::nan("") : 0.125;
    r.regret.score.risk_averse = 1.5;
    r.regret.score.sampler_status = "ok";
    r.likert = std::array<int, 6>{1, 2, 3, 4, 5, 7};
    rows.push_back(r);
  }
  ExportRow unfinished;
  unfinished.study = "s,1";
  unfinished.participant = "p2";
  unfinished.participant_index = 1;
  unfinished.stage = "condition";
  unfinished.measures = derive_measures({ev(Type::kStart, 5)}, condition_order(StudyOrder::kIndependentFirst, 1),
                                        kFeatures, initial())[0];
  rows.push_back(unfinished);

  auto table = read_csv(export_csv(rows, envs, kFeatures));
  ASSERT_EQ(table.size(), 4u);
  for (auto& line : table) ASSERT_EQ(line.size(), table[0].size());
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < table[0].size(); ++i)
      if (table[0][i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  EXPECT_EQ(table[1][col("study")], "s,1");
  EXPECT_EQ(table[1][col("condition")], "independent");
  EXPECT_EQ(table[1][col("total_seconds")], "11");
  EXPECT_EQ(table[1][col("seconds_A")], "5");
  EXPECT_EQ(table[1][col("seconds_B, \"the\" second")], "0");  // environment never touched
  EXPECT_EQ(table[1][col("runs_A")], "1");
  EXPECT_EQ(table[1][col("reversals_road")], "1");
  EXPECT_EQ(table[1][col("regret_augmented")], "");  // independent: not available
  EXPECT_EQ(table[1][col("regret_nominal")], "0.25");
  EXPECT_EQ(table[1][col("q6")], "7");
  EXPECT_EQ(json::parse(table[1][col("proxies")])["proxy"]["road"], -0.45);
  EXPECT_EQ(table[1][col("started_at")], "1970-01-01T00:00:01.000Z");
  EXPECT_EQ(table[2][col("condition")], "joint");
  EXPECT_EQ(table[2][col("seconds_A")], "");  // joint: no environments
  EXPECT_EQ(table[2][col("runs_total")], "1");
  EXPECT_EQ(table[2][col("reversals_road")], "2");
  EXPECT_EQ(table[2][col("regret_augmented")], "0.125");
  EXPECT_EQ(table[3][col("total_seconds")], "");
  EXPECT_EQ(table[3][col("regret_state")], "");
  EXPECT_EQ(table[3][col("q1")], "");

  json j = export_row_json(rows[1]);
  EXPECT_EQ(j["reversals"]["joint"]["road"], 2);
  EXPECT_EQ(j["runs"]["joint"], 1);
  EXPECT_EQ(j["regret"]["augmented"], 0.125);
  EXPECT_TRUE(export_row_json(rows[0])["regret"]["augmented"].is_null());
  EXPECT_TRUE(export_row_json(rows[2])["total_seconds"].is_null());
  EXPECT_TRUE(export_row_json(rows[2])["likert"].is_null());
}

// Scoring on the bundled grid set against regret computed directly: mean over the tests of
// θ*·φ(ξ*_θ*) − θ*·φ(ξ*_proxy).
TEST(StudyScoring, MatchesDirectRegretAndTruthScoresZero) {
  World w = read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json");
  const Domain& d = *w.domain;
  Vector truth(5);
  truth << -0.1, -0.35, -0.5, -0.7, -0.95;
  ProxySamples proxies = sample_proxies(d.proxy_space(), 300, 3);
  auto tables = build_tables(w.environments, proxies, {1, false});
  Rng rng(9);
  EnvironmentSet tests;
  for (int t = 0; t < 8; ++t) tests.push_back(d.random_environment(rng, "test-" + std::to_string(t)));
  ScoringSetup setup;
  setup.domain = &d;
  setup.training = &w.environments;
  setup.tables = &tables;
  setup.tests = &tests;
  setup.sampler.chains = 2;
  setup.sampler.warmup = 300;
  setup.sampler.samples = 400;
  setup.execution = {1, false};

  Vector flat = Vector::Constant(5, -0.525);
  double direct = 0;
  for (const auto& e : tests) direct += reward(truth, e->plan(truth).features) - reward(truth, e->plan(flat).features);
  direct /= static_cast<double>(tests.size());
  ASSERT_GT(direct, 0);  // the flat proxy must be wrong somewhere, or this test proves nothing

  SubmissionScore joint = score_submission(setup, truth, DesignMode::kJoint, {flat});
  EXPECT_NEAR(joint.nominal, direct, 1e-12);
  EXPECT_GE(joint.augmented, -1e-12);
  EXPECT_GE(joint.risk_averse, -1e-12);
  EXPECT_EQ(joint.posterior_mean.size(), 5);

  SubmissionScore exact = score_submission(setup, truth, DesignMode::kJoint, {truth});
  EXPECT_EQ(exact.nominal, 0.0);

  std::vector<Vector> per_env(w.environments.size(), truth);
  SubmissionScore ind = score_submission(setup, truth, DesignMode::kIndependent, per_env);
  EXPECT_TRUE(std::isnan(ind.augmented));
  EXPECT_GE(ind.nominal, -1e-12);
  EXPECT_FALSE(ind.sampler_status.empty());

  EXPECT_THROW(score_submission(setup, truth, DesignMode::kIndependent, {truth}), InputError);
  EXPECT_THROW(score_submission(setup, truth, DesignMode::kJoint, {Vector::Constant(5, 3.0)}), InputError);
}

}  // namespace
}  // namespace ird

namespace ird {
namespace {

// Issue 9, item 9: times are whole milliseconds, and the export writes them so. Summed in
// seconds, gaps of 0.1 s and 0.11 s made 0.21000000000000002.
TEST(StudyMeasures, TimesAreExactMillisecondsWithoutFloatingNoise) {
  const auto I = DesignMode::kIndependent, J = DesignMode::kJoint;
  const std::vector<StudyEvent> log{ev(Type::kStart, 0), ev(Type::kSlider, 100, I, "A", "road", -0.3),
                                    ev(Type::kRun, 210, I, "A"), ev(Type::kSubmit, 3330, I),
                                    ev(Type::kSubmit, 4000, J)};
  auto m = derive_measures(log, condition_order(StudyOrder::kIndependentFirst, 0), kFeatures, initial());
  EXPECT_EQ(m[0].seconds.at("A"), 0.21);  // exactly the double nearest 0.21
  ExportRow row;
  row.study = "s";
  row.participant = "p";
  row.measures = m[0];
  const std::string csv = export_csv({row}, {"A"}, kFeatures);
  EXPECT_NE(csv.find(",0.21,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("0.2100"), std::string::npos) << csv;
  EXPECT_EQ(export_row_json(row)["seconds"]["A"].dump(), "0.21");
}

}  // namespace
}  // namespace ird
