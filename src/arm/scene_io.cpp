// Arm scenes: JSON reading and writing with the validity rules, position inverse kinematics for
// end-effector goals, and the random-scene generator (layout in docs/arm.md, "Scenes").
#include "ird/arm/scene_io.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "convex_search.hpp"
#include "ird/arm/collision.hpp"
#include "ird/io/json_reader.hpp"

namespace ird::arm {

namespace {

constexpr double kPi = std::numbers::pi;

// ---- Small helpers --------------------------------------------------------------------------

// Uniform double in [lo, hi) from the generator's raw bits: the same sequence on every
// standard library (std::uniform_real_distribution is implementation-defined).
double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::string fmt(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

std::string fmt(const Vec3& v) { return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]"; }

// Field of an object in the JSON format, for messages.
const char* object_field(Object o) {
  switch (o) {
    case kTable:
      return "table";
    case kVase:
      return "vase";
    case kHead:
      return "person.head";
    case kTorso:
      return "person.torso";
    case kNumObjects:
      break;
  }
  return "?";
}

const char* object_label(Object o) {
  switch (o) {
    case kTable:
      return "the table";
    case kVase:
      return "the vase";
    case kHead:
      return "the person's head";
    case kTorso:
      return "the person's torso";
    case kNumObjects:
      break;
  }
  return "?";
}

// Capsules 0..6 are links 1..7, capsule 7 the hand (kinematics.hpp).
std::string link_label(int capsule) {
  return capsule < kDof ? "link " + std::to_string(capsule + 1) : std::string("the hand");
}

json vec3_json(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json config_json(const Config& q) {
  json out = json::array();
  for (int j = 0; j < kDof; ++j) out.push_back(q[j]);
  return out;
}

// ---- The robot's base as a keep-out cylinder -------------------------------------------------

// Distance from p to the solid cylinder of radius kBaseRadius, z ∈ [0, kBaseHeight].
double base_distance(const Vec3& p) {
  const double dr = std::max(0.0, std::hypot(p.x(), p.y()) - kBaseRadius);
  const double dz = std::max({0.0, -p.z(), p.z() - kBaseHeight});
  return std::hypot(dr, dz);
}

// Distance from the segment a–b to the cylinder (convex along the segment).
double segment_base_distance(const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = detail::minimise_convex([&](double x) { return base_distance(a + x * ab); });
  return base_distance(a + t * ab);
}

// Whether the box and the open cylinder share a point: their z ranges overlap strictly and the
// box's horizontal rectangle comes strictly within kBaseRadius of the axis.
bool box_enters_base(const AlignedBox& b) {
  const Vec3 lo = b.center - b.half_extent, hi = b.center + b.half_extent;
  if (!(hi.z() > 0.0 && lo.z() < kBaseHeight)) return false;
  const double dx = std::max({0.0, lo.x(), -hi.x()}), dy = std::max({0.0, lo.y(), -hi.y()});
  return std::hypot(dx, dy) < kBaseRadius;
}

// ---- Validity rules shared by the reader and the generator ----------------------------------

// A broken rule: the field (JSON path relative to the scene) and what is wrong with it.
struct Problem {
  std::string field;
  std::string message;
};

// The first object that reaches into the robot's base.
std::optional<Problem> base_problem(const Scene& s) {
  Object bad = kNumObjects;
  if (box_enters_base(s.table))
    bad = kTable;
  else if (segment_base_distance(s.vase.a, s.vase.b) < s.vase.radius)
    bad = kVase;
  else if (base_distance(s.head.center) < s.head.radius)
    bad = kHead;
  else if (segment_base_distance(s.torso.a, s.torso.b) < s.torso.radius)
    bad = kTorso;
  if (bad == kNumObjects) return std::nullopt;
  std::ostringstream os;
  os << "reaches into the robot's base (a keep-out cylinder of radius " << kBaseRadius
     << " m around the base's z axis, from z = 0 to z = " << kBaseHeight << " m)";
  return Problem{object_field(bad), os.str()};
}

// A configuration outside the joint limits or in collision with an object.
std::optional<Problem> config_problem(const JacoKinematics& kin, const Scene& s, const Config& q,
                                      const std::string& field) {
  // Joint limits first: a collision check of an impossible configuration means little.
  const JointLimits& lim = kin.limits();
  for (int j = 0; j < kDof; ++j)
    if (q[j] < lim.lower[j] || q[j] > lim.upper[j])
      return Problem{field + "[" + std::to_string(j) + "]", "joint " + std::to_string(j + 1) + " at " + fmt(q[j]) +
                                                                " rad is outside its limits [" + fmt(lim.lower[j]) +
                                                                ", " + fmt(lim.upper[j]) + "] rad"};
  // Then every link capsule against every object.
  // Then every collision check: links against objects, the robot's base and each other.
  int which = 0;
  const double c = all_checks_clearance(kin, s, q, &which);
  if (c < 0.0) {
    const CollisionCheck& k = collision_checks()[which];
    const std::string what = k.kind == CollisionCheck::Kind::kObject ? link_label(k.capsule) + " collides with " +
                                                                           object_label(static_cast<Object>(k.other))
                                                                     : check_label(k) + " collide";
    return Problem{field, what + " (clearance " + fmt(c) + " m)"};
  }
  return std::nullopt;
}

// ---- Reading --------------------------------------------------------------------------------

Vec3 read_vec3(const json& j, const std::string& where) {
  const Vector v = require_vector(j, where, 3);
  return Vec3(v[0], v[1], v[2]);
}

double positive(double x, const std::string& where) {
  if (!(x > 0.0)) throw InputError(where + ": expected a positive number, got " + fmt(x));
  return x;
}

Vec3 read_positive_vec3(const json& j, const std::string& where) {
  const Vec3 v = read_vec3(j, where);
  for (int i = 0; i < 3; ++i) positive(v[i], where + "[" + std::to_string(i) + "]");
  return v;
}

Config read_config(const json& j, const std::string& where) {
  const Vector v = require_vector(j, where, kDof);
  return Config(v);
}

// ---- Inverse kinematics ---------------------------------------------------------------------

// Damped least squares on the end effector's position from q (clamped to the limits after
// every step); leaves the final configuration in q and returns its distance to the target.
double damped_least_squares(const JacoKinematics& kin, const Vec3& target, Config& q) {
  constexpr int kMaxIterations = 300;
  constexpr int kMaxStall = 30;         // iterations without progress before giving up
  constexpr double kDamping2 = 1e-4;    // λ² with λ = 0.01 m
  constexpr double kMaxTaskStep = 0.1;  // m of position error corrected per step
  constexpr double kDone = 1e-7;        // m
  const JointLimits& lim = kin.limits();
  KinematicsData data;
  PointJacobian jac;
  q = q.cwiseMax(lim.lower).cwiseMin(lim.upper);
  double best = std::numeric_limits<double>::infinity();
  int stall = 0;
  for (int it = 0; it < kMaxIterations; ++it) {
    // Error at the current configuration; stop when reached or stuck (e.g. at a limit).
    kin.forward(q, data);
    const Vec3 ee = data.frame[kEndEffector].translation();
    Vec3 e = target - ee;
    const double err = e.norm();
    if (err < kDone) return err;
    if (err < best - 1e-9) {
      best = err;
      stall = 0;
    } else if (++stall > kMaxStall) {
      break;
    }
    // Step Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e on a capped error, then back inside the limits.
    if (err > kMaxTaskStep) e *= kMaxTaskStep / err;
    kin.point_jacobian(data, kEndEffector, ee, jac);
    const Eigen::Matrix3d a = jac * jac.transpose() + kDamping2 * Eigen::Matrix3d::Identity();
    const Config dq = jac.transpose() * a.ldlt().solve(e);
    q = (q + dq).cwiseMax(lim.lower).cwiseMin(lim.upper);
  }
  kin.forward(q, data);
  return (target - data.frame[kEndEffector].translation()).norm();
}

// ---- Random scenes --------------------------------------------------------------------------

constexpr double kTableHeight = 0.75;  // m, table top to floor

// Whether the horizontal position of p lies inside the table's footprint shrunk by `margin`.
bool over_table(const AlignedBox& table, const Vec3& p, double margin) {
  return std::abs(p.x() - table.center.x()) <= table.half_extent.x() - margin &&
         std::abs(p.y() - table.center.y()) <= table.half_extent.y() - margin;
}

}  // namespace

double configuration_clearance(const JacoKinematics& kin, const Scene& scene, const Config& q, int* link,
                               Object* object) {
  KinematicsData data;
  kin.forward(q, data);
  double best = std::numeric_limits<double>::infinity();
  int best_link = 0;
  Object best_object = kTable;
  // Every link capsule in the world against every object.
  for (int i = 0; i < kNumCapsules; ++i) {
    const LinkCapsule& c = kin.capsules()[i];
    const Vec3 a = data.frame[c.frame] * c.a, b = data.frame[c.frame] * c.b;
    for (int o = 0; o < kNumObjects; ++o) {
      const double d = clearance(a, b, c.radius, scene, static_cast<Object>(o), nullptr, nullptr);
      if (d < best) {
        best = d;
        best_link = i;
        best_object = static_cast<Object>(o);
      }
    }
  }
  if (link) *link = best_link;
  if (object) *object = best_object;
  return best;
}

std::optional<Config> solve_position_ik(const JacoKinematics& kin, const Scene& scene, const Vec3& target,
                                        const Config& reference, double tolerance, double min_clearance) {
  constexpr int kSeeds = 24;
  constexpr std::uint64_t kSeedOfSeeds = 0x1D5EED;
  const JointLimits& lim = kin.limits();
  Rng seeds(kSeedOfSeeds);  // fixed: the same seeds on every call
  std::optional<Config> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= kSeeds; ++k) {
    // Seed 0 is the reference; the others are uniform within the limits (±π for the
    // continuous joints, which covers every angle).
    Config q = reference;
    if (k > 0)
      for (int j = 0; j < kDof; ++j) {
        const bool continuous = lim.upper[j] - lim.lower[j] > 2 * kPi;
        q[j] = continuous ? uniform(seeds, -kPi, kPi) : uniform(seeds, lim.lower[j], lim.upper[j]);
      }
    // Accept a converged, collision-free solution; keep the one nearest the reference.
    if (damped_least_squares(kin, target, q) > tolerance) continue;
    if (all_checks_clearance(kin, scene, q) < min_clearance) continue;
    const double d = (q - reference).norm();
    if (d < best_distance) {
      best_distance = d;
      best = q;
    }
  }
  return best;
}

Scene parse_scene(const json& j, const std::string& where, const JacoKinematics& kin) {
  ObjectReader r(j, where);
  Scene s;
  s.name = r.string("name");

  // The table: an axis-aligned box.
  {
    ObjectReader t(r.required("table"), r.path("table"));
    s.table.center = read_vec3(t.required("center"), t.path("center"));
    s.table.half_extent = read_positive_vec3(t.required("half_extent"), t.path("half_extent"));
    t.finish();
  }

  // The vase: a vertical capsule whose surface spans base.z .. base.z + height.
  {
    ObjectReader v(r.required("vase"), r.path("vase"));
    const Vec3 base = read_vec3(v.required("base"), v.path("base"));
    const double height = positive(v.number("height"), v.path("height"));
    const double radius = positive(v.number("radius"), v.path("radius"));
    v.finish();
    if (height < 2.0 * radius)
      throw InputError(v.path("height") + ": expected at least twice the radius (" + fmt(2.0 * radius) + " m), got " +
                       fmt(height));
    s.vase = Capsule{base + Vec3(0, 0, radius), base + Vec3(0, 0, height - radius), radius};
  }

  // The person: a head sphere and a torso capsule.
  {
    ObjectReader p(r.required("person"), r.path("person"));
    ObjectReader h(p.required("head"), p.path("head"));
    s.head.center = read_vec3(h.required("center"), h.path("center"));
    s.head.radius = positive(h.number("radius"), h.path("radius"));
    h.finish();
    ObjectReader t(p.required("torso"), p.path("torso"));
    s.torso.a = read_vec3(t.required("base"), t.path("base"));
    s.torso.b = read_vec3(t.required("top"), t.path("top"));
    s.torso.radius = positive(t.number("radius"), t.path("radius"));
    t.finish();
    p.finish();
  }

  // The task: joint angles, the goal possibly as an end-effector position (solved below).
  s.start = read_config(r.required("start"), r.path("start"));
  const json& goal = r.required("goal");
  std::optional<Vec3> goal_target;
  if (goal.is_object()) {
    ObjectReader g(goal, r.path("goal"));
    goal_target = read_vec3(g.required("end_effector"), g.path("end_effector"));
    g.finish();
  } else if (goal.is_array()) {
    s.goal = read_config(goal, r.path("goal"));
  } else {
    throw InputError(r.path("goal") + ": expected " + std::to_string(kDof) +
                     " joint angles or {\"end_effector\": [x, y, z]}, got " + goal.dump());
  }
  r.finish();

  // Rules across fields: the base is clear, the start is valid, the goal reachable and valid.
  if (auto p = base_problem(s)) throw InputError(r.path(p->field) + ": " + p->message);
  if (auto p = config_problem(kin, s, s.start, "start")) throw InputError(r.path(p->field) + ": " + p->message);
  if (goal_target) {
    auto q = solve_position_ik(kin, s, *goal_target, s.start, 1e-3, 0.0);
    if (!q)
      throw InputError(r.path("goal.end_effector") + ": inverse kinematics found no configuration within the joint " +
                       "limits that places the end effector within 1 mm of " + fmt(*goal_target) +
                       " m without collision");
    s.goal = *q;
  }
  if (auto p = config_problem(kin, s, s.goal, "goal")) throw InputError(r.path(p->field) + ": " + p->message);
  return s;
}

json scene_json(const Scene& s) {
  // The vase's capsule back to base point and overall height.
  const Vec3 vase_base = s.vase.a - Vec3(0, 0, s.vase.radius);
  const double vase_height = (s.vase.b - s.vase.a).norm() + 2.0 * s.vase.radius;
  return {{"name", s.name},
          {"table", {{"center", vec3_json(s.table.center)}, {"half_extent", vec3_json(s.table.half_extent)}}},
          {"vase", {{"base", vec3_json(vase_base)}, {"height", vase_height}, {"radius", s.vase.radius}}},
          {"person",
           {{"head", {{"center", vec3_json(s.head.center)}, {"radius", s.head.radius}}},
            {"torso", {{"base", vec3_json(s.torso.a)}, {"top", vec3_json(s.torso.b)}, {"radius", s.torso.radius}}}}},
          {"start", config_json(s.start)},
          {"goal", config_json(s.goal)}};
}

Scene random_scene(Rng& rng, const std::string& name, const JacoKinematics& kin) {
  constexpr int kLayouts = 300;        // table, person and vase placements tried
  constexpr int kTasks = 10;           // start/goal positions tried per layout
  constexpr double kClearance = 0.05;  // m: start and goal clearance (above the planner's margin)
  Config upright = Config::Zero();     // joints 2, 4, 6 at π: the arm points straight up
  upright[1] = upright[3] = upright[5] = kPi;

  for (int layout = 0; layout < kLayouts; ++layout) {
    Scene s;
    s.name = name;
    // Table: top just below the base plane, 0.75 m tall, reaching 0.2–0.3 m behind the
    // robot, 0.7–0.9 m in front and 0.6–0.9 m to each side.
    const double z_top = uniform(rng, -0.05, 0.0);
    double x0 = -uniform(rng, 0.2, 0.3), x1 = uniform(rng, 0.7, 0.9);
    double y0 = -uniform(rng, 0.6, 0.9), y1 = uniform(rng, 0.6, 0.9);

    // Person: standing 0.6–1.0 m from the base, in front of or beside the robot, of a height
    // scaled by 0.92–1.08 (hips 0.9 m, shoulders 1.4 m, head centre 1.62 m above the floor).
    const double dist = uniform(rng, 0.6, 1.0), azimuth = uniform(rng, -kPi / 2, kPi / 2);
    const double scale = uniform(rng, 0.92, 1.08);
    const double torso_radius = uniform(rng, 0.13, 0.17), head_radius = uniform(rng, 0.09, 0.11);
    const Vec3 feet(dist * std::cos(azimuth), dist * std::sin(azimuth), z_top - kTableHeight);
    s.torso = Capsule{feet + Vec3(0, 0, 0.9 * scale), feet + Vec3(0, 0, 1.4 * scale), torso_radius};
    s.head = Sphere{feet + Vec3(0, 0, 1.62 * scale), head_radius};

    // The table's edge facing the person stops 5 cm short of the torso.
    const double gap = torso_radius + 0.05;
    if (std::abs(feet.x()) >= std::abs(feet.y()))
      x1 = std::min(x1, feet.x() - gap);
    else if (feet.y() > 0)
      y1 = std::min(y1, feet.y() - gap);
    else
      y0 = std::max(y0, feet.y() + gap);
    s.table.center = Vec3((x0 + x1) / 2, (y0 + y1) / 2, z_top - kTableHeight / 2);
    s.table.half_extent = Vec3((x1 - x0) / 2, (y1 - y0) / 2, kTableHeight / 2);

    // Vase: 4–7 cm radius, 20–35 cm tall, on the table 0.35–0.6 m from the base.
    const double vase_radius = uniform(rng, 0.04, 0.07), vase_height = uniform(rng, 0.2, 0.35);
    const double vase_dist = uniform(rng, 0.35, 0.6), vase_azimuth = uniform(rng, -kPi / 2, kPi / 2);
    const Vec3 vase_base(vase_dist * std::cos(vase_azimuth), vase_dist * std::sin(vase_azimuth), z_top);
    if (!over_table(s.table, vase_base, vase_radius + 0.03)) continue;
    s.vase =
        Capsule{vase_base + Vec3(0, 0, vase_radius), vase_base + Vec3(0, 0, vase_height - vase_radius), vase_radius};
    if (base_problem(s)) continue;

    for (int task = 0; task < kTasks; ++task) {
      // Task: carry something 0.4–0.7 m across the table past the vase, 10–30 cm above the
      // table, the path passing within 8 cm of the vase's axis on each side.
      // One draw per declaration: the order in which the operands of one expression are
      // evaluated is unspecified, and g++ and clang differ, so the scenes did (in the order
      // g++ used, so its scenes are unchanged).
      const double heading = uniform(rng, 0.0, kPi), length = uniform(rng, 0.4, 0.7);
      const double from_height = uniform(rng, 0.1, 0.3), from_side = uniform(rng, -0.08, 0.08);
      const double to_height = uniform(rng, 0.1, 0.3), to_side = uniform(rng, -0.08, 0.08);
      const Vec3 along(std::cos(heading), std::sin(heading), 0), across(-along.y(), along.x(), 0);
      const Vec3 from = vase_base + 0.5 * length * along + from_side * across + Vec3(0, 0, from_height);
      const Vec3 to = vase_base - 0.5 * length * along + to_side * across + Vec3(0, 0, to_height);
      // Both ends over the table, off the base and within reach.
      auto placeable = [&](const Vec3& p) {
        const double horizontal = std::hypot(p.x(), p.y());
        return over_table(s.table, p, 0.05) && horizontal >= 0.25 && horizontal <= 0.8;
      };
      if (!placeable(from) || !placeable(to) || (from - to).norm() < 0.4) continue;

      // Start nearest to the upright arm, goal nearest to the start, both 5 cm clear.
      const auto start = solve_position_ik(kin, s, from, upright, 1e-3, kClearance);
      if (!start) continue;
      const auto goal = solve_position_ik(kin, s, to, *start, 1e-3, kClearance);
      if (!goal) continue;
      s.start = *start;
      s.goal = *goal;
      return s;
    }
  }
  throw InputError("random_scene '" + name + "': no valid scene found in " + std::to_string(kLayouts) + " layouts");
}

}  // namespace ird::arm
