// A project file's settings come from ProjectSettings' field list: the same names, ranges and
// defaults as the experiments' (sampler, risk_averse), errors naming the JSON path.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "ird/studio/project.hpp"
#include "support/settings_checks.hpp"

namespace ird::studio {
namespace {

namespace fs = std::filesystem;

TEST(ProjectSettings, EveryStructRoundTripsAndEnforcesEveryBound) {
  ird::testing::check_settings_struct<PreviewSettings>();
  ird::testing::check_settings_struct<StudySettings>();
  ird::testing::check_settings_struct<InferenceSettings>();
  ird::testing::check_settings_struct<ProjectSettings>();
}

TEST(ProjectSettings, ProjectFilesUseTheExperimentsNamesAndDefaults) {
  const fs::path dir = fs::temp_directory_path() / ("ird-project-settings-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string world = std::string(IRD_DATA_DIR) + "/examples/grid/train5.json";
  auto read = [&](const std::string& settings) {
    std::ofstream(dir / "p.json") << R"({"format": "ird.project", "id": "p", "world": ")" + world + "\"" + settings +
                                         "}";
    return read_project((dir / "p.json").string());
  };
  auto error = [&](const std::string& settings) { return ird::testing::error_of([&] { read(settings); }); };
  // Defaults are the structs' own: the sampler's warm-up is the same as an experiment's.
  auto p = read("");
  EXPECT_EQ(p->inference.sampler.warmup, SamplerOptions{}.warmup);
  EXPECT_EQ(p->inference.sampler.samples, SamplerOptions{}.samples);
  EXPECT_EQ(p->inference.risk.samples, RiskAverseOptions{}.samples);
  EXPECT_EQ(p->study.test_count, StudySettings{}.test_count);
  // Every sampler field is settable, with the same range as everywhere.
  p = read(R"(, "inference": {"seed": 7, "sampler": {"chains": 100, "initial_scale": 0.2, "max_rhat": 1.1,
              "min_acceptance": 0.01}, "risk_averse": {"samples": 8, "quantile": 0.2}}, "study": {"seed": 9})");
  EXPECT_EQ(p->inference.sampler.chains, 100);
  EXPECT_EQ(p->inference.sampler.seed, 7u);
  EXPECT_EQ(p->inference.sampler.initial_scale, 0.2);
  EXPECT_EQ(p->inference.sampler.max_rhat, 1.1);
  EXPECT_EQ(p->inference.sampler.min_acceptance, 0.01);
  EXPECT_EQ(p->inference.risk.samples, 8);
  EXPECT_EQ(p->inference.risk.quantile, 0.2);
  EXPECT_EQ(p->study.seed, 9u);
  const std::string file = (dir / "p.json").string();
  EXPECT_EQ(error(R"(, "inference": {"sampler": {"chains": 2000}})"),
            file + ": inference.sampler.chains: expected an integer in [1, 1024], got 2000");
  EXPECT_EQ(error(R"(, "inference": {"sampler": {"chains": 1024, "samples": 100000}})")
                .rfind(file + ": inference.sampler.samples: chains x samples", 0),
            0u);
  // The old flat spellings are gone, not aliases.
  EXPECT_EQ(error(R"(, "inference": {"risk_samples": 4})"), file + ": inference.risk_samples: unknown field");
  EXPECT_EQ(error(R"(, "inference": {"chains": 4})"), file + ": inference.chains: unknown field");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ird::studio
