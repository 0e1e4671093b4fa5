// The paper's abstract domain: an 8-connected grid world whose cells carry terrains.
//
// Features and sign convention: φ_j(ξ) is the distance the path travels into cells of terrain
// j (a straight step counts 1, a diagonal step √2, charged to the cell entered; the start cell
// is not charged). Weights are rewards per unit distance and the proxy space is a box of
// strictly negative weights, so every step costs something, no loop ever pays, and the optimum
// is a shortest path under costs −θ_j (Dijkstra is exact).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ird/core/domain.hpp"
#include "ird/core/settings.hpp"

namespace ird::grid {

/// Letter marking an impassable cell (not a feature).
inline constexpr char kWall = '#';

struct Cell {
  int row = 0;
  int col = 0;
  bool operator==(const Cell&) const = default;
};

/// Settings of the grid domain: its terrains and how random environments are drawn.
struct GridSpec {
  static constexpr const char* kSettingsName = "GridSpec";
  /// Read and written by hand (a list of {"name", "letter"}), not in the field list.
  std::vector<std::string> terrains{"road", "grass", "sand", "water", "lava"};
  std::string letters{"rgswl"};  ///< one letter per terrain, used in environment rows
  double weight_min = -1.0;      ///< proxy space: every weight in [weight_min, weight_max]
  double weight_max = -0.05;     ///< < 0: keeps every step strictly costly
  // Random environments (test sets and training-set generation).
  int rows = 12;
  int cols = 12;
  int min_present = 2;  ///< each random environment shows between min_present ...
  int max_present = 5;  ///< ... and max_present of the terrains (the paper's 2/5 … 5/5)
  int patches = 10;     ///< terrain patches (Voronoi regions) per random environment
  double wall_fraction = 0.0;
  double min_start_goal_distance = 0.5;  ///< as a fraction of the grid's diagonal

  /// The field list (ird/core/settings.hpp): a world's "domain" object besides "kind" and
  /// "terrains".
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("weight_min", weight_min)
                 .doc("proxy space: every weight in [weight_min, weight_max]")
                 .why("with weight_max, a box of side 0.95, close to the paper's unit hypercube"));
    a->Visit(field("weight_max", weight_max)
                 .below(0)
                 .doc("the proxy space's upper end; below 0, so every step costs")
                 .why("strictly negative: every step costs, no loop pays, Dijkstra is exact"));
    a->Visit(group(
        "random",
        [this](auto* g) {
          g->Visit(field("rows", rows)
                       .range(2, 200)
                       .doc("rows of a random environment")
                       .why("small enough to plan in microseconds, large enough for real detours"));
          g->Visit(field("cols", cols).range(2, 200).doc("columns of a random environment").why("as rows"));
          g->Visit(field("min_present", min_present)
                       .range(1, 100)
                       .doc("fewest terrains a random environment shows")
                       .why("the paper's environments show 2/5 to 5/5 of the features"));
          g->Visit(field("max_present", max_present)
                       .range(1, 100)
                       .doc("most terrains a random environment shows (at most the terrains)")
                       .why("as above (all terrains)"));
          g->Visit(field("patches", patches)
                       .range(1, 1000)
                       .doc("terrain patches (Voronoi regions) per random environment, at least max_present")
                       .why("a few regions per environment, at least one per present terrain"));
          g->Visit(field("wall_fraction", wall_fraction)
                       .at_least(0)
                       .below(0.5)
                       .doc("share of wall cells in a random environment")
                       .why("the paper's grids have terrains only"));
          g->Visit(field("min_start_goal_distance", min_start_goal_distance)
                       .range(0, 1)
                       .doc("start and goal at least this fraction of the grid's diagonal apart")
                       .why("half the diagonal, so paths cross several terrains"));
        },
        "how random environments are drawn (test sets, training-set generation)"));
  }

  /// Throws InputError naming `where` and the field on an invalid spec.
  void validate(const std::string& where) const;
};

/// A grid environment: terrain per cell (−1 for walls), start and goal.
class GridEnvironment final : public Environment {
 public:
  /// Throws InputError (naming `where`) if start/goal are outside the grid or on walls.
  GridEnvironment(std::shared_ptr<const GridSpec> spec, std::string name, int rows, int cols,
                  std::vector<std::int8_t> terrain, Cell start, Cell goal, const std::string& where);

  const std::string& name() const override { return name_; }
  /// The optimum (shortest_path; status kOptimal), or kInfeasible with no trajectory when walls cut
  /// the goal off from the start. `workspace`: a GridWorkspace (or nullptr).
  Plan plan(const Vector& theta, PlannerWorkspace* workspace = nullptr) const override;
  std::unique_ptr<PlannerWorkspace> make_workspace() const override;
  Vector features(const Trajectory& t) const override;
  double distance(const Trajectory& a, const Trajectory& b) const override;
  std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string& where) const override;
  json to_json() const override;

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  Cell start() const { return start_; }
  Cell goal() const { return goal_; }
  /// Terrain index of a cell, −1 for a wall.
  int terrain(Cell c) const { return terrain_[index(c)]; }
  /// Terrains that occur in this environment, as a mask over the spec's terrains.
  std::vector<bool> features_present() const override;
  int index(Cell c) const { return c.row * cols_ + c.col; }
  bool inside(Cell c) const { return c.row >= 0 && c.row < rows_ && c.col >= 0 && c.col < cols_; }
  /// True when a move from `a` to the neighbour `b` is allowed (no wall, no cut corner).
  bool can_move(Cell a, Cell b) const;
  /// Features of a path (consecutive cells must be neighbours); throws InputError otherwise.
  Vector path_features(const std::vector<Cell>& path) const;
  const GridSpec& spec() const { return *spec_; }

  /// A move out of a cell, for the planner: tabled once per environment, so planning does no
  /// bounds, wall or corner checks.
  struct Move {
    std::int32_t to;         ///< index of the cell entered; cells() (no cell) for an illegal move
    std::int16_t cost_slot;  ///< 2 × terrain(to) + diagonal: where the step's cost is tabled
    std::int16_t diagonal;   ///< 1 for a diagonal step (length √2), 0 for a straight one
  };
  int cells() const { return rows_ * cols_; }
  /// The 8 moves out of cell index `i`, in the order N, NE, E, SE, S, SW, W, NW; an illegal
  /// one (a wall, the edge, a cut corner, or any move out of a wall) leads to cells(). Legal
  /// moves are symmetric: b is among a's exactly when a is among b's.
  const Move* moves(int i) const { return moves_.data() + 8 * static_cast<std::size_t>(i); }

  /// The planner's lower bounds on the way to the goal (docs/algorithms.md, "A* that gives
  /// Dijkstra's path"), tabled once per environment. For a set S of the terrains present here (a bit per present
  /// terrain, in terrain order), goal_lengths(S)[i] is the least distance travelled inside S's
  /// terrains on any path from cell i to the goal (∞ where the goal cannot be reached; entry
  /// cells() is 0). Tabled for every S when there are at most 6 present terrains and few enough
  /// cells (heuristic_subsets()), else only for all of them (goal_lengths(0): the walking
  /// distance to the goal).
  /// Tabled at the first call (thread-safe: environments stay immutable to their users).
  const double* goal_lengths(int subset) const;
  bool heuristic_subsets() const { return heuristic_subsets_; }
  /// The terrains present here, in terrain order (bit j of a subset is present_terrains()[j]).
  const std::vector<int>& present_terrains() const { return present_; }

 private:
  std::shared_ptr<const GridSpec> spec_;
  std::string name_;
  int rows_, cols_;
  std::vector<std::int8_t> terrain_;
  Cell start_, goal_;
  std::vector<Move> moves_;  // 8 per cell
  std::vector<int> present_;
  bool heuristic_subsets_ = false;
  void table_bounds() const;
  mutable std::once_flag bounds_once_;
  mutable std::vector<double> goal_lengths_;  // (cells + 1) per subset; subset 0: all terrains
};

/// The path of a grid trajectory, start to goal.
class GridPath final : public Trajectory {
 public:
  explicit GridPath(std::vector<Cell> cells);
  const std::string& key() const override { return key_; }
  json to_json() const override;
  const std::vector<Cell>& cells() const { return cells_; }

 private:
  std::vector<Cell> cells_;
  std::string key_;
};

/// The planner's reusable memory (MuJoCo's mjData to the environment's mjModel): one per thread,
/// for any grid environment; its vectors keep their capacity, so once they have grown to the
/// largest grid planned, a call allocates nothing.
struct GridWorkspace final : PlannerWorkspace {
  /// The queue: 64 circular buckets, each a 32nd of the dearest step wide for Dijkstra (a cell
  /// waits at most one dearest step beyond the cheapest waiting one: 33 buckets) and a 16th for
  /// A* (whose keys, cost plus bound, spread over two dearest steps: 33 buckets), so they never
  /// wrap onto a live one, and one 64-bit word says which hold cells.
  static constexpr int kBucketsPerStep = 32, kBuckets = 64;
  /// Per cell, and one more for "no cell" (where illegal moves lead: never improved).
  std::vector<double> cost;                                  ///< best cost found so far
  std::vector<double> bar;                                   ///< an offer below it improves the cost
  std::vector<double> step_cost;                             ///< per (terrain, diagonal): cost of a step into it
  std::vector<double> ahead;                                 ///< A*: per cell, a lower bound on its cost to the goal
  std::vector<double> near;                                  ///< A*: an offer below it is an improvement or a near-tie
  std::vector<std::vector<std::pair<double, int>>> buckets;  ///< kBuckets lists of (cost, cell index)
  std::vector<Cell> path;                                    ///< the last shortest path, start to goal
  long searches = 0;                                         ///< shortest_path calls with this workspace
  long fallbacks = 0;  ///< ... of which met a near-tie in A* and were decided by Dijkstra
};

/// Exact optimal planner over the 8-connected grid with costs −θ·(step into cell). The path is
/// Dijkstra's (dijkstra_path below), whose ties between equal-cost paths are broken by a rule
/// that depends on the costs only, never on rounding: costs within a relative 1e-12 (of
/// max(1, |cost|)) count as equal, cells are settled in order of cost (the costs come out as
/// with (cost, cell index), the textbook heap's order: cells of exactly equal cost cannot
/// change each other's offers), and the path is traced back from the goal, each cell taking as
/// predecessor the first neighbour, in the order N, NE, E, SE, S, SW, W, NW (seen from the
/// cell), that reaches it at its cost. So θ and any positive multiple of θ give the same path.
/// The search is A* with the environment's tabled lower bounds (goal_lengths), which settles a
/// fraction of the cells and gives the same path whenever no two costs it compares lie between
/// 1/16 and 4 tie tolerances apart; when two do (a near-tie, rounding's business), Dijkstra
/// decides (GridWorkspace::fallbacks counts those; docs/algorithms.md, "A* that gives
/// Dijkstra's path").
/// Returns the path, start to goal, in `ws.path` (overwritten by the next call with `ws`);
/// empty when the goal is unreachable. Throws InputError if θ is outside the proxy space.
const std::vector<Cell>& shortest_path(const GridEnvironment& env, const Vector& theta, GridWorkspace& ws);

/// The plain Dijkstra alone, which defines shortest_path's result (tests and benchmarks
/// compare the two): the same validation, workspace and path.
const std::vector<Cell>& dijkstra_path(const GridEnvironment& env, const Vector& theta, GridWorkspace& ws);

class GridDomain final : public Domain {
 public:
  /// Throws InputError naming `where` on an invalid spec.
  explicit GridDomain(GridSpec spec = {}, const std::string& where = "grid spec");

  std::string kind() const override { return "grid"; }
  const std::vector<std::string>& feature_names() const override { return spec_->terrains; }
  const Box& proxy_space() const override { return box_; }
  double feasible_epsilon() const override { return 0.0; }
  std::unique_ptr<Environment> random_environment(Rng& rng, const std::string& name) const override;
  std::unique_ptr<Environment> parse_environment(const json& j, const std::string& where) const override;
  json to_json() const override;

  const GridSpec& spec() const { return *spec_; }
  /// Reads a spec from {"kind": "grid", ...}; missing fields take GridSpec's defaults.
  static GridSpec parse_spec(const json& j, const std::string& where);

 private:
  std::shared_ptr<const GridSpec> spec_;
  Box box_;
};

}  // namespace ird::grid
