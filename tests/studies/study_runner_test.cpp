// The study runner on small studies: the studio export's columns, reproducible for any thread
// count, resumable after a cell's files are lost, and every bad setting named.
#include "ird/studies/study_runner.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ird/io/csv.hpp"
#include "ird/io/json_reader.hpp"

namespace fs = std::filesystem;

namespace ird {
namespace {

// Studies here run quietly on every core (results do not depend on the thread count).
const Execution kQuiet{0, false};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Study : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("ird-study-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    if (!HasFailure()) fs::remove_all(dir_, ec);
  }
  // A small study file; `extra` adds or overrides fields.
  std::string config(const json& extra) {
    json j = {{"format", "ird.study"},
              {"kind", "main"},
              {"training", std::string(IRD_DATA_DIR) + "/examples/grid/train5.json"},
              {"truth", {{"road", -0.1}, {"grass", -0.35}, {"sand", -0.5}, {"water", -0.7}, {"lava", -0.95}}},
              {"designers", 3},
              {"proxies", 300},
              {"test_count", 4},
              {"sampler", {{"chains", 2}, {"warmup", 200}, {"samples", 200}, {"thin", 1}}},
              {"risk_averse", {{"samples", 4}, {"quantile", 0.1}}},
              {"boltzmann", {{"candidates", 200}}},
              {"generator", {{"proxies", 300}}},
              {"seed", 3}};
    for (const auto& [k, v] : extra.items()) j[k] = v;
    const fs::path p = dir_ / ("study-" + std::to_string(files_++) + ".json");
    std::ofstream(p) << j.dump(1);
    return p.string();
  }
  std::string error_of(const json& extra) {
    try {
      StudyConfig c = read_study_config(config(extra));
      run_study(c, (dir_ / "never").string(), kQuiet);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
  int files_ = 0;
};

TEST_F(Study, MainStudyWritesTheStudioColumnsAndIsReproducible) {
  StudyConfig c = read_study_config(config({{"joint_normalisers", {"product", "joint"}}}));
  StudySummary one = run_study(c, (dir_ / "one").string(), Execution{1, false});
  StudySummary two = run_study(c, (dir_ / "two").string(), Execution{2, false});
  ASSERT_EQ(one.csv_files.size(), 4u);  // slider, boltzmann × product, joint
  std::vector<std::string> envs;
  for (const auto& e : c.training.environments) envs.push_back(e->name());
  // The studio's header, no factor columns in the main study, then the training set's numbers.
  std::string header = export_csv({}, envs, c.training.domain->feature_names());
  header.resize(header.size() - 2);  // CRLF
  for (const auto& e : envs) header += ",feasible_fraction_" + e;
  header += ",intersection_fraction\r\n";
  const json training = read_json_file((dir_ / "one" / "study.json").string()).at("cells").at(0).at("training");
  for (std::size_t f = 0; f < one.csv_files.size(); ++f) {
    const std::string a = slurp(one.csv_files[f]), b = slurp(two.csv_files[f]);
    EXPECT_EQ(a, b) << one.csv_files[f] << " differs between 1 and 2 threads";
    EXPECT_EQ(a.substr(0, header.size()), header);
    const auto rows = parse_csv(a, one.csv_files[f]);
    ASSERT_EQ(rows.size(), 1u + 2 * c.designers);  // two rows per designer
    // Every row ends with the cell's feasible fractions, as study.json has them.
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const auto& row = rows[r];
      for (std::size_t e = 0; e < envs.size(); ++e)
        EXPECT_EQ(std::stod(row[row.size() - 1 - envs.size() + e]), training.at("feasible")[e].get<double>());
      EXPECT_EQ(std::stod(row.back()), training.at("intersection").get<double>());
    }
  }
  // Independent rows do not depend on the normaliser; the joint rows' augmented regret may.
  EXPECT_TRUE(fs::exists(dir_ / "one" / "report.md"));
  EXPECT_TRUE(fs::exists(dir_ / "one" / "study.json"));
}

TEST_F(Study, KilledRunResumesWithTheSameResult) {
  StudyConfig c = read_study_config(config({{"models", {"slider", "boltzmann"}}}));
  StudySummary first = run_study(c, dir_.string() + "/out", kQuiet);
  const std::string csv = slurp(first.csv_files[0]);
  // A run killed before its slider cell finished: that cell's record is missing.
  fs::remove(dir_ / "out" / "cells" / "main-slider.json");
  StudySummary again = run_study(c, dir_.string() + "/out", kQuiet);
  ASSERT_EQ(again.cells.size(), 2u);
  EXPECT_FALSE(again.cells[0].resumed);  // slider: run again
  EXPECT_TRUE(again.cells[1].resumed);   // boltzmann: read back
  EXPECT_EQ(slurp(again.csv_files[0]), csv);
  // Other settings into the same folder are refused, not mixed in.
  StudyConfig other = read_study_config(config({{"models", {"slider", "boltzmann"}}, {"seed", 99}}));
  EXPECT_THROW(run_study(other, dir_.string() + "/out", kQuiet), InputError);
}

TEST_F(Study, EnvironmentsStudyRemovesAndAddsEnvironments) {
  // The generator's default 2000 proxies: the main set's intersection (about 2 of 2000) must be
  // measurable for the added environment to keep it non-empty.
  StudyConfig c = read_study_config(config({{"kind", "environments"},
                                            {"environments", {3, 6}},
                                            {"models", {"boltzmann"}},
                                            {"generator", {{"proxies", 2000}}}}));
  StudySummary s = run_study(c, (dir_ / "out").string(), kQuiet);
  ASSERT_EQ(s.cells.size(), 2u);
  EXPECT_EQ(s.cells[0].training_summary.at("environments").size(), 3u);
  EXPECT_EQ(s.cells[1].training_summary.at("environments").size(), 6u);
  const std::string csv = slurp(s.csv_files[0]);
  // The factor column, and the union of both cells' environment columns (the added one too).
  const std::string head = csv.substr(0, csv.find('\r'));
  EXPECT_NE(head.find(",environments"), std::string::npos) << head;
  EXPECT_NE(head.find("runs_train-6"), std::string::npos) << head;
}

TEST_F(Study, CellWithoutATrainingSetIsNamedAndFinishedCellsStay) {
  // environments-3 needs no generator; environments-7 cannot meet impossible bounds
  // (an intersection of 0.9 where no environment may be solved by more than half the proxies).
  StudyConfig c = read_study_config(config(
      {{"kind", "environments"},
       {"environments", {3, 7}},
       {"models", {"boltzmann"}},
       {"generator", {{"proxies", 100}, {"min_intersection", 0.9}, {"max_intersection", 1.0}, {"max_attempts", 2}}}}));
  try {
    run_study(c, (dir_ / "out").string(), kQuiet);
    FAIL() << "expected the environments-7 cell to fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("environments-7-boltzmann"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir_ / "out" / "cells" / "environments-3-boltzmann.json"));
}

TEST_F(Study, BadSettingsAreNamed) {
  EXPECT_NE(error_of({{"kind", "sweep"}}).find(".json: kind: expected one of main"), std::string::npos);
  EXPECT_NE(error_of({{"kind", "features"}, {"features_per_environment", {2, 6}}}).find("features_per_environment[1]"),
            std::string::npos);
  EXPECT_NE(error_of({{"kind", "environments"}, {"environments", {3, 40}}}).find("environments[1]"), std::string::npos);
  EXPECT_NE(error_of({{"slider", {{"perception_noise", 3}}}}).find("slider.perception_noise"), std::string::npos);
  EXPECT_NE(error_of({{"slider", {{"sliders_per_run", 9}}}}).find("slider.sliders_per_run"), std::string::npos);
  EXPECT_NE(error_of({{"models", {"slider", "slider"}}}).find("models[1]"), std::string::npos);
  EXPECT_NE(error_of({{"joint_normalisers", {"sum"}}}).find("joint_normalisers[0]"), std::string::npos);
  EXPECT_NE(error_of({{"designers", 0}}).find("designers"), std::string::npos);
  EXPECT_NE(error_of({{"colour", "red"}}).find("colour"), std::string::npos);
  // The nested settings are their field lists', named by their JSON path.
  EXPECT_NE(error_of({{"boltzmann", {{"beta", 0}}}}).find("boltzmann.beta"), std::string::npos);
  EXPECT_NE(error_of({{"generator", {{"min_feasible", 2}}}}).find("generator.min_feasible"), std::string::npos);
  EXPECT_NE(error_of({{"order", "random"}}).find("order: expected"), std::string::npos);
  // What each cell sets is refused, not silently overridden.
  EXPECT_NE(error_of({{"generator", {{"count", 4}}}}).find("generator.count: set per cell"), std::string::npos);
  EXPECT_NE(error_of({{"kind", "features"}, {"generator", {{"features_present", 3}}}})
                .find("generator.features_present: set per cell by the features study"),
            std::string::npos);
  // Outside the features study the presence rules are the file's to give.
  const StudyConfig c = read_study_config(config({{"kind", "environments"}, {"generator", {{"allow_alike", true}}}}));
  EXPECT_TRUE(c.generator.allow_alike);
}

}  // namespace
}  // namespace ird
