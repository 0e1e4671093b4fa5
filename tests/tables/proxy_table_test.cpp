#include "ird/tables/proxy_table.hpp"

#include <filesystem>
#include <fstream>

#include "ird/tables/table_cache.hpp"
#include "ird/tables/table_chunks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <random>
#include <unordered_map>

#include <unistd.h>

#include "ird/inference/likelihood.hpp"
#include "ird/inference/posterior.hpp"
#include "ird/io/world_file.hpp"

namespace ird {
namespace {

World bundled() { return read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json"); }

// A trajectory that counts how many of its kind are alive, and the most ever alive at once.
class CountedTrajectory final : public Trajectory {
 public:
  explicit CountedTrajectory(std::string key) : key_(std::move(key)) {
    int now = ++live;
    for (int seen = peak; now > seen && !peak.compare_exchange_weak(seen, now);) {
    }
  }
  ~CountedTrajectory() override { --live; }
  const std::string& key() const override { return key_; }
  json to_json() const override { return {{"key", key_}}; }
  static inline std::atomic<int> live{0}, peak{0};

 private:
  std::string key_;
};

// A stand-in environment: the trajectory is the bucket of θ₀ among `buckets` equal parts of
// [lo, hi], visited in a scrambled order, so distinct trajectories first appear at scattered
// proxies; φ = (bucket, 1, 0, ...). Buckets below `infeasible` plan infeasibly, bucket
// `infeasible` (if any) does not converge.
class BucketEnvironment final : public Environment {
 public:
  BucketEnvironment(std::string name, int buckets, int k, double lo, double hi, bool concurrent, int infeasible = 0)
      : name_(std::move(name)),
        buckets_(buckets),
        k_(k),
        lo_(lo),
        hi_(hi),
        concurrent_(concurrent),
        infeasible_(infeasible) {}
  const std::string& name() const override { return name_; }
  Plan plan(const Vector& theta, PlannerWorkspace* = nullptr) const override {
    int b = std::min(buckets_ - 1, static_cast<int>((theta[0] - lo_) / (hi_ - lo_) * buckets_));
    b = (b * 7 + 3) % buckets_;
    auto t = std::make_shared<CountedTrajectory>("bucket-" + std::to_string(b));
    const PlanStatus status = b < infeasible_                       ? PlanStatus::kInfeasible
                              : b == infeasible_ && infeasible_ > 0 ? PlanStatus::kNotConverged
                                                                    : PlanStatus::kOptimal;
    return {t, features(*t), status, status == PlanStatus::kOptimal ? "" : "stand-in"};
  }
  Vector features(const Trajectory& t) const override {
    Vector phi = Vector::Zero(k_);
    phi[0] = std::stod(t.key().substr(7));
    phi[1] = 1;
    return phi;
  }
  double distance(const Trajectory& a, const Trajectory& b) const override { return a.key() == b.key() ? 0 : 1; }
  std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string&) const override {
    return std::make_shared<CountedTrajectory>(j.at("key").get<std::string>());
  }
  bool concurrent_planning() const override { return concurrent_; }
  json to_json() const override { return {{"name", name_}, {"buckets", buckets_}}; }

 private:
  std::string name_;
  int buckets_, k_;
  double lo_, hi_;
  bool concurrent_;
  int infeasible_;
};

// The tables of one sequential pass in proxy order: the reference build_tables must match.
std::vector<ProxyTable> sequential_tables(const EnvironmentSet& envs, const ProxySamples& proxies) {
  std::vector<ProxyTable> tables;
  for (const auto& env : envs) {
    ProxyTable t;
    t.environment = env->name();
    t.fingerprint = fingerprint(*env);
    std::unordered_map<std::string, int> index;
    std::vector<Vector> feats;
    for (int m = 0; m < proxies.size(); ++m) {
      Plan p = env->plan(proxies.weights.row(m).transpose());
      auto [it, inserted] = index.emplace(p.trajectory->key(), t.num_distinct());
      if (inserted) {
        t.trajectories.push_back(p.trajectory);
        t.status.push_back(p.status);
        t.fixed_reward.push_back(env->fixed_reward(*p.trajectory));
        t.counts.push_back(0);
        feats.push_back(p.features);
      }
      t.counts[it->second] += 1;
      t.plan_counts.add(t.status[it->second]);
      t.assignment.push_back(it->second);
    }
    t.features.resize(static_cast<Eigen::Index>(feats.size()), proxies.weights.cols());
    for (std::size_t i = 0; i < feats.size(); ++i) t.features.row(static_cast<Eigen::Index>(i)) = feats[i].transpose();
    tables.push_back(std::move(t));
  }
  return tables;
}

EnvironmentSet bucket_world(bool concurrent, const Box& box) {
  EnvironmentSet envs;
  envs.push_back(std::make_unique<BucketEnvironment>("coarse", 3, box.dim(), box.lower[0], box.upper[0], concurrent));
  envs.push_back(std::make_unique<BucketEnvironment>("fine", 200, box.dim(), box.lower[0], box.upper[0], concurrent));
  return envs;
}

TEST(ProxyTables, CommonRandomNumbersAreReproducible) {
  World w = bundled();
  ProxySamples a = sample_proxies(w.domain->proxy_space(), 100, 3), b = sample_proxies(w.domain->proxy_space(), 100, 3);
  EXPECT_TRUE(a.weights == b.weights);
  EXPECT_FALSE(a.weights == sample_proxies(w.domain->proxy_space(), 100, 4).weights);
  for (int m = 0; m < a.size(); ++m) EXPECT_TRUE(w.domain->proxy_space().contains(a.weights.row(m).transpose()));
}

TEST(ProxyTables, DeduplicationKeepsEveryProxysTrajectory) {
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 2000, 8);
  auto tables = build_tables(w.environments, proxies, {2, false});
  ASSERT_EQ(tables.size(), w.environments.size());
  for (std::size_t e = 0; e < tables.size(); ++e) {
    const ProxyTable& t = tables[e];
    int total = 0;
    for (int c : t.counts) total += c;
    EXPECT_EQ(total, proxies.size());
    EXPECT_LT(t.num_distinct(), proxies.size() / 10);  // a few dozen paths from 2000 proxies
    for (int m = 0; m < proxies.size(); m += 37) {
      Plan p = w.environments[e]->plan(proxies.weights.row(m).transpose());
      EXPECT_EQ(p.trajectory->key(), t.trajectories[t.assignment[m]]->key());
      EXPECT_TRUE(p.features == t.features.row(t.assignment[m]).transpose());
    }
  }
}

TEST(ProxyTables, IdenticalForAnyThreadCount) {
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 3000, 2);
  auto one = build_tables(w.environments, proxies, {1, false});
  auto two = build_tables(w.environments, proxies, {2, false});
  EXPECT_EQ(tables_json(proxies, one), tables_json(proxies, two));
}

TEST(ProxyTables, MatchSequentialDeduplicationForAnyThreadCount) {
  // 1000 proxies: chunks of 256 end mid-table, and trajectories recur across chunks.
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 1000, 12);
  const json expected = tables_json(proxies, sequential_tables(w.environments, proxies));
  for (int threads : {1, 2, 3, 7})
    EXPECT_EQ(tables_json(proxies, build_tables(w.environments, proxies, {threads, false})), expected) << threads;
  // The stand-in environments, whose 200 buckets first appear in a scrambled order.
  EnvironmentSet envs = bucket_world(true, w.domain->proxy_space());
  const json buckets = tables_json(proxies, sequential_tables(envs, proxies));
  EXPECT_EQ(tables_json(proxies, build_tables(envs, proxies, {3, false})), buckets);
  EXPECT_EQ(build_tables(envs, proxies, {3, false})[1].num_distinct(), 200);
}

TEST(ProxyTables, OnlyDistinctTrajectoriesAreKeptWhilePlanning) {
  // 2 environments × 5000 proxies, 3 + 200 distinct trajectories: holding every plan until
  // deduplication would keep 10000 trajectories alive at once.
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 5000, 5);
  EnvironmentSet envs = bucket_world(true, w.domain->proxy_space());
  const int before = CountedTrajectory::live;
  // One thread appends each chunk as soon as it is planned: alive at most are the tables'
  // 203, one chunk's distinct trajectories (≤ 200) and the plan in hand.
  CountedTrajectory::peak = before;
  auto tables = build_tables(envs, proxies, {1, false});
  EXPECT_EQ(CountedTrajectory::live - before, 203);  // what the tables hold
  EXPECT_LE(CountedTrajectory::peak - before, 203 + 200 + 1);
  // Two threads: even if one stalls on a chunk while the other plans all the rest, only the
  // waiting chunks' distinct trajectories pile up (20 × 3 + 20 × 200), never all 10000 plans.
  CountedTrajectory::peak = CountedTrajectory::live.load();
  const int before2 = CountedTrajectory::live;
  auto again = build_tables(envs, proxies, {2, false});
  EXPECT_LE(CountedTrajectory::peak - before2, 203 + 20 * 3 + 20 * 200 + 2);
  EXPECT_EQ(tables_json(proxies, again), tables_json(proxies, tables));
}

TEST(ProxyTables, PlannersWithoutConcurrencyPlanOnTheCallingThread) {
  // Environments that cannot plan on several threads are planned on one (no threads, no
  // processes), with the tables of a sequential pass whatever thread count is asked.
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 700, 9);
  EnvironmentSet envs = bucket_world(false, w.domain->proxy_space());
  const json expected = tables_json(proxies, sequential_tables(envs, proxies));
  for (int threads : {1, 3})
    EXPECT_EQ(tables_json(proxies, build_tables(envs, proxies, {threads, false})), expected) << threads;
}

TEST(ProxyTables, PlanStatusesAreKeptCountedAndRoundTripped) {
  World w = bundled();
  const Box& box = w.domain->proxy_space();
  ProxySamples proxies = sample_proxies(box, 900, 4);
  EnvironmentSet envs;
  envs.push_back(std::make_unique<BucketEnvironment>("mixed", 10, box.dim(), box.lower[0], box.upper[0], true, 3));
  auto tables = build_tables(envs, proxies, {3, false});
  EXPECT_EQ(tables_json(proxies, tables), tables_json(proxies, build_tables(envs, proxies, {1, false})));
  // Each proxy's status, tallied by planning it directly, is what the table counts.
  PlanCounts direct;
  for (int m = 0; m < proxies.size(); ++m) {
    Plan p = envs[0]->plan(proxies.weights.row(m).transpose());
    direct.add(p.status);
    EXPECT_EQ(tables[0].status[tables[0].assignment[m]], p.status);
  }
  EXPECT_EQ(tables[0].plan_counts, direct);
  EXPECT_GT(direct.infeasible, 0);
  EXPECT_GT(direct.not_converged, 0);
  EXPECT_GT(direct.optimal, 0);
  EXPECT_NE(tables_status_note(tables).find("mixed: "), std::string::npos) << tables_status_note(tables);
  EXPECT_NE(tables_status_note(tables).find("infeasible"), std::string::npos);
  // The file keeps the statuses; a summary that disagrees with them is refused.
  json j = tables_json(proxies, tables);
  EXPECT_EQ(j["tables"][0]["plan_status"]["infeasible"], direct.infeasible);
  auto [p2, t2] = parse_tables(j, "tables.json", *w.domain, envs);
  EXPECT_EQ(t2[0].status, tables[0].status);
  EXPECT_EQ(t2[0].plan_counts, direct);
  json bad = j;
  bad["tables"][0]["plan_status"]["infeasible"] = direct.infeasible + 1;
  try {
    parse_tables(bad, "tables.json", *w.domain, envs);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tables.json: tables[0].plan_status"), std::string::npos) << e.what();
  }
  bad = j;
  bad["tables"][0]["trajectories"][0]["status"] = "fine";
  EXPECT_THROW(parse_tables(bad, "tables.json", *w.domain, envs), InputError);
  // A table of feasible plans only says nothing.
  EXPECT_EQ(tables_status_note(build_tables(bucket_world(true, box), proxies, {1, false})), "");
}

// log P over the feasible proxies only, straight from the formula (long double, no merging).
long double loglik_over_feasible(const ProxyTable& t, const Vector& observed, double beta, const Vector& theta) {
  long double z = 0;
  int feasible = 0;
  for (int m = 0; m < t.num_proxies(); ++m) {
    if (t.status[t.assignment[m]] == PlanStatus::kInfeasible) continue;
    z += std::exp(static_cast<long double>(beta * theta.dot(t.features.row(t.assignment[m]).transpose())));
    ++feasible;
  }
  return beta * theta.dot(observed) - std::log(z / feasible);
}

TEST(ProxyTables, InferenceLeavesInfeasibleRowsOutOfTheNormaliser) {
  World w = bundled();
  const Box& box = w.domain->proxy_space();
  ProxySamples proxies = sample_proxies(box, 600, 6);
  EnvironmentSet envs;
  envs.push_back(std::make_unique<BucketEnvironment>("mixed", 10, box.dim(), box.lower[0], box.upper[0], true, 4));
  auto tables = build_tables(envs, proxies, {1, false});
  ASSERT_GT(tables[0].plan_counts.infeasible, 0);
  // An observed feasible proxy: θ₀ at the top of the box lands in bucket (9·7 + 3) % 10 = 6.
  Vector proxy = box.upper;
  Plan observed = envs[0]->plan(proxy);
  ASSERT_TRUE(observed.feasible());
  auto obs = observe_proxies(*w.domain, envs, {proxy}, DesignMode::kIndependent);
  LogLikelihood lik(tables, obs, 3.0);
  EXPECT_EQ(lik.excluded(0), tables[0].plan_counts.infeasible);
  auto ws = lik.workspace();
  Rng rng(3);
  for (int i = 0; i < 10; ++i) {
    Vector theta = box.sample(rng);
    EXPECT_NEAR(lik(theta, ws), static_cast<double>(loglik_over_feasible(tables[0], observed.features, 3.0, theta)),
                1e-9);
  }
  // An infeasible designed proxy is no observation: θ₀ at the bottom lands in bucket 3.
  try {
    observe_proxies(*w.domain, envs, {Vector(box.lower)}, DesignMode::kIndependent);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("environment \"mixed\": its plan is infeasible"), std::string::npos)
        << e.what();
  }
  // A table whose every plan is infeasible leaves the normaliser without a sample.
  EnvironmentSet broken;
  broken.push_back(std::make_unique<BucketEnvironment>("broken", 10, box.dim(), box.lower[0], box.upper[0], true, 10));
  auto none = build_tables(broken, proxies, {1, false});
  EXPECT_EQ(none[0].plan_counts.infeasible, proxies.size());
  EXPECT_THROW((LogLikelihood(none, {{0, observed.features}}, 3.0)), InputError);
}

TEST(ProxyTables, RoundTripAndFingerprintCheck) {
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 300, 2);
  auto tables = build_tables(w.environments, proxies, {0, false});
  json j = tables_json(proxies, tables);
  auto [p2, t2] = parse_tables(j, "tables.json", *w.domain, w.environments);
  EXPECT_EQ(tables_json(p2, t2), j);
  // Tables of another world are refused, naming the field.
  EnvironmentSet reversed;
  for (auto it = w.environments.rbegin(); it != w.environments.rend(); ++it)
    reversed.push_back(w.domain->parse_environment((*it)->to_json(), "copy"));
  try {
    parse_tables(j, "tables.json", *w.domain, reversed);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tables.json: tables[0].fingerprint"), std::string::npos) << e.what();
  }
  json bad = j;
  bad["tables"][0]["assignment"][0] = 999999;
  EXPECT_THROW(parse_tables(bad, "tables.json", *w.domain, w.environments), InputError);
  bad = j;
  bad["proxies"][0][0] = 0.5;  // outside the proxy box
  EXPECT_THROW(parse_tables(bad, "tables.json", *w.domain, w.environments), InputError);
}

}  // namespace
}  // namespace ird

namespace ird {
namespace {

TEST(TableCache, SecondRequestPlansNothingAndKeysSeparateInputs) {
  World w = read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json");
  auto dir = (std::filesystem::temp_directory_path() / "ird-cache-test").string();
  std::filesystem::remove_all(dir);
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 400, 5);
  bool hit = true;
  auto built = cached_tables(*w.domain, w.environments, proxies, {1, false}, dir, &hit);
  EXPECT_FALSE(hit);
  auto again = cached_tables(*w.domain, w.environments, proxies, {1, false}, dir, &hit);
  EXPECT_TRUE(hit);
  EXPECT_EQ(tables_json(proxies, again), tables_json(proxies, built));
  // Other proxies or other environments: another key, planned afresh.
  ProxySamples other = sample_proxies(w.domain->proxy_space(), 400, 6);
  EXPECT_NE(table_cache_key(*w.domain, w.environments, other), table_cache_key(*w.domain, w.environments, proxies));
  EnvironmentSet first;
  first.push_back(w.domain->parse_environment(w.environments[0]->to_json(), "copy"));
  EXPECT_NE(table_cache_key(*w.domain, first, proxies), table_cache_key(*w.domain, w.environments, proxies));
  cached_tables(*w.domain, w.environments, other, {1, false}, dir, &hit);
  EXPECT_FALSE(hit);
  // A damaged cache file is rebuilt, not trusted.
  std::string file = dir + "/tables-" + table_cache_key(*w.domain, w.environments, proxies) + ".npz";
  ASSERT_TRUE(std::filesystem::exists(file));
  std::ofstream(file) << "PK\x03\x04 truncated";
  auto rebuilt = cached_tables(*w.domain, w.environments, proxies, {1, false}, dir, &hit);
  EXPECT_FALSE(hit);
  EXPECT_EQ(tables_json(proxies, rebuilt), tables_json(proxies, built));
  std::filesystem::remove_all(dir);
}

// Two ranks of one run, played in turn in this process: rank 1 plans its chunks and "sends"
// them (kept in `sent`); rank 0 then plans its own and receives rank 1's.
class TwoRanksInTurn final : public Ranks {
 public:
  TwoRanksInTurn(int rank, std::string* sent) : rank_(rank), sent_(sent) {}
  int rank() const override { return rank_; }
  int size() const override { return 2; }
  std::vector<std::string> gather(std::string mine) const override {
    if (rank_ == 1) {
      *sent_ = std::move(mine);
      return {};
    }
    return {std::move(mine), *sent_};
  }

 private:
  int rank_;
  std::string* sent_;
};

// A stand-in local planner: S routes with seeded random features and fixed rewards; plan(θ)
// returns the best route of θ's basin only (the routes s ≡ b mod B, b from θ₀'s bucket), and
// plan_from the start route itself (every route is a local optimum), or with `worse_from` the
// route that is worst under θ (a start that leads nowhere good: share_plans must keep the own).
class BasinEnvironment final : public Environment {
 public:
  BasinEnvironment(int routes, int basins, int k, const Box& box, std::uint64_t seed)
      : basins_(basins), box_(box), features_(routes, k), fixed_(routes) {
    Rng rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int s = 0; s < routes; ++s) {
      for (int j = 0; j < k; ++j) features_(s, j) = u(rng);
      fixed_[s] = 0.5 * u(rng);
    }
  }
  const std::string& name() const override { return name_; }
  double objective(const Vector& theta, int s) const { return features_.row(s).dot(theta) + fixed_[s]; }
  int own_route(const Vector& theta) const {
    const double x = (theta[0] - box_.lower[0]) / (box_.upper[0] - box_.lower[0]);
    const int b = std::min(basins_ - 1, static_cast<int>(x * basins_));
    int best = b;
    for (int s = b; s < features_.rows(); s += basins_)
      if (objective(theta, s) > objective(theta, best)) best = s;
    return best;
  }
  Plan route_plan(int s) const {
    auto t = std::make_shared<CountedTrajectory>("route-" + std::to_string(s));
    return {t, features_.row(s).transpose(), PlanStatus::kLocallyOptimal, {}};
  }
  Plan plan(const Vector& theta, PlannerWorkspace* = nullptr) const override { return route_plan(own_route(theta)); }
  Plan plan_from(const Vector& theta, const Trajectory& start, PlannerWorkspace* = nullptr) const override {
    ++warm_calls;
    if (!worse_from) return route_plan(route(start));
    int worst = 0;
    for (int s = 1; s < features_.rows(); ++s)
      if (objective(theta, s) < objective(theta, worst)) worst = s;
    return route_plan(worst);
  }
  static int route(const Trajectory& t) { return std::stoi(t.key().substr(6)); }
  Vector features(const Trajectory& t) const override { return features_.row(route(t)).transpose(); }
  double fixed_reward(const Trajectory& t) const override { return fixed_[route(t)]; }
  double distance(const Trajectory& a, const Trajectory& b) const override { return a.key() == b.key() ? 0 : 1; }
  std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string&) const override {
    return std::make_shared<CountedTrajectory>(j.at("key").get<std::string>());
  }
  json to_json() const override { return {{"name", name_}, {"routes", features_.rows()}}; }
  mutable std::atomic<int> warm_calls{0};
  bool worse_from = false;

 private:
  std::string name_ = "basins";
  int basins_;
  Box box_;
  FeatureMatrix features_;
  std::vector<double> fixed_;
};

TEST(SharedPlans, EachProxyEndsWithTheBestTrajectoryOfItsTableByItsOwnObjective) {
  const Box box{Vector::Constant(4, -1), Vector::Constant(4, 1)};
  EnvironmentSet envs;
  envs.push_back(std::make_unique<BasinEnvironment>(60, 6, 4, box, 11));
  const auto& env = dynamic_cast<const BasinEnvironment&>(*envs[0]);
  const ProxySamples proxies = sample_proxies(box, 500, 12);
  const std::vector<ProxyTable> own = plan_tables(envs, proxies, {2, false});
  EXPECT_EQ(env.warm_calls, 0);
  // The exact answer, computed independently: the best route among those the proxies' own
  // plans found, by each proxy's objective, when it beats the proxy's own by more than 10⁻³.
  std::vector<int> expected(proxies.size());
  int improved = 0;
  for (int p = 0; p < proxies.size(); ++p) {
    const Vector theta = proxies.weights.row(p).transpose();
    const int mine = BasinEnvironment::route(*own[0].trajectories[own[0].assignment[p]]);
    int best = mine;
    for (const auto& t : own[0].trajectories)
      if (const int s = BasinEnvironment::route(*t); env.objective(theta, s) > env.objective(theta, best)) best = s;
    expected[p] = env.objective(theta, best) > env.objective(theta, mine) + 1e-3 ? best : mine;
    improved += expected[p] != mine;
  }
  ASSERT_GT(improved, 50);  // the stand-in must give sharing something to do
  for (int threads : {1, 2}) {
    env.warm_calls = 0;
    const std::vector<ProxyTable> shared = build_tables(envs, proxies, {threads, false});
    EXPECT_EQ(env.warm_calls, improved) << "one re-plan per improved proxy; a second round finds nothing";
    EXPECT_EQ(shared[0].shared, improved);
    for (int p = 0; p < proxies.size(); ++p)
      ASSERT_EQ(BasinEnvironment::route(*shared[0].trajectories[shared[0].assignment[p]]), expected[p]) << p;
    // The rebuilt table is a table: counts, statuses and features agree with its assignment.
    std::vector<int> recount(shared[0].num_distinct(), 0);
    for (int a : shared[0].assignment) ++recount[a];
    EXPECT_EQ(recount, shared[0].counts);
    EXPECT_EQ(shared[0].plan_counts.locally_optimal, proxies.size());
    for (int i = 0; i < shared[0].num_distinct(); ++i)
      EXPECT_EQ(Vector(shared[0].features.row(i).transpose()), env.features(*shared[0].trajectories[i]));
  }
  // A chunked build shares once the chunks are joined: the same tables for any chunk size.
  const json whole = tables_json(proxies, build_tables(envs, proxies, {2, false}));
  for (int chunk : {500, 64, 7})
    EXPECT_EQ(tables_json(proxies, build_tables_in_chunks(envs, *bundled().domain, proxies, {2, false},
                                                          single_process(), {"", chunk})),
              whole)
        << "chunks of " << chunk;
}

TEST(SharedPlans, ANewPlanWorseThanTheOwnIsNotKept) {
  // plan_from may end worse than the proxy's own plan (a local planner from another basin's
  // trajectory): the tables stay as planned, and a proxy that some trajectory of its table
  // beats tries the best one once (a tried pair is not tried again; counted independently).
  const Box box{Vector::Constant(4, -1), Vector::Constant(4, 1)};
  EnvironmentSet envs;
  auto basins = std::make_unique<BasinEnvironment>(60, 6, 4, box, 11);
  basins->worse_from = true;
  const BasinEnvironment& env = *basins;
  envs.push_back(std::move(basins));
  const ProxySamples proxies = sample_proxies(box, 500, 12);
  const std::vector<ProxyTable> own = plan_tables(envs, proxies, {2, false});
  int tries = 0;
  for (int p = 0; p < proxies.size(); ++p) {
    const Vector theta = proxies.weights.row(p).transpose();
    const int mine = BasinEnvironment::route(*own[0].trajectories[own[0].assignment[p]]);
    int better = 0;
    for (const auto& t : own[0].trajectories)
      better += env.objective(theta, BasinEnvironment::route(*t)) > env.objective(theta, mine) + 1e-3;
    tries += better > 0;
  }
  ASSERT_GT(tries, 50);
  for (int threads : {1, 2}) {
    env.warm_calls = 0;
    const std::vector<ProxyTable> shared = build_tables(envs, proxies, {threads, false});
    EXPECT_EQ(env.warm_calls, tries);
    EXPECT_EQ(shared[0].shared, tries);
    EXPECT_EQ(tables_json(proxies, shared), tables_json(proxies, own));
  }
}

TEST(SharedPlans, GlobalOptimaAreLeftAsPlanned) {
  World w = bundled();
  const ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 2000, 13);
  EXPECT_EQ(tables_json(proxies, build_tables(w.environments, proxies, {2, false})),
            tables_json(proxies, plan_tables(w.environments, proxies, {2, false})));
  std::vector<ProxyTable> tables = plan_tables(w.environments, proxies, {2, false});
  EXPECT_EQ(share_plans(w.environments, proxies, tables, {2, false}), 0);
}

TEST(TableChunks, JoinedChunksAreTheTablesOfOnePassForAnyChunkSizeAndRanks) {
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 1000, 21);
  const json expected = tables_json(proxies, sequential_tables(w.environments, proxies));
  int compared = 0;
  for (int chunk : {1000, 256, 333, 7}) {
    auto one = build_tables_in_chunks(w.environments, *w.domain, proxies, {2, false}, single_process(), {"", chunk});
    EXPECT_EQ(tables_json(proxies, one), expected) << "chunks of " << chunk;
    std::string sent;
    auto rank1 =
        build_tables_in_chunks(w.environments, *w.domain, proxies, {1, false}, TwoRanksInTurn(1, &sent), {"", chunk});
    EXPECT_TRUE(rank1.empty());              // only rank 0 holds the tables
    EXPECT_EQ(sent.empty(), chunk == 1000);  // one chunk: rank 1 has none to send
    auto rank0 =
        build_tables_in_chunks(w.environments, *w.domain, proxies, {1, false}, TwoRanksInTurn(0, &sent), {"", chunk});
    EXPECT_EQ(tables_json(proxies, rank0), expected) << "two ranks, chunks of " << chunk;
    compared += 2;
  }
  EXPECT_EQ(compared, 8);
  // The stand-in environments: 200 buckets first seen in a scrambled order, across chunks.
  EnvironmentSet envs = bucket_world(true, w.domain->proxy_space());
  EXPECT_EQ(tables_json(proxies, join_tables({build_tables(envs, proxy_range(proxies, 0, 400), {1, false}),
                                              build_tables(envs, proxy_range(proxies, 400, 600), {1, false})})),
            tables_json(proxies, sequential_tables(envs, proxies)));
}

TEST(TableChunks, FinishedChunksAreReusedAndDamagedOnesPlannedAgain) {
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 900, 5);
  const auto folder = std::filesystem::temp_directory_path() / ("ird-chunks-" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  const json expected = tables_json(proxies, build_tables(w.environments, proxies, {2, false}));
  auto first =
      build_tables_in_chunks(w.environments, *w.domain, proxies, {2, false}, single_process(), {folder.string(), 300});
  EXPECT_EQ(tables_json(proxies, first), expected);
  for (const char* name : {"chunk-0-300.npz", "chunk-300-300.npz", "chunk-600-300.npz"})
    EXPECT_TRUE(std::filesystem::is_regular_file(folder / name)) << name;
  // A damaged chunk is planned again (the others are read), and the tables are the same.
  std::ofstream(folder / "chunk-300-300.npz") << "PK\x03\x04 cut short";
  testing::internal::CaptureStderr();
  auto second =
      build_tables_in_chunks(w.environments, *w.domain, proxies, {2, false}, single_process(), {folder.string(), 300});
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(tables_json(proxies, second), expected);
  EXPECT_NE(err.find("chunk-300-300.npz is not a chunk of these tables"), std::string::npos) << err;
  EXPECT_NE(err.find("2 finished chunks reused"), std::string::npos) << err;
  // Chunks of other proxies (another seed) are not taken for these.
  ProxySamples other = sample_proxies(w.domain->proxy_space(), 900, 6);
  testing::internal::CaptureStderr();
  auto third =
      build_tables_in_chunks(w.environments, *w.domain, other, {2, false}, single_process(), {folder.string(), 300});
  const std::string err3 = testing::internal::GetCapturedStderr();
  EXPECT_EQ(tables_json(other, third), tables_json(other, build_tables(w.environments, other, {2, false})));
  EXPECT_NE(err3.find("holds other proxies"), std::string::npos) << err3;
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace ird
