// Scene geometry against brute-force sampling, the witness points' consistency, inverse
// kinematics and the random-scene generator (the JSON reader: scene_io_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ird/arm/scene.hpp"
#include "ird/arm/scene_io.hpp"
#include "ird/io/json_reader.hpp"

namespace ird::arm {
namespace {

// ---- Helpers ---------------------------------------------------------------------------------

double unit(Rng& rng) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng); }
double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * unit(rng); }
Vec3 uniform_vec(Rng& rng, double lo, double hi) {
  return Vec3(uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi));
}

AlignedBox random_box(Rng& rng) { return AlignedBox{uniform_vec(rng, -0.3, 0.3), uniform_vec(rng, 0.05, 0.4)}; }

// Points spread over the box's surface: an n × n grid on each of the six faces.
std::vector<Vec3> box_surface(const AlignedBox& b, int n) {
  std::vector<Vec3> pts;
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0})
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) {
          Vec3 p;
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          p[axis] = b.center[axis] + side * b.half_extent[axis];
          p[u] = b.center[u] + b.half_extent[u] * (2.0 * i / (n - 1) - 1.0);
          p[v] = b.center[v] + b.half_extent[v] * (2.0 * k / (n - 1) - 1.0);
          pts.push_back(p);
        }
  return pts;
}

bool inside(const Vec3& p, const AlignedBox& b) {
  return ((p - b.center).cwiseAbs() - b.half_extent).maxCoeff() <= 0.0;
}

// Signed distance to a box in closed form (checked against sampling in BoxSignedDistance).
double box_signed(const Vec3& p, const AlignedBox& b) {
  const Vec3 q = (p - b.center).cwiseAbs() - b.half_extent;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Brute-force signed distance to a box: ± the distance to the nearest surface sample.
double box_signed_sampled(const Vec3& p, const std::vector<Vec3>& surface, const AlignedBox& b) {
  double d = std::numeric_limits<double>::infinity();
  for (const Vec3& s : surface) d = std::min(d, (p - s).norm());
  return inside(p, b) ? -d : d;
}

std::vector<Vec3> segment_samples(const Vec3& a, const Vec3& b, int n) {
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) pts.push_back(a + (b - a) * (static_cast<double>(i) / (n - 1)));
  return pts;
}

// A scene whose objects are the given primitives (start/goal unused by clearance).
Scene scene_with(const AlignedBox& table, const Capsule& vase, const Sphere& head, const Capsule& torso) {
  Scene s;
  s.name = "t";
  s.table = table;
  s.vase = vase;
  s.head = head;
  s.torso = torso;
  s.start.setZero();
  s.goal.setZero();
  return s;
}

Scene random_objects(Rng& rng) {
  return scene_with(random_box(rng),
                    Capsule{uniform_vec(rng, -0.3, 0.3), uniform_vec(rng, -0.3, 0.3), uniform(rng, 0.03, 0.15)},
                    Sphere{uniform_vec(rng, -0.3, 0.3), uniform(rng, 0.05, 0.2)},
                    Capsule{uniform_vec(rng, -0.3, 0.3), uniform_vec(rng, -0.3, 0.3), uniform(rng, 0.05, 0.2)});
}

// ---- Point distances -------------------------------------------------------------------------

TEST(SceneDistance, PointToSegmentMatchesSampling) {
  Rng rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 a = uniform_vec(rng, -1, 1), b = uniform_vec(rng, -1, 1), p = uniform_vec(rng, -1, 1);
    Vec3 nearest;
    const double d = distance_to_segment(p, a, b, &nearest);
    double brute = std::numeric_limits<double>::infinity();
    for (const Vec3& s : segment_samples(a, b, 20001)) brute = std::min(brute, (p - s).norm());
    EXPECT_LE(d, brute + 1e-12);
    EXPECT_NEAR(d, brute, 1e-4);
    EXPECT_NEAR((p - nearest).norm(), d, 1e-12);
    EXPECT_NEAR(distance_to_segment(nearest, a, b), 0.0, 1e-12);  // the witness is on the segment
  }
  // A degenerate segment is a point.
  EXPECT_DOUBLE_EQ(distance_to_segment(Vec3(1, 2, 2), Vec3::Zero(), Vec3::Zero()), 3.0);
}

TEST(SceneDistance, PointToBoxMatchesSampling) {
  Rng rng(2);
  for (int trial = 0; trial < 60; ++trial) {
    const AlignedBox box = random_box(rng);
    const std::vector<Vec3> surface = box_surface(box, 101);
    const double spacing = 2.0 * box.half_extent.maxCoeff() / 100.0;
    for (int k = 0; k < 5; ++k) {
      const Vec3 p = uniform_vec(rng, -0.8, 0.8);
      Vec3 nearest;
      const double d = distance(p, box, &nearest);
      const double brute = box_signed_sampled(p, surface, box);
      if (inside(p, box)) {
        EXPECT_EQ(d, 0.0);
        EXPECT_EQ(nearest, p);
      } else {
        EXPECT_LE(d, brute + 1e-12);
        EXPECT_NEAR(d, brute, spacing);
        EXPECT_NEAR((p - nearest).norm(), d, 1e-12);
        EXPECT_EQ(distance(nearest, box), 0.0);
      }
      // The closed form used below for segments agrees with sampling, inside too.
      EXPECT_NEAR(box_signed(p, box), brute, spacing);
    }
  }
}

TEST(SceneDistance, PointToCapsuleSurfaceMatchesSampling) {
  Rng rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const Capsule c{uniform_vec(rng, -0.5, 0.5), uniform_vec(rng, -0.5, 0.5), uniform(rng, 0.02, 0.3)};
    const Vec3 p = uniform_vec(rng, -1, 1);
    Vec3 nearest;
    const double d = distance(p, c, &nearest);
    // The capsule as a union of spheres along its axis.
    double brute = std::numeric_limits<double>::infinity();
    for (const Vec3& s : segment_samples(c.a, c.b, 20001)) brute = std::min(brute, (p - s).norm() - c.radius);
    brute = std::max(brute, 0.0);
    EXPECT_GE(d, 0.0);
    EXPECT_LE(d, brute + 1e-12);
    EXPECT_NEAR(d, brute, 1e-4);
    EXPECT_NEAR((p - nearest).norm(), d, 1e-12);
    EXPECT_NEAR(distance(nearest, c), 0.0, 1e-12);
  }
}

// ---- Link clearances -------------------------------------------------------------------------

// Brute force over samples of the link's segment (and the object's axis): the surface-to-
// surface distance, negative on overlap.
double brute_clearance(const Vec3& a, const Vec3& b, double r, const Scene& s, Object o) {
  const std::vector<Vec3> link = segment_samples(a, b, o == kTable ? 4001 : 1501);
  double best = std::numeric_limits<double>::infinity();
  if (o == kTable) {
    for (const Vec3& p : link) best = std::min(best, box_signed(p, s.table));
    return best - r;
  }
  if (o == kHead) {
    for (const Vec3& p : link) best = std::min(best, (p - s.head.center).norm());
    return best - r - s.head.radius;
  }
  const Capsule& c = o == kVase ? s.vase : s.torso;
  for (const Vec3& q : segment_samples(c.a, c.b, 1501))
    for (const Vec3& p : link) best = std::min(best, (p - q).squaredNorm());
  return std::sqrt(best) - r - c.radius;
}

TEST(SceneClearance, MatchesBruteForceWithConsistentWitnesses) {
  Rng rng(4);
  int overlaps = 0, separated = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Scene s = random_objects(rng);
    const Vec3 a = uniform_vec(rng, -0.6, 0.6), b = uniform_vec(rng, -0.6, 0.6);
    const double r = uniform(rng, 0.02, 0.08);
    for (int o = 0; o < kNumObjects; ++o) {
      const Object obj = static_cast<Object>(o);
      Vec3 on_link, on_object;
      const double c = clearance(a, b, r, s, obj, &on_link, &on_object);
      const double brute = brute_clearance(a, b, r, s, obj);
      // Sampling can only overestimate the minimum, by at most about a sample spacing.
      EXPECT_LE(c, brute + 1e-9) << "object " << o;
      EXPECT_NEAR(c, brute, 1e-3) << "object " << o;
      (c < 0 ? overlaps : separated)++;

      // Witnesses: on the link's segment; |on_link − on_object| minus the radii is the clearance.
      EXPECT_NEAR(distance_to_segment(on_link, a, b), 0.0, 1e-12);
      const double gap = (on_link - on_object).norm();
      switch (obj) {
        case kTable:
          EXPECT_NEAR(std::abs(box_signed(on_link, s.table)), gap, 1e-12);
          EXPECT_NEAR((box_signed(on_link, s.table) < 0 ? -gap : gap) - r, c, 1e-12);
          break;
        case kHead:
          EXPECT_EQ(on_object, s.head.center);
          EXPECT_NEAR(gap - r - s.head.radius, c, 1e-12);
          break;
        case kVase:
        case kTorso: {
          const Capsule& cap = obj == kVase ? s.vase : s.torso;
          EXPECT_NEAR(distance_to_segment(on_object, cap.a, cap.b), 0.0, 1e-12);
          EXPECT_NEAR(gap - r - cap.radius, c, 1e-12);
          break;
        }
        case kNumObjects:
          break;
      }

      // n = (on_link − on_object)/|·| is the direction that increases the clearance at unit
      // rate: translating the segment by ±δn changes it by ±δ. (Deep inside the table the
      // clearance is not differentiable where two faces are equally near; shallow
      // penetrations are checked in SignsAndSpecialCases.)
      const bool smooth = obj != kTable || box_signed(on_link, s.table) > 0.0;
      if (gap > 1e-6 && smooth) {
        const Vec3 n = (on_link - on_object) / gap;
        const double delta = 1e-5;
        const double up = clearance(a + delta * n, b + delta * n, r, s, obj, nullptr, nullptr);
        const double down = clearance(a - delta * n, b - delta * n, r, s, obj, nullptr, nullptr);
        EXPECT_NEAR((up - down) / (2 * delta), 1.0, 1e-4) << "object " << o;
      }
    }
  }
  // The random cases exercise both signs.
  EXPECT_GT(overlaps, 10);
  EXPECT_GT(separated, 10);
}

TEST(SceneClearance, SignsAndSpecialCases) {
  const Scene s = scene_with(AlignedBox{Vec3(0, 0, -0.5), Vec3(1, 1, 0.5)},    // top at z = 0
                             Capsule{Vec3(0, 0, 0.1), Vec3(0, 0, 0.4), 0.05},  // vertical
                             Sphere{Vec3(1, 0, 1), 0.1}, Capsule{Vec3(-1, 0, 0.2), Vec3(-1, 0, 0.8), 0.15});
  // Horizontal link 0.3 above the table: clearance 0.3 − r, witness straight below.
  Vec3 on_link, on_object;
  EXPECT_NEAR(clearance(Vec3(-0.2, 0.5, 0.3), Vec3(0.2, 0.5, 0.3), 0.05, s, kTable, &on_link, &on_object), 0.25, 1e-9);
  EXPECT_NEAR(on_object.z(), 0.0, 1e-12);
  EXPECT_NEAR((on_link - on_object).normalized().z(), 1.0, 1e-12);
  // A link dipping 0.1 into the table: clearance −0.1 − r; the direction still points up.
  EXPECT_NEAR(clearance(Vec3(0.3, 0.5, 0.2), Vec3(0.3, 0.5, -0.1), 0.05, s, kTable, &on_link, &on_object), -0.15, 1e-9);
  EXPECT_NEAR(on_link.z(), -0.1, 1e-9);
  EXPECT_NEAR((on_link - on_object).normalized().z(), 1.0, 1e-9);
  // ... and lifting the link by δ raises the clearance by δ.
  EXPECT_NEAR(clearance(Vec3(0.3, 0.5, 0.21), Vec3(0.3, 0.5, -0.09), 0.05, s, kTable, nullptr, nullptr), -0.14, 1e-9);
  // A tilted link entering through the table's side face near its top edge: the side is the
  // nearest face of its deepest point.
  const double side = clearance(Vec3(1.2, 0.0, -0.3), Vec3(0.95, 0.0, -0.35), 0.05, s, kTable, &on_link, &on_object);
  EXPECT_NEAR(side, -0.05 - 0.05, 1e-9);
  EXPECT_NEAR((on_link - on_object).normalized().x(), 1.0, 1e-9);
  // A link parallel to the vase's axis, 0.2 from it: 0.2 − 0.05 − r.
  EXPECT_NEAR(clearance(Vec3(0.2, 0, 0.0), Vec3(0.2, 0, 0.6), 0.03, s, kVase, nullptr, nullptr), 0.12, 1e-12);
  // Crossing the vase's axis: fully overlapping, −(r + 0.05).
  EXPECT_NEAR(clearance(Vec3(-0.3, 0, 0.2), Vec3(0.3, 0, 0.2), 0.03, s, kVase, nullptr, nullptr), -0.08, 1e-12);
  // A point-like link (zero length) near the head.
  EXPECT_NEAR(clearance(Vec3(1, 0, 1.5), Vec3(1, 0, 1.5), 0.05, s, kHead, nullptr, nullptr), 0.35, 1e-12);
  // Beyond the torso's top cap: the distance to the end of its axis.
  EXPECT_NEAR(clearance(Vec3(-1, 0, 1.3), Vec3(-1, 0.4, 1.3), 0.05, s, kTorso, nullptr, nullptr), 0.3, 1e-12);
}

// ---- Inverse kinematics and random scenes ----------------------------------------------------

TEST(SceneIk, ReachesTargetsWithinOneMillimetre) {
  const JacoKinematics kin;
  int solved = 0, total = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng(seed);
    const Scene s = random_scene(rng, "ik", kin);
    // Targets above the table within reach, from the scene's start.
    for (int k = 0; k < 10; ++k) {
      const Vec3 target(uniform(rng, 0.2, 0.6), uniform(rng, -0.5, 0.5), s.table.top() + uniform(rng, 0.15, 0.5));
      ++total;
      const auto q = solve_position_ik(kin, s, target, s.start);
      if (!q) continue;
      ++solved;
      KinematicsData data;
      kin.forward(*q, data);
      EXPECT_LT((data.frame[kEndEffector].translation() - target).norm(), 1e-3);
      EXPECT_TRUE((q->array() >= kin.limits().lower.array()).all());
      EXPECT_TRUE((q->array() <= kin.limits().upper.array()).all());
      EXPECT_GE(configuration_clearance(kin, s, *q), 0.0);
    }
  }
  // Most such targets are reachable without collision (the person or vase blocks a few).
  EXPECT_GE(solved, total * 8 / 10) << solved << " of " << total;
}

TEST(SceneRandom, SeededAndDeterministic) {
  const JacoKinematics kin;
  Rng a(42), b(42), c(43);
  const json ja = scene_json(random_scene(a, "r", kin));
  EXPECT_EQ(ja.dump(), scene_json(random_scene(b, "r", kin)).dump());
  EXPECT_NE(ja.dump(), scene_json(random_scene(c, "r", kin)).dump());
  // Drawing a second scene continues the same stream.
  EXPECT_EQ(scene_json(random_scene(a, "s", kin)).dump(), scene_json(random_scene(b, "s", kin)).dump());
}

TEST(SceneRandom, ScenesAreValidAndFollowTheLayout) {
  const JacoKinematics kin;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Rng rng(seed);
    const Scene s = random_scene(rng, "random-" + std::to_string(seed), kin);
    SCOPED_TRACE(s.name);
    // Valid by the reader's rules.
    EXPECT_NO_THROW(parse_scene(scene_json(s), "random", kin));
    // Start and goal 5 cm clear, end effectors over the table and at least 0.4 m apart.
    EXPECT_GE(configuration_clearance(kin, s, s.start), 0.05);
    EXPECT_GE(configuration_clearance(kin, s, s.goal), 0.05);
    KinematicsData data;
    kin.forward(s.start, data);
    const Vec3 from = data.frame[kEndEffector].translation();
    kin.forward(s.goal, data);
    const Vec3 to = data.frame[kEndEffector].translation();
    for (const Vec3& p : {from, to}) {
      EXPECT_GT(p.z(), s.table.top());
      EXPECT_LE(std::abs(p.x() - s.table.center.x()), s.table.half_extent.x());
      EXPECT_LE(std::abs(p.y() - s.table.center.y()), s.table.half_extent.y());
    }
    EXPECT_GE((from - to).norm(), 0.4);
    // Table top within 5 cm below the base plane; vase standing on it.
    EXPECT_LE(s.table.top(), 0.0);
    EXPECT_GE(s.table.top(), -0.05);
    EXPECT_NEAR(s.vase.a.z() - s.vase.radius, s.table.top(), 1e-12);
    // The person 0.6–1.0 m away, the torso outside the table's footprint.
    const double d = std::hypot(s.torso.a.x(), s.torso.a.y());
    EXPECT_GE(d, 0.6);
    EXPECT_LE(d, 1.0);
    const Vec3 rel = (s.torso.a - s.table.center).cwiseAbs() - s.table.half_extent;
    EXPECT_GT(std::max(rel.x(), rel.y()), s.torso.radius);
  }
}

}  // namespace
}  // namespace ird::arm
