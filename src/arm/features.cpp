// The paper's four arm features at one waypoint, with their analytic Jacobian by the chain
// rule through the end effector's position Jacobian. Allocation-free.
#include "ird/arm/features.hpp"

#include <cmath>

namespace ird::arm {

const std::array<const char*, kNumFeatures>& feature_names() {
  static const std::array<const char*, kNumFeatures> names = {"head", "torso", "vase", "table"};
  return names;
}

namespace {

// RBF exp(−d²/2σ²) of the distance d = |p − nearest|, and its gradient with respect to p:
// −exp(·)·(p − nearest)/σ², which is smooth even where d = 0 (the gradient of d²/2 is
// p − nearest wherever the nearest point is unique).
double rbf(const Vec3& p, const Vec3& nearest, double sigma, Vec3& gradient) {
  const Vec3 diff = p - nearest;
  const double inv_var = 1.0 / (sigma * sigma);
  const double value = std::exp(-0.5 * diff.squaredNorm() * inv_var);
  gradient = -value * inv_var * diff;
  return value;
}

}  // namespace

FeatureVec point_features(const Scene& scene, const FeatureParams& params, const Vec3& ee) {
  FeatureVec phi;
  Vec3 g, nearest;
  phi[0] = rbf(ee, scene.head.center, params.sigma_head, g);
  distance_to_segment(ee, scene.torso.a, scene.torso.b, &nearest);
  phi[1] = rbf(ee, nearest, params.sigma_torso, g);
  distance_to_segment(ee, scene.vase.a, scene.vase.b, &nearest);
  phi[2] = rbf(ee, nearest, params.sigma_vase, g);
  distance(ee, scene.table, &nearest);
  phi[3] = 1.0 - rbf(ee, nearest, params.sigma_table, g);
  return phi;
}

void waypoint_features(const JacoKinematics& kin, const Scene& scene, const FeatureParams& params,
                       const KinematicsData& data, FeatureVec& phi, FeatureJacobian* jacobian) {
  const Vec3 ee = data.frame[kEndEffector].translation();
  Eigen::Matrix<double, 3, kNumFeatures> gradients;  // column i: dφ_i/d ee

  // Head: RBF of the distance to the head's centre.
  Vec3 g;
  phi[0] = rbf(ee, scene.head.center, params.sigma_head, g);
  gradients.col(0) = g;

  // Torso and vase: RBF of the distance to their axis segments.
  Vec3 nearest;
  distance_to_segment(ee, scene.torso.a, scene.torso.b, &nearest);
  phi[1] = rbf(ee, nearest, params.sigma_torso, g);
  gradients.col(1) = g;
  distance_to_segment(ee, scene.vase.a, scene.vase.b, &nearest);
  phi[2] = rbf(ee, nearest, params.sigma_vase, g);
  gradients.col(2) = g;

  // Table: one minus the RBF of the distance to the box (its nearest point is ee itself on or
  // inside the box, where value and gradient are 0); smooth, since d² is.
  distance(ee, scene.table, &nearest);
  phi[3] = 1.0 - rbf(ee, nearest, params.sigma_table, g);
  gradients.col(3) = -g;

  // Chain rule: dφ/dq = (dφ/d ee)ᵀ · d ee/dq.
  if (jacobian) {
    PointJacobian j_ee;
    kin.point_jacobian(data, kEndEffector, ee, j_ee);
    jacobian->noalias() = gradients.transpose() * j_ee;
  }
}

}  // namespace ird::arm
