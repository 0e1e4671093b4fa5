// The field lists and their JSON archives: generic checks for every settings struct of the
// library (tests/support/settings_checks.hpp), and the mechanism's own behaviour.
#include "ird/core/settings.hpp"
#include "ird/config.hpp"

#include <gtest/gtest.h>

#include "ird/arm/arm_domain.hpp"
#include "ird/evaluation/posterior_planning.hpp"
#include "ird/grid/grid_domain.hpp"
#include "ird/inference/metropolis.hpp"
#include "ird/io/settings_json.hpp"
#include "ird/studies/designer.hpp"
#include "ird/studies/experiment.hpp"
#include "ird/studies/training_set.hpp"
#include "support/settings_checks.hpp"

namespace ird {
namespace {

using testing::error_of;

TEST(Settings, EveryStructRoundTripsAndEnforcesEveryBound) {
  testing::check_settings_struct<SamplerOptions>();
  testing::check_settings_struct<RiskAverseOptions>();
  testing::check_settings_struct<DesignerOptions>();
  testing::check_settings_struct<TrainingSetOptions>();
  testing::check_settings_struct<ExperimentConfig>();
  testing::check_settings_struct<grid::GridSpec>();
#if IRD_HAVE_IPOPT  // the round trip tries every choice, and a build without Ipopt refuses "nlp" (below)
  testing::check_settings_struct<arm::PlannerOptions>();
  testing::check_settings_struct<arm::ArmSpec>();
#endif
}

TEST(Settings, NestedStructsKeepTheirOwnChecks) {
  // ExperimentConfig has no IsValid of its own; its sampler's (chains x samples) still applies.
  const json j = {{"sampler", {{"chains", 1024}, {"samples", 100000}}}};
  EXPECT_EQ(error_of([&] {
              read_settings<ExperimentConfig>(j, "e.json");
            }).rfind("e.json: sampler.samples: chains x samples", 0),
            0u);
  arm::ArmSpec spec;
  spec.planner.min_trust = 1;
  std::string error;
  EXPECT_FALSE(check_fields(spec, &error));
  EXPECT_EQ(error, "planner.initial_trust: expected > min_trust");
  // Choices read and write by name.
  const json nlp = {{"planner", {{"method", "nlp"}, {"qp_solver", "ipopt"}}}};
#if IRD_HAVE_IPOPT
  arm::ArmSpec read = read_settings<arm::ArmSpec>(nlp, "w.json: domain");
  EXPECT_EQ(read.planner.method, arm::PlannerOptions::Method::kNlp);
  EXPECT_EQ(read.planner.qp_solver, arm::PlannerOptions::QpSolver::kIpopt);
  EXPECT_EQ(settings_json(read)["planner"]["method"], "nlp");
#else
  EXPECT_EQ(error_of([&] { read_settings<arm::ArmSpec>(nlp, "w.json: domain"); }),
            "w.json: domain.planner.method: \"nlp\" needs Ipopt, and this ird was built without it (IRD_WITH_IPOPT); "
            "use \"sco\"");
#endif
  EXPECT_EQ(error_of([] {
              read_settings<arm::ArmSpec>(json{{"planner", {{"method", "fast"}}}}, "w.json: domain");
            }),
            "w.json: domain.planner.method: expected \"sco\" or \"nlp\", got \"fast\"");
  // Bounds between two fields are the struct's own check, naming the first.
  TrainingSetOptions t;
  t.min_feasible = 0.6;
  EXPECT_FALSE(t.IsValid(&error));
  EXPECT_EQ(error, "min_feasible: expected at most max_feasible (0.5), got 0.6");
}

TEST(Settings, ExperimentsOldSpellingsAreGone) {
  const json old = {{"designer", {{"count", 3}}}};
  EXPECT_EQ(error_of([&] { read_settings<ExperimentConfig>(old, "e.json"); }), "e.json: designer.count: unknown field");
  EXPECT_EQ(read_settings<ExperimentConfig>(json{{"designers", 3}}, "e.json").designers, 3);
}

TEST(Settings, DescribeGivesNameTypeDefaultRangeAndDoc) {
  std::vector<FieldInfo> f = describe_fields<SamplerOptions>();
  ASSERT_GE(f.size(), 8u);
  EXPECT_EQ(f[0].name, "chains");
  EXPECT_EQ(f[0].type, FieldType::kInteger);
  EXPECT_EQ(f[0].default_value, SamplerOptions{}.chains);
  EXPECT_EQ(f[0].expected, "an integer in [1, 1024]");
  EXPECT_FALSE(f[0].doc.empty());
  EXPECT_FALSE(f[0].why.empty());
  for (const FieldInfo& i : f) {
    EXPECT_FALSE(i.doc.empty()) << i.name;
    EXPECT_FALSE(i.why.empty()) << i.name;
  }
  // The warm-up default is the struct's, wherever it is read.
  SamplerOptions o;
  EXPECT_EQ(read_settings<SamplerOptions>(json::object(), "x").warmup, o.warmup);
}

TEST(Settings, RangeTexts) {
  Range r;
  EXPECT_EQ(r.expected(false), "a finite number");
  r.lo = 0;
  r.lo_open = true;
  EXPECT_EQ(r.expected(false), "a number > 0");
  r.hi = 1;
  r.hi_open = true;
  EXPECT_EQ(r.expected(false), "a number in (0, 1)");
  r.lo_open = false;
  EXPECT_EQ(r.expected(false), "a number in [0, 1)");
  EXPECT_FALSE(r.contains(1));
  EXPECT_TRUE(r.contains(0));
  EXPECT_FALSE(r.contains(NAN));
  Range w;
  w.lo = 0.05;
  EXPECT_EQ(w.expected(false), "a number >= 0.05");
}

TEST(Settings, CheckFieldsFindsValuesBuiltInCode) {
  SamplerOptions o;
  o.chains = 2000;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "chains: expected an integer in [1, 1024], got 2000");
  o.chains = 4;
  o.target_acceptance = 1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "target_acceptance: expected a number in (0, 1), got 1.0");
  // Relations between fields stay the struct's own checks, named by the field.
  o.target_acceptance = 0.3;
  o.chains = 1024;
  o.samples = 100000;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("samples: chains x samples", 0), 0u) << error;
  EXPECT_NE(error_of([&] {
              read_settings<SamplerOptions>(json{{"chains", 1024}, {"samples", 100000}}, "f.json: sampler");
            }).find("f.json: sampler.samples: chains x samples"),
            std::string::npos);
}

TEST(Settings, HugeAndNegativeLiteralsDoNotWrap) {
  const json huge = json::parse(R"({"chains": 18446744073709551615})");
  EXPECT_EQ(error_of([&] { read_settings<SamplerOptions>(huge, "f.json"); }),
            "f.json: chains: expected an integer in [1, 1024], got 18446744073709551615");
  EXPECT_EQ(error_of([] { read_settings<SamplerOptions>(json::parse(R"({"warmup": -1})"), "f.json"); }),
            "f.json: warmup: expected an integer in [0, 100000000], got -1");
}

}  // namespace
}  // namespace ird
