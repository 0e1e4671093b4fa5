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

TEST_F(StudyCli, ProgressOnATerminalOnly) {
  write_study("study.json", R"("kind": "main", "models": ["boltzmann"])");
  // Under a pseudo-terminal (util-linux `script`, Essential in Debian) stderr is a terminal:
  // the designers' progress line is drawn; with --quiet, or into a file, it is not.
  auto on_terminal = [&](const std::string& args) {
    const std::string cmd = "cd '" + dir_.string() + "' && timeout -k 10 300 script -qec \"'" + std::string(IRD_CLI) +
                            "' " + args + "\" /dev/null > terminal.txt 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return slurp(dir_ / "terminal.txt");
  };
  const std::string shown = on_terminal("study --config study.json --out-dir a");
  EXPECT_NE(shown.find("study: designers: "), std::string::npos) << shown;
  EXPECT_NE(shown.find("study main: 1 cells (0 resumed)"), std::string::npos) << shown;
  const std::string quiet = on_terminal("study --config study.json --out-dir b --quiet");
  EXPECT_EQ(quiet.find("study: designers"), std::string::npos) << quiet;
  Result to_file = run("study --config study.json --out-dir c");
  ASSERT_EQ(to_file.code, 0) << to_file.err;
  EXPECT_EQ(to_file.err.find("study: designers"), std::string::npos) << to_file.err;
  // The progress changes nothing in the results.
  EXPECT_EQ(slurp(dir_ / "a" / "study-boltzmann-product.csv"), slurp(dir_ / "c" / "study-boltzmann-product.csv"));
}

TEST_F(StudyCli, CellWithoutATrainingSetExitsTwoNamingItAndKeepsFinishedCells) {
  // environments-3 is drawn from the main set; environments-7 cannot meet an intersection of 0.9.
  write_study("study.json", R"("kind": "environments", "environments": [3, 7], "models": ["boltzmann"],
      "generator": {"proxies": 100, "min_intersection": 0.9, "max_intersection": 1.0, "max_attempts": 2})");
  Result r = run("study --config study.json --out-dir out --quiet");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("environments-7-boltzmann"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "cells" / "environments-3-boltzmann.json"));
}

}  // namespace
