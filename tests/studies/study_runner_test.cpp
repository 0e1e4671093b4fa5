// The study runner on small studies: the studio export's columns, reproducible for any thread
// count, resumable after a cell's files are lost, and every bad setting named.
#include "ird/studies/study_runner.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ird/io/csv.hpp"
#include "ird/io/json_reader.hpp"
#include "ird/io/world_file.hpp"
#include "ird/studies/training_set.hpp"
#include "support/sanitized.hpp"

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

TEST_F(Study, FeaturesStudyShowsExactlyFFeaturesInEveryEnvironment) {
  StudyConfig c = read_study_config(config(
      {{"kind", "features"}, {"features_per_environment", {2, 4, 5}}, {"models", {"boltzmann"}}, {"designers", 2}}));
  StudySummary s = run_study(c, (dir_ / "out").string(), kQuiet);
  ASSERT_EQ(s.cells.size(), 3u);
  const std::size_t k = c.training.domain->feature_names().size();
  int checked = 0;
  for (const StudyCell& cell : s.cells) {
    const int f = cell.factors.at("features_per_environment").get<int>();
    // The cell's training set as the run kept it, read back as a world.
    const json record = read_json_file((dir_ / "out" / "cells" / (cell.id + ".json")).string());
    const World w = parse_world(record.at("training_set"), cell.id);
    ASSERT_EQ(w.environments.size(), c.training.environments.size()) << cell.id;
    for (const auto& e : w.environments) {
      const std::vector<bool> present = e->features_present();
      ASSERT_EQ(present.size(), k) << cell.id;
      EXPECT_EQ(std::count(present.begin(), present.end(), true), f) << cell.id << " " << e->name();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3 * 5);
  // The factor column, one level per cell.
  const std::string csv = slurp(s.csv_files[0]);
  EXPECT_NE(csv.substr(0, csv.find('\r')).find(",features_per_environment"), std::string::npos);
}

TEST_F(Study, TestEnvironmentsComeFromTheMainSetsDomainWhateverTheCellsTrainOn) {
  // Issue 11: one test distribution for every cell, not the training spec's. A features study
  // (cells train on generated sets of 2 and 5 features per environment) and a main study with
  // the same seed score on the same test environments: the shared reference's plans under θ*
  // match test environments drawn here from the main set's domain with the study's seed.
  StudyConfig features = read_study_config(config(
      {{"kind", "features"}, {"features_per_environment", {2, 5}}, {"models", {"boltzmann"}}, {"designers", 2}}));
  StudyConfig main = read_study_config(config({{"models", {"boltzmann"}}, {"designers", 2}}));
  run_study(features, (dir_ / "features").string(), kQuiet);
  run_study(main, (dir_ / "main").string(), kQuiet);
  const json a = read_json_file((dir_ / "features" / "study.json").string()).at("reference").at("tests");
  const json b = read_json_file((dir_ / "main" / "study.json").string()).at("reference").at("tests");
  EXPECT_EQ(a, b);
  Rng rng(derive_seed(main.seed, "tests"));
  const Domain& domain = *main.training.domain;
  ASSERT_EQ(a.size(), static_cast<std::size_t>(main.test_count));
  int compared = 0;
  for (int t = 0; t < main.test_count; ++t) {
    const auto env = domain.random_environment(rng, "test-" + std::to_string(t + 1));
    const Plan p = env->plan(main.truth);
    ASSERT_TRUE(p.feasible());
    EXPECT_EQ(a[t].at("environment"), env->name());
    EXPECT_DOUBLE_EQ(a[t].at("planned").get<double>(),
                     reward(main.truth, p.features) + env->fixed_reward(*p.trajectory));
    ++compared;
  }
  EXPECT_EQ(compared, 4);
}

TEST_F(Study, FactorialCellsSitOnTheirSideOfTheMedians) {
  StudyConfig c = read_study_config(config({{"kind", "factorial"},
                                            {"factorial", {{"samples", 12}}},
                                            {"generator", {{"proxies", 1000}}},
                                            {"models", {"boltzmann"}},
                                            {"designers", 1}}));
  StudySummary s = run_study(c, (dir_ / "out").string(), kQuiet);
  ASSERT_EQ(s.cells.size(), 4u);
  std::vector<int> picked;
  for (const StudyCell& cell : s.cells) {
    const json& t = cell.training_summary;
    const int sample = t.at("sample").get<int>();
    picked.push_back(sample);
    // The sampled set again, from its own seed: its estimates (the generator's proxies) are
    // those the split used, and the cell's labels must say on which side of each median it is.
    TrainingSetOptions o = c.generator;
    o.count = static_cast<int>(c.training.environments.size());
    o.seed = derive_seed(c.seed, "training sample", static_cast<std::uint64_t>(sample));
    const TrainingSetSummary again = generate_training_set(*c.training.domain, c.truth, o, nullptr, kQuiet).second;
    ASSERT_TRUE(again.success) << cell.id;
    double mean = 0;
    for (double x : again.feasible) mean += x / static_cast<double>(again.feasible.size());
    const bool large_feasible = cell.factors.at("feasible_size") == "large";
    const bool large_intersection = cell.factors.at("intersection_size") == "large";
    EXPECT_EQ(mean > t.at("median_mean_feasible").get<double>(), large_feasible) << cell.id;
    EXPECT_EQ(again.intersection > t.at("median_intersection").get<double>(), large_intersection) << cell.id;
  }
  // Four quadrants, four different sets.
  std::sort(picked.begin(), picked.end());
  EXPECT_EQ(std::unique(picked.begin(), picked.end()), picked.end());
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

TEST_F(Study, ArmStudyIsTheSameForAnyThreadCountAndNoRegretIsNegative) {
  // A small arm study: the bundled scenes, few proxies, candidates and Runs; the reference the
  // best of 4 starts; no risk-averse planning (as the arm study file).
  const int tests = test::full_or_sanitized(3, 1);
  StudyConfig c =
      read_study_config(config({{"training", std::string(IRD_DATA_DIR) + "/examples/arm/train3.json"},
                                {"truth", {{"head", -0.8}, {"torso", -0.4}, {"vase", -0.6}, {"table", -0.2}}},
                                {"designers", 2},
                                {"order", "counterbalanced"},
                                {"proxies", 12},
                                {"test_count", tests},
                                {"sampler", {{"chains", 2}, {"warmup", 100}, {"samples", 100}, {"thin", 1}}},
                                {"boltzmann", {{"candidates", 8}}},
                                {"slider", {{"max_runs_per_environment", 2}, {"patience", 1}}},
                                {"risk_averse_regret", false},
                                {"reference_domain", {{"planner", {{"restarts", 3}}}}}}));
  StudySummary one = run_study(c, (dir_ / "one").string(), Execution{1, false});
  StudySummary two = run_study(c, (dir_ / "two").string(), Execution{2, false});
  ASSERT_EQ(one.csv_files.size(), 2u);  // slider, boltzmann × product
  int regrets = 0;
  for (std::size_t f = 0; f < one.csv_files.size(); ++f) {
    const std::string a = slurp(one.csv_files[f]);
    EXPECT_EQ(a, slurp(two.csv_files[f])) << one.csv_files[f] << " differs between 1 and 2 threads";
    const auto rows = parse_csv(a, one.csv_files[f]);
    ASSERT_EQ(rows.size(), 1u + 2 * c.designers);
    std::map<std::string, std::size_t> col;
    for (std::size_t i = 0; i < rows[0].size(); ++i) col[rows[0][i]] = i;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      EXPECT_EQ(rows[r][col.at("regret_risk_averse")], "");  // not planned
      for (const char* m : {"regret_nominal", "regret_augmented"}) {
        const std::string& v = rows[r][col.at(m)];
        if (v.empty()) continue;  // augmented: joint rows only
        EXPECT_GE(std::stod(v), 0.0) << m;
        ++regrets;
      }
    }
  }
  EXPECT_EQ(regrets, 2 * 3 * c.designers);  // per designer: nominal twice, augmented once, per model
  EXPECT_EQ(slurp(dir_ / "one" / "study.json"), slurp(dir_ / "two" / "study.json"));
  // The reference of every test scene: the better of the planner's plan under the truth and the
  // best of 4 starts, judged in the test scene itself.
  const json ref = read_json_file((dir_ / "one" / "study.json").string()).at("reference");
  ASSERT_EQ(ref.at("tests").size(), static_cast<std::size_t>(tests));
  int improved = 0;
  for (const json& t : ref.at("tests")) {
    ASSERT_TRUE(t.at("best").is_number()) << t;
    EXPECT_GE(t.at("best").get<double>(), t.at("planned").get<double>());
    EXPECT_GE(t.at("best").get<double>(), t.at("searched").get<double>());
    improved += t.at("best").get<double>() > t.at("planned").get<double>();
  }
  EXPECT_EQ(ref.at("improved").get<int>(), improved);
  EXPECT_GE(ref.at("planner_gap").get<double>(), 0.0);
  EXPECT_NE(slurp(dir_ / "one" / "report.md").find("Regret reference: the better of"), std::string::npos);
}

TEST_F(Study, WithoutRiskAverseRegretTheOtherRegretsAreUnchanged) {
  StudyConfig with = read_study_config(config({{"models", {"boltzmann"}}}));
  StudyConfig without = read_study_config(config({{"models", {"boltzmann"}}, {"risk_averse_regret", false}}));
  const auto a = parse_csv(slurp(run_study(with, (dir_ / "a").string(), kQuiet).csv_files[0]), "a");
  const auto b = parse_csv(slurp(run_study(without, (dir_ / "b").string(), kQuiet).csv_files[0]), "b");
  ASSERT_EQ(a.size(), b.size());
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < a[0].size(); ++i) col[a[0][i]] = i;
  for (std::size_t r = 1; r < a.size(); ++r) {
    for (const char* m : {"regret_nominal", "regret_augmented", "proxies", "sampler_status"})
      EXPECT_EQ(a[r][col.at(m)], b[r][col.at(m)]) << m << " row " << r;
    EXPECT_FALSE(a[r][col.at("regret_risk_averse")].empty());
    EXPECT_TRUE(b[r][col.at("regret_risk_averse")].empty());
  }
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
  EXPECT_NE(error_of({{"risk_averse_regret", "no"}}).find("risk_averse_regret"), std::string::npos);
  // The reference's domain: the training domain's settings with others merged over them.
  EXPECT_NE(error_of({{"reference_domain", 3}}).find("reference_domain: expected an object"), std::string::npos);
  EXPECT_NE(error_of({{"reference_domain", {{"kind", "arm"}}}}).find("reference_domain.kind: the reference plans in"),
            std::string::npos);
  EXPECT_NE(error_of({{"reference_domain", {{"colour", "red"}}}}).find("reference_domain.colour"), std::string::npos)
      << error_of({{"reference_domain", {{"colour", "red"}}}});
  EXPECT_NE(error_of({{"reference_domain", {{"random", {{"rows", 0}}}}}}).find("reference_domain.random.rows"),
            std::string::npos)
      << error_of({{"reference_domain", {{"random", {{"rows", 0}}}}}});
  EXPECT_NE(error_of({{"reference_domain", {{"weight_min", -2}}}}).find("reference_domain: changes the proxy space"),
            std::string::npos)
      << error_of({{"reference_domain", {{"weight_min", -2}}}});
  // On the arm, what defines the problem (margin, smoothness, waypoints, feature scales) must
  // not differ either, only how plans are searched for.
  const json arm = {{"training", std::string(IRD_DATA_DIR) + "/examples/arm/train3.json"},
                    {"truth", {{"head", -0.8}, {"torso", -0.4}, {"vase", -0.6}, {"table", -0.2}}}};
  auto arm_reference = [&](const json& planner) {
    json extra = arm;
    extra["reference_domain"] = {{"planner", planner}};
    try {
      (void)read_study_config(config(extra));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  int refused = 0;
  for (const char* problem : {"margin", "smoothness_weight", "waypoints", "sigma_table", "constraint_tolerance"}) {
    const std::string e = arm_reference({{problem, problem == std::string("waypoints") ? json(30) : json(0.07)}});
    EXPECT_NE(
        e.find("reference_domain.planner." + std::string(problem) + ": changes a setting of the planning problem"),
        std::string::npos)
        << problem << ": " << e;
    refused += !e.empty();
  }
  EXPECT_EQ(refused, 5);
  EXPECT_EQ(arm_reference({{"restarts", 9}, {"via_starts", 2}, {"seed", 4}, {"max_convexify_iterations", 200}}), "");
  EXPECT_EQ(arm_reference({{"screen_iterations", 0},
                           {"screen_waypoints", 9},
                           {"screen_keep", 2},
                           {"screen_restarts", 3},
                           {"qp_tolerance", 1e-6}}),
            "");  // the screening and the QP's tolerance are how plans are searched for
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
