#include "ird/grid/grid_domain.hpp"
#include "ird/tables/proxy_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <set>
#include <stdexcept>

#include <unistd.h>

#include "support/worlds.hpp"

namespace ird::grid {
namespace {

const GridEnvironment& as_grid(const World& w, int i = 0) {
  return dynamic_cast<const GridEnvironment&>(*w.environments[i]);
}

// Features of every simple path from start to goal, by exhaustive search (distinct rows).
std::vector<Vector> all_simple_path_features(const GridEnvironment& env) {
  std::vector<char> visited(env.rows() * env.cols(), 0);
  std::set<std::vector<double>> found;
  Vector phi = Vector::Zero(5);
  std::function<void(Cell)> dfs = [&](Cell c) {
    if (c == env.goal()) {
      found.insert(std::vector<double>(phi.data(), phi.data() + phi.size()));
      return;
    }
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        Cell n{c.row + dr, c.col + dc};
        if ((dr == 0 && dc == 0) || !env.can_move(c, n) || visited[env.index(n)]) continue;
        double len = (dr != 0 && dc != 0) ? std::sqrt(2.0) : 1.0;
        visited[env.index(n)] = 1;
        phi[env.terrain(n)] += len;
        dfs(n);
        phi[env.terrain(n)] -= len;
        visited[env.index(n)] = 0;
      }
  };
  visited[env.index(env.start())] = 1;
  dfs(env.start());
  std::vector<Vector> out;
  for (const auto& f : found) out.push_back(Eigen::Map<const Vector>(f.data(), 5));
  return out;
}

double brute_force_best(const std::vector<Vector>& paths, const Vector& theta) {
  double best = -INFINITY;
  for (const auto& f : paths) best = std::max(best, theta.dot(f));
  return best;
}

TEST(GridPlanner, MatchesBruteForceOnTinyGrids) {
  // Random 3x3 and 3x4 grids with occasional walls; random weights in the proxy box.
  GridDomain domain;
  GridSpec spec;
  Rng rng(42);
  std::uniform_int_distribution<int> letter(0, 5);
  int compared = 0;
  for (int g = 0; g < 40; ++g) {
    int rows = 3, cols = 3 + g % 2;
    json env_rows = json::array();
    for (int r = 0; r < rows; ++r) {
      std::string line;
      for (int c = 0; c < cols; ++c) {
        int l = letter(rng);
        line += (l == 5 && !(r == 0 && c == 0) && !(r == rows - 1 && c == cols - 1)) ? '#' : spec.letters[l % 5];
      }
      env_rows.push_back(line);
    }
    json e = {{"name", "tiny"}, {"rows", env_rows}, {"start", {0, 0}}, {"goal", {rows - 1, cols - 1}}};
    std::unique_ptr<Environment> env;
    try {
      env = domain.parse_environment(e, "tiny");
    } catch (const InputError&) {
      continue;  // walls made the goal unreachable; tested separately
    }
    auto paths = all_simple_path_features(dynamic_cast<const GridEnvironment&>(*env));
    for (int t = 0; t < 25; ++t) {
      Vector theta = domain.proxy_space().sample(rng);
      Plan plan = env->plan(theta);
      EXPECT_NEAR(reward(theta, plan.features), brute_force_best(paths, theta), 1e-9);
      ++compared;
    }
  }
  EXPECT_GT(compared, 500);
}

// The textbook planner the bucket queue replaced: one binary min-heap on (cost, cell index),
// bounds, wall and corner checks per step, the same tie rule and walk back. Kept here as the
// reference the fast planner must match bit for bit.
std::vector<Cell> reference_shortest_path(const GridEnvironment& env, const Vector& theta) {
  constexpr int dr[8] = {-1, -1, 0, 1, 1, 1, 0, -1}, dc[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  const int n = env.rows() * env.cols(), cols = env.cols();
  auto tol = [](double c) { return 1e-12 * std::max(1.0, std::abs(c)); };
  auto step = [&](Cell a, Cell b) {
    return -theta[env.terrain(b)] * ((a.row != b.row && a.col != b.col) ? std::sqrt(2.0) : 1.0);
  };
  std::vector<double> cost(n, INFINITY);
  std::vector<char> settled(n, 0);
  std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>> heap;
  const int source = env.index(env.start()), target = env.index(env.goal());
  cost[source] = 0;
  heap.push({0.0, source});
  while (!heap.empty()) {
    auto [d, u] = heap.top();
    heap.pop();
    if (settled[u]) continue;
    settled[u] = 1;
    if (u == target) break;
    for (int k = 0; k < 8; ++k) {
      Cell cu{u / cols, u % cols}, cv{cu.row + dr[k], cu.col + dc[k]};
      if (!env.can_move(cu, cv) || settled[env.index(cv)]) continue;
      const int v = env.index(cv);
      const double nd = d + step(cu, cv);
      if (cost[v] == INFINITY || nd < cost[v] - tol(cost[v])) cost[v] = nd, heap.push({nd, v});
    }
  }
  std::vector<Cell> path;
  if (!settled[target]) return path;
  for (int v = target; path.push_back({v / cols, v % cols}), v != source;) {
    int pred = -1;
    for (int k = 0; k < 8 && pred < 0; ++k) {
      Cell cv{v / cols, v % cols}, cu{cv.row + dr[k], cv.col + dc[k]};
      if (!env.can_move(cv, cu)) continue;
      const int u = env.index(cu);
      if (settled[u] && cost[u] < cost[v] && std::abs(cost[u] + step(cu, cv) - cost[v]) <= tol(cost[v])) pred = u;
    }
    if (pred < 0) throw std::logic_error("reference planner: no predecessor");
    v = pred;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

TEST(GridPlanner, BucketQueueMatchesTheReferenceHeapBitForBit) {
  // Random grids of several sizes, with and without walls, under weight boxes from the default
  // to the narrowest the spec allows (steps 20 000 times apart in cost): the same paths, and so
  // the same features to the last bit, as the textbook heap planner.
  Rng rng(7);
  int compared = 0, unreachable = 0;
  for (double weight_max : {-0.05, -0.5, -5e-5}) {
    for (double walls : {0.0, 0.25}) {
      for (int size : {5, 12, 30}) {
        GridSpec spec;
        spec.weight_max = weight_max;
        spec.wall_fraction = walls;
        spec.rows = spec.cols = size;
        GridDomain domain(spec);
        for (int e = 0; e < 4; ++e) {
          auto env = domain.random_environment(rng, "random");
          const auto& grid = dynamic_cast<const GridEnvironment&>(*env);
          GridWorkspace ws;
          for (int t = 0; t < 25; ++t) {
            Vector theta = domain.proxy_space().sample(rng);
            if (t % 5 == 0) theta.setConstant(theta[0]);  // all ties: the tie rule decides
            const std::vector<Cell> expected = reference_shortest_path(grid, theta);
            ASSERT_EQ(shortest_path(grid, theta, ws), expected) << "size " << size << ", walls " << walls;
            Plan plan = grid.plan(theta, &ws);
            ASSERT_EQ(plan.features, grid.path_features(expected));
            ++compared;
            unreachable += expected.empty();
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, 3 * 2 * 3 * 4 * 25);
  EXPECT_EQ(unreachable, 0);  // random environments always reach their goal
}

// How a Dijkstra search decided its path: the cells on it where more than one neighbour reaches
// the cell at its cost (equal-cost paths that the tie rule chose between). Reads the costs the
// plain search leaves in `ws`.
int tie_cells(const GridEnvironment& env, const GridWorkspace& ws, const std::vector<Cell>& path) {
  int ties = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int v = env.index(path[i]);
    int reaching = 0;
    for (const auto* m = env.moves(v); m != env.moves(v) + 8; ++m) {
      if (m->to == env.cells() || !(ws.cost[m->to] < ws.cost[v])) continue;
      const double via = ws.cost[m->to] + ws.step_cost[2 * env.terrain(path[i]) + m->diagonal];
      reaching += std::abs(via - ws.cost[v]) <= 1e-12 * std::max(1.0, ws.cost[v]);
    }
    ties += reaching > 1;
  }
  return ties;
}

TEST(GridPlanner, AStarGivesDijkstrasPathOnRandomProblems) {
  // shortest_path (A* with the tabled lower bounds) against dijkstra_path (the plain search)
  // and the textbook heap: the same path, so the same features to the last bit, on random
  // environments and proxies, 5×5 to 40×40, with and without walls, under weight boxes from
  // the default to the narrowest the spec allows, a third of them with tied weights (all
  // equal, or two equal), and with 8 terrains (too many for the subset bounds: the walking
  // distance alone). Counted: problems whose path the tie rule chose among equal-cost ones.
  Rng rng(14);
  int compared = 0, tie_decided = 0, subsets[2] = {0, 0};
  long searches = 0, fallbacks = 0;
  for (int terrains : {5, 8}) {
    for (double weight_max : {-0.05, -0.5, -5e-5}) {
      for (double walls : {0.0, 0.2}) {
        for (int size : {5, 12, 40}) {
          GridSpec spec;
          if (terrains == 8) {
            spec.terrains = {"a", "b", "c", "d", "e", "f", "g", "h"};
            spec.letters = "abcdefgh";
            spec.min_present = 7, spec.max_present = 8, spec.patches = 12;
          }
          spec.weight_max = weight_max;
          spec.wall_fraction = walls;
          spec.rows = spec.cols = size;
          if (size == 5) spec.patches = std::min(spec.patches, 25);
          GridDomain domain(spec);
          for (int e = 0; e < 4; ++e) {
            auto env = domain.random_environment(rng, "random");
            const auto& grid = dynamic_cast<const GridEnvironment&>(*env);
            subsets[terrains == 8] += grid.heuristic_subsets();
            GridWorkspace fast, plain;
            for (int t = 0; t < 30; ++t) {
              Vector theta = domain.proxy_space().sample(rng);
              if (t % 6 == 0) theta.setConstant(theta[0]);  // all ties: the tie rule decides
              if (t % 6 == 3) theta[1] = theta[0];          // two terrains alike
              const std::vector<Cell> expected = dijkstra_path(grid, theta, plain);
              tie_decided += tie_cells(grid, plain, expected) > 0;
              ASSERT_EQ(shortest_path(grid, theta, fast), expected) << "size " << size << ", walls " << walls;
              if (size <= 12) {
                ASSERT_EQ(reference_shortest_path(grid, theta), expected);
              }
              ASSERT_EQ(grid.plan(theta, &fast).features, grid.path_features(expected));
              ++compared;
            }
            searches += fast.searches;
            fallbacks += fast.fallbacks;
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, 2 * 3 * 2 * 3 * 4 * 30);
  EXPECT_EQ(searches, 2 * compared);  // shortest_path and plan
  EXPECT_GT(tie_decided, compared / 4) << "the tie rule must be exercised";
  EXPECT_EQ(subsets[0], 3 * 2 * 3 * 4);  // every 5-terrain environment has the subset bounds,
  EXPECT_LT(subsets[1], 3 * 2 * 3 * 4);  // 8-terrain ones with more than 6 present do not
  EXPECT_LT(fallbacks, searches / 100) << "near-ties are rare";
  std::printf("[ counts   ] %d problems, %d decided among equal-cost paths, %ld of %ld searches fell back\n", compared,
              tie_decided, fallbacks, searches);
}

TEST(GridPlanner, NearTiesAreLeftToDijkstra) {
  // Two ways from (0, 0) to (0, 2): straight through (0, 1) (road, then road: 2c) or
  // diagonally through (1, 1) (grass, then road: √2(g + c)). They cost the same at
  // g = (√2 − 1)c; around that point the costs differ by a few tie tolerances, where A* and
  // Dijkstra, comparing sums in other orders, could disagree: A* must hand these to Dijkstra.
  World w = test::grid_world(R"([{"name": "fork", "rows": ["rrr", "rgr"], "start": [0, 0], "goal": [0, 2]}])");
  const auto& env = as_grid(w);
  GridWorkspace fast, plain;
  const double c = 0.5, g = (std::sqrt(2.0) - 1) * c;
  int straight = 0, diagonal = 0;
  for (int k = -40; k <= 40; ++k) {
    Vector theta = Vector::Constant(5, -c);
    theta[1] = -(g + k * 0.25e-12);
    const std::vector<Cell> expected = dijkstra_path(env, theta, plain);
    ASSERT_EQ(shortest_path(env, theta, fast), expected) << "k = " << k;
    ASSERT_EQ(reference_shortest_path(env, theta), expected) << "k = " << k;
    (expected[1] == Cell{0, 1} ? straight : diagonal) += 1;
  }
  EXPECT_GT(straight, 0);
  EXPECT_GT(diagonal, 0);
  EXPECT_GT(fast.fallbacks, 0) << "no near-tie reached Dijkstra";
  EXPECT_LT(fast.fallbacks, fast.searches);
}

TEST(GridPlanner, FeaturesAreDistancesInEachTerrain) {
  // r g s in a row: two straight steps, entering g then s.
  World w = test::grid_world(R"([{"name": "row", "rows": ["rgs"], "start": [0, 0], "goal": [0, 2]}])");
  Plan p = w.environments[0]->plan(Vector::Constant(5, -0.5));
  EXPECT_DOUBLE_EQ(p.features[0], 0.0);  // start cell is not charged
  EXPECT_DOUBLE_EQ(p.features[1], 1.0);
  EXPECT_DOUBLE_EQ(p.features[2], 1.0);
  // A diagonal step is charged √2.
  World d = test::grid_world(R"([{"name": "diag", "rows": ["rr", "rw"], "start": [0, 0], "goal": [1, 1]}])");
  Plan q = d.environments[0]->plan(Vector::Constant(5, -0.5));
  EXPECT_NEAR(q.features[3], std::sqrt(2.0), 1e-12);
  EXPECT_EQ(q.features.sum(), q.features[3]);
}

TEST(GridPlanner, AvoidsCostlyTerrainWhenCheaperDetourExists) {
  World w = test::grid_world(R"([{"name": "detour", "rows": ["rrrrr", "rllll", "rllll", "rrrrr"],
                                  "start": [0, 4], "goal": [3, 4]}])");
  Vector theta(5);
  theta << -0.05, -0.5, -0.5, -0.5, -1.0;  // lava is ten times worse than road
  Plan p = w.environments[0]->plan(theta);
  EXPECT_EQ(p.features[4], 0.0);
  theta << -1.0, -0.5, -0.5, -0.5, -0.05;  // now lava is cheap: straight down through it
  Plan q = w.environments[0]->plan(theta);
  EXPECT_GT(q.features[4], 0.0);
}

TEST(GridPlanner, DiagonalsDoNotCutWallCorners) {
  World w = test::grid_world(R"([{"name": "corner", "rows": ["r#", "rr"], "start": [0, 0], "goal": [1, 1]}])");
  const auto& env = as_grid(w);
  EXPECT_FALSE(env.can_move({0, 0}, {1, 1}));
  Plan p = env.plan(Vector::Constant(5, -0.5));
  EXPECT_DOUBLE_EQ(p.features[0], 2.0);  // around the corner: two straight steps
}

TEST(GridPlanner, DeterministicTieBreaking) {
  // A uniform grid has many optimal paths; the planner must return the same one every time.
  World w = test::grid_world(R"([{"name": "flat", "rows": ["rrrr", "rrrr", "rrrr", "rrrr"],
                                  "start": [0, 0], "goal": [3, 2]}])");
  Vector theta = Vector::Constant(5, -0.3);
  std::string key = w.environments[0]->plan(theta).trajectory->key();
  for (int i = 0; i < 20; ++i) EXPECT_EQ(w.environments[0]->plan(theta).trajectory->key(), key);
}

std::vector<Cell> planned_cells(const Environment& env, const Vector& theta) {
  return dynamic_cast<const GridPath&>(*env.plan(theta).trajectory).cells();
}

TEST(GridPlanner, TiesFollowTheDocumentedRuleWhateverTheScale) {
  // All road, so a cell's optimal cost from the start (0, 0) is c·g(r, col) with
  // g = √2·min(r, col) + |r − col| (diagonals, then straight steps) and c = −θ_road.
  // Rule: walking back from the goal, take the first neighbour in the order N, NE, E, SE, S,
  // SW, W, NW from which the cell is reached at its cost.
  // Goal (2, 5), g = 2√2 + 3. N (1, 5): g + 1 = √2 + 5, no; NE, E, SE lie outside; S (3, 5):
  // 3√2 + 3, no; SW (3, 4): 4√2 + 1, no; W (2, 4): 2√2 + 2 + 1, yes. Likewise (2, 4) and
  // (2, 3) go W (via N they would cost 2 − √2 more; NE, E, SE, S, SW are farther from the
  // start). At (2, 2), g = 2√2: N (1, 2) and W (2, 1) both give √2 + 2, too dear; NW (1, 1)
  // gives √2 + √2, yes; then (1, 1) takes NW (0, 0). So: two diagonals, then three steps east.
  World w = test::grid_world(R"([{"name": "flat", "rows": ["rrrrrr", "rrrrrr", "rrrrrr", "rrrrrr"],
                                  "start": [0, 0], "goal": [2, 5]}])");
  const std::vector<Cell> east{{0, 0}, {1, 1}, {2, 2}, {2, 3}, {2, 4}, {2, 5}};
  // Transposed (goal (5, 2) on 6 rows × 4 columns): N comes first in the order, so (5, 2), (4, 2)
  // and (3, 2) step back north, then the diagonals as before.
  World t = test::grid_world(R"([{"name": "tall", "rows": ["rrrr", "rrrr", "rrrr", "rrrr", "rrrr", "rrrr"],
                                  "start": [0, 0], "goal": [5, 2]}])");
  const std::vector<Cell> south{{0, 0}, {1, 1}, {2, 2}, {3, 2}, {4, 2}, {5, 2}};
  // Scalings change every sum's rounding (none is a power of two); the path must not change.
  for (double c : {0.3, 0.1, 0.7, 0.55, 0.37, 0.123, 0.9}) {
    SCOPED_TRACE("road cost " + std::to_string(c));
    Vector theta = Vector::Constant(5, -c);
    EXPECT_EQ(planned_cells(*w.environments[0], theta), east);
    EXPECT_EQ(planned_cells(*t.environments[0], theta), south);
    // Other terrains are absent, so their weights do not matter either.
    theta.tail(4) = Vector::Constant(4, -0.05);
    EXPECT_EQ(planned_cells(*w.environments[0], theta), east);
  }
}

TEST(GridPlanner, ScalingTheWeightsNeverChangesThePath) {
  // θ and s·θ (s > 0) rank every path alike; ties must be resolved alike too, on random
  // environments with mixed terrains, where equal costs are summed in different orders.
  GridDomain domain;
  Rng rng(6);
  int compared = 0;
  for (int e = 0; e < 40; ++e) {
    auto env = domain.random_environment(rng, "r");
    for (int t = 0; t < 25; ++t) {
      Vector theta = domain.proxy_space().sample(rng);
      // Scalings that keep θ inside the box [−1, −0.05].
      double lo = -0.05 / theta.maxCoeff(), hi = -1.0 / theta.minCoeff();
      std::string key = env->plan(theta).trajectory->key();
      for (double f : {0.37, 0.83}) {
        EXPECT_EQ(env->plan(theta * (lo + f * (hi - lo))).trajectory->key(), key) << "environment " << e;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 2000);
}

TEST(GridPlanner, ShortestPathReusesItsWorkspace) {
  // The path lives in the caller's workspace: a second call overwrites it in place, and a
  // warm workspace is not reallocated (not for a smaller grid either).
  World w = test::grid_world(R"([{"name": "row", "rows": ["rgsrr"], "start": [0, 0], "goal": [0, 4]},
                                 {"name": "short", "rows": ["rg"], "start": [0, 0], "goal": [0, 1]}])");
  const auto& env = as_grid(w);
  GridWorkspace ws;
  const std::vector<Cell>& first = shortest_path(env, Vector::Constant(5, -0.5), ws);
  const Cell* data = first.data();
  const double* cost = ws.cost.data();
  const auto* bucket = ws.buckets[0].data();
  EXPECT_EQ(first.size(), 5u);
  const std::vector<Cell>& second = shortest_path(env, Vector::Constant(5, -0.2), ws);
  EXPECT_EQ(&first, &second);
  EXPECT_EQ(second.data(), data);  // no reallocation once warm
  EXPECT_EQ(second.back(), env.goal());
  const auto& small = dynamic_cast<const GridEnvironment&>(*w.environments[1]);
  EXPECT_EQ(shortest_path(small, Vector::Constant(5, -0.5), ws).size(), 2u);
  EXPECT_EQ(ws.path.data(), data);
  EXPECT_EQ(ws.cost.data(), cost);
  EXPECT_EQ(ws.buckets[0].data(), bucket);
  // Through the seam: a workspace from the environment gives the same plan as none.
  auto made = env.make_workspace();
  ASSERT_NE(made, nullptr);
  Plan with = env.plan(Vector::Constant(5, -0.3), made.get()), without = env.plan(Vector::Constant(5, -0.3));
  EXPECT_EQ(with.trajectory->key(), without.trajectory->key());
  EXPECT_EQ(with.status, PlanStatus::kOptimal);
  EXPECT_TRUE(with.message.empty());
}

TEST(GridPlanner, UnreachableGoalIsAnInfeasiblePlanNotAnError) {
  // parse_environment refuses a walled-off goal; a GridEnvironment built directly can have one.
  auto spec = std::make_shared<const GridSpec>();
  GridEnvironment env(spec, "walled", 1, 3, {0, -1, 0}, {0, 0}, {0, 2}, "test");
  GridWorkspace ws;
  EXPECT_TRUE(shortest_path(env, Vector::Constant(5, -0.5), ws).empty());
  Plan p = env.plan(Vector::Constant(5, -0.5));
  EXPECT_EQ(p.status, PlanStatus::kInfeasible);
  EXPECT_FALSE(p.feasible());
  EXPECT_EQ(p.trajectory, nullptr);
  EXPECT_EQ(p.features, Vector::Zero(5));
  EXPECT_NE(p.message.find("unreachable"), std::string::npos) << p.message;
  // Bad weights still throw, before any planning.
  EXPECT_THROW((void)env.plan(Vector::Constant(5, 0.5)), InputError);
  // Tables cannot hold a plan without a trajectory: an error naming the environment.
  EnvironmentSet one;
  one.push_back(std::make_unique<GridEnvironment>(spec, "walled", 1, 3, std::vector<std::int8_t>{0, -1, 0}, Cell{0, 0},
                                                  Cell{0, 2}, "test"));
  GridDomain domain;
  try {
    (void)build_tables(one, sample_proxies(domain.proxy_space(), 3, 1), {1, false});
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"walled\""), std::string::npos) << e.what();
  }
}

TEST(GridPlanner, RejectsWeightsOutsideTheProxySpace) {
  World w = test::grid_world(R"([{"name": "row", "rows": ["rgs"], "start": [0, 0], "goal": [0, 2]}])");
  EXPECT_THROW((void)w.environments[0]->plan(Vector::Constant(5, 0.1)), InputError);   // loops would pay
  EXPECT_THROW((void)w.environments[0]->plan(Vector::Constant(4, -0.5)), InputError);  // wrong size
  Vector nan = Vector::Constant(5, -0.5);
  nan[2] = NAN;
  EXPECT_THROW((void)w.environments[0]->plan(nan), InputError);
}

TEST(GridEnvironmentFormat, ErrorsNameTheField) {
  auto message = [](const std::string& envs) {
    try {
      test::grid_world(envs);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"([{"name": "a", "rows": ["rxs"], "start": [0, 0], "goal": [0, 2]}])")
                .find("environments[0].rows[0]: unknown terrain letter 'x'"),
            std::string::npos);
  EXPECT_NE(
      message(R"([{"name": "a", "rows": ["rgs"], "start": [0, 5], "goal": [0, 2]}])").find("environments[0].start"),
      std::string::npos);
  EXPECT_NE(message(R"([{"name": "a", "rows": ["r#s"], "start": [0, 0], "goal": [0, 2]}])").find("unreachable"),
            std::string::npos);
  EXPECT_NE(message(R"([{"name": "a", "rows": ["rg", "r"], "start": [0, 0], "goal": [0, 1]}])").find("rows[1]"),
            std::string::npos);
  EXPECT_NE(message(R"([{"name": "a", "rows": ["rg"], "strat": [0, 0], "start": [0, 0], "goal": [0, 1]}])")
                .find("strat: unknown field"),
            std::string::npos);
  EXPECT_NE(message(R"([{"name": "a", "rows": ["rg"], "goal": [0, 1]}])").find("start: missing"), std::string::npos);
  EXPECT_NE(message(R"([{"name": "a", "rows": ["rg"], "start": [0, 0], "goal": [0, 1]},
                        {"name": "a", "rows": ["rg"], "start": [0, 0], "goal": [0, 1]}])")
                .find("used twice"),
            std::string::npos);
}

TEST(GridEnvironmentFormat, RoundTripsThroughJson) {
  GridDomain domain;
  Rng rng(7);
  for (int i = 0; i < 10; ++i) {
    auto env = domain.random_environment(rng, "r" + std::to_string(i));
    auto again = domain.parse_environment(env->to_json(), "round trip");
    EXPECT_EQ(env->to_json(), again->to_json());
    Vector theta = domain.proxy_space().sample(rng);
    Plan p = env->plan(theta);
    auto t = again->parse_trajectory(p.trajectory->to_json(), "trajectory");
    EXPECT_EQ(t->key(), p.trajectory->key());
    EXPECT_EQ(env->distance(*t, *p.trajectory), 0.0);
  }
}

TEST(GridEnvironment, DistanceIsZeroOnlyForIdenticalPaths) {
  GridDomain domain;
  Rng rng(3);
  auto env = domain.random_environment(rng, "d");
  int different = 0;
  for (int i = 0; i < 50; ++i) {
    Plan a = env->plan(domain.proxy_space().sample(rng)), b = env->plan(domain.proxy_space().sample(rng));
    double d = env->distance(*a.trajectory, *b.trajectory);
    EXPECT_EQ(d == 0.0, a.trajectory->key() == b.trajectory->key());
    EXPECT_LE(d, 1.0);
    EXPECT_EQ(d, env->distance(*b.trajectory, *a.trajectory));
    different += d > 0;
  }
  EXPECT_GT(different, 0);
}

TEST(GridDomain, RandomEnvironmentsFollowTheSpec) {
  GridSpec spec;
  spec.min_present = 2;
  spec.max_present = 3;
  spec.wall_fraction = 0.1;
  GridDomain domain(spec);
  Rng a(11), b(11);
  for (int i = 0; i < 30; ++i) {
    auto e = domain.random_environment(a, "x");
    EXPECT_EQ(e->to_json(), domain.random_environment(b, "x")->to_json());  // seeded
    const auto& g = dynamic_cast<const GridEnvironment&>(*e);
    auto present = g.features_present();
    int n = static_cast<int>(std::count(present.begin(), present.end(), true));
    EXPECT_GE(n, 1);  // walls may cover a small patch entirely
    EXPECT_LE(n, 3);
    EXPECT_GE(std::hypot(g.start().row - g.goal().row, g.start().col - g.goal().col), 0.5 * std::hypot(11, 11));
    EXPECT_NO_THROW(static_cast<void>(e->plan(domain.proxy_space().upper)));  // goal reachable
  }
}

TEST(GridDomain, SpecValidation) {
  GridSpec bad;
  bad.weight_max = 0.1;
  EXPECT_THROW(GridDomain{bad}, InputError);
  GridSpec letters;
  letters.letters = "rrswl";
  EXPECT_THROW(GridDomain{letters}, InputError);
  EXPECT_THROW(GridDomain::parse_spec(json{{"kind", "grid"}, {"random", {{"rows", 1}}}}, "spec"), InputError);
  GridSpec ok = GridDomain::parse_spec(json{{"kind", "grid"}, {"random", {{"rows", 6}}}}, "spec");
  EXPECT_EQ(ok.rows, 6);
  EXPECT_EQ(GridDomain(ok).to_json(), GridDomain(GridDomain::parse_spec(GridDomain(ok).to_json(), "again")).to_json());
}

// Issue 15, finding 1: a weight_max in (-5e-13, 0) used to pass validation and make the walk
// back from the goal oscillate between two cells, growing the path without bound.
World world_with_weights(double weight_min, double weight_max) {
  return parse_world(
      json{{"format", "ird.environments"},
           {"domain", {{"kind", "grid"}, {"weight_min", weight_min}, {"weight_max", weight_max}}},
           {"environments",
            json::array({{{"name", "a"}, {"rows", {"rgs", "wlr"}}, {"start", {0, 0}}, {"goal", {1, 2}}}})}},
      "w.json");
}

TEST(GridDomain, RejectsWeightsTooCloseToZeroForThePlanner) {
  for (double weight_max : {-1e-300, -1e-13, -1e-12, -4e-13, -1e-9}) {
    try {
      world_with_weights(-1.0, weight_max);
      ADD_FAILURE() << "weight_max " << weight_max << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("w.json: domain: weight_max"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("too close to 0"), std::string::npos) << e.what();
    }
  }
  // The bound scales with weight_min: what is too cheap next to -1 is fine next to -1e-3.
  EXPECT_THROW(world_with_weights(-1.0, -1e-6), InputError);
  EXPECT_NO_THROW(world_with_weights(-1e-3, -1e-6));
  EXPECT_NO_THROW(world_with_weights(-1.0, -1e-5));
  EXPECT_THROW(world_with_weights(-1e200, -1.0), InputError);  // path costs near overflow
  EXPECT_THROW(GridDomain::parse_spec(json{{"kind", "grid"}, {"weight_min", -1e-300}, {"weight_max", -1e-301}}, "s"),
               InputError);
}

TEST(GridPlanner, CheapestAllowedWeightsStillMatchBruteForce) {
  // Weights just inside the bound: the planner is still exact and its paths simple.
  GridSpec spec;
  spec.weight_max = -6e-6;
  GridDomain domain(spec);
  Rng rng(15);
  std::uniform_real_distribution<double> near_bound(-2e-5, -6e-6);
  int compared = 0;
  for (const char* rows : {R"(["rgs", "wlr", "gsw"])", R"(["rrgg", "s#ww", "lrgs"])", R"(["rgsw", "lrgs", "wlrg"])"}) {
    json e = {{"name", "tiny"}, {"rows", json::parse(rows)}, {"start", {0, 0}}, {"goal", {2, 2}}};
    auto env = domain.parse_environment(e, "tiny");
    const auto& grid = dynamic_cast<const GridEnvironment&>(*env);
    auto paths = all_simple_path_features(grid);
    for (int t = 0; t < 50; ++t) {
      Vector theta(5);
      for (int d = 0; d < 5; ++d) theta[d] = near_bound(rng);
      GridWorkspace ws;
      const std::vector<Cell> cells = shortest_path(grid, theta, ws);
      EXPECT_LE(cells.size(), 9u);
      std::set<std::pair<int, int>> distinct;
      for (Cell c : cells) distinct.insert({c.row, c.col});
      EXPECT_EQ(distinct.size(), cells.size());  // simple: no cell twice
      EXPECT_NEAR(reward(theta, grid.path_features(cells)), brute_force_best(paths, theta), 1e-12);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 150);
}

TEST(GridPlannerDeathTest, WalkBackEndsEvenWhenStepCostsAreBelowTheTieTolerance) {
  // A spec that skipped validation (GridEnvironment takes any spec): the walk back must still
  // end, with a legal path, instead of looping. The child process is killed after 20 s, so a
  // regression fails instead of hanging.
  auto spec = std::make_shared<GridSpec>();
  spec->weight_max = -1e-300;
  GridEnvironment env(spec, "tiny", 2, 3, {0, 1, 2, 3, 4, 0}, {0, 0}, {1, 2}, "tiny");
  EXPECT_EXIT(
      {
        alarm(20);
        GridWorkspace ws;
        const std::vector<Cell>& cells = shortest_path(env, Vector::Constant(5, -1e-300), ws);
        const bool legal = cells.size() <= 6 && cells.front() == env.start() && cells.back() == env.goal();
        env.path_features(cells);  // throws unless every step is a legal move
        std::exit(legal ? 0 : 3);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace ird::grid
