#include "ird/grid/grid_domain.hpp"

#include <algorithm>
#include <cmath>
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
  ws.cost.assign(n, std::numeric_limits<double>::infinity());
  ws.settled.assign(n, 0);
  ws.heap.clear();
  ws.heap.reserve(static_cast<std::size_t>(n));
  ws.path.clear();
  ws.path.reserve(n);  // a shortest path visits each cell at most once
}

// Costs within a relative kTieTolerance of each other count as equal: equal-cost paths summed
// in different orders differ in their last bits, and rounding must not decide ties.
constexpr double kTieTolerance = 1e-12;
double tie_tolerance(double cost) { return kTieTolerance * std::max(1.0, std::abs(cost)); }
// True when `offered` is better than `current` by more than the tie tolerance.
bool improves(double offered, double current) {
  return current == std::numeric_limits<double>::infinity() || offered < current - tie_tolerance(current);
}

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
  key_.reserve(cells_.size() * 4);
  for (Cell c : cells_) {
    key_.push_back(static_cast<char>(c.row & 0xff));
    key_.push_back(static_cast<char>(c.row >> 8));
    key_.push_back(static_cast<char>(c.col & 0xff));
    key_.push_back(static_cast<char>(c.col >> 8));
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
  auto greater = [](const std::pair<double, int>& a, const std::pair<double, int>& b) {
    return a > b;  // min-heap on (cost, cell index): deterministic settling order
  };
  // Cost of entering cell b from its neighbour a.
  auto step_cost = [&](Cell a, Cell b) { return -theta[env.terrain(b)] * step_length(a, b); };

  // Dijkstra from the start until the goal is settled; only clear improvements relax a cell.
  ws.cost[source] = 0.0;
  ws.heap.push_back({0.0, source});
  while (!ws.heap.empty()) {
    std::pop_heap(ws.heap.begin(), ws.heap.end(), greater);
    auto [d, u] = ws.heap.back();
    ws.heap.pop_back();
    if (ws.settled[u]) continue;
    ws.settled[u] = 1;
    if (u == target) break;
    Cell cu{u / cols, u % cols};
    for (int k = 0; k < 8; ++k) {
      Cell cv{cu.row + kDr[k], cu.col + kDc[k]};
      if (!env.can_move(cu, cv)) continue;
      int v = env.index(cv);
      if (ws.settled[v]) continue;
      double nd = d + step_cost(cu, cv);
      if (improves(nd, ws.cost[v])) {
        ws.cost[v] = nd;
        ws.heap.push_back({nd, v});
        std::push_heap(ws.heap.begin(), ws.heap.end(), greater);
      }
    }
  }
  if (!ws.settled[target]) return ws.path;  // empty: walls cut the goal off

  // Walk back from the goal: each cell's predecessor is its first neighbour, in the order N, NE,
  // E, SE, S, SW, W, NW, that is settled, costs strictly less, and reaches it at its cost
  // (within the tolerance). Every predecessor on an optimal path costs less than the cell, so
  // it was settled before it; the neighbour that set the cell's cost matches exactly, so one is
  // always found. Costs fall strictly along the walk, so it ends, within n cells.
  for (int v = target;;) {
    Cell cv{v / cols, v % cols};
    ws.path.push_back(cv);
    if (v == source) break;
    IRD_CHECK(static_cast<int>(ws.path.size()) < n, "grid plan: the walk back from the goal is longer than the grid");
    int pred = -1;
    for (int k = 0; k < 8 && pred < 0; ++k) {
      Cell cu{cv.row + kDr[k], cv.col + kDc[k]};
      if (!env.can_move(cv, cu)) continue;  // moves are symmetric
      const int u = env.index(cu);
      if (!ws.settled[u] || !(ws.cost[u] < ws.cost[v])) continue;
      double via = ws.cost[u] + step_cost(cu, cv);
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
  Vector phi = path_features(path);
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
