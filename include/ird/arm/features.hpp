// The paper's four arm features, per waypoint (a trajectory's φ sums them over waypoints):
//   head, torso, vase: RBF proximity of the end effector, exp(−d²/2σ²), d the distance from
//                      the end effector to the head's centre / the torso's axis / the vase's axis;
//   table:             how far the end effector is from the table box, 1 − exp(−d²/2σ²) of
//                      its distance d to the box (0 on or in it, rising to 1 away from it).
#pragma once

#include "ird/arm/scene.hpp"

namespace ird::arm {

inline constexpr int kNumFeatures = 4;
using FeatureVec = Eigen::Matrix<double, kNumFeatures, 1>;
using FeatureJacobian = Eigen::Matrix<double, kNumFeatures, kDof>;

struct FeatureParams {
  // Widths chosen so that each feature's range over a scene's plans under θ in [−1, 1]⁴ is
  // comparable (docs/arm.md, "Features": medians 11–21 summed over 25 waypoints).
  double sigma_head = 0.5;   ///< m: the head is felt from an arm's reach away (wider berth than the torso)
  double sigma_torso = 0.3;  ///< m
  double sigma_vase = 0.15;  ///< m: the vase matters only when the hand passes close
  double sigma_table = 0.3;  ///< m: the table feature is half its maximum 0.35 m above the table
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
