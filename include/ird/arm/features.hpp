// The paper's four arm features, per waypoint (a trajectory's φ sums them over waypoints):
//   head, torso, vase: RBF proximity of the end effector, exp(−d²/2σ²), d the distance from
//                      the end effector to the head's centre / the torso's axis / the vase's axis;
//   table:             the end effector's distance to the table box (0 on or in it).
#pragma once

#include "ird/arm/scene.hpp"

namespace ird::arm {

inline constexpr int kNumFeatures = 4;
using FeatureVec = Eigen::Matrix<double, kNumFeatures, 1>;
using FeatureJacobian = Eigen::Matrix<double, kNumFeatures, kDof>;

struct FeatureParams {
  double sigma_head = 0.3;   ///< m: the head is felt from about an arm's reach away
  double sigma_torso = 0.3;  ///< m
  double sigma_vase = 0.15;  ///< m: the vase matters only when the hand passes close
};

/// Feature names in order: "head", "torso", "vase", "table".
const std::array<const char*, kNumFeatures>& feature_names();

/// φ of an end-effector position `ee` (m, base frame): the features depend on nothing else.
FeatureVec point_features(const Scene& scene, const FeatureParams& params, const Vec3& ee);

/// φ of one waypoint given `data` from JacoKinematics::forward at that waypoint; when
/// `jacobian` is not null, also dφ/dq (4 × 7). Allocation-free.
void waypoint_features(const JacoKinematics& kin, const Scene& scene, const FeatureParams& params,
                       const KinematicsData& data, FeatureVec& phi, FeatureJacobian* jacobian);

}  // namespace ird::arm
