// The slider-tuning designer: its log read back by the studio's measures code, its time from
// the Keystroke-Level Model worked out by hand, its submissions checked through the planner,
// and joint design equal to independent design where they are the same task (one environment).
#include "ird/studies/slider_designer.hpp"

#include <gtest/gtest.h>

#include "ird/io/world_file.hpp"
#include "support/worlds.hpp"

namespace ird {
namespace {

const Vector kTruth = (Vector(5) << -0.1, -0.35, -0.5, -0.7, -0.95).finished();

std::vector<std::string> names(const EnvironmentSet& envs) {
  std::vector<std::string> n;
  for (const auto& e : envs) n.push_back(e->name());
  return n;
}

TEST(SliderDesigner, LogReadsBackAsTheStudioMeasuresIt) {
  World w = read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json");
  SliderDesigner designer(*w.domain, w.environments, kTruth, {});
  const auto& features = w.domain->feature_names();
  int matched_checked = 0;
  for (int seed = 1; seed <= 6; ++seed) {
    Rng rng(seed);
    std::vector<StudyEvent> log(1);
    log[0].type = StudyEvent::Type::kStart;
    std::int64_t clock = 0;
    const std::array<DesignMode, 2> order{DesignMode::kIndependent, DesignMode::kJoint};
    SliderSession ind = designer.design(DesignMode::kIndependent, rng, log, clock);
    SliderSession joint = designer.design(DesignMode::kJoint, rng, log, clock);
    // Times never go back; joint actions have no environment.
    for (std::size_t i = 1; i < log.size(); ++i) ASSERT_GE(log[i].time_ms, log[i - 1].time_ms);
    for (const auto& e : log) {
      if (e.condition == DesignMode::kJoint && e.type != StudyEvent::Type::kStart) {
        EXPECT_EQ(e.environment, "");
      }
    }
    auto m = derive_measures(log, order, features, designer.initial());
    EXPECT_EQ(m[0].runs_total, ind.runs);
    EXPECT_EQ(m[1].runs_total, joint.runs);
    EXPECT_GE(m[0].runs_total, static_cast<int>(w.environments.size()));  // at least one Run each
    EXPECT_NEAR(m[0].total_seconds + m[1].total_seconds, clock / 1000.0, 1e-9);
    // The submissions are what the log replays to.
    EXPECT_EQ(replay_proxies(log, DesignMode::kIndependent, names(w.environments), features, designer.initial()),
              ind.proxies);
    EXPECT_EQ(replay_proxies(log, DesignMode::kJoint, names(w.environments), features, designer.initial()),
              joint.proxies);
    // An environment counted as matched really gives the desired trajectory (checked by the planner).
    int matched = 0;
    for (std::size_t e = 0; e < w.environments.size(); ++e) {
      const Plan got = w.environments[e]->plan(ind.proxies[e]);
      const Plan want = w.environments[e]->plan(kTruth);
      matched += w.environments[e]->distance(*got.trajectory, *want.trajectory) == 0 ? 1 : 0;
    }
    EXPECT_EQ(matched, ind.matched);
    matched_checked += matched;
    for (const Vector& p : ind.proxies) EXPECT_TRUE(w.domain->proxy_space().contains(p));
  }
  EXPECT_GT(matched_checked, 0);  // the designer does match environments, so the check above ran
}

TEST(SliderDesigner, TimeIsTheKeystrokeLevelModelsSum) {
  // One environment whose desired path is the initial sliders' path: look at the desired path
  // (M), Run (P + 2B), the planner's reply (R), look (M), submit (P + 2B).
  World w = test::grid_world(R"([{"name": "a", "rows": ["rrrr", "rrrr"], "start": [0, 0], "goal": [1, 3]}])");
  const Box& box = w.domain->proxy_space();
  const Vector middle = (box.lower + box.upper) / 2;
  SliderDesignerOptions o;
  SliderDesigner designer(*w.domain, w.environments, middle, o);
  for (DesignMode c : {DesignMode::kIndependent, DesignMode::kJoint}) {
    Rng rng(1);
    std::vector<StudyEvent> log;
    std::int64_t clock = 0;
    SliderSession s = designer.design(c, rng, log, clock);
    const double click = o.point_seconds + 2 * o.button_seconds;
    EXPECT_EQ(clock, std::llround((o.mental_seconds + click + o.response_seconds + o.mental_seconds + click) * 1000));
    EXPECT_EQ(s.runs, 1);
    EXPECT_EQ(s.matched, 1);
    ASSERT_EQ(log.size(), 2u);  // run, submit: no slider moved
  }
}

TEST(SliderDesigner, JointEqualsIndependentWithOneEnvironment) {
  // With one environment both conditions are the same task: same draws, same actions, same
  // time. Anything that made joint harder by fiat would show here.
  World w = read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json");
  // The first environment whose path at the studio's initial sliders (the middle of the proxy
  // space) is not the desired one, so the designer has to move sliders.
  const Box& box = w.domain->proxy_space();
  const Vector initial = (box.lower + box.upper) / 2;
  const Environment* chosen = nullptr;
  for (const auto& e : w.environments) {
    const Plan start = e->plan(initial), desired = e->plan(kTruth);
    if (e->distance(*start.trajectory, *desired.trajectory) > w.domain->feasible_epsilon()) {
      chosen = e.get();
      break;
    }
  }
  ASSERT_NE(chosen, nullptr) << "every environment starts at its desired path";
  EnvironmentSet one;
  one.push_back(w.domain->parse_environment(chosen->to_json(), "copy"));
  SliderDesigner designer(*w.domain, one, kTruth, {});
  int with_sliders = 0;
  for (int seed = 1; seed <= 8; ++seed) {
    std::vector<StudyEvent> a, b;
    std::int64_t ta = 0, tb = 0;
    Rng ra(seed), rb(seed);
    SliderSession ind = designer.design(DesignMode::kIndependent, ra, a, ta);
    SliderSession joint = designer.design(DesignMode::kJoint, rb, b, tb);
    EXPECT_EQ(ta, tb);
    EXPECT_EQ(ind.runs, joint.runs);
    EXPECT_EQ(ind.proxies, joint.proxies);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].type, b[i].type);
      EXPECT_EQ(a[i].feature, b[i].feature);
      EXPECT_EQ(a[i].value, b[i].value);
    }
    with_sliders += a.size() > 2 ? 1 : 0;
  }
  EXPECT_GT(with_sliders, 0);  // sliders were moved, so the comparison covered the heuristic
}

TEST(SliderDesigner, ArmThroughTheSeam) {
  World w = read_world(std::string(IRD_DATA_DIR) + "/examples/arm/train3.json");
  EnvironmentSet one;
  one.push_back(w.domain->parse_environment(w.environments[0]->to_json(), "copy"));
  SliderDesignerOptions o;
  o.max_runs_per_environment = 3;
  const Box& box = w.domain->proxy_space();
  const Vector truth = box.lower + 0.3 * (box.upper - box.lower);
  SliderDesigner designer(*w.domain, one, truth, o);
  Rng rng(4);
  std::vector<StudyEvent> log;
  std::int64_t clock = 0;
  SliderSession s = designer.design(DesignMode::kJoint, rng, log, clock);
  EXPECT_GE(s.runs, 1);
  EXPECT_LE(s.runs, 3);
  ASSERT_EQ(s.proxies.size(), 1u);
  EXPECT_TRUE(box.contains(s.proxies[0]));
  EXPECT_EQ(log.back().type, StudyEvent::Type::kSubmit);
}

TEST(SliderDesigner, BadOptionsNameTheField) {
  World w = read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json");
  auto message = [&](SliderDesignerOptions o) {
    try {
      SliderDesigner d(*w.domain, w.environments, kTruth, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SliderDesignerOptions o;
  o.perception_noise = 2;
  EXPECT_NE(message(o).find("perception_noise"), std::string::npos);
  o = {};
  o.step_shrink = 1;
  EXPECT_NE(message(o).find("step_shrink"), std::string::npos);
  o = {};
  o.sliders_per_run = 6;
  EXPECT_NE(message(o).find("sliders_per_run"), std::string::npos);
  o = {};
  o.mental_seconds = -1;
  EXPECT_NE(message(o).find("mental_seconds"), std::string::npos);
  EXPECT_EQ(message({}), "");
}

TEST(SliderDesigner, SharedRunsChangeNothing) {
  // Designer 4 of a designer object that already served designers 1-3 (and shares their Runs)
  // does exactly what it does on a fresh object that planned nothing before.
  World w = read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json");
  SliderDesigner used(*w.domain, w.environments, kTruth, {});
  SliderDesigner fresh(*w.domain, w.environments, kTruth, {});
  const long n = static_cast<long>(w.environments.size());
  long views = 0;  // environments looked at after a Run: one per independent Run, all per joint Run
  auto both = [&](const SliderDesigner& d, int seed) {
    Rng rng(seed);
    std::vector<StudyEvent> log;
    std::int64_t clock = 0;
    SliderSession ind = d.design(DesignMode::kIndependent, rng, log, clock);
    SliderSession joint = d.design(DesignMode::kJoint, rng, log, clock);
    if (&d == &fresh) views += ind.runs + n * joint.runs;
    return std::make_tuple(ind.proxies, joint.proxies, log.size(), clock, ind.runs + joint.runs);
  };
  for (int seed = 1; seed <= 3; ++seed) (void)both(used, seed);
  const long before = used.runs_shared();
  EXPECT_GT(before, 0);  // every designer's first Runs (the initial sliders) are the same
  EXPECT_EQ(both(used, 4), both(fresh, 4));
  EXPECT_GT(used.runs_shared(), before);
  // On one thread every view was planned once or shared.
  EXPECT_EQ(fresh.runs_planned() + fresh.runs_shared(), views);
  EXPECT_GT(fresh.runs_shared(), 0);  // joint's first Run repeats independent's first Runs
}

}  // namespace
}  // namespace ird
