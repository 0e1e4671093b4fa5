// Kinova Jaco 2, 7 DOF, spherical wrist (j2s7s300), after Kinova's published URDF
// (kinova_description/urdf/j2s7s300.xacro): every joint rotates about its local z axis; the
// joint origins (parent to child, xyz in metres, rpy in radians) are in docs/arm.md.
// Read-only model + preallocated data, as in Pinocchio: nothing here allocates.
#pragma once

#include <Eigen/Geometry>
#include <array>

namespace ird::arm {

inline constexpr int kDof = 7;
/// Frames: 0 base, 1..7 the links after joints 1..7, 8 the end effector (fixed to link 7).
inline constexpr int kNumFrames = 9;
inline constexpr int kEndEffector = 8;

using Config = Eigen::Matrix<double, kDof, 1>;
using Vec3 = Eigen::Vector3d;
using PointJacobian = Eigen::Matrix<double, 3, kDof>;

/// Workspace of forward kinematics: every frame's pose in the base frame.
struct KinematicsData {
  std::array<Eigen::Isometry3d, kNumFrames> frame;  ///< frame[i]: pose of frame i in base
  std::array<Vec3, kDof> axis;                      ///< world direction of joint j's axis (z of frame j+1)
  std::array<Vec3, kDof> origin;                    ///< world position of joint j
};

struct JointLimits {
  Config lower;  ///< radians
  Config upper;
};

/// A link's collision capsule: the segment a–b in the frame of `frame`, with a radius (m).
struct LinkCapsule {
  int frame;
  Vec3 a, b;
  double radius;
};
inline constexpr int kNumCapsules = 8;

class JacoKinematics {
 public:
  JacoKinematics();

  /// Fills data.frame/axis/origin for joint angles q (radians).
  void forward(const Config& q, KinematicsData& data) const;
  /// Jacobian d p / d q (3 × 7) of a world point p rigidly attached to frame `frame`
  /// (0..8), given data from forward(); joints after that frame contribute zero.
  void point_jacobian(const KinematicsData& data, int frame, const Vec3& p, PointJacobian& jacobian) const;

  /// Joint limits: joints 2, 4, 6 as the URDF (47°–313°, 30°–330°, 65°–295°); the continuous
  /// joints bounded to ±2π for the optimiser.
  const JointLimits& limits() const { return limits_; }
  /// The arm as capsules (radii in docs/arm.md): links 1–7 and the hand.
  const std::array<LinkCapsule, kNumCapsules>& capsules() const { return capsules_; }
  /// Fixed transform of joint j (0-based) from its parent frame, and of the end effector.
  const Eigen::Isometry3d& joint_origin(int j) const { return joint_origin_[j]; }

 private:
  std::array<Eigen::Isometry3d, kDof + 1> joint_origin_;  ///< 7 joints + end-effector mount
  JointLimits limits_;
  std::array<LinkCapsule, kNumCapsules> capsules_;
};

}  // namespace ird::arm
