// The arm's collision checks: link capsules against the scene's objects, the robot's base and
// each other. Gradients follow clearance()'s witness convention: n = (on_link − on_object)/|·|
// is the direction in which moving the link's witness point raises the clearance at unit rate.
#include "ird/arm/collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ird::arm {

namespace {

// Capsule indices (JacoKinematics::capsules()): 0..6 links 1..7, 7 the hand.
constexpr int kHand = 7;
constexpr int kLink7 = 6;

std::vector<CollisionCheck> make_checks() {
  std::vector<CollisionCheck> out;
  for (int c = 0; c < kNumCapsules; ++c)
    for (int o = 0; o < kNumObjects; ++o) out.push_back({CollisionCheck::Kind::kObject, c, o});
  // The base: link 1 stands on it and link 2 turns about joint 2 just above it; link 3 cannot
  // reach it within the joint limits (sampled: docs/arm.md, "Collision").
  for (int c = 3; c < kNumCapsules; ++c)
    if (c != kLink7) out.push_back({CollisionCheck::Kind::kBase, c, 0});
  // Self pairs: capsules that are not neighbours in the chain (i, j ≥ i + 2), the hand standing
  // for link 7 (same segment, larger radius). Pairs that cannot meet within the joint limits
  // are left out (docs/arm.md, "Collision": sampled, as MoveIt's setup assistant does).
  const int self[][2] = {{0, 4}, {0, 5}, {0, kHand}, {1, 5}, {1, kHand}, {2, kHand}};
  for (const auto& p : self) out.push_back({CollisionCheck::Kind::kSelf, p[0], p[1]});
  return out;
}

}  // namespace

const std::vector<CollisionCheck>& collision_checks() {
  static const std::vector<CollisionCheck> checks = make_checks();
  return checks;
}

std::string check_label(const CollisionCheck& c) {
  auto link = [](int capsule) {
    return capsule < kDof ? "link " + std::to_string(capsule + 1) : std::string("the hand");
  };
  static const char* objects[] = {"the table", "the vase", "the person's head", "the person's torso"};
  switch (c.kind) {
    case CollisionCheck::Kind::kObject:
      return link(c.capsule) + " and " + objects[c.other];
    case CollisionCheck::Kind::kBase:
      return link(c.capsule) + " and the robot's base";
    case CollisionCheck::Kind::kSelf:
      return link(c.capsule) + " and " + link(c.other);
  }
  return "?";
}

double base_clearance(const Vec3& a, const Vec3& b, double r, Vec3* on_link, Vec3* on_object) {
  Vec3 p, w;
  closest_points_segments(a, b, kBaseAxisBottom, kBaseAxisTop, p, w);
  if (on_link) *on_link = p;
  if (on_object) *on_object = w;
  return (p - w).norm() - r - kBaseBodyRadius;
}

double check_lower_bound(const JacoKinematics& kin, const KinematicsData& data, const Scene& scene,
                         const CollisionCheck& check) {
  // Every point of the capsule's segment lies within its half length h of the midpoint m.
  const LinkCapsule& cap = kin.capsules()[check.capsule];
  const Eigen::Isometry3d& f = data.frame[cap.frame];
  const Vec3 a = f * cap.a, b = f * cap.b, m = 0.5 * (a + b);
  const double reach = 0.5 * (b - a).norm() + cap.radius;
  switch (check.kind) {
    case CollisionCheck::Kind::kObject:
      switch (static_cast<Object>(check.other)) {
        case kTable: {  // the signed distance (1-Lipschitz): minus the depth inside
          const Vec3 q = (m - scene.table.center).cwiseAbs() - scene.table.half_extent;
          return ((q.array() > 0.0).any() ? distance(m, scene.table) : q.maxCoeff()) - reach;
        }
        case kVase:
          return distance_to_segment(m, scene.vase.a, scene.vase.b) - scene.vase.radius - reach;
        case kHead:
          return (m - scene.head.center).norm() - scene.head.radius - reach;
        case kTorso:
          return distance_to_segment(m, scene.torso.a, scene.torso.b) - scene.torso.radius - reach;
        case kNumObjects:
          break;
      }
      break;
    case CollisionCheck::Kind::kBase:
      return distance_to_segment(m, kBaseAxisBottom, kBaseAxisTop) - kBaseBodyRadius - reach;
    case CollisionCheck::Kind::kSelf: {
      const LinkCapsule& o = kin.capsules()[check.other];
      const Eigen::Isometry3d& g = data.frame[o.frame];
      const Vec3 oa = g * o.a, ob = g * o.b;
      return (m - 0.5 * (oa + ob)).norm() - reach - 0.5 * (ob - oa).norm() - o.radius;
    }
  }
  return -std::numeric_limits<double>::infinity();
}

double check_clearance(const JacoKinematics& kin, const KinematicsData& data, const Scene& scene,
                       const CollisionCheck& check, Config* gradient, PointJacobian& jacobian) {
  const LinkCapsule& cap = kin.capsules()[check.capsule];
  const Eigen::Isometry3d& f = data.frame[cap.frame];
  const Vec3 a = f * cap.a, b = f * cap.b;
  Vec3 on_link, on_other;
  double d = 0;
  switch (check.kind) {
    case CollisionCheck::Kind::kObject:
      d = clearance(a, b, cap.radius, scene, static_cast<Object>(check.other), &on_link, &on_other);
      break;
    case CollisionCheck::Kind::kBase:
      d = base_clearance(a, b, cap.radius, &on_link, &on_other);
      break;
    case CollisionCheck::Kind::kSelf: {
      const LinkCapsule& o = kin.capsules()[check.other];
      const Eigen::Isometry3d& g = data.frame[o.frame];
      closest_points_segments(a, b, g * o.a, g * o.b, on_link, on_other);
      d = (on_link - on_other).norm() - cap.radius - o.radius;
      break;
    }
  }
  if (gradient) {
    Vec3 dir = on_link - on_other;
    double len = dir.norm();
    // Degenerate witness (core contact): push up, the direction out of a table below.
    if (len < 1e-12) dir = Vec3::UnitZ(), len = 1;
    const Vec3 n = dir / len;
    kin.point_jacobian(data, cap.frame, on_link, jacobian);
    *gradient = (n.transpose() * jacobian).transpose();
    if (check.kind == CollisionCheck::Kind::kSelf) {
      // Both capsules move: the other's witness point moves the distance the other way.
      kin.point_jacobian(data, kin.capsules()[check.other].frame, on_other, jacobian);
      *gradient -= (n.transpose() * jacobian).transpose();
    }
  }
  return d;
}

double segment_clearance(const JacoKinematics& kin, const Scene& scene, const CollisionCheck& check, const Config& q0,
                         const Config& q1, int substeps, Config* g0, Config* g1) {
  KinematicsData data;
  PointJacobian jac;
  double best = std::numeric_limits<double>::infinity();
  int best_j = 0;
  for (int j = 0; j <= substeps; ++j) {
    const double s = double(j) / substeps;
    kin.forward(j == 0 ? q0 : j == substeps ? q1 : Config((1 - s) * q0 + s * q1), data);
    const double d = check_clearance(kin, data, scene, check, nullptr, jac);
    if (d < best) best = d, best_j = j;
  }
  if (g0 || g1) {
    const double s = double(best_j) / substeps;
    kin.forward(best_j == 0 ? q0 : best_j == substeps ? q1 : Config((1 - s) * q0 + s * q1), data);
    Config g;
    check_clearance(kin, data, scene, check, &g, jac);
    if (g0) *g0 = (1 - s) * g;
    if (g1) *g1 = s * g;
  }
  return best;
}

double all_checks_clearance(const JacoKinematics& kin, const Scene& scene, const Config& q, int* which) {
  KinematicsData data;
  PointJacobian jac;
  kin.forward(q, data);
  const auto& checks = collision_checks();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < checks.size(); ++k) {
    if (check_lower_bound(kin, data, scene, checks[k]) >= best) continue;  // cannot be the minimum
    const double d = check_clearance(kin, data, scene, checks[k], nullptr, jac);
    if (d < best) {
      best = d;
      if (which) *which = static_cast<int>(k);
    }
  }
  return best;
}

SweepMinimum min_swept_clearance(const JacoKinematics& kin, const Scene& scene, const std::vector<Config>& waypoints,
                                 int substeps) {
  SweepMinimum out;
  out.clearance = std::numeric_limits<double>::infinity();
  const int steps = std::max(1, substeps);
  for (std::size_t t = 0; t < waypoints.size(); ++t) {
    const bool last = t + 1 == waypoints.size();
    for (int k = 0; k < (last ? 1 : steps); ++k) {
      const double s = double(k) / steps;
      const Config q = last ? waypoints[t] : Config((1 - s) * waypoints[t] + s * waypoints[t + 1]);
      int which = 0;
      const double d = all_checks_clearance(kin, scene, q, &which);
      if (d < out.clearance) {
        out.clearance = d;
        out.segment = last ? std::max(0, static_cast<int>(t) - 1) : static_cast<int>(t);
        out.s = last ? 1.0 : s;
        out.check = which;
      }
    }
  }
  return out;
}

}  // namespace ird::arm
