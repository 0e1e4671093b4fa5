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

// The planner's lower bounds are tabled for every subset of the present terrains when there
// are at most kHeuristicTerrains of them and cells × 2^present stays within kHeuristicEntries
// (2 MB per environment); else only for all terrains together.
constexpr int kHeuristicTerrains = 6;
constexpr long kHeuristicEntries = 1L << 18;

// The queue of both searches: Dial's buckets, popped in order of key, since a key's bucket
// never decreases with the key. A bucket is sorted when the queue reaches it (most hold one or
// two cells); a push goes to the end of a later bucket, or into its sorted place in the current
// one (only a step cheaper than a bucket's width lands there). A bit per bucket says which are
// waiting, so the next one is found without testing the empty ones (branches a CPU cannot
// predict). Keys of exactly equal value leave in any order (see the searches for why that is
// free).
class BucketQueue {
 public:
  // `per_bucket`: buckets per unit of key; live keys must span fewer than kBuckets buckets,
  // none below `least` (the first key pushed).
  BucketQueue(GridWorkspace& ws, double per_bucket, double least)
      : buckets_(ws.buckets), per_bucket_(per_bucket), current_(static_cast<std::int64_t>(least * per_bucket)) {}
  bool empty() const { return waiting_ == 0; }
  // Pushing a key below the last popped one (rounding in A*'s bounds) puts it in the current
  // bucket, in its sorted place: it leaves next.
  void push(double key, int cell) __attribute__((always_inline)) {
    const std::int64_t at = std::max(static_cast<std::int64_t>(key * per_bucket_), current_);
    auto& b = buckets_[at & kSlotMask];
    b.push_back({key, cell});
    waiting_ |= std::uint64_t{1} << (at & kSlotMask);
    if (at == current_ && current_sorted_)  // descending, so the least waits at the back
      for (std::size_t i = b.size() - 1; i > 0 && before(b[i - 1], b[i]); --i) std::swap(b[i - 1], b[i]);
  }
  std::pair<double, int> pop() __attribute__((always_inline)) {
    // The next waiting bucket: live keys span fewer than kBuckets buckets, so the first set
    // bit at or after the current slot is the next one.
    const int slot = static_cast<int>(current_ & kSlotMask);
    const int ahead = std::countr_zero(std::rotr(waiting_, slot));
    current_sorted_ = current_sorted_ && ahead == 0;  // (no branch: its outcome is a coin toss)
    current_ += ahead;
    auto& bucket = buckets_[(slot + ahead) & kSlotMask];
    if (!current_sorted_ && bucket.size() > 1) {  // (half the buckets entered hold one cell)
      // Insertion sort, descending: a bucket holds a handful of cells, and std::sort's set-up
      // cost more than the sorting (measured: BENCHMARK BM_GridShortestPath).
      for (std::size_t i = 1; i < bucket.size(); ++i)
        for (std::size_t j = i; j > 0 && before(bucket[j - 1], bucket[j]); --j) std::swap(bucket[j - 1], bucket[j]);
    }
    current_sorted_ = true;
    const auto top = bucket.back();
    bucket.pop_back();
    waiting_ &= ~(std::uint64_t{bucket.empty()} << ((slot + ahead) & kSlotMask));
    return top;
  }

 private:
  static constexpr int kSlotMask = GridWorkspace::kBuckets - 1;
  static bool before(const std::pair<double, int>& a, const std::pair<double, int>& b) { return a.first < b.first; }
  std::vector<std::vector<std::pair<double, int>>>& buckets_;
  const double per_bucket_;
  std::uint64_t waiting_ = 0;  // bit s: bucket s holds cells
  std::int64_t current_;       // the bucket being drained
  bool current_sorted_ = false;
};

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
  // The terrains present; the planner's lower bounds over them are tabled at the first plan.
  std::vector<bool> shown(spec_->terrains.size(), false);
  for (int t : terrain_)
    if (t >= 0) shown[t] = true;
  for (int t = 0; t < static_cast<int>(shown.size()); ++t)
    if (shown[t]) present_.push_back(t);
  const int p = static_cast<int>(present_.size());
  heuristic_subsets_ = p <= kHeuristicTerrains && (static_cast<long>(n) << p) <= kHeuristicEntries;
}

const double* GridEnvironment::goal_lengths(int subset) const {
  std::call_once(bounds_once_, [this] { table_bounds(); });
  return goal_lengths_.data() + static_cast<std::size_t>(subset) * (static_cast<std::size_t>(cells()) + 1);
}

// The planner's lower bounds (shortest_path): per subset S of the present terrains, the least
// distance inside S's terrains from each cell to the goal, by a Dijkstra backwards from the
// goal (a step from a to b is charged to b's terrain, as in the features). Once per
// environment, at its first plan: environments that are drawn and never planned (rejected
// draws of a training set) do not pay for it.
void GridEnvironment::table_bounds() const {
  const int n = cells(), p = static_cast<int>(present_.size());
  std::vector<int> bit(spec_->terrains.size(), -1);
  for (int j = 0; j < p; ++j) bit[present_[j]] = j;
  const int subsets = heuristic_subsets_ ? 1 << p : 1;
  goal_lengths_.assign(static_cast<std::size_t>(subsets) * (n + 1), 0.0);
  GridWorkspace scratch;  // the bucket queue again: lengths 0, 1 and √2, a step at most √2
  scratch.buckets.resize(GridWorkspace::kBuckets);
  const int g = index(goal_);
  for (int s = 0; s < subsets; ++s) {
    const int in = s == 0 ? (1 << p) - 1 : s;
    double* length = goal_lengths_.data() + static_cast<std::size_t>(s) * (n + 1);
    if (s == (1 << p) - 1 && s > 0) {  // all terrains: subset 0 again
      std::copy(goal_lengths_.begin(), goal_lengths_.begin() + n, length);
      continue;
    }
    std::fill(length, length + n, std::numeric_limits<double>::infinity());
    length[g] = 0;
    BucketQueue queue(scratch, GridWorkspace::kBucketsPerStep / kSqrt2, 0.0);
    queue.push(0.0, g);
    while (!queue.empty()) {
      const auto [d, v] = queue.pop();
      if (d != length[v]) continue;
      const bool charged = (in >> bit[terrain_[v]]) & 1;
      for (const Move* m = moves(v); m != moves(v) + 8; ++m) {
        if (m->to == n) continue;  // legal moves are symmetric: m->to can step into v
        const double via = d + (charged ? (m->diagonal ? kSqrt2 : 1.0) : 0.0);
        if (via < length[m->to]) length[m->to] = via, queue.push(via, m->to);
      }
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

namespace {

// The plain search (today's reference, and A*'s fallback): Dijkstra from the start until the
// goal is settled; only clear improvements (beyond the tie tolerance) relax a cell. Cells of
// exactly equal cost leave the queue in any order, which gives the same costs as one min-heap
// on (cost, cell index): settling one of them cannot improve another (a step costs more than
// 0), and their offers to a common neighbour are equal or differ by a whole step's difference
// (√2 − 1 times a step, far above the tie tolerance), so the cheaper offer wins in either
// order (tested against the heap bit for bit). A cell's waiting entries carry falling costs,
// so the first one popped is its final cost and later ones are stale; a settled cell is never
// offered less, so it is never relaxed again. Returns whether the goal was reached.
bool dijkstra(const GridEnvironment& env, GridWorkspace& ws, int source, int target, double dearest) {
  reset(ws, env.cells());
  BucketQueue queue(ws, std::min(GridWorkspace::kBucketsPerStep / dearest, 1e300), 0.0);
  ws.cost[source] = 0.0;
  ws.bar[source] = improvement_bar(0.0);
  queue.push(0.0, source);
  while (!queue.empty()) {
    const auto [d, u] = queue.pop();
    if (d != ws.cost[u]) continue;  // stale: u was reached more cheaply since
    if (u == target) return true;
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
      queue.push(offer[k], v);
    }
  }
  return false;  // walls cut the goal off
}

// A* (docs/algorithms.md, "A* that gives Dijkstra's path"): the same relaxations, popped in
// order of cost plus a lower bound on the cost still to go, until every cell that could lie
// on a shortest path, or offer one within kNearTies tie tolerances of its cost, has been
// popped. It gives Dijkstra's path whenever every comparison it makes is clear: an offer
// either equals the cost it meets within kSameCost tie tolerances (the same path cost summed
// in another order) or differs by more than kNearTies of them. Otherwise (a near-tie, which
// rounding might decide differently in the two orders) it returns kNearTie and the caller
// runs Dijkstra.
constexpr double kNearTies = 4, kSameCost = 1.0 / 16;
enum class Search { kReached, kUnreachable, kNearTie };

Search astar(const GridEnvironment& env, const Vector& theta, GridWorkspace& ws, int source, int target,
             double dearest) {
  const int n = env.cells();
  if (!(env.goal_lengths(0)[source] < std::numeric_limits<double>::infinity())) return Search::kUnreachable;
  // The bound: the cost per unit distance −θ_t of the present terrains, sorted, c1 ≤ … ≤ cp,
  // is c1 everywhere plus (c2 − c1) inside all but the cheapest terrain, and so on; a path
  // costs at least the sum over these levels of (level) × (least distance to the goal inside
  // the level's terrains). Each term is a shortest distance, so the sum is consistent:
  // it falls by at most a step's cost along a step.
  const std::vector<int>& present = env.present_terrains();
  const int p = static_cast<int>(present.size());
  double level_weight[kHeuristicTerrains];
  const double* level_length[kHeuristicTerrains];
  int levels = 0;
  if (env.heuristic_subsets()) {
    int order[kHeuristicTerrains];
    for (int j = 0; j < p; ++j) {
      order[j] = j;
      for (int i = j; i > 0 && -theta[present[order[i]]] < -theta[present[order[i - 1]]]; --i)
        std::swap(order[i], order[i - 1]);
    }
    int subset = (1 << p) - 1;
    double below = 0;
    for (int j = 0; j < p; ++j) {
      const double c = -theta[present[order[j]]];
      if (c > below) level_weight[levels] = c - below, level_length[levels++] = env.goal_lengths(subset);
      below = c;
      subset &= ~(1 << order[j]);
    }
  } else {
    double cheapest = std::numeric_limits<double>::infinity();
    for (int t : present) cheapest = std::min(cheapest, -theta[t]);
    level_weight[0] = cheapest, level_length[0] = env.goal_lengths(0), levels = 1;
  }
  ws.ahead.resize(n + 1);
  double* ahead = ws.ahead.data();
  for (int i = 0; i < n; ++i) ahead[i] = level_weight[0] * level_length[0][i];
  for (int l = 1; l < levels; ++l)
    for (int i = 0; i < n; ++i) ahead[i] += level_weight[l] * level_length[l][i];
  ahead[n] = 0;

  reset(ws, n);
  ws.near.assign(n + 1, std::numeric_limits<double>::infinity());
  ws.near[n] = -std::numeric_limits<double>::infinity();  // "no cell": never offered anything
  // Keys (cost + bound) of waiting cells exceed the least one by at most a step there and the
  // bound's fall back (a step): two dearest steps, so buckets are half as many per step.
  BucketQueue queue(ws, std::min(GridWorkspace::kBucketsPerStep / 2 / dearest, 1e300), ahead[source]);
  auto clear_bar = [](double c) { return c - kNearTies * tie_tolerance(c); };
  auto near_bar = [](double c) { return c + kNearTies * tie_tolerance(c); };
  double stop = std::numeric_limits<double>::infinity();  // keys above it cannot matter
  ws.cost[source] = 0.0;
  ws.bar[source] = clear_bar(0.0);
  ws.near[source] = near_bar(0.0);
  queue.push(ahead[source], source);
  const double* step_cost = ws.step_cost.data();
  while (!queue.empty()) {
    const auto [key, u] = queue.pop();
    if (key > stop) break;
    const double d = ws.cost[u];
    if (key != d + ahead[u]) continue;  // stale: u was reached more cheaply since
    const GridEnvironment::Move* m = env.moves(u);
    const double* near = ws.near.data();
    double offer[8];
    unsigned close = 0;  // offers that improve, tie or come near
    for (int k = 0; k < 8; ++k) {
      offer[k] = d + step_cost[m[k].cost_slot];
      close |= static_cast<unsigned>(offer[k] < near[m[k].to]) << k;
    }
    for (; close != 0; close &= close - 1) {
      const int k = std::countr_zero(close), v = m[k].to;
      const double o = offer[k];
      if (o < ws.bar[v]) {
        ws.cost[v] = o;
        ws.bar[v] = clear_bar(o);
        ws.near[v] = near_bar(o);
        if (v == target) stop = near_bar(o);
        const double key_v = o + ahead[v];
        if (key_v <= stop) queue.push(key_v, v);
      } else if (std::abs(o - ws.cost[v]) > kSameCost * tie_tolerance(ws.cost[v])) {
        return Search::kNearTie;
      }
    }
  }
  return ws.cost[target] < std::numeric_limits<double>::infinity() ? Search::kReached : Search::kUnreachable;
}

// Walks back from the goal: each cell's predecessor is its first neighbour, in the order N, NE,
// E, SE, S, SW, W, NW, that costs strictly less and reaches it at its cost (within the
// tolerance). Every predecessor on an optimal path costs less than the cell, so it was
// settled before it (a cell still waiting costs at least the goal); the neighbour that set
// the cell's cost matches exactly, so one is always found. Costs fall strictly along the
// walk, so it ends, within n cells. `checked` (after A*): a comparison that is neither a
// clear match (kSameCost) nor a clear miss (kNearTies) returns false.
bool walk_back(const GridEnvironment& env, GridWorkspace& ws, int source, int target, bool checked) {
  const int n = env.cells(), cols = env.cols();
  const double match = checked ? kSameCost : 1.0;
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
      const double gap = std::abs(ws.cost[u] + ws.step_cost[into_v + m->diagonal] - ws.cost[v]);
      if (gap <= match * tie_tolerance(ws.cost[v]))
        pred = u;
      else if (checked && gap <= kNearTies * tie_tolerance(ws.cost[v]))
        return false;
    }
    IRD_CHECK(pred >= 0, "grid plan: no predecessor on the way back from the goal");
    v = pred;
  }
  std::reverse(ws.path.begin(), ws.path.end());
  return true;
}

// Checks θ and tables the step costs in `ws`; returns the dearest step's cost.
double prepare(const GridEnvironment& env, const Vector& theta, GridWorkspace& ws) {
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
  // The cost of entering a cell of terrain t: −θ_t straight, −θ_t·√2 diagonally (slot 2t + diagonal).
  ws.step_cost.resize(2 * static_cast<std::size_t>(theta.size()));
  double dearest = 0;
  for (Eigen::Index t = 0; t < theta.size(); ++t) {
    ws.step_cost[2 * t] = -theta[t] * 1.0;
    ws.step_cost[2 * t + 1] = -theta[t] * kSqrt2;
    dearest = std::max(dearest, ws.step_cost[2 * t + 1]);
  }
  ws.path.clear();
  return dearest;
}

}  // namespace

const std::vector<Cell>& shortest_path(const GridEnvironment& env, const Vector& theta, GridWorkspace& ws) {
  const double dearest = prepare(env, theta, ws);
  const int source = env.index(env.start()), target = env.index(env.goal());
  ++ws.searches;
  const Search s = astar(env, theta, ws, source, target, dearest);
  if (s == Search::kUnreachable) return ws.path;  // empty: walls cut the goal off
  if (s == Search::kReached && walk_back(env, ws, source, target, true)) return ws.path;
  ++ws.fallbacks;  // a near-tie: Dijkstra decides, as it always did
  if (dijkstra(env, ws, source, target, dearest)) walk_back(env, ws, source, target, false);
  return ws.path;
}

const std::vector<Cell>& dijkstra_path(const GridEnvironment& env, const Vector& theta, GridWorkspace& ws) {
  const double dearest = prepare(env, theta, ws);
  const int source = env.index(env.start()), target = env.index(env.goal());
  if (dijkstra(env, ws, source, target, dearest)) walk_back(env, ws, source, target, false);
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
