#include "ird/grid/grid_domain.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <set>

#include "ird/io/json_reader.hpp"
#include "ird/io/settings_json.hpp"

namespace ird::grid {

namespace {

constexpr int kDr[8] = {-1, -1, 0, 1, 1, 1, 0, -1};
constexpr int kDc[8] = {0, 1, 1, 1, 0, -1, -1, -1};
const double kSqrt2 = std::sqrt(2.0);

double step_length(Cell a, Cell b) { return (a.row != b.row && a.col != b.col) ? kSqrt2 : 1.0; }

bool neighbours(Cell a, Cell b) {
  int dr = std::abs(a.row - b.row), dc = std::abs(a.col - b.col);
  return std::max(dr, dc) == 1;
}

Cell parse_cell(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number_integer() || !j[1].is_number_integer())
    throw InputError(where + ": expected [row, col] as two integers, got " + j.dump());
  auto fits = [](const json& x) {  // get<int>() would wrap e.g. 3000000000 into the grid
    return x.is_number_unsigned() ? x.get<std::uint64_t>() <= 40000
                                  : x.get<std::int64_t>() >= -40000 && x.get<std::int64_t>() <= 40000;
  };
  if (!fits(j[0]) || !fits(j[1])) throw InputError(where + ": " + j.dump() + " is outside the grid");
  return {j[0].get<int>(), j[1].get<int>()};
}

json cell_json(Cell c) { return json::array({c.row, c.col}); }

// Readies a workspace for a grid of n cells (no allocation once it has held n cells).
void reset(GridWorkspace& ws, int n) {
  ws.cost.assign(n + 1, std::numeric_limits<double>::infinity());
  ws.bar.assign(n + 1, std::numeric_limits<double>::infinity());
  ws.bar[n] = -std::numeric_limits<double>::infinity();  // "no cell": no offer improves it
  ws.buckets.resize(GridWorkspace::kBuckets);
  for (auto& b : ws.buckets) b.clear();
  ws.path.clear();
  ws.path.reserve(n);  // a shortest path visits each cell at most once
}

// Costs within a relative kTieTolerance of each other count as equal: equal-cost paths summed
// in different orders differ in their last bits, and rounding must not decide ties.
constexpr double kTieTolerance = 1e-12;
double tie_tolerance(double cost) { return kTieTolerance * std::max(1.0, std::abs(cost)); }
// What an offered cost must stay below to improve on `current` by more than the tie tolerance.
double improvement_bar(double current) { return current - tie_tolerance(current); }

// The costliest path visits every cell of the largest grid (40000 cells) by diagonal steps at
// the dearest weight. A step must cost more than kStepMargin tie tolerances at that cost, so
// no two cells a step apart can tie: the walk back from the goal never mistakes a successor
// for a predecessor.
constexpr double kMaxCells = 40000, kStepMargin = 100;
double min_step_cost(double weight_min) {
  return kStepMargin * tie_tolerance(kMaxCells * std::sqrt(2.0) * std::abs(weight_min));
}

}  // namespace

void GridSpec::validate(const std::string& where) const {
  if (terrains.empty() || terrains.size() > 100) throw InputError(where + ": terrains: expected 1 to 100 terrains");
  if (letters.size() != terrains.size()) throw InputError(where + ": terrains: expected one letter per terrain");
  std::set<char> seen;
  for (std::size_t i = 0; i < letters.size(); ++i) {
    char c = letters[i];
    if (c == kWall || c == ' ' || !std::isprint(static_cast<unsigned char>(c)))
      throw InputError(where + ": terrains[" + std::to_string(i) + "].letter: '" + std::string(1, c) +
                       "' is reserved or unprintable");
    if (!seen.insert(c).second)
      throw InputError(where + ": terrains[" + std::to_string(i) + "].letter: '" + std::string(1, c) +
                       "' is used twice");
    if (terrains[i].empty()) throw InputError(where + ": terrains[" + std::to_string(i) + "].name: must not be empty");
  }
  if (std::set<std::string>(terrains.begin(), terrains.end()).size() != terrains.size())
    throw InputError(where + ": terrains: names must be distinct");
  std::string error;
  if (!check_fields(*this, &error)) throw InputError(where + ": " + error);
  if (!(weight_min < weight_max) || !(weight_max < 0))
    throw InputError(where + ": weight_min < weight_max < 0 is required (every step must cost)");
  if (weight_min < -1e100)
    throw InputError(where + ": weight_min: expected at least -1e100 (path costs must stay far from overflow), got " +
                     json(weight_min).dump());
  // The cheapest step must stand clear of the planner's tie tolerance at the costliest path,
  // or ties, and the walk back from the goal, would be decided by rounding.
  if (-weight_max < min_step_cost(weight_min))
    throw InputError(where + ": weight_max: " + json(weight_max).dump() + " is too close to 0 for weight_min " +
                     json(weight_min).dump() + " (steps that cheap cannot be told from rounding); expected at most " +
                     json(-min_step_cost(weight_min)).dump());
  int k = static_cast<int>(terrains.size());
  if (min_present < 1 || max_present < min_present || max_present > k)
    throw InputError(where + ": random: expected 1 <= min_present <= max_present <= " + std::to_string(k));
  // Drawing costs cells × patches; 1000 keeps a 200×200 environment well under a second.
  if (patches < max_present || patches > std::min(rows * cols, 1000))
    throw InputError(where + ": random.patches: expected max_present..min(rows*cols, 1000)");
}

// ---------------------------------------------------------------------------------------------
GridPath::GridPath(std::vector<Cell> cells) : cells_(std::move(cells)) {
  key_.resize(cells_.size() * 4);  // written in place: every plan of a table builds one
  char* k = key_.data();
  for (Cell c : cells_) {
    *k++ = static_cast<char>(c.row & 0xff);
    *k++ = static_cast<char>(c.row >> 8);
    *k++ = static_cast<char>(c.col & 0xff);
    *k++ = static_cast<char>(c.col >> 8);
  }
}

json GridPath::to_json() const {
  json path = json::array();
  for (Cell c : cells_) path.push_back(cell_json(c));
  return {{"path", path}};
}

// ---------------------------------------------------------------------------------------------
GridEnvironment::GridEnvironment(std::shared_ptr<const GridSpec> spec, std::string name, int rows, int cols,
                                 std::vector<std::int8_t> terrain, Cell start, Cell goal, const std::string& where)
    : spec_(std::move(spec)),
      name_(std::move(name)),
      rows_(rows),
      cols_(cols),
      terrain_(std::move(terrain)),
      start_(start),
      goal_(goal) {
  IRD_CHECK(static_cast<int>(terrain_.size()) == rows * cols, "terrain size");
  auto check = [&](Cell c, const char* field) {
    if (!inside(c))
      throw InputError(where + "." + field + ": [" + std::to_string(c.row) + ", " + std::to_string(c.col) +
                       "] is outside the " + std::to_string(rows) + "x" + std::to_string(cols) + " grid");
    if (this->terrain(c) < 0) throw InputError(where + "." + field + ": lies on a wall");
  };
  check(start_, "start");
  check(goal_, "goal");
  if (start_ == goal_) throw InputError(where + ".goal: must differ from start");
  // The move table the planner reads instead of testing bounds, walls and corners per step.
  const int n = rows * cols;
  moves_.assign(8 * static_cast<std::size_t>(n), Move{n, 0, 0});
  for (int i = 0; i < n; ++i) {
    const Cell a{i / cols, i % cols};
    if (terrain_[i] < 0) continue;
    for (int k = 0; k < 8; ++k) {
      const Cell b{a.row + kDr[k], a.col + kDc[k]};
      if (!can_move(a, b)) continue;
      const auto diagonal = static_cast<std::int16_t>(a.row != b.row && a.col != b.col);
      moves_[8 * static_cast<std::size_t>(i) + k] = {
          index(b), static_cast<std::int16_t>(2 * this->terrain(b) + diagonal), diagonal};
    }
  }
}

std::vector<bool> GridEnvironment::features_present() const {
  std::vector<bool> mask(spec_->terrains.size(), false);
  for (auto t : terrain_)
    if (t >= 0) mask[t] = true;
  return mask;
}

bool GridEnvironment::can_move(Cell a, Cell b) const {
  if (!inside(b) || terrain(b) < 0) return false;
  if (a.row != b.row && a.col != b.col)  // a diagonal may not cut a wall's corner
    return terrain({a.row, b.col}) >= 0 && terrain({b.row, a.col}) >= 0;
  return true;
}

Vector GridEnvironment::path_features(const std::vector<Cell>& path) const {
  Vector phi = Vector::Zero(static_cast<Eigen::Index>(spec_->terrains.size()));
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (!neighbours(path[i - 1], path[i]) || !inside(path[i - 1]) || !can_move(path[i - 1], path[i]))
      throw InputError("path step " + std::to_string(i) + " is not a legal move");
    phi[terrain(path[i])] += step_length(path[i - 1], path[i]);
  }
  return phi;
}

const std::vector<Cell>& shortest_path(const GridEnvironment& env, const Vector& theta, GridWorkspace& ws) {
  // Validate without building temporaries: this is the hot path of every proxy table.
  const GridSpec& spec = env.spec();
  if (theta.size() != static_cast<Eigen::Index>(spec.terrains.size()))
    throw InputError("grid plan: weights: expected " + std::to_string(spec.terrains.size()) + " weights, got " +
                     std::to_string(theta.size()));
  for (Eigen::Index d = 0; d < theta.size(); ++d)
    if (!(theta[d] >= spec.weight_min && theta[d] <= spec.weight_max))
      check_in_box(
          theta, Box{Vector::Constant(theta.size(), spec.weight_min), Vector::Constant(theta.size(), spec.weight_max)},
          "grid plan: weights");
  const int n = env.rows() * env.cols(), cols = env.cols();
  reset(ws, n);
  const int source = env.index(env.start()), target = env.index(env.goal());
  // The cost of entering a cell of terrain t: −θ_t straight, −θ_t·√2 diagonally (slot 2t + diagonal).
  ws.step_cost.resize(2 * static_cast<std::size_t>(theta.size()));
  double dearest = 0;
  for (Eigen::Index t = 0; t < theta.size(); ++t) {
    ws.step_cost[2 * t] = -theta[t] * 1.0;
    ws.step_cost[2 * t + 1] = -theta[t] * kSqrt2;
    dearest = std::max(dearest, ws.step_cost[2 * t + 1]);
  }

  // The priority queue: Dial's buckets, popped in order of cost, since a cost's bucket never
  // decreases with the cost. Cells of exactly equal cost leave in any order, which gives the
  // same costs as one min-heap on (cost, cell index): settling one of them cannot improve
  // another (a step costs more than 0), and their offers to a common neighbour are equal or
  // differ by a whole step's difference (√2 − 1 times a step, far above the tie tolerance), so
  // the cheaper offer wins in either order. Comparing costs only saves the mispredicted
  // branches of ordering those ties by index (4 % of a plan; tested against the heap bit for
  // bit). A bucket is sorted when the queue reaches it (most hold one or two cells); a push
  // goes to the end of a later bucket, or into its sorted place in the current one (only a
  // step cheaper than a bucket's width lands there). A bit per bucket says which are waiting,
  // so the next one is found without testing the empty ones (branches a CPU cannot predict).
  auto before = [](const std::pair<double, int>& a, const std::pair<double, int>& b) { return a.first < b.first; };
  const double per_bucket = std::min(GridWorkspace::kBucketsPerStep / dearest, 1e300);
  constexpr int kSlotMask = GridWorkspace::kBuckets - 1;
  std::uint64_t waiting_buckets = 0;  // bit s: bucket s holds cells
  std::int64_t current = 0;           // the bucket being drained
  bool current_sorted = false;
  auto push = [&](double c, int cell) __attribute__((always_inline)) {  // the hot path: inline
    const std::int64_t at = static_cast<std::int64_t>(c * per_bucket);  // ≥ current: c ≥ the last pop
    auto& b = ws.buckets[at & kSlotMask];
    b.push_back({c, cell});
    waiting_buckets |= std::uint64_t{1} << (at & kSlotMask);
    if (at == current && current_sorted)  // descending, so the least waits at the back
      for (std::size_t i = b.size() - 1; i > 0 && before(b[i - 1], b[i]); --i) std::swap(b[i - 1], b[i]);
  };

  // Dijkstra from the start until the goal is settled; only clear improvements relax a cell.
  // A cell's waiting entries carry falling costs, so the first one popped is its final cost and
  // later ones are stale; a settled cell is never offered less, so it is never relaxed again.
  ws.cost[source] = 0.0;
  ws.bar[source] = improvement_bar(0.0);
  push(0.0, source);
  bool reached = false;
  while (waiting_buckets != 0) {
    // The next waiting bucket: live costs span less than a dearest step, so fewer than
    // kBuckets buckets, and the first set bit at or after the current slot is the next one.
    const int slot = static_cast<int>(current & kSlotMask);
    const int ahead = std::countr_zero(std::rotr(waiting_buckets, slot));
    current_sorted = current_sorted && ahead == 0;  // (no branch: its outcome is a coin toss)
    current += ahead;
    auto& bucket = ws.buckets[(slot + ahead) & kSlotMask];
    if (!current_sorted && bucket.size() > 1) {  // (half the buckets entered hold one cell)
      // Insertion sort, descending: a bucket holds a handful of cells, and std::sort's set-up
      // cost more than the sorting (measured: BENCHMARK BM_GridShortestPath).
      for (std::size_t i = 1; i < bucket.size(); ++i)
        for (std::size_t j = i; j > 0 && before(bucket[j - 1], bucket[j]); --j) std::swap(bucket[j - 1], bucket[j]);
    }
    current_sorted = true;
    const auto [d, u] = bucket.back();
    bucket.pop_back();
    waiting_buckets &= ~(std::uint64_t{bucket.empty()} << ((slot + ahead) & kSlotMask));
    if (d != ws.cost[u]) continue;  // stale: u was reached more cheaply since
    if (u == target) {
      reached = true;
      break;
    }
    // All 8 offers first, without branches (an illegal move leads to "no cell", which no offer
    // improves), then the improving ones: the neighbours are distinct, so the order is free.
    const GridEnvironment::Move* m = env.moves(u);
    const double* step_cost = ws.step_cost.data();
    const double* bar = ws.bar.data();
    double offer[8];
    unsigned better = 0;
    for (int k = 0; k < 8; ++k) {
      offer[k] = d + step_cost[m[k].cost_slot];
      better |= static_cast<unsigned>(offer[k] < bar[m[k].to]) << k;
    }
    for (; better != 0; better &= better - 1) {
      const int k = std::countr_zero(better), v = m[k].to;
      ws.cost[v] = offer[k];
      ws.bar[v] = improvement_bar(offer[k]);
      push(offer[k], v);
    }
  }
  if (!reached) return ws.path;  // empty: walls cut the goal off

  // Walk back from the goal: each cell's predecessor is its first neighbour, in the order N, NE,
  // E, SE, S, SW, W, NW, that costs strictly less and reaches it at its cost (within the
  // tolerance). Every predecessor on an optimal path costs less than the cell, so it was
  // settled before it (a cell still waiting costs at least the goal); the neighbour that set
  // the cell's cost matches exactly, so one is always found. Costs fall strictly along the
  // walk, so it ends, within n cells.
  for (int v = target;;) {
    ws.path.push_back({v / cols, v % cols});
    if (v == source) break;
    IRD_CHECK(static_cast<int>(ws.path.size()) < n, "grid plan: the walk back from the goal is longer than the grid");
    const int into_v = 2 * env.terrain(ws.path.back());  // + diagonal: the slot of a step into v
    int pred = -1;
    const GridEnvironment::Move* moves = env.moves(v);  // legal moves are symmetric
    for (const auto* m = moves; m != moves + 8 && pred < 0; ++m) {
      const int u = m->to;  // "no cell" costs infinity: never a predecessor
      if (!(ws.cost[u] < ws.cost[v])) continue;
      double via = ws.cost[u] + ws.step_cost[into_v + m->diagonal];
      if (std::abs(via - ws.cost[v]) <= tie_tolerance(ws.cost[v])) pred = u;
    }
    IRD_CHECK(pred >= 0, "grid plan: no predecessor on the way back from the goal");
    v = pred;
  }
  std::reverse(ws.path.begin(), ws.path.end());
  return ws.path;
}

Plan GridEnvironment::plan(const Vector& theta, PlannerWorkspace* workspace) const {
  GridWorkspace local;
  GridWorkspace& ws = workspace ? dynamic_cast<GridWorkspace&>(*workspace) : local;
  const std::vector<Cell>& path = shortest_path(*this, theta, ws);
  if (path.empty())
    return {nullptr, Vector::Zero(static_cast<Eigen::Index>(spec_->terrains.size())), PlanStatus::kInfeasible,
            "the goal is unreachable from the start (walls block every path)"};
  // path_features without its legality checks (the planner's steps are legal moves), in the
  // same order, so the same sums to the last bit.
  Vector phi = Vector::Zero(static_cast<Eigen::Index>(spec_->terrains.size()));
  for (std::size_t i = 1; i < path.size(); ++i) phi[terrain(path[i])] += step_length(path[i - 1], path[i]);
  return {std::make_shared<GridPath>(path), std::move(phi), PlanStatus::kOptimal, {}};  // the one copy of the cells
}

std::unique_ptr<PlannerWorkspace> GridEnvironment::make_workspace() const { return std::make_unique<GridWorkspace>(); }

Vector GridEnvironment::features(const Trajectory& t) const {
  return path_features(dynamic_cast<const GridPath&>(t).cells());
}

double GridEnvironment::distance(const Trajectory& a, const Trajectory& b) const {
  // Jaccard distance between the sets of directed moves: 0 exactly for identical simple paths.
  if (a.key() == b.key()) return 0.0;
  auto moves = [this](const Trajectory& t) {
    const auto& cells = dynamic_cast<const GridPath&>(t).cells();
    std::vector<long> m;
    for (std::size_t i = 1; i < cells.size(); ++i)
      m.push_back(static_cast<long>(index(cells[i - 1])) * rows_ * cols_ + index(cells[i]));
    std::sort(m.begin(), m.end());
    return m;
  };
  auto ma = moves(a), mb = moves(b);
  std::vector<long> common;
  std::set_intersection(ma.begin(), ma.end(), mb.begin(), mb.end(), std::back_inserter(common));
  double uni = static_cast<double>(ma.size() + mb.size() - common.size());
  return uni > 0 ? std::max(1.0 - static_cast<double>(common.size()) / uni, 1e-12) : 1e-12;
}

std::shared_ptr<const Trajectory> GridEnvironment::parse_trajectory(const json& j, const std::string& where) const {
  ObjectReader r(j, where);
  const json& p = require_array(r.required("path"), r.path("path"));
  r.finish();
  std::vector<Cell> cells;
  for (std::size_t i = 0; i < p.size(); ++i) {
    Cell c = parse_cell(p[i], r.path("path") + "[" + std::to_string(i) + "]");
    if (!inside(c)) throw InputError(r.path("path") + "[" + std::to_string(i) + "]: outside the grid");
    cells.push_back(c);
  }
  if (cells.size() < 2 || !(cells.front() == start_) || !(cells.back() == goal_))
    throw InputError(r.path("path") + ": expected a path from start to goal");
  try {
    path_features(cells);
  } catch (const InputError& e) {
    throw InputError(r.path("path") + ": " + e.what());
  }
  return std::make_shared<GridPath>(std::move(cells));
}

json GridEnvironment::to_json() const {
  json rows = json::array();
  for (int r = 0; r < rows_; ++r) {
    std::string line;
    for (int c = 0; c < cols_; ++c) {
      int t = terrain({r, c});
      line.push_back(t < 0 ? kWall : spec_->letters[t]);
    }
    rows.push_back(line);
  }
  return {{"name", name_}, {"rows", rows}, {"start", cell_json(start_)}, {"goal", cell_json(goal_)}};
}

// ---------------------------------------------------------------------------------------------
GridDomain::GridDomain(GridSpec spec, const std::string& where) {
  spec.validate(where);
  spec_ = std::make_shared<const GridSpec>(std::move(spec));
  int k = static_cast<int>(spec_->terrains.size());
  box_ = Box{Vector::Constant(k, spec_->weight_min), Vector::Constant(k, spec_->weight_max)};
}

std::unique_ptr<Environment> GridDomain::random_environment(Rng& rng, const std::string& name) const {
  const GridSpec& s = *spec_;
  const int k = static_cast<int>(s.terrains.size()), n = s.rows * s.cols;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform_int = [&rng](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  for (int attempt = 0; attempt < 1000; ++attempt) {
    // Which terrains this environment shows.
    std::vector<int> order(k);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    order.resize(uniform_int(s.min_present, s.max_present));
    // Voronoi patches; the first patches take each present terrain once so all appear.
    std::vector<Cell> seeds(s.patches);
    std::vector<int> patch_terrain(s.patches);
    for (int p = 0; p < s.patches; ++p) {
      seeds[p] = {uniform_int(0, s.rows - 1), uniform_int(0, s.cols - 1)};
      patch_terrain[p] =
          p < static_cast<int>(order.size()) ? order[p] : order[uniform_int(0, static_cast<int>(order.size()) - 1)];
    }
    std::vector<std::int8_t> terrain(n);
    for (int i = 0; i < n; ++i) {
      Cell c{i / s.cols, i % s.cols};
      int best = 0, best_d = std::numeric_limits<int>::max();
      for (int p = 0; p < s.patches; ++p) {
        int dr = c.row - seeds[p].row, dc = c.col - seeds[p].col, d = dr * dr + dc * dc;
        if (d < best_d) best_d = d, best = p;
      }
      terrain[i] = static_cast<std::int8_t>(patch_terrain[best]);
      if (s.wall_fraction > 0 && unit(rng) < s.wall_fraction) terrain[i] = -1;
    }
    // Start and goal far enough apart, on free cells, goal reachable.
    double min_d = s.min_start_goal_distance * std::hypot(s.rows - 1, s.cols - 1);
    Cell a{uniform_int(0, s.rows - 1), uniform_int(0, s.cols - 1)};
    Cell b{uniform_int(0, s.rows - 1), uniform_int(0, s.cols - 1)};
    if (terrain[a.row * s.cols + a.col] < 0 || terrain[b.row * s.cols + b.col] < 0) continue;
    if (a == b || std::hypot(a.row - b.row, a.col - b.col) < min_d) continue;
    auto env =
        std::make_unique<GridEnvironment>(spec_, name, s.rows, s.cols, std::move(terrain), a, b, "random environment");
    GridWorkspace ws;
    if (s.wall_fraction > 0 && shortest_path(*env, box_.upper, ws).empty()) continue;
    return env;
  }
  throw InputError("grid spec: random: could not draw a valid environment in 1000 attempts");
}

std::unique_ptr<Environment> GridDomain::parse_environment(const json& j, const std::string& where) const {
  ObjectReader r(j, where);
  std::string name = r.string("name");
  const json& rows = require_array(r.required("rows"), r.path("rows"));
  if (rows.empty()) throw InputError(r.path("rows") + ": expected at least one row");
  int nrows = static_cast<int>(rows.size()), ncols = -1;
  std::vector<std::int8_t> terrain;
  for (int i = 0; i < nrows; ++i) {
    std::string rp = r.path("rows") + "[" + std::to_string(i) + "]";
    if (!rows[i].is_string()) throw InputError(rp + ": expected a string of terrain letters");
    std::string line = rows[i].get<std::string>();
    if (ncols < 0) ncols = static_cast<int>(line.size());
    if (line.empty()) throw InputError(rp + ": expected at least one terrain letter");
    if (static_cast<int>(line.size()) != ncols)
      throw InputError(rp + ": expected " + std::to_string(ncols) + " letters, got " + std::to_string(line.size()));
    for (int c = 0; c < ncols; ++c) {
      char ch = line[c];
      if (ch == kWall) {
        terrain.push_back(-1);
        continue;
      }
      auto pos = spec_->letters.find(ch);
      if (pos == std::string::npos)
        throw InputError(rp + ": unknown terrain letter '" + std::string(1, ch) + "' at column " + std::to_string(c) +
                         " (legend: '" + spec_->letters + "' and '#' for walls)");
      terrain.push_back(static_cast<std::int8_t>(pos));
    }
  }
  if (nrows * ncols > 40000) throw InputError(r.path("rows") + ": grid larger than 40000 cells");
  Cell start = parse_cell(r.required("start"), r.path("start"));
  Cell goal = parse_cell(r.required("goal"), r.path("goal"));
  r.finish();
  auto env = std::make_unique<GridEnvironment>(spec_, name, nrows, ncols, std::move(terrain), start, goal, where);
  // Reject unreachable goals here, where the file can be named, not at planning time.
  GridWorkspace ws;
  if (shortest_path(*env, box_.upper, ws).empty())
    throw InputError(where + ".goal: unreachable from start (walls block every path)");
  return env;
}

json GridDomain::to_json() const {
  const GridSpec& s = *spec_;
  json terrains = json::array();
  for (std::size_t i = 0; i < s.terrains.size(); ++i)
    terrains.push_back({{"name", s.terrains[i]}, {"letter", std::string(1, s.letters[i])}});
  json j = {{"kind", "grid"}, {"terrains", terrains}};
  write_fields(j, s);
  return j;
}

GridSpec GridDomain::parse_spec(const json& j, const std::string& where) {
  GridSpec s;
  ObjectReader r(j, where);
  if (r.string("kind") != "grid") throw InputError(r.path("kind") + ": expected \"grid\"");
  if (const json* t = r.optional("terrains")) {
    require_array(*t, r.path("terrains"));
    s.terrains.clear();
    s.letters.clear();
    for (std::size_t i = 0; i < t->size(); ++i) {
      ObjectReader tr((*t)[i], r.path("terrains") + "[" + std::to_string(i) + "]");
      s.terrains.push_back(tr.string("name"));
      std::string letter = tr.string("letter");
      if (letter.size() != 1) throw InputError(tr.path("letter") + ": expected one character");
      s.letters += letter;
      tr.finish();
    }
  }
  read_fields(r, s);
  r.finish();
  s.validate(where);
  return s;
}

}  // namespace ird::grid
