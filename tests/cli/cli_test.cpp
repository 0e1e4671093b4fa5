// End-to-end tests of the `ird` command line's happy paths: they must work and be reproducible,
// for the grid and the arm (bad input: cli_bad_input_test.cpp; outputs: fault_injection_test.cpp).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <map>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_fixture.hpp"
#include "ird/arm/collision.hpp"
#include "ird/arm/scene_io.hpp"
#include "ird/core/common.hpp"

namespace fs = std::filesystem;

namespace {

using namespace ird::testing;

// --- happy paths -----------------------------------------------------------------------------

TEST_F(Cli, HelpExitsZero) {
  Result top = run("--help");
  EXPECT_EQ(top.code, 0) << top.err;
  for (const char* sub : {"generate", "plan", "tables", "design", "infer", "evaluate", "feasible", "demo"})
    EXPECT_NE(top.out.find(sub), std::string::npos) << sub;
  Result infer = run("infer --help");
  EXPECT_EQ(infer.code, 0) << infer.err;
  EXPECT_NE(infer.out.find("--proxies"), std::string::npos) << infer.out;
  EXPECT_NE(infer.out.find("--world"), std::string::npos) << infer.out;
}

TEST_F(Cli, GenerateIsDeterministic) {
  Result a = run("generate -n 3 --seed 5");
  ASSERT_EQ(a.code, 0) << a.err;
  Result b = run("generate -n 3 --seed 5");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_FALSE(a.out.empty());
  Result c = run("generate -n 3 --seed 6");
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(a.out, c.out);  // the seed matters
  // The output is a world file that reads back.
  ird::json w = ird::json::parse(a.out);
  EXPECT_EQ(w["format"], "ird.environments");
  EXPECT_EQ(w["environments"].size(), 3u);
  write("gen.json", a.out);
  Result p = run("plan -w gen.json --weights weights.json");
  EXPECT_EQ(p.code, 0) << p.err;
  // Written with -o, the file holds the same JSON.
  ASSERT_EQ(run("generate -n 3 --seed 5 -o g1.json").code, 0);
  EXPECT_EQ(ird::json::parse(read("g1.json")), w);
}

// --cache-dir keeps each drawn environment's tables: a second search over the same draws with
// other bounds gives what a search without the cache gives and plans no environment again (no
// new cache file), while one that goes on past the first run's draws adds a file per draw.
TEST_F(Cli, TrainingSearchesShareTheirPlansThroughTheCache) {
  const std::string common = "generate --training --truth weights.json -n 3 --proxies 300 --search pool --seed 4 ";
  const std::string impossible = "--min-intersection 0.3 --max-intersection 0.3 ";
  auto files = [&] {
    int n = 0;
    for (const auto& f : fs::directory_iterator(path("cache"))) n += f.path().extension() == ".npz";
    return n;
  };
  // Bounds no set meets: all 12 draws planned and cached.
  EXPECT_EQ(run(common + impossible + "--max-attempts 12 --cache-dir cache -o none.json").code, 2);
  ASSERT_EQ(files(), 12);
  // Bounds a set among those draws meets: the uncached answer, no new file.
  Result cached = run(common + "--max-attempts 12 --cache-dir cache -o cached.json");
  Result fresh = run(common + "--max-attempts 12 -o fresh.json");
  ASSERT_EQ(fresh.code, 0) << fresh.err;
  ASSERT_EQ(cached.code, 0) << cached.err;
  EXPECT_EQ(read("cached.json"), read("fresh.json"));
  EXPECT_EQ(files(), 12);
  // A longer search plans the new draws only, and caches them.
  EXPECT_EQ(run(common + impossible + "--max-attempts 15 --cache-dir cache -o none.json").code, 2);
  EXPECT_EQ(files(), 15);
  EXPECT_FALSE(fs::exists(path("none.json")));
}

TEST_F(Cli, PlanRewardIsWeightsDotFeatures) {
  const double theta[5] = {-0.1, -0.35, -0.5, -0.7, -0.95};
  const char* names[5] = {"road", "grass", "sand", "water", "lava"};
  write("truth.json", weights(theta[0], theta[1], theta[2], theta[3], theta[4]));
  Result r = run("plan -w '" + kTrain5 + "' --weights truth.json -o plans.json");
  ASSERT_EQ(r.code, 0) << r.err;
  ird::json out = ird::json::parse(read("plans.json"));
  EXPECT_EQ(out["format"], "ird.plans");
  ird::json world_file = ird::json::parse(slurp(kTrain5));
  const auto& envs = world_file["environments"];
  const auto& plans = out["plans"];
  ASSERT_EQ(plans.size(), envs.size());
  ASSERT_EQ(plans.size(), 5u);
  for (std::size_t i = 0; i < plans.size(); ++i) {
    SCOPED_TRACE(plans[i]["environment"].dump());
    EXPECT_EQ(plans[i]["environment"], envs[i]["name"]);
    double dot = 0, length = 0;
    for (int f = 0; f < 5; ++f) {
      double phi = plans[i]["features"][names[f]].get<double>();
      EXPECT_GE(phi, 0.0);
      dot += theta[f] * phi;
      length += phi;
    }
    EXPECT_NEAR(plans[i]["reward"].get<double>(), dot, 1e-9);
    EXPECT_EQ(plans[i]["fixed_reward"].get<double>(), 0.0);  // the grid has none
    EXPECT_EQ(plans[i]["objective"].get<double>(), plans[i]["reward"].get<double>());
    EXPECT_LT(dot, 0.0);  // every step costs
    const auto& path = plans[i]["trajectory"]["path"];
    ASSERT_GE(path.size(), 2u);
    EXPECT_EQ(path.front(), envs[i]["start"]);
    EXPECT_EQ(path.back(), envs[i]["goal"]);
    // Path length: straight steps 1, diagonals sqrt(2); the features sum to it.
    double walked = 0;
    for (std::size_t s = 1; s < path.size(); ++s) {
      int dr = std::abs(path[s][0].get<int>() - path[s - 1][0].get<int>());
      int dc = std::abs(path[s][1].get<int>() - path[s - 1][1].get<int>());
      ASSERT_EQ(std::max(dr, dc), 1);
      walked += (dr && dc) ? std::sqrt(2.0) : 1.0;
    }
    EXPECT_NEAR(length, walked, 1e-9);
  }
  // The grid's planner is exact: every plan optimal, counted in the summary, nothing on stderr.
  for (const auto& p : plans) {
    EXPECT_EQ(p["status"], "optimal");
    EXPECT_EQ(p["message"], "");
  }
  EXPECT_EQ(out["plan_status"],
            (ird::json{{"optimal", 5}, {"locally_optimal", 0}, {"not_converged", 0}, {"infeasible", 0}}));
  EXPECT_EQ(r.err, "");
  // Without -o the same plans go to standard output.
  Result s = run("plan -w '" + kTrain5 + "' --weights truth.json");
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(ird::json::parse(s.out), out);
}

TEST_F(Cli, TablesDoNotDependOnThreads) {
  Result one = run("tables -w '" + kTrain5 + "' -m 300 --seed 3 --threads 1 -o t1.json");
  ASSERT_EQ(one.code, 0) << one.err;
  Result two = run("tables -w '" + kTrain5 + "' -m 300 --seed 3 --threads 2 -o t2.json");
  ASSERT_EQ(two.code, 0) << two.err;
  std::string a = read("t1.json"), b = read("t2.json");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  ird::json t = ird::json::parse(a);
  EXPECT_EQ(t["format"], "ird.proxy_tables");
  EXPECT_EQ(t["proxies"].size(), 300u);
  EXPECT_EQ(t["tables"].size(), 5u);
  // A different seed draws different proxies.
  ASSERT_EQ(run("tables -w '" + kTrain5 + "' -m 300 --seed 4 --threads 2 -o t3.json").code, 0);
  EXPECT_NE(read("t3.json"), a);
}

TEST_F(Cli, FullPipeline) {
  write("truth.json", weights(-0.1, -0.35, -0.5, -0.7, -0.95));
  const std::string w = "-w '" + kTrain5 + "'";
  Result design = run("design " + w + " --truth truth.json --candidates 300 --seed 2 -o proxies.json");
  ASSERT_EQ(design.code, 0) << design.err;
  ird::json proxies = ird::json::parse(read("proxies.json"));
  EXPECT_EQ(proxies["mode"], "independent");
  EXPECT_EQ(proxies["proxies"].size(), 5u);

  Result tables = run("tables " + w + " -m 500 -o tables.json");
  ASSERT_EQ(tables.code, 0) << tables.err;

  Result infer = run("infer " + w + " -d proxies.json -t tables.json --samples 200 --warmup 200 -o posterior.json");
  ASSERT_EQ(infer.code, 0) << infer.err;
  ird::json post = ird::json::parse(read("posterior.json"));
  EXPECT_EQ(post["format"], "ird.posterior");
  EXPECT_EQ(post["draws"].size(), 4u * 200u);  // default 4 chains
  for (const auto& d : post["draws"])
    for (const auto& x : d) {
      EXPECT_GE(x.get<double>(), -1.0);
      EXPECT_LE(x.get<double>(), -0.05);
    }

  Result eval =
      run("evaluate " + w + " --truth truth.json --posterior posterior.json --weights truth.json -n 5 -o regret.json");
  ASSERT_EQ(eval.code, 0) << eval.err;
  // A header and one row per policy: the truth as is, the posterior's mean and risk-averse plans.
  std::vector<std::string> lines;
  std::istringstream in(eval.out);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u) << eval.out;
  EXPECT_NE(lines[0].find("regret"), std::string::npos) << eval.out;
  EXPECT_EQ(lines[1].rfind("truth", 0), 0u) << eval.out;
  EXPECT_EQ(lines[2].rfind("posterior, mean", 0), 0u) << eval.out;
  EXPECT_EQ(lines[3].rfind("posterior, risk-averse", 0), 0u) << eval.out;
  ird::json regret = ird::json::parse(read("regret.json"));
  ASSERT_EQ(regret["regret"].size(), 3u);
  EXPECT_NEAR(regret["regret"][0]["mean"].get<double>(), 0.0, 1e-9);  // the truth has no regret
  for (const auto& row : regret["regret"]) {
    EXPECT_EQ(row["per_environment"].size(), 5u);
    EXPECT_GE(row["mean"].get<double>(), -1e-9);
  }

  // The same files feed the next steps strictly: a posterior is not a weights file.
  expect_input_error("evaluate " + w + " --truth posterior.json --weights truth.json -n 2", {"posterior.json: format"});
}

}  // namespace

// --- the arm domain through the same commands ------------------------------------------------

const std::string kArm3 = std::string(IRD_DATA_DIR) + "/examples/arm/train3.json";

TEST_F(Cli, ArmPlanExportsEverythingAViewerNeeds) {
  write("arm_weights.json",
        R"({"format": "ird.weights", "weights": {"head": -0.8, "torso": -0.3, "vase": -0.5, "table": -0.1}})");
  Result r = run("plan -w '" + kArm3 + "' --weights arm_weights.json");
  ASSERT_EQ(r.code, 0) << r.err;
  ird::json out = ird::json::parse(r.out);
  ASSERT_EQ(out["plans"].size(), 3u);
  for (const auto& p : out["plans"]) {
    EXPECT_TRUE(p["layout"].contains("table") && p["layout"].contains("person") && p["layout"].contains("vase"));
    EXPECT_EQ(p["trajectory"]["waypoints"].size(), 25u);
    EXPECT_EQ(p["trajectory"]["frames"][0].size(), 9u);  // base, 7 links, end effector
    EXPECT_EQ(p["trajectory"]["end_effector"].size(), 25u);
    double r_check = 0;  // reward = θ·φ
    const double w[] = {-0.8, -0.3, -0.5, -0.1};
    const char* names[] = {"head", "torso", "vase", "table"};
    for (int i = 0; i < 4; ++i) r_check += w[i] * p["features"][names[i]].get<double>();
    EXPECT_NEAR(p["reward"].get<double>(), r_check, 1e-9);
    // The fixed reward is the smoothness cost −c_s Σ|q_{t+1} − q_t|² (c_s = 1, the bundled
    // world's default), from the exported waypoints; the objective adds it to θ·φ.
    const auto& q = p["trajectory"]["waypoints"];
    double smooth = 0;
    for (std::size_t t = 0; t + 1 < q.size(); ++t)
      for (std::size_t j = 0; j < 7; ++j) {
        const double dq = q[t + 1][j].get<double>() - q[t][j].get<double>();
        smooth += dq * dq;
      }
    EXPECT_GT(smooth, 0.0);
    EXPECT_NEAR(p["fixed_reward"].get<double>(), -smooth, 1e-9);
    EXPECT_NEAR(p["objective"].get<double>(), r_check - smooth, 1e-9);
  }
}

TEST_F(Cli, ArmPlanReportsHowEachPlanWent) {
  // Starved of iterations, the optimiser stops early: each plan says so, the summary counts it,
  // and stderr names it.
  ird::json w = ird::json::parse(slurp(kArm3));
  w["domain"]["planner"] = {{"max_convexify_iterations", 1}, {"max_penalty_iterations", 1}};
  write("starved.json", w.dump());
  write("arm_weights.json",
        R"({"format": "ird.weights", "weights": {"head": -0.8, "torso": -0.3, "vase": -0.5, "table": -0.1}})");
  Result r = run("plan -w starved.json --weights arm_weights.json");
  ASSERT_EQ(r.code, 0) << r.err;
  ird::json out = ird::json::parse(r.out);
  std::map<std::string, int> tally;
  int poor = 0;
  for (const auto& p : out["plans"]) {
    const std::string status = p["status"];
    tally[status] += 1;
    EXPECT_TRUE(status == "locally_optimal" || status == "not_converged" || status == "infeasible") << status;
    if (status == "locally_optimal") continue;
    ++poor;
    EXPECT_NE(p["message"], "");
    const std::string line = p["environment"].get<std::string>() + ": " + status + ": ";
    EXPECT_NE(r.err.find(line), std::string::npos) << r.err;
  }
  EXPECT_GT(poor, 0) << "the starved planner converged everywhere; the test shows nothing";
  for (const char* s : {"optimal", "locally_optimal", "not_converged", "infeasible"})
    EXPECT_EQ(out["plan_status"][s], tally[s]) << s;
  EXPECT_NE(r.err.find("plan: " + std::to_string(poor) + " of 3 plans:"), std::string::npos) << r.err;
}

TEST_F(Cli, ArmBadInputIsNamed) {
  write("arm_weights.json",
        R"({"format": "ird.weights", "weights": {"head": -0.8, "torso": -0.3, "vase": 2.5, "table": -0.1}})");
  expect_input_error("plan -w '" + kArm3 + "' --weights arm_weights.json",
                     {"arm_weights.json", "weights", "outside the proxy space"});
  ird::json w = ird::json::parse(slurp(kArm3));
  w["environments"][0]["person"]["head"]["radius"] = -0.1;
  write("bad_arm.json", w.dump());
  expect_input_error("plan -w bad_arm.json --weights weights.json",
                     {"bad_arm.json", "environments[0].person.head.radius"});
  w = ird::json::parse(slurp(kArm3));
  w["domain"]["planner"] = {{"waypoints", 1}};
  write("bad_spec.json", w.dump());
  expect_input_error("plan -w bad_spec.json --weights weights.json", {"bad_spec.json", "domain.planner.waypoints"});
}

TEST_F(Cli, ArmScenesThatCannotBePlannedAreNamed) {
  // Each scene problem of issue 12's "Bad input", as a user meets it: exit 2 and a message
  // naming the file, the scene and the field.
  const ird::json base = ird::json::parse(slurp(kArm3));
  auto expect_scene_error = [&](const std::function<void(ird::json&)>& edit, const std::vector<std::string>& expected) {
    ird::json w = base;
    edit(w["environments"][1]);
    write("bad_scene.json", w.dump());
    std::vector<std::string> all = {"bad_scene.json", "environments[1]"};
    all.insert(all.end(), expected.begin(), expected.end());
    expect_input_error("plan -w bad_scene.json --weights weights.json", all);
  };
  // An object overlapping the robot's base.
  expect_scene_error([](ird::json& e) { e["vase"]["base"] = {0.1, 0.0, 0.0}; }, {"vase", "robot's base"});
  expect_scene_error(
      [](ird::json& e) {
        e["person"]["torso"]["base"] = {0.1, 0.1, 0.1};
      },
      {"person.torso", "robot's base"});
  // A goal inside an object, and one out of reach.
  expect_scene_error(
      [](ird::json& e) {
        e["goal"] = {{"end_effector", {e["vase"]["base"][0], e["vase"]["base"][1], 0.1}}};
      },
      {"goal.end_effector", "inverse kinematics"});
  expect_scene_error([](ird::json& e) { e["goal"] = {{"end_effector", {2.5, 0.0, 0.4}}}; }, {"goal.end_effector"});
  // Infeasible starts: outside a joint limit; the arm folded into itself; the hand in the base.
  expect_scene_error([](ird::json& e) { e["start"][1] = 0.3; }, {"start[1]", "outside its limits"});
  const ird::arm::JacoKinematics kin;
  const ird::arm::Scene scene = ird::arm::parse_scene(base["environments"][1], "train3.json", kin);
  ird::Rng rng(5);
  int found = 0;
  for (auto kind : {ird::arm::CollisionCheck::Kind::kSelf, ird::arm::CollisionCheck::Kind::kBase}) {
    for (int trial = 0; trial < 200000; ++trial) {
      ird::arm::Config q;
      for (int j = 0; j < ird::arm::kDof; ++j)
        q[j] = std::uniform_real_distribution<double>(kin.limits().lower[j], kin.limits().upper[j])(rng);
      int which = 0;
      if (ird::arm::all_checks_clearance(kin, scene, q, &which) > -0.01) continue;
      const auto& check = ird::arm::collision_checks()[which];
      if (check.kind != kind) continue;
      // Only this kind collides: every object check clear.
      ird::arm::KinematicsData d;
      ird::arm::PointJacobian jac;
      kin.forward(q, d);
      bool objects_clear = true;
      for (int k = 0; k < ird::arm::kNumObjectChecks; ++k)
        objects_clear = objects_clear &&
                        ird::arm::check_clearance(kin, d, scene, ird::arm::collision_checks()[k], nullptr, jac) > 0;
      if (!objects_clear) continue;
      ++found;
      expect_scene_error([&](ird::json& e) { e["start"] = std::vector<double>(q.data(), q.data() + ird::arm::kDof); },
                         {"start", ird::arm::check_label(check), "collide"});
      break;
    }
  }
  EXPECT_EQ(found, 2);  // a self collision and a base collision were both tried
}

TEST_F(Cli, SecondInferenceLoadsTheCachedTables) {
  ASSERT_EQ(run("design -w world.json --truth weights.json --candidates 200 -o p.json").code, 0);
  const std::string infer = "infer -w world.json -d p.json -m 300 --samples 50 --warmup 50 --cache-dir cache ";
  Result first = run(infer + "-o a.json");
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_NE(first.err.find("built and cached in cache"), std::string::npos) << first.err;
  Result second = run(infer + "-o b.json");
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_NE(second.err.find("loaded from the cache in cache"), std::string::npos) << second.err;
  EXPECT_EQ(ird::json::parse(read("a.json"))["draws"], ird::json::parse(read("b.json"))["draws"]);
  Result none = run(infer + "--no-cache -o c.json");
  ASSERT_EQ(none.code, 0) << none.err;
  EXPECT_EQ(none.err.find("cache"), std::string::npos) << none.err;
}
