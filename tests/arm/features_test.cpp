// The four arm features: names, values at hand-placed objects, and the analytic Jacobian
// against central finite differences over the joint angles.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "ird/arm/features.hpp"
#include "ird/arm/scene_io.hpp"

namespace ird::arm {
namespace {

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Vec3 unit_vector(Rng& rng) {
  Vec3 v;
  do v = Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  while (v.norm() < 0.1 || v.norm() > 1.0);
  return v.normalized();
}

Config random_config(Rng& rng, const JacoKinematics& kin) {
  Config q;
  for (int j = 0; j < kDof; ++j) q[j] = uniform(rng, kin.limits().lower[j], kin.limits().upper[j]);
  return q;
}

Vec3 end_effector(const JacoKinematics& kin, const Config& q) {
  KinematicsData data;
  kin.forward(q, data);
  return data.frame[kEndEffector].translation();
}

FeatureVec features_at(const JacoKinematics& kin, const Scene& s, const FeatureParams& p, const Config& q) {
  KinematicsData data;
  kin.forward(q, data);
  FeatureVec phi;
  waypoint_features(kin, s, p, data, phi, nullptr);
  return phi;
}

// Objects placed around the end effector at random offsets, so every feature has a value
// and gradient of a useful size: the head 0.1–0.5 m away, torso and vase axes passing
// 0.05–0.4 m from it, the table's nearest face, edge or corner 0.05–0.3 m away (or the end
// effector inside it).
Scene scene_around(Rng& rng, const Vec3& ee) {
  Scene s;
  s.name = "around";
  s.head = Sphere{ee + uniform(rng, 0.1, 0.5) * unit_vector(rng), 0.1};
  auto axis_near = [&](double radius) {
    const Vec3 centre = ee + uniform(rng, 0.05, 0.4) * unit_vector(rng);
    const Vec3 dir = unit_vector(rng);
    return Capsule{centre - uniform(rng, 0.05, 0.4) * dir, centre + uniform(rng, 0.05, 0.4) * dir, radius};
  };
  s.torso = axis_near(0.15);
  s.vase = axis_near(0.05);
  const Vec3 half(uniform(rng, 0.1, 0.5), uniform(rng, 0.1, 0.5), uniform(rng, 0.1, 0.5));
  Vec3 centre = ee;
  for (int i = 0; i < 3; ++i) centre[i] += (uniform(rng, 0, 1) < 0.5 ? -1 : 1) * (half[i] + uniform(rng, -0.2, 0.3));
  s.table = AlignedBox{centre, half};
  s.start.setZero();
  s.goal.setZero();
  return s;
}

TEST(FeatureNames, InOrder) {
  const auto& names = feature_names();
  ASSERT_EQ(names.size(), 4u);
  EXPECT_EQ(std::string(names[0]), "head");
  EXPECT_EQ(std::string(names[1]), "torso");
  EXPECT_EQ(std::string(names[2]), "vase");
  EXPECT_EQ(std::string(names[3]), "table");
}

TEST(FeatureValues, AtHandPlacedObjects) {
  const JacoKinematics kin;
  const FeatureParams p;
  Config q = Config::Zero();
  q[1] = 2.5;
  q[3] = 2.0;
  q[5] = 3.5;
  const Vec3 ee = end_effector(kin, q);
  Scene s;
  s.name = "hand-placed";
  s.head = Sphere{ee + Vec3(0.3, 0, 0), 0.1};                                  // d = 0.3
  s.torso = Capsule{ee + Vec3(0, 0.2, -0.5), ee + Vec3(0, 0.2, 0.5), 0.15};    // d = 0.2
  s.vase = Capsule{ee + Vec3(-0.1, 0, -0.3), ee + Vec3(-0.1, 0, 0.05), 0.05};  // d = 0.1
  s.table = AlignedBox{ee - Vec3(0, 0, 0.25 + 0.4), Vec3(1, 1, 0.4)};          // 0.25 below
  FeatureVec phi;
  KinematicsData data;
  kin.forward(q, data);
  waypoint_features(kin, s, p, data, phi, nullptr);
  EXPECT_NEAR(phi[0], std::exp(-0.09 / (2 * p.sigma_head * p.sigma_head)), 1e-12);
  EXPECT_NEAR(phi[1], std::exp(-0.04 / (2 * p.sigma_torso * p.sigma_torso)), 1e-12);
  EXPECT_NEAR(phi[2], std::exp(-0.01 / (2 * p.sigma_vase * p.sigma_vase)), 1e-12);
  EXPECT_NEAR(phi[3], 1.0 - std::exp(-0.0625 / (2 * p.sigma_table * p.sigma_table)), 1e-12);
  // Beyond the end of the vase's axis, the distance is to its top point.
  s.vase = Capsule{ee + Vec3(0, 0, -0.5), ee + Vec3(0, 0, -0.2), 0.05};
  waypoint_features(kin, s, p, data, phi, nullptr);
  EXPECT_NEAR(phi[2], std::exp(-0.04 / (2 * p.sigma_vase * p.sigma_vase)), 1e-12);
  // On the torso's axis the RBF is 1; inside the table the distance and the feature are 0, with a
  // zero gradient.
  s.torso = Capsule{ee - Vec3(0, 0, 0.3), ee + Vec3(0, 0, 0.3), 0.15};
  s.table = AlignedBox{ee, Vec3(0.5, 0.5, 0.5)};
  FeatureJacobian jac;
  waypoint_features(kin, s, p, data, phi, &jac);
  EXPECT_NEAR(phi[1], 1.0, 1e-12);
  EXPECT_EQ(phi[3], 0.0);
  EXPECT_TRUE(jac.row(3).isZero());
}

TEST(FeatureJacobian, MatchesCentralFiniteDifferences) {
  const JacoKinematics kin;
  FeatureParams p;
  Rng rng(11);
  constexpr double kStep = 1e-6;
  int inside_table = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Config q = random_config(rng, kin);
    const Scene s = scene_around(rng, end_effector(kin, q));
    KinematicsData data;
    kin.forward(q, data);
    FeatureVec phi, phi_only;
    FeatureJacobian jac;
    waypoint_features(kin, s, p, data, phi, &jac);
    waypoint_features(kin, s, p, data, phi_only, nullptr);
    EXPECT_EQ(phi, phi_only);  // the Jacobian does not change the values
    if (phi[3] == 0.0) ++inside_table;
    EXPECT_TRUE(phi[3] >= 0.0 && phi[3] < 1.0);
    for (int j = 0; j < kDof; ++j) {
      Config up = q, down = q;
      up[j] += kStep;
      down[j] -= kStep;
      const FeatureVec fd = (features_at(kin, s, p, up) - features_at(kin, s, p, down)) / (2 * kStep);
      for (int f = 0; f < kNumFeatures; ++f)
        EXPECT_NEAR(jac(f, j), fd[f], 1e-6 * std::max(1.0, std::abs(fd[f])))
            << "feature " << feature_names()[f] << ", joint " << j + 1 << ", trial " << trial;
    }
  }
  // Some cases have the end effector inside the table box (gradient zero there).
  EXPECT_GT(inside_table, 0);
}

TEST(FeatureJacobian, OnRandomScenesAlongAStraightLine) {
  // The planner's setting: waypoints interpolated between a random scene's start and goal.
  const JacoKinematics kin;
  const FeatureParams p;
  constexpr double kStep = 1e-6;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    Rng rng(seed);
    const Scene s = random_scene(rng, "line", kin);
    for (int t = 0; t <= 10; ++t) {
      const Config q = s.start + (s.goal - s.start) * (t / 10.0);
      KinematicsData data;
      kin.forward(q, data);
      FeatureVec phi;
      FeatureJacobian jac;
      waypoint_features(kin, s, p, data, phi, &jac);
      EXPECT_TRUE((phi.head<3>().array() > 0.0).all() && (phi.head<3>().array() <= 1.0).all());
      EXPECT_TRUE(phi[3] >= 0.0 && phi[3] < 1.0);
      for (int j = 0; j < kDof; ++j) {
        Config up = q, down = q;
        up[j] += kStep;
        down[j] -= kStep;
        const FeatureVec fd = (features_at(kin, s, p, up) - features_at(kin, s, p, down)) / (2 * kStep);
        for (int f = 0; f < kNumFeatures; ++f) EXPECT_NEAR(jac(f, j), fd[f], 1e-6) << "feature " << f;
      }
    }
  }
}

}  // namespace
}  // namespace ird::arm
