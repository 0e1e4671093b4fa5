// `ird study` as a user runs it: bad study files end with exit 2 naming the field, a small
// study writes its CSVs and report, and a second run resumes instead of starting again.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_fixture.hpp"

namespace fs = std::filesystem;

namespace {

using namespace ird::testing;

class StudyCli : public CliFixture {
 protected:
  StudyCli() : CliFixture("ird-study-cli") {}
  // A small study; `fields` is spliced into the JSON object.
  void write_study(const std::string& name, const std::string& fields) {
    std::ofstream(dir_ / name) << R"({"format": "ird.study", "training": ")" << IRD_DATA_DIR
                               << R"(/examples/grid/train5.json",
      "truth": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95},
      "designers": 2, "proxies": 200, "test_count": 3, "boltzmann": {"candidates": 100},
      "sampler": {"chains": 2, "warmup": 100, "samples": 100, "thin": 1}, )"
                               << fields << "}";
  }
  void expect_study_error(const std::string& fields, const std::vector<std::string>& expected) {
    SCOPED_TRACE(fields);
    write_study("bad.json", fields);
    expect_input_error("study --config bad.json --out-dir out", expected);
  }
};

TEST_F(StudyCli, BadStudyFilesExitTwoNamingTheField) {
  expect_study_error(R"("kind": "sweep")", {"bad.json: kind", "main, environments, features, factorial"});
  expect_study_error(R"("kind": "features", "features_per_environment": [2, 6])",
                     {"bad.json: features_per_environment[1]", "5 features"});
  expect_study_error(R"("kind": "environments", "environments": [3, 31])", {"bad.json: environments[1]"});
  expect_study_error(R"("kind": "main", "slider": {"patience": 0})", {"bad.json: slider.patience"});
  expect_study_error(R"("kind": "main", "joint_normalisers": ["both"])", {"bad.json: joint_normalisers[0]"});
  Result r = run("study --config missing.json --out-dir out");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
}

TEST_F(StudyCli, SmallStudyWritesCsvsAndResumes) {
  write_study("study.json", R"("kind": "main", "models": ["boltzmann", "slider"])");
  Result first = run("study --config study.json --out-dir out --threads 2");
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_NE(first.out.find("study-boltzmann-product.csv"), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("study-slider-product.csv"), std::string::npos) << first.out;
  const std::string csv = slurp(dir_ / "out" / "study-slider-product.csv");
  EXPECT_EQ(csv.rfind("study,participant,participant_index,stage,condition,", 0), 0u) << csv.substr(0, 200);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report.md"));
  Result again = run("study --config study.json --out-dir out --threads 1");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("2 resumed"), std::string::npos) << again.err;
  EXPECT_EQ(slurp(dir_ / "out" / "study-slider-product.csv"), csv);
}

}  // namespace
