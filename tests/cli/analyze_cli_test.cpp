// `ird analyze` through the built binary, as a user runs it: the output folder's files, and
// bad exports ending with exit code 2, a message naming row and column, and nothing written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "analysis/export_fixture.hpp"
#include "cli_fixture.hpp"
#include "ird/analysis/study_export.hpp"
#include "ird/core/common.hpp"

namespace fs = std::filesystem;

namespace {

using ird::analysis::testing::csv;
using ird::analysis::testing::participant;
using ird::analysis::testing::Row;

using namespace ird::testing;

class Analyze : public CliFixture {
 protected:
  Analyze() : CliFixture("ird-analyze") {}
  void SetUp() override {
    CliFixture::SetUp();
    for (int i = 0; i < 6; ++i) {
      auto p = participant("p" + std::to_string(i), 100 + 13 * i, 220 + 31 * (i % 3), 0.1 + 0.01 * i, 0.4 - 0.02 * i,
                           0.3 + 0.015 * (i % 2), {{"num_envs", i % 2 ? "3" : "5"}});
      rows_.insert(rows_.end(), p.begin(), p.end());
    }
  }
  /// `ird analyze <args>`.
  Result run(const std::string& args) const { return CliFixture::run("analyze " + args); }
  // Bad input: exit 2, every expected phrase on stderr, and the output folder left as it was.
  void expect_rejected(const std::string& export_text, const std::vector<std::string>& expected) {
    write("bad.csv", export_text);
    const Result r = run("bad.csv --out-dir out");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    for (const auto& e : expected)
      EXPECT_NE(r.err.find(e), std::string::npos) << "expected \"" << e << "\" in: " << r.err;
    EXPECT_EQ(listing("out"), before_) << "the output folder changed on a failure";
  }
  std::vector<std::string> listing(const std::string& sub) const {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir_ / sub, ec))
      names.push_back(e.path().filename().string() + ":" + slurp(e.path()));
    std::sort(names.begin(), names.end());
    return names;
  }
  std::vector<Row> rows_;
  std::vector<std::string> before_;
};

TEST_F(Analyze, WritesAnalysisFiguresAndReport) {
  write("study.csv", csv(rows_, {"num_envs"}));
  const Result r = run("study.csv --out-dir out");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("6 complete participants"), std::string::npos) << r.out;
  const ird::json j = ird::json::parse(slurp(dir_ / "out/analysis.json"));
  EXPECT_EQ(j["format"], "ird.analysis");
  EXPECT_EQ(j["participants"], 6);
  EXPECT_EQ(j["design"]["between"][0]["name"], "num_envs");
  for (const auto& f : j["figures"]) {
    const std::string svg = slurp(dir_ / "out" / f.get<std::string>());
    EXPECT_EQ(svg.rfind("<svg", 0), 0u) << f;
  }
  EXPECT_TRUE(fs::exists(dir_ / "out/sweep_num_envs.svg"));
  // --factors "": no between factors, so the condition effect is the paired t over everyone.
  ASSERT_EQ(run("study.csv --factors '' --out-dir plain").code, 0);
  const ird::json plain = ird::json::parse(slurp(dir_ / "plain/analysis.json"));
  EXPECT_TRUE(plain["design"]["between"].empty());
  EXPECT_EQ(plain["anova"][0]["df2"], 5);
  EXPECT_FALSE(fs::exists(dir_ / "plain/sweep_num_envs.svg"));
  const std::string html = slurp(dir_ / "out/report.html");
  EXPECT_NE(html.find("<!DOCTYPE html>"), std::string::npos);
  // No temporaries left behind.
  for (const auto& e : fs::directory_iterator(dir_ / "out"))
    EXPECT_EQ(e.path().filename().string()[0] == '.', false) << e.path();
  // The same export as JSON gives the same analysis (the source name aside).
  ird::json rows = ird::json::array();
  for (const auto& row : rows_) {
    ird::json likert = ird::json::object();
    for (int q = 0; q < 6; ++q) likert["q" + std::to_string(q + 1)] = std::stoi(row.likert[q]);
    ird::json regret = {
        {"state", "done"},
        {"nominal", std::stod(row.nominal)},
        {"risk_averse", std::stod(row.risk_averse)},
        {"augmented", row.augmented.empty() ? ird::json(nullptr) : ird::json(std::stod(row.augmented))}};
    rows.push_back({{"participant", row.participant},
                    {"condition", row.condition},
                    {"stage", "done"},
                    {"total_seconds", std::stod(row.total_seconds)},
                    {"runs_total", std::stoi(row.runs_total)},
                    {"regret", regret},
                    {"likert", likert},
                    {"num_envs", std::stoi(row.factors.at("num_envs"))}});
  }
  write("study.json", ird::json{{"format", "ird.study_export"}, {"rows", rows}}.dump());
  ASSERT_EQ(run("--json study.json --out-dir out2").code, 0);
  ird::json k = ird::json::parse(slurp(dir_ / "out2/analysis.json"));
  ird::json j2 = j;
  j2.erase("source");
  k.erase("source");
  EXPECT_EQ(j2.dump(), k.dump());
}

TEST_F(Analyze, BadExportsExitTwoNamingRowAndColumnAndWriteNothing) {
  // A previous good analysis in the folder must survive every failure unchanged.
  write("good.csv", csv(rows_, {"num_envs"}));
  ASSERT_EQ(run("good.csv --out-dir out").code, 0);
  before_ = listing("out");
  ASSERT_FALSE(before_.empty());

  std::string misspelt = csv(rows_);
  misspelt.replace(misspelt.find("regret_nominal"), 14, "regret_nominla");
  expect_rejected(misspelt, {"bad.csv: row 1: missing column regret_nominal", "regret_nominla"});
  std::string missing = csv(rows_);
  missing.replace(missing.find(",q3"), 3, "");
  expect_rejected(missing, {"bad.csv: row 1: missing column q3"});
  auto r = rows_;
  r[3].runs_total = "five";
  expect_rejected(csv(r), {"bad.csv: row 5, column runs_total: expected a number", "five"});
  r = rows_;
  r[6].condition = "Joint";
  expect_rejected(csv(r), {"bad.csv: row 8, column condition", "\"Joint\""});
  r = rows_;
  r[5] = r[3];
  expect_rejected(csv(r), {"bad.csv: row 7, column participant", "listed twice", "row 5"});
  expect_rejected("", {"bad.csv: empty file"});
  // Flags and files.
  Result res = run("nope.csv --out-dir out");
  EXPECT_EQ(res.code, 2);
  EXPECT_NE(res.err.find("nope.csv: cannot open"), std::string::npos) << res.err;
  res = run("good.csv --json good.csv --out-dir out");
  EXPECT_EQ(res.code, 2);
  EXPECT_NE(res.err.find("expected one study export"), std::string::npos) << res.err;
  write("afile", "x");
  res = run("good.csv --out-dir afile/sub");
  EXPECT_EQ(res.code, 2);
  EXPECT_NE(res.err.find("afile is not a directory"), std::string::npos) << res.err;
  res = run("good.csv --factors num_env --out-dir out");
  EXPECT_EQ(res.code, 2);
  EXPECT_NE(res.err.find("factors: \"num_env\" is not a factor column of good.csv (its factor columns: num_envs)"),
            std::string::npos)
      << res.err;
  res = run("good.csv");
  EXPECT_EQ(res.code, 2);
  EXPECT_NE(res.err.find("--out-dir"), std::string::npos) << res.err;
  EXPECT_EQ(listing("out"), before_);
}

TEST_F(Analyze, AFailedWriteLeavesEveryOutputAsItWas) {
  write("good.csv", csv(rows_, {"num_envs"}));
  ASSERT_EQ(run("good.csv --out-dir out").code, 0);
  // A second export with other numbers: had anything been written, analysis.json would differ.
  auto other = rows_;
  other[0].total_seconds = "999";
  write("other.csv", csv(other, {"num_envs"}));
  int checked = 0;
  // report.html is checked before the work; a figure's name is known only after it, so
  // conditions.svg tests that nothing is written until every output is ready.
  for (const char* in_the_way : {"report.html", "conditions.svg", "sweep_num_envs.svg"}) {
    fs::remove(dir_ / "out" / in_the_way);
    fs::create_directories(dir_ / "out" / in_the_way);
    before_ = listing("out");
    const Result r = run("other.csv --out-dir out");
    EXPECT_EQ(r.code, 2) << in_the_way << ": " << r.err;
    EXPECT_NE(r.err.find(std::string("out/") + in_the_way + ": it is a directory, expected a file"), std::string::npos)
        << r.err;
    EXPECT_EQ(listing("out"), before_) << in_the_way << ": the output folder changed on a failure";
    for (const auto& e : fs::directory_iterator(dir_ / "out"))
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "temporary left: " << e.path();
    fs::remove(dir_ / "out" / in_the_way);
    ++checked;
  }
  EXPECT_EQ(checked, 3);
  // With the way clear, the same command replaces them.
  ASSERT_EQ(run("other.csv --out-dir out").code, 0);
  EXPECT_NE(slurp(dir_ / "out/analysis.json").find("999"), std::string::npos);
}

TEST_F(Analyze, NoDataIsSaidInWordsNeverNan) {
  // Nobody answered the questionnaire (as in a simulated study): ease of use has no data.
  auto rows = rows_;
  for (auto& r : rows) r.likert = {"", "", "", "", "", ""};
  write("quiet.csv", csv(rows, {"num_envs"}));
  Result r = run("quiet.csv --out-dir out");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ease_of_use: independent n/a, joint n/a; condition not testable: no participant answered the "
                       "questionnaire"),
            std::string::npos)
      << r.out;
  double sum = 0;
  for (const auto& row : rows_) sum += row.condition == "independent" ? std::stod(row.total_seconds) : 0;
  std::ostringstream mean;
  mean << "total_seconds: independent " << sum / 6 << ", joint ";
  EXPECT_NE(r.out.find(mean.str()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("note: 6 participant(s) did not answer the questionnaire"), std::string::npos) << r.out;
  ird::json j = ird::json::parse(slurp(dir_ / "out/analysis.json"));
  EXPECT_TRUE(j["measures"]["ease_of_use"]["independent"]["mean"].is_null());
  EXPECT_EQ(j["measures"]["ease_of_use"]["independent"]["n"], 0);
  EXPECT_FALSE(j["measures"]["total_seconds"]["independent"]["mean"].is_null());
  // A study with no complete participant: every mean is n/a.
  write("none.csv", csv({rows_[0]}));
  r = run("none.csv --out-dir none");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("0 complete participants, 1 excluded"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("total_seconds: independent n/a, joint n/a; condition not testable: no participants"),
            std::string::npos)
      << r.out;
  for (const std::string& text : {r.out, slurp(dir_ / "none/analysis.json"), slurp(dir_ / "out/analysis.json")}) {
    EXPECT_EQ(text.find("nan"), std::string::npos) << text;
    EXPECT_EQ(text.find("NaN"), std::string::npos) << text;
  }
}

// A simulated study's own export (`ird study`: no questionnaire, a factor column): everyone
// is analysed, ease of use has no data, and the condition effect of regret is the paired t of
// the CSV's columns.
TEST_F(Analyze, ASimulatedStudysExport) {
  std::ofstream(dir_ / "s.json") << R"({"format": "ird.study", "training": ")" << IRD_DATA_DIR
                                 << R"(/examples/grid/train5.json",
      "truth": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95},
      "designers": 6, "proxies": 200, "test_count": 3, "boltzmann": {"candidates": 100}, "models": ["boltzmann"],
      "sampler": {"chains": 2, "warmup": 100, "samples": 100, "thin": 1}, "kind": "environments", "environments": [2, 3]})";
  const std::string cmd = "cd '" + dir_.string() + "' && '" + std::string(IRD_CLI) +
                          "' study --quiet --config s.json --out-dir sim >study.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir_ / "study.txt");
  const Result r = run("sim/study-boltzmann-product.csv --out-dir out");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("12 complete participants, 0 excluded; factor environments (2 levels)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("12 participant(s) did not answer the questionnaire"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" and 2 more"), std::string::npos) << r.out;  // ten named
  EXPECT_NE(r.out.find("ease_of_use: independent n/a, joint n/a"), std::string::npos) << r.out;
  const ird::json j = ird::json::parse(slurp(dir_ / "out/analysis.json"));
  EXPECT_EQ(j["measures"]["ease_of_use"]["joint"]["n"], 0);
  EXPECT_EQ(j["measures"]["regret_nominal"]["joint"]["n"], 12);
  EXPECT_TRUE(j["likert"]["cronbach_alpha"]["pooled"].is_null());
  // The paired t of regret_nominal from the export's columns, by its own parse here.
  const auto e = ird::analysis::read_study_csv((dir_ / "sim/study-boltzmann-product.csv").string());
  std::map<std::string, std::array<double, 2>> regret;
  for (const auto& rec : e.records) regret[rec.participant][rec.condition == "joint"] = rec.regret_nominal.value();
  ASSERT_EQ(regret.size(), 12u);
  double sum = 0, sum2 = 0;
  for (const auto& [id, v] : regret) sum += v[0] - v[1], sum2 += (v[0] - v[1]) * (v[0] - v[1]);
  const double mean = sum / 12, sd = std::sqrt((sum2 - 12 * mean * mean) / 11), t = mean / (sd / std::sqrt(12.0));
  int checked = 0;
  for (const auto& a : j["contrasts"])
    if (a["measure"] == "regret_nominal" && a["level"].empty()) {
      ASSERT_EQ(a["status"], "ok") << a.dump();
      EXPECT_NEAR(a["t"].get<double>(), t, 1e-9 * std::abs(t));
      ++checked;
    }
  EXPECT_EQ(checked, 1);
}

}  // namespace
