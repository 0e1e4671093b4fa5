// The arm's collision checks (objects, base, self) and the planner's continuous collision
// constraints: gradients against finite differences, distances against brute force, and plans
// checked densely between waypoints.
#include "ird/arm/collision.hpp"

#include <gtest/gtest.h>

#include "ird/arm/arm_domain.hpp"
#include "ird/arm/planner.hpp"
#include "ird/arm/scene_io.hpp"
#include "ird/config.hpp"
#include "ird/io/world_file.hpp"
#include "support/sanitized.hpp"

namespace ird::arm {
namespace {

Config random_config(const JacoKinematics& kin, Rng& rng) {
  Config q;
  for (int j = 0; j < kDof; ++j) {
    std::uniform_real_distribution<double> u(kin.limits().lower[j], kin.limits().upper[j]);
    q[j] = u(rng);
  }
  return q;
}

// Smallest clearance of a check along a joint-space segment, brute force at many sub-steps.
double brute_segment(const JacoKinematics& kin, const Scene& s, const CollisionCheck& c, const Config& q0,
                     const Config& q1, int steps) {
  KinematicsData d;
  PointJacobian j;
  double best = INFINITY;
  for (int k = 0; k <= steps; ++k) {
    const double t = double(k) / steps;
    kin.forward((1 - t) * q0 + t * q1, d);
    best = std::min(best, check_clearance(kin, d, s, c, nullptr, j));
  }
  return best;
}

TEST(Collision, ChecksCoverObjectsBaseAndNonAdjacentLinks) {
  const auto& checks = collision_checks();
  int objects = 0, base = 0, self = 0;
  for (std::size_t k = 0; k < checks.size(); ++k) {
    const CollisionCheck& c = checks[k];
    if (c.kind == CollisionCheck::Kind::kObject) {
      ++objects;
      EXPECT_LT(static_cast<int>(k), kNumObjectChecks);
    }
    if (c.kind == CollisionCheck::Kind::kBase) ++base;
    if (c.kind == CollisionCheck::Kind::kSelf) {
      ++self;
      // Never neighbours in the chain (link 7 and the hand share a frame).
      const JacoKinematics kin;
      EXPECT_GE(kin.capsules()[c.other].frame - kin.capsules()[c.capsule].frame, 2) << check_label(c);
    }
  }
  EXPECT_EQ(objects, kNumObjectChecks);
  EXPECT_EQ(base, 4);  // links 4, 5, 6 and the hand
  EXPECT_EQ(self, 6);
  EXPECT_EQ(check_label(checks.back()), "link 3 and the hand");
}

TEST(Collision, GradientsMatchFiniteDifferences) {
  // Every check (objects, base, self) at random configurations of random scenes, where the
  // pair is within 0.3 m (so the gradient matters) and its witness is not degenerate.
  JacoKinematics kin;
  Rng rng(11);
  const auto& checks = collision_checks();
  std::vector<int> tested(3, 0);
  KinematicsData d;
  PointJacobian jac;
  for (int trial = 0; trial < 400; ++trial) {
    Scene s = random_scene(rng, "g", kin);
    const Config q = random_config(kin, rng);
    kin.forward(q, d);
    for (const CollisionCheck& c : checks) {
      Config g;
      const double v = check_clearance(kin, d, s, c, &g, jac);
      if (v > 0.3 || v < -0.02) continue;
      Config fd;
      const double h = 1e-6;
      bool smooth = true;
      for (int j = 0; j < kDof; ++j) {
        KinematicsData dp, dm;
        Config qp = q, qm = q;
        qp[j] += h, qm[j] -= h;
        kin.forward(qp, dp), kin.forward(qm, dm);
        const double up = check_clearance(kin, dp, s, c, nullptr, jac),
                     down = check_clearance(kin, dm, s, c, nullptr, jac);
        fd[j] = (up - down) / (2 * h);
        // A kink (closest point jumping between ends or box faces): skip this pair.
        if (std::abs((up - v) - (v - down)) > 1e-8) smooth = false;
      }
      if (!smooth) continue;
      EXPECT_LT((g - fd).cwiseAbs().maxCoeff(), 1e-5) << check_label(c) << " at clearance " << v;
      ++tested[static_cast<int>(c.kind)];
    }
  }
  for (int k = 0; k < 3; ++k) EXPECT_GE(tested[k], 30) << "kind " << k << " tested " << tested[k] << " times";
}

TEST(Collision, BaseAndSelfClearancesMatchBruteForce) {
  // Closest points against a brute-force minimum over points of both segments.
  JacoKinematics kin;
  Rng rng(12);
  KinematicsData d;
  PointJacobian jac;
  int n = 0;
  for (int trial = 0; trial < 60; ++trial) {
    kin.forward(random_config(kin, rng), d);
    for (const CollisionCheck& c : collision_checks()) {
      if (c.kind == CollisionCheck::Kind::kObject) continue;
      const LinkCapsule& a = kin.capsules()[c.capsule];
      Vec3 a0 = d.frame[a.frame] * a.a, a1 = d.frame[a.frame] * a.b, b0 = kBaseAxisBottom, b1 = kBaseAxisTop;
      double rb = kBaseBodyRadius;
      if (c.kind == CollisionCheck::Kind::kSelf) {
        const LinkCapsule& o = kin.capsules()[c.other];
        b0 = d.frame[o.frame] * o.a, b1 = d.frame[o.frame] * o.b, rb = o.radius;
      }
      double brute = INFINITY;
      for (int i = 0; i <= 400; ++i) brute = std::min(brute, distance_to_segment(a0 + (a1 - a0) * (i / 400.0), b0, b1));
      EXPECT_NEAR(check_clearance(kin, d, Scene{}, c, nullptr, jac), brute - a.radius - rb, 2e-3 * (a1 - a0).norm())
          << check_label(c);
      ++n;
    }
  }
  EXPECT_GE(n, 600);
}

TEST(Collision, LowerBoundNeverExceedsTheClearance) {
  JacoKinematics kin;
  Rng rng(13);
  KinematicsData d;
  PointJacobian jac;
  for (int trial = 0; trial < 100; ++trial) {
    Scene s = random_scene(rng, "b", kin);
    kin.forward(random_config(kin, rng), d);
    for (const CollisionCheck& c : collision_checks())
      EXPECT_LE(check_lower_bound(kin, d, s, c), check_clearance(kin, d, s, c, nullptr, jac) + 1e-12) << check_label(c);
  }
}

TEST(Collision, SegmentRowsAndTheirGradientsMatchFiniteDifferences) {
  // The planner's rows: the smallest clearance over a segment's sub-steps, differentiated with
  // respect to both waypoints, against central differences of the same minimum.
  JacoKinematics kin;
  Rng rng(14);
  int tested = 0;
  for (int trial = 0; trial < 300 && tested < 60; ++trial) {
    Scene s = random_scene(rng, "s", kin);
    Config q0 = random_config(kin, rng), q1 = q0;
    std::normal_distribution<double> step(0, 0.15);
    for (int j = 0; j < kDof; ++j) q1[j] = std::clamp(q0[j] + step(rng), kin.limits().lower[j], kin.limits().upper[j]);
    for (const CollisionCheck& c : collision_checks()) {
      Config g0, g1;
      const double v = segment_clearance(kin, s, c, q0, q1, 3, &g0, &g1);
      if (v > 0.2) continue;
      EXPECT_NEAR(v, brute_segment(kin, s, c, q0, q1, 3), 1e-12);
      bool smooth = true;
      Config fd0, fd1;
      const double h = 1e-6;
      for (int j = 0; j < kDof; ++j) {
        for (int w = 0; w < 2; ++w) {
          Config p0 = q0, m0 = q0, p1 = q1, m1 = q1;
          (w == 0 ? p0 : p1)[j] += h;
          (w == 0 ? m0 : m1)[j] -= h;
          const double up = segment_clearance(kin, s, c, p0, p1, 3, nullptr, nullptr);
          const double down = segment_clearance(kin, s, c, m0, m1, 3, nullptr, nullptr);
          if (std::abs((up - v) - (v - down)) > 1e-8) smooth = false;
          (w == 0 ? fd0 : fd1)[j] = (up - down) / (2 * h);
        }
      }
      if (!smooth) continue;
      EXPECT_LT((g0 - fd0).cwiseAbs().maxCoeff(), 1e-5) << check_label(c);
      EXPECT_LT((g1 - fd1).cwiseAbs().maxCoeff(), 1e-5) << check_label(c);
      ++tested;
    }
  }
  EXPECT_GE(tested, 60);
}

TEST(Collision, PlansAreCollisionFreeBetweenWaypoints) {
  // 200 random scenes × random weights: every plan is checked at 40 sub-steps per segment
  // against objects, base and the arm's own links; a plan that collides anywhere must say
  // infeasible. And the planner's summary agrees with the rows recomputed here. Under the
  // sanitizers the first 20 scenes of the same sequence with the same bounds (200 took 44
  // minutes on the shared machine, about 14 CPU-minutes; support/sanitized.hpp); the normal
  // builds survey all 200.
  JacoKinematics kin;
  PlannerOptions o;
  Rng rng(2026);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = test::full_or_sanitized(200, 20);
  int colliding = 0, infeasible = 0, converged = 0, passed_as_success = 0;
  for (int i = 0; i < n; ++i) {
    Scene s = random_scene(rng, "r" + std::to_string(i), kin);
    Vector theta(4);
    for (int d = 0; d < 4; ++d) theta[d] = u(rng);
    const ArmPlan p = plan_trajectory(kin, s, theta, o);
    // Dense check, written out here: every check at 40 sub-steps of every segment.
    double dense = INFINITY, rows_violation = 0;
    for (std::size_t t = 0; t + 1 < p.waypoints.size(); ++t)
      for (const CollisionCheck& c : collision_checks()) {
        dense = std::min(dense, brute_segment(kin, s, c, p.waypoints[t], p.waypoints[t + 1], 40));
        // The planner's rows skip the fixed endpoints' own clearances (valid scenes have ≥ 5 cm).
        rows_violation =
            std::max(rows_violation, o.margin - segment_clearance(kin, s, c, p.waypoints[t], p.waypoints[t + 1],
                                                                  o.collision_substeps, nullptr, nullptr));
      }
    const bool is_infeasible = p.summary.status == PlannerSummary::Status::kInfeasible;
    colliding += dense < 0;
    infeasible += is_infeasible;
    converged += p.summary.status == PlannerSummary::Status::kConverged;
    if (dense < 0 && !is_infeasible) ++passed_as_success;
    EXPECT_NEAR(p.summary.min_swept_clearance, dense, 1e-12) << i;
    EXPECT_NEAR(p.summary.max_violation, std::max(0.0, rows_violation), 1e-12) << i;
    if (!is_infeasible) {
      EXPECT_LE(p.summary.max_violation, o.constraint_tolerance) << i;
    }
  }
  EXPECT_EQ(passed_as_success, 0);
  EXPECT_EQ(colliding, 0) << colliding << " of " << n << " plans collide between waypoints";
  EXPECT_LE(infeasible, n / 50) << infeasible << " of " << n << " infeasible";
  EXPECT_GE(converged, n * 9 / 10) << converged << " of " << n << " converged";
  std::cout << "[ dense    ] " << n << " plans: " << converged << " converged, " << infeasible << " infeasible, "
            << colliding << " colliding at 40 sub-steps\n";
}

TEST(Collision, APlanThatCannotAvoidACollisionIsInfeasible) {
  // The person's head placed on the straight line with every restart disabled and a single
  // penalty round: whatever the plan, the summary must not call it converged unless the
  // dense check passes.
  JacoKinematics kin;
  World w = read_world(std::string(IRD_DATA_DIR) + "/examples/arm/train3.json");
  Scene s = dynamic_cast<const ArmEnvironment&>(*w.environments[0]).scene();
  PlannerOptions o;
  o.waypoints = 2;  // nothing to optimise: the straight segment itself is the plan
  // Put the vase on the straight segment's midpoint (the endpoints stay clear).
  KinematicsData d;
  kin.forward(0.5 * (s.start + s.goal), d);
  const Vec3 mid = d.frame[kEndEffector].translation();
  s.vase = Capsule{mid - Vec3(0, 0, 0.05), mid + Vec3(0, 0, 0.05), 0.03};
  ASSERT_GE(all_checks_clearance(kin, s, s.start), 0.0);
  ASSERT_GE(all_checks_clearance(kin, s, s.goal), 0.0);
  const ArmPlan p = plan_trajectory(kin, s, Vector::Zero(4), o);
  EXPECT_LT(p.summary.min_swept_clearance, 0.0);
  EXPECT_EQ(p.summary.status, PlannerSummary::Status::kInfeasible);
  EXPECT_FALSE(p.summary.message.empty());
}

}  // namespace
}  // namespace ird::arm
