#include "ird/studies/experiment.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

namespace ird {
namespace {

const std::string kDemo = std::string(IRD_DATA_DIR) + "/examples/grid/demo.json";

ExperimentConfig small(const ExperimentConfig& base) {
  ExperimentConfig c = base;
  c.proxies = 1000;
  c.test_count = 12;
  c.designers = 2;
  c.designer.candidates = 300;
  c.sampler.warmup = 300;
  c.sampler.samples = 500;
  return c;
}

TEST(Experiment, BundledDemoReadsAndRunsDeterministically) {
  ExperimentFile f = read_experiment(kDemo);
  ASSERT_EQ(f.training.environments.size(), 5u);
  ExperimentResult one = run_experiment(f.training, small(f.config), {1, false});
  ExperimentResult two = run_experiment(f.training, small(f.config), {2, false});
  EXPECT_TRUE(one.regret.regret == two.regret.regret);  // same seed, any thread count
  EXPECT_TRUE(one.designers[1].independent.posterior.draws == two.designers[1].independent.posterior.draws);
  ASSERT_EQ(one.regret.policies.size(), 5u);
  ASSERT_EQ(one.regret.regret.rows(), 2 * 12);
  EXPECT_GE(one.regret.regret.minCoeff(), -1e-12);  // exact grid planner: no negative regret
  json j = experiment_result_json(one, f.training, small(f.config));
  EXPECT_EQ(j["regret"].size(), 5u);
  EXPECT_EQ(j["designers"].size(), 2u);
  EXPECT_EQ(j["designers"][0]["proxies"]["independent"].size(), 5u);
  // Another seed changes the result.
  ExperimentConfig other = small(f.config);
  other.seed = f.config.seed + 1;
  EXPECT_FALSE(run_experiment(f.training, other, {2, false}).regret.regret == one.regret.regret);
  // Every plan of the grid is optimal, and the file says so.
  EXPECT_EQ(j["plan_status"]["regret"]["plans"].size(), 0u);
  EXPECT_EQ(j["plan_status"]["proxy_tables"]["train-1"]["optimal"], 1000);
  // Designer i's streams hang below ("designer", i): a third designer leaves the first two as they were.
  ExperimentConfig three = small(f.config);
  three.designers = 3;
  ExperimentResult more = run_experiment(f.training, three, {2, false});
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(more.designers[i].independent.posterior.draws == one.designers[i].independent.posterior.draws) << i;
    EXPECT_TRUE(more.designers[i].joint_proxy == one.designers[i].joint_proxy) << i;
  }
}

TEST(Seeds, StreamsDerivedByNameNeverCoincide) {
  // The study's whole tree for 1000 designers under two master seeds: no two streams share a
  // seed (the old scheme gave designer 900's choices designer 0's sampler seed).
  std::set<std::uint64_t> seen;
  int streams = 0;
  auto add = [&](std::uint64_t s) {
    ++streams;
    EXPECT_TRUE(seen.insert(s).second) << "collision at stream " << streams;
  };
  for (std::uint64_t master : {1ULL, 2ULL}) {
    for (const char* name : {"proxies", "candidates", "tests"}) add(derive_seed(master, name));
    for (std::uint64_t i = 0; i < 1000; ++i) {
      const std::uint64_t d = derive_seed(master, "designer", i);
      add(d);
      for (const char* name : {"choices", "posterior.independent", "posterior.augmented"}) {
        add(derive_seed(d, name));
        for (std::uint64_t c = 0; c < 4; ++c) add(derive_seed(derive_seed(d, name), "chain", c));
      }
    }
  }
  EXPECT_EQ(static_cast<int>(seen.size()), streams);
  // Deterministic, and every part of the input matters (the name's length too).
  EXPECT_EQ(derive_seed(7, "chain", 3), derive_seed(7, "chain", 3));
  EXPECT_NE(derive_seed(7, "chain", 3), derive_seed(7, "chain", 4));
  EXPECT_NE(derive_seed(7, "chain", 3), derive_seed(8, "chain", 3));
  EXPECT_NE(derive_seed(7, "chain"), derive_seed(7, "chains"));
  EXPECT_NE(derive_seed(7, std::string_view("a\0", 2)), derive_seed(7, "a"));
  EXPECT_NE(derive_seed(1ULL << 32, "x"), derive_seed(1, "x"));
}

TEST(Experiment, ConfigRoundTripsAndBadFieldsAreNamed) {
  ExperimentFile f = read_experiment(kDemo);
  auto dir = std::filesystem::temp_directory_path() / "ird-experiment-test";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(f.training_path, dir / "train5.json", std::filesystem::copy_options::overwrite_existing);
  json j = experiment_json(f.config, f.training.domain->feature_names(), "train5.json");
  auto write = [&](const json& x) {
    std::ofstream(dir / "exp.json") << x.dump();
    return (dir / "exp.json").string();
  };
  ExperimentFile again = read_experiment(write(j));
  EXPECT_EQ(experiment_json(again.config, again.training.domain->feature_names(), "train5.json"), j);
  auto error = [&](json x) {
    try {
      read_experiment(write(x));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  json bad = j;
  bad["truth"]["lava"] = 0.3;
  EXPECT_NE(error(bad).find("truth: weight 4"), std::string::npos) << error(bad);
  bad = j;
  bad["sampler"]["chans"] = 4;
  EXPECT_NE(error(bad).find("sampler.chans: unknown field"), std::string::npos) << error(bad);
  bad = j;
  bad["training"] = "missing.json";
  EXPECT_NE(error(bad).find("missing.json: cannot open"), std::string::npos) << error(bad);
  bad = j;
  bad["beta"] = -1;
  EXPECT_NE(error(bad).find("beta"), std::string::npos);
}

}  // namespace
}  // namespace ird
